//! The sun's position on screen, shared by light scattering and lens flare.
//!
//! The sun is a direction, so its image is the projection of the point at infinity along
//! `-sun_direction`: the limit of projecting `camera_position - sun_direction * t` as `t` grows,
//! which is `view_projection * vec4(-sun_direction, 0)` (the camera position drops out of the
//! limit; it is taken for the API's sake and used only to validate the input). `in_front` is
//! `clip.w > 0`; `fade` goes smoothly from 1 when the sun is at least [`FADE_INSIDE`] (in uv)
//! inside every screen edge to 0 when it is [`FADE_OUTSIDE`] beyond an edge, and is 0 behind the
//! camera. As the sun crosses the camera plane its uv runs off to infinity, so `fade` is already 0
//! there: it is continuous in the direction everywhere. No input gives NaN: a zero or non-finite
//! direction or matrix gives `fade` 0.

use glfx_core::glam::{Mat2, Mat4, Vec2, Vec3, Vec4};

/// How far (in uv, 0..1 across the screen) inside every edge the sun must be for `fade` = 1.
pub const FADE_INSIDE: f32 = 0.1;
/// How far (in uv) beyond an edge the sun is when `fade` reaches 0.
pub const FADE_OUTSIDE: f32 = 0.1;
/// uv coordinates are clamped to ±this, so that a sun near the camera plane stays finite.
pub const UV_LIMIT: f32 = 1.0e4;

/// Where the sun appears on screen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunScreen {
    /// Sun position in `[0,1]²` screen uv (x right, y up; may be outside the screen). Meaningless
    /// when `!in_front`.
    pub uv: Vec2,
    /// Normalised device coordinates of the point at infinity (`z` is the projection's limit,
    /// above 1 for a standard perspective: the sun lies beyond the far plane).
    pub ndc: Vec3,
    /// True when the sun is in front of the camera (`clip.w > 0`).
    pub in_front: bool,
    /// 0..1: 1 when well inside the screen and in front, smoothly 0 off-screen by a margin or
    /// behind the camera.
    pub fade: f32,
    /// The Jacobian of `uv` with respect to angle (uv per radian) around the sun, columns along
    /// two perpendicular directions on the sky: a sun disk of angular radius `r` appears as the
    /// ellipse `uv + uv_per_radian * (r cos a, r sin a)`. Zero when `fade` is 0.
    pub uv_per_radian: Mat2,
}

impl SunScreen {
    /// A sun with nothing to show (behind the camera, `fade` 0).
    pub const HIDDEN: SunScreen =
        SunScreen { uv: Vec2::splat(0.5), ndc: Vec3::ZERO, in_front: false, fade: 0.0, uv_per_radian: Mat2::ZERO };
}

/// Cubic smoothstep, 0 below `e0`, 1 above `e1`.
pub fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Signed distance (in uv) from `uv` to the nearest screen edge: positive inside `[0,1]²`.
pub fn edge_distance(uv: Vec2) -> f32 {
    uv.x.min(1.0 - uv.x).min(uv.y).min(1.0 - uv.y)
}

/// The on-screen fade for a sun at `uv` in front of the camera (see the module doc).
pub fn screen_fade(uv: Vec2) -> f32 {
    smoothstep(-FADE_OUTSIDE, FADE_INSIDE, edge_distance(uv))
}

/// Projects a direction (w = 0). Returns `(uv, ndc, w)`, all finite, or `None` when not in front.
fn project_direction(view_projection: Mat4, dir: Vec3) -> Option<(Vec2, Vec3, f32)> {
    let clip: Vec4 = view_projection * dir.extend(0.0);
    if !clip.is_finite() || clip.w <= 1e-7 * clip.length().max(1e-30) {
        return None;
    }
    let lim = 2.0 * UV_LIMIT;
    let ndc = (clip.truncate() / clip.w).clamp(Vec3::splat(-lim), Vec3::splat(lim));
    let uv = (ndc.truncate() * 0.5 + 0.5).clamp(Vec2::splat(-UV_LIMIT), Vec2::splat(UV_LIMIT));
    Some((uv, ndc, clip.w))
}

/// uv per radian around `dir` (unit), by central differences along two perpendicular axes.
fn angular_jacobian(view_projection: Mat4, dir: Vec3) -> Mat2 {
    let a = dir.any_orthonormal_vector();
    let b = dir.cross(a);
    let eps = 1e-3f32;
    let column = |axis: Vec3| -> Option<Vec2> {
        let plus = project_direction(view_projection, dir * eps.cos() + axis * eps.sin())?.0;
        let minus = project_direction(view_projection, dir * eps.cos() - axis * eps.sin())?.0;
        Some((plus - minus) / (2.0 * eps))
    };
    match (column(a), column(b)) {
        (Some(ca), Some(cb)) if ca.is_finite() && cb.is_finite() => Mat2::from_cols(ca, cb),
        _ => Mat2::ZERO,
    }
}

