//! The camera's projection read back from its world → clip matrix, for passes that are handed
//! only that matrix: the field of view (the vignette), the depth parameters that make a depth
//! value linear (depth of field, motion blur), and the reprojection of a pixel into the previous
//! frame (TAA, motion blur).

use glam::{Mat4, Vec2, Vec4};

/// The tangents of half the horizontal and vertical field of view of a symmetric perspective
/// camera, from its world → clip matrix: the lengths of the matrix's first two rows (without
/// their translation) are `1/tan(fov_x/2)` and `1/tan(fov_y/2)`, whatever the view's rotation.
/// `Vec2::ZERO` (no falloff) for an orthographic or degenerate matrix.
pub fn tan_half_fov(view_projection: Mat4) -> Vec2 {
    let row = |i: usize| view_projection.row(i).truncate().length();
    let (x, y, w) = (row(0), row(1), row(3));
    // A perspective matrix's last row is the view's -forward: unit length. An orthographic
    // one's is (0, 0, 0, 1).
    if !(w > 0.5 && x.is_finite() && y.is_finite() && x > 1e-6 && y > 1e-6) {
        return Vec2::ZERO;
    }
    Vec2::new(w / x, w / y)
}

/// The projection's `(P[2][2], P[3][2])` from a perspective world → clip matrix `P V` with a
/// rigid `V`: its last row is `-V`'s third, and its third `P[2][2]` times that plus
/// `P[3][2]` in `w`. `None` for a matrix that is not perspective.
pub fn depth_params(view_projection: Mat4) -> Option<(f32, f32)> {
    let (r2, r3) = (view_projection.row(2), view_projection.row(3));
    let n = r3.truncate().length_squared();
    if !(n > 0.25 && n.is_finite()) {
        return None;
    }
    let p22 = -r2.truncate().dot(r3.truncate()) / n;
    let p32 = r2.w + p22 * r3.w;
    (p22.is_finite() && p32.is_finite()).then_some((p22, p32))
}

/// The previous frame's clip position of this frame's (jittered) NDC: `previous ·
/// (J · view_projection)⁻¹`, where `J` moves NDC by `jitter` (pixels of a `size` frame).
/// Identity without history or for a matrix that cannot be inverted.
pub fn reprojection(view_projection: Mat4, jitter: Vec2, size: (u32, u32), previous: Option<Mat4>) -> Mat4 {
    let Some(previous) = previous else { return Mat4::IDENTITY };
    let j = 2.0 * jitter / Vec2::new(size.0.max(1) as f32, size.1.max(1) as f32);
    let jitter = Mat4::from_cols(Vec4::X, Vec4::Y, Vec4::Z, Vec4::new(j.x, j.y, 0.0, 1.0));
    let inverse = (jitter * view_projection).inverse();
    if inverse.is_finite() {
        previous * inverse
    } else {
        Mat4::IDENTITY
    }
}

#[cfg(test)]
mod tests {
    use super::{depth_params, reprojection, tan_half_fov};
    use glam::{Mat4, Vec2, Vec3, Vec4};
    use glfx_core::camera::Camera;

    #[test]
    fn the_field_of_view_comes_back_from_any_view_of_a_perspective_camera() {
        for (fov, aspect) in [(60f32, 16.0 / 9.0), (20.0, 1.0), (120.0, 0.5)] {
            for (pos, yaw, pitch) in [(Vec3::ZERO, 0.0, 0.0), (Vec3::new(3.0, -2.0, 9.0), 2.4, -1.0)] {
                let cam = Camera::new(pos, yaw, pitch, fov.to_radians(), aspect, 0.1, 500.0);
                let t = tan_half_fov(cam.view_projection());
                let ty = (fov.to_radians() / 2.0).tan();
                assert!((t.y - ty).abs() < 1e-4 * ty, "fov {fov}: {t}");
                assert!((t.x - ty * aspect).abs() < 1e-4 * ty * aspect, "fov {fov}: {t}");
            }
        }
        // An orthographic projection of an 8 × 6 box, 0.1 to 100 deep.
        let ortho = Mat4::from_scale(Vec3::new(0.25, 1.0 / 3.0, -2.0 / 99.9)) * Mat4::from_translation(Vec3::new(0.0, 0.0, 50.05));
        assert_eq!(tan_half_fov(ortho), Vec2::ZERO);
        assert_eq!(tan_half_fov(Mat4::ZERO), Vec2::ZERO);
        assert_eq!(tan_half_fov(Mat4::from_cols_array(&[f32::NAN; 16])), Vec2::ZERO);
    }

    #[test]
    fn the_depth_parameters_come_back_from_any_view() {
        let cam = Camera::new(Vec3::new(2.0, 1.0, -3.0), 1.1, 0.4, 0.9, 1.5, 0.05, 200.0);
        let p = cam.projection();
        let (p22, p32) = depth_params(cam.view_projection()).unwrap();
        assert!((p22 - p.z_axis.z).abs() < 1e-5 * p.z_axis.z.abs(), "{p22} {}", p.z_axis.z);
        assert!((p32 - p.w_axis.z).abs() < 1e-4 * p.w_axis.z.abs(), "{p32} {}", p.w_axis.z);
        assert_eq!(depth_params(Mat4::IDENTITY), None);
    }

    #[test]
    fn a_point_reprojects_to_where_the_previous_camera_saw_it() {
        let (a, b) = (
            Camera::new(Vec3::new(0.0, 1.0, 5.0), 0.2, -0.1, 1.0, 1.5, 0.1, 100.0),
            Camera::new(Vec3::new(0.3, 1.1, 4.8), 0.25, -0.12, 1.0, 1.5, 0.1, 100.0),
        );
        let world = Vec4::new(0.4, 0.7, -2.0, 1.0);
        let (now, before) = (b.view_projection() * world, a.view_projection() * world);
        let ndc = now / now.w;
        let back = reprojection(b.view_projection(), Vec2::ZERO, (64, 64), Some(a.view_projection())) * ndc;
        assert!(((back / back.w) - before / before.w).length() < 1e-4);
        assert_eq!(reprojection(b.view_projection(), Vec2::ZERO, (64, 64), None), Mat4::IDENTITY);
        assert_eq!(reprojection(Mat4::ZERO, Vec2::ZERO, (64, 64), Some(Mat4::IDENTITY)), Mat4::IDENTITY);
    }
}
