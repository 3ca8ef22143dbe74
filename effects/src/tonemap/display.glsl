// The display end of tone mapping, shared by the tone-mapping pass (tonemap.glsl) and by shaders
// that tone-map their own output: for a frame with no post effect between the lit pass and the
// display, the lit (and sky) shaders write display-encoded colour straight into the LDR target,
// and there is no HDR target and no tone-mapping pass. Build such a program with
// glfx_effects::tonemap::display_defines() and set the uniforms with set_display_uniforms().
//   vec3 display_encode(vec3 c)      tone-mapped colour -> display (encode.glsl)
//   vec3 display_output(vec3 hdr)    exposure -> operator -> encode, as the pass does
// Encode defines: ENCODE_GAMMA (pow(x, 1/g)), ENCODE_BY_TARGET (the target is SRGB8_ALPHA8 with
// GL_FRAMEBUFFER_SRGB on: GL applies the sRGB curve on write), else the exact sRGB curve.
#pragma once
#include "operators.glsl"
#include "encode.glsl"
uniform float u_exposure;   // the exposure multiplier

vec3 display_output(vec3 hdr) {
    return display_encode(tonemap(hdr, u_exposure));
}
