//! The GL state contract: one save/restore guard for every public pass.
//!
//! [`StateGuard::new`] (through [`Context::guard`]) records the host's GL state, then sets the
//! baseline every glfx pass assumes: no scissor, stencil, blending, depth test, culling, depth
//! clamp, polygon offset, logic op, clip distances, rasterizer discard, primitive restart,
//! alpha-to-coverage or sample mask; fill polygons; all colour channels and depth writable;
//! `GL_FRAMEBUFFER_SRGB` off; `GL_TEXTURE_CUBE_MAP_SEAMLESS` on; GL's default depth, blend, cull, front-face and polygon-offset
//! functions; the `[0, 1]` depth range; where the context has `glClipControl`, the lower-left
//! clip origin and the `[-1, 1]` depth mode; no VAO, program, pixel buffer or sampler bound; default pixel-store state;
//! texture unit 0 active. Dropping the guard writes every recorded value back.
//!
//! What is recorded is listed in [`Saved`]: framebuffer bindings, viewport, scissor box, the
//! enables above, depth/blend/cull/polygon funcs and modes, the depth range, colour and depth
//! masks, clear values, program, VAO, the generic and indexed (0..[`SAVED_BUFFER_INDICES`]) uniform and
//! storage buffer bindings, pixel-store state, the active unit, the 2-D texture, cube map and
//! sampler on units 0..[`SAVED_UNITS`], seamless cube map filtering, unit 0's multisample texture, and the clip origin and depth mode
//! where they exist.
//!
//! **Record once.** Guards nest: only the outermost one of a context records and restores, so a
//! post chain of four effects costs one record and one restore, not four. Recording is one
//! burst of `glGet*` calls at the start of the pass, before any command is issued: on a driver
//! with a command thread (NVIDIA's threaded optimisation, Mesa's glthread) the first `glGet`
//! waits for the thread to drain, and nothing is queued yet, so the wait is the host's own
//! pending work and happens once per public call, never between passes. A shadow cache could
//! avoid even that, but it would be wrong the moment the host changed state behind it, and the
//! host always does. `gl_calls_per_guard` in the tests counts the calls; `docs/HOST.md` gives
//! the measured time.

use crate::gl;
use std::cell::{Cell, RefCell};

use gl::types::{GLboolean, GLenum, GLfloat, GLint, GLuint};

use crate::context::Context;

/// Texture units whose 2-D binding and sampler are recorded (glfx passes use units below this).
pub const SAVED_UNITS: u32 = 12;
/// Indexed uniform and storage buffer binding points recorded (glfx uses binding 0 and 1).
pub const SAVED_BUFFER_INDICES: u32 = 2;

/// Capabilities recorded and switched off by the baseline.
const CAPS: [GLenum; 14] = [
    gl::SCISSOR_TEST,
    gl::STENCIL_TEST,
    gl::BLEND,
    gl::DEPTH_TEST,
    gl::CULL_FACE,
    gl::DEPTH_CLAMP,
    gl::POLYGON_OFFSET_FILL,
    gl::COLOR_LOGIC_OP,
    gl::RASTERIZER_DISCARD,
    gl::PRIMITIVE_RESTART,
    gl::PRIMITIVE_RESTART_FIXED_INDEX,
    gl::SAMPLE_ALPHA_TO_COVERAGE,
    gl::SAMPLE_MASK,
    gl::FRAMEBUFFER_SRGB,
];
/// `GL_CLIP_DISTANCE0..` recorded and switched off.
const CLIP_DISTANCES: u32 = 8;

/// Integer state read with `glGetIntegerv` and written back by [`restore_int`].
const INTS: [GLenum; 26] = [
    gl::DRAW_FRAMEBUFFER_BINDING,
    gl::READ_FRAMEBUFFER_BINDING,
    gl::CURRENT_PROGRAM,
    gl::VERTEX_ARRAY_BINDING,
    gl::ARRAY_BUFFER_BINDING,
    gl::DRAW_INDIRECT_BUFFER_BINDING,
    gl::UNIFORM_BUFFER_BINDING,
    gl::SHADER_STORAGE_BUFFER_BINDING,
    gl::PIXEL_PACK_BUFFER_BINDING,
    gl::PIXEL_UNPACK_BUFFER_BINDING,
    gl::DEPTH_FUNC,
    gl::BLEND_SRC_RGB,
    gl::BLEND_DST_RGB,
    gl::BLEND_SRC_ALPHA,
    gl::BLEND_DST_ALPHA,
    gl::BLEND_EQUATION_RGB,
    gl::BLEND_EQUATION_ALPHA,
    gl::CULL_FACE_MODE,
    gl::FRONT_FACE,
    gl::UNPACK_ALIGNMENT,
    gl::UNPACK_ROW_LENGTH,
    gl::UNPACK_SKIP_ROWS,
    gl::UNPACK_SKIP_PIXELS,
    gl::PACK_ALIGNMENT,
    gl::PACK_ROW_LENGTH,
    gl::ACTIVE_TEXTURE,
];

