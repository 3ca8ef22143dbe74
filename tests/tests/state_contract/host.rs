//! A "host" that sets about 45 pieces of GL state to non-default values with raw `gl` calls, and
//! an independent read-back of all of them. The read-back does not use glfx-gl's guard code, so
//! a piece the guard forgets shows up here as a difference.

use glfx_gl::gl;
use glfx_gl::gl::types::{GLenum, GLuint};

/// GL objects of the host's own, made and deleted with raw calls.
pub struct Host {
    fbos: [GLuint; 2],
    textures: Vec<GLuint>,
    samplers: [GLuint; 2],
    vao: GLuint,
    buffers: [GLuint; 3],
    program: GLuint,
    /// A multisample texture the host keeps bound on unit 0 (glfx's MSAA resolve binds one there).
    multisample: GLuint,
    /// Cube maps the host keeps bound on units 0..12 (image-based lighting binds cubes).
    cubes: Vec<GLuint>,
}

fn shader(kind: GLenum, src: &str) -> GLuint {
    unsafe {
        let s = gl::CreateShader(kind);
        let c = std::ffi::CString::new(src).unwrap();
        gl::ShaderSource(s, 1, &c.as_ptr(), std::ptr::null());
        gl::CompileShader(s);
        s
    }
}

impl Host {
    /// Creates the host's objects (which leaves GL state changed; call [`Host::set`] after).
    pub fn new() -> Host {
        let mut h = Host {
            fbos: [0; 2],
            textures: vec![0; 14],
            samplers: [0; 2],
            vao: 0,
            buffers: [0; 3],
            program: 0,
            multisample: 0,
            cubes: vec![0; 12],
        };
        unsafe {
            gl::GenTextures(1, &mut h.multisample);
            gl::BindTexture(gl::TEXTURE_2D_MULTISAMPLE, h.multisample);
            gl::TexStorage2DMultisample(gl::TEXTURE_2D_MULTISAMPLE, 4, gl::RGBA8, 16, 16, gl::TRUE);
            gl::BindTexture(gl::TEXTURE_2D_MULTISAMPLE, 0);
            gl::GenTextures(12, h.cubes.as_mut_ptr());
            for &c in &h.cubes {
                gl::BindTexture(gl::TEXTURE_CUBE_MAP, c);
                gl::TexStorage2D(gl::TEXTURE_CUBE_MAP, 1, gl::RGBA8, 4, 4);
            }
            gl::BindTexture(gl::TEXTURE_CUBE_MAP, 0);
            gl::GenTextures(14, h.textures.as_mut_ptr());
            for &t in &h.textures {
                gl::BindTexture(gl::TEXTURE_2D, t);
                gl::TexStorage2D(gl::TEXTURE_2D, 1, gl::RGBA8, 16, 16);
            }
            gl::GenFramebuffers(2, h.fbos.as_mut_ptr());
            for (i, &f) in h.fbos.iter().enumerate() {
                gl::BindFramebuffer(gl::FRAMEBUFFER, f);
                gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, gl::TEXTURE_2D, h.textures[12 + i], 0);
            }
            gl::GenSamplers(2, h.samplers.as_mut_ptr());
            for &s in &h.samplers {
                gl::SamplerParameteri(s, gl::TEXTURE_MIN_FILTER, gl::NEAREST_MIPMAP_NEAREST as i32);
            }
            gl::GenVertexArrays(1, &mut h.vao);
            gl::GenBuffers(3, h.buffers.as_mut_ptr());
            for &b in &h.buffers {
                gl::BindBuffer(gl::ARRAY_BUFFER, b);
                gl::BufferData(gl::ARRAY_BUFFER, 256, std::ptr::null(), gl::STATIC_DRAW);
            }
            let vs = shader(gl::VERTEX_SHADER, "#version 430 core\nvoid main() { gl_Position = vec4(0.0); }\n");
            let fs = shader(gl::FRAGMENT_SHADER, "#version 430 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n");
            h.program = gl::CreateProgram();
            gl::AttachShader(h.program, vs);
            gl::AttachShader(h.program, fs);
            gl::LinkProgram(h.program);
            gl::DeleteShader(vs);
            gl::DeleteShader(fs);
        }
        h
    }

    /// Sets the host's state: every value differs from GL's default, and several (scissor,
    /// colour mask, blending, rasterizer discard, polygon mode, culling, sRGB) would spoil a
    /// pass that relied on the defaults.
    pub fn set(&self) {
        unsafe {
            gl::BindFramebuffer(gl::DRAW_FRAMEBUFFER, self.fbos[0]);
            gl::BindFramebuffer(gl::READ_FRAMEBUFFER, self.fbos[1]);
            gl::Viewport(3, 5, 7, 9);
            gl::Scissor(1, 2, 3, 4);
            for cap in HOST_CAPS {
                gl::Enable(cap);
            }
            gl::ColorMask(gl::TRUE, gl::FALSE, gl::TRUE, gl::FALSE);
            gl::DepthMask(gl::FALSE);
            gl::DepthFunc(gl::GREATER);
            gl::BlendFuncSeparate(gl::SRC_ALPHA, gl::ONE, gl::ZERO, gl::DST_COLOR);
            gl::BlendEquationSeparate(gl::MAX, gl::FUNC_SUBTRACT);
            gl::BlendColor(0.1, 0.2, 0.3, 0.4);
            gl::CullFace(gl::FRONT);
            gl::FrontFace(gl::CW);
            gl::PolygonMode(gl::FRONT_AND_BACK, gl::LINE);
            gl::PolygonOffset(1.5, 2.5);
            gl::ClearColor(0.5, 0.25, 0.125, 0.75);
            gl::ClearDepth(0.25);
            gl::StencilFunc(gl::EQUAL, 3, 0xff);
            gl::StencilMask(0x0f);
            gl::LineWidth(1.0);
            gl::UseProgram(self.program);
            gl::BindVertexArray(self.vao);
            gl::BindBuffer(gl::ARRAY_BUFFER, self.buffers[0]);
            gl::BindBuffer(gl::DRAW_INDIRECT_BUFFER, self.buffers[1]);
            gl::BindBufferBase(gl::SHADER_STORAGE_BUFFER, 0, self.buffers[2]);
            gl::BindBufferRange(gl::UNIFORM_BUFFER, 1, self.buffers[1], 0, 64);
            for u in 0..12 {
                gl::ActiveTexture(gl::TEXTURE0 + u);
                gl::BindTexture(gl::TEXTURE_2D, self.textures[u as usize]);
                gl::BindTexture(gl::TEXTURE_CUBE_MAP, self.cubes[u as usize]);
            }
            gl::ActiveTexture(gl::TEXTURE0);
            gl::BindTexture(gl::TEXTURE_2D_MULTISAMPLE, self.multisample);
            gl::BindSampler(0, self.samplers[0]);
            gl::BindSampler(4, self.samplers[1]);
            gl::ActiveTexture(gl::TEXTURE5);
            gl::PixelStorei(gl::UNPACK_ALIGNMENT, 1);
            gl::PixelStorei(gl::PACK_ALIGNMENT, 2);
            gl::PixelStorei(gl::UNPACK_ROW_LENGTH, 3);
            // A host with an upper-left origin and reverse-Z's depth range (GL 4.5; llvmpipe has it).
            if has_clip_control() {
                gl::ClipControl(gl::UPPER_LEFT, gl::ZERO_TO_ONE); // GL 4.5 where present (GlInfo::clip_control)
            }
            gl::DepthRange(0.25, 0.75);
        }
    }

    /// Puts GL back to its defaults (so a reference run sees a clean context).
    pub fn reset() {
        unsafe {
            gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
            for cap in HOST_CAPS {
                gl::Disable(cap);
            }
            gl::ColorMask(gl::TRUE, gl::TRUE, gl::TRUE, gl::TRUE);
            gl::DepthMask(gl::TRUE);
            gl::PolygonMode(gl::FRONT_AND_BACK, gl::FILL);
            gl::UseProgram(0);
            gl::BindVertexArray(0);
            for u in 0..8 {
                gl::BindSampler(u, 0);
            }
            gl::ActiveTexture(gl::TEXTURE0);
            gl::BindTexture(gl::TEXTURE_2D_MULTISAMPLE, 0);
            gl::PixelStorei(gl::UNPACK_ALIGNMENT, 4);
            gl::PixelStorei(gl::PACK_ALIGNMENT, 4);
            gl::PixelStorei(gl::UNPACK_ROW_LENGTH, 0);
            if has_clip_control() {
                gl::ClipControl(gl::LOWER_LEFT, gl::NEGATIVE_ONE_TO_ONE); // GL 4.5 where present (GlInfo::clip_control)
            }
            gl::DepthRange(0.0, 1.0);
        }
    }
}

