//! The OpenGL context handle.
//!
//! [`Context`] is a cheap `Rc` handle to a GL 4.3 context that is current on the calling thread.
//! Every GL object keeps one, so the context (and, for a context gfx-gl created, the window
//! behind it) is destroyed only after the last object that lives in it.
//!
//! Two ways to get one:
//! - [`Context::from_loader`] adopts the context a host made current (its own SDL window,
//!   glutin/winit, GLFW, Qt, an egui paint callback). Nothing about the host is replaced unless
//!   [`AdoptOptions`] asks for it.
//! - `Context::new` (cargo feature `sdl`, on by default) opens an SDL2 window or a headless
//!   surface and creates the context itself; see [`crate::window`].

use crate::gl;
use std::any::{Any, TypeId};
use std::cell::{Cell, RefCell};
use std::ffi::{c_void, CStr};
use std::rc::Rc;

use crate::debug::DebugState;
use crate::error::{GlError, Result};
use crate::state::StateTracker;

/// What an adopted context may do to the host's GL context.
#[derive(Clone, Debug, Default)]
pub struct AdoptOptions {
    /// Install glfx's KHR_debug callback (it replaces the host's). Default: off.
    pub debug_callback: bool,
    /// Read shaders from the disk roots added to [`Context::shaders`] and reload them when they
    /// change. Default: off, so only the embedded sources are used.
    pub hot_reload: bool,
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
    /// True for a core profile, false for a compatibility one (a superset of core).
    pub core_profile: bool,
    /// `glClipControl` exists (GL 4.5 or `GL_ARB_clip_control`): a host may have moved the clip
    /// origin or the depth mode, which the state guard then records and resets.
    pub clip_control: bool,
}

impl GlInfo {
    /// True for Mesa's CPU rasterisers, where timer queries do not measure rendering.
    pub fn is_software(&self) -> bool {
        let r = self.renderer.to_ascii_lowercase();
        r.contains("llvmpipe") || r.contains("softpipe") || r.contains("swrast")
    }
}

/// A GL 4.3 context current on this thread. Clone it freely: clones share one context.
#[derive(Clone)]
pub struct Context {
    inner: Rc<Inner>,
}

// Field order is drop order: everything GL goes before `platform` (the SDL window and its GL
// context, when gfx-gl created them).
struct Inner {
    extensions: RefCell<Vec<(TypeId, Rc<dyn Any>)>>,
    live_objects: Cell<i64>,
    state: StateTracker,
    debug: Box<DebugState>,
    info: GlInfo,
    hot_reload: bool,
    #[cfg_attr(not(feature = "sdl"), allow(dead_code))]
    platform: Option<Box<dyn Any>>,
}

impl Drop for Inner {
    fn drop(&mut self) {
        self.extensions.get_mut().clear();
        // The callback points at `debug`; unhook it before that box is freed.
        if self.debug.enabled() {
            unsafe { gl::DebugMessageCallback(None, std::ptr::null()) };
        }
    }
}

impl Context {
    /// Adopts the GL context that is current on this thread.
    ///
    /// `loader` maps a GL function name to its address (the host's `get_proc_address`:
    /// `SDL_GL_GetProcAddress`, glutin's `get_proc_address`, eframe's `get_proc_address`,
    /// `glfwGetProcAddress`). The context must be OpenGL 4.3 or newer, core or compatibility
    /// profile; anything older is a [`GlError::Version`] naming what the driver gave.
    ///
    /// The host keeps owning the context: dropping every clone of the returned handle destroys
    /// nothing of the host's. Every glfx pass leaves the GL state as it found it (see
    /// [`crate::state`]).
    ///
    /// # Safety
    /// A GL context must be current on the calling thread, `loader` must return that context's
    /// function pointers (or null), and every later use of the returned handle and of the
    /// objects made from it must happen while that same context is current on this thread.
    pub unsafe fn from_loader(loader: impl FnMut(&str) -> *const c_void, options: AdoptOptions) -> Result<Context> {
        gl::load_with(loader);
        if !gl::GetString::is_loaded() || !gl::GetIntegerv::is_loaded() {
            return Err(GlError::Version { obtained: "no GL functions from the loader".into() });
        }
        let info = query_info();
        check_version(&info, true)?;
        Ok(Context::assemble(info, options.debug_callback, options.hot_reload, None))
    }

    /// Wraps a context whose functions are loaded and version checked. `platform` (the window)
    /// is dropped after everything else.
    pub(crate) fn assemble(info: GlInfo, debug: bool, hot_reload: bool, platform: Option<Box<dyn Any>>) -> Context {
        let debug = Box::new(DebugState::new(debug));
        debug.install();
        Context {
            inner: Rc::new(Inner {
                extensions: RefCell::new(Vec::new()),
                live_objects: Cell::new(0),
                state: StateTracker::default(),
                debug,
                info,
                hot_reload,
                platform,
            }),
        }
    }

