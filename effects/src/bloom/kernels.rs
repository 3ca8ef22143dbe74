//! The pure math of the bloom passes: Gaussian weights and bilinear tap sharing, the soft-knee
//! bright curve, the 13-tap downsample and its Karis average, and the 3×3 tent. The shaders
//! implement the same formulas; these functions are their reference and are unit-tested here.

/// Rec. 709 luminance weights (linear RGB), used for the Karis average.
pub const LUMA_REC709: [f32; 3] = [0.2126, 0.7152, 0.0722];

/// The normalised 1-D Gaussian `w_i ∝ exp(-i² / 2σ²)` for `i = -radius..=radius` (length
/// `2·radius + 1`, centre at index `radius`), summing to 1. Computed in f64. `sigma` is in texels
/// and is clamped to at least 1e-6.
pub fn gaussian_weights(sigma: f32, radius: u32) -> Vec<f32> {
    let s = f64::from(sigma.max(1e-6));
    let r = i64::from(radius);
    let raw: Vec<f64> = (-r..=r).map(|i| (-((i * i) as f64) / (2.0 * s * s)).exp()).collect();
    let sum: f64 = raw.iter().sum();
    raw.iter().map(|w| (w / sum) as f32).collect()
}

/// The kernel radius used for `sigma` (texels): `ceil(3σ)`, at least 1. The truncated tails
/// hold under 0.3% of the weight before normalisation.
pub fn gaussian_radius(sigma: f32) -> u32 {
    (3.0 * sigma).ceil().max(1.0) as u32
}

/// One tap per texel: offsets `-r..=r` and the weights unchanged.
pub fn integer_taps(weights: &[f32]) -> (Vec<f32>, Vec<f32>) {
    let r = (weights.len() / 2) as i32;
    ((-r..=r).map(|i| i as f32).collect(), weights.to_vec())
}

/// Bilinear tap sharing (the "linear sampling" trick): texels `i` and `i + 1` on each side of the
/// centre are read by one bilinear tap at `(i·w_i + (i+1)·w_{i+1}) / (w_i + w_{i+1})` with weight
/// `w_i + w_{i+1}`; the centre keeps its own tap, and an unpaired last texel keeps its own tap.
/// `2r + 1` taps become `1 + 2·ceil(r/2)`. Exact (up to the sampler's weight precision) with
/// clamp-to-edge, since a tap between two clamped texels reads the edge texel twice.
///
/// `weights` must be symmetric with odd length (as from [`gaussian_weights`]); the positive half
/// is used for both sides. Returns `(offsets, weights)` from the most negative offset up.
pub fn linear_taps(weights: &[f32]) -> (Vec<f32>, Vec<f32>) {
    if weights.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let r = weights.len() / 2;
    let w = |i: usize| weights[r + i];
    let (mut off, mut wt) = (Vec::new(), Vec::new());
    let mut i = 1;
    while i <= r {
        if i < r {
            let (a, b) = (w(i), w(i + 1));
            let s = a + b;
            off.push(if s > 0.0 { (i as f32 * a + (i + 1) as f32 * b) / s } else { i as f32 + 0.5 });
            wt.push(s);
            i += 2;
        } else {
            off.push(i as f32);
            wt.push(w(i));
            i += 1;
        }
    }
    let offsets = off.iter().rev().map(|o| -o).chain([0.0]).chain(off.iter().copied()).collect();
    let weights = wt.iter().rev().copied().chain([w(0)]).chain(wt.iter().copied()).collect();
    (offsets, weights)
}

/// The bright curve's constants, as the shaders take them (Bevy's precomputation):
/// `(t, t - k, 2k, 0.25 / (k + 1e-5))` with knee width `k = t · soft_knee`.
pub fn threshold_params(threshold: f32, soft_knee: f32) -> [f32; 4] {
    let knee = threshold * soft_knee;
    [threshold, threshold - knee, 2.0 * knee, 0.25 / (knee + 1e-5)]
}

