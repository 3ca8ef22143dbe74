//! Render tests of `glfx_effects::bloom` against independent CPU references:
//! - the Gaussian bright pass against a CPU box average of the soft-threshold curve;
//! - the separable (and tap-shared) Gaussian against a direct 2-D convolution;
//! - the mip chain against an f64 CPU implementation of the same 13-tap / tent filters;
//! - energy conservation of the chain for a single bright pixel;
//! - the NaN / +Inf guard; zero sizes; settings validation; the composites.
//!
//! Images are indexed `y * w + x` with row 0 at the bottom, as GL reads them. `cost_at_1280x720`
//! (ignored) prints the timings written in docs/effects/bloom.md.

mod reference;
mod support;

use glfx_effects::bloom::{Bloom, BloomFormat, BloomMode, BloomSettings};
use glfx_effects::EffectError;
use glfx_gl::TextureFormat;
use glfx_tests::quad::target;
use glfx_tests::{assert_close, with_gl, Tolerance};
use reference::{direct_gaussian, expected_composite, prefilter_texel, read_rgb, reference_chain, rgb_at, to_rgba};
use support::{peak, psf_sigma, scene, spread_stats, upload};

// ---------------------------------------------------------------------------------------------
// Gaussian mode

#[test]
fn gaussian_bright_pass_is_the_box_average_of_the_soft_threshold() {
    with_gl(|ctx| {
        let (w, h) = (128u32, 96u32);
        let input_px = scene(w, h);
        let input = upload(ctx, w, h, TextureFormat::Rgba32f, &input_px);
        let out = target(ctx, w, h, TextureFormat::Rgba32f);
        for (name, s) in [("low", BloomSettings::LOW), ("thesis", BloomSettings::THESIS)] {
            let f = s.resolution.factor();
            let mut bloom = Bloom::new(ctx, (w, h), s.clone()).unwrap();
            bloom.apply(&input, &out).unwrap();
            let got = bloom.bright_texture().unwrap().read_rgba_f32(0);
            let (bw, bh) = (w / f, h / f);
            let mut expected = Vec::new();
            for y in 0..bh {
                for x in 0..bw {
                    let mut sum = [0.0; 3];
                    for j in 0..f {
                        for i in 0..f {
                            let c =
                                prefilter_texel(rgb_at(&input_px, w, (x * f + i) as i64, (y * f + j) as i64, h), &s);
                            (0..3).for_each(|k| sum[k] += c[k] / (f * f) as f64);
                        }
                    }
                    expected.push(sum);
                }
            }
            let expected = to_rgba(&expected);
            // fp16 storage: half an ulp is 2^-11 relative; 1e-3 of the peak covers it.
            let tol = 1e-3 * peak(&expected);
            let r = assert_close(&format!("bloom-bright-{name}"), &got, &expected, bw, bh, Tolerance::all_within(tol));
            eprintln!("bright pass {name}: max abs {:.3e} (peak {})", r.max_diff, peak(&expected));
        }
    });
}

#[test]
fn separable_gaussian_matches_a_direct_2d_convolution() {
    with_gl(|ctx| {
        let (w, h) = (256u32, 192u32);
        let input = upload(ctx, w, h, TextureFormat::Rgba32f, &scene(w, h));
        let out = target(ctx, w, h, TextureFormat::Rgba32f);
        let cases = [
            ("low", BloomSettings::LOW),
            ("low-unshared", BloomSettings { tap_sharing: false, ..BloomSettings::LOW }),
            ("thesis", BloomSettings::THESIS),
            ("thesis-unshared", BloomSettings { tap_sharing: false, ..BloomSettings::THESIS }),
            ("wide-quarter", BloomSettings { sigma: 24.0, ..BloomSettings::LOW }),
        ];
        for (name, s) in cases {
            let mut bloom = Bloom::new(ctx, (w, h), s.clone()).unwrap();
            bloom.apply(&input, &out).unwrap();
            let bright = read_rgb(&bloom.bright_texture().unwrap().read_rgba_f32(0));
            let got = bloom.bloom_texture().unwrap().read_rgba_f32(0);
            let f = s.resolution.factor();
            let (bw, bh) = (w / f, h / f);
            let sigma = s.sigma as f64 / f as f64;
            let r = (3.0 * sigma).ceil().max(1.0) as i64;
            let expected = to_rgba(&direct_gaussian(&bright, bw as usize, bh as usize, sigma, r));
            // fp16 storage of the intermediate and the result: 2e-3 of the peak, every texel.
            let tol = 2e-3 * peak(&expected);
            let rep = assert_close(&format!("bloom-gauss-{name}"), &got, &expected, bw, bh, Tolerance::all_within(tol));
            eprintln!(
                "gaussian {name}: {} taps/pass, max abs {:.3e} = {:.2e} of peak {:.3}",
                bloom.blur_taps(),
                rep.max_diff,
                rep.max_diff / peak(&expected),
                peak(&expected)
            );
        }
    });
}

