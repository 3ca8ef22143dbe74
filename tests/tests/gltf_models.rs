//! The glTF models glfx's own code writes (`glfx_tests::test_models`, committed under
//! `assets/models/generated/`): the files are exactly what the code writes; they load with
//! every material feature; the sphere grid renders as the scene it describes, value for value;
//! and every texture slot of the textured bunny changes its frame.

use glam::{Mat4, Vec3};
use glfx_core::{AlphaMode, Camera, Material, Scene, Sun};
use glfx_tests::test_models::{self, generated_dir};
use glfx_tests::with_gl;

/// The largest difference between two loaded models' vertex data, or `None` when their shape,
/// materials or textures differ.
fn model_difference(a: &glfx_core::GltfModel, b: &glfx_core::GltfModel) -> Option<f32> {
    let same = a.meshes.len() == b.meshes.len()
        && a.materials == b.materials
        && a.material_textures == b.material_textures
        && a.textures == b.textures
        && a.meshes.iter().zip(&b.meshes).all(|(x, y)| x.data.indices == y.data.indices && x.material == y.material);
    if !same {
        return None;
    }
    let mut worst: f32 = 0.0;
    for (x, y) in a.meshes.iter().zip(&b.meshes) {
        let (x, y) = (&x.data, &y.data);
        for (p, q) in x.positions.iter().zip(&y.positions).chain(x.normals.iter().zip(&y.normals)) {
            worst = worst.max((*p - *q).abs().max_element());
        }
        for (p, q) in x.uvs.iter().zip(&y.uvs) {
            worst = worst.max((*p - *q).abs().max_element());
        }
    }
    Some(worst)
}

#[test]
fn generated_files_are_what_the_code_writes() {
    // Compared as loaded models: the meshes come from sin, cos and atan2, whose last bit
    // differs between C libraries (the Windows build's mingw against glibc), so the bytes
    // may too. Everything else must match exactly, the vertex data within 1e-5.
    for (name, text) in test_models::all() {
        let path = generated_dir().join(name);
        if std::env::var_os("GLFX_REGENERATE").is_some() {
            std::fs::write(&path, &text).unwrap();
        }
        let written = glfx_core::gltf_load::parse_gltf(text.as_bytes(), &path).unwrap_or_else(|e| panic!("{e}"));
        let committed = glfx_core::load_gltf(&path).unwrap_or_else(|e| panic!("{e}"));
        let diff = model_difference(&written, &committed);
        assert!(
            diff.is_some_and(|d| d < 1e-5),
            "{} differs from what glfx_tests::test_models writes ({diff:?}); rerun with GLFX_REGENERATE=1 to rewrite it",
            path.display()
        );
        assert!(text.len() < 400_000, "{name}: {} bytes", text.len());
    }
}

