//! The SDL2 window and the OpenGL 4.3 core context.
//!
//! [`Context`] is a cheap `Rc` handle. Every GL object keeps one, so the context (and the SDL
//! window behind it) is destroyed only after the last object that lives in it.

use std::cell::{Cell, RefCell};
use std::ffi::CStr;
use std::rc::Rc;

use sdl2::video::{GLContext, GLProfile, SwapInterval, Window};

use crate::debug::DebugState;
use crate::error::{GlError, Result};
use crate::shader_lib::ShaderLibrary;

/// How to create a [`Context`].
#[derive(Clone, Debug)]
pub struct ContextConfig {
    /// Window title.
    pub title: String,
    /// Drawable width in pixels (at least 1).
    pub width: u32,
    /// Drawable height in pixels (at least 1).
    pub height: u32,
    /// Use SDL's `offscreen` driver (EGL, no display server) and a hidden window.
    pub headless: bool,
    /// Request a debug context and install the KHR_debug callback. Default: on in debug builds.
    pub debug: bool,
    /// Synchronise swaps with the display.
    pub vsync: bool,
    /// Allow the window to be resized.
    pub resizable: bool,
}

impl ContextConfig {
    /// A headless context of the given size, as used by the render tests.
    pub fn headless(width: u32, height: u32) -> Self {
        ContextConfig {
            title: "glfx (headless)".into(),
            width,
            height,
            headless: true,
            debug: cfg!(debug_assertions),
            vsync: false,
            resizable: false,
        }
    }

    /// A visible, resizable window.
    pub fn windowed(title: &str, width: u32, height: u32) -> Self {
        ContextConfig { title: title.into(), headless: false, resizable: true, ..Self::headless(width, height) }
    }
}

/// Strings the driver reports about itself.
#[derive(Clone, Debug, Default)]
pub struct GlInfo {
    /// `GL_RENDERER`, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub renderer: String,
    /// `GL_VENDOR`.
    pub vendor: String,
    /// `GL_VERSION`.
    pub version: String,
    /// `GL_SHADING_LANGUAGE_VERSION`.
    pub glsl: String,
    /// Major and minor version from `GL_MAJOR_VERSION` / `GL_MINOR_VERSION`.
    pub major_minor: (i32, i32),
}

impl GlInfo {
    /// True for Mesa's CPU rasterisers, where timer queries do not measure rendering.
    pub fn is_software(&self) -> bool {
        let r = self.renderer.to_ascii_lowercase();
        r.contains("llvmpipe") || r.contains("softpipe") || r.contains("swrast")
    }
}

/// An OpenGL 4.3 core context and its window. Clone it freely: clones share one context.
#[derive(Clone)]
pub struct Context {
    inner: Rc<Inner>,
}

// Field order is drop order: the GL context goes before the window, the window before SDL.
struct Inner {
    shaders: RefCell<ShaderLibrary>,
    live_objects: Cell<i64>,
    debug: Box<DebugState>,
    info: GlInfo,
    gl_context: GLContext,
    window: Window,
    video: sdl2::VideoSubsystem,
    sdl: sdl2::Sdl,
}

impl Drop for Inner {
    fn drop(&mut self) {
        // The callback points at `debug`; unhook it before that box is freed.
        if self.debug.enabled() {
            unsafe { gl::DebugMessageCallback(None, std::ptr::null()) };
        }
    }
}

impl Context {
    /// Creates the window and a GL 4.3 core context, loads the GL functions and installs the
    /// debug callback when `config.debug` is set.
    pub fn new(config: &ContextConfig) -> Result<Context> {
        if config.width == 0 || config.height == 0 {
            return Err(GlError::Invalid {
                what: "Context::new".into(),
                message: format!("window size {}x{} must be at least 1x1", config.width, config.height),
            });
        }
        if config.headless {
            sdl2::hint::set("SDL_VIDEODRIVER", "offscreen");
        }
        let sdl = sdl2::init().map_err(GlError::Sdl)?;
        let video = sdl.video().map_err(GlError::Sdl)?;
        let attr = video.gl_attr();
        attr.set_context_profile(GLProfile::Core);
        attr.set_context_version(4, 3);
        attr.set_depth_size(24);
        attr.set_framebuffer_srgb_compatible(true);
        if config.debug {
            attr.set_context_flags().debug().set();
        }
        let mut builder = video.window(&config.title, config.width, config.height);
        builder.opengl();
        if config.headless {
            builder.hidden();
        }
        if config.resizable {
            builder.resizable();
        }
        let window = builder.build().map_err(|e| GlError::Sdl(e.to_string()))?;
        let gl_context = window.gl_create_context().map_err(|e| GlError::Version {
            obtained: format!("no context ({e}); driver: {}", video.current_video_driver()),
        })?;
        window.gl_make_current(&gl_context).map_err(GlError::Sdl)?;
        gl::load_with(|s| video.gl_get_proc_address(s) as *const _);
        let interval = if config.vsync { SwapInterval::VSync } else { SwapInterval::Immediate };
        // Some drivers (offscreen EGL) refuse a swap interval; that is harmless.
        let _ = video.gl_set_swap_interval(interval);
        let info = query_info();
        check_version(&info, &attr)?;
        let debug = Box::new(DebugState::new(config.debug));
        debug.install();
        Ok(Context {
            inner: Rc::new(Inner {
                shaders: RefCell::new(ShaderLibrary::new()),
                live_objects: Cell::new(0),
                debug,
                info,
                gl_context,
                window,
                video,
                sdl,
            }),
        })
    }

