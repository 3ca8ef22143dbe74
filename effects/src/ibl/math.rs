//! The split-sum integrals as plain functions, the formulas `prefilter.glsl`, `irradiance.glsl`
//! and `ibl.glsl` evaluate, with CPU tests: Hammersley points, GGX importance sampling, the
//! DFG terms and their LUT, Karis' analytic fit, the PDF-based source mip (Colbert and
//! Křivánek, GPU Gems 3 ch. 20), multi-scatter energy compensation (Fdez-Agüera 2019, as in
//! Filament) and specular occlusion (Lagarde and de Rousiers 2014).

use glam::Vec3;
use glfx_core::brdf::{v_smith_ggx_correlated, MIN_N_DOT_V, MIN_PERCEPTUAL_ROUGHNESS};
use std::f32::consts::PI;

/// Point `i` of `n` of the Hammersley set: `(i / n, radical inverse of i in base 2)`.
pub fn hammersley(i: u32, n: u32) -> (f32, f32) {
    (i as f32 / n.max(1) as f32, i.reverse_bits() as f32 * 2.328_306_4e-10)
}

/// A GGX-distributed half vector around +Z for the point `u` in `[0, 1)²` and GGX alpha `a`
/// (pdf over half vectors `D(h) n·h`).
pub fn sample_ggx(u: (f32, f32), a: f32) -> Vec3 {
    let phi = 2.0 * PI * u.0;
    let cos2 = ((1.0 - u.1) / (1.0 + (a * a - 1.0) * u.1)).clamp(0.0, 1.0);
    let (c, s) = (cos2.sqrt(), (1.0 - cos2).sqrt());
    Vec3::new(s * phi.cos(), s * phi.sin(), c)
}

/// A cosine-distributed direction around +Z (pdf `cos θ / π`).
pub fn sample_cosine(u: (f32, f32)) -> Vec3 {
    let phi = 2.0 * PI * u.0;
    let r = u.1.sqrt();
    Vec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u.1).max(0.0).sqrt())
}

