//! Settings and presets of the light-scattering effect.

use crate::error::{check_setting, Result};

/// The sample count the demo values (GPU Gems 3, ch. 13) were tuned for. The blur's sum is
/// normalised to it: `exposure * weight * REFERENCE_SAMPLES / samples`, and `decay` is the
/// per-sample decay at this count, so the picture does not change with `samples`.
pub const REFERENCE_SAMPLES: u32 = 100;
/// The largest sample count (also the count of the reference renders).
pub const MAX_SAMPLES: u32 = 512;

/// Light-scattering (god rays) settings. Every field's doc gives its default (the `HIGH` preset)
/// and its accepted range; [`ScatteringSettings::validate`] rejects anything outside.
#[derive(Clone, Debug, PartialEq)]
pub struct ScatteringSettings {
    /// Master switch. Default `true`. Disabled: no pass runs, `apply` copies.
    pub enabled: bool,
    /// Resolution divisor of the occlusion and blur buffers: 2 or 4. Default 2.
    pub downsample: u32,
    /// Radial-blur samples per pixel, `1..=512`. Default 64.
    pub samples: u32,
    /// Fraction of the way to the sun the march covers, `(0, 1]`. Default 0.84.
    pub density: f32,
    /// Weight of each sample, `[0, 100]`. Default 5.65.
    pub weight: f32,
    /// Per-sample decay at [`REFERENCE_SAMPLES`] samples, `(0, 1]` (rescaled to
    /// `decay^(100/samples)` per sample). Default 1.0.
    pub decay: f32,
    /// Exposure of the summed rays, `[0, 1]`. Default 0.0034.
    pub exposure: f32,
    /// Angular radius of the bright sun disk in the occlusion buffer, radians, `(0, 0.5]`.
    /// Default 0.035 (about 2°, larger than the real sun's 0.0047 so the shafts read well).
    pub sun_radius: f32,
    /// Multiplier of the sun colour in the occlusion buffer, `[0, 65504]`. Default 1.0.
    pub sun_intensity: f32,
}

