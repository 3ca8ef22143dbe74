//! Tone mapping render tests: every operator and both encodes against the CPU curves
//! (`glfx_effects::tonemap::curves`), exposure sweep, NaN/Inf debug view, extremes, auto exposure,
//! lazy variants, zero sizes, the copy pass, and an ignored cost measurement.

use glfx_effects::tonemap::curves::{self, encode_cpu, nan_inf_view_cpu, tonemap_cpu, unorm8};
use glfx_effects::tonemap::{AutoExposureSettings, Blit, Encode, Operator, Tonemap, TonemapSettings, View};
use glfx_effects::EffectError;
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::half::round_to_f16;
use glfx_tests::quad::{gl, target};
use glfx_tests::{assert_close, with_gl, with_gl_sized, Tolerance};

/// One 8-bit step: the GPU output must be within it of the quantised CPU value everywhere.
const ONE_CODE: Tolerance = Tolerance { max_abs: 1.0 / 255.0 + 1e-6, max_fail_fraction: 0.0 };
const RAMP_W: u32 = 256;
/// Rows of the ramp: grey, two tints and a saturated primary (AgX and Neutral mix channels).
const TINTS: [[f32; 3]; 4] = [[1.0, 1.0, 1.0], [1.0, 0.5, 0.25], [0.1, 1.0, 0.4], [0.0, 0.0, 1.0]];

/// Exact 0, then 1e-4..1e4 log-spaced over the rest of the row.
fn ramp_value(i: u32) -> f32 {
    if i == 0 {
        0.0
    } else {
        10f32.powf(-4.0 + 8.0 * (i - 1) as f32 / (RAMP_W - 2) as f32)
    }
}

/// RGB of every pixel (bottom row first), for `TINTS.len()` rows.
fn ramp_pixels() -> Vec<[f32; 3]> {
    TINTS.iter().flat_map(|t| (0..RAMP_W).map(move |i| t.map(|c| c * ramp_value(i)))).collect()
}

fn float_texture(ctx: &Context, w: u32, h: u32, format: TextureFormat, px: &[[f32; 3]]) -> Texture2D {
    let mut desc = TextureDesc::target(w, h, format, "tonemap-test-input");
    desc.filter = glfx_gl::Filter::Nearest;
    let tex = Texture2D::new(ctx, &desc).unwrap();
    let data: Vec<f32> = px.iter().flat_map(|p| [p[0], p[1], p[2], 1.0]).collect();
    tex.upload_f32(0, &data);
    tex
}

fn read_unorm(fb: &Framebuffer) -> Vec<f32> {
    fb.read_rgba8(0).iter().map(|&b| b as f32 / 255.0).collect()
}

/// The CPU reference of the tonemapped, encoded pixel, optionally quantised to 8 bits.
fn expected(s: &TonemapSettings, exposure: f32, px: &[[f32; 3]], quantise: bool) -> Vec<f32> {
    px.iter()
        .flat_map(|&rgb| {
            let c = match s.view {
                View::Tonemapped => tonemap_cpu(s.operator, exposure, rgb).map(|v| encode_cpu(s.encode, v)),
                View::NanInf => nan_inf_view_cpu(s.operator, exposure, s.encode, rgb),
            };
            let c = if quantise { c.map(unorm8) } else { c };
            [c[0], c[1], c[2], 1.0]
        })
        .collect()
}

/// Tone-maps `input` with `s` into a new `format` target of the input's size, returns floats.
fn run(ctx: &Context, s: &TonemapSettings, input: &Texture2D, format: TextureFormat) -> Vec<f32> {
    let (w, h) = input.size();
    let out = target(ctx, w, h, format);
    let mut tm = Tonemap::new(ctx, (w, h), s.clone()).unwrap();
    tm.apply(input, &out).unwrap();
    if format == TextureFormat::Rgba8 {
        read_unorm(&out)
    } else {
        out.read_rgba_f32(0)
    }
}

fn all_settings() -> Vec<TonemapSettings> {
    let encodes = [Encode::Srgb, Encode::Gamma(2.2)];
    Operator::ALL
        .iter()
        .flat_map(|&operator| encodes.map(|encode| TonemapSettings { operator, encode, ..TonemapSettings::FILMIC }))
        .collect()
}

