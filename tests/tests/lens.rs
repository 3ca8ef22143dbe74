//! The lens's HDR stages against their closed forms: the vignette against the cosine-power law
//! of the ray angle (from the field of view alone), and the chromatic aberration by where it
//! moves a point of light, against the two magnifications. Both keep NaN and Inf out.

use glam::{Vec2, Vec3};
use glfx_effects::chromatic_aberration::{magnification, ChromaticAberration, ChromaticAberrationSettings};
use glfx_effects::vignette::{falloff, Vignette, VignetteSettings};
use glfx_gl::{Context, Texture2D, TextureDesc, TextureFormat, Wrap};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const W: u32 = 96;
const H: u32 = 64;

fn input(ctx: &Context, px: &[f32], wrap: Wrap) -> Texture2D {
    let desc = TextureDesc { wrap, ..TextureDesc::target(W, H, TextureFormat::Rgba32f, "lens-test-input") };
    let tex = Texture2D::new(ctx, &desc).unwrap();
    tex.upload_f32(0, px);
    tex
}

/// RGBA32F values, bottom row first: channel `i` of pixel (x, y) is `shade(x, y, i)`, alpha 1.
fn image(shade: impl Fn(u32, u32, usize) -> f32) -> Vec<f32> {
    (0..W * H).flat_map(|i| [shade(i % W, i / W, 0), shade(i % W, i / W, 1), shade(i % W, i / W, 2), 1.0]).collect()
}

/// HDR values over eight decades, different between neighbours.
fn ramp() -> Vec<f32> {
    image(|x, y, i| 10f32.powf(((x * 7 + y * 3 + i as u32 * 50) % 97) as f32 / 12.0 - 4.0))
}

fn vignette(ctx: &Context, px: &[f32], power: f32, tan_half: Vec2) -> Vec<f32> {
    let out = target(ctx, W, H, TextureFormat::Rgba32f);
    let mut v = Vignette::new(ctx, (W, H), VignetteSettings { power }).unwrap();
    v.set_lens(tan_half);
    v.apply(&input(ctx, px, Wrap::Clamp), &out).unwrap();
    out.read_rgba_f32(0)
}

/// The largest relative difference over the RGB channels.
fn max_relative_error(got: &[f32], want: &[f32]) -> f32 {
    let rgb = got.chunks(4).zip(want.chunks(4)).flat_map(|(g, w)| (0..3).map(move |i| (g[i], w[i])));
    rgb.map(|(g, w)| (g - w).abs() / w.abs().max(1e-30)).fold(0.0, f32::max)
}

#[test]
fn the_vignette_is_the_cosine_power_of_each_pixel_s_ray_angle() {
    with_gl(|ctx| {
        let src = ramp();
        let tan_half = Vec2::new(0.9, 0.6);
        for power in [4.0f32, 1.5] {
            let got = vignette(ctx, &src, power, tan_half);
            // The ray through each pixel's centre, on a plane at distance 1: cos θ = z / |ray|.
            let want: Vec<f32> = src
                .chunks(4)
                .enumerate()
                .flat_map(|(i, c)| {
                    let (x, y) = ((i as u32 % W) as f64 + 0.5, (i as u32 / W) as f64 + 0.5);
                    let ndc = (2.0 * x / W as f64 - 1.0, 2.0 * y / H as f64 - 1.0);
                    let ray = Vec3::new((ndc.0 * 0.9) as f32, (ndc.1 * 0.6) as f32, 1.0).as_dvec3();
                    let f = (ray.z / ray.length()).powf(power as f64);
                    [(c[0] as f64 * f) as f32, (c[1] as f64 * f) as f32, (c[2] as f64 * f) as f32, 1.0]
                })
                .collect();
            let e = max_relative_error(&got, &want);
            println!("vignette cos^{power}: largest relative error {e:e} over {} pixels", W * H);
            assert!(e < 2e-6, "cos^{power}: {e}");
            // The corner of this lens is at cos^4 = 0.27: a falloff that is not there fails.
            assert!(falloff(Vec2::ONE, tan_half, power) < 0.75);
        }
    });
}

