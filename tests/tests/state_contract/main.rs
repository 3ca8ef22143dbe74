//! The GL state contract (`glfx-effects` crate docs): every public pass leaves the host's GL state
//! exactly as it found it, and does not depend on host state it did not set.
//!
//! For each pass: run it on a clean context and read its output; then let a "host" set about 45
//! pieces of state to non-default values (a bound FBO pair, viewport, scissor on, colour mask
//! off for G and A, blending, rasterizer discard, polygon mode LINE, culling, sRGB writes, its
//! own program, VAO, buffers, textures and samplers on every unit, pixel-store state...), run
//! the pass again, read every piece back with `glGet*` and compare. The output must be
//! bit-identical to the clean run.

mod host;

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_effects::ao::{Ao, AoInput, AoSettings};
use glfx_effects::bloom::{Bloom, BloomSettings};
use glfx_effects::common::sun::sun_screen;
use glfx_effects::debug::{BufferOverlay, OverlayMode, TextOverlay};
use glfx_effects::flare::{Flare, FlareSettings};
use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::ibl::{environment, Ibl, IblSettings};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::post::{PostChain, PostInput, PostSettings, SceneDepth};
use glfx_effects::scattering::{Scattering, ScatteringSettings};
use glfx_effects::scene::GpuScene;
use glfx_effects::shadow::{ShadowMap, ShadowSettings, ShadowSource};
use glfx_effects::sky::{Sky, SkySource};
use glfx_effects::tonemap::{Blit, Tonemap, TonemapSettings};
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

use host::{assert_unchanged, snapshot, Host};

const W: u32 = 64;
const H: u32 = 48;

/// Fills `fb` with a value no pass writes, so a pass that skips pixels (a host scissor box or
/// colour mask leaking in) cannot pass by leaving the previous run's output in place.
fn poison(fb: &Framebuffer) {
    let _state = fb.context().guard();
    fb.clear([0.37, 0.37, 0.37, 0.37]);
}

/// Runs `pass` clean, then under the host's state; asserts the state is unchanged and the
/// output identical. `out` is poisoned before each run.
fn check(name: &str, out: &Framebuffer, mut pass: impl FnMut() -> Vec<f32>) {
    Host::reset();
    poison(out);
    let clean = pass();
    poison(out);
    let host = Host::new();
    host.set();
    let before = snapshot();
    let hosted = pass();
    let after = snapshot();
    assert_unchanged(&before, &after, name);
    let differ = clean.iter().zip(&hosted).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
    assert_eq!(differ, 0, "{name}: {differ} output values differ when the host's state is set");
    assert!(clean.iter().any(|v| *v != 0.0), "{name}: the pass drew something");
}

/// Asserts only the state part, for passes whose output goes where the host points it.
fn check_state(name: &str, pass: impl FnOnce()) {
    let host = Host::new();
    host.set();
    let before = snapshot();
    pass();
    assert_unchanged(&before, &snapshot(), name);
}

fn scene_input(ctx: &Context) -> (Texture2D, HdrTarget) {
    let px: Vec<f32> = (0..W * H)
        .flat_map(|i| {
            let (x, y) = ((i % W) as f32 / W as f32, (i / W) as f32 / H as f32);
            [4.0 * x, 2.0 * y, 0.5 + 8.0 * x * y, 1.0]
        })
        .collect();
    let tex = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba32f, "input")).unwrap();
    tex.upload_f32(0, &px);
    let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
    hdr.clear();
    (tex, hdr)
}

fn camera() -> Camera {
    Camera::looking_at(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.5, 0.0), 1.0, W as f32 / H as f32, 0.1, 100.0)
}

fn sun() -> Sun {
    Sun::new(Vec3::new(0.1, -0.2, 1.0), Vec3::ONE, 20.0)
}

#[test]
fn bloom_both_modes() {
    with_gl(|ctx| {
        let (input, _) = scene_input(ctx);
        let out = target(ctx, W, H, TextureFormat::Rgba32f);
        for s in [BloomSettings::HIGH, BloomSettings::LOW] {
            let mut bloom = Bloom::new(ctx, (W, H), s.clone()).unwrap();
            check(&format!("Bloom::apply ({:?})", s.mode), &out, || {
                bloom.apply(&input, &out).unwrap();
                out.read_rgba_f32(0)
            });
        }
    });
}

