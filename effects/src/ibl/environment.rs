//! Environment cube maps to bake: from a function of direction (CPU), a constant, or an
//! equirectangular image (GPU). Each is RGBA16F with its full mip chain, values finite and
//! within fp16.

use glam::Vec3;
use glfx_core::HdrImage;
use glfx_gl::{Context, Filter, Framebuffer, Texture2D, TextureCube, TextureDesc, TextureFormat, Wrap};

use crate::common::FullscreenTriangle;
use crate::Result;

use super::sh::texel_direction;

fn finite_fp16(c: Vec3) -> Vec3 {
    let c = Vec3::select(c.cmpge(Vec3::ZERO), c, Vec3::ZERO); // NaN fails the test too
    c.min(Vec3::splat(glfx_core::brdf::FP16_MAX))
}

/// A `size`² cube whose texel centres hold `radiance(direction)` (unit directions), mips
/// generated.
pub fn from_fn(ctx: &Context, size: u32, label: &str, radiance: impl Fn(Vec3) -> Vec3) -> Result<TextureCube> {
    let cube = TextureCube::new(ctx, size, TextureFormat::Rgba16f, 0, label)?;
    for face in 0..6 {
        let mut data = Vec::with_capacity((size * size * 4) as usize);
        for j in 0..size {
            for i in 0..size {
                let c = finite_fp16(radiance(texel_direction(face, i, j, size)));
                data.extend([c.x, c.y, c.z, 1.0]);
            }
        }
        cube.upload_face_rgba_f32(face, 0, &data)?;
    }
    cube.generate_mips();
    Ok(cube)
}

/// A constant environment of `radiance` (the white furnace's).
pub fn uniform(ctx: &Context, radiance: Vec3) -> Result<TextureCube> {
    from_fn(ctx, 4, "env-uniform", |_| radiance)
}

/// The texture coordinates `equirect.glsl` reads direction `d` at: `u` is the azimuth from -Z
/// toward +X (0.5 at -Z), `v` the polar angle from +Y (row 0 of the image is the zenith).
pub fn equirect_uv(d: Vec3) -> (f32, f32) {
    let d = d.normalize_or(Vec3::Y);
    (0.5 + d.x.atan2(-d.z) / std::f32::consts::TAU, d.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI)
}

/// A `size`² cube from an equirectangular image (2:1, row 0 the zenith), resampled on the GPU
/// from the image's mip whose texels match a face texel; mips generated.
pub fn from_equirect(ctx: &Context, image: &HdrImage, size: u32) -> Result<TextureCube> {
    let _state = ctx.guard();
    let _g = glfx_gl::DebugGroup::new("ibl-equirect");
    let desc = TextureDesc {
        mip_levels: 0,
        filter: Filter::Linear,
        wrap: Wrap::Repeat,
        ..TextureDesc::target(image.width, image.height, TextureFormat::Rgba16f, "env-equirect")
    };
    let tex = Texture2D::new(ctx, &desc)?;
    let rgba: Vec<f32> = image.rgb.chunks_exact(3).flat_map(|c| [c[0], c[1], c[2], 1.0]).collect();
    tex.upload_f32(0, &rgba);
    tex.generate_mips();
    let cube = TextureCube::new(ctx, size, TextureFormat::Rgba16f, 0, "env-equirect-cube")?;
    let shader = crate::shader(ctx, "ibl/equirect.glsl", &[])?;
    let p = shader.bind();
    tex.bind(0);
    p.set_i32("u_equirect", 0);
    // A face texel spans 90° / size; an image texel 360° / width.
    p.set_f32("u_lod", (image.width as f32 / (4.0 * size as f32)).log2().max(0.0));
    p.set_f32("u_face_size", size as f32);
    let triangle = FullscreenTriangle::new(ctx);
    for face in 0..6 {
        let fb = Framebuffer::cube_face(ctx, &cube, face, 0, "env-equirect-face")?;
        p.set_i32("u_face", face as i32);
        triangle.draw_to(&fb);
    }
    cube.generate_mips();
    Ok(cube)
}

#[cfg(test)]
mod tests {
    use super::equirect_uv;
    use glam::Vec3;

    #[test]
    fn equirect_axes() {
        assert_eq!(equirect_uv(-Vec3::Z), (0.5, 0.5));
        assert!((equirect_uv(Vec3::X).0 - 0.75).abs() < 1e-6);
        assert_eq!(equirect_uv(Vec3::Y).1, 0.0);
        assert!((equirect_uv(-Vec3::Y).1 - 1.0).abs() < 1e-6);
    }
}
