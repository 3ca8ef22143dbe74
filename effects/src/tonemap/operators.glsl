// Tone-mapping operators. Mirrors glfx_effects::tonemap::curves (same formulas, same order).
// Exactly one OP_* define selects the operator used by tonemap().
#pragma once
#include "../common/color.glsl"

// Thesis eq. 1; below 0.01 as its cubic Taylor polynomial (no cancellation in 1 - exp(-c)).
vec3 op_exposure(vec3 c) {
    return mix(1.0 - exp(-c), c * (1.0 - c * (0.5 - c / 6.0)), lessThan(c, vec3(0.01)));
}
vec3 op_reinhard(vec3 c) { return c / (c + 1.0); } // thesis eq. 2

// Narkowicz 2015, "ACES Filmic Tone Mapping Curve".
vec3 op_aces(vec3 c) {
    return clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}

// AgX (Sobotka) with Wrensch's 6th-order fit of the base contrast curve (Horner form).
const float AGX_MIN_EV = -12.47393; // log2(0.18) - 10
const float AGX_MAX_EV = 4.026069;  // log2(0.18) + 6.5
vec3 agx_contrast(vec3 x) {
    return (((((15.5 * x - 40.14) * x + 31.96) * x - 6.868) * x + 0.4298) * x + 0.1191) * x - 0.00232;
}
vec3 op_agx(vec3 c) {
    // Column-major: column i is what input channel i contributes.
    const mat3 inset = mat3(0.842479062253094, 0.0423282422610123, 0.0423756549057051,
                            0.0784335999999992, 0.878468636469772, 0.0784336,
                            0.0792237451477643, 0.0791661274605434, 0.879142973793104);
    const mat3 outset = mat3(1.19687900512017, -0.0528968517574562, -0.0529716355144438,
                             -0.0980208811401368, 1.15190312990417, -0.0980434501171241,
                             -0.0990297440797205, -0.0989611768448433, 1.15107367264116);
    vec3 ev = clamp(log2(max(inset * c, vec3(1e-10))), AGX_MIN_EV, AGX_MAX_EV);
    vec3 v = agx_contrast((ev - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV));
    return pow(max(outset * v, vec3(0.0)), vec3(2.2));
}

// Khronos PBR Neutral (KhronosGroup/ToneMapping, PBR_Neutral specification).
vec3 op_neutral(vec3 c) {
    const float start_compression = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < start_compression) {
        return c;
    }
    const float d = 1.0 - start_compression;
    float new_peak = 1.0 - d * d / (peak + d - start_compression);
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    c *= new_peak / peak;
    return c + (vec3(new_peak) - c) * g;
}

// c = sanitize(exposure * hdr) (NaN -> 0, clamp to [0, 65504]), the operator, clamp to [0, 1].
vec3 tonemap(vec3 hdr, float exposure) {
    vec3 c = sanitize_hdr(hdr * exposure);
#if defined(OP_EXPOSURE)
    c = op_exposure(c);
#elif defined(OP_REINHARD)
    c = op_reinhard(c);
#elif defined(OP_ACES)
    c = op_aces(c);
#elif defined(OP_AGX)
    c = op_agx(c);
#elif defined(OP_NEUTRAL)
    c = op_neutral(c);
#elif defined(OP_NONE)
#else
#error "tonemap/operators.glsl needs one OP_* define"
#endif
    return clamp(c, 0.0, 1.0);
}
