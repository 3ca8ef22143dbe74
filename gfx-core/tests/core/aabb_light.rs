use crate::util::{assert_close, Rng};
use glfx_core::glam::{Mat3, Mat4, Vec3};
use glfx_core::light::{cascade_splits, fit_directional, fit_directional_points, fit_directional_sphere, light_basis};
use glfx_core::{Aabb, LightMatrices};

#[test]
fn aabb_basics() {
    let e = Aabb::empty();
    assert!(e.is_empty());
    assert_eq!(e.center(), Vec3::ZERO);
    assert_eq!(e.extent(), Vec3::ZERO);
    assert!(e.corners().iter().all(|c| c.is_finite()));
    assert!(e.transformed(&Mat4::from_scale(Vec3::splat(2.0))).is_empty());

    let mut b = Aabb::from_points([Vec3::new(1.0, -2.0, 3.0), Vec3::new(-1.0, 4.0, 0.0), Vec3::NAN]);
    assert_eq!(b.min, Vec3::new(-1.0, -2.0, 0.0));
    assert_eq!(b.max, Vec3::new(1.0, 4.0, 3.0));
    assert_eq!(b.center(), Vec3::new(0.0, 1.0, 1.5));
    assert_eq!(b.extent(), Vec3::new(2.0, 6.0, 3.0));
    b.extend(Vec3::new(5.0, 0.0, 0.0));
    assert_eq!(b.max.x, 5.0);
    assert_eq!(e.union(&b), b);
    assert_eq!(b.union(&e), b);
    let u = b.union(&Aabb::new(Vec3::splat(-10.0), Vec3::splat(-9.0)));
    assert_eq!(u.min, Vec3::splat(-10.0));
    let corners = b.corners();
    assert_eq!(corners[0], b.min);
    assert_eq!(corners[7], b.max);
    assert_eq!(Aabb::from_points(corners), b);

    // Rotating 90° about Y maps x → -z, z → x; then translate.
    let m = Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0)) * Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2);
    let t = Aabb::new(Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0)).transformed(&m);
    assert!((t.min - Vec3::new(10.0, 0.0, -1.0)).length() < 1e-5, "{t:?}");
    assert!((t.max - Vec3::new(13.0, 2.0, 0.0)).length() < 1e-5, "{t:?}");
}

fn test_directions() -> Vec<Vec3> {
    let grazing = 0.5f32.to_radians();
    let mut dirs = vec![
        Vec3::NEG_Y,
        Vec3::Y,
        Vec3::new(grazing.cos(), -grazing.sin(), 0.0),
        Vec3::new(0.3 * grazing.cos(), -grazing.sin(), -0.95 * grazing.cos()),
        Vec3::X,
        Vec3::NEG_Z,
        Vec3::new(1.0, -1.0, 1.0),
    ];
    let mut rng = Rng::new(7);
    dirs.extend((0..40).map(|_| rng.unit_vec()));
    dirs
}

fn test_boxes() -> Vec<Aabb> {
    vec![
        Aabb::new(Vec3::new(-10.0, 0.0, -10.0), Vec3::new(10.0, 5.0, 10.0)),
        Aabb::new(Vec3::new(100.0, -3.0, 40.0), Vec3::new(160.0, 30.0, 41.0)),
        Aabb::new(Vec3::new(-50.0, 0.0, -50.0), Vec3::new(50.0, 0.0, 50.0)), // flat ground
        Aabb::new(Vec3::splat(2.0), Vec3::splat(2.0)),                       // a point
    ]
}

/// Checks containment and returns the worst x/y slack in NDC: the largest gap on one side, and
/// the largest sum of the two gaps along one axis.
fn check_fit(lm: &LightMatrices, points: &[Vec3]) -> (f32, f32) {
    for m in [lm.view, lm.projection, lm.view_projection] {
        assert!(m.is_finite(), "{m:?}");
    }
    assert!(lm.texel_world_size.is_finite() && lm.texel_world_size.min_element() > 0.0);
    let ndc: Vec<Vec3> = points.iter().map(|p| lm.view_projection.project_point3(*p)).collect();
    for p in &ndc {
        assert!(p.abs().max_element() <= 1.0 + 1e-4, "corner outside clip: {p}");
    }
    let lo = ndc.iter().fold(Vec3::INFINITY, |a, p| a.min(*p));
    let hi = ndc.iter().fold(Vec3::NEG_INFINITY, |a, p| a.max(*p));
    let slack = [lo.x + 1.0, lo.y + 1.0, 1.0 - hi.x, 1.0 - hi.y];
    let side = slack.iter().fold(0f32, |a, s| a.max(*s));
    (side, (slack[0] + slack[2]).max(slack[1] + slack[3]))
}

