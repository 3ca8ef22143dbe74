// AO pass 5 (half resolution only): the denoised half-resolution AO to the scene's size. Of
// the four AO texels around the pixel, each weighs its bilinear weight times how close its
// depth (the nearest of its four pixels) lies to the pixel's own, by reciprocal depth within
// 5% (plus the half texel a slope moves the nearest of four); where none is close, the
// closest one. So an object's AO stays on its own pixels across a silhouette. Then intensity
// and power: (1 - i (1 - ao))^p.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "shape.glsl"
uniform sampler2D u_ao;     // denoise.glsl's output at level 1's size
uniform sampler2D u_depth;  // linear view depth MIP chain
out float o_ao;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_ao, 0) - 1;
    float wp = 1.0 / texelFetch(u_depth, p, 0).r;
    // The AO texel grid position of this pixel's centre, and its lower-left neighbour.
    vec2 g = (vec2(p) + 0.5) * 0.5 - 0.5;
    ivec2 base = ivec2(floor(g));
    vec2 f = g - vec2(base);
    float sum = 0.0, weight = 0.0, best = 1e30, nearest = 1.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 q = clamp(base + o, ivec2(0), last);
        float wq = 1.0 / texelFetch(u_depth, q, 1).r;
        float bilinear = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
        float d = abs(wq - wp);
        float w = bilinear * clamp(1.0 - d / (0.1 * wp), 0.0, 1.0);
        float ao = texelFetch(u_ao, q, 0).r;
        sum += w * ao;
        weight += w;
        if (d < best) {
            best = d;
            nearest = ao;
        }
    }
    float ao = weight > 1e-6 ? sum / weight : nearest;
    o_ao = ao_shape(ao);
}
