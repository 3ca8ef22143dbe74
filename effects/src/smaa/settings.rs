//! SMAA settings: the edge threshold, the local-contrast adaptation and the search reach.

use crate::error::check_setting;
use crate::Result;

/// SMAA 1x parameters (the paper's presets: threshold and search steps).
#[derive(Clone, Debug, PartialEq)]
pub struct SmaaSettings {
    /// The luma step (display-encoded, `[0, 1]` scale) that makes an edge, `[0.02, 0.5]`.
    /// Default (HIGH) 0.1; LOW 0.15, ULTRA 0.05.
    pub threshold: f32,
    /// An edge is dropped where a neighbouring edge has more than this many times its
    /// contrast (the paper's local contrast adaptation, against double edges), `[1, 8]`.
    /// Default 2.
    pub local_contrast: f32,
    /// Fetches each way along an edge line, each covering 2 pixels, `[1, 64]`: lines longer
    /// than twice this count are treated as that long. Default (HIGH) 16; LOW 4, MEDIUM 8,
    /// ULTRA 32.
    pub max_search_steps: u32,
    /// The share of the silhouette's rounding kept at a real corner (where a crossing edge
    /// goes on past the line's two rows), `[0, 1]`: 1 does not look for corners (no fetches, no
    /// shader branch) and rounds them as it rounds a staircase. Default (HIGH, ULTRA) 0.25; LOW
    /// and MEDIUM 1.
    pub corner_rounding: f32,
}

impl SmaaSettings {
    /// The paper's low preset (threshold 0.15, 4 steps, no corner detection), dominated: it
    /// cost what HIGH costs and had more edge error (docs/effects/aa.md, "Dominated settings"),
    /// so it is not a preset; see [`SmaaSettings::LOW`].
    pub const PAPER_LOW: SmaaSettings =
        SmaaSettings { threshold: 0.15, local_contrast: 2.0, max_search_steps: 4, corner_rounding: 1.0 };
    /// The paper's medium preset (threshold 0.1, 8 steps, no corner detection), dominated by
    /// HIGH in the same way.
    pub const PAPER_MEDIUM: SmaaSettings =
        SmaaSettings { threshold: 0.1, max_search_steps: 8, ..SmaaSettings::PAPER_LOW };
    /// Threshold 0.1, 16 steps, corners kept at 25% of their rounding (the default).
    pub const HIGH: SmaaSettings =
        SmaaSettings { max_search_steps: 16, corner_rounding: 0.25, ..SmaaSettings::PAPER_MEDIUM };
    /// HIGH's settings: the search steps and the corner test run only on edge pixels (a small
    /// share of the frame), so the paper's cheaper presets cost the same here and had more edge
    /// error (docs/effects/aa.md, "Dominated settings").
    pub const LOW: SmaaSettings = SmaaSettings::HIGH;
    /// HIGH's settings (see [`SmaaSettings::LOW`]).
    pub const MEDIUM: SmaaSettings = SmaaSettings::HIGH;
    /// Threshold 0.05, 32 steps.
    pub const ULTRA: SmaaSettings = SmaaSettings { threshold: 0.05, max_search_steps: 32, ..SmaaSettings::HIGH };

    /// Whether the weights pass looks for corners (the `CORNERS` variant).
    pub fn detects_corners(&self) -> bool {
        self.corner_rounding < 1.0
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let s = self;
        check_setting("smaa", "threshold", s.threshold, (0.02..=0.5).contains(&s.threshold), "[0.02, 0.5]")?;
        let c = s.local_contrast;
        check_setting("smaa", "local_contrast", c, (1.0..=8.0).contains(&c), "[1, 8]")?;
        let n = s.max_search_steps;
        check_setting("smaa", "max_search_steps", n as f32, (1..=64).contains(&n), "[1, 64]")?;
        let r = s.corner_rounding;
        check_setting("smaa", "corner_rounding", r, (0.0..=1.0).contains(&r), "[0, 1]")
    }
}

impl Default for SmaaSettings {
    fn default() -> Self {
        SmaaSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::SmaaSettings;

    #[test]
    fn presets_are_valid_and_reach_further_as_they_cost_more() {
        let p = [SmaaSettings::PAPER_LOW, SmaaSettings::PAPER_MEDIUM, SmaaSettings::HIGH, SmaaSettings::ULTRA];
        for s in p.iter().chain([&SmaaSettings::LOW, &SmaaSettings::MEDIUM]) {
            s.validate().unwrap();
        }
        assert!(p.windows(2).all(|w| w[0].max_search_steps < w[1].max_search_steps));
        assert!(p.windows(2).all(|w| w[0].threshold >= w[1].threshold));
    }

    #[test]
    fn out_of_range_is_refused() {
        assert!(SmaaSettings { threshold: 0.0, ..SmaaSettings::HIGH }.validate().is_err());
        assert!(SmaaSettings { threshold: f32::NAN, ..SmaaSettings::HIGH }.validate().is_err());
        assert!(SmaaSettings { local_contrast: 0.5, ..SmaaSettings::HIGH }.validate().is_err());
        assert!(SmaaSettings { max_search_steps: 0, ..SmaaSettings::HIGH }.validate().is_err());
        assert!(SmaaSettings { max_search_steps: 65, ..SmaaSettings::HIGH }.validate().is_err());
        assert!(SmaaSettings { corner_rounding: -0.1, ..SmaaSettings::HIGH }.validate().is_err());
    }
}
