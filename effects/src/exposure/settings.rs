//! Auto exposure's settings: the metering range, the percentiles it averages, the compensation
//! and how fast it adapts, with the histogram's resolution as the quality axis.

use crate::error::check_setting;
use crate::Result;

/// What the meter measures and how the exposure follows it. EV is EV100, the reflected-light
/// meter's scale: a luminance `L` (scene units) reads `log2(L · 100 / 12.5) = log2(L) + 3`.
#[derive(Clone, Debug, PartialEq)]
pub struct ExposureSettings {
    /// The darkest fraction of the sampled pixels left out of the average, `[0, 1)`. Default
    /// 0.1 (Bevy's).
    pub low_percentile: f32,
    /// Where the brightest pixels left out begin, as a fraction of the sampled pixels,
    /// `[low_percentile + 0.01, 1]`. Default 0.9: the brightest 10% (the sun, its highlights) do
    /// not darken the frame. With 0 and 1 the meter is the log-average.
    pub high_percentile: f32,
    /// Exposure compensation in EV, `[-8, 8]`: +1 doubles the exposure. Default 0.
    pub ev_compensation: f32,
    /// The lowest EV100 the meter reads, `[-16, max_ev - 1]`; darker pixels count as it, so the
    /// exposure is at most `key / 2^(min_ev - 3) · 2^ev_compensation`. Default -8.
    pub min_ev: f32,
    /// The highest EV100 the meter reads, `[min_ev + 1, 24]`. Default 16 (a fp16 maximum of
    /// 65504 reads 19).
    pub max_ev: f32,
    /// The luminance the metered average is mapped to (middle grey), `[0.01, 1]`. Default 0.18.
    pub key: f32,
    /// How fast the exposure falls when the scene brightens, in EV per second, `[0.01, 100]`.
    /// Default 3 (Bevy's `speed_brighten`).
    pub speed_brighten: f32,
    /// How fast the exposure rises when the scene darkens, in EV per second, `[0.01, 100]`.
    /// Default 1 (the eye adapts to the dark more slowly).
    pub speed_darken: f32,
    /// Within this many EV of the target the approach is exponential (the speed falls with the
    /// distance) rather than linear, `[0.01, 8]`. Default 1.5 (Bevy's).
    pub transition_ev: f32,
    /// Histogram bins over `[min_ev, max_ev]`, `[16, 256]`. Default (HIGH) 256; a bin is
    /// `(max_ev - min_ev) / bins` EV wide and the metered EV is within half a bin of the exact
    /// percentile mean.
    pub bins: u32,
    /// Meter one pixel in every `sample_step × sample_step` block, `[1, 8]`. Default (HIGH) 1:
    /// every pixel.
    pub sample_step: u32,
}

impl ExposureSettings {
    /// 64 bins, one pixel in 16 (4 × 4 blocks).
    pub const LOW: ExposureSettings = ExposureSettings {
        low_percentile: 0.1,
        high_percentile: 0.9,
        ev_compensation: 0.0,
        min_ev: -8.0,
        max_ev: 16.0,
        key: 0.18,
        speed_brighten: 3.0,
        speed_darken: 1.0,
        transition_ev: 1.5,
        bins: 64,
        sample_step: 4,
    };
    /// 128 bins, one pixel in 4.
    pub const MEDIUM: ExposureSettings = ExposureSettings { bins: 128, sample_step: 2, ..ExposureSettings::LOW };
    /// 256 bins, every pixel (the default).
    pub const HIGH: ExposureSettings = ExposureSettings { bins: 256, sample_step: 1, ..ExposureSettings::LOW };
    /// [`ExposureSettings::HIGH`]: the histogram's largest size, every pixel.
    pub const ULTRA: ExposureSettings = ExposureSettings::HIGH;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let f = |field: &'static str, v: f32, lo: f32, hi: f32, range: &'static str| {
            check_setting("auto-exposure", field, v, (lo..=hi).contains(&v), range)
        };
        f("low_percentile", self.low_percentile, 0.0, 0.99, "[0, 1)")?;
        f("high_percentile", self.high_percentile, self.low_percentile + 0.01, 1.0, "[low_percentile + 0.01, 1]")?;
        f("ev_compensation", self.ev_compensation, -8.0, 8.0, "[-8, 8]")?;
        f("min_ev", self.min_ev, -16.0, 23.0, "[-16, max_ev - 1]")?;
        f("max_ev", self.max_ev, self.min_ev + 1.0, 24.0, "[min_ev + 1, 24]")?;
        f("key", self.key, 0.01, 1.0, "[0.01, 1]")?;
        f("speed_brighten", self.speed_brighten, 0.01, 100.0, "[0.01, 100]")?;
        f("speed_darken", self.speed_darken, 0.01, 100.0, "[0.01, 100]")?;
        f("transition_ev", self.transition_ev, 0.01, 8.0, "[0.01, 8]")?;
        check_setting("auto-exposure", "bins", self.bins, (16..=256).contains(&self.bins), "[16, 256]")?;
        let s = self.sample_step;
        check_setting("auto-exposure", "sample_step", s, (1..=8).contains(&s), "[1, 8]")
    }
}

impl Default for ExposureSettings {
    fn default() -> Self {
        ExposureSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::ExposureSettings;

    #[test]
    fn the_presets_validate_and_each_field_out_of_range_is_named() {
        for s in [ExposureSettings::LOW, ExposureSettings::MEDIUM, ExposureSettings::HIGH, ExposureSettings::ULTRA] {
            s.validate().unwrap();
        }
        let h = ExposureSettings::HIGH;
        let bad = [
            ("low_percentile", ExposureSettings { low_percentile: 1.0, ..h.clone() }),
            ("high_percentile", ExposureSettings { high_percentile: 0.105, ..h.clone() }),
            ("ev_compensation", ExposureSettings { ev_compensation: f32::NAN, ..h.clone() }),
            ("min_ev", ExposureSettings { min_ev: -20.0, ..h.clone() }),
            ("max_ev", ExposureSettings { max_ev: -7.5, ..h.clone() }),
            ("key", ExposureSettings { key: 0.0, ..h.clone() }),
            ("speed_brighten", ExposureSettings { speed_brighten: f32::INFINITY, ..h.clone() }),
            ("speed_darken", ExposureSettings { speed_darken: 0.0, ..h.clone() }),
            ("transition_ev", ExposureSettings { transition_ev: 0.0, ..h.clone() }),
            ("bins", ExposureSettings { bins: 512, ..h.clone() }),
            ("sample_step", ExposureSettings { sample_step: 0, ..h.clone() }),
        ];
        for (field, s) in bad {
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains("auto-exposure") && e.contains(field), "{field}: {e}");
        }
    }
}
