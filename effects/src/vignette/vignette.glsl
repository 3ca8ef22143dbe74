// The cos^n vignette (vignette/mod.rs) on linear HDR: each pixel scaled by
// (1 + |ndc * tan_half|^2)^(-n/2); NaN to 0 and values clamped to the fp16 maximum first.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
uniform sampler2D u_input; // linear HDR, of the output's size
uniform vec2 u_tan_half;   // tan of half the field of view, x and y (0: no falloff)
uniform float u_power;     // n
in vec2 v_uv;
out vec4 o_color;

void main() {
    ivec2 size = textureSize(u_input, 0);
    vec4 c = texelFetch(u_input, clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1), 0);
    vec2 t = (v_uv * 2.0 - 1.0) * u_tan_half;
    float f = pow(1.0 + dot(t, t), -0.5 * u_power); // in (0, 1]: the base is >= 1
    o_color = vec4(sanitize_hdr(c.rgb) * f, isnan(c.a) ? 1.0 : clamp(c.a, 0.0, 1.0));
}
