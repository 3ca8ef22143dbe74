//! Cube map textures: environment maps and the image-based-lighting maps built from them.
//!
//! Faces follow GL's order and orientation (+X, -X, +Y, -Y, +Z, -Z; [`face_direction`] gives the
//! direction a face texel stands for). Sampling is seamless: the state guard's baseline turns
//! `GL_TEXTURE_CUBE_MAP_SEAMLESS` on inside every glfx pass and puts the host's setting back.

use crate::gl;
use gl::types::GLuint;

use crate::context::Context;
use crate::debug;
use crate::error::{GlError, Result};
use crate::state::Kind;
use crate::texture::{mip_count, TextureFormat};

/// A cube map with immutable storage (`glTexStorage2D` on `GL_TEXTURE_CUBE_MAP`), linear
/// filtering (trilinear across its mips) and clamped edges; deleted on drop.
pub struct TextureCube {
    ctx: Context,
    id: GLuint,
    size: u32,
    format: TextureFormat,
    mip_levels: u32,
    label: String,
}

/// The unit direction (not normalised) that texel centre `(s, t)` in `[-1, 1]²` of cube face
/// `face` (0..6, GL order) stands for, as GL's cube map lookup defines it (OpenGL 4.3 core,
/// table 8.19). Rows are bottom first, as GL stores them.
pub fn face_direction(face: u32, s: f32, t: f32) -> [f32; 3] {
    match face {
        0 => [1.0, -t, -s],
        1 => [-1.0, -t, s],
        2 => [s, 1.0, t],
        3 => [s, -1.0, -t],
        4 => [s, -t, 1.0],
        _ => [-s, -t, -1.0],
    }
}

impl TextureCube {
    /// Allocates `size`² faces of `format` with `mip_levels` levels (0: the full chain).
    pub fn new(ctx: &Context, size: u32, format: TextureFormat, mip_levels: u32, label: &str) -> Result<TextureCube> {
        if size == 0 || size > 8192 || format.is_depth() {
            return Err(GlError::Invalid {
                what: format!("cube map '{label}'"),
                message: format!("size {size} outside 1..=8192, or a depth format ({format:?})"),
            });
        }
        let full = mip_count(size, size);
        let levels = if mip_levels == 0 { full } else { mip_levels.min(full) };
        let _guard = ctx.guard();
        let mut id = 0;
        let (internal, _, _) = format.gl();
        let min = if levels > 1 { gl::LINEAR_MIPMAP_LINEAR } else { gl::LINEAR };
        unsafe {
            gl::GenTextures(1, &mut id);
            gl::BindTexture(gl::TEXTURE_CUBE_MAP, id);
            gl::TexStorage2D(gl::TEXTURE_CUBE_MAP, levels as i32, internal, size as i32, size as i32);
            gl::TexParameteri(gl::TEXTURE_CUBE_MAP, gl::TEXTURE_MIN_FILTER, min as i32);
            gl::TexParameteri(gl::TEXTURE_CUBE_MAP, gl::TEXTURE_MAG_FILTER, gl::LINEAR as i32);
            for wrap in [gl::TEXTURE_WRAP_S, gl::TEXTURE_WRAP_T, gl::TEXTURE_WRAP_R] {
                gl::TexParameteri(gl::TEXTURE_CUBE_MAP, wrap, gl::CLAMP_TO_EDGE as i32);
            }
            gl::TexParameteri(gl::TEXTURE_CUBE_MAP, gl::TEXTURE_MAX_LEVEL, levels as i32 - 1);
        }
        debug::label(gl::TEXTURE, id, label);
        ctx.track(1);
        Ok(TextureCube { ctx: ctx.clone(), id, size, format, mip_levels: levels, label: label.into() })
    }

    /// Edge length of `level`'s faces.
    pub fn level_size(&self, level: u32) -> u32 {
        (self.size >> level).max(1)
    }

    /// Edge length of level 0.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// Number of mip levels.
    pub fn mip_levels(&self) -> u32 {
        self.mip_levels
    }

    /// Storage format.
    pub fn format(&self) -> TextureFormat {
        self.format
    }

