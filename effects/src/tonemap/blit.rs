//! A plain full-screen copy pass: the cost floor of any post effect.

use glfx_gl::{Context, DebugGroup, Framebuffer, Shader, Texture2D};

use crate::common::FullscreenTriangle;
use crate::error::Result;

/// Draws `input` into a framebuffer with one bilinear full-screen triangle (NaN becomes 0 and
/// values are clamped to ±65504). Its cost is the unit in which the docs give every effect's
/// relative cost.
pub struct Blit {
    shader: Shader,
    tri: FullscreenTriangle,
}

impl Blit {
    /// Compiles the copy program.
    pub fn new(ctx: &Context) -> Result<Blit> {
        let _state = ctx.guard();
        Ok(Blit { shader: crate::shader(ctx, "tonemap/copy.glsl", &[])?, tri: FullscreenTriangle::new(ctx) })
    }

    /// Copies `input` over the whole of `output` (stretched when the sizes differ).
    pub fn copy(&self, input: &Texture2D, output: &Framebuffer) {
        let _state = input.context().guard();
        let _group = DebugGroup::new("copy");
        let p = self.shader.bind();
        p.set_i32("u_input", 0);
        input.bind(0);
        self.tri.draw_to(output);
    }
}
