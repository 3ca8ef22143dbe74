//! The scene: boxes (unit cubes under an affine model matrix) on square planes, the box scene's
//! sun and camera, and the accuracy views and acne cases built from them.

use glfx_core::glam::{Mat4, Vec3};
use glfx_core::{Camera, Sun};

#[derive(Clone, Copy, Debug)]
pub(crate) enum Shape {
    /// `plane(size, size)` at local y = 0.
    Plane(f32),
    /// `cube(1)`: local [-0.5, 0.5]^3.
    Box,
    /// `uv_sphere(0.5, 48, 24)` (the CPU reference treats it as the exact sphere).
    Sphere,
}

#[derive(Clone, Copy, Debug)]
pub(crate) struct Object {
    pub(crate) shape: Shape,
    pub(crate) model: Mat4,
}

pub(crate) fn boxed(centre: Vec3, size: Vec3, yaw_deg: f32) -> Object {
    let model = Mat4::from_translation(centre) * Mat4::from_rotation_y(yaw_deg.to_radians()) * Mat4::from_scale(size);
    Object { shape: Shape::Box, model }
}

pub(crate) fn ground(size: f32) -> Object {
    Object { shape: Shape::Plane(size), model: Mat4::IDENTITY }
}

/// A plane, standing, lying and floating boxes (one rotated), so shadows fall on the ground and
/// on other boxes.
pub(crate) fn box_scene() -> Vec<Object> {
    vec![
        ground(20.0),
        boxed(Vec3::new(-2.0, 1.0, 0.0), Vec3::new(1.0, 2.0, 1.0), 0.0),
        boxed(Vec3::new(2.0, 0.5, -1.5), Vec3::new(2.0, 1.0, 2.0), 30.0),
        boxed(Vec3::new(0.0, 1.5, -4.0), Vec3::new(0.6, 3.0, 0.6), 0.0),
        boxed(Vec3::new(0.5, 2.5, 2.0), Vec3::new(1.5, 0.5, 1.5), 0.0),
        boxed(Vec3::new(-4.0, 0.25, 3.0), Vec3::splat(0.5), 15.0),
        boxed(Vec3::new(3.5, 0.75, 2.5), Vec3::new(0.5, 1.5, 3.0), -20.0),
    ]
}

pub(crate) fn box_scene_sun() -> Sun {
    Sun::from_angles(50f32.to_radians(), 0.6, Vec3::ONE, 1.0)
}

pub(crate) fn box_scene_camera() -> Camera {
    Camera::looking_at(Vec3::new(7.0, 8.0, 11.0), Vec3::new(0.0, 0.5, -0.5), 50f32.to_radians(), 1.0, 0.1, 100.0)
}

pub(crate) fn to_sun(sun: &Sun) -> Vec3 {
    -sun.direction.normalize()
}

/// The two views of the accuracy test: the whole scene, and a close-up of the tall box's base
/// and shadow (where the map's resolution shows).
pub(crate) fn accuracy_views() -> [(&'static str, Camera); 2] {
    let close =
        Camera::looking_at(Vec3::new(-1.0, 1.5, 3.0), Vec3::new(-2.4, 0.2, 0.7), 50f32.to_radians(), 1.0, 0.1, 100.0);
    [("overview", box_scene_camera()), ("close-up", close)]
}

/// Planes facing the sun, each seen by its own camera: the ground, a plane tilted to face the
/// sun, and a raised platform at the top of the light's depth range (where the depth format's
/// polygon-offset unit is smallest). The last field is the index of the plane under test,
/// which nothing shadows.
pub(crate) fn acne_cases() -> Vec<(&'static str, Vec<Object>, Sun, Vec3, usize)> {
    let zenith = Sun::new(Vec3::NEG_Y, Vec3::ONE, 1.0);
    let sun45 = |azimuth: f32| Sun::from_angles(45f32.to_radians(), azimuth, Vec3::ONE, 1.0);
    let tilted = Object { shape: Shape::Plane(20.0), model: Mat4::from_rotation_x(-45f32.to_radians()) };
    let platform = Object { shape: Shape::Plane(12.0), model: Mat4::from_translation(Vec3::Y * 2.0) };
    let (near, high) = (Vec3::new(0.0, 6.0, 10.0), Vec3::new(0.0, 9.0, 12.0));
    vec![
        ("ground, sun at the zenith", vec![ground(40.0)], zenith, near, 0),
        ("ground, sun at 45 degrees", vec![ground(40.0)], sun45(0.4), near, 0),
        ("plane tilted to face a 45 degree sun", vec![tilted], sun45(0.0), Vec3::new(2.0, 7.0, -8.0), 0),
        ("raised platform, sun at the zenith", vec![ground(40.0), platform], zenith, high, 1),
        ("raised platform, sun at 45 degrees", vec![ground(40.0), platform], sun45(0.4), high, 1),
    ]
}
