// The display encode and its inverse, by the encode defines: ENCODE_GAMMA (pow(x, 1/g), with
// u_inv_gamma = 1/g), ENCODE_BY_TARGET (the target is SRGB8_ALPHA8 with GL_FRAMEBUFFER_SRGB on:
// GL applies the sRGB curve on write), else the exact sRGB curve. Shared by tone mapping
// (display.glsl) and by TAA, which decodes the tone-mapped image to linear display light and
// encodes its result.
//   vec3 display_encode(vec3 c)      tone-mapped colour -> display
//   vec3 display_decode(vec3 c)      display -> linear display light
#pragma once
#include "../common/color.glsl"
uniform float u_inv_gamma;  // 1/g for ENCODE_GAMMA

vec3 display_encode(vec3 c) {
#if defined(ENCODE_BY_TARGET)
    return clamp(c, 0.0, 1.0);
#elif defined(ENCODE_GAMMA)
    return pow(clamp(c, 0.0, 1.0), vec3(u_inv_gamma));
#else
    return linear_to_srgb(c);
#endif
}

vec3 display_decode(vec3 c) {
#if defined(ENCODE_BY_TARGET)
    return clamp(c, 0.0, 1.0);
#elif defined(ENCODE_GAMMA)
    return pow(clamp(c, 0.0, 1.0), vec3(1.0 / u_inv_gamma));
#else
    return srgb_to_linear(c);
#endif
}
