//! Motion blur's settings: the shutter, and how finely the blur is reconstructed.

use crate::error::check_setting;
use crate::Result;

/// The shutter and the reconstruction.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionBlurSettings {
    /// The shutter angle in degrees, `[0, 360]`: the exposure lasts `shutter_angle / 360` of the
    /// frame interval, centred on the rendered instant, so a point blurs over that share of its
    /// motion from the previous frame to this one. Default 180 (film's half-frame shutter); 0 is
    /// no blur.
    pub shutter_angle: f32,
    /// The most samples along a tile neighbourhood's largest motion, `[4, 64]`; a shorter motion
    /// takes fewer (two a pixel). Default (HIGH) 16.
    pub samples: u32,
    /// The largest blur, in pixels either side of a pixel, and the side of the tiles over which
    /// the largest motion is found, `[4, 64]`. Default 16: a longer motion is shortened to it.
    pub max_blur_px: u32,
}

impl MotionBlurSettings {
    /// 6 samples.
    pub const LOW: MotionBlurSettings = MotionBlurSettings { shutter_angle: 180.0, samples: 6, max_blur_px: 16 };
    /// 10 samples.
    pub const MEDIUM: MotionBlurSettings = MotionBlurSettings { samples: 10, ..MotionBlurSettings::LOW };
    /// 16 samples (the default).
    pub const HIGH: MotionBlurSettings = MotionBlurSettings { samples: 16, ..MotionBlurSettings::LOW };
    /// 32 samples.
    pub const ULTRA: MotionBlurSettings = MotionBlurSettings { samples: 32, ..MotionBlurSettings::LOW };

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let a = self.shutter_angle;
        check_setting("motion-blur", "shutter_angle", a, (0.0..=360.0).contains(&a), "[0, 360]")?;
        check_setting("motion-blur", "samples", self.samples, (4..=64).contains(&self.samples), "[4, 64]")?;
        let m = self.max_blur_px;
        check_setting("motion-blur", "max_blur_px", m, (4..=64).contains(&m), "[4, 64]")
    }
}

impl Default for MotionBlurSettings {
    fn default() -> Self {
        MotionBlurSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::MotionBlurSettings;

    #[test]
    fn the_presets_validate_and_each_field_out_of_range_is_named() {
        let all = [MotionBlurSettings::LOW, MotionBlurSettings::MEDIUM, MotionBlurSettings::HIGH, MotionBlurSettings::ULTRA];
        for s in all {
            s.validate().unwrap();
        }
        let h = MotionBlurSettings::HIGH;
        for (field, s) in [
            ("shutter_angle", MotionBlurSettings { shutter_angle: 361.0, ..h.clone() }),
            ("shutter_angle", MotionBlurSettings { shutter_angle: f32::NAN, ..h.clone() }),
            ("samples", MotionBlurSettings { samples: 2, ..h.clone() }),
            ("max_blur_px", MotionBlurSettings { max_blur_px: 65, ..h.clone() }),
        ] {
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains("motion-blur") && e.contains(field), "{field}: {e}");
        }
    }
}
