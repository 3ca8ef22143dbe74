// Gaussian mode, passes 2 and 3: one axis of the separable Gaussian. TAPS bilinear taps at
// u_offsets (texels along u_step) with u_weights: integer offsets read single texels, fractional
// ones share two texels (tap sharing). Clamp-to-edge sampling.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
uniform sampler2D u_source;
uniform vec2 u_step;
uniform float u_offsets[TAPS];
uniform float u_weights[TAPS];
out vec4 o_color;

void main() {
    vec2 uv = gl_FragCoord.xy / vec2(textureSize(u_source, 0));
    vec3 sum = vec3(0.0);
    for (int i = 0; i < TAPS; ++i) {
        sum += u_weights[i] * textureLod(u_source, uv + u_offsets[i] * u_step, 0.0).rgb;
    }
    o_color = vec4(min(sum, vec3(FP16_MAX)), 1.0);
}
