//! Auto exposure against the exact meter: the metered EV of each preset against the percentile
//! mean (and, with percentiles 0 and 1, the log-average) of the read-back HDR frame computed on
//! the CPU in f64; the adaptation against `metering::adapt_ev`, frame by frame, with the frames
//! it takes to converge after a step in brightness; the flicker on a still camera rendered with
//! TAA's jitter; the chain's tone mapping with the metered exposure; and the extremes (black,
//! fp16 maximum, NaN/Inf, 1×1), which keep a finite exposure inside the metering range.

use glam::{Vec2, Vec3};
use glfx_effects::exposure::metering::{adapt_ev, histogram_mean, log2_exposure};
use glfx_effects::exposure::{AutoExposure, ExposureReading, ExposureSettings};
use glfx_effects::post::{PostChain, PostFeatures, PostInput, PostSettings};
use glfx_effects::tonemap::TonemapSettings;
use glfx_gl::{Context, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::{lit_frame, target};
use glfx_tests::with_gl;

const PRESETS: [(&str, ExposureSettings); 3] =
    [("low", ExposureSettings::LOW), ("medium", ExposureSettings::MEDIUM), ("high", ExposureSettings::HIGH)];

fn input(ctx: &Context, w: u32, h: u32, px: &[f32]) -> Texture2D {
    let tex = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba32f, "exposure-input")).unwrap();
    tex.upload_f32(0, px);
    tex
}

/// A pixel's EV100 as the meter reads it, in f64: NaN as black, Inf as the fp16 maximum, clamped
/// to the metering range.
fn pixel_ev(c: &[f32], s: &ExposureSettings) -> f64 {
    let clean = |v: f32| if v.is_nan() { 0.0 } else { v.clamp(0.0, 65504.0) as f64 };
    let l = 0.2126 * clean(c[0]) + 0.7152 * clean(c[1]) + 0.0722 * clean(c[2]);
    let ev = if l > 0.0 { l.log2() + 3.0 } else { f64::NEG_INFINITY };
    ev.clamp(s.min_ev as f64, s.max_ev as f64)
}

/// The exact meter: the mean EV of every pixel between the two percentiles (each pixel weight 1,
/// the one a percentile falls on split), from the sorted values, with no histogram.
fn exact_ev(px: &[f32], s: &ExposureSettings) -> f64 {
    let mut ev: Vec<f64> = px.chunks(4).map(|c| pixel_ev(c, s)).collect();
    ev.sort_by(f64::total_cmp);
    let n = ev.len() as f64;
    let (lo, hi) = (s.low_percentile as f64 * n, s.high_percentile as f64 * n);
    let (mut sum, mut weight) = (0.0, 0.0);
    for (i, v) in ev.iter().enumerate() {
        let w = ((i as f64 + 1.0).min(hi) - (i as f64).max(lo)).max(0.0);
        sum += w * v;
        weight += w;
    }
    sum / weight
}

/// One metered frame with a fresh meter (which adopts the metered EV), and its histogram.
fn meter_once(ctx: &Context, w: u32, h: u32, px: &[f32], s: &ExposureSettings) -> (ExposureReading, Vec<u32>) {
    let mut ae = AutoExposure::new(ctx, (w, h), s.clone()).unwrap();
    ae.meter(&input(ctx, w, h, px), 1.0 / 60.0).unwrap();
    (ae.reading(), ae.histogram())
}

/// A small random generator (xorshift), for reproducible frames.
fn noise(seed: u32) -> impl FnMut() -> f32 {
    let mut x = seed.max(1);
    move || {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        (x >> 8) as f32 / (1u32 << 24) as f32
    }
}

/// A 128² bright sky over dark ground, with a sun at the fp16 maximum over 7.6% of it when `sun`.
fn sky(sun: bool) -> Vec<f32> {
    (0..128 * 128i32)
        .flat_map(|i| {
            let (x, y) = (i % 128, i / 128);
            let l = if sun && (x - 90).pow(2) + (y - 100).pow(2) < 400 {
                65504.0
            } else if y > 50 {
                800.0 + 4.0 * y as f32
            } else {
                0.02 + 0.001 * x as f32
            };
            [l, l, l, 1.0]
        })
        .collect()
}

