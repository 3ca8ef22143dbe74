// The cos^n vignette (vignette/mod.rs): the pixel decoded to linear display light, scaled by
// (1 + |ndc * tan_half|^2)^(-n/2), encoded again. Defines: ENCODE_GAMMA (the display encode is
// pow(x, 1/g)); else exact sRGB.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../tonemap/encode.glsl"
uniform sampler2D u_input; // display-encoded LDR, of the output's size
uniform vec2 u_tan_half;   // tan of half the field of view, x and y (0: no falloff)
uniform float u_power;     // n
in vec2 v_uv;
out vec4 o_color;

void main() {
    ivec2 size = textureSize(u_input, 0);
    vec3 c = texelFetch(u_input, clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1), 0).rgb;
    vec2 t = (v_uv * 2.0 - 1.0) * u_tan_half;
    float f = pow(1.0 + dot(t, t), -0.5 * u_power); // in (0, 1]: the base is >= 1
    o_color = vec4(display_encode(display_decode(c) * f), 1.0);
}
