// Tone mapping inside another shader: for a frame with no post effect between the lit pass and
// the display, the lit (and sky) shaders write display-encoded colour straight into the LDR
// target, and there is no HDR target and no tone-mapping pass. Build the program with
// effects::tonemap::display_defines() and set the uniforms with set_display_uniforms().
//   vec3 display_output(vec3 hdr)   exposure -> operator -> encode, as tonemap.glsl
// DISPLAY_SRGB_TARGET: the target is SRGB8_ALPHA8 with GL_FRAMEBUFFER_SRGB on, GL encodes.
#pragma once
#include "operators.glsl"
uniform float u_exposure;
uniform float u_inv_gamma;

vec3 display_output(vec3 hdr) {
    vec3 c = tonemap(hdr, u_exposure);
#if defined(DISPLAY_SRGB_TARGET)
    // An SRGB8_ALPHA8 target with GL_FRAMEBUFFER_SRGB on: GL encodes on write.
    return clamp(c, 0.0, 1.0);
#elif defined(ENCODE_GAMMA)
    return pow(clamp(c, 0.0, 1.0), vec3(u_inv_gamma));
#else
    return linear_to_srgb(c);
#endif
}
