//! # Bloom
//!
//! Two techniques behind one [`Bloom`] effect, picked by [`BloomSettings::mode`]:
//!
//! - **Gaussian** (the thesis', as in LearnOpenGL's "Bloom"): a bright pass at half or quarter
//!   resolution with a threshold and a quadratic soft knee (Unity's / Bevy's curve, see
//!   [`kernels::knee_response`]); a separable Gaussian whose weights come from σ
//!   ([`kernels::gaussian_weights`]), optionally read with bilinear tap sharing
//!   ([`kernels::linear_taps`]); an additive composite `output = input + strength · bloom`.
//! - **Mip chain** (Jimenez 2014, "Next Generation Post Processing in Call of Duty: Advanced
//!   Warfare"; LearnOpenGL "Physically Based Bloom"; Bevy): `mip_count` mips from half
//!   resolution down, each made by the 13-tap downsample (centre box 0.5, four corner boxes
//!   0.125, [`kernels::DOWNSAMPLE_BOXES`]) with Karis' `1/(1+luma)` box average on the first
//!   downsample only; then a 3×3 tent upsample ([`kernels::TENT`]) added into each larger mip;
//!   the bloom is the mean of the levels (`sum / mip_count`), so it carries the input's energy,
//!   and the composite is energy conserving: `output = mix(input, bloom, strength)`.
//!
//! **NaN/Inf guard** (Unity Graphics #1562: one bad pixel blurred into a black or white box): the
//! first pass of either mode reads every input texel with `texelFetch` and sanitizes it (NaN → 0
//! by a bit test, then clamp to `[0, highlight_clamp]`, so +Inf → the clamp) before any
//! averaging, the way Bevy clamps its first downsample and Filament clamps highlights (1000).
//! `highlight_clamp ≤ 8000` keeps 8 accumulated mips under the fp16 maximum (65,504) and the
//! R11G11B10F maximum (65,024). The standalone composite ([`Bloom::apply`]) is the post chain's
//! fold with bloom as its one layer ([`crate::tonemap::LayerFold`]): it sanitizes the input texel
//! and clamps the output to `[0, 65504]`.
//!
//! The pure math lives in [`kernels`] with CPU unit tests; the passes are in `gaussian.rs` and
//! `chain.rs`; the GLSL in this folder. See `docs/effects/bloom.md` for measured error and cost.

pub mod kernels;
mod settings;
mod stage;

mod chain;
mod gaussian;

pub use settings::{BloomFormat, BloomMode, BloomResolution, BloomSettings};

use glfx_gl::{Context, DebugGroup, Framebuffer, Texture2D};

use crate::common::FullscreenTriangle;
use crate::tonemap::{Layer, LayerFold, LayerOp, Layers};
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("bloom/common.glsl", include_str!("common.glsl")),
    ("bloom/prefilter.glsl", include_str!("prefilter.glsl")),
    ("bloom/blur.glsl", include_str!("blur.glsl")),
    ("bloom/downsample.glsl", include_str!("downsample.glsl")),
    ("bloom/upsample.glsl", include_str!("upsample.glsl")),
];

enum Pipeline {
    Gaussian(Box<gaussian::GaussianBloom>),
    MipChain(Box<chain::MipChain>),
}

/// The bloom effect. Owns its programs and reduced-resolution targets.
pub struct Bloom {
    ctx: Context,
    size: (u32, u32),
    settings: BloomSettings,
    tri: FullscreenTriangle,
    /// The standalone composite: the chain's fold with this one layer.
    fold: LayerFold,
    pipeline: Pipeline,
}

impl Bloom {
    /// Builds the programs and the targets for an input of `size`. Invalid settings give
    /// [`crate::EffectError::Setting`]; a zero dimension gives an effect that does nothing until
    /// resized.
    pub fn new(ctx: &Context, size: (u32, u32), settings: BloomSettings) -> Result<Bloom> {
        let _state = ctx.guard();
        settings.validate()?;
        let pipeline = build(ctx, &settings)?;
        let (tri, fold) = (FullscreenTriangle::new(ctx), LayerFold::new(ctx)?);
        let mut bloom = Bloom { ctx: ctx.clone(), size: (0, 0), settings, tri, fold, pipeline };
        bloom.resize(size)?;
        Ok(bloom)
    }