#[test]
fn gaussian_composite_adds_strength_times_the_upsampled_bloom() {
    with_gl(|ctx| {
        let (w, h) = (128u32, 96u32);
        let input_px = scene(w, h);
        let input = upload(ctx, w, h, TextureFormat::Rgba32f, &input_px);
        let out = target(ctx, w, h, TextureFormat::Rgba32f);
        let s = BloomSettings { strength: 1.3, ..BloomSettings::THESIS };
        let mut bloom = Bloom::new(ctx, (w, h), s.clone()).unwrap();
        bloom.apply(&input, &out).unwrap();
        let b = bloom.bloom_texture().unwrap().read_rgba_f32(0);
        let expected = expected_composite(&input_px, (w, h), &b, (w / 2, h / 2), |a, b| a + s.strength * b);
        let got = out.read_rgba_f32(0);
        let tol = 1e-3 * peak(&expected);
        let r = assert_close("bloom-gauss-composite", &got, &expected, w, h, Tolerance::all_within(tol));
        eprintln!("gaussian composite: max abs {:.3e}", r.max_diff);
    });
}

// ---------------------------------------------------------------------------------------------
// Mip chain

#[test]
fn mip_chain_matches_an_f64_reference_of_its_filters() {
    with_gl(|ctx| {
        let (w, h) = (256u32, 256u32);
        let input_px = scene(w, h);
        let input = upload(ctx, w, h, TextureFormat::Rgba32f, &input_px);
        let out = target(ctx, w, h, TextureFormat::Rgba32f);
        // Relative-to-peak tolerances: R11G11B10F keeps 6/6/5 mantissa bits (half an ulp is
        // 0.8% / 1.6%), rounded at every one of ~2n stores; fp16 keeps 11.
        let cases = [
            ("medium", BloomSettings::MEDIUM, 4e-2),
            ("high", BloomSettings::HIGH, 4e-2),
            ("ultra", BloomSettings::ULTRA, 2e-3),
            (
                "high-threshold-nokaris",
                BloomSettings { threshold: 1.0, karis_average: false, ..BloomSettings::HIGH },
                4e-2,
            ),
            ("ultra-radius2", BloomSettings { upsample_radius: 2.0, mip_count: 4, ..BloomSettings::ULTRA }, 2e-3),
        ];
        for (name, s, rel) in cases {
            let mut bloom = Bloom::new(ctx, (w, h), s.clone()).unwrap();
            bloom.apply(&input, &out).unwrap();
            let (ref_mips, ref_bloom) = reference_chain(&input_px, w, h, &s);
            let mips = bloom.mip_textures();
            assert_eq!(mips.len(), s.mip_count as usize);
            let m0 = mips[0].read_rgba_f32(0);
            let e0 = to_rgba(&ref_mips[0].px);
            let (mw, mh) = (ref_mips[0].w as u32, ref_mips[0].h as u32);
            let r0 =
                assert_close(&format!("bloom-mip0-{name}"), &m0, &e0, mw, mh, Tolerance::all_within(rel * peak(&e0)));
            let got = bloom.bloom_texture().unwrap().read_rgba_f32(0);
            let expected = to_rgba(&ref_bloom.px);
            let tol = Tolerance::all_within(rel * peak(&expected));
            let r = assert_close(&format!("bloom-chain-{name}"), &got, &expected, mw, mh, tol);
            let mean_err: f32 = got.iter().zip(&expected).map(|(a, b)| (a - b).abs()).sum::<f32>() / got.len() as f32;
            eprintln!(
                "chain {name}: mip0 max abs {:.2e} of peak; bloom max abs {:.3e} = {:.2e} of peak {:.3}, mean abs {:.2e}",
                r0.max_diff / peak(&e0),
                r.max_diff,
                r.max_diff / peak(&expected),
                peak(&expected),
                mean_err
            );
            // The composite: mix(input, bilinear(bloom), strength).
            let outp = out.read_rgba_f32(0);
            let want =
                expected_composite(&input_px, (w, h), &got, (mw, mh), |a, b| a * (1.0 - s.strength) + s.strength * b);
            let tol = Tolerance::all_within(1e-3 * peak(&want));
            let rc = assert_close(&format!("bloom-chain-composite-{name}"), &outp, &want, w, h, tol);
            eprintln!("chain composite {name}: max abs {:.3e}", rc.max_diff);
        }
    });
}

