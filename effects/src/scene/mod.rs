//! The scene on the GPU, batched: upload, draw commands and groups, levels of detail, culling,
//! the depth passes' position stream and receiver planes. The lit pass ([`crate::pbr`]), the
//! shadow pass ([`crate::shadow`]), motion vectors and the debug views draw from it.
//!
//! All meshes share one vertex and one index buffer. Items are sorted by material features and
//! material, their matrices live in one object buffer, and each (features, material) group is
//! drawn with a single `glMultiDrawElementsIndirect`: per object there is no uniform upload and
//! no state change. The object's index and matrices reach the shader as per-instance attributes
//! read at the command's `baseInstance` (see `common/object.glsl`): no vertex shader reads a
//! buffer at a per-vertex index.
//!
//! Files: `gpu_scene.rs` ([`GpuScene`], which ties the others together), `draw.rs`
//! ([`DrawCommand`], [`DrawGroup`], the multi-draw), `material.rs` ([`MaterialFeatures`],
//! [`TextureUsage`]: the groups go by them), `groups.rs` (sorting, bounds, [`front_to_back`]),
//! `upload.rs` (object buffer, vertex layout, textures), `lod.rs` (levels of detail),
//! `culling.rs` (view-frustum culling of a group), `depth_stream.rs` (the position-only stream
//! and [`DepthCulling`]) and `receiver_planes.rs`. None of them imports `gpu_scene.rs`.

mod culling;
mod depth_stream;
mod draw;
mod gpu_scene;
mod groups;
mod lod;
mod material;
mod receiver_planes;
mod upload;

pub use depth_stream::DepthCulling;
pub use draw::{DrawCommand, DrawGroup};
pub use gpu_scene::GpuScene;
pub use groups::front_to_back;
pub use material::{MaterialFeatures, TextureUsage};

/// GLSL files of this module, by logical name: none (the passes that draw the scene own theirs).
pub(crate) const SHADERS: &[(&str, &str)] = &[];
