//! The tone-mapping operators and display encodes as plain Rust functions, the CPU reference of
//! `operators.glsl` and `tonemap.glsl` (same formulas, same order of operations).

use super::settings::{Encode, Operator};

/// Largest finite fp16 value; the exposed colour is clamped to it before the curve.
pub const FP16_MAX: f32 = 65504.0;

/// Debug view colour of a pixel with a NaN channel (magenta).
pub const DEBUG_NAN: [f32; 3] = [1.0, 0.0, 1.0];
/// Debug view colour of a pixel with a ±Inf channel (and no NaN) (cyan).
pub const DEBUG_INF: [f32; 3] = [0.0, 1.0, 1.0];
/// Debug view colour of a finite pixel with a channel above [`FP16_MAX`] (yellow).
pub const DEBUG_OVER_FP16: [f32; 3] = [1.0, 1.0, 0.0];

/// Lower end of AgX's log2 window: log2(0.18) - 10 EV.
pub const AGX_MIN_EV: f32 = -12.47393;
/// Upper end of AgX's log2 window: log2(0.18) + 6.5 EV.
pub const AGX_MAX_EV: f32 = 4.026069;

/// AgX inset matrix (rows: output channel): Sobotka's AgX as given in Wrensch's "Minimal AgX
/// Implementation" (2023), not Blender's AgX, whose matrices differ. The published digits are
/// kept (beyond f32 precision) so they can be checked against the source.
#[allow(clippy::excessive_precision)]
const AGX_INSET: [[f32; 3]; 3] = [
    [0.842479062253094, 0.0784335999999992, 0.0792237451477643],
    [0.0423282422610123, 0.878468636469772, 0.0791661274605434],
    [0.0423756549057051, 0.0784336, 0.879142973793104],
];
/// AgX outset matrix, the inverse of [`AGX_INSET`].
#[allow(clippy::excessive_precision)]
const AGX_OUTSET: [[f32; 3]; 3] = [
    [1.19687900512017, -0.0980208811401368, -0.0990297440797205],
    [-0.0528968517574562, 1.15190312990417, -0.0989611768448433],
    [-0.0529716355144438, -0.0980434501171241, 1.15107367264116],
];

/// NaN becomes 0, everything else is clamped to [0, 1].
pub fn saturate(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, 1.0)
    }
}

/// NaN becomes 0, everything else is clamped to [0, FP16_MAX] (+Inf becomes 65504).
pub fn sanitize(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, FP16_MAX)
    }
}

/// Rec. 709 luminance.
pub fn luminance(rgb: [f32; 3]) -> f32 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// The thesis's exponential curve `1 - exp(-c)`. Below `c = 0.01` it is evaluated as its
/// cubic Taylor polynomial (error < 5e-10), which avoids the cancellation of `1 - exp(-c)`.
pub fn exposure_curve(c: f32) -> f32 {
    if c < 0.01 {
        c * (1.0 - c * (0.5 - c / 6.0))
    } else {
        1.0 - (-c).exp()
    }
}

/// The thesis's Reinhard curve `c / (c + 1)`.
pub fn reinhard(c: f32) -> f32 {
    c / (c + 1.0)
}

/// Narkowicz's ACES fit, clamped to [0, 1].
pub fn aces(c: f32) -> f32 {
    saturate(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14))
}

/// Wrensch's 6th-order polynomial fit of the AgX base contrast curve on [0, 1] (Horner form).
pub fn agx_contrast(x: f32) -> f32 {
    (((((15.5 * x - 40.14) * x + 31.96) * x - 6.868) * x + 0.4298) * x + 0.1191) * x - 0.00232
}

