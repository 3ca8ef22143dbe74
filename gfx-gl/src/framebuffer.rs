//! Framebuffer objects: owned ones with their attachments, and borrowed ones (a host's FBO name,
//! including a non-zero default framebuffer, with a viewport rectangle).

use crate::gl;
use gl::types::{GLenum, GLuint};

use crate::context::Context;
use crate::debug;
use crate::error::{GlError, Result};
use crate::state::Kind;
use crate::texture::{Texture2D, TextureDesc, TextureFormat};
use crate::texture_cube::TextureCube;

/// A framebuffer object with its colour and depth textures. Completeness is checked on
/// creation; the FBO is deleted on drop, and so are its textures unless they are borrowed.
/// A borrowed framebuffer ([`Framebuffer::borrowed`], [`Framebuffer::current`]) is a host's
/// name with a viewport rectangle; glfx draws into that rectangle and deletes nothing.
pub struct Framebuffer {
    ctx: Context,
    id: GLuint,
    colors: Vec<Texture2D>,
    depth: Option<Texture2D>,
    viewport: [i32; 4],
    label: String,
    owned: bool,
}

impl Framebuffer {
    /// Creates an FBO with `colors` on `GL_COLOR_ATTACHMENT0..` and an optional depth texture.
    /// All attachments must have the same size. An incomplete framebuffer is an error.
    pub fn new(ctx: &Context, colors: Vec<Texture2D>, depth: Option<Texture2D>, label: &str) -> Result<Framebuffer> {
        Framebuffer::attach(ctx, colors, depth, 0, label)
    }

    /// An FBO drawing into mip `level` of `texture`, its viewport that level's size (a mip
    /// chain built pass by pass, each level read from the one before). It does not own the
    /// texture: keep the texture as long as the framebuffer. `color(0)` is a non-owning view of
    /// the whole texture.
    pub fn mip_level(ctx: &Context, texture: &Texture2D, level: u32, label: &str) -> Result<Framebuffer> {
        if level >= texture.desc().mip_levels {
            return Err(GlError::Invalid {
                what: format!("framebuffer '{label}'"),
                message: format!("level {level} of a texture with {} levels", texture.desc().mip_levels),
            });
        }
        Framebuffer::attach(ctx, vec![texture.level_view(level)], None, level as i32, label)
    }

    /// An FBO drawing into face `face` (0..6, GL order) of mip `level` of `cube`, its viewport
    /// that level's size. It does not own the cube map (keep the cube as long as the
    /// framebuffer) and has no colour texture to hand out: `color_count()` is 0.
    pub fn cube_face(ctx: &Context, cube: &TextureCube, face: u32, level: u32, label: &str) -> Result<Framebuffer> {
        if face >= 6 || level >= cube.mip_levels() {
            return Err(GlError::Invalid {
                what: format!("framebuffer '{label}'"),
                message: format!("face {face}, level {level} of a cube map with {} levels", cube.mip_levels()),
            });
        }
        let _guard = ctx.guard();
        let n = cube.level_size(level) as i32;
        let fb = Framebuffer::generate(ctx, Vec::new(), None, [0, 0, n, n], label);
        unsafe {
            gl::FramebufferTexture2D(
                gl::FRAMEBUFFER,
                gl::COLOR_ATTACHMENT0,
                gl::TEXTURE_CUBE_MAP_POSITIVE_X + face,
                cube.id(),
                level as i32,
            );
            gl::DrawBuffer(gl::COLOR_ATTACHMENT0);
            let status = gl::CheckFramebufferStatus(gl::FRAMEBUFFER);
            if status != gl::FRAMEBUFFER_COMPLETE {
                return Err(GlError::IncompleteFramebuffer { label: label.into(), status: status_name(status) });
            }
        }
        Ok(fb)
    }

    /// A new, bound, labelled FBO owning `colors` and `depth` (not yet attached).
    fn generate(
        ctx: &Context,
        colors: Vec<Texture2D>,
        depth: Option<Texture2D>,
        viewport: [i32; 4],
        label: &str,
    ) -> Framebuffer {
        let mut id = 0;
        unsafe {
            gl::GenFramebuffers(1, &mut id);
            gl::BindFramebuffer(gl::FRAMEBUFFER, id);
        }
        ctx.track(1);
        debug::label(gl::FRAMEBUFFER, id, label);
        Framebuffer { ctx: ctx.clone(), id, colors, depth, viewport, label: label.into(), owned: true }
    }