/// Everything a guard records.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Saved {
    caps: Vec<bool>,
    clip: Vec<bool>,
    ints: Vec<GLint>,
    viewport: [GLint; 4],
    scissor: [GLint; 4],
    polygon_mode: [GLint; 2],
    color_mask: [GLboolean; 4],
    depth_mask: GLboolean,
    blend_color: [GLfloat; 4],
    clear_color: [GLfloat; 4],
    clear_depth: [GLfloat; 1],
    depth_range: [f64; 2],
    polygon_offset: [GLfloat; 2],
    /// Per unit: the 2-D texture, the cube map and the sampler.
    units: Vec<(GLint, GLint, GLint)>,
    /// `GL_TEXTURE_CUBE_MAP_SEAMLESS` (the baseline turns it on).
    seamless: bool,
    /// Unit 0's `GL_TEXTURE_2D_MULTISAMPLE` binding (glfx binds multisample textures there only).
    multisample0: GLint,
    /// (target, index) -> (buffer, start, size)
    indexed: Vec<(GLenum, GLuint, [GLint; 3])>,
    /// `GL_CLIP_ORIGIN` and `GL_CLIP_DEPTH_MODE`, where the context has `glClipControl`.
    clip_control: Option<[GLint; 2]>,
}

/// Per-context guard bookkeeping (nesting depth and the outermost record).
#[derive(Default)]
pub(crate) struct StateTracker {
    depth: Cell<u32>,
    saved: RefCell<Option<Saved>>,
    records: Cell<u64>,
    /// Units on which glfx bound a non-zero sampler (bit per unit).
    sampled: Cell<u32>,
}

/// The kinds of GL name a recorded binding can hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Texture,
    Framebuffer,
    Program,
    VertexArray,
    Buffer,
    Sampler,
}

impl StateTracker {
    /// Binds `sampler` on `unit`, skipping the call when both it and the unit's are 0.
    pub(crate) fn bind_sampler(&self, unit: u32, sampler: GLuint) {
        let bit = 1u32 << unit.min(31);
        if sampler == 0 && self.sampled.get() & bit == 0 {
            return;
        }
        unsafe { gl::BindSampler(unit, sampler) };
        let m = self.sampled.get();
        self.sampled.set(if sampler == 0 { m & !bit } else { m | bit });
    }

    /// A glfx object named `id` is being deleted inside a guard: GL unbinds it, so a recorded
    /// binding of that name must come back as 0, not as a dangling name.
    pub(crate) fn forget(&self, kind: Kind, id: GLuint) {
        if self.depth.get() == 0 || id == 0 {
            return;
        }
        if let Some(s) = self.saved.borrow_mut().as_mut() {
            s.forget(kind, id as GLint);
        }
    }
}

/// Restores the recorded GL state when dropped. See the module documentation.
#[must_use = "the state is restored when the guard is dropped"]
pub struct StateGuard {
    ctx: Context,
}

impl Context {
    /// Records the GL state (outermost guard only) and sets glfx's baseline; the state comes back
    /// when the guard drops. Every public pass of the glfx-effects crate holds one.
    pub fn guard(&self) -> StateGuard {
        StateGuard::new(self)
    }

    /// How many times an outermost guard has recorded the state (for tests and the bench).
    pub fn state_records(&self) -> u64 {
        self.state().records.get()
    }
}

impl StateGuard {
    /// See [`Context::guard`].
    pub fn new(ctx: &Context) -> StateGuard {
        let t = ctx.state();
        if t.depth.get() == 0 {
            let clip_control = ctx.info().clip_control;
            *t.saved.borrow_mut() = Some(Saved::record(clip_control));
            t.records.set(t.records.get() + 1);
            baseline(clip_control);
            t.sampled.set(0);
        }
        t.depth.set(t.depth.get() + 1);
        StateGuard { ctx: ctx.clone() }
    }
}

impl Drop for StateGuard {
    fn drop(&mut self) {
        let t = self.ctx.state();
        t.depth.set(t.depth.get().saturating_sub(1));
        if t.depth.get() == 0 {
            if let Some(s) = t.saved.borrow_mut().take() {
                s.restore();
            }
        }
    }
}

fn get_i(name: GLenum) -> GLint {
    let mut v = 0;
    unsafe { gl::GetIntegerv(name, &mut v) };
    v
}

