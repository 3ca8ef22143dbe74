//! Diffuse irradiance as 9 spherical-harmonic coefficients (Ramamoorthi and Hanrahan, "An
//! Efficient Representation for Irradiance Environment Maps", SIGGRAPH 2001): the radiance is
//! projected onto bands 0–2 from the cube map's texels (each weighted by its solid angle), and
//! the cosine lobe's convolution scales band `l` by `Â_l = π, 2π/3, π/4`. The coefficients
//! [`irradiance_sh`] returns are divided by π and folded with the basis constants, so that
//! `ibl.glsl` evaluates `E(n)/π`, the Lambertian outgoing radiance for albedo 1, in 9 madds.

use glam::Vec3;
use glfx_gl::texture_cube::face_direction;
use std::f32::consts::PI;

/// The 9 real SH basis functions of bands 0–2 at unit direction `d`.
pub fn basis(d: Vec3) -> [f32; 9] {
    let (x, y, z) = (d.x, d.y, d.z);
    [
        0.282_095,
        0.488_603 * y,
        0.488_603 * z,
        0.488_603 * x,
        1.092_548 * x * y,
        1.092_548 * y * z,
        0.315_392 * (3.0 * z * z - 1.0),
        1.092_548 * x * z,
        0.546_274 * (x * x - y * y),
    ]
}

/// The solid angle of texel `(i, j)` of an `n`² cube face (exact, from the area of the
/// projected square: Driscoll's formula).
pub fn texel_solid_angle(i: u32, j: u32, n: u32) -> f32 {
    let corner = |x: f32, y: f32| (x * y).atan2((x * x + y * y + 1.0).sqrt());
    let inv = 1.0 / n as f32;
    let (x0, y0) = (2.0 * i as f32 * inv - 1.0, 2.0 * j as f32 * inv - 1.0);
    let (x1, y1) = (x0 + 2.0 * inv, y0 + 2.0 * inv);
    corner(x0, y0) - corner(x0, y1) - corner(x1, y0) + corner(x1, y1)
}

/// The unit direction through the centre of texel `(i, j)` of face `face` of an `n`² cube.
pub fn texel_direction(face: u32, i: u32, j: u32, n: u32) -> Vec3 {
    let s = 2.0 * (i as f32 + 0.5) / n as f32 - 1.0;
    let t = 2.0 * (j as f32 + 0.5) / n as f32 - 1.0;
    Vec3::from(face_direction(face, s, t)).normalize()
}

/// Projects radiance given as 6 faces of `n`² RGBA floats (GL order, bottom row first) onto
/// the 9 basis functions.
pub fn project_faces(faces: &[Vec<f32>], n: u32) -> [Vec3; 9] {
    let mut c = [Vec3::ZERO; 9];
    for (f, data) in faces.iter().enumerate().take(6) {
        for j in 0..n {
            for i in 0..n {
                let k = ((j * n + i) * 4) as usize;
                let l = Vec3::new(data[k], data[k + 1], data[k + 2]);
                if !l.is_finite() {
                    continue;
                }
                let w = texel_solid_angle(i, j, n);
                for (ci, y) in c.iter_mut().zip(basis(texel_direction(f as u32, i, j, n))) {
                    *ci += l * (w * y);
                }
            }
        }
    }
    c
}

/// Radiance coefficients to the coefficients `ibl.glsl` sums: `E(n)/π = Σ c_i Y_i(n)` with
/// `c_i = Â_l L_i / π`.
pub fn irradiance_sh(radiance: &[Vec3; 9]) -> [Vec3; 9] {
    let band = [PI, 2.0 * PI / 3.0, 2.0 * PI / 3.0, 2.0 * PI / 3.0, PI / 4.0, PI / 4.0, PI / 4.0, PI / 4.0, PI / 4.0];
    let mut out = *radiance;
    for (o, a) in out.iter_mut().zip(band) {
        *o *= a / PI;
    }
    out
}

/// `E(n)/π` from [`irradiance_sh`]'s coefficients, clamped at 0 (ringing can dip below).
pub fn eval(c: &[Vec3; 9], n: Vec3) -> Vec3 {
    basis(n).iter().zip(c).fold(Vec3::ZERO, |acc, (y, c)| acc + *c * *y).max(Vec3::ZERO)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn faces_of(n: u32, f: impl Fn(Vec3) -> Vec3) -> Vec<Vec<f32>> {
        (0..6)
            .map(|face| {
                let mut v = Vec::new();
                for j in 0..n {
                    for i in 0..n {
                        let l = f(texel_direction(face, i, j, n));
                        v.extend([l.x, l.y, l.z, 1.0]);
                    }
                }
                v
            })
            .collect()
    }

    #[test]
    fn texel_solid_angles_sum_to_the_sphere() {
        let n = 16;
        let total: f32 = (0..n).flat_map(|j| (0..n).map(move |i| texel_solid_angle(i, j, n))).sum::<f32>() * 6.0;
        assert!((total - 4.0 * PI).abs() < 1e-3, "{total}");
    }

    #[test]
    fn a_uniform_environment_gives_its_radiance() {
        let c = irradiance_sh(&project_faces(&faces_of(8, |_| Vec3::splat(0.5)), 8));
        for n in [Vec3::X, Vec3::Y, -Vec3::Z, Vec3::new(0.6, 0.0, 0.8)] {
            assert!((eval(&c, n) - Vec3::splat(0.5)).abs().max_element() < 1e-3, "{n}");
        }
    }

    #[test]
    fn a_linear_environment_is_exact() {
        // L = 1 + d·y: E/π = 1 + (2/3) n·y exactly (band 1 is exact under the cosine lobe).
        let c = irradiance_sh(&project_faces(&faces_of(32, |d| Vec3::splat(1.0 + d.y)), 32));
        for n in [Vec3::Y, -Vec3::Y, Vec3::X, Vec3::new(0.0, 0.6, 0.8)] {
            let want = 1.0 + 2.0 / 3.0 * n.y;
            assert!((eval(&c, n).x - want).abs() < 2e-3, "{n}: {} vs {want}", eval(&c, n).x);
        }
    }
}
