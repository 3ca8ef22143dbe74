// AO pass 4: the edge-aware denoise, at the estimate's own resolution. A box 4 AO texels wide
// around the texel (5 taps an axis, the outer two at half weight: exactly one period of
// gtao.glsl's 4x4 rotation pattern; at the image's border the box moves inward rather than
// repeat a texel, so it still holds every rotation), each tap weighted down to 0 as it leaves
// the texel's surface: its reciprocal depth (linear in screen space on a plane) against the
// plane through the texel, by 5%. So the AO of a near object does not bleed onto the far one
// behind it, and a slanted floor still averages its whole box. The box's AO and depths come
// from nine gathers of each channel (a 6x6 block; its last row and column weigh nothing), and
// so do the four neighbours' depths that tilt the plane.
// Defines: FINAL (write the result: intensity and power applied, (1 - i (1 - ao))^p; else the
// denoised AO in red and the texel's depth in green, for upsample.glsl).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "shape.glsl"
uniform sampler2D u_ao; // gtao.glsl's output: the AO in red, the linear depth in green
#if defined(FINAL)
out float o_ao;
#else
out vec2 o_ao;
#endif

// Of the two one-sided differences, the smaller (an edge on one side does not tilt the plane).
float slope(float back, float here, float ahead) {
    float a = ahead - here, b = here - back;
    return abs(a) < abs(b) ? a : b;
}

void main() {
    ivec2 a = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(u_ao, 0), last = size - 1;
    ivec2 centre = ivec2(
        last.x >= 4 ? clamp(a.x, 2, last.x - 2) : a.x,
        last.y >= 4 ? clamp(a.y, 2, last.y - 2) : a.y);
    // The 6x6 block from centre - 2, row by row. A gather returns the 2x2 whose lower-left
    // texel is o as (o + (0, 1), o + (1, 1), o + (1, 0), o); clamping to the edge repeats the
    // border texel as clamp(q) does.
    float ao[36], inv[36];
    vec2 ts = 1.0 / vec2(size);
    for (int gy = 0; gy < 3; ++gy) {
        for (int gx = 0; gx < 3; ++gx) {
            vec2 corner = vec2(centre + ivec2(2 * gx - 1, 2 * gy - 1)) * ts;
            vec4 v = textureGather(u_ao, corner, 0), z = textureGather(u_ao, corner, 1);
            int k = 12 * gy + 2 * gx;
            ao[k] = v.w; ao[k + 1] = v.z; ao[k + 6] = v.x; ao[k + 7] = v.y;
            inv[k] = 1.0 / z.w; inv[k + 1] = 1.0 / z.z; inv[k + 6] = 1.0 / z.x; inv[k + 7] = 1.0 / z.y;
        }
    }
    // The texel's four neighbours are in the block: block index o holds the texel
    // clamp(centre - 2 + o), and a neighbour's offset from centre - 2 is within -1..5, where
    // -1 (the texel left of or below the image's first) is the border texel at 0.
    ivec2 o = a - centre + 2;
    #define AT(d) (6 * clamp(o.y + (d).y, 0, 5) + clamp(o.x + (d).x, 0, 5))
    vec2 here = texelFetch(u_ao, a, 0).rg;
    float wa = 1.0 / here.g;
    vec2 grad = vec2(slope(inv[AT(ivec2(-1, 0))], wa, inv[AT(ivec2(1, 0))]),
                     slope(inv[AT(ivec2(0, -1))], wa, inv[AT(ivec2(0, 1))]));
    float tolerance = 0.05 * wa;
    float sum = 0.0, weight = 0.0;
    for (int j = -2; j <= 2; ++j) {
        for (int i = -2; i <= 2; ++i) {
            ivec2 q = clamp(centre + ivec2(i, j), ivec2(0), last);
            int k = 6 * (j + 2) + i + 2;
            float box = (abs(i) == 2 ? 0.5 : 1.0) * (abs(j) == 2 ? 0.5 : 1.0);
            float plane = wa + dot(grad, vec2(q - a));
            float w = box * clamp(1.0 - abs(inv[k] - plane) / tolerance, 0.0, 1.0);
            sum += w * ao[k];
            weight += w;
        }
    }
    float ao_here = weight > 1e-6 ? sum / weight : here.r;
#if defined(FINAL)
    o_ao = ao_shape(ao_here);
#else
    o_ao = vec2(ao_here, here.g);
#endif
}
