//! CPU references for the bloom tests: RGB image helpers, bilinear sampling, the first pass's
//! per-texel guard, the expected composites, a direct 2-D Gaussian and an f64 mip chain.

use glfx_effects::bloom::kernels::{soft_threshold, threshold_params};
use glfx_effects::bloom::BloomSettings;

pub(crate) type Rgb = [f64; 3];

pub(crate) fn rgb_at(px: &[f32], w: u32, x: i64, y: i64, h: u32) -> Rgb {
    let (x, y) = (x.clamp(0, w as i64 - 1) as usize, y.clamp(0, h as i64 - 1) as usize);
    let i = (y * w as usize + x) * 4;
    [px[i] as f64, px[i + 1] as f64, px[i + 2] as f64]
}

pub(crate) fn to_rgba(img: &[Rgb]) -> Vec<f32> {
    img.iter().flat_map(|c| [c[0] as f32, c[1] as f32, c[2] as f32, 1.0]).collect()
}

/// Bilinear sample of an RGB image at texel coordinates (texel `i` centred on `i + 0.5`),
/// clamp-to-edge, in f64.
pub(crate) fn bilinear(img: &[Rgb], w: usize, h: usize, u: f64, v: f64) -> Rgb {
    let (x, y) = (u - 0.5, v - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let at = |i: f64, j: f64| {
        img[(j as i64).clamp(0, h as i64 - 1) as usize * w + (i as i64).clamp(0, w as i64 - 1) as usize]
    };
    let (a, b, c, d) = (at(x0, y0), at(x0 + 1.0, y0), at(x0, y0 + 1.0), at(x0 + 1.0, y0 + 1.0));
    std::array::from_fn(|k| (a[k] * (1.0 - fx) + b[k] * fx) * (1.0 - fy) + (c[k] * (1.0 - fx) + d[k] * fx) * fy)
}

pub(crate) fn read_rgb(px: &[f32]) -> Vec<Rgb> {
    px.chunks(4).map(|c| [c[0] as f64, c[1] as f64, c[2] as f64]).collect()
}

/// `op(input, bilinear(bloom))` per channel at every output pixel; alpha from the input.
pub(crate) fn expected_composite(
    input: &[f32],
    (w, h): (u32, u32),
    bloom: &[f32],
    (bw, bh): (u32, u32),
    op: impl Fn(f32, f32) -> f32,
) -> Vec<f32> {
    let b = read_rgb(bloom);
    let (fx, fy) = (w as f64 / bw as f64, h as f64 / bh as f64);
    let mut out = Vec::new();
    for y in 0..h as usize {
        for x in 0..w as usize {
            let bl = bilinear(&b, bw as usize, bh as usize, (x as f64 + 0.5) / fx, (y as f64 + 0.5) / fy);
            let i = (y * w as usize + x) * 4;
            (0..3).for_each(|c| out.push(op(input[i + c], bl[c] as f32)));
            out.push(input[i + 3]);
        }
    }
    out
}

/// The first pass's per-texel guard, plainly: NaN → 0, clamp to [0, hi], then the soft knee.
pub(crate) fn prefilter_texel(c: Rgb, s: &BloomSettings) -> Rgb {
    let c = c.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, s.highlight_clamp as f64) });
    if s.threshold > 0.0 {
        let t = soft_threshold([c[0] as f32, c[1] as f32, c[2] as f32], threshold_params(s.threshold, s.soft_knee));
        t.map(f64::from)
    } else {
        c
    }
}

