//! A full-screen pass helper for tests: compile a fragment body and draw it into a target.

use glfx_gl::preprocess::preprocess;
use glfx_gl::{Context, Framebuffer, Program, TextureFormat, VertexArray};
use std::collections::HashMap;

/// The vertex stage of a full-screen triangle drawn from `gl_VertexID`, with `v_uv` in [0,1].
pub const FULLSCREEN_VS: &str = "#VERTEX\nout vec2 v_uv;\nvoid main() {\n    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);\n    v_uv = p;\n    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n}\n";

/// Builds a program from `FULLSCREEN_VS` plus `#FRAGMENT` + `fragment`, named `name`.
pub fn fullscreen_program(ctx: &Context, name: &str, fragment: &str) -> Program {
    let src = format!("{FULLSCREEN_VS}#FRAGMENT\n{fragment}");
    let mut files = HashMap::new();
    files.insert(name.to_string(), src);
    let pre = preprocess(name, &files, &[]).unwrap_or_else(|e| panic!("{e}"));
    Program::new(ctx, &pre).unwrap_or_else(|e| panic!("{e}"))
}

/// A framebuffer with one colour texture of `format`.
pub fn target(ctx: &Context, w: u32, h: u32, format: TextureFormat) -> Framebuffer {
    Framebuffer::color_target(ctx, w, h, format, "test-target").expect("colour target")
}

/// Draws a full-screen triangle with `program` (already bound, uniforms set) into `fb`.
pub fn draw_fullscreen(ctx: &Context, fb: &Framebuffer) {
    let vao = VertexArray::new(ctx, "fullscreen");
    fb.bind();
    vao.bind();
    unsafe {
        gl::Disable(gl::DEPTH_TEST);
        gl::Disable(gl::BLEND);
        gl::DrawArrays(gl::TRIANGLES, 0, 3);
    }
}

/// Re-export so tests can call GL directly.
pub use glfx_gl::gl;
