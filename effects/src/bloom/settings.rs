//! Bloom settings, presets and their validation.

use glfx_gl::TextureFormat;

use crate::error::check_setting;
use crate::Result;

/// Which bloom technique runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BloomMode {
    /// The thesis' bloom: bright pass at reduced resolution, separable Gaussian, additive
    /// composite `input + strength · bloom`.
    Gaussian,
    /// The Call of Duty / "physically based bloom" mip chain (13-tap downsample, tent upsample),
    /// energy-conserving composite `mix(input, bloom, strength)`.
    MipChain,
}

/// The resolution of the Gaussian mode's bright pass and blur.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BloomResolution {
    /// Half the input's width and height.
    Half,
    /// A quarter of the input's width and height.
    Quarter,
}

impl BloomResolution {
    /// The divisor: 2 or 4.
    pub fn factor(self) -> u32 {
        match self {
            BloomResolution::Half => 2,
            BloomResolution::Quarter => 4,
        }
    }
}

/// Storage of the bloom's intermediate textures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BloomFormat {
    /// `GL_RGBA16F`: 11-bit mantissas, 8 bytes a texel.
    Rgba16f,
    /// `GL_R11F_G11F_B10F`: 6/6/5-bit mantissas, 4 bytes a texel, max 65,024.
    R11g11b10f,
}

impl BloomFormat {
    /// The texture format.
    pub fn texture_format(self) -> TextureFormat {
        match self {
            BloomFormat::Rgba16f => TextureFormat::Rgba16f,
            BloomFormat::R11g11b10f => TextureFormat::R11g11b10f,
        }
    }
}

/// Bloom parameters. Every field is validated by [`BloomSettings::validate`] whatever the mode.
#[derive(Clone, Debug, PartialEq)]
pub struct BloomSettings {
    /// Technique. Default (HIGH): [`BloomMode::MipChain`].
    pub mode: BloomMode,
    /// Composite strength. Gaussian: `input + strength · bloom`, range [0, 4] (thesis: 0.85).
    /// Mip chain: `mix(input, bloom, strength)`, range [0, 1]. Default (HIGH): 0.15.
    pub strength: f32,
    /// Bright-pass threshold on the max channel, range [0, 100]; 0 disables the bright curve
    /// (no shader code). Default (HIGH): 0.
    pub threshold: f32,
    /// Soft knee width as a fraction of `threshold`, range [0, 1]. Default: 0.5.
    pub soft_knee: f32,
    /// Highlight clamp applied to every input texel in the first pass (after NaN → 0), range
    /// [1, 8000] so that 8 accumulated mips stay under the fp16 / R11G11B10F maximum.
    /// Default: 1000 (Filament's).
    pub highlight_clamp: f32,
    /// Intermediate texture format. Default (HIGH): [`BloomFormat::R11g11b10f`].
    pub format: BloomFormat,
    /// Gaussian mode: resolution of the bright pass and blur. Mip-chain mode: resolution of
    /// the first mip (Quarter: the first downsample reads the input at a stride of 4 and the
    /// half-resolution level is skipped). Default: Half.
    pub resolution: BloomResolution,
    /// Gaussian mode: σ in full-resolution pixels, range [0.5, 32]. The blur runs with
    /// `σ / factor` texels and radius `ceil(3σ / factor)`. Default: 8.
    pub sigma: f32,
    /// Gaussian mode: share each pair of texels in one bilinear tap (`linear_taps`), halving
    /// the taps. Default: true.
    pub tap_sharing: bool,
    /// Mip-chain mode: number of mips, the first at `resolution`, range [2, 8]. Default: 6.
    pub mip_count: u32,
    /// Mip-chain mode: Karis average (`1/(1+luma)` per box) on the first downsample, against
    /// fireflies. It does not conserve the energy of isolated bright pixels. Default: true.
    pub karis_average: bool,
    /// Mip-chain mode: the tent's tap offset in source-mip texels, range [0.25, 4]. Default: 1.
    pub upsample_radius: f32,
}

impl BloomSettings {
    /// Gaussian at quarter resolution, σ = 6 px (11 texels of 1.5-texel σ read by 7 shared
    /// taps): the thesis' look, cheapest.
    pub const LOW: BloomSettings = BloomSettings {
        mode: BloomMode::Gaussian,
        strength: 0.85,
        threshold: 1.0,
        soft_knee: 0.5,
        highlight_clamp: 1000.0,
        format: BloomFormat::Rgba16f,
        resolution: BloomResolution::Quarter,
        sigma: 6.0,
        tap_sharing: true,
        mip_count: 6,
        karis_average: true,
        upsample_radius: 1.0,
    };

