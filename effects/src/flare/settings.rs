//! Settings and presets of the lens flare.

use crate::error::{check_setting, Result};

use super::layout::GHOSTS;

/// Lens-flare settings. Every field's doc gives its default (the `HIGH` preset) and its accepted
/// range; [`FlareSettings::validate`] rejects anything outside.
#[derive(Clone, Debug, PartialEq)]
pub struct FlareSettings {
    /// Master switch. Default `true`. Disabled: no query, no quad, `apply` copies.
    pub enabled: bool,
    /// Number of ghosts, the first entries of [`GHOSTS`](super::layout::GHOSTS): `0..=8`.
    /// Default 6.
    pub ghost_count: u32,
    /// Brightness of the whole flare relative to the sun colour, `[0, 16]`. Default 1.0.
    pub intensity: f32,
    /// Draws the halo ring around the screen centre. Default `true`.
    pub halo: bool,
    /// Draws the starburst on the sun. Default `true`.
    pub starburst: bool,
    /// Multiplier of every ghost's size, `[0.1, 4]`. Default 1.0.
    pub scale: f32,
    /// Side of the occlusion-query square in pixels, `2..=64`. Default 16.
    pub query_size: u32,
}

impl FlareSettings {
    /// 3 ghosts, no halo, no starburst.
    pub const LOW: FlareSettings = FlareSettings { ghost_count: 3, halo: false, starburst: false, ..Self::HIGH };
    /// 4 ghosts and the halo.
    pub const MEDIUM: FlareSettings = FlareSettings { ghost_count: 4, starburst: false, ..Self::HIGH };
    /// 6 ghosts, halo and starburst.
    pub const HIGH: FlareSettings = FlareSettings {
        enabled: true,
        ghost_count: 6,
        intensity: 1.0,
        halo: true,
        starburst: true,
        scale: 1.0,
        query_size: 16,
    };
    /// All 8 ghosts, halo and starburst.
    pub const ULTRA: FlareSettings = FlareSettings { ghost_count: 8, ..Self::HIGH };
    /// The named presets, lowest first.
    pub const PRESETS: [(&'static str, FlareSettings); 4] =
        [("LOW", Self::LOW), ("MEDIUM", Self::MEDIUM), ("HIGH", Self::HIGH), ("ULTRA", Self::ULTRA)];

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let check = |field, value: &dyn std::fmt::Display, ok, range| check_setting("flare", field, value, ok, range);
        check("ghost_count", &self.ghost_count, self.ghost_count as usize <= GHOSTS.len(), "0..=8")?;
        check("intensity", &self.intensity, (0.0..=16.0).contains(&self.intensity), "[0, 16]")?;
        check("scale", &self.scale, (0.1..=4.0).contains(&self.scale), "[0.1, 4]")?;
        check("query_size", &self.query_size, (2..=64).contains(&self.query_size), "2..=64")
    }
}

impl Default for FlareSettings {
    /// [`FlareSettings::HIGH`].
    fn default() -> Self {
        Self::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EffectError;

    #[test]
    fn presets_valid_and_bad_values_rejected() {
        for (name, p) in FlareSettings::PRESETS {
            p.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert_eq!(FlareSettings::default(), FlareSettings::HIGH);
        for bad in [
            FlareSettings { ghost_count: 9, ..Default::default() },
            FlareSettings { intensity: f32::NAN, ..Default::default() },
            FlareSettings { intensity: -1.0, ..Default::default() },
            FlareSettings { scale: 0.0, ..Default::default() },
            FlareSettings { query_size: 1, ..Default::default() },
        ] {
            assert!(matches!(bad.validate(), Err(EffectError::Setting { .. })), "{bad:?}");
        }
    }
}