#[test]
fn every_operator_and_encode_matches_the_cpu_curve_within_one_code() {
    with_gl(|ctx| {
        let px = ramp_pixels();
        let h = TINTS.len() as u32;
        for (format, label) in [(TextureFormat::Rgba32f, "rgba32f"), (TextureFormat::Rgba16f, "rgba16f")] {
            let input = float_texture(ctx, RAMP_W, h, format, &px);
            // What the RGBA16F texture holds: each value rounded to binary16. (Mesa's upload
            // truncates instead: about half the texels are one fp16 step lower, which is what
            // makes the RGBA16F cases reach exactly 1/255.)
            let stored: Vec<[f32; 3]> = if format == TextureFormat::Rgba16f {
                px.iter().map(|p| p.map(round_to_f16)).collect()
            } else {
                px.clone()
            };
            for s in all_settings() {
                let got = run(ctx, &s, &input, TextureFormat::Rgba8);
                let name = format!("tonemap-{:?}-{:?}-{label}", s.operator, s.encode);
                let r = assert_close(&name, &got, &expected(&s, 1.0, &stored, true), RAMP_W, h, ONE_CODE);
                println!("{name}: max diff {:.2}/255", r.max_diff * 255.0);
            }
        }
    });
}

#[test]
fn exposure_sweep_from_1e_minus_4_to_1e4_matches_the_cpu() {
    with_gl(|ctx| {
        let px = ramp_pixels();
        let h = TINTS.len() as u32;
        let input = float_texture(ctx, RAMP_W, h, TextureFormat::Rgba32f, &px);
        let mut lit = 0usize;
        for exposure in [1e-4, 1e-2, 0.6, 1.0, 1e2, 1e4] {
            for (operator, encode) in [
                (Operator::Exposure, Encode::Gamma(2.2)),
                (Operator::Aces, Encode::Srgb),
                (Operator::AgX, Encode::Gamma(3.0)),
                (Operator::Neutral, Encode::Gamma(1.0)),
            ] {
                let s = TonemapSettings { operator, encode, exposure, ..TonemapSettings::FILMIC };
                let got = run(ctx, &s, &input, TextureFormat::Rgba8);
                let name = format!("tonemap-exposure-{exposure}-{operator:?}");
                assert_close(&name, &got, &expected(&s, exposure, &px, true), RAMP_W, h, ONE_CODE);
                lit += got.chunks(4).filter(|p| p[0] > 0.0).count();
            }
        }
        assert!(lit > 1000, "the sweep must produce non-black pixels ({lit})");
    });
}

#[test]
fn float_output_is_finite_in_unit_range_and_close_to_the_cpu_for_extreme_inputs() {
    with_gl(|ctx| {
        let specials =
            [0.0, 1e-30, 0.18, 1.0, 65504.0, 1e5, 1e30, f32::MAX, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, -1.0];
        let mut px: Vec<[f32; 3]> = Vec::new();
        for &a in &specials {
            for &b in &specials {
                px.push([a, b, 0.5]);
            }
        }
        let w = specials.len() as u32;
        let input = float_texture(ctx, w, w, TextureFormat::Rgba32f, &px);
        let mut worst = 0f32;
        for s in all_settings() {
            for exposure in [1e-4, 1.0, 1e4] {
                let s = TonemapSettings { exposure, ..s.clone() };
                let got = run(ctx, &s, &input, TextureFormat::Rgba32f);
                assert!(
                    got.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
                    "{s:?}: non-finite or out of range"
                );
                let name = format!("tonemap-extremes-{:?}-{:?}-{exposure}", s.operator, s.encode);
                let r =
                    assert_close(&name, &got, &expected(&s, exposure, &px, false), w, w, Tolerance::all_within(1e-4));
                worst = worst.max(r.max_diff);
            }
        }
        println!("extremes, float output: max |GPU - CPU| = {worst:e}");
    });
}

