// SMAA pass 1, luma edge detection (Jimenez et al. 2012, §2.1), over the tone-mapped,
// display-encoded image. Writes, per pixel p, r = an edge between p and p - (1, 0) and
// g = an edge between p and p - (0, 1): a luma step of at least u_threshold that is not
// much weaker than the strongest step around it (local contrast adaptation). Edge pixels also
// write depth 0, the mask the weights pass is depth-tested against; the others are discarded
// (the target is cleared to no edges).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
uniform sampler2D u_input; // display-encoded LDR, clamp to edge
uniform float u_threshold;
uniform float u_local_contrast;
out vec2 o_edges;

float luma_at(ivec2 p) {
    ivec2 last = textureSize(u_input, 0) - 1;
    return luminance(texelFetch(u_input, clamp(p, ivec2(0), last), 0).rgb);
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    float l = luma_at(p);
    vec2 back = vec2(luma_at(p - ivec2(1, 0)), luma_at(p - ivec2(0, 1)));
    vec2 delta = abs(l - back);
    vec2 edges = step(u_threshold, delta);
    if (edges.x + edges.y == 0.0) {
        discard;
    }
    // The strongest step among the 4 neighbours and the ones beyond the candidate edges.
    vec2 ahead = abs(l - vec2(luma_at(p + ivec2(1, 0)), luma_at(p + ivec2(0, 1))));
    vec2 beyond = abs(back - vec2(luma_at(p - ivec2(2, 0)), luma_at(p - ivec2(0, 2))));
    vec2 strongest = max(max(delta, ahead), beyond);
    float m = max(strongest.x, strongest.y);
    edges *= step(m, u_local_contrast * delta);
    if (edges.x + edges.y == 0.0) {
        discard;
    }
    o_edges = edges;
    gl_FragDepth = 0.0;
}
