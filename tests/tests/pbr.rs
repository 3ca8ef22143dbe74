//! The lit pass against the CPU reference (`glfx_core::brdf`), its extremes, and batching.

use glam::{Mat4, Vec3};
use glfx_core::brdf::{evaluate, BrdfInput, FP16_MAX};
use glfx_core::{primitives, Camera, Material, PointLight, Scene, Sun};
use glfx_gl::{Framebuffer, Shader, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::gl;
use glfx_tests::with_gl;

use glfx_effects::common::FullscreenTriangle;
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;

const GRID: u32 = 256;

/// Largest relative error of the GLSL BRDF against the CPU one (values under 5e-3 compared in
/// absolute terms). Both sides compute bit-identical inputs from the pixel position (the grid
/// includes n·h = 1 exactly), so what remains is f32 rounding inside the formulas: measured
/// 3.3e-7 on llvmpipe. Writing PI as 3.1415 (2.9e-5) fails it; the old bound, 1e-3, did not.
const MAX_RELATIVE_ERROR: f32 = 3e-6;

/// The BRDF parameters of pixel (x, y), taken from the bits of the position: x = roughness (3
/// bits) | n·v (3) | n·h (2); y = metallic (1) | albedo (1) | n·l (3) | v·h (3). Every value is
/// a small fraction, computed identically by `BRDF_GRID_GLSL`; the grid includes roughness 0 and
/// 1, n·v = 0 (grazing), n·l <= 0 and n·h = 1 (the GGX peak).
fn grid_params(x: u32, y: u32) -> BrdfInput {
    let roughness = (x >> 5) as f32 / 7.0;
    let n_dot_v = ((x >> 2) & 7) as f32 / 7.0;
    let n_dot_h = 0.25 + 0.75 * (x & 3) as f32 / 3.0;
    let metallic = (y >> 7) as f32;
    let albedo = if (y >> 6) & 1 == 0 { Vec3::new(0.9, 0.5, 0.1) } else { Vec3::new(0.0, 1.0, 0.0) };
    let n_dot_l = ((y >> 3) & 7) as f32 / 7.0 * 1.2 - 0.2;
    let v_dot_h = (y & 7) as f32 / 7.0;
    BrdfInput { n_dot_v, n_dot_l, n_dot_h, v_dot_h, perceptual_roughness: roughness, metallic, albedo }
}

const BRDF_GRID_GLSL: &str = r#"
#include "../common/brdf.glsl"
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
out vec4 o;
void main() {
    uint x = uint(gl_FragCoord.x), y = uint(gl_FragCoord.y);
    float roughness = float(x >> 5u) / 7.0;
    float n_dot_v = float((x >> 2u) & 7u) / 7.0;
    float n_dot_h = 0.25 + 0.75 * float(x & 3u) / 3.0;
    float metallic = float(y >> 7u);
    vec3 albedo = ((y >> 6u) & 1u) == 0u ? vec3(0.9, 0.5, 0.1) : vec3(0.0, 1.0, 0.0);
    float n_dot_l = float((y >> 3u) & 7u) / 7.0 * 1.2 - 0.2;
    float v_dot_h = float(y & 7u) / 7.0;
    vec3 c = brdf_eval(n_dot_v, n_dot_l, n_dot_h, v_dot_h, roughness, metallic, albedo);
    o = vec4(min(c, vec3(65504.0)), 1.0);
}
"#;

#[test]
fn glsl_brdf_matches_the_cpu_reference() {
    with_gl(|ctx| {
        glfx_effects::register_shaders(ctx);
        ctx.shaders().borrow_mut().add_embedded(&[("test/brdf_grid.glsl", BRDF_GRID_GLSL)]);
        let shader = Shader::load(ctx, "test/brdf_grid.glsl", &[]).unwrap();
        let tex = Texture2D::new(ctx, &TextureDesc::target(GRID, GRID, TextureFormat::Rgba32f, "brdf")).unwrap();
        let fb = Framebuffer::new(ctx, vec![tex], None, "brdf").unwrap();
        let _p = shader.bind();
        FullscreenTriangle::new(ctx).draw_to(&fb);
        let px = fb.read_rgba_f32(0);
        let (mut worst, mut worst_at, mut over) = (0f32, (0, 0), 0usize);
        for y in 0..GRID {
            for x in 0..GRID {
                let cpu = evaluate(&grid_params(x, y));
                let i = ((y * GRID + x) * 4) as usize;
                for c in 0..3 {
                    let (g, e) = (px[i + c], cpu[c]);
                    assert!(g.is_finite(), "pixel ({x},{y}) is {g}");
                    // Relative error, with values under 5e-3 compared in absolute terms.
                    let err = (g - e).abs() / (e.abs().max(5e-3));
                    over += (err > MAX_RELATIVE_ERROR) as usize;
                    if err > worst {
                        worst = err;
                        worst_at = (x, y);
                    }
                }
            }
        }
        let frac = over as f64 / (GRID * GRID * 3) as f64;
        println!(
            "GLSL vs CPU BRDF: max relative error {worst:.2e} at {worst_at:?}; {:.3}% over {MAX_RELATIVE_ERROR:.0e}",
            frac * 100.0
        );
        // Tolerance: every value within MAX_RELATIVE_ERROR (absolute below 5e-3), for the same
        // inputs on both sides.
        assert!(
            worst < MAX_RELATIVE_ERROR,
            "GLSL BRDF differs from the CPU by {worst:.2e} (relative) at {worst_at:?}, bound {MAX_RELATIVE_ERROR:.0e}"
        );
        assert_eq!(over, 0, "{:.3}% of values differ by more than {MAX_RELATIVE_ERROR:.0e} relative", frac * 100.0);
    });
}

fn material(albedo: Vec3, roughness: f32, metallic: f32) -> Material {
    Material { albedo, roughness, metallic, ..Material::default() }
}

fn render(ctx: &glfx_gl::Context, scene: &Scene, size: u32, settings: PbrSettings) -> Vec<f32> {
    let color = Texture2D::new(ctx, &TextureDesc::target(size, size, TextureFormat::Rgba16f, "hdr")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(size, size, TextureFormat::Depth24, "depth")).unwrap();
    let fb = Framebuffer::new(ctx, vec![color], Some(depth), "hdr").unwrap();
    fb.clear([0.0; 4]);
    let gpu = GpuScene::new(ctx, scene).unwrap();
    let mut pbr = Pbr::new(ctx, settings).unwrap();
    pbr.render(&gpu, &Frame::new(scene, &scene.camera, None), &fb).unwrap();
    fb.read_rgba_f32(0)
}

/// Roughness 0 and 1, metallic 0 and 1, albedo 0 and 1, grazing view, n·l <= 0, 1e5 light.
fn extreme_scene() -> Scene {
    let cam = Camera::looking_at(Vec3::new(0.0, 6.0, 0.01), Vec3::ZERO, 1.2, 1.0, 0.05, 50.0);
    let mut s = Scene::new(cam);
    let sphere = s.add_mesh(primitives::uv_sphere(0.45, 24, 12));
    let mut i = 0;
    for r in [0.0, 1.0] {
        for m in [0.0, 1.0] {
            for a in [0.0, 1.0] {
                let mat = s.add_material(material(Vec3::splat(a), r, m));
                let p = Vec3::new((i % 4) as f32 - 1.5, 0.0, (i / 4) as f32 - 0.5);
                s.add_draw(sphere, mat, Mat4::from_translation(p));
                i += 1;
            }
        }
    }
    let plane = s.add_mesh(primitives::plane(8.0, 8.0, 1, 1.0));
    let mat = s.add_material(material(Vec3::ONE, 0.0, 1.0));
    s.add_draw(plane, mat, Mat4::from_translation(Vec3::new(0.0, -0.5, 0.0)));
    s.sun = Some(Sun::new(Vec3::new(0.3, -1.0, 0.2).normalize(), Vec3::ONE, 1e5));
    s.point_lights.push(PointLight {
        position: Vec3::new(0.0, 0.6, 0.0),
        color: Vec3::ONE,
        intensity: 1e5,
        range: 3.0,
        falloff: glfx_core::Falloff::Smooth,
        shadows: false,
    });
    s.ambient = Vec3::splat(1e5);
    s
}

#[test]
fn extremes_give_no_nan_or_inf_and_stay_within_fp16() {
    with_gl(|ctx| {
        let px = render(ctx, &extreme_scene(), 128, PbrSettings::HIGH);
        assert!(px.iter().all(|v| v.is_finite()), "a pixel is NaN or Inf");
        let max = px.iter().cloned().fold(0f32, f32::max);
        assert!(max <= FP16_MAX, "max {max}");
        assert!(max >= 1e4, "the test must actually reach huge values (max {max})");
        let lit = px.chunks(4).filter(|p| p[0] > 0.0).count();
        assert!(lit > 128 * 128 / 2, "most pixels are lit ({lit})");
    });
}

#[test]
fn zero_normals_and_degenerate_tangents_stay_finite() {
    with_gl(|ctx| {
        let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 2.0, 2.0), Vec3::ZERO, 1.0, 1.0, 0.1, 10.0));
        let mut mesh = primitives::cube(1.0);
        mesh.normals.iter_mut().for_each(|n| *n = Vec3::ZERO);
        mesh.tangents.iter_mut().for_each(|t| *t = glam::Vec4::ZERO);
        let id = s.add_mesh(mesh);
        let flat = [128u8, 128, 255, 255].repeat(4);
        let tex = s.add_texture(glfx_core::TextureDesc {
            source: glfx_core::TextureSource::Rgba8 { width: 2, height: 2, pixels: flat },
            srgb: false,
            label: "flat".into(),
        });
        let mat = s.add_material(Material { normal_map: Some(tex), ..material(Vec3::ONE, 0.0, 0.0) });
        s.add_draw(id, mat, Mat4::IDENTITY);
        s.sun = Some(Sun::new(Vec3::new(0.0, -1.0, -1.0).normalize(), Vec3::ONE, 3.0));
        let px = render(ctx, &s, 64, PbrSettings::HIGH);
        assert!(px.iter().all(|v| v.is_finite()), "zero normals produced NaN/Inf");
        assert!(px.chunks(4).filter(|p| p[0] > 0.0).count() > 200, "the cube is drawn");
    });
}