    /// The debug label.
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The GL name (for a host's own shaders: bind it as a `samplerCube`).
    pub fn id(&self) -> GLuint {
        self.id
    }

    /// The context.
    pub fn context(&self) -> &Context {
        &self.ctx
    }

    /// Binds to texture unit `unit` (below [`crate::state::SAVED_UNITS`]) with no sampler
    /// object, so the texture's own filtering applies.
    pub fn bind(&self, unit: u32) {
        debug_assert!(unit < crate::state::SAVED_UNITS, "texture unit {unit} is not covered by the state guard");
        unsafe {
            gl::ActiveTexture(gl::TEXTURE0 + unit);
            gl::BindTexture(gl::TEXTURE_CUBE_MAP, self.id);
        }
        self.ctx.state().bind_sampler(unit, 0);
    }

    fn check(&self, face: u32, level: u32, what: &str) -> Result<()> {
        if face >= 6 || level >= self.mip_levels {
            return Err(GlError::Invalid {
                what: format!("cube map '{}'", self.label),
                message: format!("{what} of face {face}, level {level} (6 faces, {} levels)", self.mip_levels),
            });
        }
        Ok(())
    }

    /// Uploads RGBA floats (bottom row first) to one face of one level. A slice of the wrong
    /// length, a face past 5 or a missing level is an error.
    pub fn upload_face_rgba_f32(&self, face: u32, level: u32, data: &[f32]) -> Result<()> {
        self.check(face, level, "an upload")?;
        let n = self.level_size(level) as usize;
        if data.len() != n * n * 4 {
            return Err(GlError::Invalid {
                what: format!("cube map '{}'", self.label),
                message: format!("upload of {} floats to a {n}x{n} RGBA face", data.len()),
            });
        }
        let _guard = self.ctx.guard();
        unsafe {
            gl::BindTexture(gl::TEXTURE_CUBE_MAP, self.id);
            gl::TexSubImage2D(
                gl::TEXTURE_CUBE_MAP_POSITIVE_X + face,
                level as i32,
                0,
                0,
                n as i32,
                n as i32,
                gl::RGBA,
                gl::FLOAT,
                data.as_ptr() as *const _,
            );
        }
        Ok(())
    }

    /// Reads one face of one level back as RGBA floats (bottom row first).
    pub fn read_face_rgba_f32(&self, face: u32, level: u32) -> Result<Vec<f32>> {
        self.check(face, level, "a read")?;
        let n = self.level_size(level) as usize;
        let mut out = vec![0f32; n * n * 4];
        let _guard = self.ctx.guard();
        unsafe {
            gl::BindTexture(gl::TEXTURE_CUBE_MAP, self.id);
            gl::GetTexImage(
                gl::TEXTURE_CUBE_MAP_POSITIVE_X + face,
                level as i32,
                gl::RGBA,
                gl::FLOAT,
                out.as_mut_ptr() as *mut _,
            );
        }
        Ok(out)
    }

    /// Regenerates levels 1.. from level 0 (box filter).
    pub fn generate_mips(&self) {
        if self.mip_levels > 1 {
            let _guard = self.ctx.guard();
            unsafe {
                gl::BindTexture(gl::TEXTURE_CUBE_MAP, self.id);
                gl::GenerateMipmap(gl::TEXTURE_CUBE_MAP);
            }
        }
    }
}

impl Drop for TextureCube {
    fn drop(&mut self) {
        self.ctx.state().forget(Kind::Texture, self.id);
        unsafe { gl::DeleteTextures(1, &self.id) };
        self.ctx.track(-1);
    }
}

#[cfg(test)]
mod tests {
    use super::face_direction;

    #[test]
    fn face_centres_point_along_their_axes() {
        let axes =
            [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
        for (f, a) in axes.iter().enumerate() {
            assert_eq!(face_direction(f as u32, 0.0, 0.0), *a);
        }
    }

    #[test]
    fn faces_meet_at_shared_edges() {
        // +X's s = +1 edge is -Z's s = -1 edge: the same directions.
        for t in [-1.0, -0.5, 0.0, 0.7] {
            assert_eq!(face_direction(0, 1.0, t), face_direction(5, -1.0, t));
            // +Y's t = +1 edge is +Z's t = -1 edge.
            assert_eq!(face_direction(2, t, 1.0), face_direction(4, t, -1.0));
        }
    }
}