#[test]
fn float_output_matches_the_cpu_ramp_closely() {
    with_gl(|ctx| {
        let px = ramp_pixels();
        let h = TINTS.len() as u32;
        let input = float_texture(ctx, RAMP_W, h, TextureFormat::Rgba32f, &px);
        for s in all_settings() {
            let got = run(ctx, &s, &input, TextureFormat::Rgba32f);
            let name = format!("tonemap-float-{:?}-{:?}", s.operator, s.encode);
            let r = assert_close(&name, &got, &expected(&s, 1.0, &px, false), RAMP_W, h, Tolerance::all_within(1e-4));
            println!("{name}: max |GPU - CPU| = {:e}", r.max_diff);
        }
    });
}

#[test]
fn nan_inf_view_highlights_non_finite_and_over_fp16_pixels() {
    with_gl(|ctx| {
        let values = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 65504.0, 1e5, 0.5, 0.0, 4.0];
        let px: Vec<[f32; 3]> = values.iter().map(|&v| [v, 0.25, 0.25]).collect();
        let input = float_texture(ctx, 8, 1, TextureFormat::Rgba32f, &px);
        let s = TonemapSettings { view: View::NanInf, ..TonemapSettings::FILMIC };
        let got = run(ctx, &s, &input, TextureFormat::Rgba8);
        assert_close("tonemap-nan-inf-view", &got, &expected(&s, 1.0, &px, true), 8, 1, ONE_CODE);
        let rgb = |i: usize| [got[i * 4], got[i * 4 + 1], got[i * 4 + 2]];
        assert_eq!(rgb(0), curves::DEBUG_NAN, "NaN is magenta");
        assert_eq!(rgb(1), curves::DEBUG_INF, "+Inf is cyan");
        assert_eq!(rgb(2), curves::DEBUG_INF, "-Inf is cyan");
        assert_eq!(rgb(4), curves::DEBUG_OVER_FP16, "1e5 (beyond fp16) is yellow");
        for i in [3, 5, 6, 7] {
            let c = rgb(i);
            assert!(c[0] == c[1] && c[1] == c[2], "finite pixel {i} ({}) is grey: {c:?}", values[i]);
        }
        assert!(rgb(3)[0] > rgb(5)[0] && rgb(5)[0] > rgb(6)[0], "grey follows the red channel: 65504 > 0.5 > 0");
        // The same input through the normal view is finite everywhere.
        let normal = run(ctx, &TonemapSettings::FILMIC, &input, TextureFormat::Rgba32f);
        assert!(normal.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
    });
}

#[test]
fn programs_are_built_once_per_variant_on_first_use() {
    with_gl(|ctx| {
        let mut tm = Tonemap::new(ctx, (8, 8), TonemapSettings::FILMIC).unwrap();
        assert_eq!(tm.compiled_variants(), 1);
        tm.set_settings(TonemapSettings { exposure: 3.0, ..TonemapSettings::FILMIC }).unwrap();
        tm.set_settings(TonemapSettings { encode: Encode::Gamma(2.4), ..TonemapSettings::FILMIC }).unwrap();
        assert_eq!(tm.compiled_variants(), 2, "exposure and gamma are uniforms; the encode kind is a define");
        tm.set_settings(TonemapSettings::AGX).unwrap();
        tm.set_settings(TonemapSettings::FILMIC).unwrap();
        assert_eq!(tm.compiled_variants(), 3, "returning to a variant reuses its program");
        assert_eq!(tm.adapted_luminance(), None, "auto exposure is off by default");
    });
}

#[test]
fn out_of_range_settings_are_errors_and_change_nothing() {
    with_gl(|ctx| {
        let bad = TonemapSettings { exposure: 0.0, ..TonemapSettings::FILMIC };
        assert!(matches!(Tonemap::new(ctx, (4, 4), bad), Err(EffectError::Setting { field: "exposure", .. })));
        let mut tm = Tonemap::new(ctx, (4, 4), TonemapSettings::THESIS).unwrap();
        let r = tm.set_settings(TonemapSettings { encode: Encode::Gamma(3.5), ..TonemapSettings::THESIS });
        assert!(matches!(r, Err(EffectError::Setting { field: "encode.gamma", .. })));
        assert_eq!(tm.settings(), &TonemapSettings::THESIS);
    });
}

