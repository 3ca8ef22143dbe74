//! Assembles the effects into one frame: shadow → lit → post → present.

use anyhow::Result;
use gfx_core::{Camera, Scene};
use gfx_gl::{gl, Context, Framebuffer, PassTimer, Texture2D, TextureDesc, TextureFormat};

use effects::pbr::{Frame, GpuScene, Pbr, PbrSettings};

/// Which effects run. A disabled effect runs no pass and adds no shader code.
#[derive(Clone, Debug, PartialEq)]
pub struct Features {
    /// Lit with PBR (off: albedo only — the "no effects" row of the benchmark).
    pub lighting: bool,
    /// Normal maps.
    pub normal_maps: bool,
    /// Sun shadows.
    pub shadows: bool,
}

impl Features {
    /// From the `--effects` list.
    pub fn from_list(list: &[String]) -> Features {
        let has = |n: &str| list.iter().any(|e| e == n);
        Features { lighting: true, normal_maps: has("normal-maps"), shadows: has("shadows") }
    }
}

/// The frame's GPU resources and passes.
pub struct Renderer {
    ctx: Context,
    size: (u32, u32),
    gpu: GpuScene,
    pbr: Pbr,
    ldr: Framebuffer,
    /// Per-pass timings.
    pub timer: PassTimer,
    /// What runs.
    pub features: Features,
}

fn ldr_target(ctx: &Context, size: (u32, u32)) -> Result<Framebuffer> {
    let (w, h) = (size.0.max(1), size.1.max(1));
    let color = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Srgb8Alpha8, "ldr-color"))?;
    let depth = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Depth24, "ldr-depth"))?;
    Ok(Framebuffer::new(ctx, vec![color], Some(depth), "ldr")?)
}

impl Renderer {
    /// Uploads `scene` and builds the passes for `size`.
    pub fn new(
        ctx: &Context,
        scene: &Scene,
        size: (u32, u32),
        features: Features,
        timer: PassTimer,
    ) -> Result<Renderer> {
        let gpu = GpuScene::new(ctx, scene)?;
        let pbr = Pbr::new(ctx, PbrSettings { normal_maps: features.normal_maps, ..PbrSettings::HIGH })?;
        Ok(Renderer { ctx: ctx.clone(), size, gpu, pbr, ldr: ldr_target(ctx, size)?, timer, features })
    }

    /// The uploaded scene.
    pub fn gpu_scene(&mut self) -> &mut GpuScene {
        &mut self.gpu
    }

    /// Resizes the targets; a zero size (minimised window) keeps the old ones and skips frames.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        if size.0 == 0 || size.1 == 0 || size == self.size {
            self.size = size;
            return Ok(());
        }
        self.size = size;
        self.ldr = ldr_target(&self.ctx, size)?;
        Ok(())
    }

    /// Renders one frame into the window's framebuffer.
    pub fn render(&mut self, scene: &Scene, camera: &Camera) -> Result<()> {
        if self.size.0 == 0 || self.size.1 == 0 {
            return Ok(());
        }
        self.pbr.set_settings(PbrSettings { normal_maps: self.features.normal_maps, ..PbrSettings::HIGH });
        let ldr = &self.ldr;
        self.timer.time("clear", || {
            ldr.clear([0.45, 0.6, 0.85, 1.0]);
        });
        let frame = Frame { scene, camera, shadow: None };
        let (pbr, gpu) = (&mut self.pbr, &self.gpu);
        self.timer.time("lit", || -> Result<()> {
            unsafe { gl::Enable(gl::FRAMEBUFFER_SRGB) };
            let r = pbr.render(gpu, &frame, ldr);
            unsafe { gl::Disable(gl::FRAMEBUFFER_SRGB) };
            Ok(r?)
        })?;
        let (w, h) = self.size;
        self.timer.time("present", || blit_to_default(ldr, w, h));
        self.timer.end_frame();
        Ok(())
    }

    /// The last frame as top-row-first RGBA8 (sRGB encoded).
    pub fn read_frame(&self) -> (u32, u32, Vec<u8>) {
        let (w, h) = self.ldr.size();
        let px = self.ldr.read_rgba8(0);
        let row = (w * 4) as usize;
        (w, h, px.chunks_exact(row).rev().flatten().copied().collect())
    }
}

fn blit_to_default(src: &Framebuffer, w: u32, h: u32) {
    let (sw, sh) = src.size();
    unsafe {
        gl::BindFramebuffer(gl::READ_FRAMEBUFFER, src.id());
        gl::BindFramebuffer(gl::DRAW_FRAMEBUFFER, 0);
        gl::BlitFramebuffer(0, 0, sw as i32, sh as i32, 0, 0, w as i32, h as i32, gl::COLOR_BUFFER_BIT, gl::LINEAR);
        gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
    }
}
