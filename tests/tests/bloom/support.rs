//! Shared helpers for the bloom tests: texture upload, the test scene, peak / point-spread /
//! NaN-spread measurements.

use glfx_gl::{Context, Texture2D, TextureDesc, TextureFormat};

pub(crate) fn upload(ctx: &Context, w: u32, h: u32, format: TextureFormat, px: &[f32]) -> Texture2D {
    let t = Texture2D::new(ctx, &TextureDesc::target(w, h, format, "bloom-test-input")).unwrap();
    t.upload_f32(0, px);
    t
}

/// A smooth background (0.05..0.35), three discs (one in the soft knee) and two fireflies.
pub(crate) fn scene(w: u32, h: u32) -> Vec<f32> {
    let discs: [((f32, f32), f32, [f32; 3]); 3] = [
        ((0.3, 0.6), 6.0, [8.0, 6.0, 3.0]),
        ((0.7, 0.3), 3.0, [20.0, 20.0, 20.0]),
        ((0.5, 0.5), 12.0, [1.5, 1.2, 0.9]),
    ];
    let mut px = Vec::with_capacity((w * h * 4) as usize);
    for y in 0..h {
        for x in 0..w {
            let (fx, fy) = (x as f32 / w as f32, y as f32 / h as f32);
            let mut c = [0.05 + 0.3 * fx * fy, 0.1 + 0.2 * fy, 0.15 + 0.1 * fx];
            for ((cx, cy), r, v) in discs {
                let (dx, dy) = (x as f32 + 0.5 - cx * w as f32, y as f32 + 0.5 - cy * h as f32);
                if dx * dx + dy * dy <= r * r {
                    c = v;
                }
            }
            if (x, y) == (w / 6, h * 4 / 5) {
                c = [60.0; 3];
            }
            if (x, y) == (w * 4 / 5, h / 6) {
                c = [30.0, 5.0, 1.0];
            }
            px.extend_from_slice(&[c[0], c[1], c[2], 1.0]);
        }
    }
    px
}

pub(crate) fn peak(px: &[f32]) -> f32 {
    px.chunks(4).flat_map(|c| c[..3].iter().copied()).fold(0.0, f32::max)
}

/// RMS distance per axis (in full-resolution pixels) of a half-resolution bloom around the input
/// pixel `p`: the equivalent Gaussian σ of the chain's point-spread function.
pub(crate) fn psf_sigma(bloom: &[f32], bw: u32, p: (u32, u32)) -> f64 {
    let (mut e, mut m2) = (0.0, 0.0);
    for (i, c) in bloom.chunks(4).enumerate() {
        let (x, y) = ((i as u32 % bw) as f64 * 2.0 + 1.0, (i as u32 / bw) as f64 * 2.0 + 1.0);
        let (dx, dy) = (x - (p.0 as f64 + 0.5), y - (p.1 as f64 + 0.5));
        e += c[0] as f64;
        m2 += c[0] as f64 * (dx * dx + dy * dy);
    }
    (m2 / e / 2.0).sqrt()
}

/// Max RGB difference of two images near the NaN pixel (16 px), within `inf_radius` of the Inf
/// pixel, and elsewhere (the bad pixels themselves skipped), and the farthest distance from the
/// Inf pixel at which the difference exceeds 0.05.
pub(crate) fn spread_stats(
    a: &[f32],
    b: &[f32],
    (w, h): (u32, u32),
    nan_xy: (u32, u32),
    inf_xy: (u32, u32),
    inf_radius: f32,
) -> [f32; 4] {
    let mut st = [0.0f32; 4];
    for y in 0..h {
        for x in 0..w {
            if (x, y) == nan_xy || (x, y) == inf_xy {
                continue;
            }
            let k = ((y * w + x) * 4) as usize;
            let d = (0..3).map(|c| (a[k + c] - b[k + c]).abs()).fold(0.0, f32::max);
            let dist = |p: (u32, u32)| ((x as f32 - p.0 as f32).powi(2) + (y as f32 - p.1 as f32).powi(2)).sqrt();
            if d > 0.05 {
                st[3] = st[3].max(dist(inf_xy));
            }
            let slot = if dist(inf_xy) <= inf_radius {
                1
            } else if dist(nan_xy) <= 16.0 {
                0
            } else {
                2
            };
            st[slot] = st[slot].max(d);
        }
    }
    st
}
