// Motion blur, passes 2 and 3 (motion_blur/mod.rs), at one texel per TILE x TILE tile:
// TILE_MAX: the longest blur vector in the tile (of pass 1's rg); else NEIGHBOR_MAX: the
// longest of the 3x3 tiles around (McGuire et al. 2012, section 3). RGBA16F, rg only.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
out vec4 o_max;
uniform sampler2D u_input;

void keep_longest(inout vec2 best, vec2 v) {
    if (dot(v, v) > dot(best, best)) best = v;
}

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_input, 0) - 1;
    vec2 best = vec2(0.0);
#if defined(TILE_MAX)
    ivec2 first = t * TILE;
    for (int y = 0; y < TILE; ++y) {
        for (int x = 0; x < TILE; ++x) {
            keep_longest(best, texelFetch(u_input, min(first + ivec2(x, y), last), 0).rg);
        }
    }
#else
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            keep_longest(best, texelFetch(u_input, clamp(t + ivec2(x, y), ivec2(0), last), 0).rg);
        }
    }
#endif
    o_max = vec4(best, 0.0, 0.0);
}
