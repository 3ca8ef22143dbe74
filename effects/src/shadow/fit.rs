//! Fitting each cascade's light box, and the bias arithmetic. Plain maths, no GL.

use glam::{Vec2, Vec3};
use glfx_core::light::{
    cascade_splits, fit_directional, fit_directional_points, fit_directional_sphere, light_basis, DEPTH_PADDING,
};
use glfx_core::{Aabb, Camera, LightMatrices};

use super::settings::{PcfKernel, ShadowSettings};

/// One cascade: its light matrices and the view distances it covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cascade {
    /// The light's view, projection and texel size for this tile.
    pub matrices: LightMatrices,
    /// View distance (along the camera's forward axis) where the cascade's fitted slice
    /// begins: the camera's near plane for the first cascade, else the start of the previous
    /// cascade's blend band (the slices overlap by that band); 0 for the single caster-fitted
    /// map.
    pub split_near: f32,
    /// View distance where the cascade ends; `f32::MAX` for the single caster-fitted map.
    pub split_far: f32,
    /// View distance where the lookup starts blending into the next cascade (`blend_start ..
    /// split_far` is the blend band); equal to `split_far` for the last cascade and without
    /// blending.
    pub blend_start: f32,
}

/// Fits every cascade for a sun travelling along `direction`.
///
/// One cascade: the light box is fitted to `casters` ([`fit_directional`]). Several: the
/// camera frustum up to `min(camera.far, max_distance)` is split by [`cascade_splits`]; each
/// cascade but the last ends in a blend band of `cascade_blend` × its depth range, and the next
/// cascade's slice is extended back to the start of that band so it covers it. Each slice gets
/// its own box, either its tight light-space box cut to the casters' box
/// ([`fit_directional_points`]) or, with `snap_to_texels`, the box of its bounding sphere
/// ([`fit_directional_sphere`], a fixed size, so snapping makes it stable under rotation
/// too) unless the casters' own box is smaller. Each cascade's depth range then covers the
/// casters' box, so casters between the sun and the slice are never clipped away. `tile` is
/// the tile side in texels.
pub fn fit_cascades(
    settings: &ShadowSettings,
    tile: u32,
    direction: Vec3,
    casters: &Aabb,
    camera: &Camera,
) -> Vec<Cascade> {
    let snap = settings.snap_to_texels;
    if settings.cascades <= 1 {
        let matrices = fit_directional(direction, casters, tile, snap);
        return vec![Cascade { matrices, split_near: 0.0, split_far: f32::MAX, blend_start: f32::MAX }];
    }
    let (_, _, near, far) = camera.sanitized_params();
    let far = far.min(settings.max_distance).max(near * 2.0);
    let splits = cascade_splits(near, far, settings.cascades, settings.cascade_lambda);
    let blend = if settings.cascade_blend.is_finite() { settings.cascade_blend.clamp(0.0, 0.5) } else { 0.0 };
    let last = splits.len() - 2;
    // Where cascade i's blend band starts (its far end when it is the last).
    let band = |i: usize| if i < last { splits[i + 1] - blend * (splits[i + 1] - splits[i]) } else { splits[i + 1] };
    (0..=last)
        .map(|i| {
            let (d0, d1) = (if i == 0 { splits[0] } else { band(i - 1) }, splits[i + 1]);
            let m = if snap {
                let (c, r) = slice_sphere(camera, d0, d1);
                let sphere = fit_directional_sphere(direction, camera.position + camera.forward() * c, r, tile, true);
                smaller(sphere, fit_directional(direction, casters, tile, true), casters)
            } else {
                let corners = camera.frustum_corners_world(d0, d1);
                fit_directional_points(direction, &clipped_box_points(direction, &corners, casters), tile, false)
            };
            let matrices = with_depth_range(m, casters);
            Cascade { matrices, split_near: d0, split_far: d1, blend_start: band(i) }
        })
        .collect()
}

/// The box with the finer texels of a slice's sphere box and the casters' box (both snapped).
/// Points outside the casters' box cannot be shadowed, so the latter serves as well when it is
/// smaller (a far slice over a small scene). Both keep their size while the camera moves, so
/// the choice does not flip from frame to frame.
fn smaller(sphere: LightMatrices, whole: LightMatrices, casters: &Aabb) -> LightMatrices {
    let texel = |m: &LightMatrices| m.texel_world_size.max_element();
    if casters.is_empty() || texel(&sphere) <= texel(&whole) {
        sphere
    } else {
        whole
    }
}

/// The smallest sphere holding the frustum slice between view distances `d0 < d1`: its centre
/// as a distance along the view axis, and its radius. Computed from the camera's parameters
/// alone, so it is bit-identical from frame to frame whatever the camera's pose.
pub fn slice_sphere(camera: &Camera, d0: f32, d1: f32) -> (f32, f32) {
    let (fov, aspect, _, _) = camera.sanitized_params();
    let k = (fov * 0.5).tan() * (1.0 + aspect * aspect).sqrt();
    let (h0, h1) = (d0 * k, d1 * k);
    // The centre where both cross-sections' corners are equally far, kept on the slice.
    let c = ((d1 * d1 + h1 * h1 - d0 * d0 - h0 * h0) / (2.0 * (d1 - d0).max(1e-12))).clamp(d0, d1);
    let r = ((c - d0).powi(2) + h0 * h0).max((d1 - c).powi(2) + h1 * h1).sqrt();
    (c, r)
}

