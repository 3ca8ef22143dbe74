//! A scene's texture maps replaced by their means, for the path tracer
//! ([`crate::path_tracer`]), which models material factors only.
//!
//! The rasteriser and the tracer then light the same flat materials, so that their difference
//! is light transport alone. How textures are filtered at grazing angles is another question,
//! measured against supersampling (docs/effects/aa.md), not here.
//!
//! Each map's mean is what the shader multiplies in: albedo and emissive in linear light (an
//! sRGB map decoded first), roughness and metallic from the red channel. A normal map is
//! dropped: its mean is the unperturbed normal. An occlusion map is refused, since no factor
//! stands in for it.

use glam::Vec3;
use glfx_core::{Scene, TextureId, TextureSource};

/// `scene` with every material's maps folded into its factors; `Err` naming a material whose
/// map cannot be read (a file source, or an occlusion map).
pub fn flatten(scene: &Scene) -> Result<Scene, String> {
    let mut flat = scene.clone();
    for m in &mut flat.materials {
        let mean = |id: Option<TextureId>| -> Result<Vec3, String> {
            id.map_or(Ok(Vec3::ONE), |id| mean_texel(scene, id).map_err(|e| format!("material '{}': {e}", m.name)))
        };
        if m.occlusion_map.is_some() {
            return Err(format!("material '{}' has an occlusion map, which no factor stands in for", m.name));
        }
        m.albedo *= mean(m.albedo_map)?;
        m.emissive *= mean(m.emissive_map)?;
        m.roughness *= mean(m.roughness_map)?.x;
        m.metallic *= mean(m.metallic_map)?.x;
        m.albedo_map = None;
        m.emissive_map = None;
        m.roughness_map = None;
        m.metallic_map = None;
        m.normal_map = None;
    }
    Ok(flat)
}

/// The mean RGB of a texture, in linear light where it is stored as sRGB.
fn mean_texel(scene: &Scene, id: TextureId) -> Result<Vec3, String> {
    let desc = &scene.textures[id.0 as usize];
    let TextureSource::Rgba8 { pixels, .. } = &desc.source else {
        return Err(format!("texture '{}' is a file, which is not read here", desc.label));
    };
    let decode = |b: u8| {
        let v = f32::from(b) / 255.0;
        if !desc.srgb {
            v
        } else if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    let sum =
        pixels.chunks_exact(4).fold(Vec3::ZERO, |acc, p| acc + Vec3::new(decode(p[0]), decode(p[1]), decode(p[2])));
    Ok(sum / (pixels.len() / 4).max(1) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glfx_core::{Camera, Material, TextureDesc};

    fn scene_with(pixels: Vec<u8>, srgb: bool) -> Scene {
        let mut s = Scene::new(Camera::looking_at(Vec3::Z, Vec3::ZERO, 1.0, 1.0, 0.1, 10.0));
        let source = TextureSource::Rgba8 { width: 2, height: 1, pixels };
        let t = s.add_texture(TextureDesc { source, srgb, label: "t".into() });
        s.add_material(Material {
            albedo: Vec3::splat(0.5),
            albedo_map: Some(t),
            roughness_map: Some(t),
            normal_map: Some(t),
            ..Material::default()
        });
        s
    }

    #[test]
    fn maps_fold_into_the_factors() {
        let s = flatten(&scene_with(vec![255, 0, 0, 255, 0, 0, 255, 255], false)).unwrap();
        let m = &s.materials[0];
        assert_eq!(
            (m.albedo, m.albedo_map, m.roughness_map, m.normal_map),
            (Vec3::new(0.25, 0.0, 0.25), None, None, None)
        );
        assert!((m.roughness - Material::default().roughness * 0.5).abs() < 1e-6);
        // sRGB 188/255 decodes to 0.5 in linear light (not 0.737).
        let s = flatten(&scene_with(vec![188, 188, 188, 255, 188, 188, 188, 255], true)).unwrap();
        assert!((s.materials[0].albedo.x - 0.25).abs() < 2e-3, "{}", s.materials[0].albedo.x);
    }
}
