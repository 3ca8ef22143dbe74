//! The SDL2 window and the GL context gfx-gl creates itself (cargo feature `sdl`, on by default).
//!
//! [`Context::new`] opens a window (or, headless, a hidden one: on SDL's `offscreen` driver, which
//! gives an EGL context with no display server, and where that fails, as on Windows, which has no
//! EGL, on the platform's normal driver), creates a GL 4.3 core context, loads the GL functions
//! and installs the KHR_debug callback when asked. A host that has its own context
//! uses [`Context::from_loader`] instead and needs none of this module.

use crate::gl;
use sdl2::video::{GLContext, GLProfile, SwapInterval, Window};

use crate::context::{check_version, query_info, Context};
use crate::error::{GlError, Result};

/// How to create a [`Context`] with its own window.
#[derive(Clone, Debug)]
pub struct ContextConfig {
    /// Window title.
    pub title: String,
    /// Drawable width in pixels (at least 1).
    pub width: u32,
    /// Drawable height in pixels (at least 1).
    pub height: u32,
    /// No visible window: SDL's `offscreen` driver (EGL, no display server) where it exists,
    /// else a hidden window on the platform's normal driver.
    pub headless: bool,
    /// Request a debug context and install the KHR_debug callback. Default: on in debug builds.
    pub debug: bool,
    /// Synchronise swaps with the display.
    pub vsync: bool,
    /// Allow the window to be resized.
    pub resizable: bool,
    /// Read shaders from disk roots and reload them when they change. Default: on.
    pub hot_reload: bool,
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
            hot_reload: true,
        }
    }

    /// A visible, resizable window.
    pub fn windowed(title: &str, width: u32, height: u32) -> Self {
        ContextConfig { title: title.into(), headless: false, resizable: true, ..Self::headless(width, height) }
    }
}

/// The SDL window and GL context behind a [`Context`] made by [`Context::new`].
// Field order is drop order: the GL context goes before the window, the window before SDL.
pub struct SdlWindow {
    gl_context: GLContext,
    window: Window,
    video: sdl2::VideoSubsystem,
    sdl: sdl2::Sdl,
}

impl SdlWindow {
    /// The SDL context, for the event pump.
    pub fn sdl(&self) -> &sdl2::Sdl {
        &self.sdl
    }

    /// The SDL video subsystem (mouse grab, clipboard, displays).
    pub fn video(&self) -> &sdl2::VideoSubsystem {
        &self.video
    }

    /// The window.
    pub fn window(&self) -> &Window {
        &self.window
    }

    /// Sets the window title (FPS and frame times in the demo).
    pub fn set_title(&self, title: &str) {
        // `set_title` needs `&mut Window`; SDL itself is fine with a shared handle.
        let c = std::ffi::CString::new(title.replace('\0', " ")).unwrap_or_default();
        unsafe { sdl2::sys::SDL_SetWindowTitle(self.window.raw(), c.as_ptr()) };
    }

    /// The size of the default framebuffer in pixels.
    pub fn drawable_size(&self) -> (u32, u32) {
        self.window.drawable_size()
    }

    /// Presents the default framebuffer.
    pub fn swap(&self) {
        self.window.gl_swap_window();
    }

    /// Makes this context current on the calling thread again.
    pub fn make_current(&self) -> Result<()> {
        self.window.gl_make_current(&self.gl_context).map_err(GlError::Sdl)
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
        let platform = open(config)?;
        let info = query_info();
        check_version(&info, false)?;
        Ok(Context::assemble(info, config.debug, config.hot_reload, Some(Box::new(platform))))
    }

    /// The SDL window, for a context made by [`Context::new`]; `None` for an adopted one.
    pub fn window(&self) -> Option<&SdlWindow> {
        self.platform().and_then(|p| p.downcast_ref::<SdlWindow>())
    }
}

/// The video driver the headless path tries first: SDL's `offscreen` driver gives an EGL context
/// with no display server (Linux with Mesa). Windows has no EGL, so there it fails and the
/// headless path falls back to a hidden window on the platform's normal driver (WGL).
const OFFSCREEN: &str = "offscreen";

/// The SDL hint that picks the video driver; read once, when the video subsystem starts.
const VIDEODRIVER_HINT: &str = "SDL_VIDEODRIVER";

