//! CPU reference of the Cook-Torrance BRDF used by the GLSL shaders
//! (GGX distribution, height-correlated Smith visibility, Schlick Fresnel,
//! Lambert diffuse), written plainly so the GPU output can be checked
//! against it.
//!
//! `a` below is GGX alpha = perceptual roughness squared.

use crate::tangents::unit_or;
use glam::Vec3;
use std::f32::consts::PI;

/// Smallest perceptual roughness used (Filament's desktop value).
///
/// Why: the GGX peak `D(n·h = 1) = 1/(π a²) = 1/(π r⁴)` diverges as r → 0
/// (r = 0 gives 0/0 = NaN at n·h = 1, LearnOpenGL #93). At r = 0.045 the
/// peak is about 77,600, which is still *above* the fp16 maximum
/// ([`FP16_MAX`], 65,504) of an RGBA16F target, so the clamp on roughness
/// alone is not enough: [`evaluate`] (and the shaders) also clamp the final
/// value to `[0, FP16_MAX]` before it is written. (Filament uses 0.089 when
/// it computes in fp16, where the peak is ~5,000.)
pub const MIN_PERCEPTUAL_ROUGHNESS: f32 = 0.045;

/// Smallest GGX alpha: `MIN_PERCEPTUAL_ROUGHNESS²` (≈ 0.002025).
pub const MIN_ALPHA: f32 = MIN_PERCEPTUAL_ROUGHNESS * MIN_PERCEPTUAL_ROUGHNESS;

/// Largest finite half-float value; outputs are clamped to it.
pub const FP16_MAX: f32 = 65504.0;

/// Smallest n·v used, so grazing views never divide by zero.
pub const MIN_N_DOT_V: f32 = 1e-4;

fn saturate(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, 1.0)
    }
}

fn clamp_alpha(a: f32) -> f32 {
    if a.is_nan() {
        1.0
    } else {
        a.clamp(MIN_ALPHA, 1.0)
    }
}

/// GGX / Trowbridge-Reitz normal distribution
/// `D = a² / (π ((n·h)² (a² - 1) + 1)²)`.
///
/// `a` is clamped to `[MIN_ALPHA, 1]` and `n·h` to `[0, 1]`, so it is always finite. Evaluated
/// in f64: near the peak at low roughness `(n·h)²(a² − 1) + 1` cancels catastrophically in f32
/// (at the peak: 0.59% error at `a = MIN_ALPHA`, up to 1.5% for roughness just above the floor,
/// e.g. 0.0453), and this is the reference the shaders are checked against.
pub fn d_ggx(n_dot_h: f32, a: f32) -> f32 {
    let a2 = f64::from(clamp_alpha(a)) * f64::from(clamp_alpha(a));
    let nh = f64::from(saturate(n_dot_h));
    let denom = nh * nh * (a2 - 1.0) + 1.0;
    (a2 / (std::f64::consts::PI * denom * denom)) as f32
}

/// Height-correlated Smith-GGX visibility (Heitz 2014, Filament):
/// `V = 0.5 / (n·l √((n·v)²(1-a²)+a²) + n·v √((n·l)²(1-a²)+a²))`.
///
/// It already contains the `1 / (4 n·v n·l)` of the microfacet model, so the
/// specular term is `D·V·F`. Dots are clamped to `[0, 1]`, `a` to
/// `[MIN_ALPHA, 1]`, and the denominator kept above 1e-8 (so n·v = n·l = 0
/// gives a large finite value instead of a division by zero).
pub fn v_smith_ggx_correlated(n_dot_v: f32, n_dot_l: f32, a: f32) -> f32 {
    let a2 = clamp_alpha(a) * clamp_alpha(a);
    let (nv, nl) = (saturate(n_dot_v), saturate(n_dot_l));
    let ggx_v = nl * (nv * nv * (1.0 - a2) + a2).sqrt();
    let ggx_l = nv * (nl * nl * (1.0 - a2) + a2).sqrt();
    0.5 / (ggx_v + ggx_l).max(1e-8)
}

