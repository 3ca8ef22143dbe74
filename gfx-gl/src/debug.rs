//! KHR_debug (core in GL 4.3): the message callback, error counting, debug groups and labels.

use crate::gl;
use std::cell::{Cell, RefCell};
use std::ffi::{c_void, CStr, CString};

use gl::types::{GLchar, GLenum, GLsizei, GLuint};

/// How many recent messages are kept for error reports.
const KEEP_MESSAGES: usize = 64;

/// Collects KHR_debug messages and counts errors.
pub struct DebugState {
    enabled: bool,
    muted: Cell<bool>,
    errors: Cell<u32>,
    messages: RefCell<Vec<String>>,
}

impl DebugState {
    pub(crate) fn new(enabled: bool) -> Self {
        DebugState { enabled, muted: Cell::new(false), errors: Cell::new(0), messages: RefCell::new(Vec::new()) }
    }

    /// True when the callback is installed (debug builds by default).
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// Number of `GL_DEBUG_TYPE_ERROR` messages since the last check.
    pub fn error_count(&self) -> u32 {
        self.errors.get()
    }

    /// The most recent messages (at most 64), oldest first.
    pub fn recent_messages(&self) -> Vec<String> {
        self.messages.borrow().clone()
    }

    pub(crate) fn install(&self) {
        if !self.enabled {
            return;
        }
        unsafe {
            gl::Enable(gl::DEBUG_OUTPUT);
            gl::Enable(gl::DEBUG_OUTPUT_SYNCHRONOUS);
            gl::DebugMessageCallback(Some(callback), self as *const DebugState as *const c_void);
            gl::DebugMessageControl(gl::DONT_CARE, gl::DONT_CARE, gl::DONT_CARE, 0, std::ptr::null(), gl::TRUE);
        }
    }

    /// Runs `f`, a call that may fail on purpose (probing a foreign name), without counting or
    /// printing its GL error, and clears the `glGetError` flag it set.
    pub(crate) fn muted<R>(&self, f: impl FnOnce() -> R) -> R {
        self.muted.set(true);
        let r = f();
        unsafe { gl::GetError() };
        self.muted.set(false);
        r
    }

    fn record(&self, source: GLenum, gltype: GLenum, severity: GLenum, text: String) {
        if self.muted.get() {
            return;
        }
        // Compile errors arrive through the shader log as `GlError::Compile`; they are not API
        // errors of the program using GL.
        let is_error = gltype == gl::DEBUG_TYPE_ERROR && source != gl::DEBUG_SOURCE_SHADER_COMPILER;
        if source == gl::DEBUG_SOURCE_SHADER_COMPILER {
            return;
        }
        if is_error {
            self.errors.set(self.errors.get() + 1);
        }
        if is_error || severity == gl::DEBUG_SEVERITY_HIGH || severity == gl::DEBUG_SEVERITY_MEDIUM {
            eprintln!("[gl {}] {text}", type_name(gltype));
        }
        if severity != gl::DEBUG_SEVERITY_NOTIFICATION || is_error {
            let mut m = self.messages.borrow_mut();
            if m.len() == KEEP_MESSAGES {
                m.remove(0);
            }
            m.push(text);
        }
    }

    /// Drains `glGetError` and the callback's error count. `Err` lists what was seen.
    pub(crate) fn check_and_reset(&self) -> Result<(), String> {
        let mut codes = Vec::new();
        loop {
            let e = unsafe { gl::GetError() };
            if e == gl::NO_ERROR || codes.len() > 16 {
                break;
            }
            codes.push(error_name(e));
        }
        let n = self.errors.replace(0);
        if n == 0 && codes.is_empty() {
            return Ok(());
        }
        Err(format!(
            "GL errors: {n} from KHR_debug, glGetError: {codes:?}; recent messages:\n{}",
            self.messages.borrow().join("\n")
        ))
    }
}

extern "system" fn callback(
    source: GLenum,
    gltype: GLenum,
    id: GLuint,
    severity: GLenum,
    _length: GLsizei,
    message: *const GLchar,
    user: *mut c_void,
) {
    if user.is_null() || message.is_null() {
        return;
    }
    // SAFETY: `user` is the `DebugState` boxed in the context, unhooked before it is freed; the
    // callback is synchronous, so it runs on the context's thread.
    let state = unsafe { &*(user as *const DebugState) };
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy();
    if gltype == gl::DEBUG_TYPE_PUSH_GROUP || gltype == gl::DEBUG_TYPE_POP_GROUP {
        return;
    }
    state.record(source, gltype, severity, format!("#{id}: {text}"));
}

fn type_name(t: GLenum) -> &'static str {
    match t {
        gl::DEBUG_TYPE_ERROR => "error",
        gl::DEBUG_TYPE_DEPRECATED_BEHAVIOR => "deprecated",
        gl::DEBUG_TYPE_UNDEFINED_BEHAVIOR => "undefined",
        gl::DEBUG_TYPE_PERFORMANCE => "performance",
        gl::DEBUG_TYPE_PORTABILITY => "portability",
        _ => "message",
    }
}

fn error_name(e: GLenum) -> String {
    match e {
        gl::INVALID_ENUM => "GL_INVALID_ENUM".into(),
        gl::INVALID_VALUE => "GL_INVALID_VALUE".into(),
        gl::INVALID_OPERATION => "GL_INVALID_OPERATION".into(),
        gl::INVALID_FRAMEBUFFER_OPERATION => "GL_INVALID_FRAMEBUFFER_OPERATION".into(),
        gl::OUT_OF_MEMORY => "GL_OUT_OF_MEMORY".into(),
        other => format!("0x{other:04x}"),
    }
}

/// A KHR_debug group, popped when dropped. Wrap each pass in one so that captures (RenderDoc,
/// apitrace) show the pass structure.
#[must_use = "the group ends when this value is dropped"]
pub struct DebugGroup(());

impl DebugGroup {
    /// Pushes a debug group named `name`.
    pub fn new(name: &str) -> DebugGroup {
        let c = CString::new(name).unwrap_or_default();
        unsafe { gl::PushDebugGroup(gl::DEBUG_SOURCE_APPLICATION, 0, -1, c.as_ptr()) };
        DebugGroup(())
    }
}

impl Drop for DebugGroup {
    fn drop(&mut self) {
        unsafe { gl::PopDebugGroup() };
    }
}

/// Labels a GL object (`GL_BUFFER`, `GL_TEXTURE`, `GL_PROGRAM`, ...) for debuggers and messages.
pub fn label(identifier: GLenum, name: GLuint, label: &str) {
    if label.is_empty() {
        return;
    }
    let c = CString::new(label).unwrap_or_default();
    unsafe { gl::ObjectLabel(identifier, name, -1, c.as_ptr()) };
}