fn enable(cap: GLenum, on: bool) {
    unsafe {
        if on {
            gl::Enable(cap)
        } else {
            gl::Disable(cap)
        }
    }
}

impl Saved {
    /// Reads the recorded state from the current context; `clip_control` when it has
    /// `glClipControl` ([`crate::GlInfo::clip_control`]).
    pub fn record(clip_control: bool) -> Saved {
        let mut s = Saved {
            caps: CAPS.iter().map(|&c| unsafe { gl::IsEnabled(c) } == gl::TRUE).collect(),
            clip: (0..CLIP_DISTANCES).map(|i| unsafe { gl::IsEnabled(gl::CLIP_DISTANCE0 + i) } == gl::TRUE).collect(),
            ints: INTS.iter().map(|&n| get_i(n)).collect(),
            clip_control: clip_control.then(|| [get_i(gl::CLIP_ORIGIN), get_i(gl::CLIP_DEPTH_MODE)]), // GL 4.5 where present (GlInfo::clip_control)
            ..Saved::default()
        };
        // A current program already deleted (GL keeps it until it is no longer current) is gone
        // the moment the baseline unbinds it: it comes back as 0, as it would for the host.
        let program = INTS.iter().position(|&n| n == gl::CURRENT_PROGRAM).unwrap_or(0);
        if s.ints[program] != 0 {
            let mut deleted = 0;
            unsafe { gl::GetProgramiv(s.ints[program] as GLuint, gl::DELETE_STATUS, &mut deleted) };
            if deleted != 0 {
                s.ints[program] = 0;
            }
        }
        unsafe {
            s.seamless = gl::IsEnabled(gl::TEXTURE_CUBE_MAP_SEAMLESS) == gl::TRUE;
            gl::GetIntegerv(gl::VIEWPORT, s.viewport.as_mut_ptr());
            gl::GetIntegerv(gl::SCISSOR_BOX, s.scissor.as_mut_ptr());
            gl::GetIntegerv(gl::POLYGON_MODE, s.polygon_mode.as_mut_ptr());
            gl::GetBooleanv(gl::COLOR_WRITEMASK, s.color_mask.as_mut_ptr());
            gl::GetBooleanv(gl::DEPTH_WRITEMASK, &mut s.depth_mask);
            gl::GetFloatv(gl::BLEND_COLOR, s.blend_color.as_mut_ptr());
            gl::GetFloatv(gl::COLOR_CLEAR_VALUE, s.clear_color.as_mut_ptr());
            gl::GetFloatv(gl::DEPTH_CLEAR_VALUE, s.clear_depth.as_mut_ptr());
            gl::GetDoublev(gl::DEPTH_RANGE, s.depth_range.as_mut_ptr());
            gl::GetFloatv(gl::POLYGON_OFFSET_FACTOR, &mut s.polygon_offset[0]);
            gl::GetFloatv(gl::POLYGON_OFFSET_UNITS, &mut s.polygon_offset[1]);
            for u in 0..SAVED_UNITS {
                gl::ActiveTexture(gl::TEXTURE0 + u);
                s.units.push((
                    get_i(gl::TEXTURE_BINDING_2D),
                    get_i(gl::TEXTURE_BINDING_CUBE_MAP),
                    get_i(gl::SAMPLER_BINDING),
                ));
                if u == 0 {
                    s.multisample0 = get_i(gl::TEXTURE_BINDING_2D_MULTISAMPLE);
                }
            }
            let active = s.ints[INTS.len() - 1];
            gl::ActiveTexture(active as GLenum);
            for (target, binding, start, size) in [
                (gl::UNIFORM_BUFFER, gl::UNIFORM_BUFFER_BINDING, gl::UNIFORM_BUFFER_START, gl::UNIFORM_BUFFER_SIZE),
                (
                    gl::SHADER_STORAGE_BUFFER,
                    gl::SHADER_STORAGE_BUFFER_BINDING,
                    gl::SHADER_STORAGE_BUFFER_START,
                    gl::SHADER_STORAGE_BUFFER_SIZE,
                ),
            ] {
                for i in 0..SAVED_BUFFER_INDICES {
                    let mut v = [0; 3];
                    gl::GetIntegeri_v(binding, i, &mut v[0]);
                    gl::GetIntegeri_v(start, i, &mut v[1]);
                    gl::GetIntegeri_v(size, i, &mut v[2]);
                    s.indexed.push((target, i, v));
                }
            }
        }
        s
    }