/// Direct 2-D convolution with the 2-D Gaussian over the (2r+1)² square, clamp-to-edge, f64.
pub(crate) fn direct_gaussian(img: &[Rgb], w: usize, h: usize, sigma: f64, r: i64) -> Vec<Rgb> {
    let mut k = Vec::new();
    for dy in -r..=r {
        for dx in -r..=r {
            k.push((dx, dy, (-((dx * dx + dy * dy) as f64) / (2.0 * sigma * sigma)).exp()));
        }
    }
    let norm: f64 = k.iter().map(|t| t.2).sum();
    let mut out = vec![[0.0; 3]; w * h];
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            let mut s = [0.0; 3];
            for &(dx, dy, kw) in &k {
                let c = img[(y + dy).clamp(0, h as i64 - 1) as usize * w + (x + dx).clamp(0, w as i64 - 1) as usize];
                (0..3).for_each(|i| s[i] += kw / norm * c[i]);
            }
            out[y as usize * w + x as usize] = s;
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Mip chain: an f64 CPU implementation of the same filters.

pub(crate) struct Mip {
    pub(crate) w: usize,
    pub(crate) h: usize,
    pub(crate) px: Vec<Rgb>,
}

const BOXES: [([(i64, i64); 4], f64); 5] = [
    ([(-1, 1), (1, 1), (-1, -1), (1, -1)], 0.5),
    ([(-2, 2), (0, 2), (-2, 0), (0, 0)], 0.125),
    ([(0, 2), (2, 2), (0, 0), (2, 0)], 0.125),
    ([(-2, 0), (0, 0), (-2, -2), (0, -2)], 0.125),
    ([(0, 0), (2, 0), (0, -2), (2, -2)], 0.125),
];

/// 13-tap combine from a tap function (offsets in source texels), with or without Karis.
fn combine(tap: impl Fn(i64, i64) -> Rgb, karis: bool) -> Rgb {
    let (mut sum, mut wsum) = ([0.0; 3], 0.0);
    for (taps, bw) in BOXES {
        let mut avg = [0.0; 3];
        for (ox, oy) in taps {
            let t = tap(ox, oy);
            (0..3).for_each(|k| avg[k] += t[k] / 4.0);
        }
        let luma = 0.2126 * avg[0] + 0.7152 * avg[1] + 0.0722 * avg[2];
        let wgt = if karis { bw / (1.0 + luma) } else { bw };
        (0..3).for_each(|k| sum[k] += wgt * avg[k]);
        wsum += wgt;
    }
    sum.map(|v| v / wsum)
}

/// The first downsample: every input texel prefiltered, then the 13 taps as 2x2 averages,
/// centred on the input corner f·x + f/2 of mip texel x (f = 2, or 4 from quarter resolution).
fn reference_first_mip(input: &[f32], w: u32, h: u32, s: &BloomSettings) -> Mip {
    let texel: Vec<Rgb> =
        (0..(w * h) as i64).map(|i| prefilter_texel(rgb_at(input, w, i % w as i64, i / w as i64, h), s)).collect();
    let at = |x: i64, y: i64| texel[(y.clamp(0, h as i64 - 1) * w as i64 + x.clamp(0, w as i64 - 1)) as usize];
    let f = s.resolution.factor() as i64;
    let (mw, mh) = ((w as i64 / f) as usize, (h as i64 / f) as usize);
    let mut m0 = Mip { w: mw, h: mh, px: Vec::new() };
    for y in 0..mh as i64 {
        for x in 0..mw as i64 {
            // Tap at the corner (cx + ox, cy + oy): texels corner - 1 .. corner.
            let (cx, cy) = (f * x + f / 2, f * y + f / 2);
            let tap = |ox: i64, oy: i64| {
                let (x0, y0) = (cx + ox - 1, cy + oy - 1);
                let (a, b) = (at(x0, y0), at(x0 + 1, y0));
                let (c, d) = (at(x0, y0 + 1), at(x0 + 1, y0 + 1));
                std::array::from_fn(|k| (a[k] + b[k] + c[k] + d[k]) / 4.0)
            };
            m0.px.push(combine(tap, s.karis_average));
        }
    }
    m0
}

/// Texel coordinates in `src` of the centre of texel (x, y) of a `tw` x `th` target.
fn centre_in(src: &Mip, x: usize, y: usize, tw: usize, th: usize) -> (f64, f64) {
    ((x as f64 + 0.5) / tw as f64 * src.w as f64, (y as f64 + 0.5) / th as f64 * src.h as f64)
}

/// A later downsample: 13 bilinear taps, no Karis.
fn reference_downsample(src: &Mip) -> Mip {
    let (tw, th) = ((src.w / 2).max(1), (src.h / 2).max(1));
    let mut px = Vec::new();
    for y in 0..th {
        for x in 0..tw {
            let (u, v) = centre_in(src, x, y, tw, th);
            px.push(combine(|ox, oy| bilinear(&src.px, src.w, src.h, u + ox as f64, v + oy as f64), false));
        }
    }
    Mip { w: tw, h: th, px }
}

/// The 3x3 tent of `src` at the texel centres of a `tw` x `th` target, taps at ±r source texels.
fn reference_upsample(src: &Mip, tw: usize, th: usize, r: f64) -> Vec<Rgb> {
    let mut out = Vec::new();
    for y in 0..th {
        for x in 0..tw {
            let (u, v) = centre_in(src, x, y, tw, th);
            let mut acc = [0.0; 3];
            for (j, wy) in [(-1.0, 1.0), (0.0, 2.0), (1.0, 1.0)] {
                for (i, wx) in [(-1.0, 1.0), (0.0, 2.0), (1.0, 1.0)] {
                    let t = bilinear(&src.px, src.w, src.h, u + i * r, v + j * r);
                    (0..3).for_each(|k| acc[k] += wx * wy / 16.0 * t[k]);
                }
            }
            out.push(acc);
        }
    }
    out
}

/// The whole chain in f64: (downsampled mips, bloom = (mip0 + up(acc1)) / n with
/// acc_k = mip_k + up(acc_{k+1})).
pub(crate) fn reference_chain(input: &[f32], w: u32, h: u32, s: &BloomSettings) -> (Vec<Mip>, Mip) {
    let mut mips = vec![reference_first_mip(input, w, h, s)];
    for _ in 1..s.mip_count {
        mips.push(reference_downsample(mips.last().unwrap()));
    }
    let (n, r) = (mips.len(), s.upsample_radius as f64);
    let add = |a: &[Rgb], b: &[Rgb], scale: f64| -> Vec<Rgb> {
        a.iter().zip(b).map(|(p, q)| std::array::from_fn(|c| (p[c] + q[c]) * scale)).collect()
    };
    let mut acc = Mip { w: mips[n - 1].w, h: mips[n - 1].h, px: mips[n - 1].px.clone() };
    for k in (1..n - 1).rev() {
        let up = reference_upsample(&acc, mips[k].w, mips[k].h, r);
        acc = Mip { w: mips[k].w, h: mips[k].h, px: add(&mips[k].px, &up, 1.0) };
    }
    let up = reference_upsample(&acc, mips[0].w, mips[0].h, r);
    let bloom = Mip { w: mips[0].w, h: mips[0].h, px: add(&mips[0].px, &up, 1.0 / n as f64) };
    (mips, bloom)
}