/// The capabilities the host turns on (and `Host::reset` off).
const HOST_CAPS: [GLenum; 12] = [
    gl::SCISSOR_TEST,
    gl::BLEND,
    gl::DEPTH_TEST,
    gl::CULL_FACE,
    gl::STENCIL_TEST,
    gl::FRAMEBUFFER_SRGB,
    gl::POLYGON_OFFSET_FILL,
    gl::DEPTH_CLAMP,
    gl::RASTERIZER_DISCARD,
    gl::PRIMITIVE_RESTART,
    gl::SAMPLE_ALPHA_TO_COVERAGE,
    gl::CLIP_DISTANCE0,
];

impl Drop for Host {
    fn drop(&mut self) {
        Host::reset();
        unsafe {
            gl::DeleteFramebuffers(2, self.fbos.as_ptr());
            gl::DeleteTextures(self.textures.len() as i32, self.textures.as_ptr());
            gl::DeleteSamplers(2, self.samplers.as_ptr());
            gl::DeleteVertexArrays(1, &self.vao);
            gl::DeleteBuffers(3, self.buffers.as_ptr());
            gl::DeleteProgram(self.program);
            gl::DeleteTextures(1, &self.multisample);
            gl::DeleteTextures(self.cubes.len() as i32, self.cubes.as_ptr());
        }
    }
}

