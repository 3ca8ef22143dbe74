// AO pass 4: the edge-aware denoise, at the estimate's own resolution. A box 4 AO texels wide
// around the texel (5 taps an axis, the outer two at half weight: exactly one period of
// gtao.glsl's 4x4 rotation pattern; at the image's border the box moves inward rather than
// repeat a texel, so it still holds every rotation), each tap weighted down to 0 as it leaves
// the texel's surface: its reciprocal depth (linear in screen space on a plane) against the
// plane through the texel, by 5%. So the AO of a near object does not bleed onto the far one
// behind it, and a slanted floor still averages its whole box.
// Defines: BASE_LEVEL (the AO's depth MIP level: 0 full, 1 half resolution); FINAL (write the
// result: intensity and power applied, (1 - i (1 - ao))^p; else the denoised AO for
// upsample.glsl).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "shape.glsl"
uniform sampler2D u_ao;     // gtao.glsl's output, at MIP level BASE_LEVEL's size
uniform sampler2D u_depth;  // linear view depth MIP chain
out float o_ao;

float inv_depth(ivec2 q, ivec2 last) {
    return 1.0 / texelFetch(u_depth, clamp(q, ivec2(0), last), BASE_LEVEL).r;
}

// Of the two one-sided differences, the smaller (an edge on one side does not tilt the plane).
float slope(float back, float here, float ahead) {
    float a = ahead - here, b = here - back;
    return abs(a) < abs(b) ? a : b;
}

void main() {
    ivec2 a = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_ao, 0) - 1;
    float wa = inv_depth(a, last);
    vec2 grad = vec2(slope(inv_depth(a - ivec2(1, 0), last), wa, inv_depth(a + ivec2(1, 0), last)),
                     slope(inv_depth(a - ivec2(0, 1), last), wa, inv_depth(a + ivec2(0, 1), last)));
    ivec2 centre = ivec2(
        last.x >= 4 ? clamp(a.x, 2, last.x - 2) : a.x,
        last.y >= 4 ? clamp(a.y, 2, last.y - 2) : a.y);
    float tolerance = 0.05 * wa;
    float sum = 0.0, weight = 0.0;
    for (int j = -2; j <= 2; ++j) {
        for (int i = -2; i <= 2; ++i) {
            ivec2 q = clamp(centre + ivec2(i, j), ivec2(0), last);
            float box = (abs(i) == 2 ? 0.5 : 1.0) * (abs(j) == 2 ? 0.5 : 1.0);
            float plane = wa + dot(grad, vec2(q - a));
            float w = box * clamp(1.0 - abs(inv_depth(q, last) - plane) / tolerance, 0.0, 1.0);
            sum += w * texelFetch(u_ao, q, 0).r;
            weight += w;
        }
    }
    float ao = weight > 1e-6 ? sum / weight : texelFetch(u_ao, a, 0).r;
#if defined(FINAL)
    o_ao = ao_shape(ao);
#else
    o_ao = ao;
#endif
}