/// Where the sun (light travelling along `sun_direction`) appears through `view_projection`
/// from `camera_position`. See the module doc; never NaN.
pub fn sun_screen(view_projection: Mat4, camera_position: Vec3, sun_direction: Vec3) -> SunScreen {
    let len = sun_direction.length();
    if !len.is_finite() || len < 1e-12 || !camera_position.is_finite() || !view_projection.is_finite() {
        return SunScreen::HIDDEN;
    }
    let to_sun = -sun_direction / len;
    match project_direction(view_projection, to_sun) {
        None => SunScreen::HIDDEN,
        Some((uv, ndc, _)) => {
            let fade = screen_fade(uv);
            let uv_per_radian = if fade > 0.0 { angular_jacobian(view_projection, to_sun) } else { Mat2::ZERO };
            SunScreen { uv, ndc, in_front: true, fade, uv_per_radian }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glfx_core::camera::Camera;

    fn camera() -> Camera {
        Camera::looking_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 2.0, -10.0), 60f32.to_radians(), 1.5, 0.1, 100.0)
    }

    #[test]
    fn straight_ahead_is_the_centre() {
        let c = camera();
        // The camera looks down -Z, so light travelling +Z comes from straight ahead.
        let s = sun_screen(c.view_projection(), c.position, Vec3::Z);
        assert!((s.uv - Vec2::splat(0.5)).length() < 1e-5, "{:?}", s.uv);
        assert!(s.in_front);
        assert_eq!(s.fade, 1.0);
        // Centre of the screen: uv per radian = 0.5 * (f / aspect, f) up to the axis choice.
        let f = 1.0 / (30f32.to_radians()).tan();
        let jx = s.uv_per_radian.row(0).length();
        let jy = s.uv_per_radian.row(1).length();
        assert!((jx - 0.5 * f / 1.5).abs() < 1e-3 && (jy - 0.5 * f).abs() < 1e-3, "{jx} {jy}");
    }

    #[test]
    fn behind_and_off_screen_give_zero_fade() {
        let c = camera();
        let behind = sun_screen(c.view_projection(), c.position, -Vec3::Z);
        assert!(!behind.in_front);
        assert_eq!(behind.fade, 0.0);
        // 80° to the right: far outside a 60°x(1.5 aspect) frustum.
        let d = Vec3::new(80f32.to_radians().sin(), 0.0, -80f32.to_radians().cos());
        let off = sun_screen(c.view_projection(), c.position, -d);
        assert!(off.in_front);
        assert!(off.uv.x > 1.0 + FADE_OUTSIDE);
        assert_eq!(off.fade, 0.0);
        // Exactly sideways (in the camera plane).
        let side = sun_screen(c.view_projection(), c.position, -Vec3::X);
        assert_eq!(side.fade, 0.0);
    }

    #[test]
    fn degenerate_inputs_never_give_nan() {
        let c = camera();
        for dir in [Vec3::ZERO, Vec3::splat(f32::NAN), Vec3::splat(f32::INFINITY), Vec3::new(1e-30, 0.0, 0.0)] {
            let s = sun_screen(c.view_projection(), c.position, dir);
            assert_eq!(s.fade, 0.0, "{dir:?}");
            assert!(s.uv.is_finite() && s.ndc.is_finite() && s.uv_per_radian.is_finite());
        }
        let s = sun_screen(Mat4::ZERO, Vec3::ZERO, Vec3::Z);
        assert_eq!(s.fade, 0.0);
        let s = sun_screen(Mat4::from_cols_array(&[f32::NAN; 16]), Vec3::ZERO, Vec3::Z);
        assert_eq!(s.fade, 0.0);
    }

    #[test]
    fn fade_is_continuous_over_a_full_turn() {
        let c = camera();
        let vp = c.view_projection();
        // Sweep the sun around the camera (horizontal and a tilted great circle) in small steps:
        // consecutive fades never jump, and every value is in [0, 1].
        for tilt in [0.0f32, 0.2, -0.3] {
            let n = 20_000;
            let mut prev: Option<f32> = None;
            for i in 0..=n {
                let a = i as f32 / n as f32 * std::f32::consts::TAU;
                let to_sun = Vec3::new(a.sin() * tilt.cos(), tilt.sin(), -a.cos() * tilt.cos());
                let s = sun_screen(vp, c.position, -to_sun);
                assert!((0.0..=1.0).contains(&s.fade));
                if let Some(p) = prev {
                    assert!((s.fade - p).abs() < 0.02, "jump {p} -> {} at angle {a} tilt {tilt}", s.fade);
                }
                prev = Some(s.fade);
            }
        }
    }

    #[test]
    fn screen_fade_edges() {
        assert_eq!(screen_fade(Vec2::splat(0.5)), 1.0);
        assert!((screen_fade(Vec2::new(0.0, 0.5)) - 0.5).abs() < 1e-6);
        assert_eq!(screen_fade(Vec2::new(-FADE_OUTSIDE, 0.5)), 0.0);
        assert_eq!(screen_fade(Vec2::new(0.5, 1.0 - FADE_INSIDE)), 1.0);
    }
}
