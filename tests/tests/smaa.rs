//! SMAA 1x against exact coverage: a white polygon on black, rasterized without anti-aliasing
//! (a pixel is white when its centre is inside), filtered by `Smaa`, and compared with the
//! polygon's coverage of each pixel (16×16 samples a pixel, averaged in linear light and
//! sRGB-encoded). Straight axis-aligned edges and flat images must come through unchanged.

use glfx_effects::smaa::{Smaa, SmaaSettings};
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::quad::target;
use glfx_tests::with_gl;

const N: u32 = 128;

/// A triangle with shallow, steep and diagonal-ish edges, none axis-aligned.
fn inside(x: f64, y: f64) -> bool {
    let edges = [(10.0, 20.0, 118.0, 44.0), (118.0, 44.0, 40.0, 115.0), (40.0, 115.0, 10.0, 20.0)];
    edges.iter().all(|&(ax, ay, bx, by)| (bx - ax) * (y - ay) - (by - ay) * (x - ax) >= 0.0)
}

fn srgb_code(linear: f64) -> u8 {
    let c = if linear <= 0.0031308 { 12.92 * linear } else { 1.055 * linear.powf(1.0 / 2.4) - 0.055 };
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// RGBA8 bytes, bottom row first, of `shade(x, y)` per pixel.
fn image(shade: impl Fn(u32, u32) -> u8) -> Vec<u8> {
    (0..N * N)
        .flat_map(|i| {
            let v = shade(i % N, i / N);
            [v, v, v, 255]
        })
        .collect()
}

fn aliased() -> Vec<u8> {
    image(|x, y| if inside(x as f64 + 0.5, y as f64 + 0.5) { 255 } else { 0 })
}

fn coverage() -> Vec<u8> {
    image(|x, y| {
        let k = 16;
        let hits = (0..k * k)
            .filter(|i| {
                inside(
                    x as f64 + (i % k) as f64 / k as f64 + 0.5 / k as f64,
                    y as f64 + (i / k) as f64 / k as f64 + 0.5 / k as f64,
                )
            })
            .count();
        srgb_code(hits as f64 / (k * k) as f64)
    })
}

fn smaa(ctx: &Context, settings: SmaaSettings, input: &[u8]) -> Vec<u8> {
    let desc = TextureDesc::target(N, N, TextureFormat::Rgba8, "smaa-test-input");
    let tex = Texture2D::new(ctx, &desc).unwrap();
    tex.upload_bytes(0, input);
    let out: Framebuffer = target(ctx, N, N, TextureFormat::Rgba8);
    let mut s = Smaa::new(ctx, (N, N), settings).unwrap();
    s.apply(&tex, None, &out).unwrap();
    out.color(0).read_rgba8(0)
}

/// (mean error over all pixels, over the edge pixels: those the aliased image gets more than
/// 8 codes wrong), in codes of the red channel.
fn errors(got: &[u8], truth: &[u8], aliased: &[u8]) -> (f64, f64) {
    let (mut all, mut edge, mut n_edge) = (0.0, 0.0, 0);
    for i in (0..got.len()).step_by(4) {
        let e = (got[i] as f64 - truth[i] as f64).abs();
        all += e;
        if (aliased[i] as f64 - truth[i] as f64).abs() > 8.0 {
            edge += e;
            n_edge += 1;
        }
    }
    assert!(n_edge > 200, "the triangle has edge pixels: {n_edge}");
    (all / (N * N) as f64, edge / n_edge as f64)
}

#[test]
fn smaa_brings_edges_near_their_coverage() {
    with_gl(|ctx| {
        let (input, truth) = (aliased(), coverage());
        let none = errors(&input, &truth, &input);
        for (name, s) in
            [("paper low", SmaaSettings::PAPER_LOW), ("high", SmaaSettings::HIGH), ("ultra", SmaaSettings::ULTRA)]
        {
            let got = smaa(ctx, s, &input);
            let e = errors(&got, &truth, &input);
            println!(
                "smaa {name}: mean {:.3} codes, edges {:.2} codes (no AA: {:.3}, {:.2})",
                e.0, e.1, none.0, none.1
            );
            assert!(e.1 < none.1 * 0.35, "smaa {name}: edge error {:.2} against {:.2} without AA", e.1, none.1);
            assert!(e.0 < none.0 * 0.5, "smaa {name}: mean error {:.3} against {:.3}", e.0, none.0);
        }
    });
}

#[test]
fn flat_images_and_axis_aligned_edges_pass_through() {
    with_gl(|ctx| {
        // A flat grey, and vertical and horizontal steps across the whole image on pixel
        // boundaries: edges with no crossing edge at either end are not a staircase.
        let cases: [(&str, Vec<u8>); 3] = [
            ("flat", image(|_, _| 117)),
            ("vertical step", image(|x, _| if x < 50 { 230 } else { 20 })),
            ("horizontal step", image(|_, y| if y >= 90 { 230 } else { 20 })),
        ];
        for (name, input) in cases {
            let got = smaa(ctx, SmaaSettings::HIGH, &input);
            let changed = got.iter().zip(&input).filter(|(a, b)| a != b).count();
            assert_eq!(changed, 0, "{name}: {changed} values changed");
        }
    });
}

#[test]
fn corner_detection_keeps_a_rectangle_square() {
    with_gl(|ctx| {
        // A rectangle's edges end at real corners (the crossing edge goes on): without corner
        // detection each half-edge is rounded like a staircase's step.
        let input = image(|x, y| if (30..90).contains(&x) && (40..70).contains(&y) { 255 } else { 0 });
        let change = |s: SmaaSettings| -> u64 {
            let got = smaa(ctx, s, &input);
            got.iter().zip(&input).map(|(a, b)| (*a as i64 - *b as i64).unsigned_abs()).sum()
        };
        let (rounded, kept) =
            (change(SmaaSettings { corner_rounding: 1.0, ..SmaaSettings::HIGH }), change(SmaaSettings::HIGH));
        println!("rectangle: {rounded} codes changed without corner detection, {kept} with");
        assert!(rounded > 0, "the rounding is there to remove");
        assert!((kept as f64) < 0.4 * rounded as f64, "corners: {kept} codes changed against {rounded}");
    });
}