    fn forget(&mut self, kind: Kind, id: GLint) {
        let names: &[GLenum] = match kind {
            Kind::Framebuffer => &[gl::DRAW_FRAMEBUFFER_BINDING, gl::READ_FRAMEBUFFER_BINDING],
            Kind::Program => &[gl::CURRENT_PROGRAM],
            Kind::VertexArray => &[gl::VERTEX_ARRAY_BINDING],
            Kind::Buffer => &[
                gl::ARRAY_BUFFER_BINDING,
                gl::DRAW_INDIRECT_BUFFER_BINDING,
                gl::UNIFORM_BUFFER_BINDING,
                gl::SHADER_STORAGE_BUFFER_BINDING,
                gl::PIXEL_PACK_BUFFER_BINDING,
                gl::PIXEL_UNPACK_BUFFER_BINDING,
            ],
            Kind::Texture | Kind::Sampler => &[],
        };
        for (n, v) in INTS.iter().zip(self.ints.iter_mut()) {
            if names.contains(n) && *v == id {
                *v = 0;
            }
        }
        if kind == Kind::Texture && self.multisample0 == id {
            self.multisample0 = 0;
        }
        for (tex, cube, sampler) in &mut self.units {
            let slots = match kind {
                Kind::Texture => vec![tex, cube],
                Kind::Sampler => vec![sampler],
                _ => vec![],
            };
            for slot in slots.into_iter().filter(|s| **s == id) {
                *slot = 0;
            }
        }
        if kind == Kind::Buffer {
            for (_, _, v) in &mut self.indexed {
                if v[0] == id {
                    *v = [0; 3];
                }
            }
        }
    }

    /// Writes the recorded state back.
    pub fn restore(&self) {
        for (&cap, &on) in CAPS.iter().zip(&self.caps) {
            enable(cap, on);
        }
        for (i, &on) in self.clip.iter().enumerate() {
            enable(gl::CLIP_DISTANCE0 + i as u32, on);
        }
        enable(gl::TEXTURE_CUBE_MAP_SEAMLESS, self.seamless);
        if let Some([origin, depth_mode]) = self.clip_control {
            unsafe { gl::ClipControl(origin as GLenum, depth_mode as GLenum) }; // GL 4.5 where present (GlInfo::clip_control)
        }
        unsafe {
            for &(target, i, [buffer, start, size]) in &self.indexed {
                if buffer != 0 && size > 0 {
                    gl::BindBufferRange(target, i, buffer as GLuint, start as isize, size as isize);
                } else {
                    gl::BindBufferBase(target, i, buffer as GLuint);
                }
            }
            for (u, &(tex, cube, sampler)) in self.units.iter().enumerate() {
                gl::ActiveTexture(gl::TEXTURE0 + u as u32);
                gl::BindTexture(gl::TEXTURE_2D, tex as GLuint);
                gl::BindTexture(gl::TEXTURE_CUBE_MAP, cube as GLuint);
                if u == 0 {
                    gl::BindTexture(gl::TEXTURE_2D_MULTISAMPLE, self.multisample0 as GLuint);
                }
                gl::BindSampler(u as u32, sampler as GLuint);
            }
            gl::DepthRange(self.depth_range[0], self.depth_range[1]);
            gl::Viewport(self.viewport[0], self.viewport[1], self.viewport[2], self.viewport[3]);
            gl::Scissor(self.scissor[0], self.scissor[1], self.scissor[2], self.scissor[3]);
            // Core profiles keep one mode for both faces.
            gl::PolygonMode(gl::FRONT_AND_BACK, self.polygon_mode[0] as GLenum);
            let m = self.color_mask;
            gl::ColorMask(m[0], m[1], m[2], m[3]);
            gl::DepthMask(self.depth_mask);
            let c = self.blend_color;
            gl::BlendColor(c[0], c[1], c[2], c[3]);
            let c = self.clear_color;
            gl::ClearColor(c[0], c[1], c[2], c[3]);
            gl::ClearDepth(self.clear_depth[0] as f64);
            gl::PolygonOffset(self.polygon_offset[0], self.polygon_offset[1]);
        }
        for (&name, &v) in INTS.iter().zip(&self.ints) {
            restore_int(name, v, &self.ints);
        }
    }
}

fn ints_of(all: &[GLint], name: GLenum) -> GLint {
    INTS.iter().position(|&n| n == name).map_or(0, |i| all[i])
}

