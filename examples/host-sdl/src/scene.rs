//! The host's own little scene, drawn with raw `gl` calls into its own RGBA16F colour texture
//! and depth texture: a sky with a bright sun disc and a row of dark pillars in front of it.
//! Nothing here knows about glfx.

use gl::types::{GLenum, GLuint};
use glam::{Mat4, Vec3};

const VS: &str = r#"#version 430 core
uniform mat4 u_view_proj;
uniform int u_sky;
layout(location = 0) in vec3 a_pos;
out vec3 v_dir;
void main() {
    if (u_sky == 1) {
        vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0;
        v_dir = vec3(p, 1.0);
        gl_Position = vec4(p, 1.0, 1.0);
    } else {
        v_dir = a_pos;
        gl_Position = u_view_proj * vec4(a_pos, 1.0);
    }
}
"#;

const FS: &str = r#"#version 430 core
uniform int u_sky;
uniform mat4 u_inv_view_proj;
uniform vec3 u_to_sun;
in vec3 v_dir;
out vec4 o_color;
void main() {
    if (u_sky == 1) {
        vec4 w = u_inv_view_proj * vec4(v_dir.xy, 1.0, 1.0);
        vec3 d = normalize(w.xyz / w.w);
        float sun = smoothstep(0.9985, 0.9992, dot(d, u_to_sun));
        vec3 sky = mix(vec3(0.12, 0.1, 0.14), vec3(0.02, 0.03, 0.08), clamp(d.y * 3.0, 0.0, 1.0));
        o_color = vec4(sky + sun * vec3(40.0, 36.0, 30.0), 1.0);
    } else {
        o_color = vec4(vec3(0.04, 0.035, 0.03) * (1.0 + v_dir.y), 1.0);
    }
}
"#;

/// The host's targets, program and geometry (all raw GL names, deleted in `Drop`).
pub struct HostScene {
    pub color: GLuint,
    pub depth: GLuint,
    fbo: GLuint,
    program: GLuint,
    vao: GLuint,
    vbo: GLuint,
    vertices: i32,
    pub size: (u32, u32),
}

fn compile(kind: GLenum, src: &str) -> Result<GLuint, String> {
    unsafe {
        let s = gl::CreateShader(kind);
        let c = std::ffi::CString::new(src).map_err(|e| e.to_string())?;
        gl::ShaderSource(s, 1, &c.as_ptr(), std::ptr::null());
        gl::CompileShader(s);
        let mut ok = 0;
        gl::GetShaderiv(s, gl::COMPILE_STATUS, &mut ok);
        if ok == 0 {
            let mut log = vec![0u8; 4096];
            let mut n = 0;
            gl::GetShaderInfoLog(s, 4096, &mut n, log.as_mut_ptr() as *mut _);
            return Err(String::from_utf8_lossy(&log[..n.max(0) as usize]).into_owned());
        }
        Ok(s)
    }
}

/// Six boxed pillars standing on y = 0 across the view.
fn pillars() -> Vec<f32> {
    let mut v = Vec::new();
    for i in 0..6 {
        let x = -3.75 + 1.5 * i as f32;
        let (x0, x1, z0, z1, h) = (x - 0.25, x + 0.25, -0.25f32, 0.25f32, 2.5 + 0.4 * (i % 3) as f32);
        let c = [
            [x0, 0.0, z0],
            [x1, 0.0, z0],
            [x1, h, z0],
            [x0, h, z0],
            [x0, 0.0, z1],
            [x1, 0.0, z1],
            [x1, h, z1],
            [x0, h, z1],
        ];
        for f in [[0, 1, 2, 3], [5, 4, 7, 6], [4, 0, 3, 7], [1, 5, 6, 2], [3, 2, 6, 7]] {
            for k in [0, 1, 2, 0, 2, 3] {
                v.extend_from_slice(&c[f[k]]);
            }
        }
    }
    v
}

