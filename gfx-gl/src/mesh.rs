//! A [`MeshData`] uploaded to the GPU.

use crate::gl;
use glfx_core::{MeshData, Vertex};

use crate::buffer::{Buffer, BufferTarget, BufferUsage};
use crate::context::Context;
use crate::vertex_array::VertexArray;

/// Attribute locations used by every glfx vertex shader.
pub mod location {
    /// `layout(location = 0) in vec3 a_position;`
    pub const POSITION: u32 = 0;
    /// `layout(location = 1) in vec3 a_normal;`
    pub const NORMAL: u32 = 1;
    /// `layout(location = 2) in vec2 a_uv;`
    pub const UV: u32 = 2;
    /// `layout(location = 3) in vec4 a_tangent;` (w = handedness)
    pub const TANGENT: u32 = 3;
}

/// Interleaved vertices, 32-bit indices and their VAO.
pub struct GpuMesh {
    vao: VertexArray,
    _vertices: Buffer,
    _indices: Buffer,
    index_count: i32,
}

impl GpuMesh {
    /// Uploads `mesh` (positions, normals, UVs, tangents, indices).
    pub fn new(ctx: &Context, mesh: &MeshData, label: &str) -> GpuMesh {
        let verts = mesh.interleaved();
        let vao = VertexArray::new(ctx, label);
        let vb = Buffer::with_data(ctx, BufferTarget::Vertex, &verts, BufferUsage::Static, label);
        let ib = Buffer::with_data(ctx, BufferTarget::Index, &mesh.indices, BufferUsage::Static, label);
        let stride = std::mem::size_of::<Vertex>();
        vao.attrib_f32(&vb, location::POSITION, 3, stride, std::mem::offset_of!(Vertex, position));
        vao.attrib_f32(&vb, location::NORMAL, 3, stride, std::mem::offset_of!(Vertex, normal));
        vao.attrib_f32(&vb, location::UV, 2, stride, std::mem::offset_of!(Vertex, uv));
        vao.attrib_f32(&vb, location::TANGENT, 4, stride, std::mem::offset_of!(Vertex, tangent));
        vao.set_index_buffer(&ib);
        unsafe { gl::BindVertexArray(0) };
        GpuMesh { vao, _vertices: vb, _indices: ib, index_count: mesh.indices.len() as i32 }
    }

    /// Number of indices.
    pub fn index_count(&self) -> i32 {
        self.index_count
    }

    /// Binds the VAO.
    pub fn bind(&self) {
        self.vao.bind();
    }

    /// Draws all triangles (binds the VAO).
    pub fn draw(&self) {
        self.draw_instanced(1);
    }

    /// Draws `instances` instances of all triangles (binds the VAO).
    pub fn draw_instanced(&self, instances: i32) {
        self.vao.bind();
        unsafe {
            gl::DrawElementsInstanced(gl::TRIANGLES, self.index_count, gl::UNSIGNED_INT, std::ptr::null(), instances)
        };
    }
}
