//! The shadow-caster budget: which casting lights get a map this frame, by their contribution
//! to the view.

use glam::{Vec3, Vec4};
use glfx_core::punctual::Punctual;
use glfx_core::Camera;

/// A light's share of the view: its luminous intensity over the squared distance from the
/// camera (at least 1 m), 0 when its bounding sphere lies outside the view frustum or it casts
/// no shadow.
pub fn contribution(light: &Punctual, camera: &Camera) -> f32 {
    if !light.shadows || !in_frustum(light, camera) {
        return 0.0;
    }
    let lum = light.radiance.dot(Vec3::new(0.2126, 0.7152, 0.0722));
    lum / light.position.distance_squared(camera.position).max(1.0)
}

fn in_frustum(light: &Punctual, camera: &Camera) -> bool {
    let (center, radius) = light.bounding_sphere();
    if !radius.is_finite() {
        return true;
    }
    // Gribb and Hartmann's planes of the view-projection: row 3 ± row k.
    let m = camera.view_projection().transpose();
    let planes = [m.w_axis + m.x_axis, m.w_axis - m.x_axis, m.w_axis + m.y_axis, m.w_axis - m.y_axis, m.w_axis + m.z_axis, m.w_axis - m.z_axis];
    planes.iter().all(|p: &Vec4| {
        let n = p.truncate();
        let len = n.length();
        len == 0.0 || (n.dot(center) + p.w) / len >= -radius
    })
}

/// The indices (into `lights`) of at most `budget` casting lights, greatest contribution first
/// (ties by index).
pub fn choose(lights: &[Punctual], camera: &Camera, budget: usize) -> Vec<usize> {
    let mut scored: Vec<(f32, usize)> =
        lights.iter().enumerate().map(|(i, l)| (contribution(l, camera), i)).filter(|(s, _)| *s > 0.0).collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    scored.into_iter().take(budget).map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glfx_core::PointLight;

    #[test]
    fn the_budget_goes_to_the_lights_that_matter_to_the_view() {
        let cam = Camera::looking_at(Vec3::new(0.0, 2.0, 5.0), Vec3::ZERO, 1.0, 1.0, 0.1, 100.0);
        let light = |p: Vec3, i: f32, shadows: bool| PointLight { shadows, ..PointLight::smooth(p, Vec3::ONE, i, 2.0) }.punctual();
        let lights = [
            light(Vec3::new(0.0, 1.0, 0.0), 1.0, true),   // near, dim
            light(Vec3::new(0.0, 1.0, -30.0), 30.0, true), // far, bright: 30/1226 < 1/26
            light(Vec3::new(1.0, 1.0, 1.0), 5.0, true),   // near, bright
            light(Vec3::new(0.0, 2.0, 20.0), 100.0, true), // behind the camera
            light(Vec3::new(0.5, 1.0, 0.5), 100.0, false), // casts no shadow
        ];
        assert_eq!(choose(&lights, &cam, 2), vec![2, 0]);
        assert_eq!(choose(&lights, &cam, 8), vec![2, 0, 1]);
        assert_eq!(contribution(&lights[3], &cam), 0.0);
    }
}
