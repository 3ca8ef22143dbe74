//! Vertex array objects.

use crate::gl;
use gl::types::GLuint;

use crate::buffer::Buffer;
use crate::context::Context;
use crate::debug;

/// A vertex array object: the vertex layout and the bound index buffer. Deleted on drop.
pub struct VertexArray {
    ctx: Context,
    id: GLuint,
}

impl VertexArray {
    /// Creates an empty VAO (also what a full-screen triangle drawn from `gl_VertexID` needs).
    pub fn new(ctx: &Context, label: &str) -> VertexArray {
        let mut id = 0;
        unsafe {
            gl::GenVertexArrays(1, &mut id);
            gl::BindVertexArray(id);
        }
        debug::label(gl::VERTEX_ARRAY, id, label);
        ctx.track(1);
        VertexArray { ctx: ctx.clone(), id }
    }

    /// Declares float attribute `index` with `components` floats at byte `offset` of each
    /// `stride`-byte vertex in `buffer`.
    pub fn attrib_f32(&self, buffer: &Buffer, index: u32, components: i32, stride: usize, offset: usize) {
        unsafe {
            gl::BindVertexArray(self.id);
            gl::BindBuffer(gl::ARRAY_BUFFER, buffer.id());
            gl::EnableVertexAttribArray(index);
            gl::VertexAttribPointer(index, components, gl::FLOAT, gl::FALSE, stride as i32, offset as *const _);
        }
    }

    /// Attaches an index buffer (stored in the VAO).
    pub fn set_index_buffer(&self, buffer: &Buffer) {
        unsafe {
            gl::BindVertexArray(self.id);
            gl::BindBuffer(gl::ELEMENT_ARRAY_BUFFER, buffer.id());
        }
    }

    /// Binds the VAO.
    pub fn bind(&self) {
        unsafe { gl::BindVertexArray(self.id) };
    }

    /// The GL name.
    pub fn id(&self) -> GLuint {
        self.id
    }

    /// The context.
    pub fn context(&self) -> &Context {
        &self.ctx
    }
}

impl Drop for VertexArray {
    fn drop(&mut self) {
        self.ctx.state().forget(crate::state::Kind::VertexArray, self.id);
        unsafe { gl::DeleteVertexArrays(1, &self.id) };
        self.ctx.track(-1);
    }
}