#[test]
fn zero_size_is_a_no_op_until_resized() {
    with_gl(|ctx| {
        let input = float_texture(ctx, 4, 4, TextureFormat::Rgba32f, &[[1.0; 3]; 16]);
        let out = target(ctx, 4, 4, TextureFormat::Rgba8);
        let mut tm = Tonemap::new(ctx, (0, 0), TonemapSettings::AUTO).unwrap();
        out.clear([0.0; 4]);
        tm.apply(&input, &out).unwrap();
        assert!(out.read_rgba8(0).iter().all(|&b| b == 0), "nothing drawn at 0x0");
        tm.resize((4, 0)).unwrap();
        tm.apply(&input, &out).unwrap();
        assert!(out.read_rgba8(0).iter().all(|&b| b == 0), "nothing drawn at 4x0");
        tm.resize((4, 4)).unwrap();
        tm.apply(&input, &out).unwrap();
        assert!(out.read_rgba8(0).chunks(4).all(|p| p[0] > 100 && p[3] == 255), "drawn after resizing");
    });
}

#[test]
fn apply_draws_into_a_borrowed_default_framebuffer() {
    with_gl_sized(32, 16, |ctx| {
        let px: Vec<[f32; 3]> = (0..32 * 16).map(|i| [i as f32 / 64.0, 0.5, 2.0]).collect();
        let input = float_texture(ctx, 32, 16, TextureFormat::Rgba32f, &px);
        let s = TonemapSettings::THESIS;
        let mut tm = Tonemap::new(ctx, (32, 16), s.clone()).unwrap();
        unsafe { gl::Enable(gl::FRAMEBUFFER_SRGB) };
        let window = Framebuffer::borrowed(ctx, 0, [0, 0, 32, 16]).unwrap();
        tm.apply(&input, &window).unwrap();
        let srgb_still_on = unsafe { gl::IsEnabled(gl::FRAMEBUFFER_SRGB) } == gl::TRUE;
        unsafe { gl::Disable(gl::FRAMEBUFFER_SRGB) };
        assert!(srgb_still_on, "GL_FRAMEBUFFER_SRGB is restored");
        let mut bytes = vec![0u8; 32 * 16 * 4];
        unsafe {
            gl::BindFramebuffer(gl::READ_FRAMEBUFFER, 0);
            gl::ReadBuffer(gl::BACK);
            gl::PixelStorei(gl::PACK_ALIGNMENT, 1);
            gl::ReadPixels(0, 0, 32, 16, gl::RGBA, gl::UNSIGNED_BYTE, bytes.as_mut_ptr() as *mut _);
        }
        let got: Vec<f32> = bytes.iter().map(|&b| b as f32 / 255.0).collect();
        let mut want = expected(&s, 1.0, &px, true);
        // The window may have no alpha channel: compare colour only.
        for (g, w) in got.chunks(4).zip(want.chunks_mut(4)) {
            w[3] = g[3];
        }
        assert_close("tonemap-default-framebuffer", &got, &want, 32, 16, ONE_CODE);
    });
}

