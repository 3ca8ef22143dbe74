//! The mip-chain mode: 13-tap downsamples from the input to `mip_count` mips (half resolution
//! first), then tent upsamples added back up the chain, ending in a half-resolution bloom texture.

use glfx_gl::{gl, Context, DebugGroup, Framebuffer, Sampler, Shader, Texture2D, TextureFormat, VertexArray};

use super::kernels::threshold_params;
use super::settings::BloomSettings;
use crate::common::FullscreenTriangle;
use crate::Result;

struct Targets {
    /// Mip `k` is `size >> (k + 1)` (at least 1). After a frame, mips `1..n-1` hold the
    /// accumulated upsample, mip 0 the first downsample (the bright pass).
    mips: Vec<Framebuffer>,
    /// `(mip 0 + tent(accumulated mip 1)) / mip_count`, at mip 0's size.
    bloom: Framebuffer,
}

/// Programs and targets of the mip-chain mode.
pub(super) struct MipChain {
    first: Shader,
    down: Shader,
    up: Shader,
    last_up: Shader,
    /// The first downsample gathers its input unfiltered and clamped to the edge, whatever the
    /// input texture's own wrap mode.
    raw: Sampler,
    vao: VertexArray,
    mip_count: u32,
    /// Mip k is the input's size >> (k + first_shift): 1 (half) or 2 (quarter resolution).
    first_shift: u32,
    format: TextureFormat,
    radius: f32,
    threshold: [f32; 4],
    highlight: f32,
    targets: Option<Targets>,
}

impl MipChain {
    pub(super) fn new(ctx: &Context, s: &BloomSettings) -> Result<MipChain> {
        let stride = s.resolution.factor();
        let mut first_defines = vec![("FIRST", String::new()), ("FIRST_STRIDE", stride.to_string())];
        if s.karis_average {
            first_defines.push(("KARIS", String::new()));
        }
        if s.threshold > 0.0 {
            first_defines.push(("THRESHOLD", String::new()));
        }
        // A tent one texel wide is four bilinear taps (upsample.glsl), any other nine.
        let up_defines = if s.upsample_radius == 1.0 { vec![("TENT_TEXELS", String::new())] } else { Vec::new() };
        Ok(MipChain {
            first: crate::shader(ctx, "bloom/downsample.glsl", &first_defines)?,
            down: crate::shader(ctx, "bloom/downsample.glsl", &[])?,
            up: crate::shader(ctx, "bloom/upsample.glsl", &up_defines)?,
            last_up: crate::shader(ctx, "bloom/upsample.glsl", &[up_defines.as_slice(), &[("FINAL", String::new())]].concat())?,
            raw: Sampler::raw(ctx),
            vao: VertexArray::new(ctx, "bloom-upsample-triangle"),
            mip_count: s.mip_count,
            first_shift: stride.trailing_zeros(),
            format: s.format.texture_format(),
            radius: s.upsample_radius,
            threshold: threshold_params(s.threshold, s.soft_knee),
            highlight: s.highlight_clamp,
            targets: None,
        })
    }

    pub(super) fn resize(&mut self, ctx: &Context, size: (u32, u32)) -> Result<()> {
        self.targets = None;
        if size.0 == 0 || size.1 == 0 {
            return Ok(());
        }
        let fb = |w: u32, h: u32, label: String| -> Result<Framebuffer> {
            Ok(Framebuffer::color_target(ctx, w, h, self.format, &label)?)
        };
        let mut mips = Vec::new();
        for k in 0..self.mip_count {
            let shift = k + self.first_shift;
            let (w, h) = ((size.0 >> shift).max(1), (size.1 >> shift).max(1));
            mips.push(fb(w, h, format!("bloom-mip{k}"))?);
        }
        let (w, h) = mips[0].size();
        let bloom = fb(w, h, "bloom-result".into())?;
        self.targets = Some(Targets { mips, bloom });
        Ok(())
    }

    /// Runs the chain and returns the bloom texture.
    pub(super) fn run(&self, input: &Texture2D, tri: &FullscreenTriangle) -> Option<&Texture2D> {
        let t = self.targets.as_ref()?;
        self.downsample_all(t, input, tri);
        let n = t.mips.len();
        for k in (2..n).rev() {
            let _g = DebugGroup::new(&format!("bloom/upsample{k}"));
            let p = self.up.bind();
            self.set_up_uniforms(&p, t.mips[k].color(0), &t.mips[k - 1]);
            t.mips[k].color(0).bind(0);
            self.draw_additive(&t.mips[k - 1]);
        }
        {
            let _g = DebugGroup::new("bloom/upsample1");
            let p = self.last_up.bind();
            self.set_up_uniforms(&p, t.mips[1].color(0), &t.bloom);
            p.set_i32("u_base", 1);
            p.set_f32("u_scale", 1.0 / n as f32);
            t.mips[1].color(0).bind(0);
            t.mips[0].color(0).bind(1);
            tri.draw_to(&t.bloom);
        }
        Some(t.bloom.color(0))
    }

    fn downsample_all(&self, t: &Targets, input: &Texture2D, tri: &FullscreenTriangle) {
        for (k, dst) in t.mips.iter().enumerate() {
            let _g = DebugGroup::new(&format!("bloom/downsample{k}"));
            let p = if k == 0 { self.first.bind() } else { self.down.bind() };
            p.set_i32("u_source", 0);
            p.set_f32("u_highlight", self.highlight);
            p.set_vec4("u_threshold", self.threshold.into());
            let (w, h) = dst.size();
            p.set_vec2("u_target_texel", [1.0 / w as f32, 1.0 / h as f32].into());
            if k == 0 {
                input.bind(0);
                self.raw.bind(0);
            } else {
                t.mips[k - 1].color(0).bind(0);
            }
            tri.draw_to(dst);
        }
    }

    fn set_up_uniforms(&self, p: &glfx_gl::Program, src: &Texture2D, dst: &Framebuffer) {
        let (sw, sh) = src.size();
        let (w, h) = dst.size();
        p.set_i32("u_source", 0);
        p.set_vec2("u_radius", [self.radius / sw as f32, self.radius / sh as f32].into());
        p.set_vec2("u_target_texel", [1.0 / w as f32, 1.0 / h as f32].into());
    }

    /// Draws the full-screen triangle into `dst` with `dst += src` blending.
    fn draw_additive(&self, dst: &Framebuffer) {
        dst.bind();
        self.vao.bind();
        unsafe {
            gl::Disable(gl::DEPTH_TEST);
            gl::Disable(gl::CULL_FACE);
            gl::Enable(gl::BLEND);
            gl::BlendEquation(gl::FUNC_ADD);
            gl::BlendFunc(gl::ONE, gl::ONE);
            gl::DrawArrays(gl::TRIANGLES, 0, 3);
            gl::Disable(gl::BLEND);
        }
    }

    pub(super) fn bright(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.mips[0].color(0))
    }

    pub(super) fn bloom(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.bloom.color(0))
    }

    pub(super) fn mips(&self) -> Vec<&Texture2D> {
        self.targets.as_ref().map(|t| t.mips.iter().map(|f| f.color(0)).collect()).unwrap_or_default()
    }
}
