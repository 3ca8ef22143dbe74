//! A yaw/pitch fly camera producing OpenGL-convention matrices.
//!
//! Conventions: right-handed, +Y up. At `yaw = pitch = 0` the camera looks
//! down -Z; positive yaw turns right (toward +X), positive pitch looks up.
//! The projection maps view depth `-near..-far` to clip-space z/w `-1..1`
//! (OpenGL default depth range).

use glam::{Mat4, Vec2, Vec3, Vec4};
use std::f32::consts::PI;

/// Pitch is kept within `±MAX_PITCH` radians so the view never flips or
/// becomes degenerate when looking straight up or down.
pub const MAX_PITCH: f32 = PI / 2.0 - 1e-3;

/// Smallest near plane distance accepted; smaller (or invalid) values are raised to it.
pub const MIN_NEAR: f32 = 1e-6;

/// A perspective camera described by a position and two Euler angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position in world space.
    pub position: Vec3,
    /// Heading in radians; 0 looks down -Z, positive turns toward +X.
    pub yaw: f32,
    /// Elevation in radians; positive looks up. Kept within `±MAX_PITCH`.
    pub pitch: f32,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    /// Viewport width / height.
    pub aspect: f32,
    /// Near plane distance (> 0).
    pub near: f32,
    /// Far plane distance (> near).
    pub far: f32,
    /// A sub-pixel offset of the image in normalized device units (`2 · pixels / viewport`),
    /// added by [`Camera::projection`]: supersampling and temporal anti-aliasing move the
    /// sample grid with it. Default zero; see [`Camera::jittered`].
    pub jitter: Vec2,
}

impl Default for Camera {
    /// A camera at (0, 1, 5) looking down -Z, 60° fov, 16:9, near 0.1, far 1000.
    fn default() -> Self {
        Camera::new(Vec3::new(0.0, 1.0, 5.0), 0.0, 0.0, 60f32.to_radians(), 16.0 / 9.0, 0.1, 1000.0)
    }
}

fn finite_or(x: f32, fallback: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        fallback
    }
}

impl Camera {
    /// Creates a camera; `pitch` is clamped to `±MAX_PITCH`.
    pub fn new(position: Vec3, yaw: f32, pitch: f32, fov_y: f32, aspect: f32, near: f32, far: f32) -> Camera {
        let pitch = finite_or(pitch, 0.0).clamp(-MAX_PITCH, MAX_PITCH);
        Camera { position, yaw, pitch, fov_y, aspect, near, far, jitter: Vec2::ZERO }
    }

    /// Creates a camera at `position` looking toward `target`.
    ///
    /// If `target == position` the camera looks down -Z; a target straight
    /// above or below gives pitch `±MAX_PITCH`.
    pub fn looking_at(position: Vec3, target: Vec3, fov_y: f32, aspect: f32, near: f32, far: f32) -> Camera {
        let d = (target - position).normalize_or(Vec3::NEG_Z);
        let horizontal = (d.x * d.x + d.z * d.z).sqrt();
        let yaw = if horizontal > 1e-12 { d.x.atan2(-d.z) } else { 0.0 };
        let pitch = d.y.clamp(-1.0, 1.0).asin();
        Camera::new(position, yaw, pitch, fov_y, aspect, near, far)
    }

    fn clamped_pitch(&self) -> f32 {
        finite_or(self.pitch, 0.0).clamp(-MAX_PITCH, MAX_PITCH)
    }

    /// Unit view direction: `(cos p sin y, sin p, -cos p cos y)`.
    pub fn forward(&self) -> Vec3 {
        let (sy, cy) = finite_or(self.yaw, 0.0).sin_cos();
        let (sp, cp) = self.clamped_pitch().sin_cos();
        Vec3::new(cp * sy, sp, -cp * cy).normalize_or(Vec3::NEG_Z)
    }

    /// Unit right vector, always horizontal: `(cos y, 0, sin y)` = `normalize(forward × +Y)`.
    pub fn right(&self) -> Vec3 {
        let (sy, cy) = finite_or(self.yaw, 0.0).sin_cos();
        Vec3::new(cy, 0.0, sy)
    }

    /// Unit camera up vector: `right × forward`.
    pub fn up(&self) -> Vec3 {
        self.right().cross(self.forward()).normalize_or(Vec3::Y)
    }

    /// World-to-view matrix (camera at the origin looking down -Z).
    pub fn view(&self) -> Mat4 {
        let (r, u, f) = (self.right(), self.up(), self.forward());
        let p = self.position;
        Mat4::from_cols(
            Vec4::new(r.x, u.x, -f.x, 0.0),
            Vec4::new(r.y, u.y, -f.y, 0.0),
            Vec4::new(r.z, u.z, -f.z, 0.0),
            Vec4::new(-r.dot(p), -u.dot(p), f.dot(p), 1.0),
        )
    }

