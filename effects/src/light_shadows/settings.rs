//! Spot and point shadows' settings: the map size, how many lights cast, the filter.

use crate::error::check_setting;
use crate::Result;

/// Settings of [`super::LightShadows`]. Biases are in texels of the light's map at the shaded
/// point (a texel's world size grows with the distance from the light), so no scene needs its
/// own: the normal offset is scaled by the slope `sin θ` as well.
#[derive(Clone, Debug, PartialEq)]
pub struct LightShadowSettings {
    /// A face's map edge in texels, `[64, 2048]`. Default (HIGH) 512.
    pub tile: u32,
    /// The most lights that cast shadows at once, chosen by their contribution to the view
    /// (`[1, 16]`): the rest shade unshadowed. Default (HIGH) 4.
    pub budget: usize,
    /// PCF taps per side (each a bilinear 2×2 compare), `[1, 4]`. Default (HIGH) 3.
    pub pcf: u32,
    /// The lookup's offset along the normal, times `sin θ`, in texels, `[0, 8]`. Default 1.5.
    pub normal_offset: f32,
    /// The lookup's offset toward the light, in texels, `[0, 8]`. Default 1.
    pub depth_offset: f32,
    /// Keep a caster's faces while its light, its slot and the scene's geometry stay the same.
    /// Default true; off, every face is redrawn every frame (a dynamic scene's cost).
    pub cache: bool,
}

impl LightShadowSettings {
    /// 256² faces, 2 casters, one bilinear tap.
    pub const LOW: LightShadowSettings =
        LightShadowSettings { tile: 256, budget: 2, pcf: 1, normal_offset: 1.5, depth_offset: 1.0, cache: true };
    /// 512² faces, 4 casters, 2×2 taps.
    pub const MEDIUM: LightShadowSettings = LightShadowSettings { tile: 512, budget: 4, pcf: 2, ..Self::LOW };
    /// 512² faces, 4 casters, 3×3 taps (the default).
    pub const HIGH: LightShadowSettings = LightShadowSettings { pcf: 3, ..Self::MEDIUM };
    /// 1024² faces, 8 casters, 4×4 taps.
    pub const ULTRA: LightShadowSettings = LightShadowSettings { tile: 1024, budget: 8, pcf: 4, ..Self::HIGH };

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let e = "light-shadows";
        check_setting(e, "tile", self.tile, (64..=2048).contains(&self.tile), "[64, 2048]")?;
        check_setting(e, "budget", self.budget, (1..=16).contains(&self.budget), "[1, 16]")?;
        check_setting(e, "pcf", self.pcf, (1..=4).contains(&self.pcf), "[1, 4]")?;
        let n = self.normal_offset;
        check_setting(e, "normal_offset", n, (0.0..=8.0).contains(&n), "[0, 8]")?;
        let d = self.depth_offset;
        check_setting(e, "depth_offset", d, (0.0..=8.0).contains(&d), "[0, 8]")
    }

    /// How far the filter reaches from the point, in texels.
    pub fn kernel(&self) -> f32 {
        self.pcf as f32 * 0.5 + 0.5
    }
}

impl Default for LightShadowSettings {
    fn default() -> Self {
        LightShadowSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_out_of_range_is_an_error() {
        for s in [LightShadowSettings::LOW, LightShadowSettings::MEDIUM, LightShadowSettings::HIGH, LightShadowSettings::ULTRA] {
            s.validate().unwrap();
        }
        for (s, f) in [
            (LightShadowSettings { tile: 32, ..LightShadowSettings::HIGH }, "tile"),
            (LightShadowSettings { budget: 0, ..LightShadowSettings::HIGH }, "budget"),
            (LightShadowSettings { pcf: 9, ..LightShadowSettings::HIGH }, "pcf"),
            (LightShadowSettings { normal_offset: f32::NAN, ..LightShadowSettings::HIGH }, "normal_offset"),
        ] {
            assert!(s.validate().unwrap_err().to_string().contains(f));
        }
    }
}
