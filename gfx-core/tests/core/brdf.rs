use crate::util::{assert_close, Rng};
use glfx_core::brdf::*;
use glfx_core::glam::Vec3;
use std::f32::consts::PI;

#[test]
fn terms_match_hand_computed_values() {
    // a = 1: D is 1/π everywhere; V = 0.5 / (n·l + n·v).
    for nh in [0.0, 0.3, 1.0] {
        assert_close(d_ggx(nh, 1.0), 1.0 / PI, 1e-6, "D(a=1)");
    }
    assert_close(v_smith_ggx_correlated(1.0, 1.0, 1.0), 0.25, 1e-6, "V(1,1,1)");
    assert_close(v_smith_ggx_correlated(0.5, 0.25, 1.0), 0.5 / 0.75, 1e-6, "V(.5,.25,1)");
    // a = 0.25, n·h = 1: D = 1/(π a²) = 5.092958.
    assert_close(d_ggx(1.0, 0.25), 1.0 / (PI * 0.0625), 1e-4, "D peak");
    // a = 0.5, n·h = 0.5: a² = 0.25, denom = 0.25·(-0.75) + 1 = 0.8125 → D = 0.25/(π·0.66015625).
    assert_close(d_ggx(0.5, 0.5), 0.25 / (PI * 0.8125 * 0.8125), 1e-6, "D mid");
    // V at a = 0.5, n·v = 0.5, n·l = 0.8: sqrt(.25·.75+.25)=.661438, sqrt(.64·.75+.25)=.854400.
    let want = 0.5 / (0.8 * 0.661_437_8 + 0.5 * 0.854_400_4);
    assert_close(v_smith_ggx_correlated(0.5, 0.8, 0.5), want, 1e-6, "V mid");
    let f0 = Vec3::new(0.04, 0.5, 1.0);
    assert_eq!(f_schlick(f0, 1.0), f0);
    assert!((f_schlick(f0, 0.0) - Vec3::ONE).length() < 1e-6);
    // v·h = 0.5: (0.5)^5 = 0.03125.
    assert_close(f_schlick(Vec3::splat(0.04), 0.5).x, 0.04 + 0.96 * 0.03125, 1e-6, "F mid");
    assert_eq!(f_schlick(f0, 1.5), f0, "negative base saturated");
    // Karis falloff at d = 1, r = 2: (1 - 1/16)² / 2.
    assert_close(point_light_falloff(1.0, 2.0), (15.0f32 / 16.0).powi(2) / 2.0, 1e-6, "falloff");
    assert_eq!(point_light_falloff(0.0, 5.0), 1.0);
    assert_eq!(point_light_falloff(5.0, 5.0), 0.0);
    assert_eq!(point_light_falloff(9.0, 5.0), 0.0);
    assert_eq!(point_light_falloff(1.0, 0.0), 0.0);
}

fn input(nv: f32, nl: f32, nh: f32, vh: f32, r: f32, m: f32, albedo: Vec3) -> BrdfInput {
    BrdfInput { n_dot_v: nv, n_dot_l: nl, n_dot_h: nh, v_dot_h: vh, perceptual_roughness: r, metallic: m, albedo }
}

#[test]
fn evaluate_matches_hand_computed_values() {
    // r = 1, dielectric, albedo 0.5, all dots 1: F = 0.04, D = 1/π, V = 1/4,
    // diffuse = 0.96·0.5/π, specular = 0.04/(4π) → total 0.49/π.
    let out = evaluate(&input(1.0, 1.0, 1.0, 1.0, 1.0, 0.0, Vec3::splat(0.5)));
    assert!((out - Vec3::splat(0.49 / PI)).abs().max_element() < 1e-6, "{out}");
    // r = 0.5 (a = 0.25), metal, n·h = 1: D = 16/π, V = 1/4, F = albedo.
    let albedo = Vec3::new(1.0, 0.5, 0.25);
    let out = evaluate(&input(1.0, 1.0, 1.0, 1.0, 0.5, 1.0, albedo));
    assert!((out - albedo * (4.0 / PI)).abs().max_element() < 1e-4, "{out}");
    // n·l = 0.5 halves a diffuse-only-ish lobe's factor: check linearity in n·l at r = 1, n·h = 1.
    let half = evaluate(&input(1.0, 0.5, 1.0, 1.0, 1.0, 0.0, Vec3::splat(0.5)));
    let v = 0.5 / (0.5 + 1.0);
    let want = (0.48 / PI + 0.04 * v / PI) * 0.5;
    assert_close(half.x, want, 1e-6, "n·l = 0.5");
    assert_eq!(evaluate(&input(1.0, 0.0, 1.0, 1.0, 0.5, 0.0, Vec3::ONE)), Vec3::ZERO);
    assert_eq!(evaluate(&input(1.0, -0.3, 1.0, 1.0, 0.5, 0.0, Vec3::ONE)), Vec3::ZERO);
    // Roughness 0 is clamped: same as MIN_PERCEPTUAL_ROUGHNESS.
    let a = evaluate(&input(0.7, 0.7, 1.0, 0.7, 0.0, 0.0, Vec3::ONE));
    let b = evaluate(&input(0.7, 0.7, 1.0, 0.7, MIN_PERCEPTUAL_ROUGHNESS, 0.0, Vec3::ONE));
    assert_eq!(a, b);
    // The clamp to the fp16 maximum: the D peak at the minimum roughness is ~77,600.
    let peak = d_ggx(1.0, MIN_ALPHA);
    assert!(peak > FP16_MAX && peak < 78_000.0, "peak {peak}");
    let hot = evaluate(&input(0.0, 1e-3, 1.0, 1.0, 0.0, 1.0, Vec3::ONE));
    assert!(hot.max_element() <= FP16_MAX);
    // evaluate_vectors agrees with evaluate for a simple configuration.
    let (n, v, l) = (Vec3::Z, Vec3::new(0.6, 0.0, 0.8), Vec3::new(-0.6, 0.0, 0.8));
    let ev = evaluate_vectors(n, v, l, 0.4, 0.2, albedo);
    assert!((ev - evaluate(&input(0.8, 0.8, 1.0, 0.8, 0.4, 0.2, albedo))).length() < 1e-6);
}