    /// Re-creates the targets for a new input size (zero → no targets, `apply` does nothing).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        let _state = self.ctx.guard();
        self.size = size;
        match &mut self.pipeline {
            Pipeline::Gaussian(g) => g.resize(&self.ctx, size),
            Pipeline::MipChain(c) => c.resize(&self.ctx, size),
        }
    }

    /// Writes `input` with bloom into `output` (see the module doc for each mode's composite).
    /// `input` should have the size given to `new`/`resize`; `output` must not own `input`.
    /// Does nothing while the size has a zero dimension.
    pub fn apply(&mut self, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        let _g = DebugGroup::new("bloom");
        let op = self.blend();
        let bloom = match &self.pipeline {
            Pipeline::Gaussian(g) => g.run(input, &self.tri),
            Pipeline::MipChain(c) => c.run(input, &self.tri),
        };
        let Some(texture) = bloom else { return Ok(()) };
        self.fold.apply(input, &Layers::new([Layer { texture, op }])?, output)
    }

    /// Computes the bloom of `input` without compositing it: the reduced-resolution texture
    /// [`Bloom::bloom_texture`] returns, to be blended by [`Bloom::blend`] (the post chain does
    /// that inside its tone-mapping pass). `None` at a zero size.
    pub fn render(&mut self, input: &Texture2D) -> Option<&Texture2D> {
        let _state = self.ctx.guard();
        let _g = DebugGroup::new("bloom");
        self.bloom_pass(input)
    }

    fn bloom_pass(&self, input: &Texture2D) -> Option<&Texture2D> {
        match &self.pipeline {
            Pipeline::Gaussian(g) => g.run(input, &self.tri),
            Pipeline::MipChain(c) => c.run(input, &self.tri),
        }
    }

    /// How [`Bloom::render`]'s texture combines with the input, as a tone-mapping layer: added
    /// with the strength (Gaussian) or mixed by it (mip chain).
    pub fn blend(&self) -> LayerOp {
        match self.settings.mode {
            BloomMode::Gaussian => LayerOp::Add(self.settings.strength),
            BloomMode::MipChain => LayerOp::Mix(self.settings.strength),
        }
    }

    /// Changes only the strength (a uniform: nothing is rebuilt). Validated like every setting.
    pub fn set_strength(&mut self, strength: f32) -> Result<()> {
        let s = BloomSettings { strength, ..self.settings.clone() };
        s.validate()?;
        self.settings = s;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &BloomSettings {
        &self.settings
    }

    /// Validates and applies new settings, rebuilding programs and targets (only the strength
    /// changed: a uniform, nothing is rebuilt). On error the old settings stay.
    pub fn set_settings(&mut self, settings: BloomSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        if (BloomSettings { strength: settings.strength, ..self.settings.clone() }) == settings {
            self.settings = settings;
            return Ok(());
        }
        self.pipeline = build(&self.ctx, &settings)?;
        self.settings = settings;
        self.resize(self.size)
    }

    /// The input size the targets are made for.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The bright pass (Gaussian mode) or the first mip (mip chain: thresholded, Karis-averaged
    /// half-resolution downsample), for the debug overlay. `None` at a zero size.
    pub fn bright_texture(&self) -> Option<&Texture2D> {
        match &self.pipeline {
            Pipeline::Gaussian(g) => g.bright(),
            Pipeline::MipChain(c) => c.bright(),
        }
    }

    /// The bloom before the composite (blurred bright pass, or the mean of the chain's levels)
    /// at reduced resolution. `None` at a zero size.
    pub fn bloom_texture(&self) -> Option<&Texture2D> {
        match &self.pipeline {
            Pipeline::Gaussian(g) => g.bloom(),
            Pipeline::MipChain(c) => c.bloom(),
        }
    }

    /// The chain's mips, largest first (mip chain mode; empty otherwise or at a zero size).
    /// After `apply`, mips `1..n-1` hold the accumulated upsample and the last one its downsample.
    pub fn mip_textures(&self) -> Vec<&Texture2D> {
        match &self.pipeline {
            Pipeline::Gaussian(_) => Vec::new(),
            Pipeline::MipChain(c) => c.mips(),
        }
    }

    /// Bilinear taps per blur pass in Gaussian mode (0 in mip-chain mode).
    pub fn blur_taps(&self) -> usize {
        match &self.pipeline {
            Pipeline::Gaussian(g) => g.taps(),
            Pipeline::MipChain(_) => 0,
        }
    }
}

fn build(ctx: &Context, s: &BloomSettings) -> Result<Pipeline> {
    Ok(match s.mode {
        BloomMode::Gaussian => Pipeline::Gaussian(Box::new(gaussian::GaussianBloom::new(ctx, s)?)),
        BloomMode::MipChain => Pipeline::MipChain(Box::new(chain::MipChain::new(ctx, s)?)),
    })
}
