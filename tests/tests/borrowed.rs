//! Borrowed handles: a host's texture and framebuffer names used as an effect's input and
//! output. Bad names give a clear error, never a GL error or a panic; dropping a borrow deletes
//! nothing; and an effect gives the same pixels through borrowed handles as through its own.

use glfx_effects::bloom::{Bloom, BloomSettings};
use glfx_effects::tonemap::{Tonemap, TonemapSettings};
use glfx_gl::gl::types::GLuint;
use glfx_gl::{gl, Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const W: u32 = 48;
const H: u32 = 32;

/// A host texture made with raw calls: `levels` levels of `internal` (immutable storage; 0 means
/// one level of mutable `glTexImage2D` storage, as most apps make them), its own mipmapped,
/// repeating sampling state, and `data` (RGBA floats) in level 0 when given.
fn raw_texture(internal: gl::types::GLenum, w: u32, h: u32, levels: i32, data: Option<&[f32]>) -> GLuint {
    let mut id = 0;
    unsafe {
        gl::GenTextures(1, &mut id);
        gl::BindTexture(gl::TEXTURE_2D, id);
        if levels == 0 {
            let (fmt, ty) = (gl::RGBA, gl::FLOAT);
            gl::TexImage2D(gl::TEXTURE_2D, 0, internal as i32, w as i32, h as i32, 0, fmt, ty, std::ptr::null());
        } else {
            gl::TexStorage2D(gl::TEXTURE_2D, levels, internal, w as i32, h as i32);
        }
        gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::LINEAR_MIPMAP_LINEAR as i32);
        gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, gl::REPEAT as i32);
        if let Some(d) = data {
            gl::TexSubImage2D(gl::TEXTURE_2D, 0, 0, 0, w as i32, h as i32, gl::RGBA, gl::FLOAT, d.as_ptr() as *const _);
        }
        gl::BindTexture(gl::TEXTURE_2D, 0);
    }
    id
}

fn pattern() -> Vec<f32> {
    (0..W * H)
        .flat_map(|i| {
            let (x, y) = (i % W, i / W);
            let hot = if (x / 8 + y / 8) % 3 == 0 { 12.0 } else { 0.3 };
            [hot * x as f32 / W as f32, 0.5 * hot, 0.2 + y as f32 / H as f32, 1.0]
        })
        .collect()
}

