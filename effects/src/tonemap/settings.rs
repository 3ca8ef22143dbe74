//! Settings of the tone-mapping pass: operator, exposure, display encode, auto exposure and the
//! NaN/Inf debug view, with named presets.

use crate::error::Result;

/// Smallest allowed [`TonemapSettings::exposure`].
pub const MIN_EXPOSURE: f32 = 1e-4;
/// Largest allowed [`TonemapSettings::exposure`].
pub const MAX_EXPOSURE: f32 = 1e4;

/// The curve that maps exposed HDR colour `c = exposure * hdr` to [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Operator {
    /// The thesis's exponential curve `1 - exp(-c)` (thesis eq. 1).
    Exposure,
    /// The thesis's Reinhard curve `c / (c + 1)` (thesis eq. 2), per channel.
    Reinhard,
    /// Narkowicz's ACES fit `c(2.51c + 0.03) / (c(2.43c + 0.59) + 0.14)`, clamped to [0, 1].
    Aces,
    /// AgX: inset matrix, log2 encoding over [-12.47, 4.03] EV, Wrensch's 6th-order polynomial
    /// of the base contrast curve, outset matrix, 2.2 linearisation.
    AgX,
    /// Khronos PBR Neutral (the specification's formula, exactly).
    Neutral,
    /// No curve: `clamp(c, 0, 1)`.
    None,
}

impl Operator {
    /// Every operator, in declaration order.
    pub const ALL: [Operator; 6] =
        [Operator::Exposure, Operator::Reinhard, Operator::Aces, Operator::AgX, Operator::Neutral, Operator::None];

    /// The `#define` that selects this operator in `tonemap/operators.glsl`.
    pub fn define(self) -> &'static str {
        match self {
            Operator::Exposure => "OP_EXPOSURE",
            Operator::Reinhard => "OP_REINHARD",
            Operator::Aces => "OP_ACES",
            Operator::AgX => "OP_AGX",
            Operator::Neutral => "OP_NEUTRAL",
            Operator::None => "OP_NONE",
        }
    }
}

/// The display encode applied after the operator, into a UNORM (RGBA8) target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Encode {
    /// The exact piecewise sRGB curve (IEC 61966-2-1), computed in the shader. Default.
    Srgb,
    /// `pow(x, 1/g)` with the thesis's adjustable gamma `g` (thesis eq. 3). Range 1..=3,
    /// thesis default 2.2.
    Gamma(f32),
}

impl Encode {
    /// The gamma `g` of a `pow(x, 1/g)` encode, `None` for exact sRGB (a pass decoding the
    /// tone-mapped image picks its `ENCODE_GAMMA` variant by it).
    pub fn gamma(self) -> Option<f32> {
        match self {
            Encode::Srgb => None,
            Encode::Gamma(g) => Some(g),
        }
    }
}

/// What the pass shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// The tone-mapped, encoded image. Default.
    Tonemapped,
    /// Debug view of the input: NaN pixels magenta, ±Inf cyan, finite values above the fp16
    /// maximum (65504) yellow, every other pixel the encoded luminance of its tone-mapped colour
    /// in grey. Colours are [`crate::tonemap::curves::DEBUG_NAN`] and its siblings.
    NanInf,
}

/// Automatic exposure: the geometric mean of the input's luminance (average of log2 luminance
/// through a mip chain) is adapted over time, and the exposure becomes
/// `exposure * key / adapted_luminance`.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoExposureSettings {
    /// The luminance the scene's average is mapped to ("key", middle grey). Default 0.18,
    /// range 0.01..=1.
    pub key: f32,
    /// Adaptation speed in 1/s: each frame moves log2 of the adapted luminance by
    /// `1 - exp(-dt * speed)` of the way to the measured one. Default 1.5, range 0.01..=100.
    pub speed: f32,
    /// Darkest luminance measured (per pixel, and so the highest exposure `key / min`).
    /// Default 1e-3, range 1e-6..`max_luminance`.
    pub min_luminance: f32,
    /// Brightest luminance measured. Default 1e4, range `min_luminance`..=65504.
    pub max_luminance: f32,
}

impl AutoExposureSettings {
    /// Key 0.18, speed 1.5/s, luminance 1e-3..1e4.
    pub const DEFAULT: AutoExposureSettings =
        AutoExposureSettings { key: 0.18, speed: 1.5, min_luminance: 1e-3, max_luminance: 1e4 };
}

