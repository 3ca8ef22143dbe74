use crate::util::{assert_close, assert_mat_rows};
use glfx_core::camera::MAX_PITCH;
use glfx_core::glam::{Mat3, Vec3, Vec4};
use glfx_core::Camera;
use std::f32::consts::{FRAC_PI_2, PI};

fn cam(position: Vec3, yaw: f32, pitch: f32) -> Camera {
    Camera::new(position, yaw, pitch, FRAC_PI_2, 2.0, 1.0, 101.0)
}

#[test]
fn view_at_rest_is_a_translation() {
    let c = cam(Vec3::new(1.0, 2.0, 3.0), 0.0, 0.0);
    assert!((c.forward() - Vec3::NEG_Z).length() < 1e-6);
    assert!((c.right() - Vec3::X).length() < 1e-6);
    assert!((c.up() - Vec3::Y).length() < 1e-6);
    let rows = [[1.0, 0.0, 0.0, -1.0], [0.0, 1.0, 0.0, -2.0], [0.0, 0.0, 1.0, -3.0], [0.0, 0.0, 0.0, 1.0]];
    assert_mat_rows(&c.view(), rows, 1e-6);
}

#[test]
fn yaw_right_looks_along_plus_x() {
    // yaw = 90°: forward +X, right +Z, up +Y; view rows are (r, u, -f).
    let c = cam(Vec3::new(1.0, 2.0, 3.0), FRAC_PI_2, 0.0);
    assert!((c.forward() - Vec3::X).length() < 1e-6);
    assert!((c.right() - Vec3::Z).length() < 1e-6);
    let rows = [[0.0, 0.0, 1.0, -3.0], [0.0, 1.0, 0.0, -2.0], [-1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]];
    assert_mat_rows(&c.view(), rows, 1e-6);
}

#[test]
fn pitch_45_view_rows() {
    // yaw 0, pitch 45°: f = (0, s, -s), r = +X, u = (0, s, s), s = 1/sqrt2.
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let c = cam(Vec3::ZERO, 0.0, PI / 4.0);
    let rows = [[1.0, 0.0, 0.0, 0.0], [0.0, s, s, 0.0], [0.0, -s, s, 0.0], [0.0, 0.0, 0.0, 1.0]];
    assert_mat_rows(&c.view(), rows, 1e-6);
}

#[test]
fn projection_matches_gl_formula() {
    // fov 90° → f = 1; aspect 2; n = 1, f = 101.
    let c = cam(Vec3::ZERO, 0.0, 0.0);
    let rows =
        [[0.5, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -102.0 / 100.0, -202.0 / 100.0], [0.0, 0.0, -1.0, 0.0]];
    assert_mat_rows(&c.projection(), rows, 1e-6);
    assert_eq!(c.view_projection(), c.projection() * c.view());
}

fn assert_orthonormal_rotation(c: &Camera) {
    let v = c.view();
    assert!(v.is_finite(), "{v:?}");
    let r = Mat3::from_mat4(v);
    let err = (r * r.transpose() - Mat3::IDENTITY).to_cols_array().iter().fold(0f32, |m, x| m.max(x.abs()));
    assert!(err < 1e-5, "R·Rᵀ error {err}");
    assert_close(r.determinant(), 1.0, 1e-5, "det");
}

#[test]
fn extreme_pitch_is_finite_and_orthonormal() {
    for deg in [89.9f32, -89.9, 90.0, -90.0, 500.0] {
        let mut c = cam(Vec3::new(3.0, -1.0, 2.0), 0.7, deg.to_radians());
        assert!(c.pitch.abs() <= MAX_PITCH);
        assert_orthonormal_rotation(&c);
        c.rotate(0.3, 10.0);
        assert_close(c.pitch, MAX_PITCH, 1e-6, "clamped pitch");
        assert_orthonormal_rotation(&c);
        assert!(c.view_projection().is_finite());
    }
}

#[test]
fn near_and_far_map_to_minus_one_and_one() {
    // At the origin: a camera far from it loses the 1e-3 offset to f32 rounding. With this near
    // plane the far plane barely matters (1e3 instead of 1e5 moves NDC z by 2e-6): it is checked
    // in `the_far_plane_at_1e5_is_where_it_is_set`.
    for (yaw, pitch) in [(0.0, 0.0), (0.4, -0.3), (2.5, 1.2)] {
        let c = Camera::new(Vec3::ZERO, yaw, pitch, 1.0, 1.5, 1e-3, 1e5);
        let vp = c.view_projection();
        for (d, want) in [(1e-3f32, -1.0f32), (1e5, 1.0), (2e-3, 0.0)] {
            let p = c.position + c.forward() * d;
            let clip = vp * p.extend(1.0);
            // Halfway in 1/z: d = 2n·f/(n+f) ≈ 2e-3 maps to z ≈ 0.
            let tol = if want == 0.0 { 1e-3 } else { 1e-4 };
            assert_close(clip.z / clip.w, want, tol, "ndc z");
        }
    }
}

/// NDC z of view distance `d` for a GL projection with planes `n`, `f`, in f64.
fn ndc_z(n: f64, f: f64, d: f64) -> f64 {
    (f + n) / (f - n) - 2.0 * f * n / ((f - n) * d)
}

