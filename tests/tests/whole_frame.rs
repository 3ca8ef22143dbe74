//! The whole lit frame against the path tracer (`glfx_tests::path_tracer`): the tracer's own
//! convergence and energy (a white furnace), then each preset's mean error in linear radiance
//! on the benchmark scene `spheres` (lit as it is: the sun with its shadow map, the baked sky's
//! image-based lighting), over all pixels and per object, and what each approximation costs;
//! then the same on `--scene lights` (the house at dusk, its spot, its lantern and 256 field
//! lights), its texture maps folded into its factors.

use glam::Vec3;
use glfx_core::{primitives, Camera, Material, Scene};
use glfx_effects::features::{Environment as FeatureEnvironment, FeatureSet, SceneFeatures, SceneFrame, SceneSettings};
use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::post::{Quality, SceneDepth};
use glfx_effects::scene::GpuScene;
use glfx_effects::sky::Sky;
use glfx_tests::path_tracer::{luminance, Environment, Image, PathTracer, Settings};
use glfx_tests::with_gl_sized;

const W: u32 = 128;
const H: u32 = 72;

/// The lit frame (no post, no sky: geometry only) with the scene features `on` at `quality`,
/// linear HDR (RGBA16F), bottom row first.
fn gpu_frame(ctx: &glfx_gl::Context, scene: &Scene, on: SceneFeatures, quality: Quality) -> Vec<Vec3> {
    let gpu = GpuScene::new(ctx, scene).unwrap();
    let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
    let sky = Sky::new(ctx).unwrap();
    let hdr = HdrTarget::new(ctx, (W, H), HdrFormat::Rgba16f).unwrap();
    let mut set = FeatureSet::new(ctx, (W, H));
    set.begin(on, &SceneSettings::preset(quality)).unwrap();
    let camera = &scene.camera;
    let sun = scene.sun.filter(|s| s.is_above_horizon());
    hdr.clear();
    let prepass = FeatureSet::needs(on).depth_prepass;
    if prepass {
        pbr.render_depth(&gpu, &Frame::new(scene, camera, None), hdr.framebuffer()).unwrap();
    }
    let depth = prepass.then(|| SceneDepth::standard(hdr.depth()));
    let frame = SceneFrame {
        gpu: &gpu,
        scene,
        camera,
        jittered: camera,
        sun,
        depth,
        sky: &sky,
        environment: &FeatureEnvironment::Sky,
    };
    set.prepare(&frame, None).unwrap();
    let mut lit = Frame::new(scene, camera, None).with_features(&set);
    lit.depth_prepass = prepass;
    pbr.render(&gpu, &lit, hdr.framebuffer()).unwrap();
    assert_eq!(unsafe { glfx_gl::gl::GetError() }, 0);
    hdr.framebuffer().read_rgba_f32(0).chunks(4).map(|p| Vec3::new(p[0], p[1], p[2])).collect()
}

/// `(mean |a - b| / mean b over the hit pixels, the same on the ground, mean over the other
/// objects of each one's)`, in luminance.
fn errors(a: &[Vec3], truth: &Image, ground: u32) -> (f64, f64, f64) {
    let mut per = std::collections::BTreeMap::<u32, (f64, f64)>::new();
    let (mut num, mut den) = (0.0, 0.0);
    for ((got, want), inst) in a.iter().zip(&truth.pixels).zip(&truth.instance) {
        let (Some(want), Some(inst)) = (want, inst) else { continue };
        let (e, w) = (f64::from((luminance(*got) - luminance(*want)).abs()), f64::from(luminance(*want)));
        num += e;
        den += w;
        let o = per.entry(*inst).or_default();
        o.0 += e;
        o.1 += w;
    }
    let rel = |(e, w): (f64, f64)| if w > 0.0 { e / w } else { 0.0 };
    let ground_err = per.get(&ground).copied().map_or(0.0, rel);
    let others: Vec<f64> = per.iter().filter(|(k, _)| **k != ground).map(|(_, v)| rel(*v)).collect();
    (num / den.max(1e-12), ground_err, others.iter().sum::<f64>() / others.len().max(1) as f64)
}

fn trace(scene: &Scene, s: Settings) -> Image {
    let pt = PathTracer::new(scene).unwrap();
    pt.render(&scene.camera, (W, H), &s)
}

const FULL: Settings =
    Settings { samples: 1024, bounces: 3, env_visibility: true, environment: Environment::Sky, seed: 1 };

