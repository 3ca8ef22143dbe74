// Mip-chain mode: the 3x3 tent upsample [1 2 1; 2 4 2; 1 2 1] / 16 of the smaller mip, taps at
// ±u_radius source texels. Drawn with additive blending into the next larger mip (alpha 0 so the
// destination alpha stays 1). FINAL: writes the bloom texture instead, adding mip 0 (read, not
// blended, so mip 0 keeps the bright pass) and scaling by 1 / mip_count.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
uniform sampler2D u_source;
uniform vec2 u_radius;
uniform vec2 u_target_texel;
#ifdef FINAL
uniform sampler2D u_base;
uniform float u_scale;
#endif
out vec4 o_color;

vec3 tap(vec2 uv, float x, float y) {
    return textureLod(u_source, uv + vec2(x, y) * u_radius, 0.0).rgb;
}

void main() {
    vec2 uv = gl_FragCoord.xy * u_target_texel;
    vec3 s = 4.0 * tap(uv, 0.0, 0.0);
    s += 2.0 * (tap(uv, -1.0, 0.0) + tap(uv, 1.0, 0.0) + tap(uv, 0.0, -1.0) + tap(uv, 0.0, 1.0));
    s += tap(uv, -1.0, -1.0) + tap(uv, 1.0, -1.0) + tap(uv, -1.0, 1.0) + tap(uv, 1.0, 1.0);
    s *= 1.0 / 16.0;
#ifdef FINAL
    s = (s + texelFetch(u_base, ivec2(gl_FragCoord.xy), 0).rgb) * u_scale;
    o_color = vec4(min(s, vec3(FP16_MAX)), 1.0);
#else
    o_color = vec4(min(s, vec3(FP16_MAX)), 0.0);
#endif
}