    /// The driver's strings.
    pub fn info(&self) -> &GlInfo {
        &self.inner.info
    }

    /// The window and GL context gfx-gl created, `None` for an adopted context.
    #[cfg_attr(not(feature = "sdl"), allow(dead_code))]
    pub(crate) fn platform(&self) -> Option<&dyn Any> {
        self.inner.platform.as_deref()
    }

    /// True when shaders may be read from disk roots and hot-reloaded.
    pub fn hot_reload(&self) -> bool {
        self.inner.hot_reload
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

    /// A per-context value of type `T`, created with `T::default()` on first use. This is how
    /// the shader library, the borrowed-texture sampler and similar context-wide pieces are
    /// stored without the context knowing their types.
    pub fn extension<T: Default + 'static>(&self) -> Rc<RefCell<T>> {
        let id = TypeId::of::<T>();
        let mut ext = self.inner.extensions.borrow_mut();
        let any = match ext.iter().find(|(t, _)| *t == id) {
            Some((_, v)) => v.clone(),
            None => {
                let v: Rc<dyn Any> = Rc::new(RefCell::new(T::default()));
                ext.push((id, v.clone()));
                v
            }
        };
        drop(ext);
        // The entry under `TypeId::of::<T>()` is always an `Rc<RefCell<T>>`.
        any.downcast::<RefCell<T>>().unwrap_or_else(|_| Rc::new(RefCell::new(T::default())))
    }

    /// How many GL objects created through gfx-gl are alive. Used by the leak test.
    pub fn live_objects(&self) -> i64 {
        self.inner.live_objects.get()
    }

    pub(crate) fn track(&self, delta: i64) {
        self.inner.live_objects.set(self.inner.live_objects.get() + delta);
    }

    pub(crate) fn state(&self) -> &StateTracker {
        &self.inner.state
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

pub(crate) fn query_info() -> GlInfo {
    let (mut major, mut minor, mut mask) = (0, 0, 0);
    unsafe {
        gl::GetIntegerv(gl::MAJOR_VERSION, &mut major);
        gl::GetIntegerv(gl::MINOR_VERSION, &mut minor);
        gl::GetIntegerv(gl::CONTEXT_PROFILE_MASK, &mut mask);
    }
    GlInfo {
        renderer: gl_string(gl::RENDERER),
        vendor: gl_string(gl::VENDOR),
        version: gl_string(gl::VERSION),
        glsl: gl_string(gl::SHADING_LANGUAGE_VERSION),
        major_minor: (major, minor),
        core_profile: mask as u32 & gl::CONTEXT_CORE_PROFILE_BIT != 0,
        clip_control: gl::ClipControl::is_loaded() // GL 4.5 where present (GlInfo::clip_control)
            && ((major, minor) >= (4, 5) || has_extension("GL_ARB_clip_control")),
    }
}

fn has_extension(name: &str) -> bool {
    let mut n = 0;
    unsafe { gl::GetIntegerv(gl::NUM_EXTENSIONS, &mut n) };
    (0..n.max(0) as u32).any(|i| unsafe {
        let p = gl::GetStringi(gl::EXTENSIONS, i);
        !p.is_null() && CStr::from_ptr(p as *const _).to_bytes() == name.as_bytes()
    })
}

/// GL 4.3 or newer; `allow_compat` accepts a compatibility profile (a host's context).
pub(crate) fn check_version(info: &GlInfo, allow_compat: bool) -> Result<()> {
    if info.major_minor < (4, 3) || !(info.core_profile || allow_compat) {
        return Err(GlError::Version {
            obtained: format!(
                "GL {}.{} ({}) '{}' on '{}'",
                info.major_minor.0,
                info.major_minor.1,
                if info.core_profile { "core" } else { "not core" },
                info.version,
                info.renderer
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(major_minor: (i32, i32), core_profile: bool) -> GlInfo {
        GlInfo { major_minor, core_profile, version: "x".into(), renderer: "r".into(), ..GlInfo::default() }
    }

    #[test]
    fn version_check_names_what_the_driver_gave() {
        // Mesa hands out its newest core context whatever is asked, so old versions are only
        // reachable here.
        let e = check_version(&info((3, 3), true), true).unwrap_err().to_string();
        assert!(e.contains("GL 3.3 (core)") && e.contains("'x' on 'r'"), "{e}");
        assert!(check_version(&info((4, 5), false), false).is_err(), "glfx-gl's own context must be core");
        assert!(check_version(&info((4, 5), false), true).is_ok(), "a host's compatibility context is fine");
        assert!(check_version(&info((4, 3), true), false).is_ok());
    }
}
