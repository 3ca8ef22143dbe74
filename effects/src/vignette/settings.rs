//! The vignette's settings.

use crate::error::check_setting;
use crate::Result;

/// The vignette's falloff.
#[derive(Clone, Debug, PartialEq)]
pub struct VignetteSettings {
    /// The exponent `n` of the `cosⁿθ` falloff, `[0, 8]`. Default 4, the cosine-fourth law of an
    /// ideal lens; 0 leaves the image as it is. Lenses that are not ideal fall off faster
    /// (mechanical vignetting) or slower (retrofocus and telecentric designs).
    pub power: f32,
}

impl VignetteSettings {
    /// The cosine-fourth law. The pass is exact (one texel a pixel), so every preset is this one.
    pub const LOW: VignetteSettings = VignetteSettings { power: 4.0 };
    /// [`VignetteSettings::LOW`].
    pub const MEDIUM: VignetteSettings = VignetteSettings::LOW;
    /// [`VignetteSettings::LOW`] (the default).
    pub const HIGH: VignetteSettings = VignetteSettings::LOW;
    /// [`VignetteSettings::LOW`].
    pub const ULTRA: VignetteSettings = VignetteSettings::LOW;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        check_setting("vignette", "power", self.power, (0.0..=8.0).contains(&self.power), "[0, 8]")
    }
}

impl Default for VignetteSettings {
    fn default() -> Self {
        VignetteSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::VignetteSettings;

    #[test]
    fn the_presets_validate_and_out_of_range_powers_do_not() {
        for s in [VignetteSettings::LOW, VignetteSettings::MEDIUM, VignetteSettings::HIGH, VignetteSettings::ULTRA] {
            s.validate().unwrap();
        }
        for power in [-0.1, 8.5, f32::NAN, f32::INFINITY] {
            let e = VignetteSettings { power }.validate().unwrap_err().to_string();
            assert!(e.contains("vignette") && e.contains("power"), "{e}");
        }
    }
}
