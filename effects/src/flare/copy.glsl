// Lens flare: copies the input into the output, NaN -> 0, clamped to [0, u_max] (65504 minus
// the flare's bound, so the additive quads can never overflow fp16).
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
uniform sampler2D u_input;  // same size as the output
uniform float u_max;
in vec2 v_uv;
out vec4 o_color;
void main() {
    ivec2 p = min(ivec2(gl_FragCoord.xy), textureSize(u_input, 0) - 1);
    vec4 c = texelFetch(u_input, p, 0);
    vec3 rgb = clamp(mix(c.rgb, vec3(0.0), isnan(c.rgb)), vec3(0.0), vec3(u_max));
    float a = isnan(c.a) ? 1.0 : clamp(c.a, 0.0, 1.0);
    o_color = vec4(rgb, a);
}
