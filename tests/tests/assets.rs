//! Missing and corrupt assets: a missing texture falls back to a 1-pixel default (with a
//! warning) and the frame still renders; a corrupt image or OBJ is an error naming the file.

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun, TextureDesc, TextureSource};
use glfx_gl::{Framebuffer, Texture2D, TextureDesc as GlDesc, TextureFormat};
use glfx_tests::with_gl;

use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;

fn file_texture(scene: &mut Scene, path: &str, srgb: bool) -> glfx_core::TextureId {
    scene.add_texture(TextureDesc { source: TextureSource::File(path.into()), srgb, label: path.into() })
}

#[test]
fn missing_textures_fall_back_and_the_frame_renders() {
    with_gl(|ctx| {
        let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 2.0, 2.0), Vec3::ZERO, 1.0, 1.0, 0.1, 10.0));
        let albedo = file_texture(&mut s, "/nonexistent/albedo.png", true);
        let normal = file_texture(&mut s, "/nonexistent/normal.png", false);
        let mat = s.add_material(Material {
            albedo: Vec3::new(0.8, 0.2, 0.1),
            albedo_map: Some(albedo),
            normal_map: Some(normal),
            ..Material::default()
        });
        let cube = s.add_mesh(primitives::cube(1.0));
        s.add_draw(cube, mat, Mat4::IDENTITY);
        s.sun = Some(Sun::new(Vec3::new(0.0, -1.0, -0.5).normalize(), Vec3::ONE, 3.0));
        let gpu = GpuScene::new(ctx, &s).expect("missing files are not fatal");
        let t = gpu.texture(albedo).unwrap();
        assert_eq!(t.size(), (1, 1), "the fallback is one pixel");
        assert_eq!(t.read_rgba8(0)[..4], [255, 255, 255, 255], "albedo falls back to white (the factor shows)");
        assert_eq!(gpu.texture(normal).unwrap().read_rgba8(0)[..4], [128, 128, 255, 255], "normal falls back to flat");
        let color = Texture2D::new(ctx, &GlDesc::target(64, 64, TextureFormat::Rgba16f, "c")).unwrap();
        let depth = Texture2D::new(ctx, &GlDesc::target(64, 64, TextureFormat::Depth24, "d")).unwrap();
        let fb = Framebuffer::new(ctx, vec![color], Some(depth), "fb").unwrap();
        fb.clear([0.0; 4]);
        Pbr::new(ctx, PbrSettings::HIGH).unwrap().render(&gpu, &Frame::new(&s, &s.camera, None), &fb).unwrap();
        let px = fb.read_rgba_f32(0);
        let lit = px.chunks(4).filter(|p| p[0] > p[2] && p[0] > 0.05).count();
        assert!(lit > 300, "the cube renders with its scalar albedo ({lit} reddish pixels)");
    });
}

#[test]
fn a_corrupt_image_is_an_error_naming_the_file() {
    with_gl(|ctx| {
        let path = std::env::temp_dir().join(format!("glfx-corrupt-{}.png", std::process::id()));
        std::fs::write(&path, b"\x89PNG\r\n\x1a\nthis is not a png").unwrap();
        let err = match Texture2D::load(ctx, &path, true) {
            Ok(_) => panic!("a corrupt PNG must not load"),
            Err(e) => e.to_string(),
        };
        assert!(err.contains(&path.display().to_string()), "{err}");
        let fallback = Texture2D::load_or_default(ctx, &path, true, [1, 2, 3, 4]).unwrap();
        assert_eq!(fallback.read_rgba8(0)[..4], [1, 2, 3, 4]);
        let _ = std::fs::remove_file(&path);
    });
}

#[test]
fn a_corrupt_obj_names_the_file_and_line() {
    let path = std::env::temp_dir().join(format!("glfx-corrupt-{}.obj", std::process::id()));
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n").unwrap();
    let err = glfx_core::load_obj(&path).expect_err("a corrupt OBJ must not load").to_string();
    assert!(err.contains(&path.display().to_string()) && err.contains(":3"), "{err}");
    let _ = std::fs::remove_file(&path);
}

#[test]
fn the_committed_models_load() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/models");
    for (name, tris) in [("dragon_11k.obj", 11_102), ("dragon_48k.obj", 47_794), ("bunny.obj", 3_674)] {
        let m = glfx_core::load_obj(&dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        let t: usize = m.meshes.iter().map(|m| m.data.triangle_count()).sum();
        assert_eq!(t, tris, "{name}");
        for mesh in &m.meshes {
            assert!(mesh.data.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4), "{name}: smooth normals");
        }
    }
}