#[test]
fn the_vignette_with_no_falloff_or_a_broken_lens_leaves_the_light_as_it_was() {
    with_gl(|ctx| {
        let src = ramp();
        for (power, tan_half) in
            [(0.0, Vec2::new(0.9, 0.6)), (4.0, Vec2::ZERO), (4.0, Vec2::splat(f32::NAN)), (8.0, Vec2::splat(-1.0))]
        {
            let got = vignette(ctx, &src, power, tan_half);
            assert_eq!(max_relative_error(&got, &src), 0.0, "power {power}, tan_half {tan_half}");
        }
    });
}

fn aberrate(ctx: &Context, px: &[f32], corner_px: f32, wrap: Wrap) -> Vec<f32> {
    let out = target(ctx, W, H, TextureFormat::Rgba32f);
    let mut ca = ChromaticAberration::new(ctx, (W, H), ChromaticAberrationSettings { corner_px }).unwrap();
    ca.apply(&input(ctx, px, wrap), &out).unwrap();
    out.read_rgba_f32(0)
}

/// The centroid, in pixels, of channel `ch` within `r` pixels of `around`.
fn centroid(px: &[f32], ch: usize, around: Vec2, r: f32) -> Vec2 {
    let (mut sum, mut mass) = (glam::DVec2::ZERO, 0.0);
    for y in 0..H {
        for x in 0..W {
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            if (p - around).abs().max_element() <= r {
                let v = px[((y * W + x) * 4) as usize + ch] as f64;
                sum += p.as_dvec2() * v;
                mass += v;
            }
        }
    }
    assert!(mass > 0.5, "light near {around}: {mass}");
    (sum / mass).as_vec2()
}

/// The centroid over pixel centres `0.5..n` of a tent peaking at `peak` with half-width `a`.
fn tent_centroid(peak: f32, a: f32, n: u32) -> f32 {
    let (mut sum, mut mass) = (0.0f64, 0.0f64);
    for i in 0..n {
        let q = i as f64 + 0.5;
        let t = (1.0 - ((q - peak as f64) / a as f64).abs()).max(0.0);
        sum += q * t;
        mass += t;
    }
    (sum / mass) as f32
}

#[test]
fn chromatic_aberration_moves_red_out_and_blue_in_by_the_two_magnifications() {
    with_gl(|ctx| {
        let dots = [(6u32, 5u32), (88, 57), (20, 50), (48, 32), (70, 12)];
        let src = image(|x, y, _| if dots.contains(&(x, y)) { 100.0 } else { 0.0 });
        let corner_px = 4.0;
        let got = aberrate(ctx, &src, corner_px, Wrap::Clamp);
        let k = magnification(corner_px, (W, H));
        let c = Vec2::new(W as f32, H as f32) / 2.0;
        let (mut worst, mut worst_sampled) = (0.0f32, 0.0f32);
        for &(x, y) in &dots {
            let d = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            for (ch, scale) in [(0, 1.0 + k), (1, 1.0), (2, 1.0 - k)] {
                let want = c + (d - c) * scale;
                let got_c = centroid(&got, ch, want, 3.0);
                let e = (got_c - want).length();
                worst = worst.max(e);
                assert!(e < 0.1, "channel {ch} of the dot at {d}: {e} px from {want}");
                // Most of that is the pixel grid: the image of a point through a bilinear
                // resample is a tent (half-width `scale` px) sampled at pixel centres, whose
                // centroid sits off its peak. Against that sampled tent the pass is exact.
                let sampled = Vec2::new(tent_centroid(want.x, scale, W), tent_centroid(want.y, scale, H));
                let s = (got_c - sampled).length();
                worst_sampled = worst_sampled.max(s);
                assert!(s < 2e-3, "channel {ch} of the dot at {d}: {s} px from the sampled tent's {sampled}");
            }
        }
        // At the corner dot (6, 5) red moved by about corner_px times its share of the half
        // diagonal; the check above is only meaningful if that is well over the tolerance.
        let far = (Vec2::new(6.5, 5.5) - c).length() * k;
        println!("chromatic aberration: worst centroid error {worst:.4} px ({worst_sampled:.5} px from the sampled tent); red moves {far:.2} px at the corner dot");
        assert!(far > 3.0);
    });
}

