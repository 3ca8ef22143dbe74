//! Normal mapping: a plane with a known analytic bump map under a known sun matches the shading
//! the CPU computes from the exact analytic normal, with correct handedness on mirrored UVs.

use glam::{Mat4, Vec2, Vec3, Vec4};
use glfx_core::brdf::evaluate_vectors;
use glfx_core::texgen::bump_normal_map;
use glfx_core::{primitives, Camera, Material, Scene, Sun, TextureDesc as CoreTex, TextureSource};
use glfx_gl::{Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;

const SIZE: u32 = 128;
const SUN: Vec3 = Vec3::new(-0.3, -1.0, -0.2);

fn scene(mirror_u: bool) -> (Scene, glfx_core::texgen::AnalyticBump) {
    scene_with_handedness(mirror_u, false)
}

/// The plane with its tangents' handedness `w` negated when `flip_handedness` (the bitangent
/// then points the wrong way: the bug a wrong sign in the tangent generator, the mesh transform
/// or the shader's `B = w · cross(N, T)` would cause).
fn scene_with_handedness(mirror_u: bool, flip_handedness: bool) -> (Scene, glfx_core::texgen::AnalyticBump) {
    let cam = Camera::looking_at(Vec3::new(0.0, 2.2, 0.8), Vec3::ZERO, 1.0, 1.0, 0.1, 10.0);
    let mut s = Scene::new(cam);
    let mut plane = primitives::plane(2.0, 2.0, 8, 1.0);
    if mirror_u {
        plane.uvs.iter_mut().for_each(|uv| uv.x = 1.0 - uv.x);
        plane.compute_tangents();
        assert!(plane.tangents.iter().all(|t| t.w == -1.0), "mirrored u gives handedness -1");
    }
    if flip_handedness {
        plane.tangents.iter_mut().for_each(|t| t.w = -t.w);
    }
    let mesh = s.add_mesh(plane);
    let (img, bump) = bump_normal_map(256, 0.03, 2);
    let source = TextureSource::Rgba8 { width: img.width, height: img.height, pixels: img.pixels };
    let tex = s.add_texture(CoreTex { source, srgb: false, label: "bump".into() });
    let m = s.add_material(Material {
        albedo: Vec3::splat(0.8),
        roughness: 0.7,
        normal_map: Some(tex),
        ..Material::default()
    });
    s.add_draw(mesh, m, Mat4::IDENTITY);
    s.sun = Some(Sun::new(SUN.normalize(), Vec3::ONE, 2.0));
    s.ambient = Vec3::ZERO;
    (s, bump)
}

fn render(ctx: &glfx_gl::Context, s: &Scene, normal_maps: bool) -> Vec<f32> {
    let color = Texture2D::new(ctx, &TextureDesc::target(SIZE, SIZE, TextureFormat::Rgba32f, "c")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(SIZE, SIZE, TextureFormat::Depth24, "d")).unwrap();
    let fb = Framebuffer::new(ctx, vec![color], Some(depth), "nm").unwrap();
    fb.clear([0.0; 4]);
    let gpu = GpuScene::new(ctx, s).unwrap();
    let mut pbr = Pbr::new(ctx, PbrSettings { normal_maps, ..PbrSettings::HIGH }).unwrap();
    pbr.render(&gpu, &Frame::new(s, &s.camera, None), &fb).unwrap();
    fb.read_rgba_f32(0)
}

/// The world point on y = 0 seen through pixel (x, y), if it lies on the 2x2 plane.
fn plane_point(cam: &Camera, x: u32, y: u32) -> Option<Vec3> {
    let inv = cam.view_projection().inverse();
    let ndc = Vec2::new((x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0, (y as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0);
    let a = inv * Vec4::new(ndc.x, ndc.y, -1.0, 1.0);
    let b = inv * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
    let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
    let t = a.y / (a.y - b.y);
    let p = a + (b - a) * t;
    (p.x.abs() < 0.97 && p.z.abs() < 0.97).then_some(p)
}

/// Relative error statistics of the GPU image against the CPU shading of the analytic normal.
fn compare(s: &Scene, bump: &glfx_core::texgen::AnalyticBump, px: &[f32], mirror_u: bool) -> (f32, usize, usize) {
    let sun = s.sun.unwrap();
    let (mut worst, mut over, mut n) = (0f32, 0, 0);
    for y in (0..SIZE).step_by(3) {
        for x in (0..SIZE).step_by(3) {
            let Some(p) = plane_point(&s.camera, x, y) else { continue };
            let u = p.x / 2.0 + 0.5;
            let uv = Vec2::new(if mirror_u { 1.0 - u } else { u }, 0.5 - p.z / 2.0);
            let tn = bump.normal(uv);
            let t = if mirror_u { -Vec3::X } else { Vec3::X };
            let world_n = (t * tn.x + Vec3::NEG_Z * tn.y + Vec3::Y * tn.z).normalize();
            let v = (s.camera.position - p).normalize();
            let cpu = evaluate_vectors(world_n, v, -sun.direction, 0.7, 0.0, Vec3::splat(0.8)) * sun.intensity;
            let gpu = px[((y * SIZE + x) * 4) as usize];
            let err = (gpu - cpu.x).abs() / cpu.x.max(0.05);
            worst = worst.max(err);
            over += (err > 0.02) as usize;
            n += 1;
        }
    }
    (worst, over, n)
}

#[test]
fn bump_map_shading_matches_the_analytic_normal() {
    with_gl(|ctx| {
        for mirror_u in [false, true] {
            let (s, bump) = scene(mirror_u);
            let px = render(ctx, &s, true);
            let (worst, over, n) = compare(&s, &bump, &px, mirror_u);
            println!("mirror_u={mirror_u}: {n} samples, max relative error {worst:.4}, {over} over 2%");
            assert!(n > 800, "enough samples ({n})");
            // Tolerance: 2% relative per sample (8-bit normals, bilinear filtering between
            // texels), at most 0.5% of samples over it, none over 5%.
            assert!(worst < 0.05, "max relative error {worst}");
            assert!((over as f64) < 0.005 * n as f64, "{over}/{n} samples over 2%");
        }
    });
}

/// The smallest maximum error a wrong handedness must produce for the comparison above to count
/// as catching it: measured 20.6% (20.5% with mirrored UVs), with 79% of the samples over 2%. A
/// shader that ignores `w` fails this test (and the mirrored case of the accuracy test).
const MIN_WRONG_HANDEDNESS_ERROR: f32 = 0.1;

#[test]
fn a_wrong_handedness_is_caught() {
    with_gl(|ctx| {
        for mirror_u in [false, true] {
            let (s, bump) = scene_with_handedness(mirror_u, true);
            let px = render(ctx, &s, true);
            // Compared with the shading of the correct frame, as in the accuracy test.
            let (worst, over, n) = compare(&s, &bump, &px, mirror_u);
            println!(
                "mirror_u={mirror_u}, handedness flipped: {n} samples, max relative error {worst:.4}, {over} over 2%"
            );
            assert!(n > 800, "enough samples ({n})");
            assert!(
                worst > MIN_WRONG_HANDEDNESS_ERROR,
                "mirror_u={mirror_u}: a flipped handedness gives only {worst:.4} max error"
            );
            assert!(over as f64 > 0.5 * n as f64, "mirror_u={mirror_u}: only {over}/{n} samples over 2%");
        }
    });
}

#[test]
fn without_normal_maps_the_shading_is_measurably_different() {
    with_gl(|ctx| {
        let (s, bump) = scene(false);
        let flat = render(ctx, &s, false);
        let (_, over, n) = compare(&s, &bump, &flat, false);
        assert!(over as f64 > 0.3 * n as f64, "the bump must matter: only {over}/{n} samples differ by 2%");
    });
}
