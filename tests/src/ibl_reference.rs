//! Monte Carlo ground truth for image-based lighting, on the CPU, with the project's BRDF
//! (`glfx_core::brdf`): diffuse irradiance, the split sum's prefiltered radiance, and the full
//! lighting integral `∫ L(l) f(l, v) n·l dl`, for an environment given as a function of
//! direction.
//!
//! An [`Environment`] is a smooth part (sampled by the BRDF: cosine directions for the diffuse
//! lobe, GGX directions for the specular one) plus bright disc lights (sampled uniformly over
//! each disc's cone, so a small source is never missed). Each part is integrated with its own
//! estimator and the results add: no part is left to chance. Sample sets are Hammersley points
//! rotated per query, ≥ 4096 each.

use glam::Vec3;
use glfx_core::brdf::{d_ggx, f_schlick, v_smith_ggx_correlated};
use glfx_effects::ibl::math::{alpha, hammersley, sample_cosine, sample_ggx};
use std::f32::consts::PI;

/// A disc light: every direction within `radius` (radians) of `direction` has `radiance`.
#[derive(Clone, Copy, Debug)]
pub struct Disc {
    /// Unit direction of the centre.
    pub direction: Vec3,
    /// Angular radius, radians.
    pub radius: f32,
    /// Radiance.
    pub radiance: Vec3,
}

/// An environment: `smooth(d)` plus disc lights.
pub struct Environment {
    /// Name in reports.
    pub name: &'static str,
    /// The smooth part.
    pub smooth: Box<dyn Fn(Vec3) -> Vec3 + Sync>,
    /// The bright sources.
    pub discs: Vec<Disc>,
}

impl Environment {
    /// Radiance toward `d` (unit).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        let mut l = (self.smooth)(d);
        for disc in &self.discs {
            if d.dot(disc.direction) >= disc.radius.cos() {
                l += disc.radiance;
            }
        }
        l
    }

    /// A few bright area lights on a dim gradient: 0.02 at the nadir to 0.18 at the zenith,
    /// and three discs of 12°, 8° and 5° with radiance 20, 40 and 80.
    pub fn area_lights() -> Environment {
        let dir = |x: f32, y: f32, z: f32| Vec3::new(x, y, z).normalize();
        Environment {
            name: "area lights",
            smooth: Box::new(|d: Vec3| Vec3::new(0.1, 0.1, 0.12) + Vec3::new(0.08, 0.08, 0.06) * d.y),
            discs: vec![
                Disc {
                    direction: dir(0.5, 0.7, -0.5),
                    radius: 12f32.to_radians(),
                    radiance: Vec3::new(20.0, 18.0, 15.0),
                },
                Disc {
                    direction: dir(-0.7, 0.3, 0.2),
                    radius: 8f32.to_radians(),
                    radiance: Vec3::new(20.0, 30.0, 40.0),
                },
                Disc { direction: dir(0.1, -0.2, 0.9), radius: 5f32.to_radians(), radiance: Vec3::splat(80.0) },
            ],
        }
    }
}

/// A frame whose Z is `n`.
fn frame(n: Vec3) -> (Vec3, Vec3) {
    let up = if n.z.abs() < 0.999 { Vec3::Z } else { Vec3::X };
    let t = up.cross(n).normalize();
    (t, n.cross(t))
}

fn to_world(n: Vec3, local: Vec3) -> Vec3 {
    let (t, b) = frame(n);
    t * local.x + b * local.y + n * local.z
}

/// `samples` directions uniform over `disc`'s cone, and the weight (solid angle / samples).
fn disc_samples(disc: &Disc, samples: u32) -> (Vec<Vec3>, f32) {
    let cos_max = disc.radius.cos();
    let omega = 2.0 * PI * (1.0 - cos_max);
    let dirs = (0..samples)
        .map(|i| {
            let (u, v) = hammersley(i, samples);
            let c = 1.0 - v * (1.0 - cos_max);
            let s = (1.0 - c * c).max(0.0).sqrt();
            let phi = 2.0 * PI * u;
            to_world(disc.direction, Vec3::new(s * phi.cos(), s * phi.sin(), c))
        })
        .collect();
    (dirs, omega / samples as f32)
}

/// `E(n)/π`: the Lambertian outgoing radiance for albedo 1.
pub fn irradiance(env: &Environment, n: Vec3, samples: u32) -> Vec3 {
    let smooth = (0..samples).map(|i| (env.smooth)(to_world(n, sample_cosine(hammersley(i, samples))))).sum::<Vec3>()
        / samples as f32;
    let discs: Vec3 = env
        .discs
        .iter()
        .map(|d| {
            let (dirs, w) = disc_samples(d, samples);
            dirs.iter().map(|l| d.radiance * n.dot(*l).max(0.0) * w).sum::<Vec3>() / PI
        })
        .sum();
    smooth + discs
}

