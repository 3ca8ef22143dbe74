//! GTAO against the ray-traced AO of the same definition (`glfx_tests::ao_reference`: 512
//! cosine-weighted rays a pixel over the exact triangles, falloff 0), on the four scenes at
//! 128×128, per preset: the mean absolute error over the geometry, the error at depth
//! discontinuities, and the halo test behind the thin pole. The figures quoted in
//! docs/effects/ao.md are asserted within 10×, and bounds tight enough to fail on a broken
//! integral.

use glam::Mat4;
use glfx_effects::ao::AoSettings;
use glfx_effects::post::SceneDepth;
use glfx_tests::ao_reference::{ao_scenes, reference_image, AoDefinition, AoPixel, AoScene};
use glfx_tests::with_gl;

use super::{ao_of, scene};

const N: u32 = 128;
const RAYS: u32 = 512;

/// docs/effects/ao.md: (scene, preset, mean error, discontinuity error).
const QUOTED: [(&str, &str, f64, f64); 16] = [
    ("box on plane", "low", 0.0285, 0.0299),
    ("box on plane", "medium", 0.0242, 0.0226),
    ("box on plane", "high", 0.0225, 0.0224),
    ("box on plane", "ultra", 0.0219, 0.0219),
    ("sphere near wall", "low", 0.0838, 0.0900),
    ("sphere near wall", "medium", 0.0615, 0.0766),
    ("sphere near wall", "high", 0.0402, 0.0621),
    ("sphere near wall", "ultra", 0.0358, 0.0569),
    ("pole and far wall", "low", 0.0270, 0.0270),
    ("pole and far wall", "medium", 0.0233, 0.0194),
    ("pole and far wall", "high", 0.0190, 0.0167),
    ("pole and far wall", "ultra", 0.0190, 0.0161),
    ("bunny on plane", "low", 0.0365, 0.0423),
    ("bunny on plane", "medium", 0.0284, 0.0319),
    ("bunny on plane", "high", 0.0267, 0.0329),
    ("bunny on plane", "ultra", 0.0265, 0.0323),
];

/// Pixels next to a depth step of more than 10% (or to the sky).
fn discontinuities(r: &[Option<AoPixel>]) -> Vec<bool> {
    let at = |x: i64, y: i64| -> Option<f32> {
        if x < 0 || y < 0 || x >= N as i64 || y >= N as i64 {
            return None;
        }
        r[(y * N as i64 + x) as usize].as_ref().map(|p| p.view_depth)
    };
    (0..(N * N) as i64)
        .map(|i| {
            let (x, y) = (i % N as i64, i / N as i64);
            let Some(z) = at(x, y) else { return false };
            [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(dx, dy)| at(x + dx, y + dy).is_none_or(|n| (n - z).abs() > 0.1 * z))
        })
        .collect()
}

struct Errors {
    mean: f64,
    edges: f64,
    /// The mean of GPU − reference: negative where the GPU over-darkens.
    bias: f64,
}

fn errors(gpu: &[f32], reference: &[Option<AoPixel>]) -> Errors {
    let edge = discontinuities(reference);
    let (mut all, mut n, mut e, mut ne, mut signed) = (0.0, 0, 0.0, 0, 0.0);
    for (i, r) in reference.iter().enumerate() {
        if let Some(p) = r {
            let d = (gpu[i] as f64 - p.ao as f64).abs();
            signed += gpu[i] as f64 - p.ao as f64;
            all += d;
            n += 1;
            if edge[i] {
                e += d;
                ne += 1;
            }
        }
    }
    Errors { mean: all / n.max(1) as f64, edges: e / ne.max(1) as f64, bias: signed / n.max(1) as f64 }
}

fn presets(radius: f32) -> Vec<(&'static str, AoSettings)> {
    let def = |s: AoSettings| AoSettings { radius, falloff: 0.0, ..s };
    vec![
        ("low", def(AoSettings::LOW)),
        ("medium", def(AoSettings::MEDIUM)),
        ("high", def(AoSettings::HIGH)),
        ("ultra", def(AoSettings::ULTRA)),
    ]
}

