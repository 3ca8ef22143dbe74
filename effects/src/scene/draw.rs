//! The draw commands and groups every part of the GPU scene shares, and the one multi-draw
//! that issues a run of them.

use glfx_core::MaterialId;
use glfx_gl::{gl, Pod};

use super::material::MaterialFeatures;

/// `DrawElementsIndirectCommand` of GL 4.3.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DrawCommand {
    /// Index count.
    pub count: u32,
    /// Instance count (1).
    pub instance_count: u32,
    /// First index in the shared index buffer.
    pub first_index: u32,
    /// Added to each index.
    pub base_vertex: i32,
    /// The object index (read through the instanced `a_object` attribute).
    pub base_instance: u32,
}
unsafe impl Pod for DrawCommand {}

/// Consecutive commands sharing one material (and so one program variant).
#[derive(Clone, Debug, PartialEq)]
pub struct DrawGroup {
    /// The material.
    pub material: MaterialId,
    /// Which maps it samples.
    pub features: MaterialFeatures,
    /// First command of the group.
    pub first: usize,
    /// Number of commands.
    pub count: usize,
}

/// Draws commands `first..first + count` of the bound indirect buffer with the bound program
/// and VAO, in one `glMultiDrawElementsIndirect` (nothing for none).
pub(crate) fn multi_draw(first: usize, count: usize) {
    if count == 0 {
        return;
    }
    let offset = first * std::mem::size_of::<DrawCommand>();
    unsafe { gl::MultiDrawElementsIndirect(gl::TRIANGLES, gl::UNSIGNED_INT, offset as *const _, count as i32, 0) };
}
