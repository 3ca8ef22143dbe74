//! Each IBL term against its Monte Carlo truth (`glfx_tests::ibl_reference`, 4096 samples per
//! query and part), per preset, on the area-light environment: diffuse irradiance, the
//! prefiltered radiance, the DFG term, and the full lighting (split sum, compensation off)
//! against the single-scattering integral. docs/effects/ibl.md quotes the figures; they are
//! asserted within 10×, with bounds that a broken term fails.

use glam::Vec3;
use glfx_effects::ibl::{environment, Ibl, IblSettings};
use glfx_tests::ibl_reference::{self as truth, Environment, Surface};
use glfx_tests::with_gl;

use super::{directions, probe, relative, Input, Probe};

const SAMPLES: u32 = 4096;

/// Mean and max of `errors`.
fn stats(errors: &[f32]) -> (f32, f32) {
    (errors.iter().sum::<f32>() / errors.len() as f32, errors.iter().cloned().fold(0.0, f32::max))
}

fn surfaces() -> Vec<Surface> {
    let mut s = Vec::new();
    let normals = [Vec3::Y, Vec3::new(0.6, 0.3, -0.74).normalize(), Vec3::new(-0.5, -0.2, 0.84).normalize()];
    for n in normals {
        let (t, _) = (n.cross(if n.y.abs() < 0.9 { Vec3::Y } else { Vec3::X }).normalize(), ());
        for nv in [0.15f32, 0.5, 0.95] {
            let v = (n * nv + t * (1.0 - nv * nv).sqrt()).normalize();
            for roughness in [0.1f32, 0.4, 0.7, 1.0] {
                for metallic in [0.0f32, 1.0] {
                    s.push(Surface { n, v, roughness, metallic, albedo: Vec3::new(0.9, 0.7, 0.5) });
                }
            }
        }
    }
    s
}

/// One preset's errors on one environment, and its bake time.
#[derive(Debug)]
pub struct Errors {
    /// (mean, max) relative error of `E(n)/π` over 26 normals.
    pub irradiance: (f32, f32),
    /// (mean, max) relative error of the prefiltered radiance over 9 directions × 5 roughnesses.
    pub prefiltered: (f32, f32),
    /// (mean, max) absolute error of `A` and `B` over 6 n·v × 5 roughnesses.
    pub dfg: (f32, f32),
    /// (mean, max) relative error of the full lighting against the single-scattering truth.
    pub full: (f32, f32),
    /// Median milliseconds of `Ibl::bake` (5 runs).
    pub bake_ms: f64,
}

/// The errors of `settings` on `env` (compensation off: the truth is single scattering).
pub fn errors(ctx: &glfx_gl::Context, env: &Environment, settings: IblSettings) -> Errors {
    let cube = environment::from_fn(ctx, 128, "test-env", |d| env.radiance(d)).unwrap();
    let mut ibl = Ibl::new(ctx, IblSettings { multi_scatter: false, ..settings }).unwrap();
    let (bake_ms, _) = glfx_tests::time_ms(5, || ibl.bake(&cube).unwrap());
    let dirs = directions();
    let inputs: Vec<Input> = dirs.iter().map(|&n| Input { n, v: n, roughness: 0.0, metallic: 0.0 }).collect();
    let got = probe(ctx, &ibl, Probe::Diffuse, &inputs, Vec3::ONE);
    let e_irr: Vec<f32> =
        dirs.iter().zip(&got).map(|(&n, &g)| relative(g, truth::irradiance(env, n, SAMPLES))).collect();

    let mut inputs = Vec::new();
    for &n in dirs.iter().step_by(3) {
        for r in [0.1f32, 0.25, 0.5, 0.75, 1.0] {
            inputs.push(Input { n, v: n, roughness: r, metallic: 0.0 });
        }
    }
    let got = probe(ctx, &ibl, Probe::Prefiltered, &inputs, Vec3::ONE);
    let e_pre: Vec<f32> = inputs
        .iter()
        .zip(&got)
        .map(|(q, &g)| relative(g, truth::prefiltered(env, q.n, q.roughness, SAMPLES)))
        .collect();

    let mut inputs = Vec::new();
    for nv in [0.05f32, 0.2, 0.37, 0.61, 0.83, 0.97] {
        for r in [0.07f32, 0.22, 0.45, 0.68, 0.91] {
            inputs.push(Input {
                n: Vec3::Z,
                v: Vec3::new((1.0 - nv * nv).sqrt(), 0.0, nv),
                roughness: r,
                metallic: 0.0,
            });
        }
    }
    let got = probe(ctx, &ibl, Probe::Dfg, &inputs, Vec3::ONE);
    let e_dfg: Vec<f32> = inputs
        .iter()
        .zip(&got)
        .map(|(q, g)| {
            let (a, b) = glfx_effects::ibl::math::dfg(q.v.z, q.roughness, 16384);
            (g.x - a).abs().max((g.y - b).abs())
        })
        .collect();

    let surf = surfaces();
    let mut e_full = Vec::new();
    for metallic in [0.0f32, 1.0] {
        let group: Vec<&Surface> = surf.iter().filter(|s| s.metallic == metallic).collect();
        let inputs: Vec<Input> =
            group.iter().map(|s| Input { n: s.n, v: s.v, roughness: s.roughness, metallic: s.metallic }).collect();
        let got = probe(ctx, &ibl, Probe::Lighting, &inputs, group[0].albedo);
        e_full.extend(group.iter().zip(&got).map(|(s, &g)| relative(g, truth::lighting(env, s, SAMPLES))));
    }
    Errors { irradiance: stats(&e_irr), prefiltered: stats(&e_pre), dfg: stats(&e_dfg), full: stats(&e_full), bake_ms }
}

