//! # Motion vectors for moving objects
//!
//! TAA reprojects every pixel with the camera's motion and the scene depth; an object that
//! moves by itself (the showcase's spinning cube) needs its own motion. [`MotionVectors`]
//! draws only the objects whose matrices changed since the previous frame into an RGBA16F
//! target (`rg = uv_prev - uv_curr`, unjittered; `a = 1` where written), depth-tested against
//! the scene's own depth so only their visible pixels are written; the chain takes it as
//! [`crate::post::PostInput::motion`]. A frame where nothing moved runs no pass and passes
//! `None`: a static scene pays nothing.
//!
//! References: B. Karis, "High Quality Temporal Supersampling" (SIGGRAPH 2014), on velocity
//! buffers for TAA.

use glam::Mat4;
use glfx_gl::{gl, Context, DebugGroup, Framebuffer, Shader, Texture2D, TextureFormat};

use crate::scene::GpuScene;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[("motion/motion.glsl", include_str!("motion.glsl"))];

/// The cameras of one frame.
#[derive(Clone, Copy, Debug)]
pub struct MotionCameras {
    /// This frame's world → clip matrix as rendered (with its TAA jitter).
    pub jittered: Mat4,
    /// This frame's, without the jitter.
    pub current: Mat4,
    /// The previous frame's, without its jitter.
    pub previous: Mat4,
}

/// The motion-vector pass and its target.
pub struct MotionVectors {
    ctx: Context,
    size: (u32, u32),
    shader: Shader,
    /// The colour target over the scene depth, by the depth texture's name.
    target: Option<(u32, Framebuffer)>,
}

impl MotionVectors {
    /// Builds the program; the target is made on the first frame with motion.
    pub fn new(ctx: &Context, size: (u32, u32)) -> Result<MotionVectors> {
        let _state = ctx.guard();
        let shader = crate::shader(ctx, "motion/motion.glsl", &[("NAIVE_DRAW", String::new())])?;
        Ok(MotionVectors { ctx: ctx.clone(), size, shader, target: None })
    }

    /// Follows the scene's size (the target is remade on the next frame with motion).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.target = None;
        Ok(())
    }

    /// Draws the motion of the scene items in `moved` (each with the model matrix it had last
    /// frame) over `depth` (the scene's depth of this pass's size). Returns the motion texture,
    /// or `None` when nothing moved (no pass).
    pub fn render(
        &mut self,
        gpu: &GpuScene,
        depth: &Texture2D,
        cameras: &MotionCameras,
        moved: &[(usize, Mat4)],
    ) -> Result<Option<&Texture2D>> {
        let _state = self.ctx.guard();
        let (w, h) = self.size;
        if w == 0 || h == 0 || depth.size() != self.size || moved.is_empty() {
            return Ok(None);
        }
        if self.target.as_ref().is_none_or(|(id, _)| *id != depth.id()) {
            let color = Texture2D::new(&self.ctx, &glfx_gl::TextureDesc::target(w, h, TextureFormat::Rgba16f, "motion"))?;
            let view = Texture2D::borrowed(&self.ctx, depth.id(), w, h, depth.desc().format)?;
            self.target = Some((depth.id(), Framebuffer::new(&self.ctx, vec![color], Some(view), "motion")?));
        }
        let fb = &self.target.as_ref().expect("made above").1;
        let _group = DebugGroup::new("motion");
        fb.bind();
        unsafe {
            gl::ClearBufferfv(gl::COLOR, 0, [0.0f32; 4].as_ptr());
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LEQUAL);
            gl::DepthMask(gl::FALSE);
            // Pulled toward the camera so the object's own surface passes against the depth
            // the lit pass wrote for it, whatever the rounding of a different program.
            gl::Enable(gl::POLYGON_OFFSET_FILL);
            gl::PolygonOffset(-1.0, -4.0);
        }
        let p = self.shader.bind();
        p.set_mat4("u_jittered_view_projection", &cameras.jittered);
        p.set_mat4("u_view_projection", &cameras.current);
        p.set_mat4("u_prev_view_projection", &cameras.previous);
        gpu.draw_items(&p, |item| match moved.iter().find(|(i, _)| *i == item) {
            Some((_, m)) => {
                p.set_mat4("u_prev_model", m);
                true
            }
            None => false,
        });
        Ok(self.texture())
    }

    /// The motion of the last frame that had any.
    pub fn texture(&self) -> Option<&Texture2D> {
        self.target.as_ref().map(|(_, fb)| fb.color(0))
    }
}