/// 128² frames: luminance log-uniform over 14 decades; [`sky`] with its sun (where the
/// percentiles matter); the benchmark scene's lit frame (black where there is no object).
fn frames(ctx: &Context) -> Vec<(&'static str, Vec<f32>)> {
    let mut r = noise(7);
    let log_uniform: Vec<f32> = (0..128 * 128)
        .flat_map(|_| {
            let l = 10f32.powf(14.0 * r() - 7.0);
            [l * (0.5 + r()), l, l * (0.5 + r()), 1.0]
        })
        .collect();
    let scene = glfx_core::viewer::spheres(1.0);
    vec![
        ("log-uniform", log_uniform),
        ("sky over ground", sky(true)),
        ("spheres (lit)", lit_frame(ctx, &scene, 128, false)),
    ]
}

#[test]
fn the_metered_ev_is_the_percentile_mean_of_the_read_back_frame() {
    with_gl(|ctx| {
        let mut worst = [0.0f64; 3];
        for (name, px) in frames(ctx) {
            for (k, (preset, s)) in PRESETS.iter().enumerate() {
                let (reading, bins) = meter_once(ctx, 128, 128, &px, s);
                let truth = exact_ev(&px, s);
                let e = (reading.metered_ev as f64 - truth).abs();
                let half_bin = (s.max_ev - s.min_ev) as f64 / s.bins as f64 / 2.0;
                println!(
                    "{name}, {preset}: metered {:.4} EV, exact {truth:.4} EV, error {e:.4} EV (half a bin {half_bin:.4})",
                    reading.metered_ev
                );
                worst[k] = worst[k].max(e);
                // The shader's arithmetic is metering.rs's, on the same histogram.
                let cpu = histogram_mean(&bins, s).unwrap();
                assert!((reading.metered_ev - cpu).abs() < 1e-3, "{name} {preset}: {} vs {cpu}", reading.metered_ev);
                let sampled = (128u32.div_ceil(s.sample_step)).pow(2);
                assert_eq!(bins.iter().sum::<u32>(), sampled, "{name} {preset}: every sampled pixel counted once");
                // The first frame adopts what it metered; the exposure is its closed form.
                assert_eq!(reading.ev, reading.metered_ev);
                let want = log2_exposure(reading.ev, s).exp2();
                assert!((reading.exposure / want - 1.0).abs() < 1e-5, "{} vs {want}", reading.exposure);
            }
        }
        println!("largest error low/medium/high: {:.4} / {:.4} / {:.4} EV", worst[0], worst[1], worst[2]);
        // Every pixel metered: within half a bin of the exact mean (0.047 EV); sampling one pixel
        // in 4 or 16 adds the sampling error on top.
        assert!(worst[2] < 0.03, "high: {}", worst[2]);
        assert!(worst[1] < 0.2, "medium: {}", worst[1]);
        assert!(worst[0] < 0.4, "low: {}", worst[0]);
    });
}

#[test]
fn percentiles_zero_and_one_meter_the_log_average() {
    with_gl(|ctx| {
        for (name, px) in frames(ctx) {
            let s = ExposureSettings { low_percentile: 0.0, high_percentile: 1.0, ..ExposureSettings::HIGH };
            let log_average = px.chunks(4).map(|c| pixel_ev(c, &s)).sum::<f64>() / (px.len() / 4) as f64;
            let (reading, _) = meter_once(ctx, 128, 128, &px, &s);
            let e = (reading.metered_ev as f64 - log_average).abs();
            println!("{name}: log-average {log_average:.4} EV, metered {:.4} EV, error {e:.4}", reading.metered_ev);
            assert!(e < 0.02, "{name}: {e}");
            // The default percentiles leave the sun (7.6% of the frame) out: it moves the
            // log-average and not the meter.
            if name == "sky over ground" {
                let ev = |px: &[f32], s: &ExposureSettings| meter_once(ctx, 128, 128, px, s).0.metered_ev;
                let h = ExposureSettings::HIGH;
                let (average_shift, metered_shift) =
                    (ev(&px, &s) - ev(&sky(false), &s), ev(&px, &h) - ev(&sky(false), &h));
                println!(
                    "the sun moves the log-average by {average_shift:.3} EV and the meter by {metered_shift:.3} EV"
                );
                assert!(average_shift > 0.15 && metered_shift.abs() < 0.03, "{average_shift} {metered_shift}");
            }
        }
    });
}

/// A uniform 32² frame of luminance `l`.
fn flat(l: f32) -> Vec<f32> {
    (0..32 * 32).flat_map(|_| [l, l, l, 1.0]).collect()
}