/// The showcase's sun over the sky, baked without its disc (what the renderer bakes).
fn sky() -> Environment {
    let sun = glfx_core::Sun::from_angles(16f32.to_radians(), 215f32.to_radians(), Vec3::new(1.0, 0.92, 0.8), 4.0);
    Environment {
        name: "baked sky",
        smooth: Box::new(move |d| glfx_effects::sky::radiance(d, Some(sun), false)),
        discs: vec![],
    }
}

const PRESETS: [(&str, IblSettings); 4] = [
    ("low", IblSettings::LOW),
    ("medium", IblSettings::MEDIUM),
    ("high", IblSettings::HIGH),
    ("ultra", IblSettings::ULTRA),
];

/// docs/effects/ibl.md, area lights: (preset, mean irradiance, mean prefiltered, max DFG, mean
/// full) errors.
const QUOTED: [(&str, f32, f32, f32, f32); 4] = [
    ("low", 0.0822, 0.216, 0.0140, 0.284),
    ("medium", 0.0484, 0.133, 0.0115, 0.219),
    ("high", 0.0354, 0.144, 0.0115, 0.255),
    ("ultra", 0.0239, 0.0744, 0.0099, 0.222),
];

fn within_10x(what: &str, got: f32, quoted: f32) {
    assert!(got <= quoted * 10.0 && got >= quoted / 10.0, "{what}: {got} against the quoted {quoted}");
}

#[test]
fn presets_against_monte_carlo() {
    with_gl(|ctx| {
        for env in [Environment::area_lights(), sky()] {
            for (name, s) in PRESETS {
                let e = errors(ctx, &env, s);
                println!(
                    "{} {name}: irradiance {:.4}/{:.4} prefiltered {:.4}/{:.4} dfg {:.4}/{:.4} full {:.4}/{:.4} (mean/max), bake {:.1} ms",
                    env.name, e.irradiance.0, e.irradiance.1, e.prefiltered.0, e.prefiltered.1, e.dfg.0, e.dfg.1,
                    e.full.0, e.full.1, e.bake_ms
                );
                if env.name == "area lights" {
                    let q = QUOTED.iter().find(|q| q.0 == name).unwrap();
                    within_10x(&format!("{name} irradiance"), e.irradiance.0, q.1);
                    within_10x(&format!("{name} prefiltered"), e.prefiltered.0, q.2);
                    within_10x(&format!("{name} dfg"), e.dfg.1, q.3);
                    within_10x(&format!("{name} full"), e.full.0, q.4);
                    // The maps' own terms are deterministic (Hammersley sets): within 1.5× here.
                    for (what, got, quoted) in
                        [("irradiance", e.irradiance.0, q.1), ("prefiltered", e.prefiltered.0, q.2)]
                    {
                        assert!(got < quoted * 1.5, "{name} {what}: {got} against the quoted {quoted}");
                    }
                }
                // Bounds a broken term fails (a wrong SH band, lobe or LUT axis is far off).
                assert!(e.irradiance.0 < 0.1, "{} {name}: irradiance {:?}", env.name, e.irradiance);
                assert!(e.prefiltered.0 < 0.3, "{} {name}: prefiltered {:?}", env.name, e.prefiltered);
                assert!(e.dfg.1 < 0.02, "{} {name}: dfg {:?}", env.name, e.dfg);
            }
        }
    });
}

/// docs/effects/ibl.md: the split sum's own mean error (exact inputs on the CPU against the
/// full integral) on the area lights, by n·v: the grazing error is the method's, not a map's.
const SPLIT_SUM_OWN: [(f32, f32); 3] = [(0.15, 0.455), (0.5, 0.137), (0.95, 0.034)];

#[test]
fn split_sum_own_error_by_view_angle() {
    for env in [Environment::area_lights(), sky()] {
        for (nv, quoted) in SPLIT_SUM_OWN {
            let e: Vec<f32> = surfaces()
                .iter()
                .filter(|s| (s.n.dot(s.v) - nv).abs() < 0.01)
                .map(|s| relative(truth::split_sum(&env, s, SAMPLES), truth::lighting(&env, s, SAMPLES)))
                .collect();
            let (mean, max) = stats(&e);
            println!("{}: n·v {nv}: split sum against the truth {mean:.4} mean, {max:.4} max", env.name);
            if env.name == "area lights" {
                within_10x(&format!("split sum at n·v {nv}"), mean, quoted);
            }
        }
    }
}
