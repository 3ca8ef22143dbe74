//! The scene description: meshes, materials, textures, draw items and lights,
//! addressed by typed handles.

use crate::camera::Camera;
use crate::mesh::MeshData;
use glam::{Mat4, Vec3};
use std::path::PathBuf;

/// Handle of a mesh in [`Scene::meshes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshId(pub u32);

/// Handle of a material in [`Scene::materials`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MaterialId(pub u32);

/// Handle of a texture in [`Scene::textures`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TextureId(pub u32);

/// Where a texture's pixels come from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextureSource {
    /// An image file, decoded by the backend.
    File(PathBuf),
    /// Raw RGBA8 pixels, row-major, `width * height * 4` bytes.
    Rgba8 {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The pixel bytes.
        pixels: Vec<u8>,
    },
}

/// A texture to create.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextureDesc {
    /// The pixels.
    pub source: TextureSource,
    /// True for colour data (albedo) stored as sRGB; false for linear data
    /// (normal, roughness, metallic maps).
    pub srgb: bool,
    /// A name for debugging.
    pub label: String,
}

/// A metallic-roughness PBR material. Maps, when present, replace the
/// scalar of the same name.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// A name for debugging.
    pub name: String,
    /// Base colour, linear RGB.
    pub albedo: Vec3,
    /// sRGB base-colour texture.
    pub albedo_map: Option<TextureId>,
    /// Perceptual roughness 0..1.
    pub roughness: f32,
    /// Linear roughness texture (red channel).
    pub roughness_map: Option<TextureId>,
    /// Metalness 0..1.
    pub metallic: f32,
    /// Linear metalness texture (red channel).
    pub metallic_map: Option<TextureId>,
    /// Linear tangent-space normal map.
    pub normal_map: Option<TextureId>,
    /// Emitted radiance, linear RGB.
    pub emissive: Vec3,
    /// sRGB emissive texture, multiplying `emissive`.
    pub emissive_map: Option<TextureId>,
    /// Linear ambient-occlusion texture (red channel): darkens the ambient or environment
    /// light only, never a light's.
    pub occlusion_map: Option<TextureId>,
    /// How much of the occlusion map applies, `[0, 1]` (glTF's `strength`): `1 + s (map − 1)`.
    /// Default 1.
    pub occlusion_strength: f32,
    /// Opacity (glTF's base-colour alpha factor), times the albedo map's alpha, `[0, 1]`.
    /// Default 1.
    pub opacity: f32,
    /// How opacity is used. Default [`AlphaMode::Opaque`].
    pub alpha_mode: AlphaMode,
    /// The texture-coordinate transform every map reads through (`KHR_texture_transform`):
    /// `uv' = M (u, v, 1)`. `None` is the identity (no shader code).
    pub uv_transform: Option<glam::Mat3>,
}

/// How a material's opacity is used (glTF's `alphaMode`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AlphaMode {
    /// Opacity is ignored.
    #[default]
    Opaque,
    /// Pixels with opacity below the cutoff are discarded; the rest are opaque.
    Mask {
        /// glTF's `alphaCutoff` (default 0.5).
        cutoff: f32,
    },
    /// Blended over what is behind, drawn after the opaque objects, back to front.
    Blend,
}

impl Default for Material {
    /// Albedo 0.8 grey, roughness 0.5, metallic 0, no maps, no emission, opaque.
    fn default() -> Self {
        Material {
            name: "default".to_owned(),
            albedo: Vec3::splat(0.8),
            albedo_map: None,
            roughness: 0.5,
            roughness_map: None,
            metallic: 0.0,
            metallic_map: None,
            normal_map: None,
            emissive: Vec3::ZERO,
            emissive_map: None,
            occlusion_map: None,
            occlusion_strength: 1.0,
            opacity: 1.0,
            alpha_mode: AlphaMode::Opaque,
            uv_transform: None,
        }
    }
}