/// The quadratic soft knee (Unity's and Bevy's): for brightness `b` (max channel),
/// `soft = clamp(b - t + k, 0, 2k)² / (4k)` and the response is `max(b - t, soft, 0)`. The
/// parabola touches 0 at `b = t - k` and meets the line `b - t` with slope 1 at `b = t + k`,
/// so the curve is continuous and C¹. `p` is from [`threshold_params`].
pub fn knee_response(b: f32, p: [f32; 4]) -> f32 {
    let soft = (b - p[1]).clamp(0.0, p[2]);
    let soft = soft * soft * p[3];
    (b - p[0]).max(soft).max(0.0)
}

/// The bright pass of one colour: `c · knee_response(b) / max(b, 1e-5)` with `b = max(r, g, b)`,
/// which scales the colour without changing its hue.
pub fn soft_threshold(c: [f32; 3], p: [f32; 4]) -> [f32; 3] {
    let b = c[0].max(c[1]).max(c[2]);
    let f = knee_response(b, p) / b.max(1e-5);
    [c[0] * f, c[1] * f, c[2] * f]
}

/// Rec. 709 luminance.
pub fn luminance(c: [f32; 3]) -> f32 {
    c[0] * LUMA_REC709[0] + c[1] * LUMA_REC709[1] + c[2] * LUMA_REC709[2]
}

/// Karis' firefly weight `1 / (1 + luma)` of a box average.
pub fn karis_weight(c: [f32; 3]) -> f32 {
    1.0 / (1.0 + luminance(c))
}

/// The 13 bilinear taps of the Call of Duty downsample, as offsets in source texels from the
/// target pixel's centre (which lies on a source texel corner): `a b c / d e f / g h i` on the
/// ±2 grid, then `j k / l m` on the ±1 grid. Each tap averages a 2×2 block of texels.
pub const DOWNSAMPLE_TAPS: [[i32; 2]; 13] =
    [[-2, 2], [0, 2], [2, 2], [-2, 0], [0, 0], [2, 0], [-2, -2], [0, -2], [2, -2], [-1, 1], [1, 1], [-1, -1], [1, -1]];

/// The five 2×2 boxes of taps (indices into [`DOWNSAMPLE_TAPS`]) and their weights: the centre
/// box `j k l m` weighs 0.5, the four corner boxes 0.125 each.
pub const DOWNSAMPLE_BOXES: [([usize; 4], f32); 5] = [
    ([9, 10, 11, 12], 0.5),
    ([0, 1, 3, 4], 0.125),
    ([1, 2, 4, 5], 0.125),
    ([3, 4, 6, 7], 0.125),
    ([4, 5, 7, 8], 0.125),
];

/// Each tap's total weight without the Karis average: `e` 0.125, `b d f h` 0.0625,
/// `a c g i` 0.03125, `j k l m` 0.125.
pub fn downsample_weights() -> [f32; 13] {
    let mut w = [0.0; 13];
    for (taps, bw) in DOWNSAMPLE_BOXES {
        for t in taps {
            w[t] += bw / 4.0;
        }
    }
    w
}

/// The downsample's effective weight on each of the 6×6 source texels under it (row `j`,
/// column `i` is the texel at offset `(i - 3, j - 3)` from the centre corner).
pub fn downsample_texel_kernel() -> [[f32; 6]; 6] {
    let mut k = [[0.0; 6]; 6];
    for (t, w) in DOWNSAMPLE_TAPS.iter().zip(downsample_weights()) {
        let (i, j) = ((t[0] + 2) as usize, (t[1] + 2) as usize);
        for (dj, di) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            k[j + dj][i + di] += w / 4.0;
        }
    }
    k
}

/// Combines the 13 tap values. Without Karis: the fixed box weights. With Karis (first
/// downsample only): each box's weight is multiplied by [`karis_weight`] of its average and the
/// result is divided by the sum of the weights, so a constant image is unchanged.
pub fn combine_downsample(taps: &[[f32; 3]; 13], karis: bool) -> [f32; 3] {
    let mut sum = [0.0f32; 3];
    let mut wsum = 0.0;
    for (idx, bw) in DOWNSAMPLE_BOXES {
        let mut avg = [0.0f32; 3];
        for t in idx {
            for ch in 0..3 {
                avg[ch] += taps[t][ch] / 4.0;
            }
        }
        let w = if karis { bw * karis_weight(avg) } else { bw };
        for ch in 0..3 {
            sum[ch] += w * avg[ch];
        }
        wsum += w;
    }
    sum.map(|v| v / wsum)
}