#[test]
fn mip_chain_conserves_the_energy_of_a_single_bright_pixel() {
    with_gl(|ctx| {
        let value = 100.0f32;
        for (name, s) in [("high", BloomSettings::HIGH), ("ultra", BloomSettings::ULTRA)] {
            // Big enough that the smallest mip is 8x8: clamp-to-edge then moves almost nothing.
            let (w, h) = (8 << s.mip_count, 8 << s.mip_count);
            let mut px = vec![0.0f32; (w * h * 4) as usize];
            let p = (((h / 2 + 14) * w + w / 2 - 6) * 4) as usize;
            px[p..p + 4].copy_from_slice(&[value, value, value, 1.0]);
            let input = upload(ctx, w, h, TextureFormat::Rgba32f, &px);
            let out = target(ctx, w, h, TextureFormat::Rgba32f);
            let plain = BloomSettings { karis_average: false, ..s.clone() };
            let mut bloom = Bloom::new(ctx, (w, h), plain.clone()).unwrap();
            bloom.apply(&input, &out).unwrap();
            // A half-resolution texel covers 4 input pixels.
            let bloom_px = bloom.bloom_texture().unwrap().read_rgba_f32(0);
            let energy = |v: &[f32], area: f64| v.chunks(4).map(|c| c[0] as f64).sum::<f64>() * area;
            let e_gpu = energy(&bloom_px, 4.0) / value as f64;
            let (_, rb) = reference_chain(&px, w, h, &plain);
            let e_ref = rb.px.iter().map(|c| c[0]).sum::<f64>() * 4.0 / value as f64;
            let e_out = energy(&out.read_rgba_f32(0), 1.0) / value as f64;
            eprintln!("energy {name} ({w}x{h}): bloom/input = {e_gpu:.5} (f64 reference {e_ref:.5}), output/input = {e_out:.5}");
            eprintln!(
                "  effective PSF σ (rms radius per axis, full-res px): {:.2}",
                psf_sigma(&bloom_px, w / 2, (w / 2 - 6, h / 2 + 14))
            );
            // The f64 filters lose only what clamp-to-edge moves at the borders (measured 7e-5).
            assert!((e_ref - 1.0).abs() < 1e-3, "{name}: reference energy {e_ref}");
            // Storage: llvmpipe truncates to R11G11B10F (-3.3% measured); fp16 rounds.
            let tol = if s.format == BloomFormat::R11g11b10f { 0.04 } else { 0.005 };
            assert!((e_gpu - 1.0).abs() < tol, "{name}: bloom energy {e_gpu} of the input's");
            assert!((e_out - 1.0).abs() < tol, "{name}: output energy {e_out} of the input's");
            // With Karis the isolated pixel is damped on purpose.
            let mut karis = Bloom::new(ctx, (w, h), s.clone()).unwrap();
            karis.apply(&input, &out).unwrap();
            let e_karis = energy(&karis.bloom_texture().unwrap().read_rgba_f32(0), 4.0) / value as f64;
            eprintln!("energy {name} with Karis: {e_karis:.5}");
            assert!(e_karis < 0.5, "Karis must damp a firefly: {e_karis}");
        }
    });
}

