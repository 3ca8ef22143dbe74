// TAA's output: the resolved history (linear display light) display-encoded, texel for texel,
// by the tone mapper's own encode (tonemap/encode.glsl; ENCODE_GAMMA: pow(x, 1/g), else exact
// sRGB).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../tonemap/encode.glsl"
uniform sampler2D u_input;
in vec2 v_uv;
out vec4 o_color;
void main() {
    ivec2 size = textureSize(u_input, 0);
    vec3 c = texelFetch(u_input, clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1), 0).rgb;
    o_color = vec4(display_encode(c), 1.0);
}
