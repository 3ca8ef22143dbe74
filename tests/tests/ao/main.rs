//! GTAO (`glfx_effects::ao`) against a ray-traced reference of the same definition, and its
//! guards at the extremes.

mod extremes;
mod lit;
mod reference;
mod scene;

use glam::{Mat4, Vec4};
use glfx_effects::ao::{Ao, AoInput, AoSettings};
use glfx_effects::post::SceneDepth;
use glfx_gl::{Context, Texture2D, TextureFormat};
use glfx_tests::quad::target;

/// A perspective projection (60° vertical, near 0.1, far 100), or its reverse-Z form for a
/// depth written with `GL_ZERO_TO_ONE` (near at 1, far at 0).
pub fn projection(aspect: f32, reversed: bool) -> Mat4 {
    let (f, near, far) = (1.0 / 30f32.to_radians().tan(), 0.1f32, 100.0f32);
    let (z, w) = if reversed {
        (near / (far - near), far * near / (far - near))
    } else {
        ((far + near) / (near - far), 2.0 * far * near / (near - far))
    };
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, z, -1.0),
        Vec4::new(0.0, 0.0, w, 0.0),
    )
}

/// The AO of `depth` with `settings`, read back (bottom row first, one value a pixel).
pub fn ao_of(
    ctx: &Context,
    size: (u32, u32),
    settings: AoSettings,
    depth: SceneDepth,
    projection: Mat4,
    normals: Option<&Texture2D>,
) -> Vec<f32> {
    let mut ao = Ao::new(ctx, size, settings).unwrap();
    let out = target(ctx, size.0, size.1, TextureFormat::Rgba16f);
    ao.apply(&AoInput { depth, projection, normals }, &out).unwrap();
    out.color(0).read_rgba_f32(0).chunks(4).map(|p| p[0]).collect()
}

/// The scene's view matrix (right-handed look-at, +Y up), as the reference's camera.
pub fn scene_view(s: &glfx_tests::ao_reference::AoScene) -> Mat4 {
    glam::camera::rh::view::look_at_mat4(s.eye, s.target, glam::Vec3::Y)
}

/// The scene's projection for `aspect`: GL's default depth, or reverse-Z with `GL_ZERO_TO_ONE`
/// (near at 1, far at 0) for the same frustum.
pub fn scene_projection(s: &glfx_tests::ao_reference::AoScene, aspect: f32, reversed: bool) -> Mat4 {
    let (f, n, far) = (1.0 / (s.fov_y_radians * 0.5).tan(), s.near, s.far);
    let (z, w) = if reversed {
        (n / (far - n), far * n / (far - n))
    } else {
        ((far + n) / (n - far), 2.0 * far * n / (n - far))
    };
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, z, -1.0),
        Vec4::new(0.0, 0.0, w, 0.0),
    )
}