#[test]
fn auto_exposure_converges_to_key_over_luminance_and_adapts_at_its_speed() {
    with_gl(|ctx| {
        let (l1, l2, key, speed, dt) = (2.0f32, 0.125f32, 0.18f32, 2.0f32, 1.0f32 / 60.0);
        let uniform = |l: f32| float_texture(ctx, 64, 32, TextureFormat::Rgba16f, &vec![[l; 3]; 64 * 32]);
        let (bright, dark) = (uniform(l1), uniform(l2));
        let auto = AutoExposureSettings { key, speed, ..AutoExposureSettings::DEFAULT };
        let s = TonemapSettings { auto_exposure: Some(auto), ..TonemapSettings::THESIS };
        let out = target(ctx, 64, 32, TextureFormat::Rgba8);
        let mut tm = Tonemap::new(ctx, (64, 32), s.clone()).unwrap();
        tm.set_frame_time(dt);
        // The first frame starts at the measured luminance.
        tm.apply(&bright, &out).unwrap();
        let first = tm.adapted_luminance().unwrap();
        assert!((first / l1 - 1.0).abs() < 1e-3, "first frame adapted to {first}, expected {l1}");
        assert!((tm.current_exposure() - key / l1).abs() < 1e-3 * key / l1);
        // Then it moves in log2 by 1 - exp(-dt * speed) per frame.
        let mut cpu = l1.log2();
        let mut worst = 0f32;
        for frame in 1..=90 {
            tm.apply(&dark, &out).unwrap();
            cpu = glfx_effects::tonemap::auto_exposure::adapt_log_luminance(cpu, l2.log2(), dt, speed);
            if frame % 15 == 0 {
                let gpu = tm.adapted_luminance().unwrap().log2();
                worst = worst.max((gpu - cpu).abs());
                assert!((gpu - cpu).abs() < 0.01, "frame {frame}: log2 adapted {gpu}, expected {cpu}");
            }
        }
        // After 1.5 s at speed 2/s, exp(-3) = 5% of the 4-stop step is left; it is not there yet.
        let halfway = tm.adapted_luminance().unwrap();
        assert!(halfway > l2 * 1.1, "adapted {halfway} too fast");
        for _ in 0..600 {
            tm.apply(&dark, &out).unwrap();
        }
        let e = tm.current_exposure();
        assert!((e / (key / l2) - 1.0).abs() < 0.01, "converged exposure {e}, expected key/L = {}", key / l2);
        // The image uses that exposure.
        let want = expected(&s, key / l2, &[[l2; 3]; 64 * 32], true);
        assert_close("tonemap-auto-exposure", &read_unorm(&out), &want, 64, 32, ONE_CODE);
        println!("auto exposure: max |log2 GPU - log2 CPU| = {worst:e}, converged exposure {e} (key/L = {})", key / l2);
        // Turning it off frees it.
        tm.set_settings(TonemapSettings::THESIS).unwrap();
        assert_eq!(tm.adapted_luminance(), None);
    });
}

/// The frames that break a meter (issue 26): black, a sky at the fp16 maximum, and NaN and Inf
/// pixels. Each keeps a finite exposure, the one the clamped log-average gives.
#[test]
fn auto_exposure_stays_finite_on_black_sky_and_non_finite_frames() {
    with_gl(|ctx| {
        let (w, h) = (64u32, 32u32);
        let auto = AutoExposureSettings::DEFAULT;
        let (lo, hi) = (auto.min_luminance.log2(), auto.max_luminance.log2());
        let luminance = |c: [f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        // Per pixel as luminance.glsl: NaN to 0, clamped to [0, fp16 max], log2 clamped.
        let metered = |px: &[[f32; 3]]| {
            let log = |c: [f32; 3]| {
                let c = c.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 65504.0) });
                (luminance(c).max(1e-30) as f64).log2().clamp(lo as f64, hi as f64)
            };
            (px.iter().map(|&c| log(c)).sum::<f64>() / px.len() as f64).exp2() as f32
        };
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let mixed: Vec<[f32; 3]> = (0..w * h)
            .map(|i| match i % 4 {
                0 => [nan; 3],
                1 => [inf; 3],
                2 => [-inf, 1.0, nan],
                _ => [0.5; 3],
            })
            .collect();
        let frames = [
            ("black", vec![[0.0f32; 3]; (w * h) as usize]),
            ("a sky at the fp16 maximum", vec![[65504.0f32; 3]; (w * h) as usize]),
            ("NaN, +Inf, -Inf and grey", mixed),
        ];
        for (name, px) in frames {
            let input = float_texture(ctx, w, h, TextureFormat::Rgba32f, &px);
            let s = TonemapSettings { auto_exposure: Some(auto.clone()), ..TonemapSettings::THESIS };
            let out = target(ctx, w, h, TextureFormat::Rgba16f);
            let mut tm = Tonemap::new(ctx, (w, h), s).unwrap();
            tm.set_frame_time(1.0 / 60.0);
            for _ in 0..5 {
                tm.apply(&input, &out).unwrap();
            }
            let e = tm.current_exposure();
            let want = auto.key / metered(&px);
            println!("auto exposure on {name}: exposure {e:e} (the clamped log-average gives {want:e})");
            assert!(e.is_finite() && e > 0.0, "{name}: exposure {e}");
            assert!((e / want - 1.0).abs() < 1e-3, "{name}: exposure {e}, want {want}");
            let img = out.read_rgba_f32(0);
            assert!(img.iter().all(|v| v.is_finite()), "{name}: a non-finite pixel in the output");
        }
    });
}

