// The final pass: linear HDR input -> exposure -> operator -> display encode, into an LDR
// (UNORM) target. Defines: one OP_* (see operators.glsl); ENCODE_GAMMA (pow(x, 1/g)) or the exact
// sRGB curve; AUTO_EXPOSURE (exposure from the adapted luminance); VIEW_NAN_INF (debug view).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "operators.glsl"
in vec2 v_uv;
out vec4 o_color;
uniform sampler2D u_input;
uniform float u_exposure;   // the exposure multiplier
uniform float u_inv_gamma;  // 1/g for ENCODE_GAMMA
#ifdef AUTO_EXPOSURE
uniform sampler2D u_adapted; // 1x1 R32F: log2 of the adapted luminance
uniform float u_key;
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

vec3 encode(vec3 c) {
#ifdef ENCODE_GAMMA
    return pow(clamp(c, 0.0, 1.0), vec3(u_inv_gamma));
#else
    return linear_to_srgb(c);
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
    return encode(vec3(luminance(tonemap(hdr, e))));
}
#endif

void main() {
    vec3 hdr = fetch_input();
#ifdef VIEW_NAN_INF
    o_color = vec4(nan_inf_view(hdr, exposure()), 1.0);
#else
    o_color = vec4(encode(tonemap(hdr, exposure())), 1.0);
#endif
}