/// One try at a window and context on one video driver, and why it failed.
struct Failed {
    /// The driver tried (`offscreen`, `windows`, `x11`, ...; "the platform default" if SDL did not
    /// get as far as picking one).
    driver: String,
    error: GlError,
}

fn open(config: &ContextConfig) -> Result<SdlWindow> {
    if !config.headless {
        return open_on(config, None).map_err(|f| f.error);
    }
    let offscreen = match open_on(config, Some(OFFSCREEN)) {
        Ok(w) => return Ok(w),
        Err(f) => f,
    };
    // Everything the first try made is dropped by now; SDL only starts the video subsystem on a
    // new driver after the last `Sdl` is gone (SDL_Quit), so a live `Sdl` elsewhere in the process
    // would pin the old driver.
    if unsafe { sdl2::sys::SDL_WasInit(sdl2::sys::SDL_INIT_VIDEO) } != 0 {
        return Err(GlError::Sdl(format!(
            "headless: the {OFFSCREEN} driver failed ({}), and another SDL context is still alive in this \
             process, so no other video driver can be tried",
            offscreen.error
        )));
    }
    match open_on(config, None) {
        Ok(w) => Ok(w),
        Err(native) => {
            // With no display server, SDL's default choice on Linux is offscreen again.
            let second = if native.driver == OFFSCREEN {
                format!("then the platform's default driver, but only {OFFSCREEN} started (no display server?)")
            } else {
                format!("then {} (a hidden window)", native.driver)
            };
            let tried = format!(
                "headless: tried the video drivers {OFFSCREEN} (EGL, no display server): {}; {second}: {}",
                offscreen.error, native.error
            );
            Err(match native.error {
                GlError::Version { .. } => GlError::Version { obtained: tried },
                _ => GlError::Sdl(tried),
            })
        }
    }
}

/// Resets the video driver hint to its default (the `SDL_VIDEODRIVER` environment variable, or
/// SDL's own choice), so a later try or a later context is not bound to an earlier try's driver.
fn reset_video_driver_hint() {
    let name = std::ffi::CString::new(VIDEODRIVER_HINT).expect("no NUL in the hint name");
    unsafe { sdl2::sys::SDL_ResetHint(name.as_ptr()) };
}

/// Opens a window and a GL 4.3 core context on `driver` (`None`: SDL's default for the platform).
/// A headless window is hidden. On failure everything made so far is dropped (SDL quit).
fn open_on(config: &ContextConfig, driver: Option<&str>) -> std::result::Result<SdlWindow, Failed> {
    let default_driver = || driver.unwrap_or("the platform default").to_owned();
    if config.headless {
        // SDL turns SIGINT and SIGTERM into a quit event, which a headless run (a bench, a
        // soak, a test) never polls: Ctrl-C would not stop it. Keep the default actions.
        sdl2::hint::set("SDL_NO_SIGNAL_HANDLERS", "1");
    }
    if let Some(d) = driver {
        sdl2::hint::set(VIDEODRIVER_HINT, d);
    }
    let sdl = sdl2::init().map_err(|e| Failed { driver: default_driver(), error: GlError::Sdl(e) });
    let video = sdl.and_then(|sdl| {
        let video = sdl.video().map_err(|e| Failed { driver: default_driver(), error: GlError::Sdl(e) })?;
        Ok((sdl, video))
    });
    if driver.is_some() {
        reset_video_driver_hint();
    }
    let (sdl, video) = video?;
    let failed = |error: GlError| Failed { driver: video.current_video_driver().to_owned(), error };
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
    let window = builder.build().map_err(|e| failed(GlError::Sdl(e.to_string())))?;
    let gl_context = window.gl_create_context().map_err(|e| {
        failed(GlError::Version { obtained: format!("no context ({e}); driver: {}", video.current_video_driver()) })
    })?;
    window.gl_make_current(&gl_context).map_err(|e| failed(GlError::Sdl(e)))?;
    gl::load_with(|s| video.gl_get_proc_address(s) as *const _);
    let interval = if config.vsync { SwapInterval::VSync } else { SwapInterval::Immediate };
    // Some drivers (offscreen EGL) refuse a swap interval; that is harmless.
    let _ = video.gl_set_swap_interval(interval);
    if attr.context_profile() != GLProfile::Core {
        return Err(failed(GlError::Version { obtained: format!("{:?} profile", attr.context_profile()) }));
    }
    Ok(SdlWindow { gl_context, window, video, sdl })
}