#[test]
fn copy_pass_reproduces_its_input_and_drops_nan() {
    with_gl(|ctx| {
        let px: Vec<[f32; 3]> = (0..64)
            .map(|i| [i as f32 * 1000.0, 1.0 / (i as f32 + 1.0), if i == 5 { f32::NAN } else { 0.25 }])
            .collect();
        let input = float_texture(ctx, 8, 8, TextureFormat::Rgba32f, &px);
        let out = target(ctx, 8, 8, TextureFormat::Rgba32f);
        Blit::new(ctx).unwrap().copy(&input, &out);
        let want: Vec<f32> =
            px.iter().flat_map(|p| [p[0], p[1], if p[2].is_nan() { 0.0 } else { p[2] }, 1.0]).collect();
        let got = out.read_rgba_f32(0);
        let rel: Vec<f32> = got.iter().zip(&want).map(|(g, w)| (g - w).abs() / w.abs().max(1.0)).collect();
        assert_close("copy-pass", &rel, &vec![0.0; rel.len()], 8, 8, Tolerance::all_within(1e-5));
    });
}

/// Median ms of 20 runs after one warm-up run (glFinish around each).
fn median_ms(f: impl FnMut()) -> f64 {
    glfx_tests::time_ms_warm(1, 20, f).0
}

/// `cargo test -p glfx-tests --release --test tonemap -- --ignored --nocapture tonemap_cost`
#[test]
#[ignore]
fn tonemap_cost_at_1280x720() {
    with_gl(|ctx| {
        let (w, h) = (1280, 720);
        let px: Vec<[f32; 3]> = (0..w * h).map(|i| [(i % 977) as f32 / 97.0, 0.3, 1.5]).collect();
        let input = float_texture(ctx, w, h, TextureFormat::Rgba16f, &px);
        let out = target(ctx, w, h, TextureFormat::Rgba8);
        let hdr_out = target(ctx, w, h, TextureFormat::Rgba16f);
        println!("renderer: {}", ctx.info().renderer);
        let blit = Blit::new(ctx).unwrap();
        println!("copy RGBA16F -> RGBA8: {:.3} ms", median_ms(|| blit.copy(&input, &out)));
        println!("copy RGBA16F -> RGBA16F: {:.3} ms", median_ms(|| blit.copy(&input, &hdr_out)));
        let presets = [
            ("THESIS", TonemapSettings::THESIS),
            ("THESIS_REINHARD", TonemapSettings::THESIS_REINHARD),
            ("FILMIC", TonemapSettings::FILMIC),
            ("AGX", TonemapSettings::AGX),
            ("NEUTRAL", TonemapSettings::NEUTRAL),
            ("AUTO", TonemapSettings::AUTO),
            ("NaN/Inf view", TonemapSettings { view: View::NanInf, ..TonemapSettings::FILMIC }),
        ];
        for (name, s) in presets {
            let mut tm = Tonemap::new(ctx, (w, h), s).unwrap();
            println!("tonemap {name}: {:.3} ms", median_ms(|| tm.apply(&input, &out).unwrap()));
        }
    });
}