/// What the half-resolution level buys where it matters: the glow of one small bright feature.
/// A 3x3 block of 50s in a black 512² image through each mip-chain preset (Karis off, so the
/// block's energy goes through whole); the bloom added to the output (output − (1 − s)·input)
/// compared with ULTRA's within 32 px of the block, as mean |difference| over ULTRA's mean
/// there. Measured on llvmpipe: HIGH 2.7% (its R11G11B10F storage), MEDIUM 21.7% (it starts at
/// quarter resolution), LOW 1513% (the thesis' thresholded additive look, not the chain's).
/// MEDIUM must differ at least 3x more than HIGH.
#[test]
fn the_half_resolution_level_shapes_a_small_highlight() {
    with_gl(|ctx| {
        let (w, h) = (512u32, 512u32);
        let (cx, cy) = (250i64, 260i64);
        let mut px = vec![0.0f32; (w * h * 4) as usize];
        for y in cy - 1..=cy + 1 {
            for x in cx - 1..=cx + 1 {
                let i = ((y as u32 * w + x as u32) * 4) as usize;
                px[i..i + 4].copy_from_slice(&[50.0, 50.0, 50.0, 1.0]);
            }
        }
        let input = upload(ctx, w, h, TextureFormat::Rgba32f, &px);
        let out = target(ctx, w, h, TextureFormat::Rgba32f);
        let glow = |s: &BloomSettings| -> Vec<f32> {
            let s = BloomSettings { karis_average: false, ..s.clone() };
            let mut bloom = Bloom::new(ctx, (w, h), s.clone()).unwrap();
            bloom.apply(&input, &out).unwrap();
            let o = out.read_rgba_f32(0);
            (0..(w * h) as usize)
                .filter(|i| ((*i as i64 % w as i64) - cx).abs() <= 32 && ((*i as i64 / w as i64) - cy).abs() <= 32)
                .map(|i| o[i * 4] - (1.0 - s.strength) * px[i * 4])
                .collect()
        };
        let reference = glow(&BloomSettings::ULTRA);
        let mean = reference.iter().map(|v| v.abs() as f64).sum::<f64>() / reference.len() as f64;
        let error = |s: &BloomSettings| {
            let g = glow(s);
            g.iter().zip(&reference).map(|(a, b)| (a - b).abs() as f64).sum::<f64>() / g.len() as f64 / mean
        };
        let (high, medium) = (error(&BloomSettings::HIGH), error(&BloomSettings::MEDIUM));
        let low = error(&BloomSettings::LOW);
        eprintln!(
            "small highlight vs ULTRA: HIGH {:.2}%, MEDIUM {:.2}%, LOW {:.2}%",
            high * 100.0,
            medium * 100.0,
            low * 100.0
        );
        assert!(medium >= 3.0 * high, "HIGH's half-resolution level buys nothing here: {high} vs {medium}");
    });
}

// ---------------------------------------------------------------------------------------------
// Robustness