/// The 3×3 tent of the upsample, `[1 2 1; 2 4 2; 1 2 1] / 16`, at offsets of ±radius source texels.
pub const TENT: [[f32; 3]; 3] =
    [[1.0 / 16.0, 2.0 / 16.0, 1.0 / 16.0], [2.0 / 16.0, 4.0 / 16.0, 2.0 / 16.0], [1.0 / 16.0, 2.0 / 16.0, 1.0 / 16.0]];

#[cfg(test)]
mod tests {
    use super::*;

    fn conv_clamped(signal: &[f32], offsets: &[f32], weights: &[f32]) -> Vec<f32> {
        // Linear interpolation between clamped texels, as GL_LINEAR + CLAMP_TO_EDGE in 1-D.
        let n = signal.len() as i64;
        let at = |i: i64| signal[i.clamp(0, n - 1) as usize];
        (0..n)
            .map(|x| {
                offsets
                    .iter()
                    .zip(weights)
                    .map(|(&o, &w)| {
                        let p = x as f32 + o;
                        let i0 = p.floor();
                        let f = p - i0;
                        w * ((1.0 - f) * at(i0 as i64) + f * at(i0 as i64 + 1))
                    })
                    .sum()
            })
            .collect()
    }

    #[test]
    fn gaussian_weights_sum_to_one_and_are_symmetric() {
        for (sigma, r) in [(0.5, 2), (1.5, 5), (4.0, 12), (10.0, 30), (32.0, 96)] {
            let w = gaussian_weights(sigma, r);
            assert_eq!(w.len(), 2 * r as usize + 1);
            let sum: f64 = w.iter().map(|&v| f64::from(v)).sum();
            assert!((sum - 1.0).abs() < 1e-6, "σ={sigma}: sum {sum}");
            for i in 0..w.len() {
                assert_eq!(w[i], w[w.len() - 1 - i], "σ={sigma}: not symmetric at {i}");
            }
            assert!(w.windows(2).take(r as usize).all(|p| p[0] < p[1]), "rises to the centre");
            // Ratio of neighbours follows exp(-(2i+1)/2σ²).
            let ratio = w[r as usize + 1] / w[r as usize];
            assert!((ratio - (-1.0 / (2.0 * sigma * sigma)).exp()).abs() < 1e-5);
        }
        assert_eq!(gaussian_radius(4.0), 12);
        assert_eq!(gaussian_radius(0.1), 1);
    }