#[test]
fn light_basis_is_orthonormal_for_any_direction() {
    for d in test_directions().into_iter().chain([Vec3::ZERO, Vec3::NAN]) {
        let b = light_basis(d);
        assert!(b.is_finite());
        let err = (b * b.transpose() - Mat3::IDENTITY).to_cols_array().iter().fold(0f32, |m, x| m.max(x.abs()));
        assert!(err < 1e-5, "{d}: {err}");
        assert_close(b.determinant(), 1.0, 1e-5, "det");
        if d.length() > 0.5 {
            assert!((b.z_axis + d.normalize()).length() < 1e-5, "z = -direction");
        }
    }
}

/// Largest x/y slack of the tight fit, in texels. The fit has no slack by construction: what
/// remains is f32 rounding of the corners (measured 0.0020 texel at 2048²).
const MAX_SLACK_TEXELS: f32 = 0.02;
/// Snapping grows the box by less than one texel at the low side and the rest of one texel at
/// the high side, so each side, and both sides of an axis together, get at most one texel
/// (measured 1.0000) plus the same rounding.
const MAX_SNAP_SLACK_TEXELS: f32 = 1.0 + MAX_SLACK_TEXELS;

#[test]
fn fit_contains_corners_and_is_tight() {
    // Worst slack in texels: [no snap, snap] x [one side, both sides of an axis].
    let mut worst = [[0f32; 2]; 2];
    for map in [512u32, 2048] {
        let texel_ndc = 2.0 / map as f32;
        for d in test_directions() {
            for b in test_boxes() {
                for (k, snap) in [false, true].into_iter().enumerate() {
                    let lm = fit_directional(d, &b, map, snap);
                    let (side, axis) = check_fit(&lm, &b.corners());
                    let (side, axis) = (side / texel_ndc, axis / texel_ndc);
                    let allowed = if snap { MAX_SNAP_SLACK_TEXELS } else { MAX_SLACK_TEXELS };
                    // Degenerate (zero-width) light-space extents get a minimum size; skip those.
                    let basis_t = light_basis(d).transpose();
                    let ls = Aabb::from_points(b.corners().map(|c| basis_t * c));
                    if ls.extent().x > 1e-3 && ls.extent().y > 1e-3 {
                        let what = format!("dir {d} box {b:?} map {map} snap {snap}");
                        assert!(side <= allowed, "{what}: slack {side} texels on one side (bound {allowed})");
                        assert!(axis <= allowed, "{what}: slack {axis} texels along one axis (bound {allowed})");
                        worst[k] = [worst[k][0].max(side), worst[k][1].max(axis)];
                    }
                }
            }
        }
    }
    println!(
        "worst x/y slack in texels (one side / one axis): no snap {:.4} / {:.4}, snap {:.4} / {:.4}",
        worst[0][0], worst[0][1], worst[1][0], worst[1][1]
    );
}

#[test]
fn frustum_points_fit_and_depth_is_tight() {
    let cam = glfx_core::Camera::new(Vec3::new(3.0, 2.0, 1.0), 0.3, -0.2, 1.0, 1.77, 0.1, 200.0);
    let pts = cam.frustum_corners_world(0.1, 12.0);
    for d in test_directions() {
        let lm = fit_directional_points(d, &pts, 1024, true);
        let (side, axis) = check_fit(&lm, &pts);
        let texel_ndc = 2.0 / 1024.0;
        assert!(side.max(axis) <= MAX_SNAP_SLACK_TEXELS * texel_ndc, "{d}: slack {side} / {axis} NDC");
        let z: Vec<f32> = pts.iter().map(|p| lm.view_projection.project_point3(*p).z).collect();
        let (lo, hi) = z.iter().fold((f32::MAX, f32::MIN), |(a, b), z| (a.min(*z), b.max(*z)));
        assert!(lo < -1.0 + 1e-3 && hi > 1.0 - 1e-3, "depth not tight: {lo} {hi}");
    }
    let empty = fit_directional_points(Vec3::NEG_Y, &[], 1024, true);
    assert!(empty.view_projection.is_finite());
}