/// Writes one entry of [`INTS`] back. Paired values (blend funcs and equations) are written by
/// their first member.
fn restore_int(name: GLenum, v: GLint, all: &[GLint]) {
    let u = v as GLuint;
    unsafe {
        match name {
            gl::DRAW_FRAMEBUFFER_BINDING => gl::BindFramebuffer(gl::DRAW_FRAMEBUFFER, u),
            gl::READ_FRAMEBUFFER_BINDING => gl::BindFramebuffer(gl::READ_FRAMEBUFFER, u),
            gl::CURRENT_PROGRAM => gl::UseProgram(u),
            gl::VERTEX_ARRAY_BINDING => gl::BindVertexArray(u),
            gl::ARRAY_BUFFER_BINDING => gl::BindBuffer(gl::ARRAY_BUFFER, u),
            gl::DRAW_INDIRECT_BUFFER_BINDING => gl::BindBuffer(gl::DRAW_INDIRECT_BUFFER, u),
            gl::UNIFORM_BUFFER_BINDING => gl::BindBuffer(gl::UNIFORM_BUFFER, u),
            gl::SHADER_STORAGE_BUFFER_BINDING => gl::BindBuffer(gl::SHADER_STORAGE_BUFFER, u),
            gl::PIXEL_PACK_BUFFER_BINDING => gl::BindBuffer(gl::PIXEL_PACK_BUFFER, u),
            gl::PIXEL_UNPACK_BUFFER_BINDING => gl::BindBuffer(gl::PIXEL_UNPACK_BUFFER, u),
            gl::DEPTH_FUNC => gl::DepthFunc(u),
            gl::BLEND_SRC_RGB => gl::BlendFuncSeparate(
                u,
                ints_of(all, gl::BLEND_DST_RGB) as GLenum,
                ints_of(all, gl::BLEND_SRC_ALPHA) as GLenum,
                ints_of(all, gl::BLEND_DST_ALPHA) as GLenum,
            ),
            gl::BLEND_EQUATION_RGB => gl::BlendEquationSeparate(u, ints_of(all, gl::BLEND_EQUATION_ALPHA) as GLenum),
            gl::CULL_FACE_MODE => gl::CullFace(u),
            gl::FRONT_FACE => gl::FrontFace(u),
            gl::UNPACK_ALIGNMENT
            | gl::UNPACK_ROW_LENGTH
            | gl::UNPACK_SKIP_ROWS
            | gl::UNPACK_SKIP_PIXELS
            | gl::PACK_ALIGNMENT
            | gl::PACK_ROW_LENGTH => gl::PixelStorei(name, v),
            gl::ACTIVE_TEXTURE => gl::ActiveTexture(u),
            _ => {}
        }
    }
}

/// The state every glfx pass assumes (see the module documentation).
fn baseline(clip_control: bool) {
    for &cap in &CAPS {
        enable(cap, false);
    }
    if clip_control {
        // GL's default origin and depth mode: a host's upper-left origin would flip every pass,
        // and its zero-to-one mode would move every depth glfx writes or tests.
        unsafe { gl::ClipControl(gl::LOWER_LEFT, gl::NEGATIVE_ONE_TO_ONE) }; // GL 4.5 where present (GlInfo::clip_control)
    }
    for i in 0..CLIP_DISTANCES {
        enable(gl::CLIP_DISTANCE0 + i, false);
    }
    // Cube maps filter across face edges (image-based lighting reads them at every mip).
    enable(gl::TEXTURE_CUBE_MAP_SEAMLESS, true);
    unsafe {
        gl::ColorMask(gl::TRUE, gl::TRUE, gl::TRUE, gl::TRUE);
        gl::DepthMask(gl::TRUE);
        gl::PolygonMode(gl::FRONT_AND_BACK, gl::FILL);
        gl::FrontFace(gl::CCW);
        gl::CullFace(gl::BACK);
        gl::DepthFunc(gl::LESS);
        gl::BlendEquation(gl::FUNC_ADD);
        gl::BlendFunc(gl::ONE, gl::ZERO);
        gl::PolygonOffset(0.0, 0.0);
        gl::DepthRange(0.0, 1.0);
        gl::BindVertexArray(0);
        gl::UseProgram(0);
        gl::BindBuffer(gl::PIXEL_PACK_BUFFER, 0);
        gl::BindBuffer(gl::PIXEL_UNPACK_BUFFER, 0);
        for name in [gl::UNPACK_ROW_LENGTH, gl::UNPACK_SKIP_ROWS, gl::UNPACK_SKIP_PIXELS, gl::PACK_ROW_LENGTH] {
            gl::PixelStorei(name, 0);
        }
        gl::PixelStorei(gl::UNPACK_ALIGNMENT, 4);
        gl::PixelStorei(gl::PACK_ALIGNMENT, 4);
        for u in 0..SAVED_UNITS {
            gl::BindSampler(u, 0);
        }
        gl::ActiveTexture(gl::TEXTURE0);
    }
}
