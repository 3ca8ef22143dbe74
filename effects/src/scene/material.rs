//! Which maps a material samples, and how its textures fall back.

use glfx_core::{AlphaMode, Material, Scene, TextureId};

/// The maps a material samples and how it uses opacity. Each set field becomes a `#define` of
/// the lit program, so a material without, say, a normal map runs no TBN code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MaterialFeatures {
    /// Samples an sRGB albedo map (`HAS_ALBEDO_MAP`).
    pub albedo_map: bool,
    /// Samples a tangent-space normal map (`HAS_NORMAL_MAP`).
    pub normal_map: bool,
    /// Samples a roughness map (`HAS_ROUGHNESS_MAP`).
    pub roughness_map: bool,
    /// Samples a metallic map (`HAS_METALLIC_MAP`).
    pub metallic_map: bool,
    /// Samples an sRGB emissive map (`HAS_EMISSIVE_MAP`).
    pub emissive_map: bool,
    /// Samples an occlusion map (`HAS_OCCLUSION_MAP`).
    pub occlusion_map: bool,
    /// Reads every map through a texture transform (`HAS_UV_TRANSFORM`).
    pub uv_transform: bool,
    /// Discards below the alpha cutoff (`ALPHA_MASK`).
    pub alpha_mask: bool,
    /// Blended, drawn after the opaque groups (`ALPHA_BLEND`).
    pub alpha_blend: bool,
}

impl MaterialFeatures {
    /// The features `m` uses.
    pub fn of(m: &Material) -> MaterialFeatures {
        MaterialFeatures {
            albedo_map: m.albedo_map.is_some(),
            normal_map: m.normal_map.is_some(),
            roughness_map: m.roughness_map.is_some(),
            metallic_map: m.metallic_map.is_some(),
            emissive_map: m.emissive_map.is_some(),
            occlusion_map: m.occlusion_map.is_some(),
            uv_transform: m.uv_transform.is_some(),
            alpha_mask: matches!(m.alpha_mode, AlphaMode::Mask { .. }),
            alpha_blend: m.alpha_mode == AlphaMode::Blend,
        }
    }

    /// A compact sort key.
    pub fn bits(self) -> u16 {
        [
            self.albedo_map,
            self.normal_map,
            self.roughness_map,
            self.metallic_map,
            self.emissive_map,
            self.occlusion_map,
            self.uv_transform,
            self.alpha_mask,
            self.alpha_blend,
        ]
        .iter()
        .enumerate()
        .fold(0, |b, (i, &on)| b | (on as u16) << i)
    }

    /// The defines for these features.
    pub fn defines(self) -> Vec<(&'static str, String)> {
        let mut d = Vec::new();
        for (on, name) in [
            (self.albedo_map, "HAS_ALBEDO_MAP"),
            (self.normal_map, "HAS_NORMAL_MAP"),
            (self.roughness_map, "HAS_ROUGHNESS_MAP"),
            (self.metallic_map, "HAS_METALLIC_MAP"),
            (self.emissive_map, "HAS_EMISSIVE_MAP"),
            (self.occlusion_map, "HAS_OCCLUSION_MAP"),
            (self.uv_transform, "HAS_UV_TRANSFORM"),
            (self.alpha_mask, "ALPHA_MASK"),
            (self.alpha_blend, "ALPHA_BLEND"),
        ] {
            if on {
                d.push((name, String::new()));
            }
        }
        d
    }
}

/// What a texture is used for, which decides its 1-pixel fallback.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureUsage {
    /// Colour or scalar maps: white, so the material's scalar factor shows through.
    Factor,
    /// Normal maps: the flat normal (0.5, 0.5, 1).
    Normal,
}

impl TextureUsage {
    /// How `id` is used by the scene's materials (normal if any material uses it as one).
    pub fn of(scene: &Scene, id: TextureId) -> TextureUsage {
        if scene.materials.iter().any(|m| m.normal_map == Some(id)) {
            TextureUsage::Normal
        } else {
            TextureUsage::Factor
        }
    }

    /// The RGBA8 fallback pixel.
    pub fn fallback(self) -> [u8; 4] {
        match self {
            TextureUsage::Factor => [255, 255, 255, 255],
            TextureUsage::Normal => [128, 128, 255, 255],
        }
    }
}
