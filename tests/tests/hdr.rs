//! HDR target tests: R11G11B10F precision against RGBA16F, 1x1 and 4096x2160 targets, resizing
//! to 0x0 and back, depth format, and extreme values through to a finite tone-mapped output.

use glfx_effects::hdr::{HdrFormat, HdrTarget, DEPTH_FORMAT};
use glfx_effects::tonemap::curves::{encode_cpu, tonemap_cpu, unorm8};
use glfx_effects::tonemap::{Tonemap, TonemapSettings};
use glfx_gl::{Context, Program, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::{draw_fullscreen, fullscreen_program, target};
use glfx_tests::{assert_close, with_gl, Tolerance};

/// Writes `src` texel for texel, unclamped and unsanitised, into whatever is bound next.
fn passthrough(ctx: &Context) -> Program {
    fullscreen_program(
        ctx,
        "hdr-passthrough.glsl",
        "uniform sampler2D t;\nout vec4 o;\nvoid main(){ o = texelFetch(t, ivec2(gl_FragCoord.xy), 0); }\n",
    )
}

fn rgba32f(ctx: &Context, w: u32, h: u32, px: &[[f32; 3]]) -> Texture2D {
    let tex = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba32f, "hdr-test-src")).unwrap();
    tex.upload_f32(0, &px.iter().flat_map(|p| [p[0], p[1], p[2], 1.0]).collect::<Vec<_>>());
    tex
}

fn draw_into(ctx: &Context, prog: &Program, src: &Texture2D, hdr: &HdrTarget) {
    prog.bind();
    prog.set_i32("t", 0);
    src.bind(0);
    draw_fullscreen(ctx, hdr.framebuffer());
}

/// Largest relative error per channel of `got` (RGBA) against `want` (RGB).
fn max_rel(got: &[f32], want: &[[f32; 3]]) -> [f32; 3] {
    let mut m = [0f32; 3];
    for (i, w) in want.iter().enumerate() {
        for c in 0..3 {
            m[c] = m[c].max((got[i * 4 + c] - w[c]).abs() / w[c]);
        }
    }
    m
}

#[test]
fn r11g11b10f_precision_against_rgba16f_on_an_hdr_ramp() {
    with_gl(|ctx| {
        // 4096 log-spaced values over 1e-4..6e4 (all normal in both formats, below their maxima).
        let n = 4096u32;
        let ramp: Vec<[f32; 3]> =
            (0..n).map(|i| [10f32.powf(-4.0 + (4.778 + 4.0) * i as f32 / (n - 1) as f32); 3]).collect();
        let src = rgba32f(ctx, n, 1, &ramp);
        let prog = passthrough(ctx);
        let half = HdrTarget::new(ctx, (n, 1), HdrFormat::Rgba16f).unwrap();
        let small = HdrTarget::new(ctx, (n, 1), HdrFormat::R11g11b10f).unwrap();
        draw_into(ctx, &prog, &src, &half);
        draw_into(ctx, &prog, &src, &small);
        let (h, s) = (half.color().read_rgba_f32(0), small.color().read_rgba_f32(0));
        let err16 = max_rel(&h, &ramp);
        let err11 = max_rel(&s, &ramp);
        let as16: Vec<[f32; 3]> = h.chunks(4).map(|p| [p[0], p[1], p[2]]).collect();
        let vs16 = max_rel(&s, &as16);
        println!("relative error vs exact: RGBA16F {err16:?}, R11G11B10F {err11:?}; R11G11B10F vs RGBA16F {vs16:?}");
        let bound16 = HdrFormat::Rgba16f.max_relative_error();
        let bound11 = HdrFormat::R11g11b10f.max_relative_error();
        for c in 0..3 {
            assert!(err16[c] <= bound16[c], "RGBA16F channel {c}: {} > {}", err16[c], bound16[c]);
            assert!(err11[c] <= bound11[c], "R11G11B10F channel {c}: {} > {}", err11[c], bound11[c]);
            // A 6-bit (5-bit) mantissa must lose more than the 10-bit one: at least half a step.
            assert!(err11[c] >= 0.5 * bound11[c], "R11G11B10F channel {c} too exact: {}", err11[c]);
            assert!(vs16[c] <= bound11[c] + bound16[c]);
        }
        assert!(s.chunks(4).all(|p| p[3] == 1.0), "R11G11B10F has no alpha: reads as 1");
    });
}

#[test]
fn targets_of_1x1_and_4096x2160_clear_and_tonemap() {
    with_gl(|ctx| {
        for format in [HdrFormat::Rgba16f, HdrFormat::R11g11b10f] {
            let t = HdrTarget::new(ctx, (1, 1), format).unwrap();
            t.clear_to([2.0, 1.0, 0.5, 1.0]);
            assert_eq!(&t.color().read_rgba_f32(0)[..3], &[2.0, 1.0, 0.5]);
            assert_eq!(t.depth().desc().format, DEPTH_FORMAT);
            assert_eq!(t.depth().read_rgba_f32(0)[0], 1.0, "depth clears to 1");
        }
        // One full-size pass at 4096x2160 (RGBA16F in, RGBA8 out).
        let (w, h) = (4096, 2160);
        let big = HdrTarget::new(ctx, (w, h), HdrFormat::Rgba16f).unwrap();
        big.clear_to([1e4, 0.18, 0.0, 1.0]);
        let out = target(ctx, w, h, TextureFormat::Rgba8);
        let mut tm = Tonemap::new(ctx, (w, h), TonemapSettings::FILMIC).unwrap();
        tm.apply(big.color(), &out).unwrap();
        let s = TonemapSettings::FILMIC;
        let want = tonemap_cpu(s.operator, s.exposure, [1e4, 0.18, 0.0])
            .map(|v| (unorm8(encode_cpu(s.encode, v)) * 255.0) as u8);
        let px = out.read_rgba8(0);
        let bad = px.chunks(4).filter(|p| (0..3).any(|c| (p[c] as i32 - want[c] as i32).abs() > 1)).count();
        assert_eq!(bad, 0, "4096x2160: {bad} pixels differ from {want:?} by more than 1/255 (first {:?})", &px[..4]);
    });
}

