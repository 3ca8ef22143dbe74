// AO pass 1 (full resolution only): the scene depth as linear view depth (R32F, level 0 of the
// depth MIP chain; common/linear_depth.glsl).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/linear_depth.glsl"
uniform sampler2D u_depth; // the scene depth (compare mode off)
out float o_depth;

void main() {
    ivec2 size = textureSize(u_depth, 0);
    o_depth = linear_depth(texelFetch(u_depth, min(ivec2(gl_FragCoord.xy), size - 1), 0).r);
}
