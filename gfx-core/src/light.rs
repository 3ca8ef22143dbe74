//! Directional-light (sun) shadow matrices.
//!
//! The light looks along `direction` (the way its light travels). Its view
//! space is a rotation only (no translation): the light-space origin is the
//! world origin, which makes texel snapping independent of where the caster
//! box is. The orthographic projection is then fitted to the points in that
//! space.

use crate::aabb::Aabb;
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

/// Relative padding added to the depth range so points exactly on the
/// boundary do not get clipped by rounding.
pub const DEPTH_PADDING: f32 = 1e-5;

/// The matrices of one shadow map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightMatrices {
    /// World to light view (a pure rotation, see [`light_basis`]).
    pub view: Mat4,
    /// Orthographic projection, OpenGL clip space (z -1..1, -1 nearest the light).
    pub projection: Mat4,
    /// `projection * view`.
    pub view_projection: Mat4,
    /// World-space size of one shadow-map texel along light x and y.
    pub texel_world_size: Vec2,
}

/// Orthonormal light frame as the columns `(x, y, z)` of a right-handed
/// rotation, with `z = -direction` (the light looks down its -z like a camera).
///
/// Built without `lookAt(up = +Y)`: the reference "up" is the world axis with
/// the smallest `|dot|` against the direction (ties prefer Y, then Z), so a
/// sun exactly along ±Y is fine. A zero or non-finite direction is treated
/// as straight down (-Y).
pub fn light_basis(direction: Vec3) -> Mat3 {
    let d = if direction.is_finite() { direction.normalize_or(Vec3::NEG_Y) } else { Vec3::NEG_Y };
    let z = -d;
    let a = d.abs();
    let reference = if a.y <= a.x && a.y <= a.z {
        Vec3::Y
    } else if a.z <= a.x {
        Vec3::Z
    } else {
        Vec3::X
    };
    let x = reference.cross(z).normalize_or(Vec3::X);
    let y = z.cross(x);
    Mat3::from_cols(x, y, z)
}

/// Light view matrix for `direction`: the transpose of [`light_basis`].
pub fn light_view(direction: Vec3) -> Mat4 {
    Mat4::from_mat3(light_basis(direction).transpose())
}

/// OpenGL orthographic projection for the view-space box `[l, r] x [b, t]`
/// with near/far distances `n`, `f` along -z.
pub fn orthographic_gl(l: f32, r: f32, b: f32, t: f32, n: f32, f: f32) -> Mat4 {
    let (rl, tb, fnn) = (r - l, t - b, f - n);
    Mat4::from_cols(
        Vec4::new(2.0 / rl, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 2.0 / tb, 0.0, 0.0),
        Vec4::new(0.0, 0.0, -2.0 / fnn, 0.0),
        Vec4::new(-(r + l) / rl, -(t + b) / tb, -(f + n) / fnn, 1.0),
    )
}

/// Fits the light's orthographic box tightly around the 8 corners of `bounds`.
/// See [`fit_directional_points`].
pub fn fit_directional(direction: Vec3, bounds: &Aabb, map_size: u32, snap: bool) -> LightMatrices {
    fit_directional_points(direction, &bounds.corners(), map_size, snap)
}

/// Fits the light's orthographic box tightly around `points` (e.g. the 8
/// corners of a camera frustum slice); non-finite points are ignored and an
/// empty set gives a unit box at the origin.
///
/// x/y are tight; z gets a relative [`DEPTH_PADDING`]. With `snap` (and
/// `map_size >= 2`) the box's x/y minimum is snapped down to a whole texel in
/// light space and the width becomes `extent * map_size / (map_size - 1)`, so
/// the box grows by less than one texel at the low side and at most one at
/// the high side. Snapping stops sub-texel swimming under camera
/// *translation*; for stability under rotation too, fit a rotation-invariant
/// volume such as [`fit_directional_sphere`].
pub fn fit_directional_points(direction: Vec3, points: &[Vec3], map_size: u32, snap: bool) -> LightMatrices {
    let view = light_view(direction);
    let light_box = Aabb::from_points(points.iter().map(|p| view.transform_point3(*p)));
    let light_box = if light_box.is_empty() { Aabb::new(Vec3::splat(-0.5), Vec3::splat(0.5)) } else { light_box };
    fit_light_box(view, light_box, None, map_size, snap)
}

