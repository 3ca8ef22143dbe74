// Gaussian mode, pass 1: the bright pass at 1/FACTOR resolution. Each output texel averages the
// FACTOR x FACTOR input texels under it, each sanitized and thresholded first (texelFetch: no
// filtering touches a NaN or Inf texel).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "common.glsl"
uniform sampler2D u_input;
out vec4 o_color;

void main() {
    ivec2 size = textureSize(u_input, 0);
    ivec2 base = ivec2(gl_FragCoord.xy) * FACTOR;
    vec3 sum = vec3(0.0);
    for (int y = 0; y < FACTOR; ++y) {
        for (int x = 0; x < FACTOR; ++x) {
            ivec2 p = min(base + ivec2(x, y), size - 1);
            sum += bloom_prefilter(texelFetch(u_input, p, 0).rgb);
        }
    }
    o_color = vec4(sum / float(FACTOR * FACTOR), 1.0);
}
