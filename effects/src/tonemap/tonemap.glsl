// The final pass: linear HDR input -> exposure -> operator -> display encode, into an LDR
// (UNORM or sRGB) target. Defines: one OP_* (see operators.glsl); the encode's (ENCODE_GAMMA,
// ENCODE_BY_TARGET, see display.glsl); AUTO_EXPOSURE (exposure from the adapted luminance);
// VIEW_NAN_INF (debug view).
// Folded composites of the post chain (each absent costs nothing): BLOOM_ADD or BLOOM_MIX (the
// bloom texture, bilinear, `+ s*b` or `mix(c, b, s)`), RAYS (+ light-scattering rays, bilinear),
// LENS (+ the lens flare's sprites drawn over black, texel for texel). Any layer first sanitises
// the input, as the first composite of the unfolded chain did.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "display.glsl"
in vec2 v_uv;
out vec4 o_color;
uniform sampler2D u_input;
#ifdef AUTO_EXPOSURE
uniform sampler2D u_adapted; // 1x1 R32F: log2 of the adapted luminance
uniform float u_key;
#endif
#if defined(BLOOM_ADD) || defined(BLOOM_MIX)
uniform sampler2D u_bloom;
uniform float u_bloom_strength;
#endif
#ifdef RAYS
uniform sampler2D u_rays;
#endif
#ifdef LENS
uniform sampler2D u_lens;
#endif
#if defined(BLOOM_ADD) || defined(BLOOM_MIX) || defined(RAYS) || defined(LENS)
#define LAYERS 1
#endif

// Nearest texel (exact at equal sizes; no filtering that could spread a NaN to neighbours).
vec3 fetch_input() {
    ivec2 size = textureSize(u_input, 0);
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1);
    return texelFetch(u_input, p, 0).rgb;
}

float exposure() {
#ifdef AUTO_EXPOSURE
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
// The chain's composites on top of the (sanitised) input, in fp32 with no intermediate target.
vec3 composite(vec3 c) {
    c = sanitize_hdr(c);
#if defined(BLOOM_ADD)
    c += u_bloom_strength * texture(u_bloom, v_uv).rgb;
#elif defined(BLOOM_MIX)
    c = mix(c, texture(u_bloom, v_uv).rgb, u_bloom_strength);
#endif
#ifdef RAYS
    c += texture(u_rays, v_uv).rgb;
#endif
#ifdef LENS
    ivec2 size = textureSize(u_lens, 0);
    c += texelFetch(u_lens, clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1), 0).rgb;
#endif
    // Clamp finite values to the fp16 maximum as each unfolded composite did; a NaN or Inf that a
    // layer produced stays, for VIEW_NAN_INF to show (tone mapping sanitises it anyway).
    vec3 m = min(c, vec3(FP16_MAX));
    bvec3 bad = bvec3(isnan(c.x) || isinf(c.x), isnan(c.y) || isinf(c.y), isnan(c.z) || isinf(c.z));
    return mix(m, c, bad);
}
#endif

void main() {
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