/// `glClipControl` exists (GL 4.5; llvmpipe has it): the host then moves the clip origin too.
fn has_clip_control() -> bool {
    gl::ClipControl::is_loaded() // GL 4.5 where present (GlInfo::clip_control)
}

/// Every piece of state the contract covers, read with `glGet*`, by name.
pub fn snapshot() -> Vec<(String, Vec<f64>)> {
    let mut out = Vec::new();
    let int = |name: &str, e: GLenum, n: usize, out: &mut Vec<(String, Vec<f64>)>| {
        let mut v = [0i32; 4];
        unsafe { gl::GetIntegerv(e, v.as_mut_ptr()) };
        out.push((name.to_string(), v[..n].iter().map(|&x| x as f64).collect()));
    };
    for (name, e, n) in [
        ("draw framebuffer", gl::DRAW_FRAMEBUFFER_BINDING, 1),
        ("read framebuffer", gl::READ_FRAMEBUFFER_BINDING, 1),
        ("viewport", gl::VIEWPORT, 4),
        ("scissor box", gl::SCISSOR_BOX, 4),
        ("program", gl::CURRENT_PROGRAM, 1),
        ("vertex array", gl::VERTEX_ARRAY_BINDING, 1),
        ("array buffer", gl::ARRAY_BUFFER_BINDING, 1),
        ("indirect buffer", gl::DRAW_INDIRECT_BUFFER_BINDING, 1),
        ("uniform buffer", gl::UNIFORM_BUFFER_BINDING, 1),
        ("storage buffer", gl::SHADER_STORAGE_BUFFER_BINDING, 1),
        ("depth func", gl::DEPTH_FUNC, 1),
        ("blend src rgb", gl::BLEND_SRC_RGB, 1),
        ("blend dst rgb", gl::BLEND_DST_RGB, 1),
        ("blend src alpha", gl::BLEND_SRC_ALPHA, 1),
        ("blend dst alpha", gl::BLEND_DST_ALPHA, 1),
        ("blend equation rgb", gl::BLEND_EQUATION_RGB, 1),
        ("blend equation alpha", gl::BLEND_EQUATION_ALPHA, 1),
        ("cull face mode", gl::CULL_FACE_MODE, 1),
        ("front face", gl::FRONT_FACE, 1),
        ("polygon mode", gl::POLYGON_MODE, 2),
        ("active texture", gl::ACTIVE_TEXTURE, 1),
        ("unpack alignment", gl::UNPACK_ALIGNMENT, 1),
        ("pack alignment", gl::PACK_ALIGNMENT, 1),
        ("unpack row length", gl::UNPACK_ROW_LENGTH, 1),
        ("stencil func", gl::STENCIL_FUNC, 1),
        ("stencil ref", gl::STENCIL_REF, 1),
        ("stencil writemask", gl::STENCIL_WRITEMASK, 1),
    ] {
        int(name, e, n, &mut out);
    }
    if has_clip_control() {
        int("clip origin", gl::CLIP_ORIGIN, 1, &mut out); // GL 4.5 where present (GlInfo::clip_control)
        int("clip depth mode", gl::CLIP_DEPTH_MODE, 1, &mut out); // GL 4.5 where present (GlInfo::clip_control)
    }
    for (name, e, n) in [
        ("blend color", gl::BLEND_COLOR, 4),
        ("clear color", gl::COLOR_CLEAR_VALUE, 4),
        ("clear depth", gl::DEPTH_CLEAR_VALUE, 1),
        ("depth range", gl::DEPTH_RANGE, 2),
        ("polygon offset factor", gl::POLYGON_OFFSET_FACTOR, 1),
        ("polygon offset units", gl::POLYGON_OFFSET_UNITS, 1),
    ] {
        let mut v = [0f32; 4];
        unsafe { gl::GetFloatv(e, v.as_mut_ptr()) };
        out.push((name.to_string(), v[..n].iter().map(|&x| x as f64).collect()));
    }
    let mut mask = [0u8; 4];
    let mut depth_mask = 0u8;
    unsafe {
        gl::GetBooleanv(gl::COLOR_WRITEMASK, mask.as_mut_ptr());
        gl::GetBooleanv(gl::DEPTH_WRITEMASK, &mut depth_mask);
    }
    out.push(("colour mask".into(), mask.iter().map(|&b| b as f64).collect()));
    out.push(("depth mask".into(), vec![depth_mask as f64]));
    for (name, cap) in [
        ("scissor test", gl::SCISSOR_TEST),
        ("blend", gl::BLEND),
        ("depth test", gl::DEPTH_TEST),
        ("cull face", gl::CULL_FACE),
        ("stencil test", gl::STENCIL_TEST),
        ("framebuffer sRGB", gl::FRAMEBUFFER_SRGB),
        ("polygon offset fill", gl::POLYGON_OFFSET_FILL),
        ("depth clamp", gl::DEPTH_CLAMP),
        ("rasterizer discard", gl::RASTERIZER_DISCARD),
        ("primitive restart", gl::PRIMITIVE_RESTART),
        ("alpha to coverage", gl::SAMPLE_ALPHA_TO_COVERAGE),
        ("clip distance 0", gl::CLIP_DISTANCE0),
        ("seamless cube maps", gl::TEXTURE_CUBE_MAP_SEAMLESS),
    ] {
        out.push((name.to_string(), vec![(unsafe { gl::IsEnabled(cap) } == gl::TRUE) as u8 as f64]));
    }
    units_and_indexed(&mut out);
    out
}