#[test]
fn one_nan_and_one_inf_pixel_do_not_spread() {
    with_gl(|ctx| {
        let (w, h) = (256u32, 192u32);
        let clean = scene(w, h);
        let mut dirty = clean.clone();
        let (nan_xy, inf_xy) = ((77u32, 115u32), (200u32, 100u32));
        let i = ((nan_xy.1 * w + nan_xy.0) * 4) as usize;
        dirty[i..i + 3].copy_from_slice(&[f32::NAN; 3]);
        let i = ((inf_xy.1 * w + inf_xy.0) * 4) as usize;
        dirty[i..i + 3].copy_from_slice(&[f32::INFINITY; 3]);
        let clean_tex = upload(ctx, w, h, TextureFormat::Rgba32f, &clean);
        let dirty_tex = upload(ctx, w, h, TextureFormat::Rgba32f, &dirty);
        let out_clean = target(ctx, w, h, TextureFormat::Rgba32f);
        let out_dirty = target(ctx, w, h, TextureFormat::Rgba32f);
        let presets = [
            ("low", BloomSettings::LOW),
            ("thesis", BloomSettings::THESIS),
            ("medium", BloomSettings::MEDIUM),
            ("high", BloomSettings::HIGH),
            ("ultra", BloomSettings::ULTRA),
        ];
        for (name, s) in presets {
            let mut bloom = Bloom::new(ctx, (w, h), s.clone()).unwrap();
            bloom.apply(&clean_tex, &out_clean).unwrap();
            bloom.apply(&dirty_tex, &out_dirty).unwrap();
            let a = out_clean.read_rgba_f32(0);
            let b = out_dirty.read_rgba_f32(0);
            assert!(b.iter().all(|v| v.is_finite()), "{name}: non-finite output");
            for t in [bloom.bloom_texture().unwrap(), bloom.bright_texture().unwrap()] {
                assert!(t.read_rgba_f32(0).iter().all(|v| v.is_finite()), "{name}: non-finite intermediate");
            }
            // Outside the bad pixels themselves (and, for +Inf, outside a 32-pixel radius where
            // the clamped 1000 highlight blooms), the difference stays under 0.05: no box.
            let st = spread_stats(&a, &b, (w, h), nan_xy, inf_xy, 32.0);
            let (worst_nan, worst_inf, worst_far, spread) = (st[0], st[1], st[2], st[3]);
            eprintln!("nan/inf {name}: max diff near NaN {worst_nan:.3e}, near Inf {worst_inf:.3e} (over 0.05 up to {spread:.1} px away), elsewhere {worst_far:.3e}");
            assert!(
                worst_nan <= 0.05 && worst_far <= 0.05,
                "{name}: NaN/Inf spread: {worst_nan} near NaN, {worst_far} elsewhere"
            );
            // The +Inf texel itself comes out as the fp16 maximum (additive), or mixed from it.
            let k = ((inf_xy.1 * w + inf_xy.0) * 4) as usize;
            let lowest = if s.mode == BloomMode::Gaussian { 65504.0 } else { (1.0 - s.strength) * 65504.0 };
            assert!(b[k] >= lowest - 1.0 && b[k] <= 65504.0, "{name}: +Inf input texel gave {}", b[k]);
        }
    });
}

#[test]
fn zero_size_does_nothing_until_resized() {
    with_gl(|ctx| {
        for s in [BloomSettings::THESIS, BloomSettings::MEDIUM, BloomSettings::HIGH] {
            let input = upload(ctx, 32, 32, TextureFormat::Rgba32f, &scene(32, 32));
            let out = target(ctx, 32, 32, TextureFormat::Rgba32f);
            out.clear([0.25, 0.5, 0.75, 1.0]);
            let mut bloom = Bloom::new(ctx, (0, 720), s.clone()).unwrap();
            assert!(bloom.bright_texture().is_none() && bloom.bloom_texture().is_none());
            assert!(bloom.mip_textures().is_empty());
            bloom.apply(&input, &out).unwrap();
            assert!(out.read_rgba_f32(0).chunks(4).all(|p| p == [0.25, 0.5, 0.75, 1.0]), "output touched at zero size");
            bloom.resize((32, 32)).unwrap();
            bloom.apply(&input, &out).unwrap();
            assert!(out.read_rgba_f32(0).chunks(4).any(|p| p != [0.25, 0.5, 0.75, 1.0]));
            bloom.resize((1280, 0)).unwrap();
            bloom.apply(&input, &out).unwrap();
            assert!(bloom.bloom_texture().is_none());
            // Tiny sizes still work (mips clamp to 1x1).
            bloom.resize((3, 1)).unwrap();
            bloom.apply(&input, &out).unwrap();
        }
    });
}

