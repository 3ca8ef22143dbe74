//! 2-D textures: colour, float, sRGB and depth formats, with mips.

use crate::gl;
use std::path::Path;

use gl::types::{GLenum, GLuint};

use crate::context::Context;
use crate::debug;
use crate::error::{GlError, Result};
use crate::state::Kind;

/// Internal formats glfx uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureFormat {
    /// `GL_RGBA8`, linear 8-bit (normal, roughness, metallic maps).
    Rgba8,
    /// `GL_SRGB8_ALPHA8`: decoded to linear by the sampler (albedo maps).
    Srgb8Alpha8,
    /// `GL_R8`.
    R8,
    /// `GL_RG8`.
    Rg8,
    /// `GL_RGBA16F`: the HDR target.
    Rgba16f,
    /// `GL_RGBA32F`: references and readbacks.
    Rgba32f,
    /// `GL_R11F_G11F_B10F`: the low-preset HDR target.
    R11g11b10f,
    /// `GL_R16F`.
    R16f,
    /// `GL_R32F`.
    R32f,
    /// `GL_RG16F`.
    Rg16f,
    /// `GL_RG32F`.
    Rg32f,
    /// `GL_DEPTH_COMPONENT24`.
    Depth24,
    /// `GL_DEPTH_COMPONENT32F`: shadow maps.
    Depth32f,
}

impl TextureFormat {
    /// `(internal format, pixel format, pixel type)` for storage and transfers.
    pub fn gl(self) -> (GLenum, GLenum, GLenum) {
        use TextureFormat::*;
        match self {
            Rgba8 => (gl::RGBA8, gl::RGBA, gl::UNSIGNED_BYTE),
            Srgb8Alpha8 => (gl::SRGB8_ALPHA8, gl::RGBA, gl::UNSIGNED_BYTE),
            R8 => (gl::R8, gl::RED, gl::UNSIGNED_BYTE),
            Rg8 => (gl::RG8, gl::RG, gl::UNSIGNED_BYTE),
            Rgba16f => (gl::RGBA16F, gl::RGBA, gl::FLOAT),
            Rgba32f => (gl::RGBA32F, gl::RGBA, gl::FLOAT),
            R11g11b10f => (gl::R11F_G11F_B10F, gl::RGB, gl::FLOAT),
            R16f => (gl::R16F, gl::RED, gl::FLOAT),
            R32f => (gl::R32F, gl::RED, gl::FLOAT),
            Rg16f => (gl::RG16F, gl::RG, gl::FLOAT),
            Rg32f => (gl::RG32F, gl::RG, gl::FLOAT),
            Depth24 => (gl::DEPTH_COMPONENT24, gl::DEPTH_COMPONENT, gl::FLOAT),
            Depth32f => (gl::DEPTH_COMPONENT32F, gl::DEPTH_COMPONENT, gl::FLOAT),
        }
    }

    /// The format whose internal format is `internal`, if glfx knows it.
    pub fn from_gl(internal: GLenum) -> Option<TextureFormat> {
        use TextureFormat::*;
        [Rgba8, Srgb8Alpha8, R8, Rg8, Rgba16f, Rgba32f, R11g11b10f, R16f, R32f, Rg16f, Rg32f, Depth24, Depth32f]
            .into_iter()
            .find(|f| f.gl().0 == internal)
    }

    /// True for depth formats.
    pub fn is_depth(self) -> bool {
        matches!(self, TextureFormat::Depth24 | TextureFormat::Depth32f)
    }
}

/// Minification/magnification filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    /// `GL_NEAREST` (and nearest mip).
    Nearest,
    /// `GL_LINEAR` (trilinear when the texture has mips).
    Linear,
}

/// Wrap mode on both axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrap {
    /// `GL_REPEAT`.
    Repeat,
    /// `GL_CLAMP_TO_EDGE`.
    Clamp,
    /// `GL_CLAMP_TO_BORDER` with a border of 1.0 (lit outside a shadow map).
    BorderOne,
}

