// Mip-chain mode: the 13-tap downsample (Jimenez 2014). Target pixel centres lie on source texel
// corners; taps a b c / d e f / g h i sit at ±2 texels, j k / l m at ±1, each a 2x2 average.
// Boxes: j k l m weighs 0.5, (a b d e) (b c e f) (d e g h) (e f h i) 0.125 each.
// FIRST (input -> mip 0, FIRST_STRIDE 2 or 4 input texels per mip texel): the 6x6 texels are
// gathered unfiltered, each sanitized and thresholded before any averaging, so a NaN or Inf
// texel cannot reach a filter; KARIS weights each box by
// 1 / (1 + luma) and renormalises. Later mips use bilinear taps.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "common.glsl"
uniform sampler2D u_source;
uniform vec2 u_target_texel;
out vec4 o_color;

#ifdef FIRST
vec3 g_texels[36];

// Nine gathers a channel: the 2x2 whose lower-left texel is o comes back as (o + (0, 1),
// o + (1, 1), o + (1, 0), o). The pass binds a nearest, clamp-to-edge sampler, so an edge texel
// repeats as a clamped texelFetch would.
void load_texels() {
    vec2 ts = 1.0 / vec2(textureSize(u_source, 0));
    // The target texel's centre: the source corner FIRST_STRIDE * x + FIRST_STRIDE / 2.
    ivec2 base = ivec2(gl_FragCoord.xy) * FIRST_STRIDE + FIRST_STRIDE / 2;
    for (int b = 0; b < 3; ++b) {
        for (int a = 0; a < 3; ++a) {
            vec2 corner = vec2(base + ivec2(2 * a - 2, 2 * b - 2)) * ts;
            vec4 r = textureGather(u_source, corner, 0);
            vec4 g = textureGather(u_source, corner, 1);
            vec4 bl = textureGather(u_source, corner, 2);
            int k = 12 * b + 2 * a;
            g_texels[k] = bloom_prefilter(vec3(r.w, g.w, bl.w));
            g_texels[k + 1] = bloom_prefilter(vec3(r.z, g.z, bl.z));
            g_texels[k + 6] = bloom_prefilter(vec3(r.x, g.x, bl.x));
            g_texels[k + 7] = bloom_prefilter(vec3(r.y, g.y, bl.y));
        }
    }
}

// The 2x2 average around the corner at offset (ox, oy) from the centre corner.
vec3 tap(int ox, int oy) {
    int i = ox + 2;
    int j = oy + 2;
    return 0.25 * (g_texels[j * 6 + i] + g_texels[j * 6 + i + 1] + g_texels[(j + 1) * 6 + i] + g_texels[(j + 1) * 6 + i + 1]);
}
#else
vec3 tap(int ox, int oy) {
    vec2 texel = 1.0 / vec2(textureSize(u_source, 0));
    vec2 uv = gl_FragCoord.xy * u_target_texel;
    return textureLod(u_source, uv + vec2(ox, oy) * texel, 0.0).rgb;
}
#endif

vec3 downsample() {
    vec3 a = tap(-2, 2), b = tap(0, 2), c = tap(2, 2);
    vec3 d = tap(-2, 0), e = tap(0, 0), f = tap(2, 0);
    vec3 g = tap(-2, -2), h = tap(0, -2), k = tap(2, -2);
    vec3 j = tap(-1, 1), l = tap(1, 1), m = tap(-1, -1), n = tap(1, -1);
    vec3 boxes[5] = vec3[5]((j + l + m + n) * 0.25, (a + b + d + e) * 0.25, (b + c + e + f) * 0.25,
                            (d + e + g + h) * 0.25, (e + f + h + k) * 0.25);
    float weights[5] = float[5](0.5, 0.125, 0.125, 0.125, 0.125);
    vec3 sum = vec3(0.0);
    float wsum = 0.0;
    for (int i = 0; i < 5; ++i) {
        float w = weights[i];
#ifdef KARIS
        w *= 1.0 / (1.0 + luminance(boxes[i]));
#endif
        sum += w * boxes[i];
        wsum += w;
    }
    return sum / wsum;
}

void main() {
#ifdef FIRST
    load_texels();
#endif
    o_color = vec4(min(downsample(), vec3(FP16_MAX)), 1.0);
}