/// The 8 world corners of the slice's light-space box cut (in x/y) to the casters' box; the
/// uncut slice box when the two do not overlap or there are no casters.
fn clipped_box_points(direction: Vec3, corners: &[Vec3; 8], casters: &Aabb) -> Vec<Vec3> {
    let basis = light_basis(direction);
    let to_light = basis.transpose();
    let slice = Aabb::from_points(corners.iter().map(|p| to_light * *p));
    let mut b = slice;
    if !casters.is_empty() {
        let c = Aabb::from_points(casters.corners().map(|p| to_light * p));
        let lo = Vec2::new(slice.min.x.max(c.min.x), slice.min.y.max(c.min.y));
        let hi = Vec2::new(slice.max.x.min(c.max.x), slice.max.y.min(c.max.y));
        if lo.x <= hi.x && lo.y <= hi.y {
            b = Aabb::new(lo.extend(slice.min.z), hi.extend(slice.max.z));
        }
    }
    b.corners().iter().map(|p| basis * *p).collect()
}

/// Replaces the projection's depth range by the light-space z range of `casters` (padded
/// like [`fit_directional`]). Unchanged when `casters` is empty.
pub fn with_depth_range(m: LightMatrices, casters: &Aabb) -> LightMatrices {
    if casters.is_empty() {
        return m;
    }
    let b = casters.transformed(&m.view);
    let pad = ((b.max.z - b.min.z) * DEPTH_PADDING).max(b.max.z.abs().max(b.min.z.abs()) * 1e-6).max(1e-6);
    let (near, far) = (-b.max.z - pad, -b.min.z + pad);
    let mut projection = m.projection;
    projection.z_axis.z = -2.0 / (far - near);
    projection.w_axis.z = -(far + near) / (far - near);
    LightMatrices { projection, view_projection: projection * m.view, ..m }
}