/// A texture's description.
#[derive(Clone, Debug)]
pub struct TextureDesc {
    /// Width in pixels, at least 1.
    pub width: u32,
    /// Height in pixels, at least 1.
    pub height: u32,
    /// Storage format.
    pub format: TextureFormat,
    /// Number of mip levels; 0 means the full chain.
    pub mip_levels: u32,
    /// Filter.
    pub filter: Filter,
    /// Wrap mode.
    pub wrap: Wrap,
    /// Debug label.
    pub label: String,
}

impl TextureDesc {
    /// A single-level, linear, clamped render target.
    pub fn target(width: u32, height: u32, format: TextureFormat, label: &str) -> TextureDesc {
        TextureDesc {
            width,
            height,
            format,
            mip_levels: 1,
            filter: Filter::Linear,
            wrap: Wrap::Clamp,
            label: label.into(),
        }
    }
}

/// Full mip chain length for a size.
pub fn mip_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// A 2-D texture. Either owned (immutable storage from `glTexStorage2D`, deleted on drop) or
/// borrowed from a host ([`Texture2D::borrowed`]: the host's name, never deleted by glfx).
pub struct Texture2D {
    ctx: Context,
    id: GLuint,
    desc: TextureDesc,
    owned: bool,
    /// Samples per texel: 1, or 2..=8 for a `GL_TEXTURE_2D_MULTISAMPLE` ([`Texture2D::multisample`]).
    samples: u32,
}

/// A linear, clamped, non-mipmapped sampler for borrowed textures, so that whatever filter or
/// mip state the host gave its texture, glfx samples level 0 the way it samples its own targets.
#[derive(Default)]
struct BorrowedSampler(GLuint);

impl BorrowedSampler {
    fn get(&mut self) -> GLuint {
        if self.0 == 0 {
            unsafe {
                gl::GenSamplers(1, &mut self.0);
                gl::SamplerParameteri(self.0, gl::TEXTURE_MIN_FILTER, gl::LINEAR as i32);
                gl::SamplerParameteri(self.0, gl::TEXTURE_MAG_FILTER, gl::LINEAR as i32);
                gl::SamplerParameteri(self.0, gl::TEXTURE_WRAP_S, gl::CLAMP_TO_EDGE as i32);
                gl::SamplerParameteri(self.0, gl::TEXTURE_WRAP_T, gl::CLAMP_TO_EDGE as i32);
                gl::SamplerParameteri(self.0, gl::TEXTURE_COMPARE_MODE, gl::NONE as i32);
            }
        }
        self.0
    }
}

impl Drop for BorrowedSampler {
    fn drop(&mut self) {
        if self.0 != 0 {
            unsafe { gl::DeleteSamplers(1, &self.0) };
        }
    }
}

impl Texture2D {
    /// Allocates storage.
    pub fn new(ctx: &Context, desc: &TextureDesc) -> Result<Texture2D> {
        if desc.width == 0 || desc.height == 0 || desc.width > 16384 || desc.height > 16384 {
            return Err(GlError::Invalid {
                what: format!("texture '{}'", desc.label),
                message: format!("size {}x{} outside 1..=16384", desc.width, desc.height),
            });
        }
        let full = mip_count(desc.width, desc.height);
        let levels = if desc.mip_levels == 0 { full } else { desc.mip_levels.min(full) };
        let mut id = 0;
        let (internal, _, _) = desc.format.gl();
        unsafe {
            gl::GenTextures(1, &mut id);
            gl::BindTexture(gl::TEXTURE_2D, id);
            gl::TexStorage2D(gl::TEXTURE_2D, levels as i32, internal, desc.width as i32, desc.height as i32);
        }
        debug::label(gl::TEXTURE, id, &desc.label);
        ctx.track(1);
        let desc = TextureDesc { mip_levels: levels, ..desc.clone() };
        let t = Texture2D { ctx: ctx.clone(), id, desc, owned: true, samples: 1 };
        t.apply_sampling();
        Ok(t)
    }

