// Lateral chromatic aberration (chromatic_aberration/mod.rs) on linear HDR: red read from
// c + (q - c)/(1 + k), blue from c + (q - c)/(1 - k), green at the pixel; each channel's 2x2
// texels gathered and sanitised (NaN to 0, clamped to the fp16 maximum), then filtered
// bilinearly.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
uniform sampler2D u_input; // linear HDR, of the output's size; nearest, clamp to edge
uniform float u_k;         // the relative magnification difference, in [0, 0.5]
in vec2 v_uv;
out vec4 o_color;

vec4 sanitize4(vec4 v) {
    return clamp(mix(v, vec4(0.0), isnan(v)), vec4(0.0), vec4(FP16_MAX));
}

// The 2x2 texels around `pos` (in texels) and their bilinear weights: the gather is taken at the
// footprint's shared corner, so that the texels it returns are the ones the weights are for
// whatever the rounding of `pos`. Gather order: (i0 j1, i1 j1, i1 j0, i0 j0).
struct Footprint {
    vec2 corner; // uv of the footprint's centre
    vec2 f;      // the weights of the second column and row
};
Footprint footprint(vec2 pos, vec2 size) {
    vec2 st = pos - 0.5;
    vec2 i0 = floor(st);
    return Footprint((i0 + 1.0) / size, st - i0);
}
float bilinear(vec4 g, vec2 f) {
    return mix(mix(g.w, g.z, f.x), mix(g.x, g.y, f.x), f.y);
}

void main() {
    ivec2 isize = textureSize(u_input, 0);
    vec2 size = vec2(isize);
    // This pixel's centre in texels, exact (v_uv is interpolated and not), and the image's.
    vec2 q = floor(v_uv * size) + 0.5;
    vec2 c = 0.5 * size;
    Footprint fr = footprint(c + (q - c) / (1.0 + u_k), size);
    Footprint fb = footprint(c + (q - c) / (1.0 - u_k), size);
    float r = bilinear(sanitize4(textureGather(u_input, fr.corner, 0)), fr.f);
    float b = bilinear(sanitize4(textureGather(u_input, fb.corner, 2)), fb.f);
    vec4 t = texelFetch(u_input, clamp(ivec2(q), ivec2(0), isize - 1), 0);
    float g = sanitize_hdr(t.rgb).g;
    o_color = vec4(r, g, b, isnan(t.a) ? 1.0 : clamp(t.a, 0.0, 1.0));
}
