// A plain full-screen copy (bilinear), the floor of any post effect's cost. NaN becomes 0 and
// values are clamped to the fp16 range, so the copy never writes a non-finite value.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
in vec2 v_uv;
out vec4 o_color;
uniform sampler2D u_input;

void main() {
    vec4 c = texture(u_input, v_uv);
    c = mix(c, vec4(0.0), isnan(c));
    o_color = clamp(c, vec4(-FP16_MAX), vec4(FP16_MAX));
}