/// The 2-D texture and sampler of units 0..8 and the indexed buffer bindings 0..2. Reading a
/// unit needs `glActiveTexture`; the active unit is put back.
fn units_and_indexed(out: &mut Vec<(String, Vec<f64>)>) {
    unsafe {
        let mut active = 0;
        gl::GetIntegerv(gl::ACTIVE_TEXTURE, &mut active);
        for u in 0..12 {
            gl::ActiveTexture(gl::TEXTURE0 + u);
            let (mut t, mut s, mut c) = (0, 0, 0);
            gl::GetIntegerv(gl::TEXTURE_BINDING_2D, &mut t);
            gl::GetIntegerv(gl::SAMPLER_BINDING, &mut s);
            gl::GetIntegerv(gl::TEXTURE_BINDING_CUBE_MAP, &mut c);
            out.push((format!("unit {u} texture"), vec![t as f64]));
            out.push((format!("unit {u} cube map"), vec![c as f64]));
            out.push((format!("unit {u} sampler"), vec![s as f64]));
            if u == 0 {
                let mut m = 0;
                gl::GetIntegerv(gl::TEXTURE_BINDING_2D_MULTISAMPLE, &mut m);
                out.push(("unit 0 multisample texture".into(), vec![m as f64]));
            }
        }
        gl::ActiveTexture(active as GLenum);
        for (name, e) in [("uniform", gl::UNIFORM_BUFFER_BINDING), ("storage", gl::SHADER_STORAGE_BUFFER_BINDING)] {
            for i in 0..2 {
                let mut b = 0;
                gl::GetIntegeri_v(e, i, &mut b);
                out.push((format!("{name} binding {i}"), vec![b as f64]));
            }
        }
    }
}

/// Panics naming every piece of state that differs.
pub fn assert_unchanged(before: &[(String, Vec<f64>)], after: &[(String, Vec<f64>)], pass: &str) {
    let diffs: Vec<String> = before
        .iter()
        .zip(after)
        .filter(|(b, a)| b.1 != a.1)
        .map(|(b, a)| format!("  {}: {:?} -> {:?}", b.0, b.1, a.1))
        .collect();
    assert!(diffs.is_empty(), "{pass} changed the host's GL state:\n{}", diffs.join("\n"));
    assert!(before.len() >= 45, "the snapshot covers {} pieces of state", before.len());
}