/// World distance the shaded point moves along its normal before the lookup:
/// `(normal_offset_texels + kernel radius) × the larger side of a texel`.
pub fn normal_offset_world(texel_world_size: Vec2, normal_offset_texels: f32, pcf: PcfKernel) -> f32 {
    (normal_offset_texels + pcf.radius_texels()) * texel_world_size.x.max(texel_world_size.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4Swizzles;

    fn camera() -> Camera {
        Camera::looking_at(Vec3::new(3.0, 4.0, 9.0), Vec3::ZERO, 1.0, 1.5, 0.1, 500.0)
    }

    fn casters() -> Aabb {
        Aabb::new(Vec3::new(-20.0, 0.0, -20.0), Vec3::new(20.0, 5.0, 20.0))
    }

    fn inside(m: &LightMatrices, p: Vec3, eps: f32) -> bool {
        let c = m.view_projection * p.extend(1.0);
        c.xyz().abs().max_element() <= 1.0 + eps
    }

    #[test]
    fn single_cascade_is_fitted_to_the_casters() {
        let s = ShadowSettings { cascades: 1, ..ShadowSettings::LOW };
        let dir = Vec3::new(-0.4, -1.0, -0.3).normalize();
        let c = fit_cascades(&s, 1024, dir, &casters(), &camera());
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].split_far, f32::MAX);
        assert!(casters().corners().iter().all(|p| inside(&c[0].matrices, *p, 1e-4)));
    }

    #[test]
    fn cascades_cover_their_slices_and_all_casters_depth() {
        let dir = Vec3::new(0.3, -1.0, 0.5).normalize();
        for snap in [false, true] {
            let s = ShadowSettings { cascades: 4, snap_to_texels: snap, max_distance: 60.0, ..ShadowSettings::ULTRA };
            let cam = camera();
            let cs = fit_cascades(&s, 2048, dir, &casters(), &cam);
            assert_eq!(cs.len(), 4);
            assert!((cs[3].split_far - 60.0).abs() < 1e-3, "{}", cs[3].split_far);
            let mut d0 = 0.1;
            for c in &cs {
                // The slice starts at the previous cascade's blend band (the near plane first).
                assert!(c.split_near <= d0 && c.split_near < c.split_far, "snap {snap}: {c:?}");
                // Every slice corner that lies inside the casters' box is inside the tile.
                assert_slice_inside(c, &cam, c.split_near, c.split_far, &format!("snap {snap}"));
                // Every caster corner is inside the depth range.
                for p in casters().corners() {
                    let z = (c.matrices.view_projection * p.extend(1.0)).z;
                    assert!(z.abs() <= 1.0 + 1e-4, "snap {snap}: caster depth {z}");
                }
                d0 = c.split_far;
            }
            // Nearer cascades have finer texels.
            let t: Vec<f32> = cs.iter().map(|c| c.matrices.texel_world_size.max_element()).collect();
            assert!(t.windows(2).all(|w| w[0] <= w[1] * 1.0001), "snap {snap}: {t:?}");
        }
    }

    /// Asserts that every corner of the view slice `d0..d1` inside the casters' box is inside
    /// cascade `c`'s light box.
    fn assert_slice_inside(c: &Cascade, cam: &Camera, d0: f32, d1: f32, what: &str) {
        let grown = Aabb::new(casters().min - 1e-3, casters().max + 1e-3);
        for p in cam.frustum_corners_world(d0, d1).iter().filter(|p| grown.contains(**p)) {
            assert!(inside(&c.matrices, *p, 1e-3), "{what}: corner {p} of {d0}..{d1} outside");
        }
    }

    #[test]
    fn each_blend_band_is_covered_by_the_next_cascade() {
        let dir = Vec3::new(0.3, -1.0, 0.5).normalize();
        for (snap, blend) in [(true, 0.1), (false, 0.1), (true, 0.5), (false, 0.5)] {
            let s = ShadowSettings { cascades: 4, snap_to_texels: snap, cascade_blend: blend, ..ShadowSettings::ULTRA };
            let cam = camera();
            let cs = fit_cascades(&s, 2048, dir, &casters(), &cam);
            // Cascade i's own depth range starts where cascade i-1 ends (the near plane first).
            let mut start = 0.1;
            for (i, pair) in cs.windows(2).enumerate() {
                let (c, next) = (&pair[0], &pair[1]);
                let expected = c.split_far - blend * (c.split_far - start);
                assert!(
                    (c.blend_start - expected).abs() < 1e-4,
                    "{i}: band starts at {} not {expected}",
                    c.blend_start
                );
                assert_eq!(next.split_near, c.blend_start, "{i}: the next slice starts at the band");
                let what = format!("snap {snap} blend {blend} cascade {}", i + 1);
                assert_slice_inside(next, &cam, c.blend_start, c.split_far, &what);
                start = c.split_far;
            }
            let end = cs.last().unwrap();
            assert_eq!(end.blend_start, end.split_far, "the last cascade does not blend");
        }
        // Without blending the slices only touch.
        let s = ShadowSettings { cascade_blend: 0.0, ..ShadowSettings::ULTRA };
        let cs = fit_cascades(&s, 2048, dir, &casters(), &camera());
        for pair in cs.windows(2) {
            assert_eq!((pair[0].blend_start, pair[1].split_near), (pair[0].split_far, pair[0].split_far));
        }
    }

    #[test]
    fn snapped_cascades_keep_their_texel_size_when_the_camera_turns_and_moves() {
        let s = ShadowSettings { cascades: 3, ..ShadowSettings::ULTRA };
        let dir = Vec3::new(0.3, -1.0, 0.5).normalize();
        let a = fit_cascades(&s, 2048, dir, &casters(), &camera());
        let mut cam = camera();
        cam.rotate(0.7, -0.2);
        cam.move_local(1.37, -0.61, 0.2);
        let b = fit_cascades(&s, 2048, dir, &casters(), &cam);
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.matrices.texel_world_size, y.matrices.texel_world_size);
        }
    }

    #[test]
    fn slice_sphere_holds_the_slice_corners() {
        let cam = camera();
        for (d0, d1) in [(0.1, 3.0), (3.0, 20.0), (20.0, 200.0)] {
            let (c, r) = slice_sphere(&cam, d0, d1);
            let centre = cam.position + cam.forward() * c;
            let worst = cam.frustum_corners_world(d0, d1).iter().map(|p| p.distance(centre)).fold(0.0, f32::max);
            assert!(worst <= r * (1.0 + 1e-5), "{d0}..{d1}: corner at {worst} > r {r}");
            assert!(worst >= r * (1.0 - 1e-4), "{d0}..{d1}: sphere {r} not tight ({worst})");
        }
    }

    #[test]
    fn depth_range_override_maps_casters_into_clip_depth() {
        let m = fit_directional(Vec3::NEG_Y, &Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0)), 512, false);
        let tall = Aabb::new(Vec3::new(-1.0, -3.0, -1.0), Vec3::new(1.0, 7.0, 1.0));
        let w = with_depth_range(m, &tall);
        let top = (w.view_projection * Vec3::new(0.0, 7.0, 0.0).extend(1.0)).z;
        let bottom = (w.view_projection * Vec3::new(0.0, -3.0, 0.0).extend(1.0)).z;
        assert!((top + 1.0).abs() < 1e-4 && (bottom - 1.0).abs() < 1e-4, "{top} {bottom}");
        assert_eq!(w.view, m.view);
        assert_eq!(with_depth_range(m, &Aabb::empty()), m);
    }

    #[test]
    fn normal_offset_adds_the_kernel_radius() {
        let t = Vec2::new(0.01, 0.02);
        assert!((normal_offset_world(t, 1.0, PcfKernel::Hardware2x2) - 0.02).abs() < 1e-7);
        assert!((normal_offset_world(t, 1.0, PcfKernel::Grid5x5) - 0.06).abs() < 1e-7);
        assert!((normal_offset_world(t, 0.5, PcfKernel::Grid3x3) - 0.03).abs() < 1e-7);
    }
}
