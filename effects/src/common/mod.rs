//! Pieces shared by the effects: the full-screen triangle, colour helpers and the BRDF GLSL.
//!
//! GLSL in this folder (`common/*.glsl`) is included by the effects' shaders:
//! - `fullscreen.glsl`: the vertex stage of a full-screen triangle from `gl_VertexID`;
//! - `color.glsl`: sRGB transfer functions, luminance, the fp16 clamp;
//! - `brdf.glsl`: GGX, height-correlated Smith visibility, Schlick Fresnel, Karis falloff;
//! - `linear_depth.glsl`: a scene depth value as linear view depth, either convention (AO, depth
//!   of field).

pub mod projection;
pub mod sun;

use glfx_gl::{Buffer, Context, Framebuffer, VertexArray};

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("common/fullscreen.glsl", include_str!("fullscreen.glsl")),
    ("common/color.glsl", include_str!("color.glsl")),
    ("common/brdf.glsl", include_str!("brdf.glsl")),
    ("common/object.glsl", include_str!("object.glsl")),
    ("common/linear_depth.glsl", include_str!("linear_depth.glsl")),
];

/// How a depth buffer's values run from the camera out. The passes that read a host's scene
/// depth (light scattering's sky test, the lens flare's occlusion query) need to know which
/// value is the far plane, where the sky is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DepthConvention {
    /// GL's default: near 0, far (and the sky) 1; cleared to 1, `GL_LESS`.
    #[default]
    Standard,
    /// Reverse-Z: near 1, far (and the sky) 0; cleared to 0, `GL_GREATER`, usually with
    /// `glClipControl(.., GL_ZERO_TO_ONE)` and an infinite or reversed projection.
    Reversed,
}

/// Vertex attribute locations of the per-object inputs of `common/object.glsl`, after the
/// vertex's own (0-3, `glfx_gl::mesh::location`).
pub mod object_attrib {
    /// `in uint a_object`: the object index (the draw's `baseInstance`).
    pub const INDEX: u32 = 4;
    /// `in mat4 a_model`: locations 5-8, one per column.
    pub const MODEL: u32 = 5;
    /// `in mat3 a_normal_matrix`: locations 9-11, one per column.
    pub const NORMAL_MATRIX: u32 = 9;
    /// Bytes per object in the object buffer: `[model: mat4, normal_matrix: mat4]`, column-major
    /// (the normal matrix's fourth column and row are unused).
    pub const STRIDE: usize = 128;
}

/// Declares the per-object attributes of `common/object.glsl` on the bound VAO, each a
/// per-instance read (divisor 1) so that a draw with `baseInstance` = object index reads that
/// object's record: the index from `ids` (one `u32` per object) and the matrices from
/// `objects` ([`object_attrib::STRIDE`] bytes per object).
pub fn bind_object_attributes(ids: &Buffer, objects: &Buffer) {
    let stride = object_attrib::STRIDE as i32;
    unsafe {
        gl::BindBuffer(gl::ARRAY_BUFFER, ids.id());
        gl::EnableVertexAttribArray(object_attrib::INDEX);
        gl::VertexAttribIPointer(object_attrib::INDEX, 1, gl::UNSIGNED_INT, 4, std::ptr::null());
        gl::VertexAttribDivisor(object_attrib::INDEX, 1);
        gl::BindBuffer(gl::ARRAY_BUFFER, objects.id());
        let columns = (0..4).map(|c| (object_attrib::MODEL + c, 4, 16 * c as usize));
        let normal = (0..3).map(|c| (object_attrib::NORMAL_MATRIX + c, 3, 64 + 16 * c as usize));
        for (location, components, offset) in columns.chain(normal) {
            gl::EnableVertexAttribArray(location);
            gl::VertexAttribPointer(location, components, gl::FLOAT, gl::FALSE, stride, offset as *const _);
            gl::VertexAttribDivisor(location, 1);
        }
    }
}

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

    /// [`FullscreenTriangle::draw_to`] with the depth test on against `target`'s depth (the
    /// triangle lies at window depth 0.5): `func`, depth writes when `write`. A pass restricted
    /// to the pixels a mask in the depth marks; afterwards the test is off again, the function
    /// `GL_LESS` and writes on (the guard's baseline).
    pub fn draw_to_depth_tested(&self, target: &Framebuffer, func: gl::types::GLenum, write: bool) {
        target.bind();
        self.vao.bind();
        unsafe {
            gl::Disable(gl::BLEND);
            gl::Disable(gl::CULL_FACE);
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(func);
            gl::DepthMask(if write { gl::TRUE } else { gl::FALSE });
            gl::DrawArrays(gl::TRIANGLES, 0, 3);
            gl::Disable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LESS);
            gl::DepthMask(gl::TRUE);
        }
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