#[test]
fn a_white_furnace_stays_white_and_the_tracer_converges() {
    // A white rough dielectric sphere in a uniform environment of radiance 1, many bounces:
    // what leaves it is what the BRDF conserves (Lambert's (1 - F) plus the specular lobe).
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO, 0.8, 1.0, 0.1, 10.0));
    s.ambient = Vec3::ZERO;
    let sphere = s.add_mesh(primitives::uv_sphere(1.0, 48, 24));
    let m = s.add_material(Material { albedo: Vec3::ONE, roughness: 1.0, metallic: 0.0, ..Material::default() });
    s.add_draw(sphere, m, glam::Mat4::IDENTITY);
    let settings = Settings {
        samples: 64,
        bounces: 4,
        env_visibility: true,
        environment: Environment::Constant(Vec3::ONE),
        seed: 3,
    };
    let img = PathTracer::new(&s).unwrap().render(&s.camera, (32, 32), &settings);
    let lum: Vec<f32> = img.pixels.iter().flatten().map(|c| luminance(*c)).collect();
    let mean = lum.iter().sum::<f32>() / lum.len() as f32;
    println!("furnace: {} pixels, mean radiance {mean:.4}, relative error {:.4}", lum.len(), img.relative_error(0.01));
    assert!(lum.len() > 400 && (0.93..=1.01).contains(&mean), "{mean}");
    // Two seeds agree within their own error.
    let other = PathTracer::new(&s).unwrap().render(&s.camera, (32, 32), &Settings { seed: 9, ..settings });
    let diff: f32 = img
        .pixels
        .iter()
        .zip(&other.pixels)
        .filter_map(|(a, b)| Some((luminance(*a.as_ref()?) - luminance(*b.as_ref()?)).abs()))
        .sum::<f32>()
        / lum.len() as f32;
    assert!(diff < 4.0 * img.relative_error(0.01) * mean, "seeds differ by {diff}");
}

#[test]
fn each_preset_against_the_path_traced_frame() {
    with_gl_sized(W, H, |ctx| {
        let scene = glfx_core::viewer::spheres(W as f32 / H as f32);
        let ground = (scene.items.len() - 1) as u32;
        let truth = trace(&scene, FULL);
        let as_px = |img: &Image| img.pixels.iter().map(|p| p.unwrap_or(Vec3::ZERO)).collect::<Vec<_>>();
        // The truth's own noise: a second, independent trace against it.
        let again = trace(&scene, Settings { seed: 2, ..FULL });
        let (floor, floor_g, floor_o) = errors(&as_px(&again), &truth, ground);
        println!(
            "path tracer: {} samples, {} bounces, relative standard error {:.4}; two seeds differ by {:.2}% (ground {:.2}%, spheres {:.2}%)",
            FULL.samples,
            FULL.bounces,
            truth.relative_error(0.01),
            floor * 100.0,
            floor_g * 100.0,
            floor_o * 100.0
        );
        for n in [16, 64] {
            let img = trace(&scene, Settings { samples: n, ..FULL });
            println!("  at {n} samples: relative standard error {:.4}", img.relative_error(0.01));
        }
        assert!(floor < 0.01, "the reference is too noisy to judge by: {floor}");
        let direct_env = trace(&scene, Settings { bounces: 0, ..FULL });
        let no_visibility = trace(&scene, Settings { bounces: 0, env_visibility: false, ..FULL });
        let (e, g, o) = errors(&as_px(&direct_env), &truth, ground);
        println!("no interreflection: {:.2}% (ground {:.2}%, spheres {:.2}%)", e * 100.0, g * 100.0, o * 100.0);
        let (e2, g2, o2) = errors(&as_px(&no_visibility), &direct_env, ground);
        println!(
            "the environment without visibility (vs with): {:.2}% (ground {:.2}%, spheres {:.2}%)",
            e2 * 100.0,
            g2 * 100.0,
            o2 * 100.0
        );
        for (name, q) in
            [("low", Quality::Low), ("medium", Quality::Medium), ("high", Quality::High), ("ultra", Quality::Ultra)]
        {
            let frame = gpu_frame(ctx, &scene, SceneFeatures::defaults(), q);
            assert!(frame.iter().all(|c| c.is_finite()));
            let (e, g, o) = errors(&frame, &truth, ground);
            let (ev, _, _) = errors(&frame, &no_visibility, ground);
            println!("{name}: {:.2}% of the path-traced radiance (ground {:.2}%, spheres {:.2}%); against the tracer's environment without visibility {:.2}%", e * 100.0, g * 100.0, o * 100.0, ev * 100.0);
            // Measured on llvmpipe (1024 paths a pixel, the two seeds 0.79% apart): 2.5-2.6% from the
            // truth at every preset, 0.76-0.87% from the tracer's version of the lit pass's own model
            // (no interreflection, the environment without visibility), i.e. near the noise.
            assert!(e <= 2.0 * 0.026, "{name}: {e} from the path-traced frame");
            assert!(ev <= 3.0 * 0.0087 && ev < e, "{name}: {ev} from its own model");
        }
        // AO stands in for the environment's visibility: measured 2.09% against 2.60% without.
        let without_ao = errors(&gpu_frame(ctx, &scene, SceneFeatures::defaults(), Quality::High), &truth, ground).0;
        for (name, q) in [("high + AO", Quality::High), ("ultra + AO", Quality::Ultra)] {
            let frame = gpu_frame(ctx, &scene, SceneFeatures::defaults().set("ao", true).unwrap(), q);
            let (e, g, o) = errors(&frame, &truth, ground);
            let (ed, _, _) = errors(&frame, &direct_env, ground);
            println!("{name}: {:.2}% (ground {:.2}%, spheres {:.2}%); against the environment with visibility, no interreflection {:.2}%", e * 100.0, g * 100.0, o * 100.0, ed * 100.0);
            assert!(frame.iter().all(|c| c.is_finite()));
            assert!(e < without_ao && e <= 2.0 * 0.021, "{name}: {e} (without AO {without_ao})");
        }
    });
}