/// NDC x of the light-space origin, in texels from the left edge.
fn origin_texel(lm: &LightMatrices, map: u32) -> (f32, f32) {
    let t = lm.projection.w_axis;
    ((t.x + 1.0) * 0.5 * map as f32, (t.y + 1.0) * 0.5 * map as f32)
}

#[test]
fn snapping_aligns_to_texels_and_is_stable() {
    let map = 1024;
    let d = Vec3::new(0.4, -1.0, 0.3);
    let base = fit_directional_sphere(d, Vec3::new(1.0, 2.0, 3.0), 20.0, map, true);
    let mut rng = Rng::new(3);
    for _ in 0..50 {
        let c = Vec3::new(rng.range(-50.0, 50.0), rng.range(0.0, 5.0), rng.range(-50.0, 50.0));
        let lm = fit_directional_sphere(d, c, 20.0, map, true);
        assert_eq!(lm.texel_world_size, base.texel_world_size);
        let (x, y) = origin_texel(&lm, map);
        // The world origin sits on a texel corner: the grid does not move.
        assert!((x - x.round()).abs() < 2e-2 && (y - y.round()).abs() < 2e-2, "{x} {y}");
    }
    let unsnapped = fit_directional_sphere(d, Vec3::new(0.123, 0.0, 0.0), 20.0, map, false);
    assert_close(unsnapped.texel_world_size.x, 40.0 / map as f32, 1e-5, "texel size");
}

#[test]
fn cascade_splits_practical_scheme() {
    let s = cascade_splits(0.1, 150.0, 4, 0.75);
    assert_eq!(s.len(), 5);
    assert_eq!((s[0], s[4]), (0.1, 150.0));
    assert!(s.windows(2).all(|w| w[0] < w[1]), "{s:?}");
    let uni = cascade_splits(1.0, 9.0, 4, 0.0);
    for (i, v) in uni.iter().enumerate() {
        assert_close(*v, 1.0 + 2.0 * i as f32, 1e-5, "uniform");
    }
    let log = cascade_splits(1.0, 16.0, 4, 1.0);
    for (i, v) in log.iter().enumerate() {
        assert_close(*v, 2f32.powi(i as i32), 1e-4, "log");
    }
    let odd = cascade_splits(-1.0, f32::NAN, 0, 5.0);
    assert_eq!(odd.len(), 2);
    assert!(odd.iter().all(|v| v.is_finite() && *v > 0.0));
}

#[test]
fn boxes_outside_a_light_box_are_culled_and_nearer_ones_kept_for_depth_clamp() {
    // Orthographic: x, y in [-1, 1]; view z 0 (near) .. -10 (far) to clip z -1 .. 1.
    let m = Mat4::from_cols(
        Vec3::X.extend(0.0),
        Vec3::Y.extend(0.0),
        Vec3::new(0.0, 0.0, -0.2).extend(0.0),
        Vec3::new(0.0, 0.0, -1.0).extend(1.0),
    );
    let b = |c: Vec3| Aabb::new(c - Vec3::splat(0.1), c + Vec3::splat(0.1));
    assert!(!b(Vec3::new(0.0, 0.0, -5.0)).outside_clip(&m, false), "inside");
    assert!(!b(Vec3::new(1.05, 0.0, -5.0)).outside_clip(&m, false), "straddles the right side");
    assert!(b(Vec3::new(1.2, 0.0, -5.0)).outside_clip(&m, false), "right of it");
    assert!(b(Vec3::new(0.0, -1.2, -5.0)).outside_clip(&m, false), "below it");
    assert!(b(Vec3::new(0.0, 0.0, -11.0)).outside_clip(&m, false), "beyond the far plane");
    assert!(!b(Vec3::new(0.0, 0.0, 3.0)).outside_clip(&m, false), "in front of the near plane: kept for clamping");
    assert!(b(Vec3::new(0.0, 0.0, 3.0)).outside_clip(&m, true), "... unless the near plane culls");
    assert!(Aabb::empty().outside_clip(&m, false));
}
