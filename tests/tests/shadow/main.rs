//! Render tests of `glfx_effects::shadow`: shadow visibility against an analytic ray-traced
//! reference, acne, peter-panning, degenerate suns, the below-horizon contract, the cascade
//! seam with and without blending (`blend`), the Poisson kernel's per-pixel rotation
//! (`rotation`), and (ignored) the presets' cost.

mod blend;
mod cache;
mod cost;
mod culling;
mod gpu;
mod large;
mod pcf;
mod raycast;
mod rotation;
mod scene;

use glfx_core::glam::Vec3;
use glfx_core::{Camera, Sun};
use glfx_effects::shadow::{PcfKernel, ShadowMap, ShadowSettings};
use glfx_tests::with_gl;

use cost::{best_interleaved, cost_scene};
use gpu::{
    assert_finite_unit, camera_target, cascade_at, draw_visibility, probe, render_visibility, shadowed_image,
    test_shader, TestCaster, VISIBILITY_GLSL,
};
use raycast::{matched, misclassified, reference, save_classification_sized};
use scene::{accuracy_views, acne_cases, box_scene, box_scene_camera, box_scene_sun, boxed, ground, to_sun};

const SIZE: u32 = 256;

/// Misclassified-pixel bounds per view: (LOW, HIGH, every other configuration). About 1.5x
/// the figures measured on llvmpipe (see docs/effects/shadow.md).
/// Measured: overview LOW 0.165% (0.167% without culling closed back faces), HIGH 0.179%,
/// worst other 0.226% (LOW+cull_front); close-up LOW 0.340% (0.334%), HIGH 0.240%, worst
/// other 0.507% (LOW+cull_front). MEDIUM is the same with and without the culling (0.149%,
/// 0.175%).
const ACCURACY_BOUNDS: [(f64, f64, f64); 2] = [(0.0025, 0.0028, 0.0035), (0.005, 0.004, 0.0075)];

fn accuracy_configs() -> Vec<(String, ShadowSettings)> {
    let mut configs: Vec<(String, ShadowSettings)> =
        ShadowSettings::PRESETS.iter().map(|(n, s)| (n.to_string(), s.clone())).collect();
    configs.push(("LOW+cull_front".into(), ShadowSettings { cull_front_faces: true, ..ShadowSettings::LOW }));
    // The presets cull closed meshes' back faces; the same without.
    for (n, s) in [("LOW", ShadowSettings::LOW), ("MEDIUM", ShadowSettings::MEDIUM)] {
        configs.push((format!("{n}+no_cull"), ShadowSettings { cull_closed_back_faces: false, ..s }));
    }
    configs.push(("HIGH+poisson16".into(), ShadowSettings { pcf: PcfKernel::Poisson16, ..ShadowSettings::HIGH }));
    // HIGH and ULTRA blend their cascades (0.1); also the widest band, and no blending.
    configs.push(("HIGH+blend_0".into(), ShadowSettings { cascade_blend: 0.0, ..ShadowSettings::HIGH }));
    configs.push(("ULTRA+blend_0.5".into(), ShadowSettings { cascade_blend: 0.5, ..ShadowSettings::ULTRA }));
    configs
}

