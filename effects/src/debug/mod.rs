//! Debug views, as in the thesis: the vertex parameters as colours, the normal/tangent/bitangent
//! vectors as lines (a geometry shader), intermediate framebuffers in screen rectangles, and a
//! bitmap-font text overlay for timings and statistics.
//!
//! A TBN frame drawn here must look orthonormal: blue (N), red (T) and green (B) at right
//! angles, B following increasing v.

pub mod text;

use glam::Mat4;
use glfx_gl::{gl, Context, Sampler, Shader, Texture2D};

pub use text::TextOverlay;

use crate::common::FullscreenTriangle;
use crate::scene::GpuScene;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("debug/vertex_view.glsl", include_str!("vertex_view.glsl")),
    ("debug/tbn_lines.glsl", include_str!("tbn_lines.glsl")),
    ("debug/overlay.glsl", include_str!("overlay.glsl")),
    ("debug/text.glsl", include_str!("text.glsl")),
];

/// What the vertex view shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexAttribute {
    /// World normals as `n * 0.5 + 0.5`.
    Normal,
    /// World tangents.
    Tangent,
    /// World bitangents `w · cross(N, T)`.
    Bitangent,
    /// `fract(uv)` in red/green.
    Uv,
}

impl VertexAttribute {
    /// All, in the order Ctrl+D cycles them.
    pub const ALL: [VertexAttribute; 4] = [Self::Normal, Self::Tangent, Self::Bitangent, Self::Uv];

    fn define(self) -> &'static str {
        match self {
            Self::Normal => "DEBUG_SHOW_NORMAL",
            Self::Tangent => "DEBUG_SHOW_TANGENT",
            Self::Bitangent => "DEBUG_SHOW_BITANGENT",
            Self::Uv => "DEBUG_SHOW_UV",
        }
    }
}

/// Draws the scene with one vertex attribute as colour (depth-tested, into the bound target).
pub struct VertexView {
    shaders: Vec<Shader>,
}

impl VertexView {
    /// Builds one program per attribute.
    pub fn new(ctx: &Context) -> Result<VertexView> {
        let _state = ctx.guard();
        let shaders = VertexAttribute::ALL
            .iter()
            .map(|a| crate::shader(ctx, "debug/vertex_view.glsl", &[(a.define(), String::new())]))
            .collect::<Result<_>>()?;
        Ok(VertexView { shaders })
    }

    /// Draws `scene` showing `attr`, into the bound framebuffer and viewport.
    pub fn draw(&self, scene: &GpuScene, view_proj: &Mat4, attr: VertexAttribute) {
        let _state = scene.context().guard();
        let _g = glfx_gl::DebugGroup::new("debug-vertex-view");
        let i = VertexAttribute::ALL.iter().position(|a| *a == attr).unwrap_or(0);
        let p = self.shaders[i].bind();
        p.set_mat4("u_view_proj", view_proj);
        unsafe { gl::Enable(gl::DEPTH_TEST) };
        scene.draw_all();
    }
}

/// Draws N, T and B of every vertex as short lines.
pub struct TbnLines {
    shader: Shader,
}

impl TbnLines {
    /// Builds the geometry-shader program.
    pub fn new(ctx: &Context) -> Result<TbnLines> {
        let _state = ctx.guard();
        Ok(TbnLines { shader: crate::shader(ctx, "debug/tbn_lines.glsl", &[])? })
    }

    /// Draws lines of `length` world units over the bound framebuffer (depth-tested).
    pub fn draw(&self, scene: &GpuScene, view_proj: &Mat4, length: f32) {
        let _state = scene.context().guard();
        let _g = glfx_gl::DebugGroup::new("debug-tbn-lines");
        let p = self.shader.bind();
        p.set_mat4("u_view_proj", view_proj);
        p.set_f32("u_length", length);
        unsafe { gl::Enable(gl::DEPTH_TEST) };
        scene.draw_all();
    }
}

/// How [`BufferOverlay::draw`] maps a texture to colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OverlayMode {
    /// Colour times `scale`, then `x/(1+x)` so HDR buffers stay readable.
    Color {
        /// Multiplier before the curve.
        scale: f32,
    },
    /// Depth in R raised to `power` (spreads values bunched near 1).
    Depth {
        /// The exponent.
        power: f32,
    },
}

/// Shows intermediate textures (shadow depth, bright pass, occlusion buffer, bloom mips) in
/// screen rectangles, as in the thesis's debug figure.
pub struct BufferOverlay {
    color: Shader,
    depth: Shader,
    sampler: Sampler,
    triangle: FullscreenTriangle,
}

impl BufferOverlay {
    /// Builds both variants.
    pub fn new(ctx: &Context) -> Result<BufferOverlay> {
        let _state = ctx.guard();
        Ok(BufferOverlay {
            color: crate::shader(ctx, "debug/overlay.glsl", &[])?,
            depth: crate::shader(ctx, "debug/overlay.glsl", &[("OVERLAY_DEPTH", String::new())])?,
            sampler: Sampler::raw(ctx),
            triangle: FullscreenTriangle::new(ctx),
        })
    }

    /// Draws `tex` into the pixel rectangle `[x, y, w, h]` (origin bottom-left) of the bound
    /// framebuffer. Depth textures are read raw (their compare mode is overridden).
    pub fn draw(&self, tex: &Texture2D, rect: [u32; 4], mode: OverlayMode) {
        let _state = tex.context().guard();
        let _g = glfx_gl::DebugGroup::new("debug-overlay");
        let shader = match mode {
            OverlayMode::Color { .. } => &self.color,
            OverlayMode::Depth { .. } => &self.depth,
        };
        let p = shader.bind();
        match mode {
            OverlayMode::Color { scale } => p.set_f32("u_scale", scale),
            OverlayMode::Depth { power } => p.set_f32("u_depth_power", power),
        }
        tex.bind(0);
        self.sampler.bind(0);
        p.set_i32("u_tex", 0);
        unsafe { gl::Viewport(rect[0] as i32, rect[1] as i32, rect[2] as i32, rect[3] as i32) };
        self.triangle.draw();
    }
}
