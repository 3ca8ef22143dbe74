// AO pass 2: one level of the depth MIP chain from the level above it: the nearest of each
// 2x2 (so a wide sample never looks through a thin occluder; XeGTAO's depth MIP chain).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
uniform sampler2D u_depth;
uniform int u_source; // the level read
out float o_depth;

void main() {
    ivec2 last = textureSize(u_depth, u_source) - 1;
    ivec2 p = 2 * ivec2(gl_FragCoord.xy);
    float a = texelFetch(u_depth, min(p, last), u_source).r;
    float b = texelFetch(u_depth, min(p + ivec2(1, 0), last), u_source).r;
    float c = texelFetch(u_depth, min(p + ivec2(0, 1), last), u_source).r;
    float d = texelFetch(u_depth, min(p + ivec2(1, 1), last), u_source).r;
    o_depth = min(min(a, b), min(c, d));
}
