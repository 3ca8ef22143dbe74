//! Auto exposure's arithmetic as plain functions, the same as its shaders compute: a pixel's
//! EV100 and histogram bin, the percentile mean of a histogram, the adaptation step and the
//! exposure of a metered EV.

use super::ExposureSettings;

/// EV100 of a luminance: `log2(L · 100 / 12.5)`. Non-finite or non-positive luminance reads as
/// `f32::NEG_INFINITY` (black); a caller clamps to the metering range.
pub fn ev100(luminance: f32) -> f32 {
    if luminance.is_nan() || luminance <= 0.0 {
        return f32::NEG_INFINITY;
    }
    luminance.min(65504.0).log2() + 3.0
}

/// The histogram bin of an EV, as `histogram.glsl` bins it: `[min_ev, max_ev]` in `bins` equal
/// bins, values outside it in the end bins.
pub fn bin_of(ev: f32, s: &ExposureSettings) -> usize {
    let t = (ev - s.min_ev) / (s.max_ev - s.min_ev) * s.bins as f32;
    (t.floor().max(0.0) as usize).min(s.bins as usize - 1)
}

/// The centre of bin `i`, in EV.
pub fn bin_centre(i: usize, s: &ExposureSettings) -> f32 {
    s.min_ev + (i as f32 + 0.5) * (s.max_ev - s.min_ev) / s.bins as f32
}

/// The mean EV of the values between the `low_percentile` and `high_percentile` of `bins` (a
/// bin's count split where a percentile falls inside it), each at its bin's centre; `None` for
/// an empty histogram. `meter.glsl` computes the same.
pub fn histogram_mean(bins: &[u32], s: &ExposureSettings) -> Option<f32> {
    let total: f64 = bins.iter().map(|&n| n as f64).sum();
    if total < 0.5 {
        return None;
    }
    let (lo, hi) = (s.low_percentile as f64 * total, s.high_percentile as f64 * total);
    let (mut below, mut sum, mut weight) = (0.0f64, 0.0f64, 0.0f64);
    for (i, &n) in bins.iter().enumerate() {
        let overlap = ((below + n as f64).min(hi) - below.max(lo)).max(0.0);
        sum += overlap * bin_centre(i, s) as f64;
        weight += overlap;
        below += n as f64;
    }
    Some((sum / weight.max(1e-30)) as f32)
}

/// The exposure, as log2 of the factor the HDR colour is multiplied by, that maps a metered
/// `ev` (clamped to the metering range) to the key, with the compensation:
/// `log2(key) - (ev - 3) + ev_compensation`.
pub fn log2_exposure(ev: f32, s: &ExposureSettings) -> f32 {
    let ev = if ev.is_nan() { s.min_ev } else { ev.clamp(s.min_ev, s.max_ev) };
    s.key.log2() - (ev - 3.0) + s.ev_compensation
}

