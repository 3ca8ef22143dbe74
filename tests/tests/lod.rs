//! Levels of detail: the default preset's bound (0.5 px) keeps the benchmark scene's frame
//! within a stated error of full detail, and the LOD frame is pinned by a golden image.

use glam::{Mat4, Vec3};
use glfx_core::image_diff::{image_error, ImageError};
use glfx_core::{lod, primitives, Camera, Material, Scene, Sun};
use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_effects::shadow::{ShadowMap, ShadowSettings, ShadowSource};
use glfx_effects::tonemap::{Tonemap, TonemapSettings};
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::{assert_golden, with_gl, Tolerance};

const W: u32 = 256;
const H: u32 = 144;

/// The benchmark scene ("spheres": 7 × 7 spheres of 64 × 32 on a ground), with sphere levels.
fn spheres() -> Scene {
    let cam =
        Camera::looking_at(Vec3::new(0.0, 4.0, 9.0), Vec3::ZERO, 60f32.to_radians(), W as f32 / H as f32, 0.1, 100.0);
    let mut s = Scene::new(cam);
    let sphere = s.add_mesh_with_lods(lod::uv_sphere_levels(0.4, 64, 32));
    for row in 0..7 {
        for col in 0..7 {
            let m = s.add_material(Material {
                albedo: Vec3::new(0.8, 0.3, 0.2),
                roughness: (col as f32 / 6.0).max(glfx_core::brdf::MIN_PERCEPTUAL_ROUGHNESS),
                metallic: row as f32 / 6.0,
                ..Material::default()
            });
            s.add_draw(sphere, m, Mat4::from_translation(Vec3::new(col as f32 - 3.0, 0.4, row as f32 - 3.0)));
        }
    }
    let ground = s.add_mesh(primitives::plane(20.0, 20.0, 1, 1.0));
    let g = s.add_material(Material { albedo: Vec3::splat(0.5), roughness: 0.8, ..Material::default() });
    s.add_draw(ground, g, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(-0.5, -1.0, -0.3).normalize(), Vec3::ONE, 3.0));
    s.ambient = Vec3::splat(0.1);
    s
}

/// The lit, shadowed (HIGH), tone-mapped frame at `max_error_px` (RGBA8) and its triangles.
fn frame(ctx: &Context, s: &Scene, max_error_px: f32) -> (Vec<u8>, usize) {
    let mut gpu = GpuScene::new(ctx, s).unwrap();
    gpu.select_lod(s, &s.camera, H, max_error_px);
    let mut shadow = ShadowMap::new(ctx, ShadowSettings::HIGH).unwrap();
    assert!(shadow.render(&gpu, &s.sun.unwrap(), &s.camera));
    let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
    hdr.clear_to([0.3, 0.4, 0.6, 1.0]);
    let frame = Frame::new(s, &s.camera, Some(&shadow as &dyn ShadowSource));
    Pbr::new(ctx, PbrSettings::HIGH).unwrap().render(&gpu, &frame, hdr.framebuffer()).unwrap();
    let out = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba8, "ldr")).unwrap();
    let out = Framebuffer::new(ctx, vec![out], None, "ldr").unwrap();
    Tonemap::new(ctx, (W, H), TonemapSettings::FILMIC).unwrap().apply(hdr.color(), &out).unwrap();
    (out.read_rgba8(0), gpu.triangle_count())
}

/// The default preset's bound and its stated error against full detail at 256 × 144.
/// Measured on llvmpipe: mean 0.296 codes, 0.849% of the pixels off by more than 5 codes,
/// PSNR 35.8 dB, with 10,978 of 194,434 triangles. The bounds are about 2x (3 dB); a 2 px
/// bound (mean 1.31, 3.6%, 27.7 dB) fails them.
const BOUND_PX: f32 = 0.5;
const MAX_MEAN_CODES: f64 = 0.6;
const MAX_OVER5: f64 = 0.02;
const MIN_PSNR_DB: f64 = 33.0;

#[test]
fn the_default_lod_bound_stays_within_its_stated_error_of_full_detail() {
    with_gl(|ctx| {
        let s = spheres();
        let (full, full_tris) = frame(ctx, &s, 0.0);
        assert_eq!(full_tris, 49 * 64 * 32 * 2 - 49 * 64 * 2 + 2, "0 px draws full detail");
        let (lod, tris) = frame(ctx, &s, BOUND_PX);
        let ImageError { mean, over5, psnr, .. } = image_error(&lod, &full);
        println!(
            "LOD {BOUND_PX} px at {W}x{H}: {tris} of {full_tris} triangles; mean {mean:.3} codes, {:.3}% > 5 codes, PSNR {psnr:.1} dB",
            over5 * 100.0
        );
        assert!(tris * 2 < full_tris, "the bound draws coarser levels ({tris} triangles)");
        assert!(mean <= MAX_MEAN_CODES && over5 <= MAX_OVER5 && psnr >= MIN_PSNR_DB, "LOD error too large");
        let report = assert_golden("lod_spheres_high", &lod, W, H, Tolerance::FILAMENT);
        println!("golden lod_spheres_high: max diff {:.4}, {} failing pixels", report.max_diff, report.failing);
    });
}
