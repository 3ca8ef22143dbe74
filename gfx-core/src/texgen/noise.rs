//! Deterministic, tileable noise and small shaping helpers for [`super`].
//!
//! Everything here is integer hashing plus basic `f32` arithmetic and
//! float/integer casts, so the results are bit-identical on every IEEE-754 platform.

/// Chris Wellons' `lowbias32` integer hash: a good avalanche in a few ops.
#[inline]
pub(crate) fn hash32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

/// Hash of a lattice point and a seed.
#[inline]
pub(crate) fn hash3(i: u32, j: u32, seed: u32) -> u32 {
    hash32(i ^ hash32(j ^ hash32(seed.wrapping_add(0x9e37_79b9))))
}

/// Hash of a lattice point and a seed as a float in `[0, 1)` (exact: 24 bits).
#[inline]
pub(crate) fn rand01(i: u32, j: u32, seed: u32) -> f32 {
    (hash3(i, j, seed) >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Cubic fade `3t² - 2t³`.
#[inline]
pub(crate) fn fade(t: f32) -> f32 {
    t * t * (3.0 - 2.0 * t)
}

/// Hermite smoothstep of `x` between `e0` and `e1` (clamped).
#[inline]
pub(crate) fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    if e1 == e0 {
        return if x < e0 { 0.0 } else { 1.0 };
    }
    fade(((x - e0) / (e1 - e0)).clamp(0.0, 1.0))
}

/// Linear interpolation.
#[inline]
pub(crate) fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// `floor(x)` as an integer, without a libm call (`f32::floor` is not
/// inlined on baseline x86-64). Exact for `|x| < 2^63`; NaN gives 0.
#[inline]
pub(crate) fn floor_i(x: f32) -> i64 {
    let i = x as i64; // truncates towards zero, saturating
    i - ((i as f32) > x) as i64
}

/// Fractional part, always in `[0, 1)` (for `|x| < 2^23`, where it is exact).
#[inline]
pub(crate) fn fract(x: f32) -> f32 {
    let f = x - floor_i(x) as f32;
    if f >= 1.0 {
        0.0
    } else {
        f
    }
}

/// Integer cell of `x` wrapped into `0..period` (`period >= 1`).
#[inline]
pub(crate) fn wrap_cell(x: f32, period: u32) -> u32 {
    let i = floor_i(x);
    if period.is_power_of_two() {
        (i as u32) & (period - 1) // two's complement: also right for i < 0
    } else {
        i.rem_euclid(period as i64) as u32
    }
}

/// Value noise in `[0, 1)` on an integer lattice that repeats every
/// `px` cells in x and `py` cells in y (so `x ∈ [0, px)` tiles seamlessly).
/// The lattice value at `(i, j)` is [`rand01`]`(i, j, seed)`.
#[inline]
pub(crate) fn value_noise(x: f32, y: f32, px: u32, py: u32, seed: u32) -> f32 {
    let (px, py) = (px.max(1), py.max(1));
    let (fx, fy) = (fract(x), fract(y));
    let i0 = wrap_cell(x, px);
    let j0 = wrap_cell(y, py);
    let i1 = if i0 + 1 >= px { 0 } else { i0 + 1 };
    let j1 = if j0 + 1 >= py { 0 } else { j0 + 1 };
    // Same as `rand01`, with the seed and row hashes shared.
    let hs = hash32(seed.wrapping_add(0x9e37_79b9));
    let (r0, r1) = (hash32(j0 ^ hs), hash32(j1 ^ hs));
    let f = |i: u32, r: u32| (hash32(i ^ r) >> 8) as f32 * (1.0 / 16_777_216.0);
    let (sx, sy) = (fade(fx), fade(fy));
    let a = lerp(f(i0, r0), f(i1, r0), sx);
    let b = lerp(f(i0, r1), f(i1, r1), sx);
    lerp(a, b, sy)
}

/// Tileable fractal Brownian motion in `[0, 1)` over texture coordinates
/// `u, v ∈ [0, 1)`: `octaves` layers of [`value_noise`], the first with
/// `px × py` lattice cells per tile, each further one with twice the cells
/// and `gain` times the amplitude.
pub(crate) fn fbm(u: f32, v: f32, px: u32, py: u32, octaves: u32, gain: f32, seed: u32) -> f32 {
    let (mut px, mut py) = (px.max(1), py.max(1));
    let mut amp = 1.0;
    let mut sum = 0.0;
    let mut norm = 0.0;
    for o in 0..octaves.max(1) {
        let s = seed.wrapping_add(o.wrapping_mul(0x68e3_1da4));
        sum += amp * value_noise(u * px as f32, v * py as f32, px, py, s);
        norm += amp;
        amp *= gain;
        px = px.saturating_mul(2);
        py = py.saturating_mul(2);
    }
    sum / norm
}

/// A colour as three `f32`s (sRGB-encoded unless stated otherwise).
pub(crate) type Rgb = [f32; 3];

/// Component-wise `a + (b - a) * t`.
#[inline]
pub(crate) fn mix(a: Rgb, b: Rgb, t: f32) -> Rgb {
    [lerp(a[0], b[0], t), lerp(a[1], b[1], t), lerp(a[2], b[2], t)]
}

/// `c * k` per component.
#[inline]
pub(crate) fn scale(c: Rgb, k: f32) -> Rgb {
    [c[0] * k, c[1] * k, c[2] * k]
}

/// A `[0, 1]` float to a byte, rounded to nearest; NaN maps to 0.
#[inline]
pub(crate) fn to_u8(x: f32) -> u8 {
    // `as` saturates and maps NaN to 0, on every platform.
    (x.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}