impl Default for AutoExposureSettings {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Settings of [`crate::tonemap::Tonemap`].
#[derive(Clone, Debug, PartialEq)]
pub struct TonemapSettings {
    /// The curve. Default [`Operator::Aces`].
    pub operator: Operator,
    /// Exposure multiplier applied before the curve (with auto exposure: a compensation factor
    /// on top of it). Default 1.0, range 1e-4..=1e4.
    pub exposure: f32,
    /// The display encode. Default [`Encode::Srgb`].
    pub encode: Encode,
    /// Auto exposure; `None` (default) costs no pass.
    pub auto_exposure: Option<AutoExposureSettings>,
    /// The view. Default [`View::Tonemapped`].
    pub view: View,
}

impl TonemapSettings {
    /// The thesis's final pass: `1 - exp(-c)` with exposure 1, then `pow(x, 1/2.2)`.
    pub const THESIS: TonemapSettings = TonemapSettings {
        operator: Operator::Exposure,
        exposure: 1.0,
        encode: Encode::Gamma(2.2),
        auto_exposure: None,
        view: View::Tonemapped,
    };
    /// The thesis's other operator: Reinhard `c / (c + 1)`, then `pow(x, 1/2.2)`.
    pub const THESIS_REINHARD: TonemapSettings = TonemapSettings { operator: Operator::Reinhard, ..Self::THESIS };
    /// ACES (Narkowicz fit) with the exact sRGB encode. The default.
    pub const FILMIC: TonemapSettings =
        TonemapSettings { operator: Operator::Aces, encode: Encode::Srgb, ..Self::THESIS };
    /// AgX with the exact sRGB encode.
    pub const AGX: TonemapSettings = TonemapSettings { operator: Operator::AgX, ..Self::FILMIC };
    /// Khronos PBR Neutral with the exact sRGB encode (true-to-albedo product shots).
    pub const NEUTRAL: TonemapSettings = TonemapSettings { operator: Operator::Neutral, ..Self::FILMIC };
    /// [`TonemapSettings::FILMIC`] with auto exposure ([`AutoExposureSettings::DEFAULT`]).
    pub const AUTO: TonemapSettings =
        TonemapSettings { auto_exposure: Some(AutoExposureSettings::DEFAULT), ..Self::FILMIC };

    /// Every named preset, with its name.
    pub const PRESETS: [(&'static str, TonemapSettings); 6] = [
        ("THESIS", Self::THESIS),
        ("THESIS_REINHARD", Self::THESIS_REINHARD),
        ("FILMIC", Self::FILMIC),
        ("AGX", Self::AGX),
        ("NEUTRAL", Self::NEUTRAL),
        ("AUTO", Self::AUTO),
    ];

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<()> {
        check("exposure", self.exposure, MIN_EXPOSURE, MAX_EXPOSURE, "1e-4..=1e4")?;
        if let Encode::Gamma(g) = self.encode {
            check("encode.gamma", g, 1.0, 3.0, "1..=3")?;
        }
        if let Some(a) = &self.auto_exposure {
            check("auto_exposure.key", a.key, 0.01, 1.0, "0.01..=1")?;
            check("auto_exposure.speed", a.speed, 0.01, 100.0, "0.01..=100")?;
            check("auto_exposure.min_luminance", a.min_luminance, 1e-6, 65504.0, "1e-6..max_luminance")?;
            check(
                "auto_exposure.max_luminance",
                a.max_luminance,
                a.min_luminance * 1.0001,
                65504.0,
                "min_luminance..=65504",
            )?;
        }
        Ok(())
    }
}

impl Default for TonemapSettings {
    fn default() -> Self {
        Self::FILMIC
    }
}

fn check(field: &'static str, v: f32, lo: f32, hi: f32, range: &'static str) -> Result<()> {
    crate::error::check_setting("tonemap", field, v, v.is_finite() && (lo..=hi).contains(&v), range)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::EffectError;

    #[test]
    fn presets_are_valid_and_out_of_range_values_are_errors() {
        for (_, s) in TonemapSettings::PRESETS {
            s.validate().unwrap();
        }
        assert_eq!(TonemapSettings::default(), TonemapSettings::FILMIC);
        let bad = [
            TonemapSettings { exposure: 0.0, ..TonemapSettings::FILMIC },
            TonemapSettings { exposure: 2e4, ..TonemapSettings::FILMIC },
            TonemapSettings { exposure: f32::NAN, ..TonemapSettings::FILMIC },
            TonemapSettings { encode: Encode::Gamma(0.5), ..TonemapSettings::FILMIC },
            TonemapSettings { encode: Encode::Gamma(f32::INFINITY), ..TonemapSettings::FILMIC },
            TonemapSettings {
                auto_exposure: Some(AutoExposureSettings { speed: 0.0, ..AutoExposureSettings::DEFAULT }),
                ..TonemapSettings::FILMIC
            },
            TonemapSettings {
                auto_exposure: Some(AutoExposureSettings {
                    min_luminance: 10.0,
                    max_luminance: 1.0,
                    ..AutoExposureSettings::DEFAULT
                }),
                ..TonemapSettings::FILMIC
            },
        ];
        for s in bad {
            assert!(matches!(s.validate(), Err(EffectError::Setting { .. })), "{s:?} accepted");
        }
    }
}
