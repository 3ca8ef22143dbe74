//! What glfx asks of the driver per frame (glfx-gl's `counting` feature), independent of the
//! driver's speed: for a static scene the lit pass issues the same GL calls for 100 objects as
//! for 10,000 (one indirect multi-draw per draw group), and uploads only the frame's uniforms.

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::post::{PostChain, PostInput, PostSettings, SceneDepth};
use glfx_effects::scene::GpuScene;
use glfx_gl::counters::{self, GlCounters};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

fn grid(n: usize) -> Scene {
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 60.0, 60.0), Vec3::ZERO, 1.0, 1.0, 0.1, 500.0));
    let cube = s.add_mesh(primitives::cube(0.5));
    let m = s.add_material(Material::default());
    let side = (n as f32).sqrt().ceil() as usize;
    for i in 0..n {
        let p = Vec3::new((i % side) as f32 - side as f32 / 2.0, 0.0, (i / side) as f32 - side as f32 / 2.0);
        s.add_draw(cube, m, Mat4::from_translation(p));
    }
    s.sun = Some(Sun::new(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE, 3.0));
    s
}

/// Counts for the third frame of the lit pass (the first two compile and warm up).
fn lit_frame_counts(ctx: &glfx_gl::Context, n: usize) -> GlCounters {
    let scene = grid(n);
    let gpu = GpuScene::new(ctx, &scene).unwrap();
    let mut pbr = Pbr::new(ctx, PbrSettings { shadows: false, ..PbrSettings::HIGH }).unwrap();
    let hdr = HdrTarget::new(ctx, (64, 64), HdrFormat::Rgba16f).unwrap();
    let frame = Frame::new(&scene, &scene.camera, None);
    for _ in 0..2 {
        pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
    }
    counters::reset();
    pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
    counters::get().expect("the tests build gfx-gl with the counting feature")
}

#[test]
fn lit_pass_calls_are_flat_in_the_object_count_and_uploads_are_uniforms_only() {
    with_gl(|ctx| {
        let few = lit_frame_counts(ctx, 100);
        let many = lit_frame_counts(ctx, 10_000);
        println!("lit pass per frame: 100 objects {few:?}, 10,000 objects {many:?}");
        assert!(few.calls > 20, "the counter sees the pass's calls ({few:?})");
        assert!(many.calls <= 2 * few.calls, "calls grow with objects: {few:?} -> {many:?}");
        assert!(many.upload_bytes <= 1024, "a static frame uploads uniforms only: {many:?}");
        assert_eq!(few.upload_bytes, many.upload_bytes, "the same uniforms whatever the object count");
    });
}

#[test]
fn the_post_chain_issues_a_bounded_call_list_and_the_guard_its_share() {
    with_gl(|ctx| {
        let (w, h) = (64, 48);
        let hdr = HdrTarget::new(ctx, (w, h), HdrFormat::Rgba16f).unwrap();
        hdr.clear();
        let out = target(ctx, w, h, glfx_gl::TextureFormat::Rgba8);
        let mut chain = PostChain::new(ctx, (w, h), PostSettings::default()).unwrap();
        let cam = Camera::looking_at(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.5, 0.0), 1.0, 1.0, 0.1, 100.0);
        let input = PostInput {
            color: hdr.color(),
            depth: Some(SceneDepth::standard(hdr.depth())),
            view_projection: cam.view_projection(),
            jitter: glam::Vec2::ZERO,
            motion: None,
            eye: cam.position,
            sun: Some(Sun::new(Vec3::new(0.0, -0.2, 1.0), Vec3::ONE, 20.0)),
        };
        for _ in 0..3 {
            chain.apply(&input, &out).unwrap();
        }
        counters::reset();
        chain.apply(&input, &out).unwrap();
        let c = counters::get().unwrap();
        println!("post chain per frame (bloom, scattering, flare, tone mapping): {c:?}");
        assert!(c.calls > 50 && c.calls < 1500, "{c:?}");
        assert!(c.upload_bytes < 4096, "{c:?}");
        counters::reset();
        drop(ctx.guard());
        let g = counters::get().unwrap();
        println!("one outermost state guard (record, baseline, restore): {g:?}");
        assert!(g.calls > 150 && g.calls < 400 && g.upload_bytes == 0, "{g:?}");
    });
}

/// View culling (`PbrSettings::cull_objects`): a camera low over a 10,000-cube grid sees a
/// wedge of it; the lit pass draws those (as at most 32 runs per group, objects in Morton
/// order) and the frame is the same, pixel for pixel. Measured on llvmpipe: 2,149 of 10,000
/// objects drawn, 2,073 of them reaching the frustum (the rest lie in merged gaps). Culling
/// also every object with x > 0 by mistake changes 4,172 pixels and fails.
#[test]
fn view_culling_draws_fewer_objects_and_the_same_frame() {
    with_gl(|ctx| {
        let mut scene = grid(10_000);
        scene.camera = Camera::looking_at(Vec3::new(0.0, 6.0, 12.0), Vec3::new(0.0, 0.0, 2.0), 1.0, 1.0, 0.1, 500.0);
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let hdr = HdrTarget::new(ctx, (128, 128), HdrFormat::Rgba16f).unwrap();
        let frame = Frame::new(&scene, &scene.camera, None);
        let render = |cull_objects: bool| {
            let mut pbr = Pbr::new(ctx, PbrSettings { shadows: false, cull_objects, ..PbrSettings::HIGH }).unwrap();
            hdr.clear_to([0.0, 0.0, 0.0, 1.0]);
            pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
            (hdr.color().read_rgba_f32(0), pbr.objects_drawn())
        };
        let (culled, drawn) = render(true);
        let (full, all) = render(false);
        let vp = scene.camera.view_projection();
        let bounds = |it: &glfx_core::DrawItem| scene.meshes[it.mesh.0 as usize].aabb().transformed(&it.transform);
        let visible = scene.items.iter().filter(|it| !bounds(it).outside_clip(&vp, true)).count();
        println!("view culling: {drawn} of {all} objects drawn, {visible} reach the frustum");
        let differ = culled.chunks(4).zip(full.chunks(4)).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "culling changed {differ} pixels");
        assert_eq!(all, 10_000);
        assert!(drawn >= visible && drawn * 4 < all, "the close camera sees a small part of the grid ({drawn})");
        assert!(full.chunks(4).any(|p| p[0] > 0.0), "the frame shows the grid");
    });
}