    #[test]
    fn tap_sharing_halves_the_taps_and_reproduces_the_convolution() {
        let signal: Vec<f32> = (0..97u32).map(|i| ((i * 7919 % 31) as f32 / 7.0).powi(2) + (i % 5) as f32).collect();
        for (sigma, r) in [(1.0, 3), (1.5, 5), (4.0, 12), (8.0, 24)] {
            let w = gaussian_weights(sigma, r);
            let (io, iw) = integer_taps(&w);
            let (lo, lw) = linear_taps(&w);
            assert_eq!(lo.len(), 1 + 2 * (r as usize).div_ceil(2), "σ={sigma}");
            let lsum: f32 = lw.iter().sum();
            assert!((lsum - 1.0).abs() < 1e-5);
            for i in 0..lo.len() {
                assert_eq!(lo[i], -lo[lo.len() - 1 - i]);
                assert_eq!(lw[i], lw[lw.len() - 1 - i]);
            }
            let a = conv_clamped(&signal, &io, &iw);
            let b = conv_clamped(&signal, &lo, &lw);
            let peak = signal.iter().cloned().fold(0.0, f32::max);
            let worst = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max);
            assert!(worst <= 1e-5 * peak, "σ={sigma}: shared taps differ by {worst}");
        }
    }

    #[test]
    fn knee_curve_is_continuous_monotone_and_meets_its_ends() {
        for (t, s) in [(1.0, 0.5), (1.0, 1.0), (2.0, 0.1), (0.5, 0.0), (1.0, 0.0)] {
            let p = threshold_params(t, s);
            let k = t * s;
            assert!(knee_response(t - k - 1e-3, p) == 0.0 || k == 0.0);
            assert!(knee_response(t - k, p).abs() < 1e-6, "zero at the knee's start");
            let at_end = knee_response(t + k, p);
            assert!((at_end - k).abs() < 1e-4, "t={t} s={s}: {at_end} at t+k");
            // Fine sampling: no jump larger than the step (slope ≤ 1), never decreasing.
            let step = 1e-3;
            let mut prev = knee_response(0.0, p);
            for i in 1..4000 {
                let b = i as f32 * step;
                let v = knee_response(b, p);
                assert!(v >= prev - 1e-7, "decreasing at b={b}");
                assert!(v - prev <= step * 1.01 + 1e-6, "jump of {} at b={b}", v - prev);
                prev = v;
            }
            // Above the knee the response is the straight line b - t.
            assert!((knee_response(t + k + 3.0, p) - (k + 3.0)).abs() < 1e-5);
        }
        // Threshold 0 passes everything (above 1e-5) unchanged.
        let p = threshold_params(0.0, 0.5);
        let c = soft_threshold([0.3, 2.0, 0.1], p);
        assert!((c[0] - 0.3).abs() < 1e-6 && (c[1] - 2.0).abs() < 1e-6 && (c[2] - 0.1).abs() < 1e-6);
        // Hue is kept: channels scale together.
        let c = soft_threshold([1.2, 2.4, 0.6], threshold_params(1.0, 0.5));
        assert!((c[1] / c[0] - 2.0).abs() < 1e-5 && (c[0] / c[2] - 2.0).abs() < 1e-5);
    }

    #[test]
    fn downsample_weights_sum_to_one() {
        let w = downsample_weights();
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert_eq!(w[4], 0.125);
        assert_eq!([w[1], w[3], w[5], w[7]], [0.0625; 4]);
        assert_eq!([w[0], w[2], w[6], w[8]], [0.03125; 4]);
        assert_eq!([w[9], w[10], w[11], w[12]], [0.125; 4]);
        let boxes: f32 = DOWNSAMPLE_BOXES.iter().map(|b| b.1).sum();
        assert_eq!(boxes, 1.0);
        let k = downsample_texel_kernel();
        let sum: f32 = k.iter().flatten().sum();
        assert!((sum - 1.0).abs() < 1e-6);
        for j in 0..6 {
            for i in 0..6 {
                assert_eq!(k[j][i], k[5 - j][i]);
                assert_eq!(k[j][i], k[j][5 - i]);
                assert_eq!(k[j][i], k[i][j]);
            }
        }
        // Every stride-2 phase gets a quarter: each source texel's energy is kept.
        for (pj, pi) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            let phase: f32 = (0..36).filter(|n| n / 6 % 2 == pj && n % 6 % 2 == pi).map(|n| k[n / 6][n % 6]).sum();
            assert!((phase - 0.25).abs() < 1e-6, "phase ({pi},{pj}): {phase}");
        }
        let tent: f32 = TENT.iter().flatten().sum();
        assert_eq!(tent, 1.0);
    }

    #[test]
    fn karis_average_keeps_constants_and_damps_fireflies() {
        let c = [0.7, 1.3, 2.0];
        for karis in [false, true] {
            let out = combine_downsample(&[c; 13], karis);
            for ch in 0..3 {
                assert!((out[ch] - c[ch]).abs() < 1e-5, "karis={karis}: {out:?}");
            }
        }
        // One firefly in the centre tap e (in all four corner boxes, not the centre box).
        let mut taps = [[0.1f32; 3]; 13];
        taps[4] = [400.0; 3];
        let plain = combine_downsample(&taps, false)[0];
        let karis = combine_downsample(&taps, true)[0];
        assert!((plain - (0.1 * 0.875 + 400.0 * 0.125)).abs() < 1e-3, "{plain}");
        assert!(karis < plain / 10.0, "Karis {karis} vs plain {plain}");
        assert!((karis_weight([1.0; 3]) - 0.5).abs() < 1e-6);
    }
}