    /// The driver's strings.
    pub fn info(&self) -> &GlInfo {
        &self.inner.info
    }

    /// The SDL context, for the event pump.
    pub fn sdl(&self) -> &sdl2::Sdl {
        &self.inner.sdl
    }

    /// The SDL video subsystem (mouse grab, clipboard, displays).
    pub fn video(&self) -> &sdl2::VideoSubsystem {
        &self.inner.video
    }

    /// The window.
    pub fn window(&self) -> &Window {
        &self.inner.window
    }

    /// Sets the window title (FPS and frame times in the demo).
    pub fn set_title(&self, title: &str) {
        // `set_title` needs `&mut Window`; SDL itself is fine with a shared handle.
        let c = std::ffi::CString::new(title.replace('\0', " ")).unwrap_or_default();
        unsafe { sdl2::sys::SDL_SetWindowTitle(self.inner.window.raw(), c.as_ptr()) };
    }

    /// The size of the default framebuffer in pixels.
    pub fn drawable_size(&self) -> (u32, u32) {
        self.inner.window.drawable_size()
    }

    /// Presents the default framebuffer.
    pub fn swap(&self) {
        self.inner.window.gl_swap_window();
    }

    /// Makes this context current on the calling thread again.
    pub fn make_current(&self) -> Result<()> {
        self.inner.window.gl_make_current(&self.inner.gl_context).map_err(GlError::Sdl)
    }

    /// The debug-message state: error count and recent messages.
    pub fn debug(&self) -> &DebugState {
        &self.inner.debug
    }

    /// Panics with the collected messages if any GL error was reported, by KHR_debug or by
    /// `glGetError`. For tests.
    pub fn assert_no_gl_errors(&self) {
        if let Err(e) = self.check_gl_errors() {
            panic!("{e}");
        }
    }

    /// Like [`Context::assert_no_gl_errors`] but returns the report instead of panicking. The
    /// error count is reset.
    pub fn check_gl_errors(&self) -> std::result::Result<(), String> {
        self.inner.debug.check_and_reset()
    }

    /// The context's shader library (embedded sources, disk roots, hot reload).
    pub fn shaders(&self) -> std::cell::RefMut<'_, ShaderLibrary> {
        self.inner.shaders.borrow_mut()
    }

    /// How many GL objects created through gfx-gl are alive. Used by the leak test.
    pub fn live_objects(&self) -> i64 {
        self.inner.live_objects.get()
    }

    pub(crate) fn track(&self, delta: i64) {
        self.inner.live_objects.set(self.inner.live_objects.get() + delta);
    }

    /// True when `self` and `other` are the same context.
    pub fn same(&self, other: &Context) -> bool {
        Rc::ptr_eq(&self.inner, &other.inner)
    }
}

fn gl_string(name: gl::types::GLenum) -> String {
    unsafe {
        let p = gl::GetString(name);
        if p.is_null() {
            return String::new();
        }
        CStr::from_ptr(p as *const _).to_string_lossy().into_owned()
    }
}

fn query_info() -> GlInfo {
    let (mut major, mut minor) = (0, 0);
    unsafe {
        gl::GetIntegerv(gl::MAJOR_VERSION, &mut major);
        gl::GetIntegerv(gl::MINOR_VERSION, &mut minor);
    }
    GlInfo {
        renderer: gl_string(gl::RENDERER),
        vendor: gl_string(gl::VENDOR),
        version: gl_string(gl::VERSION),
        glsl: gl_string(gl::SHADING_LANGUAGE_VERSION),
        major_minor: (major, minor),
    }
}

fn check_version(info: &GlInfo, attr: &sdl2::video::gl_attr::GLAttr) -> Result<()> {
    let mut mask = 0;
    unsafe { gl::GetIntegerv(gl::CONTEXT_PROFILE_MASK, &mut mask) };
    let core = mask as u32 & gl::CONTEXT_CORE_PROFILE_BIT != 0;
    if info.major_minor < (4, 3) || !core || attr.context_profile() != GLProfile::Core {
        return Err(GlError::Version {
            obtained: format!(
                "GL {}.{} ({}) '{}' on '{}'",
                info.major_minor.0,
                info.major_minor.1,
                if core { "core" } else { "not core" },
                info.version,
                info.renderer
            ),
        });
    }
    Ok(())
}
