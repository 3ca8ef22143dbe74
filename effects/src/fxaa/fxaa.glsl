// FXAA 3.11, the quality variant (T. Lottes, NVIDIA 2011), written from the paper's description
// over the tone-mapped, display-encoded image. Luma is computed from the encoded RGB (Rec. 601
// weights), so the input needs no luma in alpha.
// Defines: FXAA_STEPS (the edge search's step count) and FXAA_STEP_SIZES (a float[] of that
// length, in texels: the preset's table, see fxaa/settings.rs).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
uniform sampler2D u_input; // bilinear, clamp to edge
uniform float u_subpixel;
uniform float u_edge_threshold;
uniform float u_edge_threshold_min;
in vec2 v_uv; // the output's viewport, of the input's size
out vec4 o_color;

const float STEP[FXAA_STEPS] = FXAA_STEP_SIZES;

float luma(vec3 c) { return dot(c, vec3(0.299, 0.587, 0.114)); }
float luma_at(vec2 uv) { return luma(textureLod(u_input, uv, 0.0).rgb); }
// The 3x3 around the pixel sits at texel centres, where a bilinear tap is the texel itself:
// fetched, each costs one texel read instead of the filter's four. The search and the final
// tap fall between texels and stay bilinear.
#define LUMA_OFF(x, y) luma(texelFetch(u_input, clamp(p + ivec2(x, y), ivec2(0), last), 0).rgb)

void main() {
    vec2 texel = 1.0 / vec2(textureSize(u_input, 0));
    vec2 uv = v_uv;
    ivec2 last = textureSize(u_input, 0) - 1;
    ivec2 p = clamp(ivec2(uv / texel), ivec2(0), last);
    vec3 rgb_m = texelFetch(u_input, p, 0).rgb;
    float m = luma(rgb_m);
    float n = LUMA_OFF(0, 1), s = LUMA_OFF(0, -1), e = LUMA_OFF(1, 0), w = LUMA_OFF(-1, 0);
    float range_max = max(max(n, s), max(max(e, w), m));
    float range_min = min(min(n, s), min(min(e, w), m));
    float range = range_max - range_min;
    // Not an edge: local contrast under the threshold (relative, with an absolute floor > 0, so
    // `range` is positive below and 1/range is finite).
    if (range < max(u_edge_threshold_min, range_max * u_edge_threshold)) {
        o_color = vec4(rgb_m, 1.0);
        return;
    }
    float nw = LUMA_OFF(-1, 1), ne = LUMA_OFF(1, 1), sw = LUMA_OFF(-1, -1), se = LUMA_OFF(1, -1);
    // Edge direction: second differences across rows (horizontal edge) and columns (vertical).
    float horz = abs(nw + sw - 2.0 * w) + 2.0 * abs(n + s - 2.0 * m) + abs(ne + se - 2.0 * e);
    float vert = abs(nw + ne - 2.0 * n) + 2.0 * abs(w + e - 2.0 * m) + abs(sw + se - 2.0 * s);
    bool horizontal = horz >= vert;
    // Sub-pixel aliasing: how far the pixel stands from its 3x3 low-pass.
    float lowpass = (2.0 * (n + s + e + w) + (nw + ne + sw + se)) / 12.0;
    float sub = clamp(abs(lowpass - m) / range, 0.0, 1.0);
    sub = (-2.0 * sub + 3.0) * sub * sub;
    float sub_offset = sub * sub * u_subpixel;
    // The side of the edge with the steeper gradient; step half a texel onto the edge.
    float l_pos = horizontal ? n : e, l_neg = horizontal ? s : w;
    float g_pos = abs(l_pos - m), g_neg = abs(l_neg - m);
    bool positive = g_pos >= g_neg;
    float step_len = (horizontal ? texel.y : texel.x) * (positive ? 1.0 : -1.0);
    float pair = 0.5 * (m + (positive ? l_pos : l_neg));
    float gradient = 0.25 * max(g_pos, g_neg);
    vec2 edge = uv + (horizontal ? vec2(0.0, 0.5 * step_len) : vec2(0.5 * step_len, 0.0));
    vec2 along = horizontal ? vec2(texel.x, 0.0) : vec2(0.0, texel.y);
    // Walk both ways along the edge until the pair's mean luma changes by the gradient.
    vec2 p_neg = edge - along * STEP[0], p_pos = edge + along * STEP[0];
    float end_neg = luma_at(p_neg) - pair, end_pos = luma_at(p_pos) - pair;
    bool done_neg = abs(end_neg) >= gradient, done_pos = abs(end_pos) >= gradient;
    for (int i = 1; i < FXAA_STEPS && !(done_neg && done_pos); ++i) {
        if (!done_neg) {
            p_neg -= along * STEP[i];
            end_neg = luma_at(p_neg) - pair;
            done_neg = abs(end_neg) >= gradient;
        }
        if (!done_pos) {
            p_pos += along * STEP[i];
            end_pos = luma_at(p_pos) - pair;
            done_pos = abs(end_pos) >= gradient;
        }
    }
    float d_neg = horizontal ? uv.x - p_neg.x : uv.y - p_neg.y;
    float d_pos = horizontal ? p_pos.x - uv.x : p_pos.y - uv.y;
    // Blend toward the nearer end only when that end is on the far side of the edge from m.
    bool m_below = m - pair < 0.0;
    bool nearer_neg = d_neg < d_pos;
    bool good = ((nearer_neg ? end_neg : end_pos) < 0.0) != m_below;
    float span = d_neg + d_pos; // >= 2 * STEP[0] texels: never zero
    float edge_offset = good ? 0.5 - min(d_neg, d_pos) / span : 0.0;
    float offset = max(edge_offset, sub_offset);
    vec2 q = uv + (horizontal ? vec2(0.0, offset * step_len) : vec2(offset * step_len, 0.0));
    o_color = vec4(textureLod(u_input, q, 0.0).rgb, 1.0);
}
