//! FXAA settings: the quality preset's search table and the edge thresholds.

use crate::error::check_setting;
use crate::Result;

/// The edge search of one of Lottes' FXAA 3.11 quality presets: how many steps it takes along
/// an edge and how far each one moves (texels).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FxaaPreset {
    /// `FXAA_QUALITY__PRESET 10`: 3 steps (1.5, 3, 12), the fastest.
    P10,
    /// Preset 12: 5 steps (1, 1.5, 2, 4, 12), FXAA's default.
    P12,
    /// Preset 29: 12 steps (1, 1.5, 2 ×8, 4, 8), high quality.
    P29,
    /// Preset 39: 12 steps (1 ×5, 1.5, 2 ×4, 4, 8), "extreme quality".
    P39,
}

impl FxaaPreset {
    /// The step sizes in texels, in search order.
    pub fn steps(self) -> &'static [f32] {
        match self {
            FxaaPreset::P10 => &[1.5, 3.0, 12.0],
            FxaaPreset::P12 => &[1.0, 1.5, 2.0, 4.0, 12.0],
            FxaaPreset::P29 => &[1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0],
            FxaaPreset::P39 => &[1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0],
        }
    }

    /// How far the search reaches each way along an edge, in texels.
    pub fn reach(self) -> f32 {
        self.steps().iter().sum()
    }
}

/// FXAA parameters (Lottes' tunables).
#[derive(Clone, Debug, PartialEq)]
pub struct FxaaSettings {
    /// The search table. Default (HIGH): [`FxaaPreset::P29`].
    pub preset: FxaaPreset,
    /// Sub-pixel aliasing removal, `[0, 1]` (0 off, 1 softest). Default 0.75.
    pub subpixel: f32,
    /// The local contrast (luma range over its maximum) below which a pixel is not an edge,
    /// `[0.063, 0.333]`. Default (HIGH) 0.125.
    pub edge_threshold: f32,
    /// The absolute luma range below which a pixel is not an edge (dark areas), `[0.0078, 0.1]`.
    /// Default (HIGH) 0.0625. Positive, so the filter never divides by a zero range.
    pub edge_threshold_min: f32,
}

impl FxaaSettings {
    /// Preset 10 with FXAA's default thresholds: the cheapest.
    pub const LOW: FxaaSettings =
        FxaaSettings { preset: FxaaPreset::P10, subpixel: 0.75, edge_threshold: 0.166, edge_threshold_min: 0.0833 };
    /// Preset 12, FXAA's default.
    pub const MEDIUM: FxaaSettings = FxaaSettings { preset: FxaaPreset::P12, ..FxaaSettings::LOW };
    /// Preset 29 with the high-quality thresholds (the default).
    pub const HIGH: FxaaSettings =
        FxaaSettings { preset: FxaaPreset::P29, subpixel: 0.75, edge_threshold: 0.125, edge_threshold_min: 0.0625 };
    /// HIGH's settings. Preset 39 with the lowest thresholds (0.063, 0.0312) was dominated: more
    /// edge error than HIGH at the same cost (docs/effects/aa.md, "Dominated settings"), so it
    /// is not a preset.
    pub const ULTRA: FxaaSettings = FxaaSettings::HIGH;

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let s = self;
        check_setting("fxaa", "subpixel", s.subpixel, (0.0..=1.0).contains(&s.subpixel), "[0, 1]")?;
        let t = s.edge_threshold;
        check_setting("fxaa", "edge_threshold", t, (0.063..=0.333).contains(&t), "[0.063, 0.333]")?;
        let m = s.edge_threshold_min;
        check_setting("fxaa", "edge_threshold_min", m, (0.0078..=0.1).contains(&m), "[0.0078, 0.1]")
    }

    /// The `#define`s of the preset's search: `FXAA_STEPS` and `FXAA_STEP_SIZES`.
    pub(super) fn defines(&self) -> Vec<(&'static str, String)> {
        let steps = self.preset.steps();
        let sizes: Vec<String> = steps.iter().map(|s| format!("{s:.1}")).collect();
        vec![("FXAA_STEPS", steps.len().to_string()), ("FXAA_STEP_SIZES", format!("float[]({})", sizes.join(", ")))]
    }
}

impl Default for FxaaSettings {
    fn default() -> Self {
        FxaaSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::{FxaaPreset, FxaaSettings};

    #[test]
    fn presets_are_valid_and_reach_further_as_they_cost_more() {
        for s in [FxaaSettings::LOW, FxaaSettings::MEDIUM, FxaaSettings::HIGH, FxaaSettings::ULTRA] {
            s.validate().unwrap();
            assert!(s.preset.steps().iter().all(|&x| x >= 1.0), "every step moves at least a texel");
        }
        assert_eq!(FxaaPreset::P10.reach(), 16.5);
        assert_eq!(FxaaPreset::P29.reach(), 30.5);
        assert!(FxaaPreset::P12.steps().len() < FxaaPreset::P29.steps().len());
    }

    #[test]
    fn out_of_range_is_refused() {
        assert!(FxaaSettings { subpixel: 1.5, ..FxaaSettings::HIGH }.validate().is_err());
        assert!(FxaaSettings { edge_threshold_min: 0.0, ..FxaaSettings::HIGH }.validate().is_err());
        assert!(FxaaSettings { edge_threshold: f32::NAN, ..FxaaSettings::HIGH }.validate().is_err());
    }

    #[test]
    fn the_step_table_is_a_glsl_array_of_its_length() {
        let d = FxaaSettings::LOW.defines();
        assert_eq!(d[0], ("FXAA_STEPS", "3".to_string()));
        assert_eq!(d[1], ("FXAA_STEP_SIZES", "float[](1.5, 3.0, 12.0)".to_string()));
    }
}
