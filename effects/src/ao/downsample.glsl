// AO pass 2: one level of the depth MIP chain from the level above it: the nearest of each
// 2x2 (so a wide sample never looks through a thin occluder; XeGTAO's depth MIP chain).
// With FROM_SCENE (the half-resolution estimate's first level) the 2x2 is read from the scene
// depth itself and its nearest linearized (common/linear_depth.glsl is monotonic, so this is the
// nearest of the four linear depths): no full-resolution level is written.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#if defined(FROM_SCENE)
#include "../common/linear_depth.glsl"
#endif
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
#if defined(FROM_SCENE) && defined(DEPTH_REVERSED)
    o_depth = linear_depth(max(max(a, b), max(c, d)));
#elif defined(FROM_SCENE)
    o_depth = linear_depth(min(min(a, b), min(c, d)));
#else
    o_depth = min(min(a, b), min(c, d));
#endif
}
