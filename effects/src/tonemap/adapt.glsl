// Auto exposure, pass 2: moves log2 of the adapted luminance towards the measured average by
// u_blend = 1 - exp(-dt * speed) of the way (1 on the first frame). 1x1 R32F ping-pong.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
out float o_log_adapted;
uniform sampler2D u_log_luminance;
uniform int u_top_level;
uniform sampler2D u_previous;
uniform float u_blend;

void main() {
    float measured = texelFetch(u_log_luminance, ivec2(0), u_top_level).r;
    float previous = texelFetch(u_previous, ivec2(0), 0).r;
    o_log_adapted = previous + (measured - previous) * u_blend;
}
