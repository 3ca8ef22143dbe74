//! What a 3×3 neighbourhood pass costs as a fragment pass, as a compute pass, and as a compute
//! pass with a shared tile, each in copy passes at 1280×720. Issue 25 lists compute tiles as a
//! candidate for the neighbourhood passes (TAA, FXAA, SMAA's edges), "to measure, not to
//! assume": a tile fetches and decodes each texel once instead of nine times, but its
//! `barrier()` has a price on a given driver.
//!
//! Each pass reads an RGBA8 texture, decodes the nine neighbours by the sRGB table TAA uses, and
//! writes their min, max and mean into an RGBA16F target: TAA's neighbourhood box without the
//! rest of TAA. One more fragment pass reads a linear RGBA16F input instead, with nothing to
//! decode; and the fragment pass followed by an output pass (an encoded RGBA8 copy) is timed
//! against one pass that writes both, the RGBA16F result by `imageStore`. Times are medians of 12 runs, each between two `glFinish`es, over 3 rounds.
//!
//! `cargo run --release -p glfx-tests --example neighbourhood_probe` (SDL_VIDEODRIVER=offscreen
//! on a machine without a display).

use std::collections::HashMap;
use std::time::Instant;

use glfx_gl::preprocess::preprocess;
use glfx_gl::{Context, Framebuffer, Program, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::{draw_fullscreen, fullscreen_program, gl, target};
use glfx_tests::with_gl;

const W: u32 = 1280;
const H: u32 = 720;
const TABLE: &str = include_str!("../../effects/src/tonemap/srgb8_table.glsl");

/// The nine decoded neighbours of `p` folded into the box (shared by all three passes).
const BOX: &str = "vec3 lo = vec3(1e9), hi = vec3(-1e9), m = vec3(0.0);
    for (int y = -1; y <= 1; ++y) for (int x = -1; x <= 1; ++x) { vec3 c = AT(x, y); lo = min(lo, c); hi = max(hi, c); m += c; }
    vec4 result = vec4(m / 9.0 + lo * hi, 1.0);";

const FRAGMENT: &str = "uniform sampler2D u; out vec4 o;
#define AT(x, y) srgb8_to_linear(texelFetch(u, clamp(p + ivec2(x, y), ivec2(0), s - 1), 0).rgb)
void main() { ivec2 p = ivec2(gl_FragCoord.xy), s = textureSize(u, 0); BOX o = result; }";

/// The same box over a linear RGBA16F input: nothing to decode (a linear intermediate).
const LINEAR: &str = "uniform sampler2D u; out vec4 o;
#define AT(x, y) texelFetch(u, clamp(p + ivec2(x, y), ivec2(0), s - 1), 0).rgb
void main() { ivec2 p = ivec2(gl_FragCoord.xy), s = textureSize(u, 0); BOX o = result; }";

/// The fragment pass that also stores its result with `imageStore` while it writes an encoded
/// copy to its target: a resolve fused with its output pass, as TAA's could be.
const FUSED: &str = "uniform sampler2D u; out vec4 o; layout(rgba16f, binding = 0) writeonly uniform image2D o_img;
#define AT(x, y) srgb8_to_linear(texelFetch(u, clamp(p + ivec2(x, y), ivec2(0), s - 1), 0).rgb)
void main() { ivec2 p = ivec2(gl_FragCoord.xy), s = textureSize(u, 0); BOX imageStore(o_img, p, result);
    o = vec4(sqrt(result.rgb), 1.0); }";

/// ... and the separate output pass it replaces.
const ENCODE: &str = "uniform sampler2D u; out vec4 o;
void main() { o = vec4(sqrt(texelFetch(u, ivec2(gl_FragCoord.xy), 0).rgb), 1.0); }";

const COMPUTE: &str = "layout(local_size_x = 8, local_size_y = 8) in;
uniform sampler2D u; layout(rgba16f, binding = 0) writeonly uniform image2D o_img;
#define AT(x, y) srgb8_to_linear(texelFetch(u, clamp(p + ivec2(x, y), ivec2(0), s - 1), 0).rgb)
void main() { ivec2 p = ivec2(gl_GlobalInvocationID.xy), s = textureSize(u, 0); BOX
    if (all(lessThan(p, s))) imageStore(o_img, p, result); }";

const TILE: &str = "layout(local_size_x = 16, local_size_y = 16) in;
uniform sampler2D u; layout(rgba16f, binding = 0) writeonly uniform image2D o_img;
shared vec3 tile[18][18];
#define AT(x, y) tile[l.y + y][l.x + x]
void main() { ivec2 s = textureSize(u, 0), base = ivec2(gl_WorkGroupID.xy) * 16 - 1;
    for (uint k = gl_LocalInvocationIndex; k < 324u; k += 256u) { ivec2 t = ivec2(k % 18u, k / 18u);
        tile[t.y][t.x] = srgb8_to_linear(texelFetch(u, clamp(base + t, ivec2(0), s - 1), 0).rgb); }
    barrier();
    ivec2 l = ivec2(gl_LocalInvocationID.xy) + 1, p = ivec2(gl_GlobalInvocationID.xy); BOX
    if (all(lessThan(p, s))) imageStore(o_img, p, result); }";

fn compute_program(ctx: &Context, name: &str, body: &str) -> Program {
    let mut files = HashMap::new();
    files.insert(name.to_string(), format!("#COMPUTE\n{TABLE}\n{}", body.replace("BOX", BOX)));
    let pre = preprocess(name, &files, &[]).unwrap_or_else(|e| panic!("{e}"));
    Program::new(ctx, &pre).unwrap_or_else(|e| panic!("{e}"))
}

/// Median ms of 12 runs of `f`, each between two `glFinish`es.
fn time(f: &dyn Fn()) -> f64 {
    let mut v: Vec<f64> = (0..12)
        .map(|_| {
            unsafe { gl::Finish() };
            let t = Instant::now();
            f();
            unsafe { gl::Finish() };
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[6]
}

/// Runs `f` with `out`'s texture on image unit 0, then makes its stores visible to texture
/// fetches and unbinds the unit.
fn with_image(out: &Framebuffer, f: impl FnOnce()) {
    unsafe { gl::BindImageTexture(0, out.color(0).id(), 0, gl::FALSE, 0, gl::WRITE_ONLY, gl::RGBA16F) };
    f();
    unsafe {
        gl::MemoryBarrier(gl::TEXTURE_FETCH_BARRIER_BIT);
        gl::BindImageTexture(0, 0, 0, gl::FALSE, 0, gl::READ_ONLY, gl::R8);
    }
}

fn dispatch(program: &Program, input: &Texture2D, out: &Framebuffer, group: u32) {
    program.bind();
    input.bind(0);
    program.set_i32("u", 0);
    with_image(out, || program.dispatch(W.div_ceil(group), H.div_ceil(group), 1));
}

fn main() {
    with_gl(|ctx| {
        let bytes: Vec<u8> = (0..W * H)
            .flat_map(|i| {
                let v = ((i * 7919) % 251) as u8;
                [v, v / 2, 255 - v, 255]
            })
            .collect();
        let input = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba8, "probe-in")).unwrap();
        input.upload_bytes(0, &bytes);
        let copy = fullscreen_program(
            ctx,
            "copy.glsl",
            "uniform sampler2D u; out vec4 o; void main() { o = texelFetch(u, ivec2(gl_FragCoord.xy), 0); }",
        );
        let fragment = fullscreen_program(ctx, "fragment.glsl", &format!("{TABLE}\n{}", FRAGMENT.replace("BOX", BOX)));
        let linear_input =
            Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba16f, "probe-linear")).unwrap();
        let floats: Vec<f32> = bytes.iter().map(|&b| b as f32 / 255.0).collect();
        linear_input.upload_f32(0, &floats);
        let linear = fullscreen_program(ctx, "linear.glsl", &LINEAR.replace("BOX", BOX));
        let fused = fullscreen_program(ctx, "fused.glsl", &format!("{TABLE}\n{}", FUSED.replace("BOX", BOX)));
        let encode = fullscreen_program(ctx, "encode.glsl", ENCODE);
        let out8 = target(ctx, W, H, TextureFormat::Rgba8);
        let (compute, tile) = (compute_program(ctx, "compute.glsl", COMPUTE), compute_program(ctx, "tile.glsl", TILE));
        let out = target(ctx, W, H, TextureFormat::Rgba16f);
        let _state = ctx.guard();
        let draw_from = |p: &Program, input: &Texture2D| {
            p.bind();
            input.bind(0);
            p.set_i32("u", 0);
            draw_fullscreen(ctx, &out);
        };
        let draw = |p: &Program| draw_from(p, &input);
        let two_passes = || {
            draw(&fragment);
            encode.bind();
            out.color(0).bind(0);
            encode.set_i32("u", 0);
            draw_fullscreen(ctx, &out8);
        };
        let fused_pass = || {
            fused.bind();
            input.bind(0);
            fused.set_i32("u", 0);
            with_image(&out, || draw_fullscreen(ctx, &out8));
        };
        println!("{W}x{H}, ms (copy passes): {}", ctx.info().renderer);
        for round in 1..=3 {
            let c = time(&|| draw(&copy));
            let f = time(&|| draw(&fragment));
            let l = time(&|| draw_from(&linear, &linear_input));
            let (two, one) = (time(&two_passes), time(&fused_pass));
            let k = time(&|| dispatch(&compute, &input, &out, 8));
            let t = time(&|| dispatch(&tile, &input, &out, 16));
            println!(
                "round {round}: copy {c:.2} | fragment {f:.2} ({:.1}) | fragment, RGBA16F input {l:.2} ({:.1}) | compute {k:.2} ({:.1}) | compute, shared tile {t:.2} ({:.1})",
                f / c,
                l / c,
                k / c,
                t / c
            );
            println!(
                "         fragment + output pass {two:.2} ({:.1}) | fused by imageStore {one:.2} ({:.1})",
                two / c,
                one / c
            );
        }
    });
}