    /// A multisampled render target (`GL_TEXTURE_2D_MULTISAMPLE`, fixed sample locations) of
    /// `samples` samples a texel: attach it to a [`crate::Framebuffer`], resolve it with
    /// `glBlitFramebuffer` or read it as a `sampler2DMS` ([`Texture2D::bind`] binds it to the
    /// multisample target). It has no mips, no sampler state and no CPU upload or read-back.
    /// A sample count the driver does not allow for `format` is an error naming the limit.
    pub fn multisample(
        ctx: &Context,
        width: u32,
        height: u32,
        format: TextureFormat,
        samples: u32,
        label: &str,
    ) -> Result<Texture2D> {
        let what = format!("multisample texture '{label}'");
        let desc = TextureDesc { mip_levels: 1, ..TextureDesc::target(width, height, format, label) };
        if width == 0 || height == 0 || width > 16384 || height > 16384 {
            return Err(GlError::Invalid { what, message: format!("size {width}x{height} outside 1..=16384") });
        }
        let depth = matches!(format, TextureFormat::Depth24 | TextureFormat::Depth32f);
        let (limit_name, limit) = if depth {
            ("GL_MAX_DEPTH_TEXTURE_SAMPLES", gl::MAX_DEPTH_TEXTURE_SAMPLES)
        } else {
            ("GL_MAX_COLOR_TEXTURE_SAMPLES", gl::MAX_COLOR_TEXTURE_SAMPLES)
        };
        let mut max = 0;
        unsafe { gl::GetIntegerv(limit, &mut max) };
        if !(2..=8).contains(&samples) || samples as i32 > max {
            return Err(GlError::Invalid {
                what,
                message: format!("{samples} samples: the driver allows 2 to {max} ({limit_name})"),
            });
        }
        let _guard = ctx.guard();
        let mut id = 0;
        let (internal, _, _) = format.gl();
        unsafe {
            gl::GenTextures(1, &mut id);
            gl::BindTexture(gl::TEXTURE_2D_MULTISAMPLE, id);
            gl::TexStorage2DMultisample(
                gl::TEXTURE_2D_MULTISAMPLE,
                samples as i32,
                internal,
                width as i32,
                height as i32,
                gl::TRUE,
            );
        }
        // The driver may give more samples than asked (llvmpipe makes 4 of 2).
        let mut actual = samples as i32;
        unsafe { gl::GetTexLevelParameteriv(gl::TEXTURE_2D_MULTISAMPLE, 0, gl::TEXTURE_SAMPLES, &mut actual) };
        let samples = (actual.max(samples as i32)) as u32;
        debug::label(gl::TEXTURE, id, label);
        ctx.track(1);
        Ok(Texture2D { ctx: ctx.clone(), id, desc, owned: true, samples })
    }

    /// Samples per texel (1 for an ordinary texture; for a multisample one, what the driver
    /// allocated, which may exceed the count asked for).
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// The GL target: `GL_TEXTURE_2D`, or `GL_TEXTURE_2D_MULTISAMPLE` for a multisample one.
    pub fn gl_target(&self) -> gl::types::GLenum {
        if self.samples > 1 {
            gl::TEXTURE_2D_MULTISAMPLE
        } else {
            gl::TEXTURE_2D
        }
    }

