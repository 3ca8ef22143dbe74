//! Accumulated renders, the truth for the camera effects: the lit pass rendered again and again
//! into one RGBA32F + depth target (the camera and the objects moved between renders by the
//! caller: over a lens's aperture for depth of field, over a shutter for motion blur), averaged
//! in linear light; the error measure the camera effects report; and a strip of frames for the
//! docs.

use std::path::Path;

use glam::Vec3;
use glfx_core::{Camera, Scene};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};

/// The lit pass (PBR, high, no shadow map, no sky: black where nothing is) into one target.
pub struct LitFrames {
    /// The scene on the GPU (its transforms follow each [`LitFrames::render`]).
    pub gpu: GpuScene,
    pbr: Pbr,
    /// The target: RGBA32F colour and a `Depth24` depth, of the size given to `new`.
    pub fb: Framebuffer,
    size: (u32, u32),
}

impl LitFrames {
    /// A `w` × `h` target for `scene` (its meshes and materials; the transforms may change).
    pub fn new(ctx: &Context, scene: &Scene, w: u32, h: u32) -> LitFrames {
        let color =
            Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba32f, "accumulate-color")).unwrap();
        let depth =
            Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Depth24, "accumulate-depth")).unwrap();
        let fb = Framebuffer::new(ctx, vec![color], Some(depth), "accumulate").unwrap();
        let gpu = GpuScene::new(ctx, scene).unwrap();
        LitFrames { gpu, pbr: Pbr::new(ctx, PbrSettings::HIGH).unwrap(), fb, size: (w, h) }
    }

    /// Renders `scene` (its transforms now) from `camera`; the linear colour, bottom row first.
    /// The target keeps the frame and its depth.
    pub fn render(&mut self, scene: &Scene, camera: &Camera) -> Vec<Vec3> {
        self.gpu.update_transforms(scene);
        self.fb.clear([0.0; 4]);
        self.pbr.render(&self.gpu, &Frame::new(scene, camera, None), &self.fb).unwrap();
        self.fb.read_rgba_f32(0).chunks(4).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
    }

    /// The mean of the renders of each `(scene, camera)`.
    pub fn average<'a>(&mut self, views: impl IntoIterator<Item = (&'a Scene, Camera)>) -> Vec<Vec3> {
        let mut sum = vec![Vec3::ZERO; (self.size.0 * self.size.1) as usize];
        let mut n = 0;
        for (scene, camera) in views {
            for (s, v) in sum.iter_mut().zip(self.render(scene, &camera)) {
                *s += v;
            }
            n += 1;
        }
        sum.iter().map(|s| *s / n.max(1) as f32).collect()
    }
}

/// The mean absolute error over `pixels` (summed over RGB), relative to the truth's mean there.
pub fn relative_error(got: &[Vec3], truth: &[Vec3], pixels: &[usize]) -> f32 {
    let e: f32 = pixels.iter().map(|&i| (got[i] - truth[i]).abs().element_sum()).sum();
    let t: f32 = pixels.iter().map(|&i| truth[i].element_sum()).sum();
    e / t.max(1e-9)
}

/// Writes `images` (each `w` × `h`, linear, bottom row first) side by side as a PNG, through
/// `x / (1 + x)` and a 2.2 gamma, at twice the size (nearest).
pub fn strip(images: &[&[Vec3]], w: u32, h: u32, path: &Path) {
    let mut img = image::RgbImage::new(2 * w * images.len() as u32, 2 * h);
    let encode = |v: f32| ((v.max(0.0) / (1.0 + v.max(0.0))).powf(1.0 / 2.2) * 255.0) as u8;
    for (k, im) in images.iter().enumerate() {
        for y in 0..2 * h {
            for x in 0..2 * w {
                let c = im[((h - 1 - y / 2) * w + x / 2) as usize];
                img.put_pixel(2 * k as u32 * w + x, y, image::Rgb([encode(c.x), encode(c.y), encode(c.z)]));
            }
        }
    }
    img.save(path).unwrap();
}