fn err(r: glfx_gl::Result<Texture2D>) -> String {
    match r {
        Ok(_) => panic!("a bad texture name was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_foreign_textures_are_clear_errors() {
    with_gl(|ctx| {
        let good = raw_texture(gl::RGBA16F, W, H, 1, None);
        let e = err(Texture2D::borrowed(ctx, good, W * 2, H, TextureFormat::Rgba16f));
        assert!(e.contains(&format!("borrowed texture {good}")) && e.contains("is 48x32, expected 96x32"), "{e}");
        let e = err(Texture2D::borrowed(ctx, good, W, H, TextureFormat::Rgba8));
        assert!(e.contains("internal format Rgba16f, expected Rgba8"), "{e}");
        let deleted = raw_texture(gl::RGBA8, 4, 4, 1, None);
        unsafe { gl::DeleteTextures(1, &deleted) };
        let e = err(Texture2D::borrowed(ctx, deleted, 4, 4, TextureFormat::Rgba8));
        assert!(e.contains("not a live texture name"), "{e}");
        let e = err(Texture2D::borrowed(ctx, 0, 4, 4, TextureFormat::Rgba8));
        assert!(e.contains("not a live texture name"), "{e}");
        let (mut cube, mut empty) = (0, 0);
        unsafe {
            gl::GenTextures(1, &mut cube);
            gl::BindTexture(gl::TEXTURE_CUBE_MAP, cube);
            gl::TexStorage2D(gl::TEXTURE_CUBE_MAP, 1, gl::RGBA8, 4, 4);
            gl::GenTextures(1, &mut empty);
            gl::BindTexture(gl::TEXTURE_2D, empty);
            gl::BindTexture(gl::TEXTURE_2D, 0);
        }
        let e = err(Texture2D::borrowed(ctx, cube, 4, 4, TextureFormat::Rgba8));
        assert!(e.contains("not a GL_TEXTURE_2D"), "{e}");
        let e = err(Texture2D::borrowed(ctx, empty, 4, 4, TextureFormat::Rgba8));
        assert!(e.contains("no storage"), "{e}");
        // The probes raised no GL error (`with_gl` asserts it) and deleted nothing.
        let ok = Texture2D::borrowed(ctx, good, W, H, TextureFormat::Rgba16f).unwrap();
        assert!(!ok.is_owned());
        drop(ok);
        assert_eq!(unsafe { gl::IsTexture(good) }, gl::TRUE, "dropping a borrow deleted the host's texture");
        unsafe {
            for t in [good, cube, empty] {
                gl::DeleteTextures(1, &t);
            }
        }
    });
}

#[test]
fn bad_foreign_framebuffers_are_clear_errors() {
    with_gl(|ctx| {
        let msg = |r: glfx_gl::Result<Framebuffer>| r.err().map(|e| e.to_string()).unwrap_or_default();
        let (mut incomplete, mut deleted) = (0, 0);
        unsafe {
            gl::GenFramebuffers(1, &mut incomplete);
            gl::BindFramebuffer(gl::FRAMEBUFFER, incomplete);
            gl::GenFramebuffers(1, &mut deleted);
            gl::BindFramebuffer(gl::FRAMEBUFFER, deleted);
            gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
            gl::DeleteFramebuffers(1, &deleted);
        }
        let e = msg(Framebuffer::borrowed(ctx, incomplete, [0, 0, 4, 4]));
        assert!(e.contains("incomplete: GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT"), "{e}");
        let e = msg(Framebuffer::borrowed(ctx, deleted, [0, 0, 4, 4]));
        assert!(e.contains("not a live framebuffer name"), "{e}");
        let e = msg(Framebuffer::borrowed(ctx, 0, [0, 0, 0, 4]));
        assert!(e.contains("empty or negative"), "{e}");
        unsafe { gl::DeleteFramebuffers(1, &incomplete) };
    });
}

/// Bloom then tone mapping, from `input` into `output`.
fn bloom_and_tonemap(ctx: &Context, input: &Texture2D, output: &Framebuffer) {
    let scratch = target(ctx, W, H, TextureFormat::Rgba16f);
    Bloom::new(ctx, (W, H), BloomSettings::HIGH).unwrap().apply(input, &scratch).unwrap();
    Tonemap::new(ctx, (W, H), TonemapSettings::FILMIC).unwrap().apply(scratch.color(0), output).unwrap();
}

#[test]
fn borrowed_input_and_output_give_the_owned_result() {
    with_gl(|ctx| {
        let px = pattern();
        // Owned: glfx's own texture and target.
        let own_in = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba16f, "own")).unwrap();
        own_in.upload_f32(0, &px);
        let own_out = target(ctx, W, H, TextureFormat::Rgba8);
        bloom_and_tonemap(ctx, &own_in, &own_out);
        let want = own_out.read_rgba8(0);
        // Borrowed: the host's texture (one mutable level: incomplete under its own mipmapped
        // filter, so sampling it with its own state reads zeros) and the host's FBO over its own
        // RGBA8 texture.
        let host_in = raw_texture(gl::RGBA16F, W, H, 0, Some(&px));
        let host_color = raw_texture(gl::RGBA8, W, H, 1, None);
        let mut host_fbo = 0;
        unsafe {
            gl::GenFramebuffers(1, &mut host_fbo);
            gl::BindFramebuffer(gl::FRAMEBUFFER, host_fbo);
            gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, gl::TEXTURE_2D, host_color, 0);
            gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
        }
        let input = Texture2D::borrowed(ctx, host_in, W, H, TextureFormat::Rgba16f).unwrap();
        let output = Framebuffer::borrowed(ctx, host_fbo, [0, 0, W as i32, H as i32]).unwrap();
        bloom_and_tonemap(ctx, &input, &output);
        let got = output.read_rgba8(0);
        assert!(want.iter().any(|&b| b > 0));
        let differ = got.iter().zip(&want).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "borrowed handles give the same bytes as owned ones ({differ} differ)");
        drop((input, output));
        unsafe {
            assert_eq!(gl::IsFramebuffer(host_fbo), gl::TRUE);
            gl::DeleteFramebuffers(1, &host_fbo);
            gl::DeleteTextures(1, &host_in);
            gl::DeleteTextures(1, &host_color);
        }
    });
}
