//! Levels of detail: coarser versions of a mesh, each with its geometric error, and the
//! choice of a level from a screen-space error bound in pixels.
//!
//! A level's `error` is the largest distance (in the mesh's own units) between its surface and
//! the true surface the full mesh approximates; an object at view distance `d`, scaled by `s`,
//! seen by a camera whose vertical field of view is `fov` on a viewport `h` pixels tall,
//! shows that error as `error · s · h / (2 d tan(fov/2))` pixels ([`projected_error_px`]).
//! [`choose_level`] takes the coarsest level whose projected error is within the bound.
//! Procedural meshes tessellate by level ([`uv_sphere_levels`]).

use crate::mesh::MeshData;
use crate::primitives;

/// One level of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct LodLevel {
    /// The geometry.
    pub mesh: MeshData,
    /// Largest distance from the true surface, in mesh units (0 for an exact mesh).
    pub error: f32,
}

/// Largest distance between a UV sphere of `segments` × `rings` and the true sphere: the
/// centre of a band's widest quad lies `r (1 - cos(π/segments) cos(π/(2·rings)))` inside it.
pub fn uv_sphere_error(radius: f32, segments: u32, rings: u32) -> f32 {
    let a = std::f32::consts::PI / segments.max(3) as f32;
    let b = std::f32::consts::PI / (2 * rings.max(2)) as f32;
    radius * (1.0 - a.cos() * b.cos())
}

/// The levels of a UV sphere, finest first: `segments × rings`, then halved down to 8 × 4.
pub fn uv_sphere_levels(radius: f32, segments: u32, rings: u32) -> Vec<LodLevel> {
    let mut levels = Vec::new();
    let (mut s, mut r) = (segments.max(3), rings.max(2));
    loop {
        levels.push(LodLevel { mesh: primitives::uv_sphere(radius, s, r), error: uv_sphere_error(radius, s, r) });
        if s / 2 < 8 || r / 2 < 4 {
            break;
        }
        (s, r) = (s / 2, r / 2);
    }
    levels
}

/// Pixels that a world-space `error` at view distance `distance` spans on a viewport
/// `viewport_height` pixels tall with vertical field of view `fov_y` (radians). A distance at
/// or behind the eye gives infinity (use the finest level).
pub fn projected_error_px(error: f32, distance: f32, fov_y: f32, viewport_height: u32) -> f32 {
    if distance.is_nan() || distance <= 0.0 {
        return f32::INFINITY;
    }
    let focal = viewport_height as f32 / (2.0 * (fov_y * 0.5).tan());
    error * focal / distance
}

/// Index of the coarsest level (levels are ordered finest first, with growing `errors`) whose
/// projected error is at most `max_error_px`; 0 when none is, or the bound is not positive.
pub fn choose_level(
    errors: &[f32],
    scale: f32,
    distance: f32,
    fov_y: f32,
    viewport_height: u32,
    max_error_px: f32,
) -> usize {
    if max_error_px.is_nan() || max_error_px <= 0.0 {
        return 0;
    }
    let mut best = 0;
    for (i, &e) in errors.iter().enumerate() {
        if projected_error_px(e * scale, distance, fov_y, viewport_height) <= max_error_px {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sphere_error_bounds_every_vertex_and_face_centre() {
        for (s, r) in [(64, 32), (16, 8), (8, 4)] {
            let e = uv_sphere_error(0.4, s, r);
            let m = primitives::uv_sphere(0.4, s, r);
            let mut worst = 0.0f32;
            for [a, b, c] in m.triangles() {
                let centre = (m.positions[a] + m.positions[b] + m.positions[c]) / 3.0;
                worst = worst.max(0.4 - centre.length());
            }
            assert!(worst <= e * 1.0001, "{s}x{r}: a face centre is {worst} inside, bound {e}");
            assert!(worst >= e * 0.5, "{s}x{r}: the bound {e} is tight to 2x ({worst})");
        }
    }

    #[test]
    fn levels_halve_and_the_choice_follows_distance() {
        let levels = uv_sphere_levels(0.4, 64, 32);
        let tris: Vec<usize> = levels.iter().map(|l| l.mesh.triangle_count()).collect();
        assert_eq!(tris.len(), 4, "64x32, 32x16, 16x8, 8x4: {tris:?}");
        let errors: Vec<f32> = levels.iter().map(|l| l.error).collect();
        assert!(errors.windows(2).all(|w| w[0] < w[1]), "{errors:?}");
        let fov = 60f32.to_radians();
        let near = choose_level(&errors, 1.0, 1.0, fov, 720, 0.5);
        let far = choose_level(&errors, 1.0, 50.0, fov, 720, 0.5);
        assert!(near < far, "farther objects get coarser levels ({near} vs {far})");
        assert_eq!(choose_level(&errors, 1.0, 50.0, fov, 720, 0.0), 0, "no bound: full detail");
        assert_eq!(choose_level(&errors, 1.0, -1.0, fov, 720, 0.5), 0, "behind the eye: full detail");
        // Doubling the scale is like halving the distance.
        assert_eq!(choose_level(&errors, 2.0, 20.0, fov, 720, 0.5), choose_level(&errors, 1.0, 10.0, fov, 720, 0.5));
        let px = projected_error_px(errors[far], 50.0, fov, 720);
        assert!(px <= 0.5 && px.is_finite());
    }
}
