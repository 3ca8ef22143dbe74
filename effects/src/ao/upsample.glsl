// AO pass 5 (half resolution only): the denoised half-resolution AO to the scene's size. Of
// the four AO texels around the pixel, each weighs its bilinear weight times how close its
// depth (the nearest of its four pixels) lies to the pixel's own, by reciprocal depth within
// 5% (plus the half texel a slope moves the nearest of four); where none is close, the
// closest one. So an object's AO stays on its own pixels across a silhouette. Then intensity
// and power: (1 - i (1 - ao))^p. The four texels' AO and depths are two gathers; the pixel's
// own depth is the scene's, linearized here.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "shape.glsl"
#include "../common/linear_depth.glsl"
uniform sampler2D u_ao;     // denoise.glsl's output (AO red, linear depth green), half size
uniform sampler2D u_depth;  // the scene depth (compare mode off)
out float o_ao;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec2 size = vec2(textureSize(u_ao, 0));
    float wp = 1.0 / linear_depth(texelFetch(u_depth, min(p, textureSize(u_depth, 0) - 1), 0).r);
    // The AO texel grid position of this pixel's centre, and its lower-left neighbour.
    vec2 g = (vec2(p) + 0.5) * 0.5 - 0.5;
    ivec2 base = ivec2(floor(g));
    vec2 f = g - vec2(base);
    // A gather at the corner above base returns (base + (0, 1), + (1, 1), + (1, 0), base);
    // clamping to the edge repeats the border texel. Reordered to k = (k & 1, k >> 1).
    vec2 corner = vec2(base + 1) / size;
    vec4 v = textureGather(u_ao, corner, 0).wzxy, z = textureGather(u_ao, corner, 1).wzxy;
    float sum = 0.0, weight = 0.0, best = 1e30, nearest = 1.0;
    for (int k = 0; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        float wq = 1.0 / z[k];
        float bilinear = (o.x == 1 ? f.x : 1.0 - f.x) * (o.y == 1 ? f.y : 1.0 - f.y);
        float d = abs(wq - wp);
        float w = bilinear * clamp(1.0 - d / (0.1 * wp), 0.0, 1.0);
        sum += w * v[k];
        weight += w;
        if (d < best) {
            best = d;
            nearest = v[k];
        }
    }
    float ao = weight > 1e-6 ? sum / weight : nearest;
    o_ao = ao_shape(ao);
}
