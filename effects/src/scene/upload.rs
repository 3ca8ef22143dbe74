//! What the GPU scene uploads besides the geometry: each object's matrices (the object buffer
//! `common/object.glsl` reads), the vertex layout, and the scene's textures.

use glam::Mat4;
use glfx_core::{Scene, TextureId, TextureSource, Vertex};
use glfx_gl::{Buffer, Context, Pod, Texture2D, VertexArray};

use super::material::TextureUsage;
use crate::Result;

/// One object's entry in the object buffer.
#[repr(C)]
#[derive(Clone, Copy)]
pub(crate) struct ObjectData {
    model: Mat4,
    normal_matrix: Mat4,
}
unsafe impl Pod for ObjectData {}

/// Sets the lit pass's vertex layout on `vao`: the interleaved vertices of `vb`, the object
/// attributes (`ids`, `objects`) and the index buffer `ib`.
pub(crate) fn set_layout(vao: &VertexArray, vb: &Buffer, ib: &Buffer, ids: &Buffer, objects: &Buffer) {
    let stride = std::mem::size_of::<Vertex>();
    vao.attrib_f32(vb, 0, 3, stride, Vertex::OFFSET_POSITION);
    vao.attrib_f32(vb, 1, 3, stride, Vertex::OFFSET_NORMAL);
    vao.attrib_f32(vb, 2, 2, stride, Vertex::OFFSET_UV);
    vao.attrib_f32(vb, 3, 4, stride, Vertex::OFFSET_TANGENT);
    crate::common::bind_object_attributes(ids, objects);
    vao.set_index_buffer(ib);
}

/// The object buffer's contents for `order` (object → scene item): model and normal matrices,
/// one identity entry for an empty scene.
pub(crate) fn object_data(scene: &Scene, order: &[usize]) -> Vec<ObjectData> {
    let mut v: Vec<ObjectData> = order
        .iter()
        .map(|&i| {
            let m = scene.items[i].transform;
            let n = Mat4::from_mat3(glam::Mat3::from_mat4(m).inverse().transpose());
            let n = if n.is_finite() { n } else { Mat4::IDENTITY };
            ObjectData { model: m, normal_matrix: n }
        })
        .collect();
    if v.is_empty() {
        v.push(ObjectData { model: Mat4::IDENTITY, normal_matrix: Mat4::IDENTITY });
    }
    v
}

/// Uploads every texture of `scene`; a file that cannot be read becomes its usage's 1-pixel
/// fallback.
pub(crate) fn upload_textures(ctx: &Context, scene: &Scene) -> Result<Vec<Texture2D>> {
    let mut out = Vec::with_capacity(scene.textures.len());
    for (i, t) in scene.textures.iter().enumerate() {
        let usage = TextureUsage::of(scene, TextureId(i as u32));
        let tex = match &t.source {
            TextureSource::File(path) => Texture2D::load_or_default(ctx, path, t.srgb, usage.fallback())?,
            TextureSource::Rgba8 { width, height, pixels } => {
                Texture2D::from_rgba8(ctx, *width, *height, pixels, t.srgb, &t.label)?
            }
        };
        out.push(tex);
    }
    Ok(out)
}