    /// Wraps a 2-D texture the host owns: GL name `id`, level 0 of `width` x `height` in
    /// `format`. Dropping the result deletes nothing. glfx samples it through its own linear,
    /// clamped sampler object, so the host's filter and wrap state neither matter nor change.
    ///
    /// Checked here, each with an error that names the texture and the cause: a name that is
    /// not a live texture (0, deleted, never created), one that is not a `GL_TEXTURE_2D`, no
    /// storage, and a size or internal format other than the ones given. The host's bindings
    /// are left as they were.
    pub fn borrowed(ctx: &Context, id: GLuint, width: u32, height: u32, format: TextureFormat) -> Result<Texture2D> {
        let what = format!("borrowed texture {id}");
        let fail = |message: String| Err(GlError::Invalid { what: what.clone(), message });
        if id == 0 || unsafe { gl::IsTexture(id) } != gl::TRUE {
            return fail("not a live texture name (0, deleted, or never created)".into());
        }
        let _guard = ctx.guard();
        let (w, h, internal) = unsafe {
            gl::BindTexture(gl::TEXTURE_2D, 0);
            ctx.debug().muted(|| gl::BindTexture(gl::TEXTURE_2D, id));
            let mut bound = 0;
            gl::GetIntegerv(gl::TEXTURE_BINDING_2D, &mut bound);
            if bound as GLuint != id {
                return fail("not a GL_TEXTURE_2D (a texture of another target)".into());
            }
            let (mut w, mut h, mut f) = (0, 0, 0);
            gl::GetTexLevelParameteriv(gl::TEXTURE_2D, 0, gl::TEXTURE_WIDTH, &mut w);
            gl::GetTexLevelParameteriv(gl::TEXTURE_2D, 0, gl::TEXTURE_HEIGHT, &mut h);
            gl::GetTexLevelParameteriv(gl::TEXTURE_2D, 0, gl::TEXTURE_INTERNAL_FORMAT, &mut f);
            (w as u32, h as u32, f as GLenum)
        };
        if w == 0 || h == 0 {
            return fail("has no storage at level 0".into());
        }
        if (w, h) != (width, height) {
            return fail(format!("is {w}x{h}, expected {width}x{height}"));
        }
        if internal != format.gl().0 {
            let found = TextureFormat::from_gl(internal).map_or(format!("0x{internal:04x}"), |f| format!("{f:?}"));
            return fail(format!("has internal format {found}, expected {format:?}"));
        }
        let desc = TextureDesc { mip_levels: 1, ..TextureDesc::target(w, h, format, &what) };
        Ok(Texture2D { ctx: ctx.clone(), id, desc, owned: false, samples: 1 })
    }

    /// A non-owning handle describing mip `level` (its size, one level) of this texture, for
    /// [`crate::Framebuffer::mip_level`].
    pub(crate) fn level_view(&self, level: u32) -> Texture2D {
        let (w, h) = self.level_size(level);
        let desc = TextureDesc { width: w, height: h, mip_levels: 1, ..self.desc.clone() };
        Texture2D { ctx: self.ctx.clone(), id: self.id, desc, owned: false, samples: self.samples }
    }

    /// True for a texture glfx allocated (and deletes); false for a borrowed one.
    pub fn is_owned(&self) -> bool {
        self.owned
    }

