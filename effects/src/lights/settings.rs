//! How the scene's point and spot lights reach the lit pass.

use crate::error::check_setting;
use crate::Result;

/// The light list's settings. The presets are the same: culling changes the cost, not the
/// image (`tests/tests/lights.rs` compares the culled frame with the full loop's).
#[derive(Clone, Debug, PartialEq)]
pub struct LightSettings {
    /// A scene with at most this many lights is shaded by a loop over all of them, from
    /// uniforms, with no buffer and no culling: below it a light costs less than a cluster
    /// lookup would save. Default 16, range `0..=64` (and at most
    /// [`crate::pbr::PbrSettings::max_point_lights`]).
    pub direct_up_to: usize,
    /// Above [`LightSettings::direct_up_to`]: cull the lights per cluster (a screen tile × a
    /// depth slice) so that a pixel loops over the lights that reach its cluster. Off: every
    /// pixel loops over every light, from the buffer. Default true.
    pub culling: bool,
    /// A cluster's width and height in pixels, `[8, 256]`. Default 32.
    pub tile_px: u32,
    /// Depth slices between the camera's near and far planes (exponentially spaced),
    /// `[1, 64]`. Default 16.
    pub slices: u32,
}

impl LightSettings {
    /// The default.
    pub const HIGH: LightSettings = LightSettings { direct_up_to: 16, culling: true, tile_px: 32, slices: 16 };
    /// As [`LightSettings::HIGH`].
    pub const LOW: LightSettings = LightSettings::HIGH;
    /// As [`LightSettings::HIGH`].
    pub const MEDIUM: LightSettings = LightSettings::HIGH;
    /// As [`LightSettings::HIGH`].
    pub const ULTRA: LightSettings = LightSettings::HIGH;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let n = self.direct_up_to;
        check_setting("lights", "direct_up_to", n, n <= super::MAX_DIRECT_LIGHTS, "0..=64")?;
        check_setting("lights", "tile_px", self.tile_px, (8..=256).contains(&self.tile_px), "[8, 256]")?;
        check_setting("lights", "slices", self.slices, (1..=64).contains(&self.slices), "[1, 64]")
    }
}

impl Default for LightSettings {
    fn default() -> Self {
        LightSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_the_field_out_of_range() {
        assert!(LightSettings::HIGH.validate().is_ok());
        for (s, field) in [
            (LightSettings { direct_up_to: 65, ..LightSettings::HIGH }, "direct_up_to"),
            (LightSettings { tile_px: 4, ..LightSettings::HIGH }, "tile_px"),
            (LightSettings { slices: 0, ..LightSettings::HIGH }, "slices"),
        ] {
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