/// Mean |a - b| / mean b (luminance) over the hit pixels of each material, by name.
fn by_material(a: &[Vec3], truth: &Image, scene: &Scene) -> Vec<(String, f64)> {
    let mut per = std::collections::BTreeMap::<String, (f64, f64)>::new();
    for ((got, want), inst) in a.iter().zip(&truth.pixels).zip(&truth.instance) {
        let (Some(want), Some(inst)) = (want, inst) else { continue };
        let item = &scene.items[*inst as usize];
        let mut name = scene.materials[item.material.0 as usize].name.clone();
        if name.starts_with("field-") {
            name = "field beads".into();
        }
        let o = per.entry(name).or_default();
        o.0 += f64::from((luminance(*got) - luminance(*want)).abs());
        o.1 += f64::from(luminance(*want));
    }
    per.into_iter().map(|(k, (e, w))| (k, if w > 0.0 { e / w } else { 0.0 })).collect()
}

#[test]
fn the_lights_scene_against_the_path_traced_frame() {
    with_gl_sized(W, H, |ctx| {
        // Maps folded into the factors (glfx_tests::flat_maps): both renderers light the same
        // flat materials, so the difference is light transport.
        let textured = glfx_core::viewer::lights(W as f32 / H as f32);
        let scene = glfx_tests::flat_maps::flatten(&textured).unwrap();
        let settings = Settings { samples: LIGHTS_SAMPLES, bounces: 2, ..FULL };
        let start = std::time::Instant::now();
        let truth = trace(&scene, settings);
        let traced_in = start.elapsed();
        let as_px = |img: &Image| img.pixels.iter().map(|p| p.unwrap_or(Vec3::ZERO)).collect::<Vec<_>>();
        let again = trace(&scene, Settings { seed: 2, ..settings });
        let floor = errors(&as_px(&again), &truth, 0).0;
        println!(
            "path tracer on --scene lights: {} samples, {} bounces, {:.1} s; relative standard error {:.4}; two seeds differ by {:.2}%",
            settings.samples,
            settings.bounces,
            traced_in.as_secs_f32(),
            truth.relative_error(0.01),
            floor * 100.0
        );
        let direct_env = trace(&scene, Settings { bounces: 0, ..settings });
        let no_visibility = trace(&scene, Settings { bounces: 0, env_visibility: false, ..settings });
        println!("no interreflection: {:.2}%", errors(&as_px(&direct_env), &truth, 0).0 * 100.0);
        println!(
            "the environment without visibility (vs with): {:.2}%",
            errors(&as_px(&no_visibility), &direct_env, 0).0 * 100.0
        );
        assert!(floor < 0.03, "the reference is too noisy to judge by: {floor}");
        let mut high = f64::NAN;
        for (name, q) in
            [("low", Quality::Low), ("medium", Quality::Medium), ("high", Quality::High), ("ultra", Quality::Ultra)]
        {
            let frame = gpu_frame(ctx, &scene, SceneFeatures::defaults(), q);
            assert!(frame.iter().all(|c| c.is_finite()));
            let (e, _, _) = errors(&frame, &truth, 0);
            let (ev, _, _) = errors(&frame, &no_visibility, 0);
            let parts: Vec<String> =
                by_material(&frame, &truth, &scene).iter().map(|(k, v)| format!("{k} {:.1}%", v * 100.0)).collect();
            println!("{name}: {:.2}% ({}); against its own model {:.2}%", e * 100.0, parts.join(", "), ev * 100.0);
            // Measured on llvmpipe (1024 paths, the two seeds 1.95% apart): 5.1% from the truth
            // at every preset, of which interreflection is 4.7%; 1.5% from the lit pass's own
            // model, i.e. at the noise. With the lantern shadowed by its own glass in the
            // tracer, the frame read 14.2%.
            assert!(e <= 2.0 * 0.051, "{name}: {e} from the path-traced frame");
            assert!(ev <= 2.0 * 0.0153 && ev < e, "{name}: {ev} from its own model");
            if name == "high" {
                high = e;
            }
        }
        // The light shadows bring the frame nearer the truth (measured 5.13% against 5.34%).
        let unshadowed = SceneFeatures::defaults().set("light-shadows", false).unwrap();
        let e = errors(&gpu_frame(ctx, &scene, unshadowed, Quality::High), &truth, 0).0;
        println!("high without light shadows: {:.2}%", e * 100.0);
        assert!(high < e, "with light shadows {high}, without {e}");
    });
}

/// Paths per pixel for `--scene lights`: its light is mostly direct (next-event estimation).
const LIGHTS_SAMPLES: u32 = 1024;
