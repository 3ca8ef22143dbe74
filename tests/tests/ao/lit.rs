//! The lit pass with ambient occlusion: the depth prepass gives the same frame as no prepass
//! (each pixel shaded once, none lost to the depth test), and the AO darkens the ambient term
//! only, never the sun's or a point light's.

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, PointLight, Scene, Sun};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

const N: u32 = 96;

fn scene(ambient: f32) -> Scene {
    let cam = Camera::looking_at(Vec3::new(2.0, 2.5, 4.0), Vec3::new(0.0, 0.3, 0.0), 0.9, 1.0, 0.05, 50.0);
    let mut s = Scene::new(cam);
    let m = |albedo: f32, roughness: f32, metallic: f32| Material {
        albedo: Vec3::splat(albedo),
        roughness,
        metallic,
        ..Material::default()
    };
    let (sphere, cube, plane) = (
        s.add_mesh(primitives::uv_sphere(0.5, 32, 16)),
        s.add_mesh(primitives::cube(0.8)),
        s.add_mesh(primitives::plane(10.0, 10.0, 4, 1.0)),
    );
    let (a, b) = (s.add_material(m(0.8, 0.4, 0.0)), s.add_material(m(0.6, 0.2, 1.0)));
    s.add_draw(sphere, a, Mat4::from_translation(Vec3::new(-0.6, 0.5, 0.0)));
    s.add_draw(cube, b, Mat4::from_translation(Vec3::new(0.7, 0.4, -0.3)));
    s.add_draw(plane, a, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(0.3, -1.0, 0.2).normalize(), Vec3::ONE, 3.0));
    s.point_lights.push(PointLight {
        position: Vec3::new(0.0, 1.2, 1.0),
        color: Vec3::ONE,
        intensity: 8.0,
        range: 4.0,
        falloff: glfx_core::Falloff::Smooth,
        shadows: false,
    });
    s.ambient = Vec3::splat(ambient);
    s
}

fn target(ctx: &Context) -> Framebuffer {
    let color = Texture2D::new(ctx, &TextureDesc::target(N, N, TextureFormat::Rgba16f, "hdr")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(N, N, TextureFormat::Depth24, "depth")).unwrap();
    Framebuffer::new(ctx, vec![color], Some(depth), "hdr").unwrap()
}

/// An AO texture of the target's size holding `v` everywhere.
fn flat_ao(ctx: &Context, v: u8) -> Texture2D {
    let t = Texture2D::new(ctx, &TextureDesc::target(N, N, TextureFormat::R8, "ao")).unwrap();
    t.upload_bytes(0, &vec![v; (N * N) as usize]);
    t
}

/// The frame of `s`, with the depth prepass and `ao` when given.
fn render(ctx: &Context, s: &Scene, ao: Option<&Texture2D>, prepass: bool) -> Vec<f32> {
    let fb = target(ctx);
    fb.clear([0.0; 4]);
    let gpu = GpuScene::new(ctx, s).unwrap();
    let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
    let mut frame = Frame::new(s, &s.camera, None);
    if prepass {
        pbr.render_depth(&gpu, &frame, &fb).unwrap();
        frame.depth_prepass = true;
    }
    frame.ao = ao;
    pbr.render(&gpu, &frame, &fb).unwrap();
    fb.read_rgba_f32(0)
}

#[test]
fn the_depth_prepass_changes_no_pixel() {
    with_gl(|ctx| {
        let s = scene(0.3);
        let plain = render(ctx, &s, None, false);
        let prepassed = render(ctx, &s, None, true);
        let differ = plain.iter().zip(&prepassed).filter(|(a, b)| a != b).count();
        assert!(plain.chunks(4).filter(|p| p[3] > 0.0).count() > (N * N / 2) as usize, "the scene fills the view");
        assert_eq!(differ, 0, "{differ} values differ with the prepass (a lost or doubled fragment)");
        // Unoccluded AO (all 1) is the frame without AO, exactly.
        let open = render(ctx, &s, Some(&flat_ao(ctx, 255)), true);
        assert_eq!(open, plain, "AO of 1 changes the frame");
    });
}

#[test]
fn ao_darkens_the_ambient_term_only() {
    with_gl(|ctx| {
        // Fully occluded AO removes the ambient term and nothing else: the frame equals the
        // scene without ambient light, the sun and the point light untouched.
        let closed = render(ctx, &scene(0.3), Some(&flat_ao(ctx, 0)), true);
        let no_ambient = render(ctx, &scene(0.0), None, false);
        let worst = closed.iter().zip(&no_ambient).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(worst < 1e-3, "AO 0 differs from no ambient by {worst}");
        // And it did darken something: the ambient term is there without AO.
        let lit = render(ctx, &scene(0.3), None, false);
        let darker = lit.iter().zip(&closed).filter(|(a, b)| *a > *b).count();
        assert!(darker > (N * N) as usize, "AO 0 darkened {darker} values");
    });
}