/// Schlick Fresnel `F0 + (1 - F0)(1 - v·h)^5`, with the base `1 - v·h`
/// saturated first (a negative base would give NaN in GLSL `pow`).
pub fn f_schlick(f0: Vec3, v_dot_h: f32) -> Vec3 {
    let base = saturate(1.0 - v_dot_h);
    let b2 = base * base;
    f0 + (Vec3::ONE - f0) * (b2 * b2 * base)
}

/// Karis (UE4) point-light falloff `saturate(1 - (d/r)⁴)² / (d² + 1)`.
/// Zero for `range <= 0` or invalid input.
pub fn point_light_falloff(distance: f32, range: f32) -> f32 {
    if range.is_nan() || range <= 0.0 || !distance.is_finite() || !range.is_finite() {
        return 0.0;
    }
    let d = distance.abs();
    let ratio = d / range;
    let ratio2 = ratio * ratio;
    let window = saturate(1.0 - ratio2 * ratio2);
    window * window / (d * d + 1.0)
}

/// The dot products and material inputs of one BRDF evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrdfInput {
    /// n·v (clamped to `[MIN_N_DOT_V, 1]`).
    pub n_dot_v: f32,
    /// n·l (≤ 0 gives zero).
    pub n_dot_l: f32,
    /// n·h.
    pub n_dot_h: f32,
    /// v·h.
    pub v_dot_h: f32,
    /// Perceptual roughness (clamped to `[MIN_PERCEPTUAL_ROUGHNESS, 1]`).
    pub perceptual_roughness: f32,
    /// Metalness 0..1.
    pub metallic: f32,
    /// Linear base colour 0..1.
    pub albedo: Vec3,
}

/// `(diffuse + specular) · n·l` for a unit-radiance light, per channel:
/// `a = r²`, `F0 = mix(0.04, albedo, metallic)`, `F = Schlick(F0, v·h)`,
/// `diffuse = (1 - F)(1 - metallic) albedo / π`, `specular = D·V·F`.
/// Zero when n·l ≤ 0; n·v clamped to [`MIN_N_DOT_V`]; result clamped to
/// `[0, FP16_MAX]`; NaN inputs never give NaN.
pub fn evaluate(input: &BrdfInput) -> Vec3 {
    let nl = saturate(input.n_dot_l);
    if nl <= 0.0 {
        return Vec3::ZERO;
    }
    let nv = saturate(input.n_dot_v).max(MIN_N_DOT_V);
    let r = if input.perceptual_roughness.is_nan() { 1.0 } else { input.perceptual_roughness };
    let r = r.clamp(MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    let a = r * r;
    let metallic = saturate(input.metallic);
    let albedo = if input.albedo.is_finite() { input.albedo.clamp(Vec3::ZERO, Vec3::ONE) } else { Vec3::ZERO };
    let f0 = Vec3::splat(0.04).lerp(albedo, metallic);
    let f = f_schlick(f0, input.v_dot_h);
    let specular = f * (d_ggx(input.n_dot_h, a) * v_smith_ggx_correlated(nv, nl, a));
    let diffuse = (Vec3::ONE - f) * (1.0 - metallic) * albedo / PI;
    let out = (diffuse + specular) * nl;
    Vec3::new(clamp_out(out.x), clamp_out(out.y), clamp_out(out.z))
}

fn clamp_out(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, FP16_MAX)
    }
}

/// [`evaluate`] from vectors: `n`, `v` (toward the viewer) and `l` (toward
/// the light) are normalised (zero vectors fall back to +Z), and
/// `h = normalize(v + l)` (falling back to `n` when `v = -l`).
pub fn evaluate_vectors(n: Vec3, v: Vec3, l: Vec3, roughness: f32, metallic: f32, albedo: Vec3) -> Vec3 {
    let n = unit_or(n, Vec3::Z);
    let v = unit_or(v, Vec3::Z);
    let l = unit_or(l, Vec3::Z);
    let h = unit_or(v + l, n);
    evaluate(&BrdfInput {
        n_dot_v: n.dot(v),
        n_dot_l: n.dot(l),
        n_dot_h: n.dot(h),
        v_dot_h: v.dot(h),
        perceptual_roughness: roughness,
        metallic,
        albedo,
    })
}
