//! # gfx-core
//!
//! The backend-agnostic half of glfx: everything the renderer needs that is
//! plain data and maths, with no OpenGL in it, so it can be unit-tested on any
//! machine.
//!
//! - [`camera`]: a yaw/pitch fly camera with OpenGL clip-space projection
//!   (depth -1..1) and frustum-slice corners for shadow cascades.
//! - [`aabb`]: axis-aligned bounding boxes.
//! - [`light`]: directional-light (sun) shadow matrices fitted tightly to a
//!   box or a point set, optional texel snapping, cascade split distances.
//! - [`mesh`], [`primitives`], [`tangents`]: CPU meshes, the interleaved
//!   48-byte [`Vertex`], procedural plane/cube/sphere/cylinder with analytic
//!   tangents, and robust smooth normals / tangent generation that never
//!   produce NaN.
//! - [`obj`]: Wavefront OBJ/MTL loading through `tobj`, with PBR MTL keys and
//!   errors that name the file and line; [`gltf_load`]: glTF 2.0 (`.gltf`, `.glb`) meshes and
//!   metallic-roughness materials, with every byte range checked before it is read.
//! - [`scene`]: the scene description (meshes, materials, textures, draw
//!   items, sun, point lights, camera) addressed by typed handles.
//! - [`texture_file`]: PNG/JPEG decoding to RGBA8 with decoder limits; [`viewer`]: the
//!   auto-framed scene of one OBJ model.
//! - [`image_diff`]: mean / max / over-5-codes / PSNR difference of two RGBA8 images.
//! - [`vertex_cache`]: triangle and vertex order for the post-transform cache (Forsyth).
//! - [`brdf`]: a plain-Rust reference of the Cook-Torrance GGX BRDF the GLSL
//!   shaders implement, used to check them.
//!
//! Conventions: right-handed world, +Y up, the camera looks down -Z at
//! yaw = pitch = 0, triangles are counter-clockwise when front-facing, and
//! tangents store the bitangent sign in `w` so that `B = w * cross(N, T)`.
//! The maths types are [`glam`]'s, re-exported as `glfx_core::glam`.
#![warn(missing_docs)]

pub mod aabb;
pub mod brdf;
pub mod camera;
pub mod error;
pub mod gltf_load;
pub mod hdr_file;
pub mod image_diff;
pub mod lens;
pub mod light;
pub mod lod;
pub mod mesh;
pub mod mikktspace;
pub mod obj;
mod obj_scan;
pub mod primitives;
pub mod punctual;
pub mod scene;
mod scene_ops;
pub mod tangents;
pub mod texgen;
pub mod texture_file;
pub mod vertex_cache;
pub mod viewer;

pub use aabb::Aabb;
pub use camera::Camera;
pub use error::CoreError;
pub use glam;
pub use gltf_load::{load_gltf, GltfMaps, GltfModel};
pub use hdr_file::{decode_hdr, load_hdr, HdrImage};
pub use light::LightMatrices;
pub use mesh::{MeshData, Vertex};
pub use obj::{load_obj, parse_obj, ObjMesh, ObjModel};
pub use scene::{
    AlphaMode, DrawItem, Falloff, Material, MaterialId, MaterialPaths, MeshId, PointLight, Scene, SceneStats,
    SpotLight, Sun, TextureDesc, TextureId, TextureSource,
};