/// 120 objects, 3 materials: 3 draw groups, and the batched image equals a per-object render.
#[test]
fn batching_groups_by_material_and_matches_per_object_draws() {
    with_gl(|ctx| {
        let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 9.0, 9.0), Vec3::ZERO, 1.0, 1.0, 0.1, 50.0));
        let cube = s.add_mesh(primitives::cube(0.5));
        let sphere = s.add_mesh(primitives::uv_sphere(0.3, 12, 6));
        let mats: Vec<_> =
            (0..3).map(|i| s.add_material(material(Vec3::new(0.2 + i as f32 * 0.3, 0.5, 0.3), 0.5, 0.0))).collect();
        for i in 0..120 {
            let p = Vec3::new((i % 12) as f32 - 5.5, 0.0, (i / 12) as f32 - 4.5);
            s.add_draw(if i % 2 == 0 { cube } else { sphere }, mats[i % 3], Mat4::from_translation(p));
        }
        s.sun = Some(Sun::new(Vec3::new(-0.3, -1.0, -0.4).normalize(), Vec3::ONE, 3.0));
        let gpu = GpuScene::new(ctx, &s).unwrap();
        assert_eq!(gpu.groups().len(), 3, "one group per material");
        assert_eq!(gpu.object_count(), 120);
        let batched = render(ctx, &s, 96, PbrSettings::HIGH);
        // Reference: one scene per object, drawn additively is not equal; instead render each
        // material's objects as separate scenes into the same depth-tested target.
        let color = Texture2D::new(ctx, &TextureDesc::target(96, 96, TextureFormat::Rgba16f, "ref")).unwrap();
        let depth = Texture2D::new(ctx, &TextureDesc::target(96, 96, TextureFormat::Depth24, "ref-d")).unwrap();
        let fb = Framebuffer::new(ctx, vec![color], Some(depth), "ref").unwrap();
        fb.clear([0.0; 4]);
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        for item in &s.items {
            let mut one = s.clone();
            one.items = vec![*item];
            let g = GpuScene::new(ctx, &one).unwrap();
            pbr.render(&g, &Frame::new(&one, &one.camera, None), &fb).unwrap();
        }
        let reference = fb.read_rgba_f32(0);
        let differing = batched.chunks(4).zip(reference.chunks(4)).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{differing} pixels differ between batched and per-object draws");
        unsafe { gl::Finish() };
    });
}