/// Meters `from` once, then `to` for `frames` frames of 1/60 s; each frame's adapted EV against
/// `adapt_ev`'s. Returns the frames until the EV is within 0.05 of the metered target, and the
/// frames `adapt_ev`'s closed form predicts for the metered step: linear for all but
/// `transition_ev` of it, then `transition_ev · e^(-speed t / transition_ev)` down to 0.05.
fn step(ctx: &Context, from: f32, to: f32, frames: usize) -> (usize, usize) {
    let s = ExposureSettings::HIGH;
    let mut ae = AutoExposure::new(ctx, (32, 32), s.clone()).unwrap();
    ae.meter(&input(ctx, 32, 32, &flat(from)), 1.0 / 60.0).unwrap();
    let start = ae.reading().ev;
    let b = input(ctx, 32, 32, &flat(to));
    let (mut cpu, mut converged, mut target, mut worst) = (start, None, start, 0.0f32);
    for f in 1..=frames {
        ae.meter(&b, 1.0 / 60.0).unwrap();
        let r = ae.reading();
        target = r.metered_ev;
        cpu = adapt_ev(cpu, target, 1.0 / 60.0, &s);
        assert!((r.ev - cpu).abs() < 5e-5, "frame {f}: {} vs {cpu}", r.ev);
        worst = worst.max((r.ev - cpu).abs());
        if converged.is_none() && (r.ev - target).abs() < 0.05 {
            converged = Some(f);
        }
    }
    println!("{from} -> {to}: adapted EV against adapt_ev's, largest difference {worst:.2e} EV over {frames} frames");
    let speed = if target > start { s.speed_brighten } else { s.speed_darken };
    let t = s.transition_ev;
    let seconds = ((target - start).abs() - t) / speed + (t / speed) * (t / 0.05).ln();
    (converged.unwrap_or(frames + 1), (seconds * 60.0).ceil() as usize)
}

#[test]
fn adaptation_follows_adapt_ev_and_converges_in_the_predicted_frames() {
    with_gl(|ctx| {
        // 6 EV each way: from L = 0.05 to 3.2 and back; at 3 EV/s about 1.5 s + 1.7 s, at
        // 1 EV/s about 4.5 s + 5.1 s.
        let (brighten, want_b) = step(ctx, 0.05, 3.2, 250);
        let (darken, want_d) = step(ctx, 3.2, 0.05, 700);
        println!("6 EV step, frames to within 0.05 EV: brighten {brighten} (predicted {want_b}), darken {darken} (predicted {want_d})");
        assert!(brighten.abs_diff(want_b) <= 1 && (185..200).contains(&brighten), "{brighten}");
        assert!(darken.abs_diff(want_d) <= 1 && (560..600).contains(&darken), "{darken}");
    });
}

#[test]
fn a_still_camera_rendered_with_taa_jitter_barely_flickers() {
    with_gl(|ctx| {
        let mut scene = glfx_core::viewer::spheres(1.0);
        let camera = scene.camera;
        let s = ExposureSettings::HIGH;
        let mut ae = AutoExposure::new(ctx, (128, 128), s).unwrap();
        let mut ev = Vec::new();
        for k in 0..32u32 {
            let j = Vec2::new(glfx_effects::taa::halton(k + 1, 2) - 0.5, glfx_effects::taa::halton(k + 1, 3) - 0.5);
            scene.camera = camera.jittered(j, (128, 128));
            ae.meter(&input(ctx, 128, 128, &lit_frame(ctx, &scene, 128, false)), 1.0 / 60.0).unwrap();
            ev.push(ae.reading());
        }
        let metered = ev.iter().map(|r| r.metered_ev).fold((f32::MAX, f32::MIN), |(a, b), v| (a.min(v), b.max(v)));
        let step = ev.windows(2).map(|w| (w[1].exposure / w[0].exposure - 1.0).abs()).fold(0.0f32, f32::max);
        println!(
            "32 jittered frames of a still camera: metered EV {:.4}..{:.4} (spread {:.4} EV), largest frame-to-frame exposure change {:.3}%",
            metered.0,
            metered.1,
            metered.1 - metered.0,
            step * 100.0
        );
        // Sub-pixel jitter moves edge pixels between the black background (min_ev) and the
        // objects, which moves the raw meter; adaptation smooths what the exposure sees of it.
        assert!(metered.1 - metered.0 < 0.15, "{metered:?}");
        assert!(step < 0.0015, "{step}");
    });
}

/// A chain with `features` tone-mapping `px` (32², exposure 1) into RGBA8.
fn chain_frame(ctx: &Context, px: &[f32], features: PostFeatures, exposure: f32) -> Vec<u8> {
    let tonemap = TonemapSettings { exposure, ..TonemapSettings::FILMIC };
    let mut chain =
        PostChain::new(ctx, (32, 32), PostSettings { features, tonemap, ..PostSettings::default() }).unwrap();
    let out = target(ctx, 32, 32, TextureFormat::Rgba8);
    let color = input(ctx, 32, 32, px);
    chain.apply(&PostInput::new(&color, glam::Mat4::IDENTITY, Vec3::ZERO), &out).unwrap();
    out.read_rgba8(0)
}

