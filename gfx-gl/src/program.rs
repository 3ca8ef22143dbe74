//! Linked GLSL programs and their uniforms.

use crate::gl;
use std::cell::RefCell;
use std::collections::HashMap;
use std::ffi::CString;

use gl::types::{GLenum, GLint, GLuint};
use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::context::Context;
use crate::debug;
use crate::error::{GlError, Result};
use crate::preprocess::{Preprocessed, Stage, StageSource};

/// A linked program. Deleted on drop. Uniform locations are cached by name.
pub struct Program {
    ctx: Context,
    id: GLuint,
    name: String,
    locations: RefCell<HashMap<String, GLint>>,
}

impl Program {
    /// Compiles and links every stage of a preprocessed `.glsl` file. Compile errors carry the
    /// driver log with locations mapped back to the original `file:line`.
    pub fn new(ctx: &Context, pre: &Preprocessed) -> Result<Program> {
        let mut shaders = Vec::new();
        let result = (|| {
            for stage in &pre.stages {
                shaders.push(compile(&pre.name, stage)?);
            }
            link(&pre.name, &shaders)
        })();
        for s in shaders {
            unsafe { gl::DeleteShader(s) };
        }
        let id = result?;
        debug::label(gl::PROGRAM, id, &pre.name);
        ctx.track(1);
        Ok(Program { ctx: ctx.clone(), id, name: pre.name.clone(), locations: RefCell::new(HashMap::new()) })
    }

    /// Makes this the current program.
    pub fn bind(&self) {
        unsafe { gl::UseProgram(self.id) };
    }

    /// The location of uniform `name`, or -1 (GL ignores -1) when it is absent or optimised out.
    pub fn location(&self, name: &str) -> GLint {
        if let Some(&l) = self.locations.borrow().get(name) {
            return l;
        }
        let c = CString::new(name).unwrap_or_default();
        let l = unsafe { gl::GetUniformLocation(self.id, c.as_ptr()) };
        self.locations.borrow_mut().insert(name.to_owned(), l);
        l
    }

    /// Sets an `int` / `sampler` uniform. The program must be bound.
    pub fn set_i32(&self, name: &str, v: i32) {
        unsafe { gl::Uniform1i(self.location(name), v) };
    }

    /// Sets a `uint` uniform.
    pub fn set_u32(&self, name: &str, v: u32) {
        unsafe { gl::Uniform1ui(self.location(name), v) };
    }

    /// Sets a `float` uniform.
    pub fn set_f32(&self, name: &str, v: f32) {
        unsafe { gl::Uniform1f(self.location(name), v) };
    }

    /// Sets a `vec2` uniform.
    pub fn set_vec2(&self, name: &str, v: Vec2) {
        unsafe { gl::Uniform2f(self.location(name), v.x, v.y) };
    }

    /// Sets a `vec3` uniform.
    pub fn set_vec3(&self, name: &str, v: Vec3) {
        unsafe { gl::Uniform3f(self.location(name), v.x, v.y, v.z) };
    }

    /// Sets a `vec4` uniform.
    pub fn set_vec4(&self, name: &str, v: Vec4) {
        unsafe { gl::Uniform4f(self.location(name), v.x, v.y, v.z, v.w) };
    }

    /// Sets a `mat3` uniform.
    pub fn set_mat3(&self, name: &str, m: &glam::Mat3) {
        unsafe { gl::UniformMatrix3fv(self.location(name), 1, gl::FALSE, m.as_ref().as_ptr()) };
    }

    /// Sets a `mat4` uniform.
    pub fn set_mat4(&self, name: &str, m: &Mat4) {
        unsafe { gl::UniformMatrix4fv(self.location(name), 1, gl::FALSE, m.as_ref().as_ptr()) };
    }

    /// Sets a `float[]` uniform.
    pub fn set_f32_array(&self, name: &str, v: &[f32]) {
        unsafe { gl::Uniform1fv(self.location(name), v.len() as i32, v.as_ptr()) };
    }

    /// Sets a `vec4[]` uniform in one call.
    pub fn set_vec4_array(&self, name: &str, v: &[glam::Vec4]) {
        unsafe { gl::Uniform4fv(self.location(name), v.len() as i32, v.as_ptr() as *const f32) };
    }

    /// Sets an `ivec3` uniform.
    pub fn set_ivec3(&self, name: &str, v: [i32; 3]) {
        unsafe { gl::Uniform3i(self.location(name), v[0], v[1], v[2]) };
    }

    /// Dispatches a compute program (binds it first).
    pub fn dispatch(&self, x: u32, y: u32, z: u32) {
        self.bind();
        unsafe { gl::DispatchCompute(x, y, z) };
    }

    /// The top-level file name.
    pub fn name(&self) -> &str {
        &self.name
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

impl Drop for Program {
    fn drop(&mut self) {
        self.ctx.state().forget(crate::state::Kind::Program, self.id);
        unsafe { gl::DeleteProgram(self.id) };
        self.ctx.track(-1);
    }
}

fn stage_gl(s: Stage) -> (GLenum, &'static str) {
    match s {
        Stage::Vertex => (gl::VERTEX_SHADER, "vertex"),
        Stage::Geometry => (gl::GEOMETRY_SHADER, "geometry"),
        Stage::Fragment => (gl::FRAGMENT_SHADER, "fragment"),
        Stage::Compute => (gl::COMPUTE_SHADER, "compute"),
    }
}

fn compile(file: &str, stage: &StageSource) -> Result<GLuint> {
    let (kind, stage_name) = stage_gl(stage.stage);
    let src = CString::new(stage.source.as_str()).map_err(|_| GlError::Compile {
        file: file.into(),
        stage: stage_name,
        log: "source contains a NUL byte".into(),
    })?;
    unsafe {
        let id = gl::CreateShader(kind);
        gl::ShaderSource(id, 1, &src.as_ptr(), std::ptr::null());
        gl::CompileShader(id);
        let mut ok = 0;
        gl::GetShaderiv(id, gl::COMPILE_STATUS, &mut ok);
        if ok == 0 {
            let log = info_log(id, true);
            gl::DeleteShader(id);
            return Err(GlError::Compile { file: file.into(), stage: stage_name, log: stage.map_log(&log) });
        }
        Ok(id)
    }
}

fn link(file: &str, shaders: &[GLuint]) -> Result<GLuint> {
    unsafe {
        let id = gl::CreateProgram();
        for &s in shaders {
            gl::AttachShader(id, s);
        }
        gl::LinkProgram(id);
        for &s in shaders {
            gl::DetachShader(id, s);
        }
        let mut ok = 0;
        gl::GetProgramiv(id, gl::LINK_STATUS, &mut ok);
        if ok == 0 {
            let log = info_log(id, false);
            gl::DeleteProgram(id);
            return Err(GlError::Link { file: file.into(), log });
        }
        Ok(id)
    }
}

fn info_log(id: GLuint, shader: bool) -> String {
    unsafe {
        let mut len = 0;
        if shader {
            gl::GetShaderiv(id, gl::INFO_LOG_LENGTH, &mut len);
        } else {
            gl::GetProgramiv(id, gl::INFO_LOG_LENGTH, &mut len);
        }
        let mut buf = vec![0u8; len.max(1) as usize];
        let mut written = 0;
        if shader {
            gl::GetShaderInfoLog(id, len, &mut written, buf.as_mut_ptr() as *mut _);
        } else {
            gl::GetProgramInfoLog(id, len, &mut written, buf.as_mut_ptr() as *mut _);
        }
        buf.truncate(written.max(0) as usize);
        String::from_utf8_lossy(&buf).trim_end().to_owned()
    }
}
