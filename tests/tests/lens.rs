//! The lens's display stages against their closed forms: the vignette against the cosine-power
//! law of the ray angle (from the field of view alone), and the chromatic aberration by where it
//! moves a point of light, against the two magnifications.

use glam::{Vec2, Vec3};
use glfx_effects::chromatic_aberration::{magnification, ChromaticAberration, ChromaticAberrationSettings};
use glfx_effects::tonemap::Encode;
use glfx_effects::vignette::{falloff, Vignette, VignetteSettings};
use glfx_gl::{Context, Texture2D, TextureDesc, TextureFormat, Wrap};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const W: u32 = 96;
const H: u32 = 64;

fn srgb_decode(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn srgb_code(linear: f64) -> u8 {
    let c = if linear <= 0.0031308 { 12.92 * linear } else { 1.055 * linear.powf(1.0 / 2.4) - 0.055 };
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn input(ctx: &Context, bytes: &[u8], wrap: Wrap) -> Texture2D {
    let desc = TextureDesc { wrap, ..TextureDesc::target(W, H, TextureFormat::Rgba8, "lens-test-input") };
    let tex = Texture2D::new(ctx, &desc).unwrap();
    tex.upload_bytes(0, bytes);
    tex
}

/// RGBA8 bytes, bottom row first: channel `i` of pixel (x, y) is `shade(x, y, i)`.
fn image(shade: impl Fn(u32, u32, usize) -> u8) -> Vec<u8> {
    (0..W * H).flat_map(|i| [shade(i % W, i / W, 0), shade(i % W, i / W, 1), shade(i % W, i / W, 2), 255]).collect()
}

/// Every grey level, in a pattern that differs between neighbours.
fn ramp() -> Vec<u8> {
    image(|x, y, i| ((x * 7 + y * 3 + i as u32 * 50) % 256) as u8)
}

fn vignette(ctx: &Context, bytes: &[u8], power: f32, tan_half: Vec2, encode: Encode) -> Vec<u8> {
    let out = target(ctx, W, H, TextureFormat::Rgba8);
    let mut v = Vignette::new(ctx, (W, H), VignetteSettings { power }).unwrap();
    v.set_lens(tan_half, encode);
    v.apply(&input(ctx, bytes, Wrap::Clamp), &out).unwrap();
    out.color(0).read_rgba8(0)
}

/// The largest difference in codes over the RGB channels.
fn max_code_error(got: &[u8], want: &[u8]) -> u8 {
    got.chunks(4).zip(want.chunks(4)).flat_map(|(g, w)| (0..3).map(move |i| g[i].abs_diff(w[i]))).max().unwrap()
}

#[test]
fn the_vignette_is_the_cosine_power_of_each_pixel_s_ray_angle() {
    with_gl(|ctx| {
        let src = ramp();
        let tan_half = Vec2::new(0.9, 0.6);
        for power in [4.0f32, 1.5] {
            let got = vignette(ctx, &src, power, tan_half, Encode::Srgb);
            // The ray through each pixel's centre, on a plane at distance 1: cos θ = z / |ray|.
            let want: Vec<u8> = src
                .chunks(4)
                .enumerate()
                .flat_map(|(i, c)| {
                    let (x, y) = ((i as u32 % W) as f64 + 0.5, (i as u32 / W) as f64 + 0.5);
                    let ndc = (2.0 * x / W as f64 - 1.0, 2.0 * y / H as f64 - 1.0);
                    let ray = Vec3::new((ndc.0 * 0.9) as f32, (ndc.1 * 0.6) as f32, 1.0).as_dvec3();
                    let f = (ray.z / ray.length()).powf(power as f64);
                    let px = |k: usize| srgb_code(srgb_decode(c[k] as f64 / 255.0) * f);
                    [px(0), px(1), px(2), 255]
                })
                .collect();
            let e = max_code_error(&got, &want);
            println!("vignette cos^{power}: largest error {e} code(s) over {} pixels", W * H);
            assert!(e <= 1, "cos^{power}: {e} codes");
            // The corner of this lens is at cos^4 = 0.27: a falloff that is not there fails.
            assert!(falloff(Vec2::ONE, tan_half, power) < 0.75);
        }
    });
}

#[test]
fn the_vignette_with_no_falloff_or_a_broken_lens_leaves_every_code_as_it_was() {
    with_gl(|ctx| {
        let src = ramp();
        for (power, tan_half) in
            [(0.0, Vec2::new(0.9, 0.6)), (4.0, Vec2::ZERO), (4.0, Vec2::splat(f32::NAN)), (8.0, Vec2::splat(-1.0))]
        {
            for encode in [Encode::Srgb, Encode::Gamma(2.2)] {
                let got = vignette(ctx, &src, power, tan_half, encode);
                assert_eq!(max_code_error(&got, &src), 0, "power {power}, tan_half {tan_half}, {encode:?}");
            }
        }
        // A gamma encode is decoded by its own power: the falloff is applied in linear light.
        let grey = image(|_, _, _| 200);
        let got = vignette(ctx, &grey, 4.0, Vec2::new(0.9, 0.6), Encode::Gamma(2.2));
        let i = ((H - 1) * W + (W - 1)) as usize * 4; // the top right pixel
        let ndc = Vec2::new(1.0 - 1.0 / W as f32, 1.0 - 1.0 / H as f32);
        let f = falloff(ndc, Vec2::new(0.9, 0.6), 4.0) as f64;
        let want = ((200.0f64 / 255.0).powf(2.2) * f).powf(1.0 / 2.2) * 255.0;
        assert!((got[i] as f64 - want).abs() <= 1.0, "gamma 2.2 corner: {} against {want:.1}", got[i]);
    });
}

fn aberrate(ctx: &Context, bytes: &[u8], corner_px: f32, wrap: Wrap) -> Vec<u8> {
    let out = target(ctx, W, H, TextureFormat::Rgba8);
    let mut ca = ChromaticAberration::new(ctx, (W, H), ChromaticAberrationSettings { corner_px }).unwrap();
    ca.apply(&input(ctx, bytes, wrap), &out).unwrap();
    out.color(0).read_rgba8(0)
}

/// The centroid, in pixels, of channel `ch`'s linear light within `r` pixels of `around`.
fn centroid(px: &[u8], ch: usize, around: Vec2, r: f32) -> Vec2 {
    let (mut sum, mut mass) = (glam::DVec2::ZERO, 0.0);
    for y in 0..H {
        for x in 0..W {
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            if (p - around).abs().max_element() <= r {
                let v = srgb_decode(px[((y * W + x) * 4) as usize + ch] as f64 / 255.0);
                sum += p.as_dvec2() * v;
                mass += v;
            }
        }
    }
    assert!(mass > 0.5, "light near {around}: {mass}");
    (sum / mass).as_vec2()
}

#[test]
fn chromatic_aberration_moves_red_out_and_blue_in_by_the_two_magnifications() {
    with_gl(|ctx| {
        let dots = [(6u32, 5u32), (88, 57), (20, 50), (48, 32), (70, 12)];
        let src = image(|x, y, _| if dots.contains(&(x, y)) { 255 } else { 0 });
        let corner_px = 4.0;
        let got = aberrate(ctx, &src, corner_px, Wrap::Clamp);
        let k = magnification(corner_px, (W, H));
        let c = Vec2::new(W as f32, H as f32) / 2.0;
        let mut worst = 0.0f32;
        for &(x, y) in &dots {
            let d = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            for (ch, scale) in [(0, 1.0 + k), (1, 1.0), (2, 1.0 - k)] {
                let want = c + (d - c) * scale;
                let e = (centroid(&got, ch, want, 3.0) - want).length();
                worst = worst.max(e);
                assert!(e < 0.1, "channel {ch} of the dot at {d}: {e} px from {want}");
            }
        }
        // At the corner dot (6, 5) red moved by about corner_px times its share of the half
        // diagonal; the check above is only meaningful if that is well over the tolerance.
        let far = (Vec2::new(6.5, 5.5) - c).length() * k;
        println!("chromatic aberration: worst centroid error {worst:.3} px; red moves {far:.2} px at the corner dot");
        assert!(far > 3.0);
    });
}

#[test]
fn chromatic_aberration_of_zero_is_the_identity_and_the_edges_clamp_whatever_the_input_s_wrap() {
    with_gl(|ctx| {
        let src = ramp();
        assert_eq!(max_code_error(&aberrate(ctx, &src, 0.0, Wrap::Clamp), &src), 0);
        // Left half black, right half white: blue at the right edge is read from beyond it,
        // where a repeating input would bring in the black left edge.
        let halves = image(|x, _, _| if x >= W / 2 { 255 } else { 0 });
        let clamped = aberrate(ctx, &halves, 8.0, Wrap::Clamp);
        let repeated = aberrate(ctx, &halves, 8.0, Wrap::Repeat);
        let differ = clamped.iter().zip(&repeated).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "bytes that differ between a clamped and a repeating input");
        let right_edge_blue = clamped[(((H / 2) * W + W - 1) * 4 + 2) as usize];
        assert_eq!(right_edge_blue, 255);
    });
}

#[test]
fn a_one_pixel_target_comes_through_both_stages() {
    glfx_tests::with_gl(|ctx| {
        let desc = TextureDesc::target(1, 1, TextureFormat::Rgba8, "lens-1x1");
        let tex = Texture2D::new(ctx, &desc).unwrap();
        tex.upload_bytes(0, &[120, 60, 30, 255]);
        let out = target(ctx, 1, 1, TextureFormat::Rgba8);
        let mut ca = ChromaticAberration::new(ctx, (1, 1), ChromaticAberrationSettings { corner_px: 32.0 }).unwrap();
        ca.apply(&tex, &out).unwrap();
        assert_eq!(&out.color(0).read_rgba8(0)[..3], &[120, 60, 30]);
        let mut v = Vignette::new(ctx, (1, 1), VignetteSettings { power: 8.0 }).unwrap();
        v.apply(&tex, &out).unwrap();
        // The one pixel's centre is on the axis: no falloff.
        assert_eq!(&out.color(0).read_rgba8(0)[..3], &[120, 60, 30]);
    });
}
