// TAA's output: the resolved history (linear display light) display-encoded, texel for texel.
// Defines: ENCODE_GAMMA (pow(x, 1/g); else exact sRGB).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
uniform sampler2D u_input;
#ifdef ENCODE_GAMMA
uniform float u_gamma;
#endif
in vec2 v_uv;
out vec4 o_color;
void main() {
    ivec2 size = textureSize(u_input, 0);
    vec3 c = clamp(texelFetch(u_input, clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1), 0).rgb, 0.0, 1.0);
#ifdef ENCODE_GAMMA
    o_color = vec4(pow(c, vec3(1.0 / u_gamma)), 1.0);
#else
    o_color = vec4(linear_to_srgb(c), 1.0);
#endif
}
