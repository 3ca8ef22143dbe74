//! What image-based lighting costs a lit pixel on this machine: a full-screen 1280×720 pass
//! of `ibl_lighting` per diffuse and DFG variant against the same pass without it. Measured
//! once for docs/effects/ibl.md (`cargo test --release -p glfx-tests --test ibl -- --ignored
//! --nocapture shading_cost`); a timing, so not a default test.

use glam::Vec3;
use glfx_effects::ibl::{environment, Dfg, Diffuse, Ibl, IblSettings};
use glfx_gl::{Shader, TextureFormat};
use glfx_tests::quad::{draw_fullscreen, target};

const VS: &str = "#VERTEX\nvoid main() {\n    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);\n    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n}\n";
const LIT: &str = "#FRAGMENT\n#include \"ibl.glsl\"\nout vec4 o;\nvoid main() {\n    vec2 uv = gl_FragCoord.xy / vec2(1280.0, 720.0);\n    vec3 n = normalize(vec3(uv * 2.0 - 1.0, 0.5));\n    vec3 v = normalize(vec3(0.2, 0.3, 1.0));\n    o = vec4(ibl_lighting(n, v, vec3(0.8), uv.x, uv.y, 1.0), 1.0);\n}\n";
const BASE: &str = "#FRAGMENT\nout vec4 o;\nvoid main() {\n    vec2 uv = gl_FragCoord.xy / vec2(1280.0, 720.0);\n    o = vec4(normalize(vec3(uv * 2.0 - 1.0, 0.5)) * 0.04 * uv.x, 1.0);\n}\n";

#[test]
#[ignore = "a timing: run with --ignored --nocapture"]
fn shading_cost() {
    glfx_tests::with_gl(|ctx| {
        let lit: &'static str = Box::leak(format!("{VS}{LIT}").into_boxed_str());
        let base: &'static str = Box::leak(format!("{VS}{BASE}").into_boxed_str());
        ctx.shaders().borrow_mut().add_embedded(&[("ibl/cost_lit.glsl", lit), ("ibl/cost_base.glsl", base)]);
        let env = environment::from_fn(ctx, 128, "cost-env", |d| Vec3::splat(0.5) + d * 0.2).unwrap();
        let out = target(ctx, 1280, 720, TextureFormat::Rgba16f);
        let time = |shader: &Shader, ibl: Option<&Ibl>| {
            glfx_tests::time_ms(7, || {
                let _g = ctx.guard();
                let p = shader.bind();
                if let Some(i) = ibl {
                    i.bind_uniforms(&p);
                }
                draw_fullscreen(ctx, &out);
            })
            .0
        };
        let base_ms = time(&Shader::load(ctx, "ibl/cost_base.glsl", &[]).unwrap(), None);
        println!("without IBL: {base_ms:.2} ms");
        for diffuse in [Diffuse::Sh, Diffuse::Cube { size: 16, samples: 256 }] {
            for dfg in [Dfg::Lut { size: 32, samples: 512 }, Dfg::Analytic] {
                let mut ibl = Ibl::new(ctx, IblSettings { diffuse, dfg, ..IblSettings::HIGH }).unwrap();
                ibl.bake(&env).unwrap();
                let defines: Vec<(String, String)> =
                    ibl.defines().into_iter().map(|(k, v)| (k.to_string(), v)).collect();
                let ms = time(&Shader::load(ctx, "ibl/cost_lit.glsl", &defines).unwrap(), Some(&ibl));
                println!("{diffuse:?}, {dfg:?}: {ms:.2} ms (+{:.2})", ms - base_ms);
            }
        }
    });
}
