//! A multisampled HDR target for the lit pass, and its resolve into an [`HdrTarget`] before the
//! post chain: either the plain average of the HDR samples (`glBlitFramebuffer`) or Karis'
//! tone-mapped-weighted average (`hdr/resolve.glsl`). The depth resolves by a blit (one sample,
//! the driver's choice), as the post chain's depth consumers read one depth a pixel.

use glfx_gl::{gl, Context, DebugGroup, Framebuffer, Shader, Texture2D};

use super::{HdrFormat, HdrTarget, DEPTH_FORMAT};
use crate::common::FullscreenTriangle;
use crate::error::Result;

/// How the samples become one pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MsaaResolve {
    /// The mean of the HDR samples (a framebuffer blit).
    Hdr,
    /// Each sample weighted by `1 / (1 + exposure · max(r, g, b))`: the mean taken closer to
    /// tone-mapped space (Karis).
    Tonemapped,
}

/// The multisampled colour + depth target.
pub struct MsaaTarget {
    ctx: Context,
    size: (u32, u32),
    samples: u32,
    format: HdrFormat,
    fb: Framebuffer,
    resolve: Option<(Shader, FullscreenTriangle)>,
}

impl MsaaTarget {
    /// A `size` target of `samples` (2, 4 or 8) samples a pixel; more than the driver allows is
    /// an error naming its limit.
    pub fn new(ctx: &Context, size: (u32, u32), format: HdrFormat, samples: u32) -> Result<MsaaTarget> {
        let _state = ctx.guard();
        let fb = Self::allocate(ctx, size, format, samples)?;
        Ok(MsaaTarget { ctx: ctx.clone(), size, samples, format, fb, resolve: None })
    }

    fn allocate(ctx: &Context, size: (u32, u32), format: HdrFormat, samples: u32) -> Result<Framebuffer> {
        let (w, h) = (size.0.max(1), size.1.max(1));
        let color = Texture2D::multisample(ctx, w, h, format.texture_format(), samples, "msaa-color")?;
        let depth = Texture2D::multisample(ctx, w, h, DEPTH_FORMAT, samples, "msaa-depth")?;
        Ok(Framebuffer::new(ctx, vec![color], Some(depth), "msaa")?)
    }

    /// Reallocates for a new size (nothing happens when it is unchanged).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        let _state = self.ctx.guard();
        if size != self.size {
            self.fb = Self::allocate(&self.ctx, size, self.format, self.samples)?;
            self.size = size;
        }
        Ok(())
    }

    /// The most samples the context allows for this target (colour and depth alike).
    pub fn max_samples(ctx: &Context) -> u32 {
        let _state = ctx.guard();
        let (mut color, mut depth) = (0, 0);
        unsafe {
            gl::GetIntegerv(gl::MAX_COLOR_TEXTURE_SAMPLES, &mut color);
            gl::GetIntegerv(gl::MAX_DEPTH_TEXTURE_SAMPLES, &mut depth);
        }
        color.min(depth).max(1) as u32
    }

    /// Samples a pixel, as asked for.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Samples a pixel as the driver allocated them (llvmpipe gives 4 for 2).
    pub fn allocated_samples(&self) -> u32 {
        self.fb.color(0).samples()
    }

    /// The multisampled framebuffer to draw the scene into.
    pub fn framebuffer(&self) -> &Framebuffer {
        &self.fb
    }

    /// Clears colour to `rgba` and depth to 1.
    pub fn clear_to(&self, rgba: [f32; 4]) {
        let _state = self.ctx.guard();
        self.fb.clear(rgba);
    }

    /// Resolves colour (by `mode`; `exposure` is the tone mapper's) and depth into `into`, of
    /// the same size.
    pub fn resolve(&mut self, into: &HdrTarget, mode: MsaaResolve, exposure: f32) -> Result<()> {
        let _state = self.ctx.guard();
        let _group = DebugGroup::new("msaa-resolve");
        let (w, h) = (self.size.0.max(1) as i32, self.size.1.max(1) as i32);
        let dst = into.framebuffer().id();
        let mut mask = gl::DEPTH_BUFFER_BIT;
        if mode == MsaaResolve::Hdr {
            mask |= gl::COLOR_BUFFER_BIT;
        } else {
            if self.resolve.is_none() {
                let defines = [("SAMPLES", self.fb.color(0).samples().to_string())];
                let shader = crate::shader(&self.ctx, "hdr/resolve.glsl", &defines)?;
                self.resolve = Some((shader, FullscreenTriangle::new(&self.ctx)));
            }
            let (shader, tri) = self.resolve.as_ref().expect("made above");
            let p = shader.bind();
            self.fb.color(0).bind(0);
            p.set_i32("u_input", 0);
            p.set_f32("u_exposure", exposure.max(0.0));
            tri.draw_to(into.framebuffer());
        }
        unsafe {
            gl::BindFramebuffer(gl::READ_FRAMEBUFFER, self.fb.id());
            gl::BindFramebuffer(gl::DRAW_FRAMEBUFFER, dst);
            gl::BlitFramebuffer(0, 0, w, h, 0, 0, w, h, mask, gl::NEAREST);
        }
        Ok(())
    }
}
