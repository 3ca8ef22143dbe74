//! The GTAO integrals as plain functions, the same formulas `gtao.glsl` evaluates, with CPU
//! tests: the falloff weight, depth linearization and the slice integral of the
//! cosine-weighted visibility between two horizon angles (Jimenez et al. 2016, eq. 10).

use std::f32::consts::FRAC_PI_2;

/// An occluder's weight at distance `d`: 1 up to `radius · (1 − falloff)`, falling linearly
/// to 0 at `radius`.
pub fn falloff_weight(d: f32, radius: f32, falloff: f32) -> f32 {
    ((radius - d) / (radius * falloff).max(1e-6)).clamp(0.0, 1.0)
}

/// The visibility one slice contributes before its projected-normal weight: the
/// cosine-weighted arc between horizon angles `h0 ≤ n ≤ h1` (from the view vector, positive
/// toward the slice direction), each clamped to the hemisphere around the projected normal
/// angle `n`. `(cos n + n sin n)` with the horizons at the tangent plane.
pub fn slice_arc(n: f32, h0: f32, h1: f32) -> f32 {
    let h0 = n + (h0 - n).max(-FRAC_PI_2);
    let h1 = n + (h1 - n).min(FRAC_PI_2);
    let arc = |h: f32| 0.25 * (n.cos() + 2.0 * h * n.sin() - (2.0 * h - n).cos());
    arc(h0) + arc(h1)
}

/// One slice through view vector `v` (unit) and the view-space screen direction
/// `(cos φ, sin φ, 0)`: the projected normal's length and signed angle from `v` (positive
/// toward the direction).
pub fn projected_normal(n: [f32; 3], v: [f32; 3], phi: f32) -> (f32, f32) {
    let dir = [phi.cos(), phi.sin(), 0.0];
    let dot = |a: [f32; 3], b: [f32; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross = |a: [f32; 3], b: [f32; 3]| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    let axis = cross(dir, v);
    let al = dot(axis, axis).sqrt().max(1e-12);
    let axis = axis.map(|x| x / al);
    let k = dot(n, axis);
    let np = [n[0] - axis[0] * k, n[1] - axis[1] * k, n[2] - axis[2] * k];
    let len = dot(np, np).sqrt();
    let dv = dot(dir, v);
    let ortho = [dir[0] - dv * v[0], dir[1] - dv * v[1], dir[2] - dv * v[2]];
    let cos_n = (dot(np, v) / len.max(1e-6)).clamp(-1.0, 1.0);
    (len, cos_n.acos().copysign(dot(np, ortho)))
}

/// A perspective projection's linear view depth (distance along −z) of NDC depth `z_ndc`:
/// `p32 / (z_ndc + p22)` with the matrix's `[2][2]` and `[3][2]` entries (column-major).
pub fn linear_depth(z_ndc: f32, p22: f32, p32: f32) -> f32 {
    p32 / (z_ndc + p22)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    /// The slices' mean, as the shader takes it: `(1/k) Σ |n_proj| · arc` over k directions.
    fn unoccluded(n: [f32; 3], v: [f32; 3], k: u32) -> f32 {
        let total: f32 = (0..k)
            .map(|i| {
                let phi = (i as f32 + 0.5) * PI / k as f32;
                let (len, a) = projected_normal(n, v, phi);
                len * slice_arc(a, a - FRAC_PI_2, a + FRAC_PI_2)
            })
            .sum();
        total / k as f32
    }

    #[test]
    fn an_unoccluded_hemisphere_integrates_to_one_for_any_normal() {
        let v = [0.0, 0.0, 1.0];
        for (x, y) in [(0.0, 0.0), (0.5, 0.0), (0.0, -0.7), (0.6, 0.6), (0.99, 0.0)] {
            let z = (1.0f32 - x * x - y * y).max(0.0).sqrt();
            let got = unoccluded([x, y, z], v, 4096);
            assert!((got - 1.0).abs() < 1e-3, "normal ({x}, {y}, {z}): {got}");
        }
    }

    #[test]
    fn horizons_at_the_view_vector_leave_nothing_visible() {
        assert!(slice_arc(0.0, 0.0, 0.0).abs() < 1e-6);
        // Facing the viewer, horizons at ±45°: the visible cosine-weighted share of the slice
        // is sin²(45°) = 1/2.
        assert!((slice_arc(0.0, -PI / 4.0, PI / 4.0) - 0.5).abs() < 1e-6);
        // A horizon below the tangent plane is clamped to it.
        assert_eq!(slice_arc(0.3, -3.0, 3.0), slice_arc(0.3, 0.3 - FRAC_PI_2, 0.3 + FRAC_PI_2));
    }

    #[test]
    fn the_falloff_fades_over_its_share_of_the_radius() {
        assert_eq!(falloff_weight(0.0, 1.0, 0.5), 1.0);
        assert_eq!(falloff_weight(0.5, 1.0, 0.5), 1.0);
        assert!((falloff_weight(0.75, 1.0, 0.5) - 0.5).abs() < 1e-6);
        assert_eq!(falloff_weight(1.0, 1.0, 0.5), 0.0);
        assert_eq!(falloff_weight(0.999, 1.0, 0.0), 1.0);
        assert_eq!(falloff_weight(1.001, 1.0, 0.0), 0.0);
    }

    #[test]
    fn linear_depth_inverts_the_projection() {
        let p = glam::camera::rh::proj::opengl::perspective(1.0, 1.5, 0.1, 100.0);
        for z in [0.1f32, 1.0, 7.5, 100.0] {
            let clip = p * glam::Vec4::new(0.3, -0.2, -z, 1.0);
            let got = linear_depth(clip.z / clip.w, p.z_axis.z, p.w_axis.z);
            assert!((got - z).abs() < 1e-3 * z, "{z}: {got}");
        }
    }
}
