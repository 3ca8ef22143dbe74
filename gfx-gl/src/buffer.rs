//! GL buffer objects.

use crate::gl;
use gl::types::{GLenum, GLsizeiptr, GLuint};

use crate::context::Context;
use crate::debug;

/// Plain data that can be copied byte for byte into a GL buffer.
///
/// # Safety
/// The type must be `repr(C)` (or a primitive) with no padding bytes that GL would read as data
/// and no pointers.
pub unsafe trait Pod: Copy + 'static {}

macro_rules! pod {
    ($($t:ty),*) => { $(unsafe impl Pod for $t {})* };
}
pod!(u8, u16, u32, i32, f32, [f32; 2], [f32; 3], [f32; 4], [u32; 4], [i32; 4]);
pod!(glam::Vec2, glam::Vec3, glam::Vec4, glam::Mat4, glfx_core::Vertex);

/// The bind point a buffer is used with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BufferTarget {
    /// `GL_ARRAY_BUFFER`: vertex data.
    Vertex,
    /// `GL_ELEMENT_ARRAY_BUFFER`: indices.
    Index,
    /// `GL_UNIFORM_BUFFER`.
    Uniform,
    /// `GL_SHADER_STORAGE_BUFFER`.
    Storage,
    /// `GL_DRAW_INDIRECT_BUFFER`.
    DrawIndirect,
}

impl BufferTarget {
    /// The GL enum.
    pub fn gl(self) -> GLenum {
        match self {
            BufferTarget::Vertex => gl::ARRAY_BUFFER,
            BufferTarget::Index => gl::ELEMENT_ARRAY_BUFFER,
            BufferTarget::Uniform => gl::UNIFORM_BUFFER,
            BufferTarget::Storage => gl::SHADER_STORAGE_BUFFER,
            BufferTarget::DrawIndirect => gl::DRAW_INDIRECT_BUFFER,
        }
    }
}

/// How often the contents change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BufferUsage {
    /// Written once.
    Static,
    /// Rewritten every frame or so.
    Dynamic,
}

/// A GL buffer object. Deleted on drop.
pub struct Buffer {
    ctx: Context,
    id: GLuint,
    target: BufferTarget,
    size: usize,
}

impl Buffer {
    /// Creates a buffer holding `data`.
    pub fn with_data<T: Pod>(
        ctx: &Context,
        target: BufferTarget,
        data: &[T],
        usage: BufferUsage,
        label: &str,
    ) -> Buffer {
        let mut id = 0;
        unsafe {
            gl::GenBuffers(1, &mut id);
            gl::BindBuffer(target.gl(), id);
        }
        debug::label(gl::BUFFER, id, label);
        ctx.track(1);
        let mut b = Buffer { ctx: ctx.clone(), id, target, size: 0 };
        b.set_data(data, usage);
        b
    }

    /// Creates an uninitialised buffer of `bytes` bytes.
    pub fn with_size(ctx: &Context, target: BufferTarget, bytes: usize, usage: BufferUsage, label: &str) -> Buffer {
        let mut b = Buffer::with_data::<u8>(ctx, target, &[], usage, label);
        unsafe {
            gl::BindBuffer(target.gl(), b.id);
            gl::BufferData(target.gl(), bytes as GLsizeiptr, std::ptr::null(), usage_gl(usage));
        }
        b.size = bytes;
        b
    }

    /// Replaces the whole contents (reallocating).
    pub fn set_data<T: Pod>(&mut self, data: &[T], usage: BufferUsage) {
        let bytes = std::mem::size_of_val(data);
        let ptr = if data.is_empty() { std::ptr::null() } else { data.as_ptr() as *const _ };
        unsafe {
            gl::BindBuffer(self.target.gl(), self.id);
            gl::BufferData(self.target.gl(), bytes as GLsizeiptr, ptr, usage_gl(usage));
        }
        self.size = bytes;
    }

    /// Writes `data` at byte `offset`. Writes past the end are clipped, with a warning.
    pub fn update<T: Pod>(&self, offset: usize, data: &[T]) {
        let bytes = std::mem::size_of_val(data);
        if offset + bytes > self.size {
            eprintln!("warning: Buffer::update of {bytes} bytes at {offset} past size {}; skipped", self.size);
            return;
        }
        unsafe {
            gl::BindBuffer(self.target.gl(), self.id);
            gl::BufferSubData(self.target.gl(), offset as isize, bytes as GLsizeiptr, data.as_ptr() as *const _);
        }
    }

    /// Sets every 32-bit word to zero on the GPU (`glClearBufferData`; no upload). The size must
    /// be a multiple of 4 bytes.
    pub fn clear_zero(&self) {
        let zero = 0u32;
        unsafe {
            gl::BindBuffer(self.target.gl(), self.id);
            gl::ClearBufferData(
                self.target.gl(),
                gl::R32UI,
                gl::RED_INTEGER,
                gl::UNSIGNED_INT,
                &zero as *const u32 as *const _,
            );
        }
    }

    /// Reads the whole buffer back as `T`s (a GPU sync: for tests and read-outs). A size that is
    /// not a multiple of `T`'s drops the tail.
    pub fn read<T: Pod + Default>(&self) -> Vec<T> {
        let mut out = vec![T::default(); self.size / std::mem::size_of::<T>().max(1)];
        unsafe {
            gl::BindBuffer(self.target.gl(), self.id);
            gl::GetBufferSubData(
                self.target.gl(),
                0,
                std::mem::size_of_val(out.as_slice()) as GLsizeiptr,
                out.as_mut_ptr() as *mut _,
            );
        }
        out
    }

    /// Binds to the buffer's target.
    pub fn bind(&self) {
        unsafe { gl::BindBuffer(self.target.gl(), self.id) };
    }

    /// Binds to an indexed binding point (uniform or storage blocks).
    pub fn bind_base(&self, index: u32) {
        unsafe { gl::BindBufferBase(self.target.gl(), index, self.id) };
    }

    /// Size in bytes.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The GL name.
    pub fn id(&self) -> GLuint {
        self.id
    }

    /// The context this buffer lives in.
    pub fn context(&self) -> &Context {
        &self.ctx
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        self.ctx.state().forget(crate::state::Kind::Buffer, self.id);
        unsafe { gl::DeleteBuffers(1, &self.id) };
        self.ctx.track(-1);
    }
}

fn usage_gl(u: BufferUsage) -> GLenum {
    match u {
        BufferUsage::Static => gl::STATIC_DRAW,
        BufferUsage::Dynamic => gl::DYNAMIC_DRAW,
    }
}

/// Makes shader-storage writes of earlier draws and dispatches visible to later ones
/// (`glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT)`): a compute pass that fills a buffer, then a
/// pass that reads it.
pub fn storage_barrier() {
    unsafe { gl::MemoryBarrier(gl::SHADER_STORAGE_BARRIER_BIT) };
}