/// Each preset's name, AO and errors.
type Results = Vec<(&'static str, Vec<f32>, Errors)>;

fn run(s: &AoScene) -> (Vec<Option<AoPixel>>, Results) {
    let (view, projection) = (super::scene_view(s), super::scene_projection(s, 1.0, false));
    let vp = s.view_projection(1.0);
    assert!(
        (projection * view).abs_diff_eq(vp, 1e-4 * vp.abs().to_cols_array().iter().fold(0.0f32, |a, b| a.max(*b))),
        "the GPU sees what the tracer sees"
    );
    let def = AoDefinition { radius: s.radius, falloff: 0.0 };
    let reference = reference_image(&s.trace(), projection * view, N, N, &def, RAYS);
    let out = with_gl(|ctx| {
        let r = scene::render(ctx, &s.instances, view, projection, (N, N));
        // The caller's normals instead of the depth's: the same estimate within the noise.
        let high = AoSettings { radius: s.radius, falloff: 0.0, ..AoSettings::HIGH };
        let with_normals = ao_of(ctx, (N, N), high, SceneDepth::standard(r.depth()), projection, Some(r.normals()));
        let e = errors(&with_normals, &reference);
        println!("{} high with the scene's normals: mean {:.4}, discontinuities {:.4}", s.name, e.mean, e.edges);
        assert!(e.mean < 0.05, "{} with normals: {:.4}", s.name, e.mean);
        presets(s.radius)
            .into_iter()
            .map(|(name, settings)| {
                let ao = ao_of(ctx, (N, N), settings, SceneDepth::standard(r.depth()), projection, None);
                let e = errors(&ao, &reference);
                println!("{} {name}: mean {:.4}, discontinuities {:.4}, bias {:+.4}", s.name, e.mean, e.edges, e.bias);
                (name, ao, e)
            })
            .collect()
    });
    (reference, out)
}

#[test]
fn every_preset_is_near_the_ray_traced_ao() {
    let mut by_preset = [0.0f64; 4];
    let scenes = ao_scenes();
    for s in &scenes {
        let (reference, results) = run(s);
        for (k, (name, ao, e)) in results.iter().enumerate() {
            by_preset[k] += e.mean / scenes.len() as f64;
            assert!(ao.iter().all(|v| v.is_finite()), "{} {name}: non-finite AO", s.name);
            assert!(e.mean < 0.1, "{} {name}: mean error {:.4}", s.name, e.mean);
            for (scene, preset, mean, edges) in QUOTED {
                if scene == s.name && preset == *name {
                    assert!(
                        e.mean >= mean / 10.0 && e.mean <= mean * 10.0,
                        "{scene} {preset}: mean {} vs quoted {mean}",
                        e.mean
                    );
                    assert!(
                        e.edges >= edges / 10.0 && e.edges <= edges * 10.0,
                        "{scene} {preset}: edges {} vs quoted {edges}",
                        e.edges
                    );
                }
            }
        }
        if s.name == "pole and far wall" {
            no_halo(s, &reference, &results);
        }
    }
    // The error falls as the presets cost more (averaged over the scenes), and the default is
    // well inside the bound above.
    println!("mean error by preset, over the scenes: {by_preset:.4?}");
    assert!(by_preset.windows(2).all(|w| w[1] < w[0]), "{by_preset:?}");
    assert!(by_preset[2] < 0.035, "high: {}", by_preset[2]);
}

/// On the far wall behind the thin pole (3 m from it, farther than R), no pixel is darker
/// than 0.98: the pole's depth is not taken for an occluder of the wall (the halo of
/// LearnOpenGL#311). Wall pixels within R of the floor are left out (that crease is real).
fn no_halo(s: &AoScene, reference: &[Option<AoPixel>], results: &Results) {
    let wall: Vec<usize> = (0..reference.len())
        .filter(|&i| {
            reference[i].as_ref().is_some_and(|p| (p.position.z + 3.0).abs() < 0.01 && p.position.y > s.radius + 0.05)
        })
        .collect();
    assert!(wall.len() > 2000, "the wall fills much of the view: {}", wall.len());
    for (name, ao, _) in results {
        let darkest = wall.iter().map(|&i| ao[i]).fold(1.0f32, f32::min);
        println!("{} {name}: darkest wall pixel {darkest:.4} ({} pixels)", s.name, wall.len());
        assert!(darkest >= 0.98, "{name}: a halo on the wall behind the pole ({darkest})");
    }
}

/// The cost of each preset at 1280×720 in copy passes (`glFinish` and the wall clock, the
/// median of 7 runs) on the bunny scene's depth. Measured once for docs/effects/ao.md:
/// `cargo test --release -p glfx-tests --test ao -- --ignored --nocapture`.
#[test]
#[ignore]
fn cost_at_1280x720() {
    use glfx_effects::ao::{Ao, AoInput};
    use glfx_gl::TextureFormat;
    let s = ao_scenes().into_iter().find(|s| s.name == "bunny on plane").unwrap();
    let (w, h) = (1280u32, 720u32);
    let (view, projection) = (super::scene_view(&s), super::scene_projection(&s, w as f32 / h as f32, false));
    glfx_tests::with_gl(|ctx| {
        let r = scene::render(ctx, &s.instances, view, projection, (w, h));
        let median = |f: &mut dyn FnMut()| glfx_tests::time_ms(7, f).0;
        let copy_src = glfx_tests::quad::target(ctx, w, h, TextureFormat::Rgba16f);
        let copy_dst = glfx_tests::quad::target(ctx, w, h, TextureFormat::Rgba16f);
        let blit = glfx_effects::tonemap::Blit::new(ctx).unwrap();
        let copy = median(&mut || blit.copy(copy_src.color(0), &copy_dst));
        println!("copy pass: {copy:.2} ms");
        for (name, settings) in presets(s.radius) {
            let mut ao = Ao::new(ctx, (w, h), settings).unwrap();
            let input = AoInput { depth: SceneDepth::standard(r.depth()), projection, normals: None };
            ao.render(&input).unwrap();
            let ms = median(&mut || {
                ao.render(&input).unwrap();
            });
            println!("ao {name}: {ms:.2} ms = {:.2} copy passes", ms / copy);
        }
    });
}

/// Stable in motion: along a 30-frame camera path round the box (1° a frame), the mean
/// frame-to-frame change of the AO over the occluded pixels (ray-traced AO under 0.98 in both
/// frames), against that of the ray-traced AO of the same frames (the change the motion itself
/// makes, plus its own 256-ray noise), at HIGH. The excess would be the flicker.
#[test]
fn the_ao_is_stable_along_a_camera_path() {
    let mut s = ao_scenes().into_iter().find(|s| s.name == "box on plane").unwrap();
    let def = AoDefinition { radius: s.radius, falloff: 0.0 };
    let settings = AoSettings { radius: s.radius, falloff: 0.0, ..AoSettings::HIGH };
    let start = s.eye - s.target;
    let frames: Vec<(Vec<f32>, Vec<Option<AoPixel>>)> = (0..30)
        .map(|k| {
            s.eye = s.target + Mat4::from_rotation_y((k as f32).to_radians()).transform_vector3(start);
            let (view, projection) = (super::scene_view(&s), super::scene_projection(&s, 1.0, false));
            let reference = reference_image(&s.trace(), projection * view, N, N, &def, 256);
            let gpu = with_gl(|ctx| {
                let r = scene::render(ctx, &s.instances, view, projection, (N, N));
                ao_of(ctx, (N, N), settings.clone(), SceneDepth::standard(r.depth()), projection, None)
            });
            (gpu, reference)
        })
        .collect();
    let change = |k: usize, gpu: bool| -> f64 {
        let ((a, ra), (b, rb)) = (&frames[k - 1], &frames[k]);
        let occluded = |r: &Option<AoPixel>| r.as_ref().is_some_and(|p| p.ao < 0.98);
        let both: Vec<usize> = (0..a.len()).filter(|&i| occluded(&ra[i]) && occluded(&rb[i])).collect();
        let d = |i: usize| {
            if gpu {
                (a[i] - b[i]).abs()
            } else {
                (ra[i].as_ref().unwrap().ao - rb[i].as_ref().unwrap().ao).abs()
            }
        };
        both.iter().map(|&i| d(i) as f64).sum::<f64>() / both.len() as f64
    };
    let n = (frames.len() - 1) as f64;
    let gpu: f64 = (1..frames.len()).map(|k| change(k, true)).sum::<f64>() / n;
    let reference: f64 = (1..frames.len()).map(|k| change(k, false)).sum::<f64>() / n;
    println!("camera path: mean frame-to-frame AO change {gpu:.4} (ray-traced, 256 rays: {reference:.4})");
    within_10x("path change", gpu, PATH_CHANGE);
    assert!(gpu < 2.0 * reference, "the AO flickers: {gpu:.4} a frame against the motion's {reference:.4}");
}

/// docs/effects/ao.md: the GPU AO's mean frame-to-frame change along the path.
const PATH_CHANGE: f64 = 0.0047;

fn within_10x(what: &str, got: f64, quoted: f64) {
    assert!(got >= quoted / 10.0 && got <= quoted * 10.0, "{what}: measured {got:.4}, docs quote {quoted}");
}