fn mul(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    m.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// AgX: inset, log2 window, contrast polynomial, outset, then `pow(max(x, 0), 2.2)` back to
/// linear (the display encode follows).
pub fn agx(c: [f32; 3]) -> [f32; 3] {
    let inset = mul(&AGX_INSET, c).map(|v| {
        let ev = v.max(1e-10).log2().clamp(AGX_MIN_EV, AGX_MAX_EV);
        agx_contrast((ev - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV))
    });
    mul(&AGX_OUTSET, inset).map(|v| v.max(0.0).powf(2.2))
}

/// Khronos PBR Neutral, as in the specification (KhronosGroup/ToneMapping, PBR_Neutral).
pub fn pbr_neutral(c: [f32; 3]) -> [f32; 3] {
    const START_COMPRESSION: f32 = 0.8 - 0.04;
    const DESATURATION: f32 = 0.15;
    let x = c[0].min(c[1]).min(c[2]);
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let c = c.map(|v| v - offset);
    let peak = c[0].max(c[1]).max(c[2]);
    if peak < START_COMPRESSION {
        return c;
    }
    let d = 1.0 - START_COMPRESSION;
    let new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    c.map(|v| {
        let v = v * (new_peak / peak);
        v + (new_peak - v) * g
    })
}

/// Tone-maps one linear HDR colour: `c = sanitize(exposure * rgb)` (NaN → 0, clamp to
/// [0, 65504]), the operator, then clamp to [0, 1]. Always finite, in [0, 1].
pub fn tonemap_cpu(op: Operator, exposure: f32, rgb: [f32; 3]) -> [f32; 3] {
    let c = rgb.map(|v| sanitize(v * exposure));
    let out = match op {
        Operator::Exposure => c.map(exposure_curve),
        Operator::Reinhard => c.map(reinhard),
        Operator::Aces => c.map(aces),
        Operator::AgX => agx(c),
        Operator::Neutral => pbr_neutral(c),
        Operator::None => c,
    };
    out.map(saturate)
}

/// The exact piecewise sRGB encode of a linear value.
pub fn srgb_encode(v: f32) -> f32 {
    if v <= 0.0031308 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// The exact piecewise sRGB decode of an encoded value, in f64 (`tonemap/srgb8_table.glsl`'s
/// entries are this at k/255, rounded to f32).
pub fn srgb_decode(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Encodes a linear value in [0, 1] for display (the input is saturated first).
pub fn encode_cpu(encode: Encode, v: f32) -> f32 {
    let v = saturate(v);
    match encode {
        Encode::Srgb => srgb_encode(v),
        Encode::Gamma(g) => v.powf(1.0 / g),
    }
}

/// The NaN/Inf debug view of one input pixel (before exposure), encoded.
pub fn nan_inf_view_cpu(op: Operator, exposure: f32, encode: Encode, rgb: [f32; 3]) -> [f32; 3] {
    if rgb.iter().any(|v| v.is_nan()) {
        DEBUG_NAN
    } else if rgb.iter().any(|v| v.is_infinite()) {
        DEBUG_INF
    } else if rgb.iter().any(|&v| v > FP16_MAX) {
        DEBUG_OVER_FP16
    } else {
        let grey = encode_cpu(encode, luminance(tonemap_cpu(op, exposure, rgb)));
        [grey; 3]
    }
}

/// Quantises a [0, 1] value as a UNORM8 target stores it (round to nearest).
pub fn unorm8(v: f32) -> f32 {
    (saturate(v) * 255.0).round() / 255.0
}

/// The largest `|pow(x, 1/gamma) - srgb_encode(x)|` over `samples` points of [0, 1] (dense
/// near 0), and the `x` where it occurs.
pub fn gamma_vs_srgb_max_error(gamma: f32, samples: u32) -> (f32, f32) {
    let mut worst = (0.0f32, 0.0f32);
    for i in 0..=samples {
        // Quadratic spacing puts most samples in the dark end, where the curves differ most.
        let t = i as f64 / samples as f64;
        let x = (t * t) as f32;
        let e = (encode_cpu(Encode::Gamma(gamma), x) - encode_cpu(Encode::Srgb, x)).abs();
        if e > worst.0 {
            worst = (e, x);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_srgb8_table_is_the_exact_curve_rounded_to_f32() {
        let src = include_str!("srgb8_table.glsl");
        let start = src.find("float[256](").expect("the table") + "float[256](".len();
        let end = start + src[start..].find(");").expect("the table's end");
        let entries: Vec<f32> =
            src[start..end].split(',').map(|v| v.trim().parse().expect("an f32 literal")).collect();
        assert_eq!(entries.len(), 256);
        for (k, &v) in entries.iter().enumerate() {
            let exact = srgb_decode(k as f64 / 255.0) as f32;
            assert_eq!(v, exact, "entry {k}: {v} against the exact {exact}");
        }
    }

    fn ramp() -> Vec<f32> {
        let mut v = vec![0.0];
        v.extend((0..=400).map(|i| 10f32.powf(-6.0 + 12.0 * i as f32 / 400.0)));
        v
    }

    #[test]
    fn every_operator_is_monotonic_zero_at_zero_and_at_most_one() {
        let tints: [[f32; 3]; 3] = [[1.0, 1.0, 1.0], [1.0, 0.5, 0.25], [0.1, 1.0, 0.4]];
        for op in Operator::ALL {
            let mut worst_dip = 0.0f32;
            assert_eq!(tonemap_cpu(op, 1.0, [0.0; 3]), [0.0; 3], "{op:?}(0)");
            for tint in tints {
                let (mut prev, mut peak_lum) = ([0.0f32; 3], 0.0f32);
                for x in ramp() {
                    let out = tonemap_cpu(op, 1.0, tint.map(|t| t * x));
                    assert!(out.iter().all(|v| (0.0..=1.0).contains(v)), "{op:?}({x}) = {out:?}");
                    // Every channel rises along grey. With a tint, AgX's outset matrix lets
                    // clipped channels dip as the last one still rises (luminance by 2.8e-4 at most),
                    // so tinted ramps are checked on luminance with that allowance.
                    if tint == [1.0; 3] {
                        for c in 0..3 {
                            assert!(out[c] >= prev[c], "{op:?} not monotonic at {x}: {out:?} < {prev:?}");
                        }
                    }
                    let lum = luminance(out);
                    let allowed = if op == Operator::AgX { 1e-3 } else { 1e-6 };
                    worst_dip = worst_dip.max(peak_lum - lum);
                    assert!(
                        lum >= peak_lum - allowed,
                        "{op:?} luminance falls at {x} tint {tint:?}: {lum} < {peak_lum}"
                    );
                    (prev, peak_lum) = (out, lum.max(peak_lum));
                }
            }
            println!("{op:?}: largest luminance dip on tinted ramps {worst_dip}");
            let top = tonemap_cpu(op, 1.0, [1e4; 3]);
            assert!(top.iter().all(|&v| v > 0.99 && v <= 1.0), "{op:?}(1e4) = {top:?}");
        }
    }

    #[test]
    fn non_finite_and_huge_inputs_give_finite_output_in_unit_range() {
        let specials = [1e30, f32::MAX, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, -1.0, -1e30, 65504.0, 1e5];
        for op in Operator::ALL {
            for &e in &[MIN_E, 1.0, MAX_E] {
                for &a in &specials {
                    for rgb in [[a; 3], [a, 1.0, 0.0], [0.5, a, f32::NAN]] {
                        let out = tonemap_cpu(op, e, rgb);
                        assert!(
                            out.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)),
                            "{op:?} {e} {rgb:?} -> {out:?}"
                        );
                        for enc in [Encode::Srgb, Encode::Gamma(2.2)] {
                            let d = nan_inf_view_cpu(op, e, enc, rgb);
                            assert!(d.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
                        }
                    }
                }
            }
        }
        assert_eq!(tonemap_cpu(Operator::Reinhard, 1.0, [f32::NAN; 3]), [0.0; 3]);
        assert_eq!(tonemap_cpu(Operator::None, 1.0, [f32::INFINITY; 3]), [1.0; 3]);
    }

    const MIN_E: f32 = super::super::settings::MIN_EXPOSURE;
    const MAX_E: f32 = super::super::settings::MAX_EXPOSURE;

    #[test]
    fn operators_match_their_formulas_at_known_points() {
        assert!((exposure_curve(1.0) - (1.0 - (-1.0f32).exp())).abs() < 1e-7);
        assert_eq!(reinhard(1.0), 0.5);
        // ACES at 1: 2.54 / 3.16.
        assert!((aces(1.0) - 2.54 / 3.16).abs() < 1e-6);
        // Neutral leaves values below the compression start untouched apart from the toe offset.
        let n = pbr_neutral([0.5, 0.3, 0.2]);
        assert!((n[0] - 0.46).abs() < 1e-6 && (n[2] - 0.16).abs() < 1e-6, "{n:?}");
        // AgX maps middle grey 0.18 to 0.2145 linear (0.500 after the sRGB encode).
        let g = agx([0.18; 3]);
        assert!(g[0] > 0.15 && g[0] < 0.25 && (g[0] - g[1]).abs() < 1e-4, "{g:?}");
        // The polynomial ends near 0 and 1.
        assert!(agx_contrast(0.0).abs() < 0.01 && (agx_contrast(1.0) - 1.0).abs() < 0.01);
    }

    #[test]
    fn encodes_are_monotonic_and_map_0_and_1_to_themselves() {
        for enc in [Encode::Srgb, Encode::Gamma(1.0), Encode::Gamma(2.2), Encode::Gamma(3.0)] {
            assert_eq!(encode_cpu(enc, 0.0), 0.0);
            assert!((encode_cpu(enc, 1.0) - 1.0).abs() < 1e-6);
            let mut prev = 0.0;
            for i in 0..=1000 {
                let v = encode_cpu(enc, i as f32 / 1000.0);
                assert!(v >= prev);
                prev = v;
            }
            assert!(encode_cpu(enc, f32::NAN) == 0.0 && (encode_cpu(enc, 5.0) - 1.0).abs() < 1e-6);
        }
        // The sRGB curve is continuous at its knee.
        assert!((0.0031308f32 * 12.92 - (1.055 * 0.0031308f32.powf(1.0 / 2.4) - 0.055)).abs() < 1e-5);
    }

    #[test]
    fn pow_2_2_differs_from_exact_srgb_by_about_0_034() {
        let (err, at) = gamma_vs_srgb_max_error(2.2, 1_000_000);
        // Measured: 0.03352 (8.55/255) at x = 0.00216 (f64 sweep: the same).
        println!("pow(x, 1/2.2) vs exact sRGB: max error {err} ({} /255) at x = {at}", err * 255.0);
        assert!((0.033..0.035).contains(&err), "max error {err} at {at}");
        assert!((0.001..0.004).contains(&at), "at {at}");
    }
}