#[test]
fn chromatic_aberration_of_zero_is_the_identity_and_the_edges_clamp_whatever_the_input_s_wrap() {
    with_gl(|ctx| {
        let src = ramp();
        assert_eq!(max_relative_error(&aberrate(ctx, &src, 0.0, Wrap::Clamp), &src), 0.0);
        // Left half dark, right half bright: blue at the right edge is read from beyond it,
        // where a repeating input would bring in the dark left edge.
        let halves = image(|x, _, _| if x >= W / 2 { 50.0 } else { 0.0 });
        let clamped = aberrate(ctx, &halves, 8.0, Wrap::Clamp);
        let repeated = aberrate(ctx, &halves, 8.0, Wrap::Repeat);
        let differ = clamped.iter().zip(&repeated).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "values that differ between a clamped and a repeating input");
        assert_eq!(clamped[(((H / 2) * W + W - 1) * 4 + 2) as usize], 50.0);
    });
}

#[test]
fn nan_and_inf_become_finite_and_do_not_spread() {
    with_gl(|ctx| {
        // A grey field with one NaN, one +Inf and one -Inf pixel near the corner, where the
        // aberration's taps fall between texels.
        let bad = [(10u32, 10u32, f32::NAN), (20, 12, f32::INFINITY), (30, 8, f32::NEG_INFINITY)];
        let src = image(|x, y, _| bad.iter().find(|b| (b.0, b.1) == (x, y)).map_or(0.25, |b| b.2));
        let ca = aberrate(ctx, &src, 6.0, Wrap::Clamp);
        let v = vignette(ctx, &src, 4.0, Vec2::new(0.9, 0.6));
        for (name, out) in [("chromatic aberration", &ca), ("vignette", &v)] {
            assert!(out.iter().all(|x| x.is_finite()), "{name}: a non-finite value");
        }
        // The NaN is 0 in every channel it feeds, so only the pixels that read it dim, and the
        // +Inf clamps to the fp16 maximum rather than poisoning its neighbours.
        let at = |px: &[f32], x: u32, y: u32, ch: usize| px[((y * W + x) * 4) as usize + ch];
        assert_eq!(at(&ca, 10, 10, 1), 0.0);
        assert_eq!(at(&ca, 20, 12, 1), 65504.0);
        assert_eq!(at(&ca, 30, 8, 1), 0.0);
        let dimmed = ca.chunks(4).filter(|c| c[0] < 0.25 || c[2] < 0.25).count();
        assert!(dimmed <= 3 * 2 * 4, "{dimmed} pixels dimmed by three bad texels");
    });
}

#[test]
fn a_one_pixel_target_comes_through_both_stages() {
    with_gl(|ctx| {
        let desc = TextureDesc::target(1, 1, TextureFormat::Rgba32f, "lens-1x1");
        let tex = Texture2D::new(ctx, &desc).unwrap();
        tex.upload_f32(0, &[12.0, 0.5, 3.0, 1.0]);
        let out = target(ctx, 1, 1, TextureFormat::Rgba32f);
        let mut ca = ChromaticAberration::new(ctx, (1, 1), ChromaticAberrationSettings { corner_px: 32.0 }).unwrap();
        ca.apply(&tex, &out).unwrap();
        assert_eq!(&out.read_rgba_f32(0)[..3], &[12.0, 0.5, 3.0]);
        let mut v = Vignette::new(ctx, (1, 1), VignetteSettings { power: 8.0 }).unwrap();
        v.apply(&tex, &out).unwrap();
        // The one pixel's centre is on the axis: no falloff.
        assert_eq!(&out.read_rgba_f32(0)[..3], &[12.0, 0.5, 3.0]);
    });
}