#[test]
fn invalid_settings_are_errors_and_keep_the_old_ones() {
    with_gl(|ctx| {
        let bad = BloomSettings { mip_count: 12, ..BloomSettings::HIGH };
        assert!(matches!(Bloom::new(ctx, (64, 64), bad.clone()), Err(EffectError::Setting { field: "mip_count", .. })));
        let mut bloom = Bloom::new(ctx, (64, 64), BloomSettings::default()).unwrap();
        assert_eq!(bloom.settings().mode, BloomMode::MipChain);
        let err = bloom.set_settings(BloomSettings { strength: f32::NAN, ..BloomSettings::LOW }).unwrap_err();
        assert!(err.to_string().contains("strength"), "{err}");
        assert_eq!(bloom.settings(), &BloomSettings::HIGH);
        bloom.set_settings(BloomSettings::LOW).unwrap();
        assert_eq!(bloom.mip_textures().len(), 0);
        assert_eq!(bloom.bright_texture().unwrap().size(), (16, 16));
    });
}

#[test]
fn a_constant_image_stays_constant_through_the_karis_chain() {
    with_gl(|ctx| {
        let (w, h) = (64u32, 64u32);
        let c = [0.8f32, 0.4, 2.0, 1.0];
        let px: Vec<f32> = (0..w * h).flat_map(|_| c).collect();
        let input = upload(ctx, w, h, TextureFormat::Rgba32f, &px);
        let out = target(ctx, w, h, TextureFormat::Rgba32f);
        let mut bloom = Bloom::new(ctx, (w, h), BloomSettings { strength: 0.5, ..BloomSettings::ULTRA }).unwrap();
        bloom.apply(&input, &out).unwrap();
        let got = out.read_rgba_f32(0);
        assert_close("bloom-constant", &got, &px, w, h, Tolerance::all_within(2e-3));
    });
}

/// The first downsample gathers its 6×6 texels with its own clamp-to-edge sampler: an input
/// whose own wrap mode repeats blooms as the clamped one does. A bright column at the left edge
/// would otherwise bleed onto the right edge through the wrap.
#[test]
fn the_input_texture_s_wrap_mode_does_not_reach_the_first_downsample() {
    use glfx_gl::{Texture2D, TextureDesc, Wrap};
    with_gl(|ctx| {
        let (w, h) = (64u32, 32u32);
        let px: Vec<f32> = (0..w * h)
            .flat_map(|i| if i % w == 0 { [50.0f32, 40.0, 30.0, 1.0] } else { [0.1, 0.1, 0.1, 1.0] })
            .collect();
        let run = |wrap: Wrap| {
            let desc = TextureDesc { wrap, ..TextureDesc::target(w, h, TextureFormat::Rgba32f, "bloom-wrap-input") };
            let input = Texture2D::new(ctx, &desc).unwrap();
            input.upload_f32(0, &px);
            let out = target(ctx, w, h, TextureFormat::Rgba32f);
            let mut bloom = Bloom::new(ctx, (w, h), BloomSettings::ULTRA).unwrap();
            bloom.apply(&input, &out).unwrap();
            out.read_rgba_f32(0)
        };
        let (clamped, repeated) = (run(Wrap::Clamp), run(Wrap::Repeat));
        assert_close("bloom-wrap", &repeated, &clamped, w, h, Tolerance::all_within(1e-6));
    });
}

// ---------------------------------------------------------------------------------------------
// Cost

#[test]
#[ignore = "timing: run with --ignored --nocapture on the target machine"]
fn cost_at_1280x720() {
    with_gl(|ctx| {
        let (w, h) = (1280u32, 720u32);
        let input = upload(ctx, w, h, TextureFormat::Rgba16f, &scene(w, h));
        let out = target(ctx, w, h, TextureFormat::Rgba16f);
        eprintln!("renderer: {}", ctx.info().renderer);
        for (name, s) in [
            ("LOW", BloomSettings::LOW),
            ("THESIS", BloomSettings::THESIS),
            ("MEDIUM", BloomSettings::MEDIUM),
            ("HIGH", BloomSettings::HIGH),
            ("ULTRA", BloomSettings::ULTRA),
        ] {
            let mut bloom = Bloom::new(ctx, (w, h), s).unwrap();
            // 2 warm-up applies, then 10 timed ones.
            let (med, min) = glfx_tests::time_ms_warm(2, 10, || bloom.apply(&input, &out).unwrap());
            eprintln!("{name}: median {med:.2} ms, min {min:.2} ms (10 runs)");
        }
    });
}
