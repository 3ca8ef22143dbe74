//! Settings of the post chain: which effects run, and each one's settings.

use crate::bloom::BloomSettings;
use crate::flare::FlareSettings;
use crate::scattering::ScatteringSettings;
use crate::tonemap::TonemapSettings;
use crate::Result;

/// Which effects of the chain run. Tone mapping always does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PostFeatures {
    /// Bloom. Default: on.
    pub bloom: bool,
    /// Volumetric light scattering (needs the scene depth). Default: on.
    pub scattering: bool,
    /// Lens flare faded by an occlusion query (needs the scene depth). Default: on.
    pub flare: bool,
}

impl PostFeatures {
    /// Every effect on.
    pub const ALL: PostFeatures = PostFeatures { bloom: true, scattering: true, flare: true };
    /// Tone mapping only.
    pub const NONE: PostFeatures = PostFeatures { bloom: false, scattering: false, flare: false };

    /// True when any effect besides tone mapping runs. Decided here, beside the fields, so that
    /// a new effect cannot be missing from a caller's own list of them.
    pub fn any(&self) -> bool {
        *self != PostFeatures::NONE
    }
}

impl Default for PostFeatures {
    fn default() -> Self {
        PostFeatures::ALL
    }
}

/// Settings of every effect in the chain.
#[derive(Clone, Debug)]
pub struct PostSettings {
    /// Which effects run. Default: [`PostFeatures::ALL`].
    pub features: PostFeatures,
    /// Bloom. Default: [`BloomSettings::HIGH`].
    pub bloom: BloomSettings,
    /// Light scattering. Default: [`ScatteringSettings::HIGH`].
    pub scattering: ScatteringSettings,
    /// Lens flare. Default: [`FlareSettings::HIGH`].
    pub flare: FlareSettings,
    /// Tone mapping and the display encode. Default: [`TonemapSettings::FILMIC`] (ACES, exact
    /// sRGB).
    pub tonemap: TonemapSettings,
}

impl PostSettings {
    /// Every effect at its low preset.
    pub const LOW: PostSettings = PostSettings {
        features: PostFeatures::ALL,
        bloom: BloomSettings::LOW,
        scattering: ScatteringSettings::LOW,
        flare: FlareSettings::LOW,
        tonemap: TonemapSettings::FILMIC,
    };
    /// Every effect at its medium preset.
    pub const MEDIUM: PostSettings = PostSettings {
        bloom: BloomSettings::MEDIUM,
        scattering: ScatteringSettings::MEDIUM,
        flare: FlareSettings::MEDIUM,
        ..PostSettings::LOW
    };
    /// Every effect at its high preset (the default).
    pub const HIGH: PostSettings = PostSettings {
        bloom: BloomSettings::HIGH,
        scattering: ScatteringSettings::HIGH,
        flare: FlareSettings::HIGH,
        ..PostSettings::MEDIUM
    };
    /// Every effect at its ultra preset.
    pub const ULTRA: PostSettings = PostSettings {
        bloom: BloomSettings::ULTRA,
        scattering: ScatteringSettings::ULTRA,
        flare: FlareSettings::ULTRA,
        ..PostSettings::MEDIUM
    };

    /// Checks every effect's settings against its documented ranges.
    pub fn validate(&self) -> Result<()> {
        self.bloom.validate()?;
        self.scattering.validate()?;
        self.flare.validate()?;
        self.tonemap.validate()
    }
}

impl Default for PostSettings {
    fn default() -> Self {
        PostSettings::HIGH
    }
}

#[cfg(test)]
mod tests {
    use super::PostFeatures;

    #[test]
    fn any_is_true_when_one_effect_runs() {
        assert!(!PostFeatures::NONE.any());
        assert!(PostFeatures::ALL.any());
        for f in [
            PostFeatures { bloom: true, ..PostFeatures::NONE },
            PostFeatures { scattering: true, ..PostFeatures::NONE },
            PostFeatures { flare: true, ..PostFeatures::NONE },
        ] {
            assert!(f.any(), "{f:?}");
        }
    }
}