    /// The sanitised `(fov_y, aspect, near, far)` the matrices use: fov within
    /// (1e-4, π - 1e-4), aspect > 0, `near >= MIN_NEAR`, `far > near`.
    pub fn sanitized_params(&self) -> (f32, f32, f32, f32) {
        let fov = finite_or(self.fov_y, PI / 3.0).clamp(1e-4, PI - 1e-4);
        let aspect = finite_or(self.aspect, 1.0);
        let aspect = if aspect > 1e-6 { aspect } else { 1.0 };
        let near = finite_or(self.near, 0.1).max(MIN_NEAR);
        let far = finite_or(self.far, near * 1000.0);
        let far = if far > near * (1.0 + 1e-5) { far } else { near * 2.0 };
        (fov, aspect, near, far)
    }

    /// OpenGL perspective projection (clip z/w: -1 at `near`, +1 at `far`).
    pub fn projection(&self) -> Mat4 {
        let (fov, aspect, near, far) = self.sanitized_params();
        let f = 1.0 / (fov * 0.5).tan();
        let nf = 1.0 / (near - far);
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            // The jitter: x_ndc += j.x for every depth (clip x += j.x · w, w = -z_view).
            Vec4::new(-self.jitter.x, -self.jitter.y, (far + near) * nf, -1.0),
            Vec4::new(0.0, 0.0, 2.0 * far * near * nf, 0.0),
        )
    }

    /// This camera with its image moved by `pixels` (x right, y up) on a `viewport` of that
    /// many pixels: the sample at pixel centre `c` then sees what `c - pixels` saw. A non-finite
    /// offset or an empty viewport gives no jitter.
    pub fn jittered(&self, pixels: Vec2, viewport: (u32, u32)) -> Camera {
        let size = Vec2::new(viewport.0 as f32, viewport.1 as f32);
        let j = 2.0 * pixels / size;
        Camera { jitter: if j.is_finite() { j } else { Vec2::ZERO }, ..*self }
    }

    /// `projection() * view()`.
    pub fn view_projection(&self) -> Mat4 {
        self.projection() * self.view()
    }

    /// Moves the camera in its own frame: `forward` along the full view
    /// direction (free-fly, so looking up and moving forward climbs), `right`
    /// along the horizontal right vector, `up` along world +Y.
    pub fn move_local(&mut self, forward: f32, right: f32, up: f32) {
        let delta = self.forward() * finite_or(forward, 0.0)
            + self.right() * finite_or(right, 0.0)
            + Vec3::Y * finite_or(up, 0.0);
        self.position += delta;
    }

    /// Adds to yaw and pitch (radians); pitch is clamped to `±MAX_PITCH` and
    /// yaw wrapped to (-π, π].
    pub fn rotate(&mut self, dyaw: f32, dpitch: f32) {
        let yaw = finite_or(self.yaw, 0.0) + finite_or(dyaw, 0.0);
        self.yaw = (yaw + PI).rem_euclid(2.0 * PI) - PI;
        self.pitch = (self.clamped_pitch() + finite_or(dpitch, 0.0)).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Sets the aspect ratio (width / height); non-finite or non-positive values are ignored.
    pub fn set_aspect(&mut self, aspect: f32) {
        if aspect.is_finite() && aspect > 0.0 {
            self.aspect = aspect;
        }
    }

    /// Sets the aspect ratio from a viewport size in pixels (ignored if either is 0).
    pub fn set_viewport(&mut self, width: u32, height: u32) {
        if width > 0 && height > 0 {
            self.set_aspect(width as f32 / height as f32);
        }
    }

    /// World-space corners of the frustum slice between view distances
    /// `near` and `far` (measured along the view direction).
    ///
    /// Order: near plane then far plane, each `[bottom-left, bottom-right,
    /// top-right, top-left]` as seen by the camera.
    pub fn frustum_corners_world(&self, near: f32, far: f32) -> [Vec3; 8] {
        let (fov, aspect, _, _) = self.sanitized_params();
        let (r, u, f) = (self.right(), self.up(), self.forward());
        let t = (fov * 0.5).tan();
        let mut out = [Vec3::ZERO; 8];
        for (plane, d) in [finite_or(near, 0.0), finite_or(far, 0.0)].into_iter().enumerate() {
            let centre = self.position + f * d;
            let (hy, hx) = (t * d, t * d * aspect);
            let signs = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
            for (k, (sx, sy)) in signs.into_iter().enumerate() {
                out[plane * 4 + k] = centre + r * (sx * hx) + u * (sy * hy);
            }
        }
        out
    }
}
