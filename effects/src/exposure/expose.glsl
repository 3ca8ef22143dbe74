// Auto exposure alone (AutoExposure::apply): the HDR input times the metered exposure, for a
// host that tone-maps it itself. NaN becomes 0 and values clamp to the fp16 maximum.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
in vec2 v_uv;
out vec4 o_color;
uniform sampler2D u_input;
uniform sampler2D u_state;

void main() {
    ivec2 size = textureSize(u_input, 0);
    vec4 c = texelFetch(u_input, clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1), 0);
    o_color = vec4(sanitize_hdr(sanitize_hdr(c.rgb) * exp2(texelFetch(u_state, ivec2(0), 0).r)), c.a);
}