/// GGX alpha of a perceptual roughness, with the BRDF's floor.
pub fn alpha(perceptual_roughness: f32) -> f32 {
    let r = perceptual_roughness.clamp(MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    r * r
}

/// Karis' split-sum DFG terms `(A, B)` for `n·v` and perceptual roughness, by `samples`
/// GGX-importance-sampled directions: the directional albedo of the specular lobe is
/// `F0·A + B`, with the project's BRDF (height-correlated Smith, Schlick).
pub fn dfg(n_dot_v: f32, perceptual_roughness: f32, samples: u32) -> (f32, f32) {
    let nv = n_dot_v.clamp(MIN_N_DOT_V, 1.0);
    let v = Vec3::new((1.0 - nv * nv).sqrt(), 0.0, nv);
    let a = alpha(perceptual_roughness);
    let (mut sa, mut sb) = (0.0f64, 0.0f64);
    for i in 0..samples {
        let h = sample_ggx(hammersley(i, samples), a);
        let vh = v.dot(h);
        let l = 2.0 * vh * h - v;
        if l.z <= 0.0 || vh <= 0.0 {
            continue;
        }
        // f·cos/pdf with pdf = D n·h / (4 v·h): V · 4 (v·h) (n·l) / (n·h).
        let g = v_smith_ggx_correlated(nv, l.z, a) * 4.0 * vh * l.z / h.z.max(1e-7);
        let fc = (1.0 - vh).clamp(0.0, 1.0).powi(5);
        sa += f64::from(g * (1.0 - fc));
        sb += f64::from(g * fc);
    }
    ((sa / f64::from(samples)) as f32, (sb / f64::from(samples)) as f32)
}

/// The DFG LUT, `size`² texels of `(A, B)` interleaved, bottom row first: column `i` is
/// `n·v = (i + 0.5) / size`, row `j` perceptual roughness `(j + 0.5) / size`.
pub fn dfg_lut(size: u32, samples: u32) -> Vec<f32> {
    let mut out = Vec::with_capacity((size * size * 2) as usize);
    for j in 0..size {
        for i in 0..size {
            let (a, b) = dfg((i as f32 + 0.5) / size as f32, (j as f32 + 0.5) / size as f32, samples);
            out.extend([a, b]);
        }
    }
    out
}

/// Karis' analytic approximation of `(A, B)` ("Physically Based Shading on Mobile", 2014,
/// after Lazarov), fitted to UE4's BRDF (Schlick-Smith visibility).
pub fn dfg_analytic(n_dot_v: f32, perceptual_roughness: f32) -> (f32, f32) {
    let r = perceptual_roughness.clamp(0.0, 1.0);
    let rv = [1.0 - r, r * -0.0275 + 0.0425, r * -0.572 + 1.04, r * 0.022 - 0.04];
    let a004 = (rv[0] * rv[0]).min((-9.28 * n_dot_v.clamp(0.0, 1.0)).exp2()) * rv[0] + rv[1];
    (a004 * -1.04 + rv[2], a004 * 1.04 + rv[3])
}

/// Multi-scatter energy compensation for the specular lobe: `1 + F0 (1 / (A + B) − 1)`, so that
/// a white furnace sees no energy lost to single scattering (Fdez-Agüera 2019; Filament).
pub fn energy_compensation(f0: Vec3, a: f32, b: f32) -> Vec3 {
    Vec3::ONE + f0 * (1.0 / (a + b).max(1e-4) - 1.0)
}

/// Specular occlusion from ambient occlusion (Lagarde and de Rousiers 2014, "Moving Frostbite
/// to PBR", eq. 12): `saturate((n·v + ao)^exp2(−16 r − 1) − 1 + ao)`.
pub fn specular_occlusion(n_dot_v: f32, ao: f32, perceptual_roughness: f32) -> f32 {
    let e = (-16.0 * perceptual_roughness - 1.0).exp2();
    ((n_dot_v + ao).max(0.0).powf(e) - 1.0 + ao).clamp(0.0, 1.0)
}

/// The source mip for one of `samples` directions drawn with density `pdf` (per steradian)
/// from a cube map whose level 0 has `size`² texels per face: the level whose texel covers the
/// sample's share of the sphere, `½ log2(Ω_s / Ω_p) + LOD_BIAS` with `Ω_s = 1 / (samples · pdf)`
/// and `Ω_p = 4π / (6 size²)`. Colbert and Křivánek bias by +1 toward the smoother level; this
/// crate's [`LOD_BIAS`] is −0.5, chosen by the error against Monte Carlo truth
/// (docs/effects/ibl.md; `sampling.glsl`).
pub fn source_lod(pdf: f32, samples: u32, size: u32) -> f32 {
    let omega_s = 1.0 / (samples.max(1) as f32 * pdf.max(1e-8));
    let omega_p = 4.0 * PI / (6.0 * (size * size) as f32);
    (0.5 * (omega_s / omega_p).log2() + LOD_BIAS).max(0.0)
}

/// The bias [`source_lod`] adds (the shaders' `LOD_BIAS`).
pub const LOD_BIAS: f32 = -0.5;

/// The perceptual roughness that mip `level` of an `levels`-level prefiltered cube holds:
/// linear from 0 at level 0 to 1 at the last level.
pub fn level_roughness(level: u32, levels: u32) -> f32 {
    if levels <= 1 {
        0.0
    } else {
        level as f32 / (levels - 1) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dfg_of_a_smooth_surface_is_schlick() {
        // r → 0: the lobe is a mirror, so A + B = 1 and B = (1 − n·v)^5 (F at the mirror).
        for nv in [0.2f32, 0.5, 0.9] {
            let (a, b) = dfg(nv, 0.0, 1024);
            let fc = (1.0 - nv).powi(5);
            assert!((a + b - 1.0).abs() < 0.02, "n·v {nv}: A + B = {}", a + b);
            assert!((b - fc).abs() < 0.01, "n·v {nv}: B {b} vs {fc}");
        }
    }

    #[test]
    fn directional_albedo_never_exceeds_one_and_falls_with_roughness() {
        let mut last = 2.0;
        for r in [0.1f32, 0.4, 0.7, 1.0] {
            let (a, b) = dfg(0.5, r, 2048);
            assert!(a + b <= 1.0 + 1e-3 && a + b > 0.3, "r {r}: {}", a + b);
            assert!(a + b < last);
            last = a + b;
        }
    }

    #[test]
    fn importance_sampling_matches_a_quadrature_of_the_brdf() {
        // ∫ D V n·l dω over a 400 × 1600 grid in (cos θ, φ): the lobe's A + B with F = 1.
        for (nv, r) in [(0.0625f32, 0.8125f32), (0.9375, 0.8125), (0.5, 0.5), (0.2, 0.25)] {
            let a = alpha(r);
            let v = Vec3::new((1.0 - nv * nv).sqrt(), 0.0, nv);
            let n = 400;
            let cell = std::f64::consts::TAU / f64::from(4 * n * n);
            let mut sum = 0.0f64;
            for j in 0..n {
                for i in 0..4 * n {
                    let ct = (j as f32 + 0.5) / n as f32;
                    let phi = (i as f32 + 0.5) / (4 * n) as f32 * std::f32::consts::TAU;
                    let st = (1.0 - ct * ct).sqrt();
                    let l = Vec3::new(st * phi.cos(), st * phi.sin(), ct);
                    let h = (v + l).normalize();
                    let f = glfx_core::brdf::d_ggx(h.z, a) * v_smith_ggx_correlated(nv, ct, a) * ct;
                    sum += f64::from(f) * cell;
                }
            }
            let (sa, sb) = dfg(nv, r, 4096);
            assert!((sa + sb - sum as f32).abs() < 0.01, "n·v {nv}, r {r}: {} vs {sum}", sa + sb);
        }
    }

    #[test]
    fn analytic_fit_differs_from_this_brdf() {
        // Karis' fit is for UE4's Schlick-Smith visibility: against this BRDF's integral it is
        // off by up to about 0.3 (rough, grazing), which is why every preset uses the LUT.
        let mut worst: f32 = 0.0;
        for j in 0..8 {
            for i in 0..8 {
                let (nv, r) = ((i as f32 + 0.5) / 8.0, (j as f32 + 0.5) / 8.0);
                let (a, b) = dfg(nv, r, 1024);
                let (fa, fb) = dfg_analytic(nv, r);
                worst = worst.max((a - fa).abs()).max((b - fb).abs());
            }
        }
        assert!((0.2..0.4).contains(&worst), "worst {worst}");
    }

    #[test]
    fn energy_compensation_makes_a_white_metal_lossless() {
        let (a, b) = dfg(0.4, 1.0, 2048);
        let e = energy_compensation(Vec3::ONE, a, b);
        assert!(((a + b) * e.x - 1.0).abs() < 1e-5);
        assert!(e.x > 1.2, "rough metals lose over 15% to single scattering: {}", e.x);
        assert_eq!(energy_compensation(Vec3::ZERO, a, b), Vec3::ONE);
    }

    #[test]
    fn samples_are_unit_and_in_the_upper_hemisphere() {
        for i in 0..64 {
            let u = hammersley(i, 64);
            for h in [sample_ggx(u, 0.3), sample_cosine(u)] {
                assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0, "{h}");
            }
        }
        assert_eq!(hammersley(1, 2), (0.5, 0.5));
    }

    #[test]
    fn source_lod_follows_the_sample_share() {
        // Uniform sphere pdf 1/4π with 6 size² / 4 samples: 4 texels each, level 1 + the bias.
        let l = source_lod(1.0 / (4.0 * PI), 6 * 32 * 32, 64);
        assert!((l - 1.0 - LOD_BIAS).abs() < 1e-4, "{l}");
        // Sixteen times fewer samples again: two levels up.
        let l16 = source_lod(1.0 / (4.0 * PI), 6 * 8 * 8, 64);
        assert!((l16 - 3.0 - LOD_BIAS).abs() < 1e-4, "{l16}");
        assert_eq!(source_lod(1e9, 1, 64), 0.0);
    }

    #[test]
    fn specular_occlusion_limits() {
        assert_eq!(specular_occlusion(0.7, 1.0, 0.5), 1.0);
        assert_eq!(specular_occlusion(0.7, 0.0, 0.5), 0.0);
        let s = specular_occlusion(1.0, 0.5, 1.0);
        assert!(s > 0.45 && s < 0.55, "rough, facing: about ao, {s}");
    }
}
