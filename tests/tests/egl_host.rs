//! A host whose GL context glfx did not make: raw EGL (Mesa's surfaceless platform, no window,
//! no SDL, no gfx-gl window code), textures and a framebuffer made with raw `gl` calls, adopted
//! with `Context::from_loader`. Bloom and tone mapping through borrowed handles there give the
//! same bytes as the same effects in a gfx-gl-created context (same driver: bit-exact).
#![cfg(target_os = "linux")]

use std::ffi::c_void;

use glfx_effects::bloom::{Bloom, BloomSettings};
use glfx_effects::tonemap::{Tonemap, TonemapSettings};
use glfx_gl::gl::types::GLuint;
use glfx_gl::{gl, AdoptOptions, Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::target;
use glfx_tests::with_gl;
use khronos_egl as egl;

const W: u32 = 64;
const H: u32 = 40;
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

type Egl = egl::DynamicInstance<egl::EGL1_5>;

/// A current, surfaceless OpenGL `major.minor` core context.
struct EglHost {
    egl: Egl,
    display: egl::Display,
    context: egl::Context,
}

impl EglHost {
    fn new(major: i32, minor: i32) -> EglHost {
        let egl = unsafe { Egl::load_required() }.expect("libEGL.so.1 (Debian: libegl1, libegl-mesa0)");
        let display =
            unsafe { egl.get_platform_display(PLATFORM_SURFACELESS_MESA, egl::DEFAULT_DISPLAY, &[egl::ATTRIB_NONE]) }
                .expect("Mesa's surfaceless EGL platform");
        egl.initialize(display).expect("eglInitialize");
        egl.bind_api(egl::OPENGL_API).expect("eglBindAPI(OpenGL)");
        let config = egl
            .choose_first_config(
                display,
                &[egl::SURFACE_TYPE, egl::PBUFFER_BIT, egl::RENDERABLE_TYPE, egl::OPENGL_BIT, egl::NONE],
            )
            .expect("eglChooseConfig")
            .expect("an OpenGL config");
        let attribs = [
            egl::CONTEXT_MAJOR_VERSION,
            major,
            egl::CONTEXT_MINOR_VERSION,
            minor,
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
            egl::NONE,
        ];
        let context = egl.create_context(display, config, None, &attribs).expect("eglCreateContext");
        egl.make_current(display, None, None, Some(context)).expect("eglMakeCurrent (surfaceless)");
        EglHost { egl, display, context }
    }

    fn loader(&self) -> impl FnMut(&str) -> *const c_void + '_ {
        |name| self.egl.get_proc_address(name).map_or(std::ptr::null(), |f| f as *const c_void)
    }
}

impl Drop for EglHost {
    fn drop(&mut self) {
        let _ = self.egl.make_current(self.display, None, None, None);
        let _ = self.egl.destroy_context(self.display, self.context);
        let _ = self.egl.terminate(self.display);
    }
}

fn pattern() -> Vec<f32> {
    (0..W * H)
        .flat_map(|i| {
            let (x, y) = (i % W, i / W);
            let hot = if (x / 8 + y / 5) % 4 == 0 { 20.0 } else { 0.4 };
            [hot * x as f32 / W as f32, 0.3 * hot, 0.1 + y as f32 / H as f32, 1.0]
        })
        .collect()
}

fn bloom_and_tonemap(ctx: &Context, input: &Texture2D, output: &Framebuffer) {
    let scratch = target(ctx, W, H, TextureFormat::Rgba16f);
    Bloom::new(ctx, (W, H), BloomSettings::HIGH).unwrap().apply(input, &scratch).unwrap();
    Tonemap::new(ctx, (W, H), TonemapSettings::FILMIC).unwrap().apply(scratch.color(0), output).unwrap();
}

