// The final pass: linear HDR input -> exposure -> operator -> display encode, into an LDR
// (UNORM or sRGB) target. Defines: one OP_* (see operators.glsl); the encode's (ENCODE_GAMMA,
// ENCODE_BY_TARGET, see display.glsl); AUTO_EXPOSURE (exposure from the adapted luminance) or
// METERED_EXPOSURE (from a meter stage's 1x1 texture, exposure/meter.glsl);
// VIEW_NAN_INF (debug view); HDR_OUT (no tone mapping: the layers onto the input, written as
// sanitised linear HDR with the input's alpha; tonemap/fold.rs, a layer effect's own apply).
// Folded layers (tonemap/layers.rs; none: no code): LAYER_COUNT of them, LAYER_OPS their ops in
// order: LAYER_ADD (c + s * t, bilinear), LAYER_MIX (mix(c, t, s), bilinear) or
// LAYER_ADD_TEXELS (c + t, texel for texel). Any layer first sanitises the input, as the first
// composite of an unfolded chain would.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "display.glsl"
in vec2 v_uv;
out vec4 o_color;
uniform sampler2D u_input;
#ifdef METERED_EXPOSURE
uniform sampler2D u_metered; // 1x1: r = log2 of the exposure (a meter stage's, finite)
#endif
#ifdef AUTO_EXPOSURE
uniform sampler2D u_adapted; // 1x1 R32F: log2 of the adapted luminance
uniform float u_key;
#endif
#define LAYER_ADD 1
#define LAYER_MIX 2
#define LAYER_ADD_TEXELS 3
#ifdef LAYER_COUNT
#define LAYERS 1
uniform sampler2D u_layers[LAYER_COUNT];
uniform float u_layer_strength[LAYER_COUNT];
const int LAYER_OP[LAYER_COUNT] = int[](LAYER_OPS);
#endif

// Nearest texel (exact at equal sizes; no filtering that could spread a NaN to neighbours).
vec4 fetch_input_rgba() {
    ivec2 size = textureSize(u_input, 0);
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1);
    return texelFetch(u_input, p, 0);
}
vec3 fetch_input() { return fetch_input_rgba().rgb; }

float exposure() {
#if defined(METERED_EXPOSURE)
    return exp2(texelFetch(u_metered, ivec2(0), 0).r);
#elif defined(AUTO_EXPOSURE)
    return u_exposure * u_key / exp2(texelFetch(u_adapted, ivec2(0), 0).r);
#else
    return u_exposure;
#endif
}

#ifdef VIEW_NAN_INF
vec3 nan_inf_view(vec3 hdr, float e) {
    if (any(isnan(hdr))) {
        return vec3(1.0, 0.0, 1.0);
    }
    if (any(isinf(hdr))) {
        return vec3(0.0, 1.0, 1.0);
    }
    if (any(greaterThan(hdr, vec3(FP16_MAX)))) {
        return vec3(1.0, 1.0, 0.0);
    }
    return display_encode(vec3(luminance(tonemap(hdr, e))));
}
#endif

#ifdef LAYERS
// One layer; `op` is a constant from LAYER_OPS and the loop below has a constant count, so each
// unrolled call compiles to its one case.
vec3 layer(vec3 c, sampler2D t, float s, int op) {
    if (op == LAYER_ADD) {
        return c + s * texture(t, v_uv).rgb;
    }
    if (op == LAYER_MIX) {
        return mix(c, texture(t, v_uv).rgb, s);
    }
    ivec2 size = textureSize(t, 0);
    return c + texelFetch(t, clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1), 0).rgb;
}

// The layers on top of the (sanitised) input, in fp32 with no intermediate target.
vec3 composite(vec3 c) {
    c = sanitize_hdr(c);
    for (int i = 0; i < LAYER_COUNT; ++i) {
        c = layer(c, u_layers[i], u_layer_strength[i], LAYER_OP[i]);
    }
    // Clamp finite values to the fp16 maximum as each unfolded composite did; a NaN or Inf that a
    // layer produced stays, for VIEW_NAN_INF to show (tone mapping sanitises it anyway).
    vec3 m = min(c, vec3(FP16_MAX));
    bvec3 bad = bvec3(isnan(c.x) || isinf(c.x), isnan(c.y) || isinf(c.y), isnan(c.z) || isinf(c.z));
    return mix(m, c, bad);
}
#endif

void main() {
#ifdef HDR_OUT
    vec4 src = fetch_input_rgba();
    vec3 c = sanitize_hdr(src.rgb);
#ifdef LAYERS
    c = sanitize_hdr(composite(c));
#endif
    o_color = vec4(c, isnan(src.a) ? 1.0 : clamp(src.a, 0.0, 1.0));
    return;
#endif
    vec3 hdr = fetch_input();
#ifdef LAYERS
    hdr = composite(hdr);
#endif
#ifdef VIEW_NAN_INF
    o_color = vec4(nan_inf_view(hdr, exposure()), 1.0);
#else
    o_color = vec4(display_encode(tonemap(hdr, exposure())), 1.0);
#endif
}