/// Fits a box of constant size `2 * radius` around a sphere (a
/// rotation-invariant volume: with `snap` the shadow map does not shimmer
/// under camera rotation or translation).
pub fn fit_directional_sphere(direction: Vec3, center: Vec3, radius: f32, map_size: u32, snap: bool) -> LightMatrices {
    let view = light_view(direction);
    let c = view.transform_point3(if center.is_finite() { center } else { Vec3::ZERO });
    let r = if radius.is_finite() { radius.abs() } else { 0.0 };
    let b = Aabb::new(c - Vec3::splat(r), c + Vec3::splat(r));
    fit_light_box(view, b, Some(2.0 * r), map_size, snap)
}

/// Minimum box size along an axis relative to the box's magnitude, so flat or
/// point-like inputs still give an invertible projection.
fn min_size(lo: f32, hi: f32) -> f32 {
    (lo.abs().max(hi.abs()) * 1e-6).max(1e-6)
}

/// Returns `(lo, hi)` with `hi - lo` at least [`min_size`], centred on the input.
fn widen(lo: f32, hi: f32) -> (f32, f32) {
    let need = min_size(lo, hi);
    if hi - lo >= need {
        (lo, hi)
    } else {
        let c = 0.5 * (lo + hi);
        (c - need, c + need)
    }
}

/// Snaps `[lo, hi]` to texels of size `extent / (n - 1)`; returns the new
/// range and the texel size.
fn snap_range(lo: f32, hi: f32, extent: f32, n: u32) -> (f32, f32, f32) {
    let texel = extent / (n - 1) as f32;
    let start = (lo / texel).floor() * texel;
    let end = start + texel * n as f32;
    // Rounding can leave `end` a hair below `hi` for huge coordinates.
    (start.min(lo), end.max(hi), texel)
}

/// `size`: a fixed x/y extent (exact, so the texel size is bit-identical
/// between frames); `None` uses the box's own extents.
fn fit_light_box(view: Mat4, b: Aabb, size: Option<f32>, map_size: u32, snap: bool) -> LightMatrices {
    let n = map_size.max(1);
    let (mut l, mut r) = widen(b.min.x, b.max.x);
    let (mut bo, mut t) = widen(b.min.y, b.max.y);
    let mut texel = Vec2::new((r - l) / n as f32, (t - bo) / n as f32);
    if snap && n >= 2 {
        // A fixed size is used unless it is degenerate next to the (widened) box.
        let fixed = |e: f32| size.filter(|s| *s >= 0.5 * e).unwrap_or(e);
        let (ex, ey) = (fixed(r - l), fixed(t - bo));
        (l, r, texel.x) = snap_range(l, r, ex, n);
        (bo, t, texel.y) = snap_range(bo, t, ey, n);
    }
    let (zlo, zhi) = widen(b.min.z, b.max.z);
    let pad = (zhi - zlo) * DEPTH_PADDING;
    // View looks down -z: near distance = -max z, far distance = -min z.
    let (near, far) = (-zhi - pad, -zlo + pad);
    let projection = orthographic_gl(l, r, bo, t, near, far);
    LightMatrices { view, projection, view_projection: projection * view, texel_world_size: texel }
}

/// Cascade boundaries by the practical split scheme (Zhang et al.):
/// `s_i = λ·n·(f/n)^(i/N) + (1-λ)·(n + (f-n)·i/N)` for `i = 0..=N`.
///
/// Returns `count + 1` increasing distances, the first `near` and the last
/// `far`; cascade `i` covers `[s_i, s_{i+1}]`. `count` is raised to 1, `λ`
/// clamped to [0, 1] (1 = logarithmic, 0 = uniform), `near` raised to 1e-6
/// and `far` kept above `near`.
pub fn cascade_splits(near: f32, far: f32, count: u32, lambda: f32) -> Vec<f32> {
    let n = if near.is_finite() { near.max(1e-6) } else { 0.1 };
    let f = if far.is_finite() && far > n { far } else { n * 2.0 };
    let count = count.max(1);
    let lambda = if lambda.is_finite() { lambda.clamp(0.0, 1.0) } else { 0.5 };
    let mut out: Vec<f32> = (0..=count)
        .map(|i| {
            let p = i as f32 / count as f32;
            let log = n * (f / n).powf(p);
            let uni = n + (f - n) * p;
            lambda * log + (1.0 - lambda) * uni
        })
        .collect();
    out[0] = n;
    out[count as usize] = f;
    out
}