#[test]
fn no_nan_or_inf_over_a_grid() {
    let dots = [-1.0, -1e-6, 0.0, 1e-6, 1e-4, 0.01, 0.3, 0.7, 0.999, 1.0, 1.0 + 1e-6, f32::NAN];
    let rough = [0.0, 1e-4, MIN_PERCEPTUAL_ROUGHNESS, 0.1, 0.5, 1.0, 2.0, f32::NAN];
    let mut count = 0;
    for nv in dots {
        for nl in dots {
            for nh in dots {
                for vh in [-0.2, 0.0, 0.5, 1.0, 1.2] {
                    for r in rough {
                        for m in [0.0, 0.5, 1.0] {
                            let out = evaluate(&input(nv, nl, nh, vh, r, m, Vec3::new(1.0, 0.5, 0.0)));
                            assert!(out.is_finite() && out.min_element() >= 0.0 && out.max_element() <= FP16_MAX);
                            count += 1;
                        }
                    }
                }
            }
        }
    }
    for a in [0.0, 1e-8, MIN_ALPHA, 1.0] {
        for nv in [0.0, 1.0] {
            assert!(d_ggx(1.0, a).is_finite() && v_smith_ggx_correlated(nv, 0.0, a).is_finite());
        }
    }
    assert!(evaluate_vectors(Vec3::ZERO, Vec3::Z, -Vec3::Z, 0.0, 0.0, Vec3::ONE).is_finite());
    println!("{count} BRDF evaluations finite");
}

/// Specular directional albedo ∫ D·V·(F=1)·n·l dω at view angle n·v, by GGX
/// importance sampling of h: pdf(l) = D n·h / (4 v·h), so each sample is
/// V · n·l · 4 v·h / n·h.
fn spec_albedo_importance(nv: f32, r: f32, samples: u32, rng: &mut Rng) -> f32 {
    let a = r * r;
    let v = Vec3::new((1.0 - nv * nv).sqrt(), 0.0, nv);
    let mut sum = 0.0f64;
    for _ in 0..samples {
        let (u1, u2) = (rng.f32(), rng.f32());
        let cos_t = ((1.0 - u1) / (1.0 + u1 * (a * a - 1.0))).sqrt();
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let phi = 2.0 * PI * u2;
        let h = Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t);
        let vh = v.dot(h);
        let l = 2.0 * vh * h - v;
        if l.z > 0.0 && vh > 0.0 {
            sum += (v_smith_ggx_correlated(nv, l.z, a) * l.z * 4.0 * vh / h.z) as f64;
        }
    }
    (sum / samples as f64) as f32
}

/// The same integral with cosine-weighted hemisphere sampling (a cross-check).
fn spec_albedo_cosine(nv: f32, r: f32, samples: u32, rng: &mut Rng) -> f32 {
    let a = r * r;
    let v = Vec3::new((1.0 - nv * nv).sqrt(), 0.0, nv);
    let mut sum = 0.0f64;
    for _ in 0..samples {
        let (u1, u2) = (rng.f32(), rng.f32());
        let (s, phi) = (u1.sqrt(), 2.0 * PI * u2);
        let l = Vec3::new(s * phi.cos(), s * phi.sin(), (1.0 - u1).max(0.0).sqrt());
        let h = (v + l).normalize();
        // pdf = n·l / π, so the n·l cancels.
        sum += (d_ggx(h.z, a) * v_smith_ggx_correlated(nv, l.z, a) * PI) as f64;
    }
    (sum / samples as f64) as f32
}

/// Upper bound of the Monte Carlo specular albedo with F = 1. The true value is at most 1 (a
/// single-scattering microfacet lobe loses energy); measured max 1.0002 (r = 0.05, n·v = 0.2, the
/// estimator's noise at 100,000 samples), so the bound allows 5x that noise above 1.
const MAX_SPEC_ALBEDO: f32 = 1.001;

#[test]
fn specular_directional_albedo_is_at_most_one() {
    let mut rng = Rng::new(42);
    let mut table = String::new();
    for r in [0.05f32, 0.1, 0.25, 0.5, 0.75, 1.0] {
        table += &format!("r={r:<5}");
        for nv in [0.05f32, 0.2, 0.5, 0.8, 1.0] {
            let e = spec_albedo_importance(nv, r, 100_000, &mut rng);
            assert!(e <= MAX_SPEC_ALBEDO, "r {r} n·v {nv}: albedo {e} (bound {MAX_SPEC_ALBEDO})");
            assert!(e > 0.3, "r {r} n·v {nv}: albedo {e} suspiciously low");
            table += &format!(" nv={nv}:{e:.4}");
            if r >= 0.5 {
                let c = spec_albedo_cosine(nv, r, 200_000, &mut rng);
                assert!((c - e).abs() < 0.03, "r {r} n·v {nv}: importance {e} vs cosine {c}");
            }
        }
        table += "\n";
    }
    println!("specular directional albedo (F = 1):\n{table}");
}