#[test]
fn scattering() {
    with_gl(|ctx| {
        let (input, hdr) = scene_input(ctx);
        let out = target(ctx, W, H, TextureFormat::Rgba32f);
        let mut s = Scattering::new(ctx, (W, H), ScatteringSettings::MEDIUM).unwrap();
        let cam = camera();
        let screen = sun_screen(cam.view_projection(), cam.position, sun().direction);
        assert!(s.is_visible(&screen));
        check("Scattering::apply", &out, || {
            s.apply(&input, hdr.depth(), &screen, Vec3::splat(20.0), &out).unwrap();
            out.read_rgba_f32(0)
        });
    });
}

#[test]
fn flare_query_and_apply() {
    with_gl(|ctx| {
        let (input, hdr) = scene_input(ctx);
        let out = target(ctx, W, H, TextureFormat::Rgba32f);
        let mut f = Flare::new(ctx, (W, H), FlareSettings::HIGH).unwrap();
        let cam = camera();
        let screen = sun_screen(cam.view_projection(), cam.position, sun().direction);
        check("Flare::query_visibility + apply", &out, || {
            f.query_visibility(hdr.framebuffer(), &screen);
            f.finish_queries();
            f.apply(&input, &screen, Vec3::splat(20.0), &out).unwrap();
            out.read_rgba_f32(0)
        });
        assert!(f.visibility() > 0.99, "the sun was visible to the query: {}", f.visibility());
    });
}

#[test]
fn tonemap_plain_and_auto_exposure() {
    with_gl(|ctx| {
        let (input, _) = scene_input(ctx);
        let out = target(ctx, W, H, TextureFormat::Rgba8);
        for s in [TonemapSettings::FILMIC, TonemapSettings::AUTO] {
            let mut tm = Tonemap::new(ctx, (W, H), s.clone()).unwrap();
            check(&format!("Tonemap::apply ({:?}, auto {})", s.operator, s.auto_exposure.is_some()), &out, || {
                tm.reset_adaptation();
                tm.apply(&input, &out).unwrap();
                out.read_rgba_f32(0)
            });
        }
    });
}

/// The chain's input: the colour, the HDR target's depth, the test camera and sun.
fn chain_input<'a>(input: &'a Texture2D, hdr: &'a HdrTarget) -> PostInput<'a> {
    let cam = camera();
    PostInput {
        color: input,
        depth: Some(SceneDepth::standard(hdr.depth())),
        view_projection: cam.view_projection(),
        jitter: glam::Vec2::ZERO,
        motion: None,
        eye: cam.position,
        sun: Some(sun()),
    }
}

#[test]
fn post_chain() {
    with_gl(|ctx| {
        let (input, hdr) = scene_input(ctx);
        let out = target(ctx, W, H, TextureFormat::Rgba8);
        let settings = PostSettings::default().with(ScatteringSettings::MEDIUM);
        let mut chain = PostChain::new(ctx, (W, H), settings).unwrap();
        let frame = chain_input(&input, &hdr);
        let records = ctx.state_records();
        chain.apply(&frame, &out).unwrap();
        assert_eq!(ctx.state_records() - records, 1, "the chain records the host state once, not per effect");
        unsafe { glfx_gl::gl::Finish() };
        check("PostChain::apply", &out, || {
            chain.apply(&frame, &out).unwrap();
            out.read_rgba_f32(0)
        });
        assert!(chain.stage::<Flare>().is_some_and(|f| f.visibility() > 0.99), "the flare ran");
    });
}

/// The MSAA target's clear and both resolves (the tone-mapped one binds a multisample texture
/// on unit 0, which the host also uses).
#[test]
fn msaa_resolve() {
    use glfx_effects::hdr::{MsaaResolve, MsaaTarget};
    with_gl(|ctx| {
        let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
        let mut msaa = MsaaTarget::new(ctx, (W, H), HdrFormat::Rgba16f, 4).unwrap();
        for mode in [MsaaResolve::Hdr, MsaaResolve::Tonemapped] {
            check(&format!("MsaaTarget::resolve {mode:?}"), hdr.framebuffer(), || {
                msaa.clear_to([2.0, 0.5, 0.25, 1.0]);
                msaa.resolve(&hdr, mode, 1.0).unwrap();
                hdr.framebuffer().read_rgba_f32(0)
            });
        }
    });
}

