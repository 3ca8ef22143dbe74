//! Framebuffer objects that own their attachments.

use gl::types::{GLenum, GLuint};

use crate::context::Context;
use crate::debug;
use crate::error::{GlError, Result};
use crate::texture::{Texture2D, TextureDesc, TextureFormat};

/// A framebuffer object with its colour and depth textures. Completeness is checked on
/// creation; the FBO and its textures are deleted on drop.
pub struct Framebuffer {
    ctx: Context,
    id: GLuint,
    colors: Vec<Texture2D>,
    depth: Option<Texture2D>,
    size: (u32, u32),
    label: String,
}

impl Framebuffer {
    /// Creates an FBO with `colors` on `GL_COLOR_ATTACHMENT0..` and an optional depth texture.
    /// All attachments must have the same size. An incomplete framebuffer is an error.
    pub fn new(ctx: &Context, colors: Vec<Texture2D>, depth: Option<Texture2D>, label: &str) -> Result<Framebuffer> {
        let size = colors.first().or(depth.as_ref()).map(|t| t.size()).ok_or_else(|| GlError::Invalid {
            what: format!("framebuffer '{label}'"),
            message: "no attachments".into(),
        })?;
        if colors.iter().chain(depth.iter()).any(|t| t.size() != size) {
            return Err(GlError::Invalid {
                what: format!("framebuffer '{label}'"),
                message: "attachment sizes differ".into(),
            });
        }
        let mut id = 0;
        unsafe {
            gl::GenFramebuffers(1, &mut id);
            gl::BindFramebuffer(gl::FRAMEBUFFER, id);
        }
        ctx.track(1);
        debug::label(gl::FRAMEBUFFER, id, label);
        let fb = Framebuffer { ctx: ctx.clone(), id, colors, depth, size, label: label.into() };
        unsafe {
            for (i, c) in fb.colors.iter().enumerate() {
                gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0 + i as u32, gl::TEXTURE_2D, c.id(), 0);
            }
            if let Some(d) = &fb.depth {
                gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::DEPTH_ATTACHMENT, gl::TEXTURE_2D, d.id(), 0);
            }
            let bufs: Vec<GLenum> = (0..fb.colors.len() as u32).map(|i| gl::COLOR_ATTACHMENT0 + i).collect();
            if bufs.is_empty() {
                gl::DrawBuffer(gl::NONE);
                gl::ReadBuffer(gl::NONE);
            } else {
                gl::DrawBuffers(bufs.len() as i32, bufs.as_ptr());
            }
            let status = gl::CheckFramebufferStatus(gl::FRAMEBUFFER);
            gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
            if status != gl::FRAMEBUFFER_COMPLETE {
                return Err(GlError::IncompleteFramebuffer { label: label.into(), status: status_name(status) });
            }
        }
        Ok(fb)
    }

    /// An FBO with one single-level, linear, clamped colour texture of `format` (labelled
    /// `label` too) and no depth: the usual post-processing target.
    pub fn color_target(
        ctx: &Context,
        width: u32,
        height: u32,
        format: TextureFormat,
        label: &str,
    ) -> Result<Framebuffer> {
        let tex = Texture2D::new(ctx, &TextureDesc::target(width, height, format, label))?;
        Framebuffer::new(ctx, vec![tex], None, label)
    }

    /// Binds for drawing and sets the viewport to the full size.
    pub fn bind(&self) {
        unsafe {
            gl::BindFramebuffer(gl::FRAMEBUFFER, self.id);
            gl::Viewport(0, 0, self.size.0 as i32, self.size.1 as i32);
        }
    }

    /// Binds the window's framebuffer with a `width` x `height` viewport.
    pub fn bind_default(width: u32, height: u32) {
        unsafe {
            gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
            gl::Viewport(0, 0, width as i32, height as i32);
        }
    }

    /// Binds and clears colour attachments to `color` and depth to 1.
    pub fn clear(&self, color: [f32; 4]) {
        self.bind();
        unsafe {
            gl::ClearColor(color[0], color[1], color[2], color[3]);
            gl::ClearDepth(1.0);
            gl::DepthMask(gl::TRUE);
            gl::ColorMask(gl::TRUE, gl::TRUE, gl::TRUE, gl::TRUE);
            gl::Clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
        }
    }

    /// Colour attachment `i`.
    pub fn color(&self, i: usize) -> &Texture2D {
        &self.colors[i]
    }

    /// Number of colour attachments.
    pub fn color_count(&self) -> usize {
        self.colors.len()
    }

    /// The depth attachment.
    pub fn depth(&self) -> Option<&Texture2D> {
        self.depth.as_ref()
    }

    /// Width and height.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The label given at creation.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The GL name.
    pub fn id(&self) -> GLuint {
        self.id
    }

    /// Reads colour attachment `i` as RGBA floats, bottom row first.
    pub fn read_rgba_f32(&self, i: usize) -> Vec<f32> {
        let (w, h) = self.size;
        let mut out = vec![0f32; (w * h * 4) as usize];
        self.read(i, gl::FLOAT, out.as_mut_ptr() as *mut _);
        out
    }

    /// Reads colour attachment `i` as RGBA8, bottom row first.
    pub fn read_rgba8(&self, i: usize) -> Vec<u8> {
        let (w, h) = self.size;
        let mut out = vec![0u8; (w * h * 4) as usize];
        self.read(i, gl::UNSIGNED_BYTE, out.as_mut_ptr() as *mut _);
        out
    }

    fn read(&self, i: usize, ty: GLenum, ptr: *mut std::ffi::c_void) {
        let (w, h) = self.size;
        unsafe {
            gl::BindFramebuffer(gl::READ_FRAMEBUFFER, self.id);
            gl::ReadBuffer(gl::COLOR_ATTACHMENT0 + i as u32);
            gl::PixelStorei(gl::PACK_ALIGNMENT, 1);
            gl::ReadPixels(0, 0, w as i32, h as i32, gl::RGBA, ty, ptr);
            gl::BindFramebuffer(gl::READ_FRAMEBUFFER, 0);
        }
    }

    /// The context.
    pub fn context(&self) -> &Context {
        &self.ctx
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        unsafe { gl::DeleteFramebuffers(1, &self.id) };
        self.ctx.track(-1);
    }
}

fn status_name(s: GLenum) -> String {
    match s {
        gl::FRAMEBUFFER_UNDEFINED => "GL_FRAMEBUFFER_UNDEFINED".into(),
        gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT => "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT".into(),
        gl::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT => "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT".into(),
        gl::FRAMEBUFFER_UNSUPPORTED => "GL_FRAMEBUFFER_UNSUPPORTED".into(),
        gl::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE => "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE".into(),
        other => format!("0x{other:04x}"),
    }
}
