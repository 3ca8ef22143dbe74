//! Image differences: how far one RGBA8 frame is from a reference, in 8-bit codes, as the
//! benchmark's cost-against-error plot and the level-of-detail golden test report it.

/// Per-pixel difference of two RGBA8 images (RGB channels).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImageError {
    /// Mean absolute difference, in codes.
    pub mean: f64,
    /// Largest difference, in codes.
    pub max: u8,
    /// Fraction of pixels with a channel off by more than 5 codes.
    pub over5: f64,
    /// Peak signal-to-noise ratio in dB (infinite for identical images).
    pub psnr: f64,
}

/// Compares `a` with the reference `b` (same size, RGBA8).
pub fn image_error(a: &[u8], b: &[u8]) -> ImageError {
    let (mut sum, mut sq, mut max, mut over) = (0u64, 0u64, 0u8, 0usize);
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let mut off = false;
        for c in 0..3 {
            let d = pa[c].abs_diff(pb[c]);
            sum += d as u64;
            sq += (d as u64) * (d as u64);
            max = max.max(d);
            off |= d > 5;
        }
        over += usize::from(off);
    }
    let n = (a.len() / 4).max(1) as f64;
    let mse = sq as f64 / (3.0 * n);
    let psnr = if mse > 0.0 { 10.0 * (255.0f64 * 255.0 / mse).log10() } else { f64::INFINITY };
    ImageError { mean: sum as f64 / (3.0 * n), max, over5: over as f64 / n, psnr }
}

#[cfg(test)]
mod tests {
    use super::image_error;

    #[test]
    fn image_error_measures_mean_max_and_psnr() {
        let a = [10u8, 20, 30, 255, 0, 0, 0, 255];
        let same = image_error(&a, &a);
        assert_eq!((same.mean, same.max, same.over5), (0.0, 0, 0.0));
        assert!(same.psnr.is_infinite());
        let b = [10u8, 26, 30, 255, 0, 0, 3, 255];
        let e = image_error(&a, &b);
        assert_eq!(e.max, 6);
        assert!((e.mean - 9.0 / 6.0).abs() < 1e-12);
        assert!((e.over5 - 0.5).abs() < 1e-12, "one of two pixels is off by more than 5");
        let mse: f64 = (36.0 + 9.0) / 6.0;
        assert!((e.psnr - 10.0 * (65025.0 / mse).log10()).abs() < 1e-9);
    }
}
