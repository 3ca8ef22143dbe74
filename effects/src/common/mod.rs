//! Pieces shared by the effects: the full-screen triangle, colour helpers and the BRDF GLSL.
//!
//! GLSL in this folder (`common/*.glsl`) is included by the effects' shaders:
//! - `fullscreen.glsl`: the vertex stage of a full-screen triangle from `gl_VertexID`;
//! - `color.glsl`: sRGB transfer functions, luminance, the fp16 clamp;
//! - `brdf.glsl`: GGX, height-correlated Smith visibility, Schlick Fresnel, Karis falloff.

pub mod sun;

use glfx_gl::{Context, Framebuffer, VertexArray};

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("common/fullscreen.glsl", include_str!("fullscreen.glsl")),
    ("common/color.glsl", include_str!("color.glsl")),
    ("common/brdf.glsl", include_str!("brdf.glsl")),
    ("common/object.glsl", include_str!("object.glsl")),
];

/// Draws a full-screen triangle (no vertex buffer: positions come from `gl_VertexID`).
pub struct FullscreenTriangle {
    vao: VertexArray,
}

impl FullscreenTriangle {
    /// Creates the empty VAO the draw needs.
    pub fn new(ctx: &Context) -> FullscreenTriangle {
        FullscreenTriangle { vao: VertexArray::new(ctx, "fullscreen-triangle") }
    }

    /// Binds `target` (full viewport) and draws with the bound program, depth test and blending
    /// off.
    pub fn draw_to(&self, target: &Framebuffer) {
        target.bind();
        self.draw();
    }

    /// Draws into whatever framebuffer and viewport are bound.
    pub fn draw(&self) {
        self.vao.bind();
        unsafe {
            gl::Disable(gl::DEPTH_TEST);
            gl::Disable(gl::BLEND);
            gl::Disable(gl::CULL_FACE);
            gl::DrawArrays(gl::TRIANGLES, 0, 3);
        }
    }
}

use glfx_gl::gl;