    fn attach(
        ctx: &Context,
        colors: Vec<Texture2D>,
        depth: Option<Texture2D>,
        level: i32,
        label: &str,
    ) -> Result<Framebuffer> {
        let _guard = ctx.guard();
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
        let fb = Framebuffer::generate(ctx, colors, depth, [0, 0, size.0 as i32, size.1 as i32], label);
        unsafe {
            for (i, c) in fb.colors.iter().enumerate() {
                gl::FramebufferTexture2D(
                    gl::FRAMEBUFFER,
                    gl::COLOR_ATTACHMENT0 + i as u32,
                    c.gl_target(),
                    c.id(),
                    level,
                );
            }
            if let Some(d) = &fb.depth {
                gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::DEPTH_ATTACHMENT, d.gl_target(), d.id(), 0);
            }
            let bufs: Vec<GLenum> = (0..fb.colors.len() as u32).map(|i| gl::COLOR_ATTACHMENT0 + i).collect();
            if bufs.is_empty() {
                gl::DrawBuffer(gl::NONE);
                gl::ReadBuffer(gl::NONE);
            } else {
                gl::DrawBuffers(bufs.len() as i32, bufs.as_ptr());
            }
            let status = gl::CheckFramebufferStatus(gl::FRAMEBUFFER);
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

    /// Wraps a framebuffer the host owns: name `id` (0 is the default framebuffer; a toolkit's
    /// default one, Qt's for example, is any name) and the rectangle `[x, y, width, height]`
    /// glfx draws into. Dropping the result deletes nothing. A name that is not a framebuffer,
    /// an incomplete one, or an empty or negative rectangle is an error naming the cause.
    pub fn borrowed(ctx: &Context, id: GLuint, viewport: [i32; 4]) -> Result<Framebuffer> {
        let what = format!("borrowed framebuffer {id}");
        let fail = |message: String| Err(GlError::Invalid { what: what.clone(), message });
        if viewport[2] <= 0 || viewport[3] <= 0 || viewport[0] < 0 || viewport[1] < 0 {
            return fail(format!("viewport {viewport:?} is empty or negative"));
        }
        if id != 0 && unsafe { gl::IsFramebuffer(id) } != gl::TRUE {
            return fail("not a live framebuffer name (deleted, or never bound)".into());
        }
        let status = {
            let _guard = ctx.guard();
            unsafe {
                gl::BindFramebuffer(gl::DRAW_FRAMEBUFFER, id);
                gl::CheckFramebufferStatus(gl::DRAW_FRAMEBUFFER)
            }
        };
        if status != gl::FRAMEBUFFER_COMPLETE {
            return fail(format!("incomplete: {}", status_name(status)));
        }
        Ok(Framebuffer { ctx: ctx.clone(), id, colors: Vec::new(), depth: None, viewport, label: what, owned: false })
    }

    /// The framebuffer bound for drawing now, with the current viewport: what a host's paint
    /// callback hands over (an egui callback, a Qt `paintGL`).
    pub fn current(ctx: &Context) -> Result<Framebuffer> {
        let (mut id, mut vp) = (0, [0; 4]);
        unsafe {
            gl::GetIntegerv(gl::DRAW_FRAMEBUFFER_BINDING, &mut id);
            gl::GetIntegerv(gl::VIEWPORT, vp.as_mut_ptr());
        }
        Framebuffer::borrowed(ctx, id as GLuint, vp)
    }

    /// Binds for drawing and sets the viewport to the framebuffer's rectangle (the full size for
    /// an owned one).
    pub fn bind(&self) {
        let v = self.viewport;
        unsafe {
            gl::BindFramebuffer(gl::FRAMEBUFFER, self.id);
            gl::Viewport(v[0], v[1], v[2], v[3]);
        }
    }

    /// The rectangle `[x, y, width, height]` drawn into.
    pub fn viewport(&self) -> [i32; 4] {
        self.viewport
    }

    /// True for an FBO glfx created (and deletes); false for a borrowed one.
    pub fn is_owned(&self) -> bool {
        self.owned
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

    /// Colour attachment `i` of an owned framebuffer. Panics when there is none: a borrowed
    /// framebuffer has no attachments glfx knows of.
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

    /// Width and height (of the viewport rectangle for a borrowed framebuffer).
    pub fn size(&self) -> (u32, u32) {
        (self.viewport[2] as u32, self.viewport[3] as u32)
    }

    /// The label given at creation.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The GL name.
    pub fn id(&self) -> GLuint {
        self.id
    }

    /// Reads colour attachment `i` (the back buffer of framebuffer 0) inside the viewport
    /// rectangle as RGBA floats, bottom row first.
    pub fn read_rgba_f32(&self, i: usize) -> Vec<f32> {
        let (w, h) = self.size();
        let mut out = vec![0f32; (w * h * 4) as usize];
        self.read(i, gl::FLOAT, out.as_mut_ptr() as *mut _);
        out
    }

    /// Like [`Framebuffer::read_rgba_f32`], as RGBA8.
    pub fn read_rgba8(&self, i: usize) -> Vec<u8> {
        let (w, h) = self.size();
        let mut out = vec![0u8; (w * h * 4) as usize];
        self.read(i, gl::UNSIGNED_BYTE, out.as_mut_ptr() as *mut _);
        out
    }

    fn read(&self, i: usize, ty: GLenum, ptr: *mut std::ffi::c_void) {
        let _guard = self.ctx.guard();
        let v = self.viewport;
        let buffer = if self.id == 0 { gl::BACK } else { gl::COLOR_ATTACHMENT0 + i as u32 };
        unsafe {
            gl::BindFramebuffer(gl::READ_FRAMEBUFFER, self.id);
            // The read buffer is the framebuffer's own state: put the host's back.
            let mut was = 0;
            gl::GetIntegerv(gl::READ_BUFFER, &mut was);
            gl::ReadBuffer(buffer);
            gl::PixelStorei(gl::PACK_ALIGNMENT, 1);
            gl::ReadPixels(v[0], v[1], v[2], v[3], gl::RGBA, ty, ptr);
            gl::ReadBuffer(was as GLenum);
        }
    }

    /// The context.
    pub fn context(&self) -> &Context {
        &self.ctx
    }
}

impl Drop for Framebuffer {
    fn drop(&mut self) {
        if self.owned {
            self.ctx.state().forget(Kind::Framebuffer, self.id);
            unsafe { gl::DeleteFramebuffers(1, &self.id) };
            self.ctx.track(-1);
        }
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
