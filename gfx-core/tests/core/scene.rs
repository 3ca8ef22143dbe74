use glfx_core::glam::{Mat4, Vec3};
use glfx_core::primitives::{cube, plane};
use glfx_core::scene::SceneStats;
use glfx_core::{Material, MaterialId, MeshId, Scene, Sun, TextureDesc, TextureId, TextureSource};

fn sample_scene() -> Scene {
    let mut s = Scene::default();
    let c = s.add_mesh(cube(2.0));
    let p = s.add_mesh(plane(10.0, 10.0, 1, 1.0));
    let t = s.add_texture(TextureDesc {
        source: TextureSource::Rgba8 { width: 2, height: 1, pixels: vec![255; 8] },
        srgb: true,
        label: "white".into(),
    });
    let m = s.add_material(Material { albedo_map: Some(t), ..Default::default() });
    s.add_draw(c, m, Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)));
    s.add_draw(p, m, Mat4::IDENTITY);
    s
}

#[test]
fn handles_bounds_and_stats() {
    let s = sample_scene();
    assert_eq!(s.mesh(MeshId(0)).unwrap().vertex_count(), 24);
    assert!(s.mesh(MeshId(5)).is_none());
    assert_eq!(s.material(MaterialId(0)).unwrap().roughness, 0.5);
    let b = s.bounds();
    assert_eq!(b.min, Vec3::new(-5.0, 0.0, -5.0));
    assert_eq!(b.max, Vec3::new(5.0, 2.0, 5.0));
    let st = s.stats();
    assert_eq!(
        st,
        SceneStats { items: 2, triangles: 14, meshes: 2, materials: 1, textures: 1, point_lights: 0, spot_lights: 0 }
    );
    s.validate().unwrap();
    assert!(Scene::default().bounds().is_empty());
}

#[test]
fn validate_catches_bad_handles() {
    let mut s = sample_scene();
    s.items[0].mesh = MeshId(7);
    assert!(s.validate().unwrap_err().to_string().contains("mesh 7"));
    let mut s = sample_scene();
    s.items[1].material = MaterialId(3);
    assert!(s.validate().unwrap_err().to_string().contains("material 3"));
    let mut s = sample_scene();
    s.materials[0].normal_map = Some(TextureId(9));
    assert!(s.validate().unwrap_err().to_string().contains("texture 9"));
    let mut s = sample_scene();
    s.textures[0].source = TextureSource::Rgba8 { width: 4, height: 4, pixels: vec![0; 3] };
    assert!(s.validate().unwrap_err().to_string().contains("4x4"));
    let mut s = sample_scene();
    s.meshes[0].indices.push(1000);
    assert!(s.validate().is_err());
}

#[test]
fn material_defaults_and_sun() {
    let m = Material::default();
    assert_eq!((m.albedo, m.roughness, m.metallic), (Vec3::splat(0.8), 0.5, 0.0));
    let sun = Sun::new(Vec3::new(0.0, -2.0, 0.0), Vec3::ONE, 3.0);
    assert_eq!(sun.direction, Vec3::NEG_Y);
    assert!((sun.elevation() - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
    assert!(sun.is_above_horizon());
    let set = Sun::new(Vec3::new(1.0, 0.2, 0.0), Vec3::ONE, 1.0);
    assert!(!set.is_above_horizon());
    let a = Sun::from_angles(0.3, 1.0, Vec3::ONE, 1.0);
    assert!((a.elevation() - 0.3).abs() < 1e-6);
    assert!(Sun::new(Vec3::ZERO, Vec3::ONE, 1.0).direction.is_finite());
}