    fn apply_sampling(&self) {
        let d = &self.desc;
        let mips = d.mip_levels > 1;
        let (min, mag) = match (d.filter, mips) {
            (Filter::Nearest, false) => (gl::NEAREST, gl::NEAREST),
            (Filter::Nearest, true) => (gl::NEAREST_MIPMAP_NEAREST, gl::NEAREST),
            (Filter::Linear, false) => (gl::LINEAR, gl::LINEAR),
            (Filter::Linear, true) => (gl::LINEAR_MIPMAP_LINEAR, gl::LINEAR),
        };
        let wrap = match d.wrap {
            Wrap::Repeat => gl::REPEAT,
            Wrap::Clamp => gl::CLAMP_TO_EDGE,
            Wrap::BorderOne => gl::CLAMP_TO_BORDER,
        };
        unsafe {
            gl::BindTexture(gl::TEXTURE_2D, self.id);
            gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, min as i32);
            gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, mag as i32);
            gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, wrap as i32);
            gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_WRAP_T, wrap as i32);
            gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_MAX_LEVEL, d.mip_levels as i32 - 1);
            if d.wrap == Wrap::BorderOne {
                gl::TexParameterfv(gl::TEXTURE_2D, gl::TEXTURE_BORDER_COLOR, [1.0f32; 4].as_ptr());
            }
        }
    }

    /// Creates a texture from RGBA8 pixels (row 0 = top of the image), with a full mip chain.
    pub fn from_rgba8(
        ctx: &Context,
        width: u32,
        height: u32,
        pixels: &[u8],
        srgb: bool,
        label: &str,
    ) -> Result<Texture2D> {
        if pixels.len() != (width * height * 4) as usize {
            return Err(GlError::Invalid {
                what: format!("texture '{label}'"),
                message: format!("{} bytes for {width}x{height} RGBA8", pixels.len()),
            });
        }
        let format = if srgb { TextureFormat::Srgb8Alpha8 } else { TextureFormat::Rgba8 };
        let desc = TextureDesc {
            width,
            height,
            format,
            mip_levels: 0,
            filter: Filter::Linear,
            wrap: Wrap::Repeat,
            label: label.into(),
        };
        let t = Texture2D::new(ctx, &desc)?;
        // GL's first row is the bottom one.
        let row = (width * 4) as usize;
        let flipped: Vec<u8> = pixels.chunks_exact(row).rev().flatten().copied().collect();
        t.upload_bytes(0, &flipped);
        t.generate_mips();
        Ok(t)
    }

    /// Loads a PNG or JPEG file.
    pub fn load(ctx: &Context, path: &Path, srgb: bool) -> Result<Texture2D> {
        // The same checked decode as the demo's (claimed size checked first, decoder limits).
        let img = glfx_core::texture_file::load_image(path)
            .map_err(|message| GlError::Image { path: path.display().to_string(), message })?;
        let label = path.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        Texture2D::from_rgba8(ctx, img.width, img.height, &img.pixels, srgb, &label)
    }

    /// Loads a file, or on failure warns (naming the file and cause) and returns a 1x1 texture
    /// of `fallback` (RGBA8).
    pub fn load_or_default(ctx: &Context, path: &Path, srgb: bool, fallback: [u8; 4]) -> Result<Texture2D> {
        match Texture2D::load(ctx, path, srgb) {
            Ok(t) => Ok(t),
            Err(e) => {
                eprintln!("warning: {e}; using a 1-pixel default {fallback:?}");
                Texture2D::from_rgba8(ctx, 1, 1, &fallback, srgb, "default")
            }
        }
    }

    /// Uploads tightly packed bytes for `level` in the format's pixel layout (bottom row first).
    /// A slice of the wrong length is refused with a warning (GL would read past its end).
    pub fn upload_bytes(&self, level: u32, bytes: &[u8]) {
        self.upload(level, gl::UNSIGNED_BYTE, 1, bytes.as_ptr() as *const _, bytes.len());
    }

    /// Uploads floats for `level` (bottom row first), as many channels as the format has.
    /// A slice of the wrong length is refused with a warning.
    pub fn upload_f32(&self, level: u32, data: &[f32]) {
        self.upload(level, gl::FLOAT, 4, data.as_ptr() as *const _, std::mem::size_of_val(data));
    }

    fn upload(&self, level: u32, ty: gl::types::GLenum, size: usize, ptr: *const std::ffi::c_void, bytes: usize) {
        if !self.single_sample("an upload") {
            return;
        }
        let (_, format, _) = self.desc.format.gl();
        let (w, h) = self.level_size(level);
        let channels = match format {
            gl::RED | gl::DEPTH_COMPONENT => 1,
            gl::RG => 2,
            gl::RGB => 3,
            _ => 4,
        };
        let expected = (w * h) as usize * channels * size;
        if bytes != expected || level >= self.desc.mip_levels {
            eprintln!(
                "warning: texture '{}': upload of {bytes} bytes to level {level} ({w}x{h}, {channels} channels) expected {expected}; skipped",
                self.desc.label
            );
            return;
        }
        unsafe {
            gl::BindTexture(gl::TEXTURE_2D, self.id);
            gl::PixelStorei(gl::UNPACK_ALIGNMENT, if size == 1 { 1 } else { 4 });
            gl::TexSubImage2D(gl::TEXTURE_2D, level as i32, 0, 0, w as i32, h as i32, format, ty, ptr);
        }
    }

    /// False, with a warning naming the texture, for a multisample one, which `what` (a CPU
    /// transfer or sampler state) cannot use.
    fn single_sample(&self, what: &str) -> bool {
        if self.samples > 1 {
            eprintln!(
                "warning: texture '{}' is multisampled ({} samples): {what} needs a single-sample texture; skipped",
                self.desc.label, self.samples
            );
        }
        self.samples <= 1
    }

    /// A single-sample copy of this multisample texture, by `glBlitFramebuffer`: colour
    /// samples averaged, depth from one sample. A single-sample texture is an error.
    pub fn resolve(&self) -> Result<Texture2D> {
        let d = &self.desc;
        if self.samples <= 1 {
            return Err(GlError::Invalid {
                what: format!("texture '{}'", d.label),
                message: "resolve of a single-sample texture".into(),
            });
        }
        let label = format!("{}-resolved", d.label);
        let t = Texture2D::new(
            &self.ctx,
            &TextureDesc { mip_levels: 1, ..TextureDesc::target(d.width, d.height, d.format, &label) },
        )?;
        let _guard = self.ctx.guard();
        let (attachment, mask) = if d.format.is_depth() {
            (gl::DEPTH_ATTACHMENT, gl::DEPTH_BUFFER_BIT)
        } else {
            (gl::COLOR_ATTACHMENT0, gl::COLOR_BUFFER_BIT)
        };
        let (w, h) = (d.width as i32, d.height as i32);
        let mut fbo = [0; 2];
        unsafe {
            gl::GenFramebuffers(2, fbo.as_mut_ptr());
            gl::BindFramebuffer(gl::READ_FRAMEBUFFER, fbo[0]);
            gl::FramebufferTexture2D(gl::READ_FRAMEBUFFER, attachment, gl::TEXTURE_2D_MULTISAMPLE, self.id, 0);
            gl::BindFramebuffer(gl::DRAW_FRAMEBUFFER, fbo[1]);
            gl::FramebufferTexture2D(gl::DRAW_FRAMEBUFFER, attachment, gl::TEXTURE_2D, t.id, 0);
            gl::BlitFramebuffer(0, 0, w, h, 0, 0, w, h, mask, gl::NEAREST);
            gl::DeleteFramebuffers(2, fbo.as_ptr());
        }
        Ok(t)
    }

    /// A multisample texture's resolve, or with a warning `None` where it failed.
    fn resolved_for_read(&self) -> Option<Texture2D> {
        self.resolve().map_err(|e| eprintln!("warning: {e}; read back as zeros")).ok()
    }

    /// Reads `level` back as RGBA floats (bottom row first). Depth formats give depth in R. A
    /// multisample texture is read through [`Texture2D::resolve`].
    pub fn read_rgba_f32(&self, level: u32) -> Vec<f32> {
        let (w, h) = self.level_size(level);
        if self.samples > 1 {
            let t = self.resolved_for_read();
            return t.map_or_else(|| vec![0.0; (w * h * 4) as usize], |t| t.read_rgba_f32(level));
        }
        let mut out = vec![0f32; (w * h * 4) as usize];
        let format = if self.desc.format.is_depth() { gl::DEPTH_COMPONENT } else { gl::RGBA };
        let mut tmp;
        let buf: &mut [f32] = if format == gl::DEPTH_COMPONENT {
            tmp = vec![0f32; (w * h) as usize];
            &mut tmp
        } else {
            &mut out
        };
        unsafe {
            gl::BindTexture(gl::TEXTURE_2D, self.id);
            gl::PixelStorei(gl::PACK_ALIGNMENT, 4);
            gl::GetTexImage(gl::TEXTURE_2D, level as i32, format, gl::FLOAT, buf.as_mut_ptr() as *mut _);
        }
        if format == gl::DEPTH_COMPONENT {
            let depth = buf.to_vec();
            for (i, d) in depth.iter().enumerate() {
                out[i * 4..i * 4 + 4].copy_from_slice(&[*d, *d, *d, 1.0]);
            }
        }
        out
    }

    /// Reads `level` back as RGBA8 (bottom row first); a multisample texture through
    /// [`Texture2D::resolve`].
    pub fn read_rgba8(&self, level: u32) -> Vec<u8> {
        let (w, h) = self.level_size(level);
        if self.samples > 1 {
            let t = self.resolved_for_read();
            return t.map_or_else(|| vec![0; (w * h * 4) as usize], |t| t.read_rgba8(level));
        }
        let mut out = vec![0u8; (w * h * 4) as usize];
        unsafe {
            gl::BindTexture(gl::TEXTURE_2D, self.id);
            gl::PixelStorei(gl::PACK_ALIGNMENT, 1);
            gl::GetTexImage(gl::TEXTURE_2D, level as i32, gl::RGBA, gl::UNSIGNED_BYTE, out.as_mut_ptr() as *mut _);
        }
        out
    }

    /// Regenerates levels 1.. from level 0.
    pub fn generate_mips(&self) {
        if self.desc.mip_levels > 1 {
            unsafe {
                gl::BindTexture(gl::TEXTURE_2D, self.id);
                gl::GenerateMipmap(gl::TEXTURE_2D);
            }
        }
    }

    /// Turns on depth comparison (`sampler2DShadow`, hardware 2x2 PCF with linear filtering).
    pub fn set_depth_compare(&self, on: bool) {
        if !self.single_sample("depth comparison") {
            return;
        }
        let mode = if on { gl::COMPARE_REF_TO_TEXTURE } else { gl::NONE };
        unsafe {
            gl::BindTexture(gl::TEXTURE_2D, self.id);
            gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_COMPARE_MODE, mode as i32);
            gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_COMPARE_FUNC, gl::LEQUAL as i32);
        }
    }

    /// Binds to texture unit `unit` (below [`crate::state::SAVED_UNITS`]). A borrowed texture
    /// also gets glfx's linear, clamped sampler on that unit; an owned one samples with its own
    /// state.
    pub fn bind(&self, unit: u32) {
        debug_assert!(unit < crate::state::SAVED_UNITS, "texture unit {unit} is not covered by the state guard");
        if self.samples > 1 {
            // The guard records unit 0's multisample binding only.
            debug_assert_eq!(unit, 0, "a multisample texture is bound on unit 0");
            unsafe {
                gl::ActiveTexture(gl::TEXTURE0 + unit);
                gl::BindTexture(gl::TEXTURE_2D_MULTISAMPLE, self.id);
            }
            return;
        }
        unsafe {
            gl::ActiveTexture(gl::TEXTURE0 + unit);
            gl::BindTexture(gl::TEXTURE_2D, self.id);
        }
        let sampler = if self.owned { 0 } else { self.ctx.extension::<BorrowedSampler>().borrow_mut().get() };
        self.ctx.state().bind_sampler(unit, sampler);
    }

    /// Size of mip `level`.
    pub fn level_size(&self, level: u32) -> (u32, u32) {
        ((self.desc.width >> level).max(1), (self.desc.height >> level).max(1))
    }

    /// Width and height of level 0.
    pub fn size(&self) -> (u32, u32) {
        (self.desc.width, self.desc.height)
    }

    /// The description (with the resolved mip count).
    pub fn desc(&self) -> &TextureDesc {
        &self.desc
    }

    /// The GL name.
    pub fn id(&self) -> GLuint {
        self.id
    }

    /// The context.
    pub fn context(&self) -> &Context {
        &self.ctx
    }
}

impl Drop for Texture2D {
    fn drop(&mut self) {
        if self.owned {
            self.ctx.state().forget(Kind::Texture, self.id);
            unsafe { gl::DeleteTextures(1, &self.id) };
            self.ctx.track(-1);
        }
    }
}