/// Into an `SRGB8_ALPHA8` target the pass leaves the exact sRGB curve to GL
/// (`GL_FRAMEBUFFER_SRGB` on, no `pow` in the shader). Measured on llvmpipe: the same bytes as
/// the shader's curve into RGBA8 within 1 code on a 0..4 HDR ramp (37 of 256 pixels differ).
#[test]
fn an_srgb_target_encodes_like_the_shader_within_one_code() {
    with_gl(|ctx| {
        let (w, h) = (256, 1);
        let ramp: Vec<[f32; 3]> = (0..w)
            .map(|i| {
                let v = i as f32 / 64.0;
                [v, v * 0.5, v * 0.25]
            })
            .collect();
        let input = float_texture(ctx, w, h, TextureFormat::Rgba32f, &ramp);
        let mut tm = Tonemap::new(ctx, (w, h), TonemapSettings::FILMIC).unwrap();
        let (plain, srgb) = (target(ctx, w, h, TextureFormat::Rgba8), target(ctx, w, h, TextureFormat::Srgb8Alpha8));
        tm.apply(&input, &plain).unwrap();
        tm.apply(&input, &srgb).unwrap();
        let (a, b) = (plain.read_rgba8(0), srgb.read_rgba8(0));
        let max = a.iter().zip(&b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
        let differ = a.chunks(4).zip(b.chunks(4)).filter(|(x, y)| x != y).count();
        println!("sRGB target vs shader encode: max {max} codes, {differ} of {w} pixels differ");
        assert!(max <= 1, "GL's encode differs by {max} codes");
        assert!(a.chunks(4).any(|p| p[0] > 128 && p[0] < 250), "the ramp spans the curve");
        assert_eq!(tm.compiled_variants(), 2, "the sRGB-target variant is built on first use");
    });
}

/// The fold takes as many layers as it has texture units for, each with its op, in order: 14
/// constant layers cycling through Add, Mix and AddTexels onto a constant input match the CPU
/// fold of the same values; one more layer is an error naming the count.
#[test]
fn the_fold_composites_every_layer_up_to_the_unit_budget_in_order() {
    use glfx_effects::tonemap::{Layer, LayerFold, LayerOp, Layers, MAX_LAYERS};
    with_gl(|ctx| {
        let (w, h) = (4, 4);
        let input = float_texture(ctx, w, h, TextureFormat::Rgba32f, &vec![[0.5, 0.25, 2.0]; (w * h) as usize]);
        let values: Vec<[f32; 3]> =
            (0..MAX_LAYERS).map(|i| [0.1 * (i + 1) as f32, 1.0 / (i + 1) as f32, 0.05 * i as f32]).collect();
        let textures: Vec<Texture2D> = values
            .iter()
            .map(|v| float_texture(ctx, w, h, TextureFormat::Rgba32f, &vec![*v; (w * h) as usize]))
            .collect();
        let ops: Vec<LayerOp> = (0..MAX_LAYERS)
            .map(|i| match i % 3 {
                0 => LayerOp::Add(0.5 + 0.1 * i as f32),
                1 => LayerOp::Mix(0.3),
                _ => LayerOp::AddTexels,
            })
            .collect();
        let layers: Vec<Layer> = textures.iter().zip(&ops).map(|(texture, &op)| Layer { texture, op }).collect();
        let mut c = [0.5f32, 0.25, 2.0];
        for (v, op) in values.iter().zip(&ops) {
            c = std::array::from_fn(|k| match *op {
                LayerOp::Add(s) => c[k] + s * v[k],
                LayerOp::Mix(s) => c[k] + (v[k] - c[k]) * s,
                LayerOp::AddTexels => c[k] + v[k],
            });
        }
        let out = target(ctx, w, h, TextureFormat::Rgba32f);
        LayerFold::new(ctx).unwrap().apply(&input, &Layers::new(layers.iter().copied()).unwrap(), &out).unwrap();
        let px = out.read_rgba_f32(0);
        for p in px.chunks(4) {
            for k in 0..3 {
                assert!((p[k] - c[k]).abs() <= 1e-5 * c[k].abs().max(1.0), "channel {k}: {} against {}", p[k], c[k]);
            }
        }
        let one_more = layers.iter().copied().chain(std::iter::once(layers[0]));
        let e = Layers::new(one_more).err().expect("too many layers").to_string();
        assert!(e.contains("layers") && e.contains(&(MAX_LAYERS + 1).to_string()), "{e}");
    });
}