#[test]
fn the_far_plane_at_1e5_is_where_it_is_set() {
    // With near = 1e-3 (above) a far plane at 1e3 and one at 1e5 differ by 2e-6 in NDC: nothing
    // an f32 comparison can see. With near = 1 they differ by 2e-3 at d = 1e5.
    let (n, f) = (1.0f32, 1e5f32);
    for (yaw, pitch) in [(0.0, 0.0), (0.4, -0.3), (2.5, 1.2)] {
        let c = Camera::new(Vec3::ZERO, yaw, pitch, 1.0, 1.5, n, f);
        assert_eq!(c.sanitized_params().3, f, "far is kept");
        let p = c.projection();
        let m22 = -(f64::from(f) + f64::from(n)) / (f64::from(f) - f64::from(n));
        let m23 = -2.0 * f64::from(f) * f64::from(n) / (f64::from(f) - f64::from(n));
        assert_close(p.z_axis.z, m22 as f32, 1e-6, "m22");
        assert_close(p.w_axis.z, m23 as f32, 1e-6, "m23");
        let vp = c.view_projection();
        for d in [1e5f32, 5e4, 1e4, 1e3] {
            let clip = vp * (c.position + c.forward() * d).extend(1.0);
            let want = ndc_z(f64::from(n), f64::from(f), f64::from(d)) as f32;
            assert_close(clip.z / clip.w, want, 2e-6, &format!("ndc z at {d}"));
        }
        // Just past the far plane is clipped, just inside is not.
        let z = |d: f32| {
            let clip = vp * (c.position + c.forward() * d).extend(1.0);
            clip.z / clip.w
        };
        assert!(z(0.9e5) < 1.0 && z(1.1e5) > 1.0, "far plane between 0.9e5 and 1.1e5: {} {}", z(0.9e5), z(1.1e5));
    }
}

#[test]
fn looking_at_and_moving() {
    let mut c = Camera::looking_at(Vec3::ZERO, Vec3::new(4.0, 0.0, 0.0), 1.0, 1.0, 0.1, 100.0);
    assert_close(c.yaw, FRAC_PI_2, 1e-6, "yaw");
    assert!((c.forward() - Vec3::X).length() < 1e-6);
    let up = Camera::looking_at(Vec3::ZERO, Vec3::Y, 1.0, 1.0, 0.1, 100.0);
    assert_close(up.pitch, MAX_PITCH, 1e-6, "pitch straight up");
    assert!(up.view().is_finite());
    let same = Camera::looking_at(Vec3::ONE, Vec3::ONE, 1.0, 1.0, 0.1, 100.0);
    assert!((same.forward() - Vec3::NEG_Z).length() < 1e-6);
    let diag = Camera::looking_at(Vec3::ZERO, Vec3::new(1.0, 1.0, -1.0), 1.0, 1.0, 0.1, 100.0);
    assert!((diag.forward() - Vec3::new(1.0, 1.0, -1.0).normalize()).length() < 1e-6);

    c.move_local(2.0, 0.0, 0.0);
    assert!((c.position - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-5);
    c.move_local(0.0, 1.0, 3.0);
    assert!((c.position - Vec3::new(2.0, 3.0, 1.0)).length() < 1e-5);
    c.set_aspect(2.5);
    assert_eq!(c.aspect, 2.5);
    c.set_aspect(f32::NAN);
    assert_eq!(c.aspect, 2.5);
}

#[test]
fn frustum_corners_project_to_ndc_corners() {
    let c = Camera::new(Vec3::new(1.0, 2.0, 3.0), 0.5, 0.2, 1.1, 1.7, 0.5, 50.0);
    let corners = c.frustum_corners_world(0.5, 50.0);
    let want = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    for (i, p) in corners.iter().enumerate() {
        let clip = c.view_projection() * Vec4::from((*p, 1.0));
        let ndc = clip.truncate() / clip.w;
        let (x, y) = want[i % 4];
        assert_close(ndc.x, x, 1e-4, "x");
        assert_close(ndc.y, y, 1e-4, "y");
        assert_close(ndc.z, if i < 4 { -1.0 } else { 1.0 }, 1e-4, "z");
    }
}

#[test]
fn bad_parameters_stay_finite() {
    let c = Camera::new(Vec3::ZERO, f32::NAN, f32::NAN, 0.0, 0.0, -1.0, -5.0);
    assert!(c.view_projection().is_finite());
    assert!(c.forward().is_finite() && c.up().is_finite());
}

#[test]
fn jitter_moves_every_depth_by_the_same_sub_pixel_offset() {
    let c = cam(Vec3::new(0.0, 1.0, 5.0), 0.3, -0.2);
    let j = c.jittered(glam::Vec2::new(0.25, -0.5), (200, 100));
    for p in [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 2.0, -20.0), Vec3::new(-3.0, 0.5, -200.0)] {
        let a = c.view_projection().project_point3(p);
        let b = j.view_projection().project_point3(p);
        // 0.25 px of 200 and -0.5 px of 100 in NDC (2 units across the viewport); depth unchanged.
        assert!((b.x - a.x - 0.0025).abs() < 1e-5, "{p}: dx {}", b.x - a.x);
        assert!((b.y - a.y + 0.01).abs() < 1e-5, "{p}: dy {}", b.y - a.y);
        assert!((b.z - a.z).abs() < 1e-6);
    }
    assert_eq!(c.jittered(glam::Vec2::ONE, (0, 0)).jitter, glam::Vec2::ZERO, "an empty viewport gives no jitter");
    assert_eq!(c.jitter, glam::Vec2::ZERO);
}
