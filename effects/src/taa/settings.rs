//! TAA settings and the Halton(2, 3) jitter sequence.

use glam::Vec2;

use crate::error::check_setting;
use crate::Result;

/// The radical inverse of `index` in `base` (the Halton sequence's `index`-th value, in
/// `[0, 1)`); index 0 gives 0.
pub fn halton(mut index: u32, base: u32) -> f32 {
    let (mut f, mut r) = (1.0f64, 0.0f64);
    while index > 0 {
        f /= base as f64;
        r += f * (index % base) as f64;
        index /= base;
    }
    r as f32
}

/// TAA parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct TaaSettings {
    /// The history's weight in each frame's blend, `[0, 0.98]`: higher is smoother and
    /// converges to more samples, lower follows changes faster. Default (HIGH) 0.9.
    pub feedback: f32,
    /// The history's weight where the pixel moves half a pixel a frame or more (in between,
    /// interpolated), `[0, 0.98]`: each frame's resample of a moving history blurs it, and a
    /// shorter history keeps that from compounding. Default (HIGH) 0.7.
    pub moving_feedback: f32,
    /// The jitter sequence's length, `[1, 64]`: Halton(2, 3) points 1..=n, repeated. Default
    /// (HIGH) 8.
    pub jitter_samples: u32,
    /// Fetch the history with a 5-tap Catmull-Rom filter instead of one bilinear tap: less
    /// blur accumulated under motion. Default (HIGH) true.
    pub catmull_rom: bool,
}

impl TaaSettings {
    /// MEDIUM's settings. A 4-sample sequence with feedback 0.85 / 0.6 cost the same (the pass's
    /// fetches do not depend on them) and did worse still and moving (docs/effects/aa.md).
    pub const LOW: TaaSettings = TaaSettings::MEDIUM;
    /// Eight samples, bilinear history.
    pub const MEDIUM: TaaSettings =
        TaaSettings { feedback: 0.9, moving_feedback: 0.7, jitter_samples: 8, catmull_rom: false };
    /// Eight samples, Catmull-Rom history (the default).
    pub const HIGH: TaaSettings =
        TaaSettings { feedback: 0.9, moving_feedback: 0.7, jitter_samples: 8, catmull_rom: true };
    /// HIGH's settings. Sixteen samples with feedback 0.95 / 0.75 gave a better still frame
    /// but a worse moving one at the same cost (docs/effects/aa.md).
    pub const ULTRA: TaaSettings = TaaSettings::HIGH;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let f = self.feedback;
        check_setting("taa", "feedback", f, (0.0..=0.98).contains(&f), "[0, 0.98]")?;
        let m = self.moving_feedback;
        check_setting("taa", "moving_feedback", m, (0.0..=0.98).contains(&m), "[0, 0.98]")?;
        let n = self.jitter_samples;
        check_setting("taa", "jitter_samples", n, (1..=64).contains(&n), "[1, 64]")
    }

    /// The sub-pixel jitter of frame `frame`, in pixels within `(-0.5, 0.5)` (x right, y up),
    /// for the host to apply to its projection ([`glfx_core::Camera::jittered`]).
    pub fn jitter(&self, frame: u64) -> Vec2 {
        let i = (frame % self.jitter_samples.max(1) as u64) as u32 + 1;
        Vec2::new(halton(i, 2), halton(i, 3)) - Vec2::splat(0.5)
    }
}

impl Default for TaaSettings {
    fn default() -> Self {
        TaaSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::{halton, TaaSettings};

    #[test]
    fn halton_is_the_radical_inverse() {
        let base2: Vec<f32> = (0..5).map(|i| halton(i, 2)).collect();
        assert_eq!(base2, [0.0, 0.5, 0.25, 0.75, 0.125]);
        let base3: Vec<f32> = (1..5).map(|i| halton(i, 3)).collect();
        let want = [1.0 / 3.0, 2.0 / 3.0, 1.0 / 9.0, 4.0 / 9.0];
        assert!(base3.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-7), "{base3:?}");
    }

    #[test]
    fn jitter_stays_inside_the_pixel_centred_on_it() {
        for s in [TaaSettings::LOW, TaaSettings::MEDIUM, TaaSettings::HIGH, TaaSettings::ULTRA] {
            s.validate().unwrap();
            let n = s.jitter_samples as u64;
            let pts: Vec<_> = (0..n).map(|f| s.jitter(f)).collect();
            assert!(pts.iter().all(|p| p.x.abs() < 0.5 && p.y.abs() < 0.5));
            // The sequence repeats with its length, and its points are distinct.
            assert_eq!(s.jitter(n), s.jitter(0));
            for (i, a) in pts.iter().enumerate() {
                assert!(pts[i + 1..].iter().all(|b| a != b));
            }
            // Low discrepancy: the mean of a full sequence is near the pixel centre.
            let mean = pts.iter().copied().sum::<glam::Vec2>() / n as f32;
            assert!(mean.length() < 0.13, "{mean}");
        }
    }

    #[test]
    fn out_of_range_is_refused() {
        assert!(TaaSettings { feedback: 1.0, ..TaaSettings::HIGH }.validate().is_err());
        assert!(TaaSettings { jitter_samples: 0, ..TaaSettings::HIGH }.validate().is_err());
        assert!(TaaSettings { feedback: f32::NAN, ..TaaSettings::HIGH }.validate().is_err());
    }
}