#[test]
fn resizing_to_zero_and_back_keeps_a_valid_target() {
    with_gl(|ctx| {
        let mut t = HdrTarget::new(ctx, (0, 0), HdrFormat::Rgba16f).unwrap();
        assert!(t.is_empty() && t.framebuffer().size() == (1, 1), "0x0 keeps a 1x1 placeholder");
        t.clear();
        let mut tm = Tonemap::new(ctx, t.size(), TonemapSettings::FILMIC).unwrap();
        let out = target(ctx, 4, 4, TextureFormat::Rgba8);
        out.clear([0.0; 4]);
        tm.apply(t.color(), &out).unwrap();
        assert!(out.read_rgba8(0).iter().all(|&b| b == 0), "a 0x0 tonemap draws nothing");
        for size in [(32, 16), (0, 100), (100, 0), (0, 0), (32, 16), (1, 1), (64, 48)] {
            t.resize(size).unwrap();
            tm.resize(size).unwrap();
            assert_eq!(t.size(), size);
            let real = if size.0 == 0 || size.1 == 0 { (1, 1) } else { size };
            assert_eq!(t.framebuffer().size(), real);
            assert_eq!(t.color().size(), real);
            assert_eq!(t.depth().size(), real);
            t.clear_to([0.5, 0.25, 0.125, 1.0]);
            tm.apply(t.color(), &out).unwrap();
        }
        assert_eq!(&t.color().read_rgba_f32(0)[..4], &[0.5, 0.25, 0.125, 1.0]);
    });
}

#[test]
fn extreme_values_in_an_rgba32f_input_give_a_finite_output_in_unit_range() {
    with_gl(|ctx| {
        let vals = [1e5, 1e30, 65504.0, 65520.0, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, -1e5, 0.0, 1e-30];
        let px: Vec<[f32; 3]> = vals.iter().flat_map(|&a| vals.iter().map(move |&b| [a, b, 1.0])).collect();
        let n = vals.len() as u32;
        let src = rgba32f(ctx, n, n, &px);
        // Through an RGBA16F target too: what the fp16 conversion makes of them is sanitised as well.
        let hdr = HdrTarget::new(ctx, (n, n), HdrFormat::Rgba16f).unwrap();
        draw_into(ctx, &passthrough(ctx), &src, &hdr);
        let float_out = target(ctx, n, n, TextureFormat::Rgba32f);
        let byte_out = target(ctx, n, n, TextureFormat::Rgba8);
        for (_, settings) in TonemapSettings::PRESETS {
            for exposure in [1e-4, 1.0, 1e4] {
                let s = TonemapSettings { exposure, ..settings.clone() };
                let mut tm = Tonemap::new(ctx, (n, n), s.clone()).unwrap();
                for input in [&src, hdr.color()] {
                    tm.apply(input, &float_out).unwrap();
                    let f = float_out.read_rgba_f32(0);
                    assert!(f.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)), "{s:?}: {f:?}");
                    tm.apply(input, &byte_out).unwrap();
                    let b = byte_out.read_rgba8(0);
                    let as_float: Vec<f32> = b.iter().map(|&x| x as f32 / 255.0).collect();
                    // The bytes are the float output quantised (so no NaN turned into a code).
                    assert_close("hdr-extremes-bytes", &as_float, &f, n, n, Tolerance::all_within(0.5 / 255.0 + 1e-6));
                }
            }
        }
    });
}

#[test]
fn a_multisample_texture_reads_back_through_its_resolve_and_refuses_uploads() {
    use glfx_tests::quad::gl;
    with_gl(|ctx| {
        let tex = Texture2D::multisample(ctx, 8, 4, TextureFormat::Rgba16f, 4, "ms-readback").unwrap();
        let fb = glfx_gl::Framebuffer::new(ctx, vec![tex], None, "ms-readback").unwrap();
        fb.bind();
        unsafe {
            gl::ClearColor(0.25, 0.5, 1.0, 1.0);
            gl::Clear(gl::COLOR_BUFFER_BIT);
            gl::ClearColor(0.0, 0.0, 0.0, 0.0);
        }
        let tex = fb.color(0);
        let px = tex.read_rgba_f32(0);
        assert_eq!(px.len(), 8 * 4 * 4);
        assert!(px.chunks(4).all(|p| p == [0.25, 0.5, 1.0, 1.0]), "resolved read-back: {:?}", &px[..4]);
        let near = |p: &[u8]| (63..=64).contains(&p[0]) && (127..=128).contains(&p[1]) && p[2..] == [255, 255];
        assert!(tex.read_rgba8(0).chunks(4).all(near));
        // Refused with a warning, not issued (the test fails on any GL error).
        tex.upload_f32(0, &[0.0; 8 * 4 * 4]);
        tex.set_depth_compare(true);
        assert!(tex.read_rgba_f32(0).chunks(4).all(|p| p == [0.25, 0.5, 1.0, 1.0]), "the upload was not issued");
        let plain = Texture2D::new(ctx, &TextureDesc::target(2, 2, TextureFormat::Rgba8, "plain")).unwrap();
        assert!(plain.resolve().is_err(), "only a multisample texture resolves");
    });
}