#[test]
fn the_chain_tone_maps_with_the_metered_exposure_in_place_of_the_fixed_one() {
    with_gl(|ctx| {
        // A bright frame (EV 7 to 8): the metered exposure is about 0.01, far from the fixed 1.
        let mut r = noise(3);
        let px: Vec<f32> = (0..32 * 32)
            .flat_map(|_| {
                let l = 16.0 + 16.0 * r();
                [l, 0.8 * l, 0.6 * l, 1.0]
            })
            .collect();
        let (reading, _) = meter_once(ctx, 32, 32, &px, &ExposureSettings::HIGH);
        let metered = chain_frame(ctx, &px, PostFeatures::NONE.with::<AutoExposure>(), 1.0);
        let fixed = chain_frame(ctx, &px, PostFeatures::NONE, reading.exposure);
        let unexposed = chain_frame(ctx, &px, PostFeatures::NONE, 1.0);
        let differ = |a: &[u8], b: &[u8]| a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
        println!(
            "exposure {:.5}: the chain against a fixed exposure of it, largest difference {} codes",
            reading.exposure,
            differ(&metered, &fixed)
        );
        assert!(reading.exposure < 0.05, "{reading:?}");
        assert!(differ(&metered, &fixed) <= 1);
        assert!(differ(&metered, &unexposed) > 50, "the metered exposure is applied");
    });
}

#[test]
fn black_fp16_max_non_finite_and_one_pixel_frames_keep_a_finite_exposure_in_range() {
    with_gl(|ctx| {
        let s = ExposureSettings::HIGH;
        let (lowest, highest) = (log2_exposure(s.max_ev, &s).exp2(), log2_exposure(s.min_ev, &s).exp2());
        let mut r = noise(11);
        let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 65504.0, -1.0, 0.0];
        let cases: Vec<(&str, u32, Vec<f32>)> = vec![
            ("black", 32, flat(0.0)),
            ("fp16 maximum", 32, flat(65504.0)),
            ("sky (1e4)", 32, flat(1e4)),
            (
                "NaN/Inf",
                32,
                (0..32 * 32 * 4).map(|i| if i % 4 == 3 { 1.0 } else { bad[(r() * 6.0) as usize % 6] }).collect(),
            ),
            ("1x1", 1, vec![0.5, 0.5, 0.5, 1.0]),
            ("1x1 NaN", 1, vec![f32::NAN, f32::NAN, f32::NAN, 1.0]),
        ];
        for (name, n, px) in cases {
            for (preset, s) in PRESETS.iter() {
                let mut ae = AutoExposure::new(ctx, (n, n), s.clone()).unwrap();
                let out = target(ctx, n, n, TextureFormat::Rgba32f);
                let tex = input(ctx, n, n, &px);
                for _ in 0..3 {
                    ae.apply(&tex, &out).unwrap();
                }
                let reading = ae.reading();
                let exposed = out.read_rgba_f32(0);
                println!("{name}, {preset}: {reading:?}");
                assert!(
                    reading.exposure.is_finite()
                        && reading.exposure >= lowest * 0.999
                        && reading.exposure <= highest * 1.001,
                    "{name} {preset}: {reading:?}"
                );
                assert!((s.min_ev..=s.max_ev).contains(&reading.ev), "{name} {preset}: {reading:?}");
                assert!(exposed.iter().all(|v| v.is_finite() && *v >= 0.0), "{name} {preset}: non-finite output");
                // NaN meters as black and Inf as the fp16 maximum, as the exact meter reads them.
                if *preset == "high" {
                    let e = (reading.metered_ev as f64 - exact_ev(&px, s)).abs();
                    assert!(e < 0.05, "{name}: {e}");
                }
            }
        }
        // A black frame reads the lowest bin (the highest exposure); the fp16 maximum, about
        // 19 EV, beyond max_ev, the highest bin (the lowest exposure).
        let half_bin = (s.max_ev - s.min_ev) / s.bins as f32 / 2.0;
        assert!((meter_once(ctx, 32, 32, &flat(0.0), &s).0.ev - (s.min_ev + half_bin)).abs() < 1e-4);
        assert!((meter_once(ctx, 32, 32, &flat(65504.0), &s).0.ev - (s.max_ev - half_bin)).abs() < 1e-4);
    });
}
