//! The scenes that tests and the demo share, here so that they can be built, tested and
//! fuzzed without a GL context:
//! - [`model_scene`] and [`gltf_scene`]: one model, the camera framing its bounds, with a
//!   ground plane, a sun and a light at the eye (the demo's `--model`);
//! - [`spheres`]: the benchmark scene;
//! - [`lights`]: the house at dusk with a street lamp, a lantern and a field of small lights
//!   (the demo's `--scene lights`, and the whole-frame test's second scene).

use std::path::Path;

use crate::error::CoreError;
use crate::obj::ObjModel;
use crate::texgen::{self, Image8, TextureSet};
use crate::{primitives, Camera, Material, MaterialId, PointLight, Scene, Sun, TextureDesc, TextureId, TextureSource};
use glam::{Mat4, Vec3};

mod lights;
pub use lights::{lights, lights_with};

/// Texture size of the procedural PBR sets in the shared scenes.
pub const TEXTURE_SIZE: u32 = 512;

/// The largest model extent framed (1e15 units): beyond it the camera's depth range loses all
/// precision in f32.
pub const MAX_EXTENT: f32 = 1e15;

/// The viewer scene of `model`, loaded from `source` (named in errors). Errors when there is
/// nothing to frame: no geometry, or bounds that are not finite or beyond [`MAX_EXTENT`].
pub fn model_scene(model: ObjModel, source: &Path, aspect: f32) -> Result<Scene, CoreError> {
    let fail = |message: String| CoreError::obj(source, None, message);
    framed(|s| drop(s.add_obj(model)), aspect, &fail)
}

/// [`model_scene`] for a glTF model (its meshes already in world space).
pub fn gltf_scene(model: crate::GltfModel, source: &Path, aspect: f32) -> Result<Scene, CoreError> {
    let fail = |message: String| CoreError::gltf(source, message);
    framed(|s| drop(s.add_gltf(model)), aspect, &fail)
}

/// A scene `add` fills, framed by the camera, on a ground plane, lit by the default lights
/// unless `add` brought lights.
fn framed(add: impl FnOnce(&mut Scene), aspect: f32, fail: &dyn Fn(String) -> CoreError) -> Result<Scene, CoreError> {
    if !(aspect.is_finite() && aspect > 0.0) {
        return Err(fail(format!("aspect ratio {aspect} is not a positive number")));
    }
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO, 1.0, aspect, 0.1, 100.0));
    add(&mut s);
    let b = s.bounds();
    if b.is_empty() {
        return Err(fail("no geometry to frame: the model's bounding box is empty".into()));
    }
    let extent = b.extent().length();
    if !(extent.is_finite() && extent <= MAX_EXTENT && b.center().is_finite()) {
        return Err(fail(format!(
            "cannot frame the model: its bounding box {:?}..{:?} is larger than {MAX_EXTENT:e}",
            b.min.to_array(),
            b.max.to_array()
        )));
    }
    let radius = (extent * 0.5).max(1e-3);
    let eye = b.center() + Vec3::new(0.6, 0.45, 1.0).normalize() * radius * 2.4;
    s.camera = Camera::looking_at(eye, b.center(), 60f32.to_radians(), aspect, radius * 0.01, radius * 20.0);
    let ground = s.add_mesh(primitives::plane(radius * 8.0, radius * 8.0, 1, 4.0));
    let gm = s.add_material(Material {
        name: "ground".into(),
        albedo: Vec3::splat(0.5),
        roughness: 0.8,
        metallic: 0.0,
        ..Material::default()
    });
    s.add_draw(ground, gm, Mat4::from_translation(Vec3::new(b.center().x, b.min.y, b.center().z)));
    // A model that brings its own lights (glTF's KHR_lights_punctual) is lit by them alone.
    if s.sun.is_none() && s.point_lights.is_empty() && s.spot_lights.is_empty() {
        s.sun = Some(Sun::new(Vec3::new(-0.5, -1.0, -0.3).normalize(), Vec3::ONE, 3.0));
        s.point_lights.push(PointLight {
            position: eye,
            color: Vec3::ONE,
            intensity: 2.0,
            range: radius * 10.0,
            falloff: crate::punctual::Falloff::Smooth,
            shadows: false,
        });
    }
    s.ambient = Vec3::splat(0.1);
    if !s.camera.view_projection().is_finite() {
        return Err(fail(format!("cannot frame the model: the camera for radius {radius:e} is not finite")));
    }
    s.validate().map_err(|e| fail(e.to_string()))?;
    Ok(s)
}

/// The benchmark scene, `glfx --scene spheres`: 7 × 7 spheres (roughness 0 to 1 left to right,
/// metallic 0 to 1 front to back) on a grey ground under a high sun. Keep it exactly as
/// specified: it is the standard for comparisons (the peer renders the same).
pub fn spheres(aspect: f32) -> Scene {
    let cam = Camera::looking_at(Vec3::new(0.0, 4.0, 9.0), Vec3::ZERO, 60f32.to_radians(), aspect, 0.1, 100.0);
    let mut s = Scene::new(cam);
    // Full detail is the specified 64 x 32; the coarser levels are for the LOD presets.
    let sphere = s.add_mesh_with_lods(crate::lod::uv_sphere_levels(0.4, 64, 32));
    let material = |name: String, albedo: Vec3, roughness: f32, metallic: f32| Material {
        name,
        albedo,
        roughness,
        metallic,
        ..Material::default()
    };
    for row in 0..7 {
        for col in 0..7 {
            let roughness = (col as f32 / 6.0).max(crate::brdf::MIN_PERCEPTUAL_ROUGHNESS);
            let m = s.add_material(material(
                format!("sphere-{row}-{col}"),
                Vec3::new(0.8, 0.3, 0.2),
                roughness,
                row as f32 / 6.0,
            ));
            let pos = Vec3::new(col as f32 - 3.0, 0.4, row as f32 - 3.0);
            s.add_draw(sphere, m, Mat4::from_translation(pos));
        }
    }
    let ground = s.add_mesh(primitives::plane(20.0, 20.0, 1, 1.0));
    let gm = s.add_material(material("ground".into(), Vec3::splat(0.5), 0.8, 0.0));
    s.add_draw(ground, gm, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(-0.5, -1.0, -0.3).normalize(), Vec3::ONE, 3.0));
    s.ambient = Vec3::splat(0.1);
    s
}

/// Adds one procedural texture set ([`texgen::generate`] at `size`) as a material named after it.
pub fn textured_material(scene: &mut Scene, set: TextureSet, size: u32) -> MaterialId {
    let t = texgen::generate(set, size);
    let name = set.name();
    let albedo_map = Some(texture(scene, t.albedo, true, format!("{name}-albedo")));
    let roughness_map = Some(texture(scene, t.roughness, false, format!("{name}-roughness")));
    let metallic_map = Some(texture(scene, t.metallic, false, format!("{name}-metallic")));
    let normal_map = Some(texture(scene, t.normal, false, format!("{name}-normal")));
    scene.add_material(Material {
        name: name.into(),
        albedo: Vec3::ONE,
        albedo_map,
        roughness: 1.0,
        roughness_map,
        metallic: 1.0,
        metallic_map,
        normal_map,
        ..Material::default()
    })
}

fn texture(scene: &mut Scene, img: Image8, srgb: bool, label: String) -> TextureId {
    let source = TextureSource::Rgba8 { width: img.width, height: img.height, pixels: img.pixels };
    scene.add_texture(TextureDesc { source, srgb, label })
}
