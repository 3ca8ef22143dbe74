//! Where a light's shadow map looks: one perspective face for a spot up to 75° (its cone plus a
//! guard band), six cube faces for a point light (or a wider spot). A cube face's map covers a
//! little more than its 90° (`tan(fov/2) = 1 + guard`), so that the filter footprint of any
//! point whose major axis picks the face stays inside the face's map: no seams where faces meet.

use glam::{Mat4, Vec3};
use glfx_core::punctual::Punctual;

/// The widest spot drawn as one face (radians): wider ones take six.
pub const MAX_SPOT_FACE: f32 = 75.0 * std::f32::consts::PI / 180.0;
/// The nearest a caster may be to the light (metres).
pub const NEAR: f32 = 0.05;
/// The far plane of an unbounded light (metres).
pub const UNBOUNDED_FAR: f32 = 200.0;

/// One face of a light's shadow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    /// World → clip.
    pub view_projection: Mat4,
}

/// The faces of `light`'s shadow for `tile`² maps whose filter reaches `kernel` texels from a
/// point, and the world size of a texel one metre from the light (`2 tan(fov/2) / tile`).
pub fn faces(light: &Punctual, tile: u32, kernel: f32) -> (Vec<Face>, f32) {
    let far = if light.range.is_finite() { light.range.max(NEAR * 2.0) } else { UNBOUNDED_FAR };
    let guard = guard(tile, kernel);
    match light.cone {
        Some(c) if c.outer <= MAX_SPOT_FACE => {
            let half = (c.outer.tan() * (1.0 + guard)).atan();
            let up = if c.axis.y.abs() < 0.99 { Vec3::Y } else { Vec3::Z };
            let view = look_at(light.position, light.position + c.axis, up);
            let projection = perspective(2.0 * half, 1.0, NEAR, far);
            (vec![Face { view_projection: projection * view }], 2.0 * half.tan() / tile as f32)
        }
        _ => {
            let half = (1.0 + guard).atan();
            let projection = perspective(2.0 * half, 1.0, NEAR, far);
            let faces = (0..6)
                .map(|f| {
                    let (axis, up) = AXES[f];
                    Face { view_projection: projection * look_at(light.position, light.position + axis, up) }
                })
                .collect();
            (faces, 2.0 * half.tan() / tile as f32)
        }
    }
}

/// A right-handed view from `eye` toward `target` (looking down its −Z).
fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize();
    let r = f.cross(up).normalize();
    let u = r.cross(f);
    Mat4::from_cols(
        glam::Vec4::new(r.x, u.x, -f.x, 0.0),
        glam::Vec4::new(r.y, u.y, -f.y, 0.0),
        glam::Vec4::new(r.z, u.z, -f.z, 0.0),
        glam::Vec4::new(-r.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// GL's perspective projection (clip z/w from −1 at `near` to 1 at `far`).
fn perspective(fov: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (fov * 0.5).tan();
    let nf = 1.0 / (near - far);
    Mat4::from_cols(
        glam::Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, f, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, (far + near) * nf, -1.0),
        glam::Vec4::new(0.0, 0.0, 2.0 * far * near * nf, 0.0),
    )
}

/// The guard band in `tan` units: with it the face's edge lies `kernel + 1` texels beyond the
/// 90° its major axis picks (`g / (1 + g) = 2 (kernel + 1) / tile`).
pub fn guard(tile: u32, kernel: f32) -> f32 {
    let m = (2.0 * (kernel + 1.0) / tile as f32).min(0.5);
    m / (1.0 - m)
}

/// The six faces' axes and up vectors: +X, −X, +Y, −Y, +Z, −Z.
const AXES: [(Vec3, Vec3); 6] = [
    (Vec3::X, Vec3::NEG_Y),
    (Vec3::NEG_X, Vec3::NEG_Y),
    (Vec3::Y, Vec3::Z),
    (Vec3::NEG_Y, Vec3::NEG_Z),
    (Vec3::Z, Vec3::NEG_Y),
    (Vec3::NEG_Z, Vec3::NEG_Y),
];

/// The face whose axis is `d`'s major one (ties go to x, then y), as `light_shadows.glsl` picks it.
pub fn face_of(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        usize::from(d.x < 0.0)
    } else if a.y >= a.z {
        2 + usize::from(d.y < 0.0)
    } else {
        4 + usize::from(d.z < 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4Swizzles;
    use glfx_core::PointLight;

    #[test]
    fn every_direction_lands_inside_its_face_with_the_kernel_to_spare() {
        // The seam check: a point's filter footprint (kernel + 1 texels) around its projection
        // must stay inside the face its major axis picks.
        let light = PointLight::smooth(Vec3::new(1.0, 2.0, 3.0), Vec3::ONE, 1.0, 10.0).punctual();
        let (tile, kernel) = (256, 2.0);
        let (faces, _) = faces(&light, tile, kernel);
        assert_eq!(faces.len(), 6);
        let margin = (kernel + 1.0) * 2.0 / tile as f32;
        let mut worst = f32::INFINITY;
        for i in 0..20_000 {
            let t = i as f32 * 0.618_034;
            let d = Vec3::new((t * 7.1).sin(), (t * 3.3).cos(), (t * 5.7).sin() * (t * 1.3).cos()).normalize_or(Vec3::X);
            let f = face_of(d);
            let clip = faces[f].view_projection * (light.position + d * 4.0).extend(1.0);
            let ndc = clip.xy() / clip.w;
            assert!(clip.w > 0.0, "{d} behind face {f}");
            worst = worst.min(1.0 - ndc.abs().max_element());
        }
        assert!(worst >= margin * 0.999, "a footprint crosses a face edge: {worst} < {margin}");
    }

    #[test]
    fn a_spot_is_one_face_holding_its_cone() {
        let s = glfx_core::SpotLight {
            position: Vec3::ZERO,
            direction: Vec3::new(0.3, -1.0, 0.1).normalize(),
            color: Vec3::ONE,
            intensity: 1.0,
            range: 8.0,
            inner_cone: 0.2,
            outer_cone: 0.6,
            shadows: true,
        };
        let p = s.punctual();
        let (f, texel) = faces(&p, 512, 1.0);
        assert_eq!(f.len(), 1);
        assert!((texel - 2.0 * (0.6f32.tan() * (1.0 + guard(512, 1.0))) / 512.0).abs() < 1e-6);
        // The cone's edge projects inside the map.
        let edge = glam::Quat::from_axis_angle(Vec3::X, 0.6) * s.direction;
        let clip = f[0].view_projection * (edge * 3.0).extend(1.0);
        assert!((clip.xy() / clip.w).abs().max_element() < 1.0);
        let wide = glfx_core::SpotLight { outer_cone: 1.4, ..s }.punctual();
        assert_eq!(faces(&wide, 512, 1.0).0.len(), 6, "a spot past 75° takes the cube");
    }

    #[test]
    fn ties_pick_x_then_y() {
        assert_eq!(face_of(Vec3::new(1.0, 1.0, 1.0)), 0);
        assert_eq!(face_of(Vec3::new(0.0, -1.0, 1.0)), 3);
        assert_eq!(face_of(Vec3::new(0.0, 0.5, -1.0)), 5);
    }
}