/// The EGL host: everything of its own made with raw calls, the effects through borrows.
fn render_in_egl_host() -> Vec<u8> {
    let host = EglHost::new(4, 3);
    let ctx = unsafe { Context::from_loader(host.loader(), AdoptOptions::default()) }.expect("adopt the EGL context");
    assert!(!ctx.debug().enabled(), "no debug callback unless asked");
    assert!(!ctx.hot_reload() && ctx.window().is_none());
    let (mut input, mut color, mut fbo) = (0, 0, 0);
    let px = pattern();
    unsafe {
        gl::GenTextures(1, &mut input);
        gl::BindTexture(gl::TEXTURE_2D, input);
        gl::TexImage2D(
            gl::TEXTURE_2D,
            0,
            gl::RGBA16F as i32,
            W as i32,
            H as i32,
            0,
            gl::RGBA,
            gl::FLOAT,
            px.as_ptr() as *const _,
        );
        gl::GenTextures(1, &mut color);
        gl::BindTexture(gl::TEXTURE_2D, color);
        gl::TexStorage2D(gl::TEXTURE_2D, 1, gl::RGBA8, W as i32, H as i32);
        gl::GenFramebuffers(1, &mut fbo);
        gl::BindFramebuffer(gl::FRAMEBUFFER, fbo);
        gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, gl::TEXTURE_2D, color, 0);
        // Host state a pass must neither depend on nor change.
        gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
        gl::Viewport(5, 6, 7, 8);
        gl::Enable(gl::SCISSOR_TEST);
        gl::Scissor(0, 0, 1, 1);
    }
    let tex = Texture2D::borrowed(&ctx, input, W, H, TextureFormat::Rgba16f).unwrap();
    let out = Framebuffer::borrowed(&ctx, fbo, [0, 0, W as i32, H as i32]).unwrap();
    bloom_and_tonemap(&ctx, &tex, &out);
    let mut bytes = vec![0u8; (W * H * 4) as usize];
    unsafe {
        let (mut bound, mut viewport) = (0, [0; 4]);
        gl::GetIntegerv(gl::DRAW_FRAMEBUFFER_BINDING, &mut bound);
        gl::GetIntegerv(gl::VIEWPORT, viewport.as_mut_ptr());
        assert_eq!((bound as GLuint, viewport), (0, [5, 6, 7, 8]), "the host's binding and viewport are kept");
        assert_eq!(gl::IsEnabled(gl::SCISSOR_TEST), gl::TRUE);
        gl::Disable(gl::SCISSOR_TEST);
        gl::BindFramebuffer(gl::READ_FRAMEBUFFER, fbo);
        gl::PixelStorei(gl::PACK_ALIGNMENT, 1);
        gl::ReadPixels(0, 0, W as i32, H as i32, gl::RGBA, gl::UNSIGNED_BYTE, bytes.as_mut_ptr() as *mut _);
        assert_eq!(gl::GetError(), gl::NO_ERROR);
    }
    drop((tex, out));
    drop(ctx);
    unsafe {
        assert_eq!(gl::IsTexture(input), gl::TRUE, "glfx deleted nothing of the host's");
        gl::DeleteFramebuffers(1, &fbo);
        gl::DeleteTextures(1, &input);
        gl::DeleteTextures(1, &color);
    }
    bytes
}

#[test]
fn an_egl_host_gets_the_same_bytes_as_a_gfx_gl_context() {
    // A loader that finds nothing is an error, not a panic.
    let none = unsafe { Context::from_loader(|_| std::ptr::null(), AdoptOptions::default()) };
    assert!(none.err().is_some_and(|e| e.to_string().contains("no GL functions")));
    let egl_bytes = render_in_egl_host();
    let own_bytes = with_gl(|ctx| {
        let tex = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba16f, "input")).unwrap();
        tex.upload_f32(0, &pattern());
        let out = target(ctx, W, H, TextureFormat::Rgba8);
        bloom_and_tonemap(ctx, &tex, &out);
        out.read_rgba8(0)
    });
    assert!(own_bytes.iter().any(|&b| b > 0 && b < 255));
    let differ = egl_bytes.iter().zip(&own_bytes).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "the EGL host's bytes differ from the gfx-gl context's in {differ} places");
}