/// One frame of adaptation from `previous` towards `target` EV over `dt` seconds: at
/// `speed_brighten` (target above) or `speed_darken` EV/s while farther than `transition_ev`,
/// then exponentially with the rate that continues that speed (`speed / transition_ev`). The
/// motion is integrated exactly over `dt`, so the path does not depend on the frame rate.
pub fn adapt_ev(previous: f32, target: f32, dt: f32, s: &ExposureSettings) -> f32 {
    let d = target - previous;
    let speed = if d > 0.0 { s.speed_brighten } else { s.speed_darken };
    let (a, t, dt) = (d.abs(), s.transition_ev, dt.max(0.0));
    let linear_time = (a - t).max(0.0) / speed;
    if dt <= linear_time {
        return previous + d.signum() * speed * dt;
    }
    let left = a.min(t) * (-(speed / t) * (dt - linear_time)).exp();
    target - d.signum() * left
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: ExposureSettings = ExposureSettings::HIGH;

    #[test]
    fn adaptation_is_linear_far_off_exponential_near_and_frame_rate_independent() {
        // A 6 EV brightening: 4.5 EV at 3 EV/s (1.5 s), then exponential with rate 2/s.
        let run = |frames: u32, dt: f32| (0..frames).fold(0.0f32, |e, _| adapt_ev(e, 6.0, dt, &S));
        assert!((run(60, 1.0 / 60.0) - 3.0).abs() < 1e-4, "{}", run(60, 1.0 / 60.0));
        let at_2s = 6.0 - 1.5 * (-2.0f32 * 0.5).exp();
        assert!((run(120, 1.0 / 60.0) - at_2s).abs() < 1e-4);
        assert!((run(60, 1.0 / 30.0) - at_2s).abs() < 1e-4);
        assert!((run(1, 2.0) - at_2s).abs() < 1e-5);
        // Darkening is slower (1 EV/s), and never overshoots.
        assert!((adapt_ev(6.0, 0.0, 1.0, &S) - 5.0).abs() < 1e-6);
        let mut e = 6.0;
        for _ in 0..2000 {
            e = adapt_ev(e, 0.0, 1.0 / 60.0, &S);
            assert!(e >= 0.0);
        }
        assert!(e < 1e-6);
        assert_eq!(adapt_ev(2.0, 2.0, 1.0, &S), 2.0);
        assert_eq!(adapt_ev(2.0, 5.0, 0.0, &S), 2.0);
    }

    #[test]
    fn the_histogram_mean_splits_the_bins_at_the_percentiles() {
        let s = ExposureSettings { bins: 16, min_ev: 0.0, max_ev: 16.0, low_percentile: 0.25, high_percentile: 0.75, ..S };
        // 100 pixels: 50 at bin 2 (2.5 EV), 50 at bin 10 (10.5 EV): the middle half is 25 of each.
        let mut bins = vec![0u32; 16];
        bins[2] = 50;
        bins[10] = 50;
        assert!((histogram_mean(&bins, &s).unwrap() - 6.5).abs() < 1e-5);
        // Percentiles 0..1 are the plain mean; 0.5..0.6 lies in the upper bin alone.
        let all = ExposureSettings { low_percentile: 0.0, high_percentile: 1.0, ..s.clone() };
        assert!((histogram_mean(&bins, &all).unwrap() - 6.5).abs() < 1e-5);
        let upper = ExposureSettings { low_percentile: 0.5, high_percentile: 0.6, ..s.clone() };
        assert!((histogram_mean(&bins, &upper).unwrap() - 10.5).abs() < 1e-5);
        assert_eq!(histogram_mean(&[0; 16], &s), None);
    }

    #[test]
    fn pixels_bin_into_the_metering_range_and_the_exposure_stays_bounded() {
        assert_eq!(ev100(1.0), 3.0);
        assert_eq!(ev100(0.0), f32::NEG_INFINITY);
        assert_eq!(ev100(f32::NAN), f32::NEG_INFINITY);
        assert_eq!(ev100(f32::INFINITY), 65504f32.log2() + 3.0);
        assert_eq!(bin_of(f32::NEG_INFINITY, &S), 0);
        assert_eq!(bin_of(100.0, &S), 255);
        assert_eq!(bin_of(S.min_ev + 1e-3, &S), 0);
        assert!((bin_centre(255, &S) - (S.max_ev - 24.0 / 512.0)).abs() < 1e-5);
        // Middle grey at EV 3 (L = 1) maps to the key; +1 EV of scene halves the exposure.
        assert!((log2_exposure(3.0, &S) - S.key.log2()).abs() < 1e-6);
        assert!((log2_exposure(4.0, &S) - (S.key.log2() - 1.0)).abs() < 1e-6);
        for ev in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30] {
            let l = log2_exposure(ev, &S);
            assert!(l.is_finite() && l <= log2_exposure(S.min_ev, &S) && l >= log2_exposure(S.max_ev, &S));
        }
    }
}