impl HostScene {
    /// Creates the host's RGBA16F + Depth32F targets of `size`, its program and geometry.
    pub fn new(size: (u32, u32)) -> Result<HostScene, String> {
        let verts = pillars();
        let mut s = HostScene {
            color: 0,
            depth: 0,
            fbo: 0,
            program: 0,
            vao: 0,
            vbo: 0,
            vertices: verts.len() as i32 / 3,
            size,
        };
        unsafe {
            gl::GenTextures(1, &mut s.color);
            gl::BindTexture(gl::TEXTURE_2D, s.color);
            gl::TexImage2D(
                gl::TEXTURE_2D,
                0,
                gl::RGBA16F as i32,
                size.0 as i32,
                size.1 as i32,
                0,
                gl::RGBA,
                gl::FLOAT,
                std::ptr::null(),
            );
            gl::GenTextures(1, &mut s.depth);
            gl::BindTexture(gl::TEXTURE_2D, s.depth);
            gl::TexStorage2D(gl::TEXTURE_2D, 1, gl::DEPTH_COMPONENT32F, size.0 as i32, size.1 as i32);
            gl::GenFramebuffers(1, &mut s.fbo);
            gl::BindFramebuffer(gl::FRAMEBUFFER, s.fbo);
            gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, gl::TEXTURE_2D, s.color, 0);
            gl::FramebufferTexture2D(gl::FRAMEBUFFER, gl::DEPTH_ATTACHMENT, gl::TEXTURE_2D, s.depth, 0);
            if gl::CheckFramebufferStatus(gl::FRAMEBUFFER) != gl::FRAMEBUFFER_COMPLETE {
                return Err("the host's framebuffer is incomplete".into());
            }
            gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
            let (vs, fs) = (compile(gl::VERTEX_SHADER, VS)?, compile(gl::FRAGMENT_SHADER, FS)?);
            s.program = gl::CreateProgram();
            gl::AttachShader(s.program, vs);
            gl::AttachShader(s.program, fs);
            gl::LinkProgram(s.program);
            gl::DeleteShader(vs);
            gl::DeleteShader(fs);
            gl::GenVertexArrays(1, &mut s.vao);
            gl::BindVertexArray(s.vao);
            gl::GenBuffers(1, &mut s.vbo);
            gl::BindBuffer(gl::ARRAY_BUFFER, s.vbo);
            let bytes = (verts.len() * 4) as isize;
            gl::BufferData(gl::ARRAY_BUFFER, bytes, verts.as_ptr() as *const _, gl::STATIC_DRAW);
            gl::EnableVertexAttribArray(0);
            gl::VertexAttribPointer(0, 3, gl::FLOAT, gl::FALSE, 12, std::ptr::null());
        }
        Ok(s)
    }

    fn uniform(&self, name: &str) -> i32 {
        let c = std::ffi::CString::new(name).unwrap_or_default();
        unsafe { gl::GetUniformLocation(self.program, c.as_ptr()) }
    }

    /// Draws the sky (sun towards `to_sun`) and the pillars, as seen through `view_proj`.
    pub fn draw(&self, view_proj: Mat4, to_sun: Vec3) {
        unsafe {
            gl::BindFramebuffer(gl::FRAMEBUFFER, self.fbo);
            gl::Viewport(0, 0, self.size.0 as i32, self.size.1 as i32);
            gl::ClearColor(0.0, 0.0, 0.0, 1.0);
            gl::Clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
            gl::UseProgram(self.program);
            gl::UniformMatrix4fv(self.uniform("u_view_proj"), 1, gl::FALSE, view_proj.as_ref().as_ptr());
            let inv = view_proj.inverse();
            gl::UniformMatrix4fv(self.uniform("u_inv_view_proj"), 1, gl::FALSE, inv.as_ref().as_ptr());
            gl::Uniform3f(self.uniform("u_to_sun"), to_sun.x, to_sun.y, to_sun.z);
            gl::BindVertexArray(self.vao);
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LEQUAL);
            gl::Uniform1i(self.uniform("u_sky"), 0);
            gl::DrawArrays(gl::TRIANGLES, 0, self.vertices);
            gl::Uniform1i(self.uniform("u_sky"), 1);
            gl::DrawArrays(gl::TRIANGLES, 0, 3);
            gl::Disable(gl::DEPTH_TEST);
        }
    }
}

impl Drop for HostScene {
    fn drop(&mut self) {
        unsafe {
            gl::DeleteFramebuffers(1, &self.fbo);
            gl::DeleteTextures(1, &self.color);
            gl::DeleteTextures(1, &self.depth);
            gl::DeleteProgram(self.program);
            gl::DeleteVertexArrays(1, &self.vao);
            gl::DeleteBuffers(1, &self.vbo);
        }
    }
}