/// Texture file paths of a material loaded from an MTL file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MaterialPaths {
    /// Albedo (`map_Kd`).
    pub albedo: Option<PathBuf>,
    /// Roughness (`map_Pr`).
    pub roughness: Option<PathBuf>,
    /// Metallic (`map_Pm`).
    pub metallic: Option<PathBuf>,
    /// Normal map (`norm`, `map_Bump` or `bump`).
    pub normal: Option<PathBuf>,
}

/// One mesh drawn with one material at one transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawItem {
    /// The geometry.
    pub mesh: MeshId,
    /// The material.
    pub material: MaterialId,
    /// Object to world.
    pub transform: Mat4,
}

/// The sun: a directional light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sun {
    /// Direction the light travels (from the sun toward the scene), unit length.
    pub direction: Vec3,
    /// Linear colour.
    pub color: Vec3,
    /// Illuminance scale.
    pub intensity: f32,
}

impl Sun {
    /// A sun with `direction` normalised (zero or invalid means straight down).
    pub fn new(direction: Vec3, color: Vec3, intensity: f32) -> Sun {
        let direction = crate::tangents::unit_or(direction, Vec3::NEG_Y);
        Sun { direction, color, intensity }
    }

    /// A sun at `elevation` above the horizon and `azimuth` (radians, 0 = the
    /// sun stands toward -Z, increasing toward +X).
    pub fn from_angles(elevation: f32, azimuth: f32, color: Vec3, intensity: f32) -> Sun {
        let (se, ce) = elevation.sin_cos();
        let (sa, ca) = azimuth.sin_cos();
        let to_sun = Vec3::new(ce * sa, se, -ce * ca);
        Sun::new(-to_sun, color, intensity)
    }

    /// Angle of the sun above the horizon in radians (`asin(-direction.y)`).
    pub fn elevation(&self) -> f32 {
        let d = crate::tangents::unit_or(self.direction, Vec3::NEG_Y);
        (-d.y).clamp(-1.0, 1.0).asin()
    }

    /// True when the sun is above the horizon (its light travels downward).
    pub fn is_above_horizon(&self) -> bool {
        self.elevation() > 0.0
    }
}

pub use crate::punctual::{Falloff, PointLight, SpotLight};

/// Counts for a debug overlay.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneStats {
    /// Number of draw items.
    pub items: usize,
    /// Triangles drawn per frame (summed over the items).
    pub triangles: usize,
    /// Number of meshes.
    pub meshes: usize,
    /// Number of materials.
    pub materials: usize,
    /// Number of textures.
    pub textures: usize,
    /// Number of point lights.
    pub point_lights: usize,
    /// Number of spot lights.
    pub spot_lights: usize,
}

/// The levels of detail of one mesh besides its full-detail level.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshLods {
    /// The mesh (its full-detail level is `Scene::meshes[mesh]`).
    pub mesh: MeshId,
    /// Error of the full-detail level itself (0 for an exact mesh), in mesh units.
    pub base_error: f32,
    /// Coarser levels, finest first, with growing errors.
    pub coarser: Vec<crate::lod::LodLevel>,
}

/// Everything that is drawn, plus the lights and the camera.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Geometry, addressed by [`MeshId`] (the full-detail level).
    pub meshes: Vec<MeshData>,
    /// Coarser levels of some meshes ([`crate::lod`]); a mesh without an entry has one level.
    pub lods: Vec<MeshLods>,
    /// Materials, addressed by [`MaterialId`].
    pub materials: Vec<Material>,
    /// Textures, addressed by [`TextureId`].
    pub textures: Vec<TextureDesc>,
    /// What to draw.
    pub items: Vec<DrawItem>,
    /// The sun, if any.
    pub sun: Option<Sun>,
    /// Point lights.
    pub point_lights: Vec<PointLight>,
    /// Spot lights.
    pub spot_lights: Vec<SpotLight>,
    /// Constant ambient radiance, linear RGB.
    pub ambient: Vec3,
    /// The viewer.
    pub camera: Camera,
}
