//! Image-based lighting (`glfx_effects::ibl`) against Monte Carlo ground truth
//! (`glfx_tests::ibl_reference`), the white furnace, and the guards at the extremes.

mod extremes;
mod reference;

use glam::{Vec3, Vec4};
use glfx_effects::ibl::Ibl;
use glfx_gl::{Context, Shader, TextureFormat};
use glfx_tests::quad::{draw_fullscreen, target};

/// Evaluates `ibl/ibl.glsl`'s functions for up to 64 inputs a draw, one pixel each.
const PROBE: &str = "\
#VERTEX
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
#FRAGMENT
#include \"ibl.glsl\"
uniform vec4 u_a[64]; // n (or r), perceptual roughness
uniform vec4 u_b[64]; // v, metallic
uniform vec3 u_albedo;
uniform int u_mode;
out vec4 o_color;
void main() {
    int i = int(gl_FragCoord.x);
    vec3 n = u_a[i].xyz;
    vec3 v = u_b[i].xyz;
    vec3 c;
    if (u_mode == 0) {
        c = ibl_diffuse(n);
    } else if (u_mode == 1) {
        c = ibl_prefiltered(n, u_a[i].w);
    } else if (u_mode == 2) {
        c = vec3(ibl_dfg(clamp(dot(n, v), 1e-4, 1.0), u_a[i].w), 0.0);
    } else {
        c = ibl_lighting(n, v, u_albedo, u_a[i].w, u_b[i].w, 1.0);
    }
    o_color = vec4(c, 1.0);
}
";

/// What [`probe`] evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Probe {
    /// `ibl_diffuse(n)`: `E(n)/π`.
    Diffuse = 0,
    /// `ibl_prefiltered(n, roughness)`.
    Prefiltered = 1,
    /// `ibl_dfg(n·v, roughness)`: `(A, B, 0)`.
    Dfg = 2,
    /// `ibl_lighting(n, v, albedo, roughness, metallic, 1)`.
    Lighting = 3,
}

/// One probe's inputs: normal (or direction), view, roughness, metallic.
#[derive(Clone, Copy, Debug)]
pub struct Input {
    /// Normal, or the lookup direction.
    pub n: Vec3,
    /// Toward the viewer.
    pub v: Vec3,
    /// Perceptual roughness.
    pub roughness: f32,
    /// Metalness.
    pub metallic: f32,
}

/// Runs the probe shader over `inputs` with `ibl`'s maps.
pub fn probe(ctx: &Context, ibl: &Ibl, what: Probe, inputs: &[Input], albedo: Vec3) -> Vec<Vec3> {
    ctx.shaders().borrow_mut().add_embedded(&[("ibl/test_probe.glsl", PROBE)]);
    let defines: Vec<(String, String)> = ibl.defines().into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    let shader = Shader::load(ctx, "ibl/test_probe.glsl", &defines).expect("probe shader");
    let out = target(ctx, 64, 1, TextureFormat::Rgba32f);
    let mut result = Vec::new();
    for chunk in inputs.chunks(64) {
        let _guard = ctx.guard();
        let p = shader.bind();
        ibl.bind_uniforms(&p);
        p.set_vec3("u_albedo", albedo);
        p.set_i32("u_mode", what as i32);
        for (i, q) in chunk.iter().enumerate() {
            p.set_vec4(&format!("u_a[{i}]"), Vec4::from((q.n, q.roughness)));
            p.set_vec4(&format!("u_b[{i}]"), Vec4::from((q.v, q.metallic)));
        }
        draw_fullscreen(ctx, &out);
        let px = out.color(0).read_rgba_f32(0);
        result.extend(px.chunks(4).take(chunk.len()).map(|c| Vec3::new(c[0], c[1], c[2])));
    }
    result
}

/// 26 unit directions: the cube's faces, edges and corners.
pub fn directions() -> Vec<Vec3> {
    let mut d = Vec::new();
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                if (x, y, z) != (0, 0, 0) {
                    d.push(Vec3::new(x as f32, y as f32, z as f32).normalize());
                }
            }
        }
    }
    d
}

/// Relative error of `got` against `want`: the luminance of the per-channel difference over
/// the luminance of `want`.
pub fn relative(got: Vec3, want: Vec3) -> f32 {
    let lum = |c: Vec3| c.dot(Vec3::new(0.2126, 0.7152, 0.0722));
    lum((got - want).abs()) / lum(want).max(1e-6)
}
mod cost;