/// Every registered stage, alone in the chain (a new stage is covered by registering it): it
/// compiles, runs, and leaves the host's state as found.
#[test]
fn every_registered_stage() {
    use glfx_effects::post::{PostFeatures, STAGES};
    with_gl(|ctx| {
        let (input, hdr) = scene_input(ctx);
        let out = target(ctx, W, H, TextureFormat::Rgba8);
        let frame = chain_input(&input, &hdr);
        for e in STAGES {
            let features = PostFeatures::NONE.set(e.info.name, true).unwrap();
            let mut chain = PostChain::new(ctx, (W, H), PostSettings { features, ..PostSettings::default() }).unwrap();
            chain.apply(&frame, &out).unwrap();
            unsafe { glfx_gl::gl::Finish() };
            check(e.info.name, &out, || {
                // A stage with history (TAA) starts over each time: the same input and state.
                chain.reset_history();
                chain.apply(&frame, &out).unwrap();
                out.read_rgba_f32(0)
            });
        }
    });
}

fn lit_scene() -> Scene {
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO, 1.0, 1.0, 0.1, 30.0));
    let cube = s.add_mesh(primitives::cube(1.0));
    let plane = s.add_mesh(primitives::plane(6.0, 6.0, 1, 1.0));
    let m = s.add_material(Material { albedo: Vec3::new(0.8, 0.4, 0.2), roughness: 0.4, ..Material::default() });
    s.add_draw(cube, m, Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)));
    s.add_draw(plane, m, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(0.4, -1.0, 0.3), Vec3::ONE, 3.0));
    // More lights than the lit pass shades from uniforms: the lights feature culls them into
    // its storage buffers, whose bindings the pass must restore.
    for i in 0..20 {
        let p = Vec3::new(i as f32 % 5.0 - 2.0, 0.3, (i / 5) as f32 - 1.5);
        s.point_lights.push(glfx_core::PointLight::smooth(p, Vec3::new(1.0, 0.5, 0.2), 0.5, 1.5));
    }
    s.spot_lights.push(glfx_core::SpotLight {
        position: Vec3::new(0.0, 2.5, 0.0),
        direction: Vec3::NEG_Y,
        color: Vec3::ONE,
        intensity: 5.0,
        range: 6.0,
        inner_cone: 0.3,
        outer_cone: 0.5,
        shadows: true,
    });
    s
}

#[test]
fn shadow_and_lit_passes() {
    with_gl(|ctx| {
        let scene = lit_scene();
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let mut shadow = ShadowMap::new(ctx, ShadowSettings::MEDIUM).unwrap();
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
        let sun = scene.sun.unwrap();
        check("ShadowMap::render + HdrTarget::clear + Pbr::render", hdr.framebuffer(), || {
            assert!(shadow.render(&gpu, &sun, &scene.camera));
            hdr.clear();
            let frame = Frame::new(&scene, &scene.camera, Some(&shadow as &dyn ShadowSource));
            pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
            hdr.framebuffer().read_rgba_f32(0)
        });
    });
}

#[test]
fn depth_prepass_ao_and_the_lit_pass_with_ao() {
    with_gl(|ctx| {
        let scene = lit_scene();
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
        let mut ao = Ao::new(ctx, (W, H), AoSettings::HIGH).unwrap();
        let projection = scene.camera.projection();
        check("Pbr::render_depth + Ao::render + Pbr::render with AO", hdr.framebuffer(), || {
            hdr.clear();
            let mut frame = Frame::new(&scene, &scene.camera, None);
            pbr.render_depth(&gpu, &frame, hdr.framebuffer()).unwrap();
            let input = AoInput { depth: SceneDepth::standard(hdr.depth()), projection, normals: None };
            frame.ao = ao.render(&input).unwrap();
            frame.depth_prepass = true;
            pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
            hdr.framebuffer().read_rgba_f32(0)
        });
        // Into a target of the host's choosing.
        let out = target(ctx, W, H, TextureFormat::Rgba32f);
        let input = AoInput { depth: SceneDepth::standard(hdr.depth()), projection, normals: None };
        check("Ao::apply", &out, || {
            ao.apply(&input, &out).unwrap();
            out.read_rgba_f32(0)
        });
    });
}

