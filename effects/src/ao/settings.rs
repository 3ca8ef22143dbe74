//! AO settings: the definition's radius and falloff, the look's intensity and power, and the
//! estimate's slices, steps and resolution.

use crate::error::check_setting;
use crate::Result;

/// Where the AO is estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AoResolution {
    /// Every pixel.
    Full,
    /// Half the width and height (a quarter of the pixels), upsampled by depth in the denoise.
    Half,
}

/// GTAO parameters. The AO estimated is the cosine-weighted visibility of the hemisphere
/// within `radius`, an occluder's weight fading from 1 at `radius · (1 − falloff)` to 0 at
/// `radius`; then `intensity` and `power` shape it: `(1 − intensity · (1 − visibility))^power`.
#[derive(Clone, Debug, PartialEq)]
pub struct AoSettings {
    /// The world-space radius R within which geometry occludes, metres, `[0.01, 100]`.
    /// Default 0.5.
    pub radius: f32,
    /// The share of R over which an occluder's weight fades to 0 at R, `[0, 1]`: 0 is a hard
    /// cutoff (the AO is then exactly the visibility within R). Default 0.3.
    pub falloff: f32,
    /// How much of the occlusion is applied, `[0, 1]`. Default 1.
    pub intensity: f32,
    /// The exponent on the result, `[0.5, 4]` (above 1 darkens). Default 1.
    pub power: f32,
    /// Directions (slices) a pixel integrates, `[1, 8]`. Default (HIGH) 2.
    pub slices: u32,
    /// Depth samples along each half of a slice, `[1, 16]`. Default (HIGH) 6.
    pub steps: u32,
    /// Full or half resolution. Default (every preset) half: at full resolution the same
    /// samples cost more and measured no better (docs/effects/ao.md, "Presets chosen by these
    /// figures").
    pub resolution: AoResolution,
}

impl AoSettings {
    /// 1 slice × 2 steps at half resolution (Bevy's 4 samples a pixel).
    pub const LOW: AoSettings = AoSettings {
        radius: 0.5,
        falloff: 0.3,
        intensity: 1.0,
        power: 1.0,
        slices: 1,
        steps: 2,
        resolution: AoResolution::Half,
    };
    /// 2 slices × 3 steps at half resolution.
    pub const MEDIUM: AoSettings = AoSettings { slices: 2, steps: 3, ..AoSettings::LOW };
    /// 2 slices × 6 steps at half resolution (the default). 3 × 3 at full resolution cost more
    /// for more error, and more slices gained less than more steps: the denoise averages 16
    /// slice angles already (docs/effects/ao.md, "Presets chosen by these figures").
    pub const HIGH: AoSettings = AoSettings { steps: 6, ..AoSettings::MEDIUM };
    /// 2 slices × 10 steps at half resolution (4 × 8 at full resolution cost more for no less
    /// error: docs/effects/ao.md).
    pub const ULTRA: AoSettings = AoSettings { steps: 10, ..AoSettings::HIGH };

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let s = self;
        check_setting("ao", "radius", s.radius, (0.01..=100.0).contains(&s.radius), "[0.01, 100]")?;
        check_setting("ao", "falloff", s.falloff, (0.0..=1.0).contains(&s.falloff), "[0, 1]")?;
        check_setting("ao", "intensity", s.intensity, (0.0..=1.0).contains(&s.intensity), "[0, 1]")?;
        check_setting("ao", "power", s.power, (0.5..=4.0).contains(&s.power), "[0.5, 4]")?;
        check_setting("ao", "slices", s.slices, (1..=8).contains(&s.slices), "[1, 8]")?;
        check_setting("ao", "steps", s.steps, (1..=16).contains(&s.steps), "[1, 16]")
    }

    /// Samples a pixel takes (two per step per slice).
    pub fn samples_per_pixel(&self) -> u32 {
        2 * self.slices * self.steps
    }
}

impl Default for AoSettings {
    fn default() -> Self {
        AoSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::AoSettings;

    #[test]
    fn presets_are_valid_and_sample_more_as_they_cost_more() {
        let p = [AoSettings::LOW, AoSettings::MEDIUM, AoSettings::HIGH, AoSettings::ULTRA];
        for s in &p {
            s.validate().unwrap();
        }
        let spp: Vec<u32> = p.iter().map(AoSettings::samples_per_pixel).collect();
        assert_eq!(spp, [4, 12, 24, 40]);
    }

    #[test]
    fn out_of_range_is_refused() {
        assert!(AoSettings { radius: 0.0, ..AoSettings::HIGH }.validate().is_err());
        assert!(AoSettings { radius: f32::NAN, ..AoSettings::HIGH }.validate().is_err());
        assert!(AoSettings { falloff: 1.5, ..AoSettings::HIGH }.validate().is_err());
        assert!(AoSettings { power: 0.1, ..AoSettings::HIGH }.validate().is_err());
        assert!(AoSettings { slices: 0, ..AoSettings::HIGH }.validate().is_err());
        assert!(AoSettings { steps: 17, ..AoSettings::HIGH }.validate().is_err());
    }
}
