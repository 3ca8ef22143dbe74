// Auto exposure, pass 1: log2 luminance of the input, clamped to [log2 min, log2 max], into a
// power-of-two R32F texture whose mip chain then averages it (top level = log2 of the
// geometric mean luminance).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
in vec2 v_uv;
out float o_log_luminance;
uniform sampler2D u_input;
uniform vec2 u_log_range;

void main() {
    ivec2 size = textureSize(u_input, 0);
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1);
    float l = luminance(sanitize_hdr(texelFetch(u_input, p, 0).rgb));
    o_log_luminance = clamp(log2(max(l, 1e-30)), u_log_range.x, u_log_range.y);
}
