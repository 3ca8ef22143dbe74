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

/// The lit pass's frame of `scene` from its camera at `n`², RGBA32F with a depth buffer cleared
/// to 0 and 1, with the depth prepass first when `prepass` (read back, bottom row first).
pub fn lit_frame(ctx: &Context, scene: &glfx_core::Scene, n: u32, prepass: bool) -> Vec<f32> {
    use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
    use glfx_effects::scene::GpuScene;
    use glfx_gl::{Texture2D, TextureDesc};
    let color = Texture2D::new(ctx, &TextureDesc::target(n, n, TextureFormat::Rgba32f, "lit-color")).expect("colour");
    let depth = Texture2D::new(ctx, &TextureDesc::target(n, n, TextureFormat::Depth24, "lit-depth")).expect("depth");
    let fb = Framebuffer::new(ctx, vec![color], Some(depth), "lit-frame").expect("target");
    fb.clear([0.0; 4]);
    let gpu = GpuScene::new(ctx, scene).expect("upload");
    let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).expect("lit pass");
    let mut frame = Frame::new(scene, &scene.camera, None);
    if prepass {
        pbr.render_depth(&gpu, &frame, &fb).expect("prepass");
        frame.depth_prepass = true;
    }
    pbr.render(&gpu, &frame, &fb).expect("lit pass");
    fb.read_rgba_f32(0)
}