/// The split sum's prefiltered radiance at `r` for perceptual roughness `roughness` (with
/// `n = v = r`): `∫ L(l) D(h) n·l dl / ∫ D(h) n·l dl`.
pub fn prefiltered(env: &Environment, r: Vec3, roughness: f32, samples: u32) -> Vec3 {
    let a = alpha(roughness);
    // With n = v the GGX-sampled pdf of l is D/4, so (pdf · n·l) is the weight.
    let (mut num, mut den) = (Vec3::ZERO, 0.0f32);
    for i in 0..samples {
        let h = to_world(r, sample_ggx(hammersley(i, samples), a));
        let l = 2.0 * r.dot(h) * h - r;
        let nl = r.dot(l);
        if nl > 0.0 {
            num += (env.smooth)(l) * nl;
            den += nl;
        }
    }
    let (num, den) = (num / samples as f32, den / samples as f32);
    let mut discs = Vec3::ZERO;
    for d in &env.discs {
        let (dirs, w) = disc_samples(d, samples);
        for l in dirs {
            let nl = r.dot(l);
            if nl > 0.0 {
                let h = (r + l).normalize();
                discs += d.radiance * (d_ggx(r.dot(h), a) * 0.25 * nl * w);
            }
        }
    }
    (num + discs) / den.max(1e-8)
}

/// The surface a lighting query is for.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    /// Unit normal.
    pub n: Vec3,
    /// Unit direction toward the viewer.
    pub v: Vec3,
    /// Perceptual roughness.
    pub roughness: f32,
    /// Metalness.
    pub metallic: f32,
    /// Base colour.
    pub albedo: Vec3,
}

/// The BRDF's (diffuse, specular) parts times `n·l` toward `l`.
fn brdf_parts(s: &Surface, l: Vec3) -> (Vec3, Vec3) {
    let nl = s.n.dot(l);
    if nl <= 0.0 {
        return (Vec3::ZERO, Vec3::ZERO);
    }
    let a = alpha(s.roughness);
    let nv = s.n.dot(s.v).max(glfx_core::brdf::MIN_N_DOT_V);
    let h = (s.v + l).normalize_or(s.n);
    let f0 = Vec3::splat(0.04).lerp(s.albedo, s.metallic);
    let f = f_schlick(f0, s.v.dot(h).clamp(0.0, 1.0));
    let spec = f * (d_ggx(s.n.dot(h), a) * v_smith_ggx_correlated(nv, nl, a) * nl);
    let diff = (Vec3::ONE - f) * (1.0 - s.metallic) * s.albedo / PI * nl;
    (diff, spec)
}

/// `∫ L(l) f(l, v) n·l dl` with the project's BRDF (single scattering): the truth the split sum
/// approximates.
pub fn lighting(env: &Environment, s: &Surface, samples: u32) -> Vec3 {
    let a = alpha(s.roughness);
    let mut total = Vec3::ZERO;
    for i in 0..samples {
        let u = hammersley(i, samples);
        // Diffuse part of the smooth environment by cosine sampling (pdf n·l / π).
        let l = to_world(s.n, sample_cosine(u));
        let (diff, _) = brdf_parts(s, l);
        total += (env.smooth)(l) * diff * PI / l.dot(s.n).max(1e-6) / samples as f32;
        // Specular part by GGX sampling (pdf D n·h / (4 v·h)).
        let h = to_world(s.n, sample_ggx(u, a));
        let vh = s.v.dot(h);
        let l = 2.0 * vh * h - s.v;
        if vh > 0.0 && s.n.dot(l) > 0.0 {
            let (_, spec) = brdf_parts(s, l);
            let pdf = d_ggx(s.n.dot(h), a) * s.n.dot(h) / (4.0 * vh);
            total += (env.smooth)(l) * spec / pdf.max(1e-8) / samples as f32;
        }
    }
    for d in &env.discs {
        let (dirs, w) = disc_samples(d, samples);
        for l in dirs {
            let (diff, spec) = brdf_parts(s, l);
            total += d.radiance * (diff + spec) * w;
        }
    }
    total
}

/// A surface's split-sum pieces on the CPU from the truths above: `(1 − E)·albedo·(1 −
/// metallic)·E(n)/π + E·prefiltered(r)`, `E = F0·A + B` — what the shader computes with exact
/// inputs, so its difference from [`lighting`] is the split sum's own error.
pub fn split_sum(env: &Environment, s: &Surface, samples: u32) -> Vec3 {
    let nv = s.n.dot(s.v).clamp(1e-4, 1.0);
    let (a, b) = glfx_effects::ibl::math::dfg(nv, s.roughness, samples);
    let f0 = Vec3::splat(0.04).lerp(s.albedo, s.metallic);
    let e = f0 * a + Vec3::splat(b);
    let r = 2.0 * s.n.dot(s.v) * s.n - s.v;
    let diffuse = (Vec3::ONE - e) * (1.0 - s.metallic) * s.albedo * irradiance(env, s.n, samples);
    diffuse + e * prefiltered(env, r, s.roughness, samples)
}