    /// The thesis' bloom at its own resolution: Gaussian at half resolution, σ = 8 px (25
    /// texels read by 13 shared taps). Not a preset: it is no more accurate than LOW against
    /// the mip chain's look (whose half-resolution Gaussian it does not share) and costs several
    /// times as much (docs/effects/bloom.md, "Presets").
    pub const THESIS: BloomSettings =
        BloomSettings { resolution: BloomResolution::Half, sigma: 8.0, tap_sharing: true, ..BloomSettings::LOW };
    /// Mip chain of 5 R11G11B10F mips from a quarter of the resolution: HIGH without its
    /// finest level. The first downsample reads the input at a stride of 4 (the same 13 taps,
    /// 2 texels apart, so each reads 6×6 texels of a 4×4 block and its ring).
    pub const MEDIUM: BloomSettings =
        BloomSettings { resolution: BloomResolution::Quarter, mip_count: 5, ..BloomSettings::HIGH };
    /// Mip chain of 6 R11G11B10F mips (LearnOpenGL's) from half resolution, Karis average, no
    /// threshold: ULTRA's levels in half the memory.
    pub const HIGH: BloomSettings = BloomSettings {
        mode: BloomMode::MipChain,
        strength: 0.15,
        threshold: 0.0,
        format: BloomFormat::R11g11b10f,
        mip_count: 6,
        ..BloomSettings::THESIS
    };
    /// HIGH at fp16 precision (RGBA16F mips). It had a 7th mip, which made HIGH and MEDIUM
    /// differ from it by their mip count more than by what they leave out.
    pub const ULTRA: BloomSettings = BloomSettings { format: BloomFormat::Rgba16f, ..BloomSettings::HIGH };

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        let strength_range = match self.mode {
            BloomMode::Gaussian => (0.0, 4.0, "[0, 4] (Gaussian)"),
            BloomMode::MipChain => (0.0, 1.0, "[0, 1] (mip chain)"),
        };
        check("strength", self.strength, strength_range)?;
        check("threshold", self.threshold, (0.0, 100.0, "[0, 100]"))?;
        check("soft_knee", self.soft_knee, (0.0, 1.0, "[0, 1]"))?;
        check("highlight_clamp", self.highlight_clamp, (1.0, 8000.0, "[1, 8000]"))?;
        check("sigma", self.sigma, (0.5, 32.0, "[0.5, 32]"))?;
        check("upsample_radius", self.upsample_radius, (0.25, 4.0, "[0.25, 4]"))?;
        check_setting("bloom", "mip_count", self.mip_count, (2..=8).contains(&self.mip_count), "[2, 8]")
    }
}

impl Default for BloomSettings {
    fn default() -> Self {
        BloomSettings::HIGH
    }
}

fn check(field: &'static str, v: f32, (lo, hi, range): (f32, f32, &'static str)) -> Result<()> {
    // Written so that NaN fails.
    check_setting("bloom", field, v, v >= lo && v <= hi, range)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EffectError;

    #[test]
    fn presets_are_valid_and_default_is_high() {
        for s in [
            BloomSettings::LOW,
            BloomSettings::THESIS,
            BloomSettings::MEDIUM,
            BloomSettings::HIGH,
            BloomSettings::ULTRA,
        ] {
            s.validate().unwrap();
        }
        assert_eq!(BloomSettings::default(), BloomSettings::HIGH);
    }

    #[test]
    fn out_of_range_fields_are_errors() {
        let bad = [
            BloomSettings { strength: 1.5, ..BloomSettings::HIGH },
            BloomSettings { strength: -0.1, ..BloomSettings::LOW },
            BloomSettings { threshold: f32::NAN, ..BloomSettings::LOW },
            BloomSettings { soft_knee: 2.0, ..BloomSettings::LOW },
            BloomSettings { highlight_clamp: 1e5, ..BloomSettings::HIGH },
            BloomSettings { sigma: 0.0, ..BloomSettings::THESIS },
            BloomSettings { mip_count: 1, ..BloomSettings::HIGH },
            BloomSettings { mip_count: 9, ..BloomSettings::HIGH },
            BloomSettings { upsample_radius: f32::INFINITY, ..BloomSettings::HIGH },
        ];
        for s in bad {
            assert!(matches!(s.validate(), Err(EffectError::Setting { .. })), "{s:?}");
        }
        // 1.5 is a fine additive strength.
        BloomSettings { strength: 1.5, ..BloomSettings::LOW }.validate().unwrap();
    }
}
