// Mip-chain mode: the 3x3 tent upsample [1 2 1; 2 4 2; 1 2 1] / 16 of the smaller mip, taps at
// ±u_radius source texels. Drawn with additive blending into the next larger mip (alpha 0 so the
// destination alpha stays 1). FINAL: writes the bloom texture instead, adding mip 0 (read, not
// blended, so mip 0 keeps the bright pass) and scaling by 1 / mip_count.
// TENT_TEXELS (u_radius one source texel): the same tent in four bilinear taps, not nine. Along
// an axis, the three bilinear samples one texel apart at fraction f past texel i weigh texels
// i-1 .. i+2 by (1-f)/4, 1/2 - f/4, 1/4 + f/4, f/4: two bilinear taps carry them, one over
// (i-1, i) with weight 3/4 - f/2 and one over (i+1, i+2) with weight 1/4 + f/2; the tent is the
// product of the two axes. Clamping to the edge acts on texels in both forms.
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

#ifdef TENT_TEXELS
vec3 tent(vec2 uv) {
    vec2 size = vec2(textureSize(u_source, 0));
    vec2 t = uv * size - 0.5;
    vec2 i = floor(t), f = t - i;
    vec2 w0 = 0.75 - 0.5 * f, w1 = 0.25 + 0.5 * f;
    // Each pair's tap, in texel-centre coordinates, then as uv.
    vec2 p0 = (i - 0.5 + (0.5 - 0.25 * f) / w0) / size;
    vec2 p1 = (i + 1.5 + 0.25 * f / w1) / size;
    return w0.x * w0.y * textureLod(u_source, p0, 0.0).rgb + w1.x * w0.y * textureLod(u_source, vec2(p1.x, p0.y), 0.0).rgb
         + w0.x * w1.y * textureLod(u_source, vec2(p0.x, p1.y), 0.0).rgb + w1.x * w1.y * textureLod(u_source, p1, 0.0).rgb;
}
#else
vec3 tap(vec2 uv, float x, float y) {
    return textureLod(u_source, uv + vec2(x, y) * u_radius, 0.0).rgb;
}

vec3 tent(vec2 uv) {
    vec3 s = 4.0 * tap(uv, 0.0, 0.0);
    s += 2.0 * (tap(uv, -1.0, 0.0) + tap(uv, 1.0, 0.0) + tap(uv, 0.0, -1.0) + tap(uv, 0.0, 1.0));
    s += tap(uv, -1.0, -1.0) + tap(uv, 1.0, -1.0) + tap(uv, -1.0, 1.0) + tap(uv, 1.0, 1.0);
    return s * (1.0 / 16.0);
}
#endif

void main() {
    vec3 s = tent(gl_FragCoord.xy * u_target_texel);
#ifdef FINAL
    s = (s + texelFetch(u_base, ivec2(gl_FragCoord.xy), 0).rgb) * u_scale;
    o_color = vec4(min(s, vec3(FP16_MAX)), 1.0);
#else
    o_color = vec4(min(s, vec3(FP16_MAX)), 0.0);
#endif
}