#[test]
fn sky_and_image_based_lighting() {
    with_gl(|ctx| {
        let scene = lit_scene();
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
        let sky = Sky::new(ctx).unwrap();
        let cube = glfx_gl::TextureCube::new(ctx, 16, TextureFormat::Rgba16f, 0, "contract-env").unwrap();
        let mut ibl = Ibl::new(ctx, IblSettings::LOW).unwrap();
        check("Sky::bake + Ibl::bake + Pbr::render with IBL + Sky::draw", hdr.framebuffer(), || {
            sky.bake(&cube, scene.sun).unwrap();
            ibl.bake(&cube).unwrap();
            hdr.clear();
            let mut frame = Frame::new(&scene, &scene.camera, None);
            frame.ibl = Some(&ibl);
            pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
            sky.draw(hdr.framebuffer(), &scene.camera, SkySource::Environment(&cube, 1.0), None).unwrap();
            hdr.framebuffer().read_rgba_f32(0)
        });
        check_state("the IBL and sky constructors, environment::uniform", || {
            let _ = Ibl::new(ctx, IblSettings::ULTRA).unwrap();
            let _ = Sky::new(ctx).unwrap();
            let _ = environment::uniform(ctx, glam::Vec3::ONE).unwrap();
        });
    });
}

#[test]
fn copy_and_debug_overlays() {
    with_gl(|ctx| {
        let (input, _) = scene_input(ctx);
        let out = target(ctx, W, H, TextureFormat::Rgba32f);
        let blit = Blit::new(ctx).unwrap();
        check("Blit::copy", &out, || {
            blit.copy(&input, &out);
            out.read_rgba_f32(0)
        });
        let overlay = BufferOverlay::new(ctx).unwrap();
        let mut text = TextOverlay::new(ctx).unwrap();
        check_state("BufferOverlay::draw", || overlay.draw(&input, [0, 0, 16, 16], OverlayMode::Color { scale: 1.0 }));
        check_state("TextOverlay::draw", || text.draw(&["glfx".into()], 2.0, 2.0, (W, H)));
    });
}

#[test]
fn constructors_and_resizes() {
    with_gl(|ctx| {
        check_state("the effects' new", || {
            let _ = Bloom::new(ctx, (W, H), BloomSettings::HIGH).unwrap();
            let _ = Bloom::new(ctx, (W, H), BloomSettings::LOW).unwrap();
            let _ = Scattering::new(ctx, (W, H), ScatteringSettings::HIGH).unwrap();
            let _ = Flare::new(ctx, (W, H), FlareSettings::HIGH).unwrap();
            let _ = Tonemap::new(ctx, (W, H), TonemapSettings::AUTO).unwrap();
            let _ = ShadowMap::new(ctx, ShadowSettings::HIGH).unwrap();
            let _ = GpuScene::new(ctx, &lit_scene()).unwrap();
            let _ = PostChain::new(ctx, (W, H), PostSettings::default()).unwrap();
            let _ = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
            let _ = Ao::new(ctx, (W, H), AoSettings::HIGH).unwrap();
        });
        let mut bloom = Bloom::new(ctx, (W, H), BloomSettings::HIGH).unwrap();
        let mut chain = PostChain::new(ctx, (W, H), PostSettings::default()).unwrap();
        check_state("resize", || {
            bloom.resize((W / 2, H / 2)).unwrap();
            chain.resize((W / 2, H / 2)).unwrap();
            bloom.set_settings(BloomSettings::LOW).unwrap();
            let mut ao = Ao::new(ctx, (W, H), AoSettings::HIGH).unwrap();
            ao.set_settings(AoSettings::ULTRA).unwrap();
            ao.resize((W / 2, H / 2)).unwrap();
        });
    });
}