impl ScatteringSettings {
    /// 16 samples at 1/4 resolution.
    pub const LOW: ScatteringSettings = ScatteringSettings { downsample: 4, samples: 16, ..Self::HIGH };
    /// 32 samples at 1/2 resolution.
    pub const MEDIUM: ScatteringSettings = ScatteringSettings { samples: 32, ..Self::HIGH };
    /// 64 samples at 1/2 resolution, the demo's density, weight, decay and exposure.
    pub const HIGH: ScatteringSettings = ScatteringSettings {
        enabled: true,
        downsample: 2,
        samples: 64,
        density: 0.84,
        weight: 5.65,
        decay: 1.0,
        exposure: 0.0034,
        sun_radius: 0.035,
        sun_intensity: 1.0,
    };
    /// 128 samples at 1/2 resolution.
    pub const ULTRA: ScatteringSettings = ScatteringSettings { samples: 128, ..Self::HIGH };
    /// The named presets, lowest first.
    pub const PRESETS: [(&'static str, ScatteringSettings); 4] =
        [("LOW", Self::LOW), ("MEDIUM", Self::MEDIUM), ("HIGH", Self::HIGH), ("ULTRA", Self::ULTRA)];

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let d = self.downsample;
        check_setting("scattering", "downsample", d, d == 2 || d == 4, "{2, 4}")?;
        let n = self.samples;
        check_setting("scattering", "samples", n, (1..=MAX_SAMPLES).contains(&n), "1..=512")?;
        let checks: [(&'static str, f32, bool, &'static str); 6] = [
            ("density", self.density, self.density > 0.0 && self.density <= 1.0, "(0, 1]"),
            ("weight", self.weight, (0.0..=100.0).contains(&self.weight), "[0, 100]"),
            ("decay", self.decay, self.decay > 0.0 && self.decay <= 1.0, "(0, 1]"),
            ("exposure", self.exposure, (0.0..=1.0).contains(&self.exposure), "[0, 1]"),
            ("sun_radius", self.sun_radius, self.sun_radius > 0.0 && self.sun_radius <= 0.5, "(0, 0.5]"),
            ("sun_intensity", self.sun_intensity, (0.0..=65504.0).contains(&self.sun_intensity), "[0, 65504]"),
        ];
        // NaN fails every comparison above, so it is rejected here too.
        for (field, value, ok, range) in checks {
            check_setting("scattering", field, value, ok, range)?;
        }
        Ok(())
    }

    /// The per-sample decay actually used: `decay^(REFERENCE_SAMPLES / samples)`, so that the
    /// decay over the whole march does not depend on the sample count.
    pub fn step_decay(&self) -> f32 {
        self.decay.powf(REFERENCE_SAMPLES as f32 / self.samples.max(1) as f32)
    }

    /// The factor applied to the sum of samples: `exposure * weight * REFERENCE_SAMPLES /
    /// samples` (brightness normalised by the sample count).
    pub fn sum_scale(&self) -> f32 {
        self.exposure * self.weight * REFERENCE_SAMPLES as f32 / self.samples.max(1) as f32
    }

    /// The weight of sample `i` (0-based; sample `i` lies `(i + 1/2) / samples * density` of
    /// the way from the pixel to the sun): `sum_scale() * step_decay()^(i + 1/2)` (the midpoint
    /// rule, so the sum converges as the sample count grows).
    pub fn sample_weights(&self) -> Vec<f32> {
        let d = self.step_decay();
        let s = self.sum_scale();
        (0..self.samples)
            .scan(d.sqrt(), |w, _| {
                let out = *w * s;
                *w *= d;
                Some(out)
            })
            .collect()
    }
}

impl Default for ScatteringSettings {
    /// [`ScatteringSettings::HIGH`].
    fn default() -> Self {
        Self::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EffectError;

    #[test]
    fn presets_are_valid_and_default_is_high() {
        for (name, p) in ScatteringSettings::PRESETS {
            p.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert_eq!(ScatteringSettings::default(), ScatteringSettings::HIGH);
    }

    #[test]
    fn out_of_range_is_an_error() {
        let bad = [
            ScatteringSettings { downsample: 3, ..Default::default() },
            ScatteringSettings { samples: 0, ..Default::default() },
            ScatteringSettings { samples: 513, ..Default::default() },
            ScatteringSettings { density: 0.0, ..Default::default() },
            ScatteringSettings { decay: 1.5, ..Default::default() },
            ScatteringSettings { exposure: f32::NAN, ..Default::default() },
            ScatteringSettings { sun_radius: -1.0, ..Default::default() },
            ScatteringSettings { weight: f32::INFINITY, ..Default::default() },
        ];
        for s in bad {
            assert!(matches!(s.validate(), Err(EffectError::Setting { .. })), "{s:?}");
        }
    }

    #[test]
    fn total_weight_does_not_depend_on_the_sample_count() {
        // decay 1: the weights sum to exposure * weight * 100 for any N (the demo's N = 100
        // value), so a uniform image gives the same brightness.
        let expected = 0.0034 * 5.65 * 100.0;
        for n in [1, 16, 32, 100, 128, 512] {
            let s = ScatteringSettings { samples: n, ..Default::default() };
            let total: f32 = s.sample_weights().iter().sum();
            assert!((total - expected).abs() < 1e-4 * expected, "N={n}: {total}");
        }
        // decay < 1: midpoint sums of the same exponential; 32 vs 128 within 0.1%.
        let sum = |n| -> f32 {
            ScatteringSettings { samples: n, decay: 0.97, ..Default::default() }.sample_weights().iter().sum()
        };
        let (a, b) = (sum(32), sum(128));
        assert!((a / b - 1.0).abs() < 1e-3, "{a} vs {b}");
        // The decay over the whole march is decay^100 for every N.
        for n in [16, 64, 512] {
            let s = ScatteringSettings { samples: n, decay: 0.97, ..Default::default() };
            let over_march = s.step_decay().powi(n as i32);
            assert!((over_march - 0.97f32.powi(100)).abs() < 1e-4, "N={n}");
        }
    }
}