fn load(name: &str) -> glfx_core::GltfModel {
    glfx_core::load_gltf(&generated_dir().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn models_load_with_their_materials() {
    let b = load("box.gltf");
    assert_eq!((b.meshes.len(), b.meshes[0].data.indices.len() / 3), (1, 12));
    assert!(b.warnings.is_empty(), "{:?}", b.warnings);
    let s = load("metal_rough_spheres.gltf");
    assert_eq!(s.meshes.len(), 25);
    for (i, m) in s.materials.iter().enumerate() {
        let (metallic, roughness) = test_models::sphere_grid_factors(i as u32 / 5, i as u32 % 5);
        assert_eq!((m.metallic, m.roughness), (metallic, roughness), "{}", m.name);
    }
    let bunny = load("bunny_textured.gltf");
    assert!(bunny.warnings.is_empty(), "{:?}", bunny.warnings);
    let maps = bunny.material_textures[0];
    for (what, map) in [
        ("albedo", maps.albedo),
        ("roughness", maps.roughness),
        ("metallic", maps.metallic),
        ("normal", maps.normal),
        ("occlusion", maps.occlusion),
        ("emissive", maps.emissive),
    ] {
        assert!(map.is_some(), "the bunny's {what} map");
    }
    let m = &bunny.materials;
    let t = m[0].uv_transform.expect("the base colour's KHR_texture_transform");
    assert!((t * Vec3::new(0.5, 0.25, 1.0) - Vec3::new(1.0, 0.5, 1.0)).length() < 1e-6, "scale 2: {t}");
    assert_eq!((m[0].occlusion_strength, m[0].emissive), (0.8, Vec3::splat(4.0)));
    assert_eq!((m[1].alpha_mode, m[2].alpha_mode), (AlphaMode::Mask { cutoff: 0.5 }, AlphaMode::Blend));
    assert!((m[2].opacity - 0.35).abs() < 1e-6);
}

#[test]
fn a_model_without_tangents_gets_mikktspace_ones() {
    // The generated files carry no TANGENT: the loader makes MikkTSpace tangents (glTF 2.0,
    // §3.7.2.1), the ones baked normal maps assume.
    for name in ["box.gltf", "bunny_textured.gltf"] {
        let m = &load(name).meshes[0].data;
        let want = glfx_core::mikktspace::mikktspace_tangents(&m.positions, &m.normals, &m.uvs, &m.indices);
        let worst = m.tangents.iter().zip(&want).map(|(a, b)| (*a - *b).abs().max_element()).fold(0.0f32, f32::max);
        assert!(worst < 1e-6, "{name}: tangents differ from MikkTSpace's by {worst}");
        assert!(m.tangents.iter().all(|t| t.w.abs() == 1.0 && (t.truncate().length() - 1.0).abs() < 1e-4), "{name}");
    }
}

fn render(ctx: &glfx_gl::Context, scene: &Scene, n: u32) -> Vec<f32> {
    glfx_tests::quad::lit_frame(ctx, scene, n, false)
}

fn lit(camera: Camera) -> Scene {
    let mut s = Scene::new(camera);
    s.sun = Some(Sun::new(Vec3::new(-0.3, -0.8, -0.5).normalize(), Vec3::ONE, 3.0));
    s.ambient = Vec3::splat(0.2);
    s
}

#[test]
fn the_sphere_grid_renders_as_the_scene_it_describes() {
    with_gl(|ctx| {
        let camera = Camera::looking_at(Vec3::new(0.0, 0.0, 5.6), Vec3::ZERO, 1.0, 1.0, 0.1, 50.0);
        let mut from_file = lit(camera);
        from_file.add_gltf(load("metal_rough_spheres.gltf"));
        let mut direct = lit(camera);
        let mesh = direct.add_mesh(test_models::grid_sphere());
        for r in 0..5 {
            for c in 0..5 {
                let (metallic, roughness) = test_models::sphere_grid_factors(r, c);
                let albedo = Vec3::new(0.9, 0.6, 0.5);
                let m = direct.add_material(Material { albedo, metallic, roughness, ..Material::default() });
                direct.add_draw(mesh, m, Mat4::from_translation(test_models::sphere_grid_position(r, c)));
            }
        }
        let (a, b) = (render(ctx, &from_file, 128), render(ctx, &direct, 128));
        let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0f32, f32::max);
        let covered = a.chunks(4).filter(|p| p[0] > 0.0).count();
        println!(
            "sphere grid: the file's frame against the direct scene's: worst {worst:.2e}, {covered} pixels covered"
        );
        assert!(covered > 128 * 128 / 4, "the spheres cover {covered} pixels");
        // The loader bakes each node's translation into the positions; the direct scene keeps
        // it in the model matrix: the rounding differs (measured 4.5e-4 of values up to ~1).
        assert!(worst < 1e-3, "the loaded grid differs by {worst}");
    });
}

#[test]
fn every_texture_slot_of_the_bunny_changes_its_frame() {
    with_gl(|ctx| {
        let camera = Camera::looking_at(Vec3::new(0.3, 0.8, 2.4), Vec3::new(0.0, 0.45, 0.0), 1.0, 1.0, 0.1, 20.0);
        let mut full = lit(camera);
        // A brighter ambient, so that the occlusion map (ambient only) shows.
        full.ambient = Vec3::splat(0.8);
        full.add_gltf(load("bunny_textured.gltf"));
        let reference = render(ctx, &full, 128);
        assert!(reference.iter().all(|v| v.is_finite()), "NaN or Inf");
        type Strip = fn(&mut Material);
        let strips: [(&str, Strip); 7] = [
            ("base colour", |m| m.albedo_map = None),
            ("metallic", |m| m.metallic_map = None),
            ("roughness", |m| m.roughness_map = None),
            ("normal", |m| m.normal_map = None),
            ("occlusion", |m| m.occlusion_map = None),
            ("emissive", |m| m.emissive_map = None),
            ("texture transform", |m| m.uv_transform = None),
        ];
        for (what, strip) in strips {
            let mut s = full.clone();
            strip(&mut s.materials[0]);
            let px = render(ctx, &s, 128);
            let diff: Vec<f32> = px.iter().zip(&reference).map(|(a, b)| (a - b).abs()).collect();
            let mean = diff.iter().sum::<f32>() / diff.len() as f32;
            let max = diff.iter().cloned().fold(0.0f32, f32::max);
            println!("without the {what}: mean change {mean:.4}, largest {max:.3}");
            assert!(mean > 5e-4 && max > 0.05, "the {what} barely changes the frame ({mean}, {max})");
        }
    });
}
