//! The Gaussian mode: bright pass at reduced resolution, then a separable Gaussian (two passes).

use glfx_gl::{DebugGroup, Framebuffer, Shader, Texture2D, TextureFormat};

use super::kernels::{gaussian_radius, gaussian_weights, integer_taps, linear_taps, threshold_params};
use super::settings::BloomSettings;
use crate::common::FullscreenTriangle;
use crate::Result;
use glfx_gl::Context;

/// The reduced-resolution targets.
struct Targets {
    bright: Framebuffer,
    horizontal: Framebuffer,
    blurred: Framebuffer,
}

/// Programs, taps and targets of the Gaussian mode.
pub(super) struct GaussianBloom {
    prefilter: Shader,
    blur: Shader,
    offsets: Vec<f32>,
    weights: Vec<f32>,
    factor: u32,
    format: TextureFormat,
    threshold: [f32; 4],
    highlight: f32,
    targets: Option<Targets>,
}

/// The blur's taps for `s`: σ and radius in reduced-resolution texels, then integer or shared taps.
pub(super) fn taps_for(s: &BloomSettings) -> (Vec<f32>, Vec<f32>) {
    let sigma = s.sigma / s.resolution.factor() as f32;
    let weights = gaussian_weights(sigma, gaussian_radius(sigma));
    if s.tap_sharing {
        linear_taps(&weights)
    } else {
        integer_taps(&weights)
    }
}

impl GaussianBloom {
    pub(super) fn new(ctx: &Context, s: &BloomSettings) -> Result<GaussianBloom> {
        let factor = s.resolution.factor();
        let mut defines = vec![("FACTOR", factor.to_string())];
        if s.threshold > 0.0 {
            defines.push(("THRESHOLD", String::new()));
        }
        let prefilter = crate::shader(ctx, "bloom/prefilter.glsl", &defines)?;
        let (offsets, weights) = taps_for(s);
        let blur = crate::shader(ctx, "bloom/blur.glsl", &[("TAPS", offsets.len().to_string())])?;
        Ok(GaussianBloom {
            prefilter,
            blur,
            offsets,
            weights,
            factor,
            format: s.format.texture_format(),
            threshold: threshold_params(s.threshold, s.soft_knee),
            highlight: s.highlight_clamp,
            targets: None,
        })
    }

    /// (Re)creates the targets for an input of `size` (none for a zero size).
    pub(super) fn resize(&mut self, ctx: &Context, size: (u32, u32)) -> Result<()> {
        self.targets = None;
        if size.0 == 0 || size.1 == 0 {
            return Ok(());
        }
        let (w, h) = ((size.0 / self.factor).max(1), (size.1 / self.factor).max(1));
        let fb = |label: &str| -> Result<Framebuffer> { Ok(Framebuffer::color_target(ctx, w, h, self.format, label)?) };
        self.targets = Some(Targets {
            bright: fb("bloom-bright")?,
            horizontal: fb("bloom-blur-h")?,
            blurred: fb("bloom-blurred")?,
        });
        Ok(())
    }

    /// Runs the three passes and returns the blurred bloom.
    pub(super) fn run(&self, input: &Texture2D, tri: &FullscreenTriangle) -> Option<&Texture2D> {
        let t = self.targets.as_ref()?;
        {
            let _g = DebugGroup::new("bloom/bright-pass");
            let p = self.prefilter.bind();
            p.set_i32("u_input", 0);
            p.set_f32("u_highlight", self.highlight);
            p.set_vec4("u_threshold", self.threshold.into());
            input.bind(0);
            tri.draw_to(&t.bright);
        }
        let (w, h) = t.bright.size();
        self.blur_pass("bloom/blur-h", t.bright.color(0), &t.horizontal, [1.0 / w as f32, 0.0], tri);
        self.blur_pass("bloom/blur-v", t.horizontal.color(0), &t.blurred, [0.0, 1.0 / h as f32], tri);
        Some(t.blurred.color(0))
    }

    fn blur_pass(&self, name: &str, src: &Texture2D, dst: &Framebuffer, step: [f32; 2], tri: &FullscreenTriangle) {
        let _g = DebugGroup::new(name);
        let p = self.blur.bind();
        p.set_i32("u_source", 0);
        p.set_vec2("u_step", step.into());
        p.set_f32_array("u_offsets[0]", &self.offsets);
        p.set_f32_array("u_weights[0]", &self.weights);
        src.bind(0);
        tri.draw_to(dst);
    }

    pub(super) fn bright(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.bright.color(0))
    }

    pub(super) fn bloom(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.blurred.color(0))
    }

    /// Number of bilinear taps per blur pass.
    pub(super) fn taps(&self) -> usize {
        self.offsets.len()
    }
}
