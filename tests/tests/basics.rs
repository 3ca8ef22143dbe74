//! The first render tests: clear, coverage, sRGB, RGBA16F, error locations, hot reload, leaks.

use glfx_tests::half::round_to_f16;
use glfx_tests::quad::{draw_fullscreen, fullscreen_program, gl, target};
use glfx_tests::{assert_close, with_gl, Tolerance};

use glfx_gl::preprocess::preprocess;
use glfx_gl::{Buffer, BufferTarget, BufferUsage, Program, Shader, Texture2D, TextureDesc, TextureFormat, VertexArray};
use std::collections::HashMap;

#[test]
fn clear_colour_reads_back_exactly() {
    with_gl(|ctx| {
        let fb = target(ctx, 32, 16, TextureFormat::Rgba8);
        fb.clear([0.2, 0.4, 0.6, 1.0]);
        let px = fb.read_rgba8(0);
        let expected = [51u8, 102, 153, 255];
        assert!(px.chunks(4).all(|p| p == expected), "first pixel {:?}", &px[..4]);
        assert_eq!(px.len(), 32 * 16 * 4);
    });
}

/// Edge function of the segment a->b at p (positive on the left for CCW).
fn edge(a: (f32, f32), b: (f32, f32), p: (f32, f32)) -> f32 {
    (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
}

#[test]
fn triangle_covers_exactly_the_pixel_centres_inside_it() {
    with_gl(|ctx| {
        let (w, h) = (64u32, 48u32);
        // Pixel-space vertices placed so that no pixel centre lies on an edge.
        let tri = [(3.3f32, 5.2f32), (60.1, 10.7), (20.6, 44.3)];
        let ndc: Vec<[f32; 2]> =
            tri.iter().map(|&(x, y)| [x / w as f32 * 2.0 - 1.0, y / h as f32 * 2.0 - 1.0]).collect();
        let vb = Buffer::with_data(ctx, BufferTarget::Vertex, &ndc, BufferUsage::Static, "tri");
        let vao = VertexArray::new(ctx, "tri");
        vao.attrib_f32(&vb, 0, 2, 8, 0);
        let mut files = HashMap::new();
        files.insert(
            "tri.glsl".to_string(),
            "#VERTEX\nlayout(location=0) in vec2 p;\nvoid main(){ gl_Position = vec4(p,0,1); }\n#FRAGMENT\nout vec4 o;\nvoid main(){ o = vec4(1); }\n"
                .to_string(),
        );
        let prog = Program::new(ctx, &preprocess("tri.glsl", &files, &[]).unwrap()).unwrap();
        let fb = target(ctx, w, h, TextureFormat::Rgba8);
        fb.clear([0.0; 4]);
        prog.bind();
        vao.bind();
        unsafe { gl::DrawArrays(gl::TRIANGLES, 0, 3) };
        let px = fb.read_rgba8(0);
        let mut expected = 0;
        for y in 0..h {
            for x in 0..w {
                let c = (x as f32 + 0.5, y as f32 + 0.5);
                let inside =
                    edge(tri[0], tri[1], c) > 0.0 && edge(tri[1], tri[2], c) > 0.0 && edge(tri[2], tri[0], c) > 0.0;
                let lit = px[((y * w + x) * 4) as usize] == 255;
                assert_eq!(lit, inside, "pixel ({x},{y}) lit={lit} but inside={inside}");
                expected += inside as u32;
            }
        }
        assert!(expected > 800, "the triangle covers {expected} pixels");
    });
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn srgb_round_trip() {
    with_gl(|ctx| {
        // 256 texels, one per 8-bit code, decoded by the sampler and re-encoded by the target.
        let bytes: Vec<u8> = (0..=255u8).flat_map(|v| [v, v, v, 255]).collect();
        let tex = Texture2D::new(ctx, &TextureDesc::target(256, 1, TextureFormat::Srgb8Alpha8, "srgb-in")).unwrap();
        tex.upload_bytes(0, &bytes);
        let lin = target(ctx, 256, 1, TextureFormat::Rgba32f);
        let enc = target(ctx, 256, 1, TextureFormat::Srgb8Alpha8);
        let prog = fullscreen_program(
            ctx,
            "srgb.glsl",
            "uniform sampler2D t;\nin vec2 v_uv;\nout vec4 o;\nvoid main(){ o = texelFetch(t, ivec2(gl_FragCoord.xy), 0); }\n",
        );
        prog.bind();
        prog.set_i32("t", 0);
        tex.bind(0);
        draw_fullscreen(ctx, &lin);
        let decoded = lin.read_rgba_f32(0);
        let expected: Vec<f32> = (0..=255)
            .flat_map(|v| {
                let l = srgb_to_linear(v as f32 / 255.0);
                [l, l, l, 1.0]
            })
            .collect();
        // The sampler really decoded: code 128 reads about 0.2158, not the 0.502 of a unorm read
        // (a texture created or sampled as plain RGBA8 fails here).
        let mid = decoded[128 * 4];
        assert!((mid - srgb_to_linear(128.0 / 255.0)).abs() < 0.01, "code 128 decodes to {mid}, not sRGB");
        // Black and white are exact, and the decode is strictly increasing: 256 distinct values,
        // which the encode below needs to give every code back.
        assert_eq!((decoded[0], decoded[255 * 4]), (0.0, 1.0), "sRGB 0 and 255 decode exactly");
        for v in 1..256 {
            let (a, b) = (decoded[(v - 1) * 4], decoded[v * 4]);
            assert!(b > a, "decode not increasing at code {v}: {a} then {b}");
        }
        // llvmpipe decodes with an approximation: measured max error 1.19e-3 (at code 218).
        let r = assert_close("srgb-decode", &decoded, &expected, 256, 1, Tolerance::all_within(2e-3));
        println!("sRGB decode: max error {:.3e} against the exact curve", r.max_diff);
        // Encode: write the decoded linear values into an sRGB target with GL_FRAMEBUFFER_SRGB.
        prog.bind();
        tex.bind(0);
        unsafe { gl::Enable(gl::FRAMEBUFFER_SRGB) };
        draw_fullscreen(ctx, &enc);
        unsafe { gl::Disable(gl::FRAMEBUFFER_SRGB) };
        let back = enc.read_rgba8(0);
        let worst = back.iter().zip(&bytes).map(|(a, b)| (*a as i32 - *b as i32).abs()).max().unwrap();
        // Decode then encode on the GPU gives every code back: the round trip error is 0 (< 1e-3).
        assert!(worst as f32 / 255.0 <= 1e-3, "sRGB round trip off by {worst}/255");
    });
}

#[test]
fn rgba16f_write_and_read_back() {
    with_gl(|ctx| {
        let values = [1e-3f32, 1.5, 1000.25, 65504.0, -2.0, 6.1e-5, 0.1, 12345.678];
        let prog = fullscreen_program(
            ctx,
            "f16.glsl",
            "uniform float vals[8];\nout vec4 o;\nvoid main(){ int i = int(gl_FragCoord.x); o = vec4(vals[i], -vals[i], vals[7-i], 1.0); }\n",
        );
        prog.bind();
        prog.set_f32_array("vals[0]", &values);
        let fb = target(ctx, 8, 1, TextureFormat::Rgba16f);
        draw_fullscreen(ctx, &fb);
        let got = fb.read_rgba_f32(0);
        let written: Vec<f32> = (0..8).flat_map(|i| [values[i], -values[i], values[7 - i], 1.0]).collect();
        // GL lets the conversion round to nearest or toward zero: accept exactly the two binary16
        // neighbours of each value (one value when it is representable).
        for (i, (&g, &v)) in got.iter().zip(&written).enumerate() {
            let (lo, hi) = f16_neighbours(v);
            assert!(g == lo || g == hi, "texel {}: wrote {v}, read {g}, expected {lo} or {hi}", i / 4);
            if lo == hi {
                assert_eq!(g, v, "representable value {v} must be exact");
            }
        }
        assert_eq!(round_to_f16(65504.0), got[12], "the fp16 maximum survives");
    });
}

/// The binary16 values just below and above `v` (equal when `v` is representable).
fn f16_neighbours(v: f32) -> (f32, f32) {
    let r = round_to_f16(v);
    if r == v {
        return (r, r);
    }
    let bits = glfx_tests::half::to_f16(v);
    // Same sign bit, so stepping the bits moves the magnitude.
    let other = if r.abs() > v.abs() { bits - 1 } else { bits + 1 };
    let o = glfx_tests::half::from_f16(other);
    (r.min(o), r.max(o))
}

#[test]
fn compile_error_names_the_original_file_and_line() {
    with_gl(|ctx| {
        ctx.shaders().borrow_mut().add_embedded(&[
            (
                "errtest/main.glsl",
                "// prelude\n#include \"lib.glsl\"\n#VERTEX\nvoid main(){ gl_Position = vec4(0); }\n#FRAGMENT\nout vec4 o;\nvoid main(){ o = vec4(helper()); }\n",
            ),
            ("errtest/lib.glsl", "// helper library\nfloat helper() {\n    return undefined_thing * 2.0;\n}\n"),
        ]);
        let err = match Shader::load(ctx, "errtest/main.glsl", &[]) {
            Ok(_) => panic!("a broken shader compiled"),
            Err(e) => e.to_string(),
        };
        assert!(err.contains("errtest/lib.glsl:3"), "error should point at errtest/lib.glsl:3:\n{err}");
        assert!(err.contains("errtest/main.glsl"), "error should name the top-level file:\n{err}");
        // The driver's own error is not a GL API error; the context stays clean.
        ctx.check_gl_errors().unwrap();
    });
}

#[test]
fn errors_after_a_conditional_include_name_their_own_line() {
    // An include inside an #ifdef the driver drops (and one it keeps): the error after the
    // #endif is still reported at its own line (the driver skips the include's #line
    // directives with the branch; the preprocessor re-synchronises after the #endif).
    with_gl(|ctx| {
        let lib: String = (1..=40).map(|i| format!("// library line {i}\n")).collect();
        let lib: &'static str = Box::leak(lib.into_boxed_str());
        let main = "#VERTEX\nvoid main() { gl_Position = vec4(0.0); }\n#FRAGMENT\n#ifdef NOT_DEFINED\n#include \"lib.glsl\"\n#else\n#include \"lib.glsl\"\n#endif\nout vec4 o;\nvoid main() { o = vec4(1.0); }\n#error broken at line 11\n";
        ctx.shaders().borrow_mut().add_embedded(&[("ifdeftest/main.glsl", main), ("ifdeftest/lib.glsl", lib)]);
        for defines in [vec![], vec![("NOT_DEFINED".to_string(), String::new())]] {
            let err = match Shader::load(ctx, "ifdeftest/main.glsl", &defines) {
                Ok(_) => panic!("a broken shader compiled"),
                Err(e) => e.to_string(),
            };
            assert!(
                err.contains("ifdeftest/main.glsl:11: "),
                "{defines:?}: the error should be at main.glsl:11:\n{err}"
            );
        }
        ctx.check_gl_errors().unwrap();
    });
}

const HOT_A: &str = "#VERTEX\nvoid main(){ vec2 p = vec2((gl_VertexID<<1)&2, gl_VertexID&2); gl_Position = vec4(p*2.0-1.0,0,1); }\n#FRAGMENT\nout vec4 o;\nvoid main(){ o = vec4(1.0, 0.0, 0.0, 1.0); }\n";
const HOT_B: &str = "#VERTEX\nvoid main(){ vec2 p = vec2((gl_VertexID<<1)&2, gl_VertexID&2); gl_Position = vec4(p*2.0-1.0,0,1); }\n#FRAGMENT\nout vec4 o;\nvoid main(){ o = vec4(0.0, 1.0, 0.0, 1.0); /* changed */ }\n";
const HOT_BROKEN: &str =
    "#VERTEX\nvoid main(){ gl_Position = vec4(0); }\n#FRAGMENT\nout vec4 o;\nvoid main(){ o = nope; }\n";

fn render_first_pixel(ctx: &glfx_gl::Context, shader: &Shader) -> Vec<u8> {
    let fb = target(ctx, 4, 4, TextureFormat::Rgba8);
    fb.clear([0.0; 4]);
    let _p = shader.bind();
    draw_fullscreen(ctx, &fb);
    fb.read_rgba8(0)[..4].to_vec()
}

#[test]
fn hot_reload_picks_up_changes_and_keeps_the_last_good_program() {
    with_gl(|ctx| {
        let dir = std::env::temp_dir().join(format!("glfx-hot-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("hot")).unwrap();
        let file = dir.join("hot/prog.glsl");
        std::fs::write(&file, HOT_A).unwrap();
        assert!(ctx.shaders().borrow_mut().add_root(&dir));
        let shader = Shader::load(ctx, "hot/prog.glsl", &[]).unwrap();
        assert_eq!(render_first_pixel(ctx, &shader), [255, 0, 0, 255]);
        assert!(ctx.poll_shaders().is_empty(), "nothing changed yet");

        std::fs::write(&file, HOT_B).unwrap();
        let events = ctx.poll_shaders();
        assert_eq!(events.len(), 1, "{events:?}");
        assert!(events[0].result.is_ok(), "{events:?}");
        assert_eq!(shader.generation(), 1);
        assert_eq!(render_first_pixel(ctx, &shader), [0, 255, 0, 255]);

        std::fs::write(&file, HOT_BROKEN).unwrap();
        let events = ctx.poll_shaders();
        let err = events[0].result.as_ref().unwrap_err();
        assert!(err.contains("hot/prog.glsl:5"), "reload error names file:line:\n{err}");
        assert_eq!(shader.last_error().as_deref(), Some(err.as_str()));
        assert_eq!(render_first_pixel(ctx, &shader), [0, 255, 0, 255], "the last good program stays");
        assert!(ctx.poll_shaders().is_empty(), "a broken file is reported once");
        let _ = std::fs::remove_dir_all(&dir);
    });
}

#[test]
fn creating_and_dropping_1000_textures_and_buffers_leaks_nothing() {
    with_gl(|ctx| {
        let start = ctx.live_objects();
        let mut tex_ids = Vec::new();
        let mut buf_ids = Vec::new();
        {
            let mut keep = Vec::new();
            for i in 0..1000u32 {
                let t = Texture2D::new(ctx, &TextureDesc::target(4, 4, TextureFormat::Rgba8, "leak")).unwrap();
                let b = Buffer::with_data(ctx, BufferTarget::Vertex, &[i as f32; 16], BufferUsage::Static, "leak");
                tex_ids.push(t.id());
                buf_ids.push(b.id());
                keep.push((t, b));
            }
            assert_eq!(ctx.live_objects(), start + 2000);
            assert!(tex_ids.iter().all(|&id| unsafe { gl::IsTexture(id) } == gl::TRUE));
        }
        assert_eq!(ctx.live_objects(), start, "every wrapper deleted its object");
        assert!(tex_ids.iter().all(|&id| unsafe { gl::IsTexture(id) } == gl::FALSE), "textures deleted in GL");
        assert!(buf_ids.iter().all(|&id| unsafe { gl::IsBuffer(id) } == gl::FALSE), "buffers deleted in GL");
    });
}

#[test]
fn incomplete_framebuffer_is_an_error() {
    with_gl(|ctx| {
        // A depth texture on a colour attachment point is incomplete.
        let depth_as_colour = Texture2D::new(ctx, &TextureDesc::target(8, 8, TextureFormat::Depth32f, "bad")).unwrap();
        let r = glfx_gl::Framebuffer::new(ctx, vec![depth_as_colour], None, "bad-fbo");
        let err = r.err().expect("incomplete framebuffer accepted").to_string();
        assert!(err.contains("bad-fbo") && err.contains("INCOMPLETE"), "{err}");
        // Attaching a depth texture to a colour point raises a GL error on some drivers; drain it.
        let _ = ctx.check_gl_errors();
    });
}

#[test]
fn gl_errors_are_caught() {
    with_gl(|ctx| {
        unsafe { gl::Enable(0xFFFF) };
        assert!(ctx.check_gl_errors().is_err(), "an invalid enum must be reported");
        ctx.check_gl_errors().unwrap();
    });
}
