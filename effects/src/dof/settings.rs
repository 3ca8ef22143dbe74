//! Depth of field's settings: the lens, and how finely the blur is gathered.

use glfx_core::lens::ThinLens;

use crate::error::{check_setting, EffectError};
use crate::Result;

/// The lens and the gather.
#[derive(Clone, Debug, PartialEq)]
pub struct DofSettings {
    /// The camera's optics (`glfx_core::lens::ThinLens`: focal length, f-number, focus distance,
    /// sensor height, each with its range). Default 50 mm f/2.8 focused at 5 m, a 24 mm sensor.
    /// The blur follows from these alone; for the blur to match the image the camera's vertical
    /// field of view should be the lens's, [`ThinLens::fov_y`].
    pub lens: ThinLens,
    /// Taps of the gather, on an equal-area spiral over the blur disc, `[8, 256]`. Default
    /// (HIGH) 64.
    pub taps: u32,
    /// The largest blur radius gathered, in pixels, `[1, 64]`: a circle of confusion beyond it
    /// is clamped to it. Default 16.
    pub max_blur_px: f32,
}

impl DofSettings {
    /// 16 taps.
    pub const LOW: DofSettings =
        DofSettings { lens: ThinLens { focal_length: 0.05, f_number: 2.8, focus_distance: 5.0, sensor_height: 0.024 }, taps: 16, max_blur_px: 16.0 };
    /// 32 taps.
    pub const MEDIUM: DofSettings = DofSettings { taps: 32, ..DofSettings::LOW };
    /// 64 taps (the default).
    pub const HIGH: DofSettings = DofSettings { taps: 64, ..DofSettings::LOW };
    /// 128 taps.
    pub const ULTRA: DofSettings = DofSettings { taps: 128, ..DofSettings::LOW };

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        self.lens.validate().map_err(|e| EffectError::Setting {
            effect: "dof",
            field: "lens",
            value: e.to_string(),
            range: "the ranges of glfx_core::lens::ThinLens",
        })?;
        check_setting("dof", "taps", self.taps, (8..=256).contains(&self.taps), "[8, 256]")?;
        let m = self.max_blur_px;
        check_setting("dof", "max_blur_px", m, (1.0..=64.0).contains(&m), "[1, 64]")
    }
}

impl Default for DofSettings {
    fn default() -> Self {
        DofSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::DofSettings;
    use glfx_core::lens::ThinLens;

    #[test]
    fn the_presets_validate_and_bad_values_are_named() {
        for s in [DofSettings::LOW, DofSettings::MEDIUM, DofSettings::HIGH, DofSettings::ULTRA] {
            s.validate().unwrap();
            assert_eq!(s.lens, ThinLens::default());
        }
        let bad = [
            DofSettings { taps: 4, ..DofSettings::HIGH },
            DofSettings { max_blur_px: f32::NAN, ..DofSettings::HIGH },
            DofSettings { lens: ThinLens { f_number: 0.1, ..ThinLens::default() }, ..DofSettings::HIGH },
        ];
        for (s, field) in bad.iter().zip(["taps", "max_blur_px", "f_number"]) {
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains("dof") && e.contains(field), "{e}");
        }
    }
}