/// A pass drawing into the host's framebuffer through a borrowed handle draws inside the
/// host's viewport rectangle and nowhere else, and leaves the host's binding alone.
#[test]
fn a_borrowed_target_gets_exactly_its_viewport() {
    with_gl(|ctx| {
        let (input, _) = scene_input(ctx);
        let host_fb: Framebuffer = target(ctx, W, H, TextureFormat::Rgba8);
        host_fb.clear([0.0; 4]);
        let borrowed = Framebuffer::borrowed(ctx, host_fb.id(), [8, 4, 20, 10]).unwrap();
        assert_eq!(borrowed.size(), (20, 10));
        let mut tm = Tonemap::new(ctx, (W, H), TonemapSettings::FILMIC).unwrap();
        check_state("Tonemap::apply into a borrowed framebuffer", || tm.apply(&input, &borrowed).unwrap());
        let px = host_fb.read_rgba8(0);
        for y in 0..H as usize {
            for x in 0..W as usize {
                let inside = (8..28).contains(&x) && (4..14).contains(&y);
                let drawn = px[(y * W as usize + x) * 4 + 3] == 255;
                assert_eq!(drawn, inside, "pixel ({x}, {y}) drawn: {drawn}, inside the viewport: {inside}");
            }
        }
        drop(borrowed);
        assert!(
            unsafe { glfx_gl::gl::IsFramebuffer(host_fb.id()) } == glfx_gl::gl::TRUE,
            "dropping the borrow kept it"
        );
    });
}

/// The cost of one outermost guard (record + baseline + restore), measured once on llvmpipe;
/// `docs/HOST.md` quotes it. Run with
/// `cargo test --release -p glfx-tests --test state_contract -- --ignored --nocapture`.
#[test]
#[ignore = "cost measurement: prints the guard's time, asserts nothing about speed"]
fn guard_cost() {
    with_gl(|ctx| {
        let host = Host::new();
        host.set();
        let n = 20_000;
        unsafe { glfx_gl::gl::Finish() };
        let t = std::time::Instant::now();
        for _ in 0..n {
            let _g = ctx.guard();
        }
        unsafe { glfx_gl::gl::Finish() };
        let per = t.elapsed().as_secs_f64() / n as f64;
        println!("one outermost StateGuard (record, baseline, restore): {:.2} us", per * 1e6);
    });
}

/// Every declared scene feature, alone before the lit pass (a new feature is covered by
/// declaring it): it is made from its preset, runs its passes for a lit view, hands the lit
/// pass what it made, and leaves the host's state as found.
#[test]
fn every_declared_feature() {
    use glfx_effects::features::{Environment, FeatureSet, SceneFeatures, SceneFrame, SceneSettings, SCENE_FEATURES};
    use glfx_effects::post::Quality;
    with_gl(|ctx| {
        let scene = lit_scene();
        let gpu = GpuScene::new(ctx, &scene).unwrap();
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        let sky = Sky::new(ctx).unwrap();
        let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
        let settings = SceneSettings::preset(Quality::Low);
        assert!(!SCENE_FEATURES.is_empty());
        for e in SCENE_FEATURES {
            let on = SceneFeatures::NONE.set(e.info.name, true).unwrap();
            let mut set = FeatureSet::new(ctx, (W, H));
            let name = format!("scene feature {}", e.info.name);
            check(&name, hdr.framebuffer(), || {
                set.begin(on, &settings).unwrap();
                hdr.clear();
                let needs = FeatureSet::needs(on);
                let camera = &scene.camera;
                if needs.depth_prepass {
                    pbr.render_depth(&gpu, &Frame::new(&scene, camera, None), hdr.framebuffer()).unwrap();
                }
                let depth = needs.depth_prepass.then(|| SceneDepth::standard(hdr.depth()));
                let frame = SceneFrame {
                    gpu: &gpu,
                    scene: &scene,
                    camera,
                    jittered: camera,
                    sun: scene.sun,
                    depth,
                    sky: &sky,
                    environment: &Environment::Sky,
                };
                set.prepare(&frame, None).unwrap();
                assert!(set.ready(e.info.name), "{name}: ran for a lit view with the sun up");
                let mut lit = Frame::new(&scene, camera, None).with_features(&set);
                lit.depth_prepass = needs.depth_prepass;
                pbr.render(&gpu, &lit, hdr.framebuffer()).unwrap();
                hdr.framebuffer().read_rgba_f32(0)
            });
        }
    });
}