#[test]
fn presets_match_the_ray_traced_reference() {
    with_gl(|ctx| {
        let (scene, sun) = (box_scene(), box_scene_sun());
        let mut failures = Vec::new();
        for ((view, camera), (low, high, any)) in accuracy_views().into_iter().zip(ACCURACY_BOUNDS) {
            let cpu = reference(&scene, &camera, to_sun(&sun), SIZE, SIZE);
            let shadowed = cpu.iter().filter(|r| matches!(r, Some((_, false)))).count();
            assert!(shadowed > 4000, "{view}: the reference has {shadowed} shadowed pixels");
            for (name, settings) in accuracy_configs() {
                let gpu = shadowed_image(ctx, &settings, &scene, &sun, &camera, SIZE);
                assert_finite_unit(&name, &gpu);
                let cpu = matched(&gpu, &cpu);
                let (frac, covered) = misclassified(&gpu, &cpu);
                println!("shadow accuracy {view} {name}: {:.3}% of {covered} pixels misclassified", frac * 100.0);
                assert!(covered > 40000, "{view} {name}: only {covered} covered pixels");
                let bound = match name.as_str() {
                    "LOW" => low,
                    "HIGH" => high,
                    _ => any,
                };
                if frac > bound {
                    let path = save_classification(&format!("{view}-{name}"), &gpu, &cpu);
                    let pct = (frac * 100.0, bound * 100.0);
                    failures.push(format!(
                        "{view} {name}: {:.3}% misclassified > {:.3}% ({})",
                        pct.0,
                        pct.1,
                        path.display()
                    ));
                }
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    });
}

/// Writes `shadow-NAME-actual.png`: the GPU visibility in grey, pixels the GPU lights but the
/// reference shadows in red, the reverse in blue. Returns the path.
fn save_classification(name: &str, gpu: &[f32], cpu: &[Option<bool>]) -> std::path::PathBuf {
    save_classification_sized(name, gpu, cpu, SIZE)
}

/// The least lit fraction any configuration may show on a plane facing the sun.
const MIN_LIT_FRACTION: f64 = 0.999;

/// The fraction of the pixels showing object `tested` that the map lights, and their count.
fn lit_fraction(gpu: &[f32], tested: usize) -> (f64, usize) {
    let on: Vec<&[f32]> = gpu.chunks(4).filter(|p| (p[1] - (tested as f32 + 1.0)).abs() < 0.25).collect();
    let lit = on.iter().filter(|p| p[0] > 0.5).count();
    (lit as f64 / on.len().max(1) as f64, on.len())
}

#[test]
fn planes_facing_the_sun_have_no_acne() {
    with_gl(|ctx| {
        for (what, objects, sun, eye, tested) in acne_cases() {
            let camera = Camera::looking_at(eye, Vec3::ZERO, 60f32.to_radians(), 1.0, 0.1, 100.0);
            let cpu = reference(&objects, &camera, to_sun(&sun), SIZE, SIZE);
            assert!(!cpu.contains(&Some((tested, false))), "{what}: the reference shadows the plane");
            // The control: with no bias at all a sloped plane must show acne, or the check is blind.
            let unbiased = ShadowSettings {
                depth_bias_constant: 0.0,
                depth_bias_slope: 0.0,
                normal_offset_texels: 0.0,
                ..ShadowSettings::LOW
            };
            let configs = ShadowSettings::PRESETS.iter().cloned().chain([("no bias (control)", unbiased)]);
            for (name, settings) in configs {
                let gpu = shadowed_image(ctx, &settings, &objects, &sun, &camera, SIZE);
                assert_finite_unit(name, &gpu);
                let (lit, count) = lit_fraction(&gpu, tested);
                println!("acne {what} {name}: {:.4}% lit of {count} pixels", lit * 100.0);
                assert!(count > 20000, "{what} {name}: the plane covers {count} pixels");
                if !name.contains("control") {
                    assert!(lit >= MIN_LIT_FRACTION, "{what} {name}: only {:.3}% lit", lit * 100.0);
                } else if what.contains("45 degrees") {
                    assert!(lit < 0.9, "{what}: {:.3}% lit without any bias, the acne check is blind", lit * 100.0);
                }
            }
        }
    });
}

/// Largest distance, in texels of the cascade, between an occluder's base and where its shadow
/// on the ground starts (peter-panning), probed in steps of 1/100 texel. Measured 0.00 for every
/// preset and both occluders: the first probe, 0.005 texel from the base, is already in shadow.
/// No bound is within 10x of 0, so the docs quote this one (0.1 texel, 10 probe steps) and call
/// 0.00 the measurement. Pulling every receiver 0.003 depth units toward the light (a depth bias
/// just above the thin wall's thickness) opens a 0.52-texel gap and fails it; the old bound, 1
/// texel, let that pass.
const MAX_START_GAP_TEXELS: f32 = 0.1;
/// Probe samples per texel for the start of the shadow, and how many texels they cover.
const START_PROBES_PER_TEXEL: u32 = 100;
const START_PROBE_TEXELS: u32 = 2;

#[test]
fn shadows_start_at_the_occluder_base() {
    with_gl(|ctx| {
        // The sun travels along +X; the true shadow on the line z = 0 is x in [base, end].
        let cases = [
            ("unit box, sun at 45 degrees", boxed(Vec3::new(0.0, 0.5, 0.0), Vec3::ONE, 0.0), 45f32, 0.5f32, 1.5f32),
            (
                "thin wall, sun at 20 degrees",
                boxed(Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.05, 1.0, 2.0), 0.0),
                20.0,
                0.025,
                0.025 + 1.0 / 20f32.to_radians().tan(),
            ),
        ];
        let camera = Camera::looking_at(Vec3::new(-3.0, 4.0, 6.0), Vec3::new(1.0, 0.0, 0.0), 1.0, 1.0, 0.1, 100.0);
        for (what, occluder, elevation, base, end) in cases {
            let caster = TestCaster::new(ctx, &[ground(20.0), occluder]);
            let e = elevation.to_radians();
            let sun = Sun::new(Vec3::new(e.cos(), -e.sin(), 0.0), Vec3::ONE, 1.0);
            let n = 2048;
            let step = (end + 1.0 - base) / n as f32;
            for (name, settings) in ShadowSettings::PRESETS.iter() {
                let mut shadow = ShadowMap::new(ctx, settings.clone()).unwrap();
                assert!(shadow.render(&caster, &sun, &camera));
                let vis =
                    probe(ctx, &shadow, &camera, Vec3::new(base + 0.5 * step, 0.0, 0.0), Vec3::X * step, Vec3::Y, n);
                let dark: Vec<usize> = (0..n as usize).filter(|&i| vis[i] < 0.5).collect();
                let (first, last) = (*dark.first().expect("no shadow"), *dark.last().unwrap());
                let (x_start, x_end) = (base + first as f32 * step, base + (last + 1) as f32 * step);
                let t_start = shadow.texel_world_size(cascade_at(&shadow, &camera, Vec3::X * base));
                let t_end = shadow.texel_world_size(cascade_at(&shadow, &camera, Vec3::X * end));
                // The coarse probe's step is up to 0.19 texel; the start gets a finer one.
                let fine = t_start / START_PROBES_PER_TEXEL as f32;
                let count = START_PROBES_PER_TEXEL * START_PROBE_TEXELS;
                let near_base = probe(
                    ctx,
                    &shadow,
                    &camera,
                    Vec3::new(base + 0.5 * fine, 0.0, 0.0),
                    Vec3::X * fine,
                    Vec3::Y,
                    count,
                );
                let first_fine = near_base.iter().position(|v| *v < 0.5).unwrap_or(count as usize);
                let gap = first_fine as f32 * fine / t_start;
                let end_error = (x_end - end).abs() / t_end;
                // The normal offset lifts the point by (offset + kernel radius) texels, which
                // moves its lookup 1/tan(elevation) as far along the ground: the shadow's far
                // end comes that much early (plus up to 2 texels of PCF blur and rounding).
                let offset = settings.normal_offset_texels + settings.pcf.radius_texels();
                let max_end_error = offset / e.tan() + 2.0;
                println!("peter-panning {what} {name}: shadow {x_start:.4}..{x_end:.4} (true {base}..{end:.4}); start gap {gap:.3} texels (coarse {:.2}), end error {end_error:.2} texels (bound {max_end_error:.2})", (x_start - base) / t_start);
                assert!(
                    gap <= MAX_START_GAP_TEXELS,
                    "{what} {name}: the shadow starts {gap:.3} texels from the base (bound {MAX_START_GAP_TEXELS})"
                );
                assert!(end_error <= max_end_error, "{what} {name}: the shadow ends {end_error:.2} texels off");
                assert_eq!(dark.len(), last - first + 1, "{what} {name}: the shadow has holes");
            }
        }
    });
}

/// Misclassified-pixel bounds for the degenerate suns (zenith, 1 degree), every preset.
/// Measured at most 0.027% (3 of ~11,000 pixels) for both.
const ZENITH_MAX_MISCLASSIFIED: f64 = 0.001;
const GRAZING_MAX_MISCLASSIFIED: f64 = 0.001;

#[test]
fn zenith_and_grazing_suns_are_finite_and_close_to_the_reference() {
    with_gl(|ctx| {
        let (scene, camera) = (box_scene(), box_scene_camera());
        let suns = [
            ("zenith", Sun::new(Vec3::NEG_Y, Vec3::ONE, 1.0), ZENITH_MAX_MISCLASSIFIED),
            (
                "1 degree above the horizon",
                Sun::from_angles(1f32.to_radians(), 2.0, Vec3::ONE, 1.0),
                GRAZING_MAX_MISCLASSIFIED,
            ),
        ];
        for (what, sun, bound) in suns {
            assert!(sun.direction.is_finite());
            let cpu = reference(&scene, &camera, to_sun(&sun), 128, 128);
            for (name, settings) in ShadowSettings::PRESETS.iter() {
                let gpu = shadowed_image(ctx, settings, &scene, &sun, &camera, 128);
                assert_finite_unit(&format!("{what} {name}"), &gpu);
                let (frac, covered) = misclassified(&gpu, &matched(&gpu, &cpu));
                let lit = gpu.chunks(4).filter(|p| p[1] > 0.5 && p[0] > 0.5).count() as f64 / covered as f64;
                println!("{what} {name}: {:.1}% lit, {:.3}% misclassified", lit * 100.0, frac * 100.0);
                assert!(frac <= bound, "{what} {name}: {:.3}% misclassified > {:.3}%", frac * 100.0, bound * 100.0);
            }
            ctx.check_gl_errors().unwrap();
        }
    });
}

#[test]
fn sun_below_the_horizon_issues_no_pass_and_no_sun_light() {
    with_gl(|ctx| {
        let (scene, camera) = (box_scene(), box_scene_camera());
        let caster = TestCaster::new(ctx, &scene);
        let mut shadow = ShadowMap::new(ctx, ShadowSettings { map_size: 256, ..ShadowSettings::LOW }).unwrap();
        assert!(!shadow.is_active(), "no pass yet");
        assert!(shadow.render(&caster, &box_scene_sun(), &camera));
        assert_eq!(shadow.pass_count(), 1);
        let before = shadow.depth_texture().read_rgba_f32(0);
        assert!(before.chunks(4).any(|p| p[0] < 1.0), "the pass wrote depth");
        let fb = camera_target(ctx, 64, 64);
        for dir in [Vec3::new(0.3, 0.2, 0.1), Vec3::new(1.0, 0.0, 0.0), Vec3::Y, Vec3::new(0.0, f32::NAN, 0.0)] {
            let sun = Sun { direction: dir, color: Vec3::ONE, intensity: 1.0 };
            assert!(!shadow.render(&caster, &sun, &camera), "{dir}: the sun is not up");
            assert!(!shadow.is_active());
            assert_eq!(shadow.pass_count(), 1, "{dir}: a pass was issued");
            assert_eq!(shadow.depth_texture().read_rgba_f32(0), before, "{dir}: the map was touched");
            // A lit shader that samples anyway gets no sun light at all.
            let gpu = render_visibility(ctx, &shadow, shadow.defines(), &caster, &camera, Vec3::Y, &fb);
            assert_finite_unit("below", &gpu);
            assert!(gpu.chunks(4).filter(|p| p[1] > 0.5).all(|p| p[0] == 0.0), "{dir}: visibility is not 0");
        }
        // Back up: active again.
        assert!(shadow.render(&caster, &box_scene_sun(), &camera));
        assert_eq!(shadow.pass_count(), 2);
    });
}

#[test]
fn out_of_range_settings_are_errors_not_panics() {
    with_gl(|ctx| {
        for bad in [
            ShadowSettings { map_size: 0, ..ShadowSettings::LOW },
            ShadowSettings { cascades: 9, ..ShadowSettings::LOW },
            ShadowSettings { depth_bias_constant: -1.0, ..ShadowSettings::LOW },
        ] {
            assert!(
                matches!(ShadowMap::new(ctx, bad.clone()), Err(glfx_effects::EffectError::Setting { .. })),
                "{bad:?}"
            );
        }
        let mut shadow = ShadowMap::new(ctx, ShadowSettings { map_size: 128, ..ShadowSettings::LOW }).unwrap();
        assert!(shadow.set_settings(ShadowSettings { cascade_lambda: 2.0, ..ShadowSettings::LOW }).is_err());
        assert_eq!(shadow.settings().map_size, 128, "a rejected change keeps the old settings");
        shadow.set_settings(ShadowSettings { map_size: 256, cascades: 3, ..ShadowSettings::LOW }).unwrap();
        assert_eq!(shadow.depth_texture().size(), (256, 256));
        assert_eq!(shadow.defines().iter().find(|d| d.0 == "SHADOW_CASCADES").unwrap().1, "3");
    });
}

// ---------------------------------------------------------------------------------------------
// Cost (run with `cargo test -p glfx-tests --test shadow -- --ignored --nocapture`).

#[test]
#[ignore]
fn measure_preset_cost() {
    glfx_tests::with_gl_sized(64, 64, |ctx| {
        let scene = cost_scene();
        let caster = TestCaster::new(ctx, &scene);
        let sun = box_scene_sun();
        let eye = Vec3::new(20.0, 12.0, 30.0);
        let camera = Camera::looking_at(eye, Vec3::ZERO, 60f32.to_radians(), 16.0 / 9.0, 0.1, 200.0);
        let fb = camera_target(ctx, 1280, 720);
        println!("renderer: {}", ctx.info().renderer);
        let plain = ShadowMap::new(ctx, ShadowSettings::LOW).unwrap();
        let base_shader = test_shader(ctx, "shadowtest/visibility.glsl", VISIBILITY_GLSL, Vec::new());
        // The presets, the blended ones without blending (what the blend band costs), and HIGH
        // mixing its cascades instead of dithering (what the second lookup costs).
        let unblended = |s: &ShadowSettings| ShadowSettings { cascade_blend: 0.0, ..s.clone() };
        let configs = ShadowSettings::PRESETS.iter().map(|(n, s)| (n.to_string(), s.clone())).chain([
            ("HIGH+blend_0".to_string(), unblended(&ShadowSettings::HIGH)),
            ("HIGH+mixed".to_string(), ShadowSettings { dither_cascade_blend: false, ..ShadowSettings::HIGH }),
            ("ULTRA+blend_0".to_string(), unblended(&ShadowSettings::ULTRA)),
            ("HIGH+poisson16".to_string(), ShadowSettings { pcf: PcfKernel::Poisson16, ..ShadowSettings::HIGH }),
        ]);
        for (name, settings) in configs {
            let mut shadow = ShadowMap::new(ctx, settings).unwrap();
            assert!(shadow.render(&caster, &sun, &camera));
            let shader = test_shader(ctx, "shadowtest/visibility.glsl", VISIBILITY_GLSL, shadow.defines());
            let mut pass = || assert!(shadow.render(&caster, &sun, &camera));
            let mut base = || draw_visibility(&base_shader, &plain, &caster, &camera, to_sun(&sun), &fb);
            let t = best_interleaved(&mut [&mut pass, &mut base], 25);
            let mut lit = || draw_visibility(&shader, &shadow, &caster, &camera, to_sun(&sun), &fb);
            let mut base = || draw_visibility(&base_shader, &plain, &caster, &camera, to_sun(&sun), &fb);
            let l = best_interleaved(&mut [&mut lit, &mut base], 25);
            let (pass, lit, base) = (t[0], l[0], l[1]);
            println!("cost {name}: shadow pass {pass:.2} ms, sampling {:.2} ms (lit pass {lit:.2} ms, without shadows {base:.2} ms)", lit - base);
        }
    });
}
