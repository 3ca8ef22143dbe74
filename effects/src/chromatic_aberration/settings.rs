//! The chromatic aberration's settings.

use crate::error::check_setting;
use crate::Result;

/// Lateral chromatic aberration.
#[derive(Clone, Debug, PartialEq)]
pub struct ChromaticAberrationSettings {
    /// How far red is displaced outward and blue inward at the image corner, in pixels,
    /// `[0, 32]`. Default 2; 0 leaves the image as it is. The displacement grows linearly from 0
    /// at the centre.
    pub corner_px: f32,
}

impl ChromaticAberrationSettings {
    /// Two pixels at the corner. The pass is the same at every quality (two gathers and a fetch a
    /// pixel), so every preset is this one.
    pub const LOW: ChromaticAberrationSettings = ChromaticAberrationSettings { corner_px: 2.0 };
    /// [`ChromaticAberrationSettings::LOW`].
    pub const MEDIUM: ChromaticAberrationSettings = ChromaticAberrationSettings::LOW;
    /// [`ChromaticAberrationSettings::LOW`] (the default).
    pub const HIGH: ChromaticAberrationSettings = ChromaticAberrationSettings::LOW;
    /// [`ChromaticAberrationSettings::LOW`].
    pub const ULTRA: ChromaticAberrationSettings = ChromaticAberrationSettings::LOW;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let c = self.corner_px;
        check_setting("chromatic aberration", "corner_px", c, (0.0..=32.0).contains(&c), "[0, 32]")
    }
}

impl Default for ChromaticAberrationSettings {
    fn default() -> Self {
        ChromaticAberrationSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::ChromaticAberrationSettings;

    #[test]
    fn the_presets_validate_and_out_of_range_shifts_do_not() {
        for s in [
            ChromaticAberrationSettings::LOW,
            ChromaticAberrationSettings::MEDIUM,
            ChromaticAberrationSettings::HIGH,
            ChromaticAberrationSettings::ULTRA,
        ] {
            s.validate().unwrap();
        }
        for corner_px in [-1.0, 33.0, f32::NAN, f32::NEG_INFINITY] {
            let e = ChromaticAberrationSettings { corner_px }.validate().unwrap_err().to_string();
            assert!(e.contains("chromatic aberration") && e.contains("corner_px"), "{e}");
        }
    }
}
