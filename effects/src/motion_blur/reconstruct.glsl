// Motion blur, pass 4 (motion_blur/mod.rs): McGuire et al.'s reconstruction, with weights that
// are shares of the shutter. Each pixel X gathers up to SAMPLES pixels Y (at most two a pixel)
// along its neighbourhood's longest blur vector v_N, at t = mix(-1, 1, (i + j + 1) / (n + 1))
// with a per-pixel jitter j. A point whose blur reaches l pixels either side spends 1 / (2 l) of
// the exposure on each pixel of its sweep; Y weighs by its own sweep reaching X when it is in
// front (a soft depth comparison), by X's sweep uncovering it when behind, by the mean of the two
// when level, times the pixels it stands for (2 |v_N| / n); X itself by its own share. So a moving
// object blurs over a still background, and a still object in front of a moving one keeps its
// value. A neighbourhood moving less than half a pixel is copied. NaN becomes 0 and values clamp
// to the fp16 maximum. Defines: SAMPLES, TILE; COPY (a still frame: the colour alone, sanitised).
#if defined(COPY)
#define SAMPLES 1
#define TILE 1
#endif
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
out vec4 o_color;
uniform sampler2D u_color;     // linear HDR
uniform sampler2D u_velocity;  // pass 1: rg blur vector (pixels), b linear depth
uniform sampler2D u_neighbor;  // pass 3: rg the neighbourhood's longest blur vector

// The share of the nearer depth over which two depths blend from "in front" to "behind".
const float SOFT_DEPTH = 0.05;

// 1 when depth a is in front of depth b, 0 when behind, soft in between.
float in_front(float a, float b) {
    return clamp(1.0 - (a - b) / (SOFT_DEPTH * max(min(a, b), 1e-3)), 0.0, 1.0);
}
// The share of the shutter a point whose blur reaches len pixels either side spends on a pixel
// dist away: 1 / (2 len) within its sweep, with a one-pixel soft edge.
float sweep(float dist, float len) { return clamp(len - dist + 0.5, 0.0, 1.0) / (2.0 * len); }

// Jimenez's interleaved gradient noise, in [0, 1).
float jitter(vec2 p) { return fract(52.9829189 * fract(dot(p, vec2(0.06711056, 0.00583715)))); }

void main() {
    ivec2 size = textureSize(u_color, 0), last = size - 1;
    ivec2 p = clamp(ivec2(gl_FragCoord.xy), ivec2(0), last);
    vec4 cx = texelFetch(u_color, p, 0);
#if defined(COPY)
    vec2 vn = vec2(0.0);
#else
    vec2 vn = texelFetch(u_neighbor, p / TILE, 0).rg;
#endif
    if (dot(vn, vn) <= 0.25) {
        o_color = vec4(sanitize_hdr(cx.rgb), cx.a);
        return;
    }
    vec4 x = texelFetch(u_velocity, p, 0);
    float lx = max(length(x.rg), 0.5);
    // X's own pixel: the share of the shutter its surface stays on it.
    float weight = sweep(0.0, lx);
    vec3 sum = sanitize_hdr(cx.rgb) * weight;
    float j = jitter(vec2(p)) - 0.5;
    // At most two samples a pixel along the neighbourhood's motion (more only repeat pixels);
    // each stands for the pixels between it and the next.
    int n = min(SAMPLES, int(ceil(4.0 * length(vn))) + 1);
    float per_sample = 2.0 * length(vn) / float(n);
    for (int i = 0; i < n; ++i) {
        float t = mix(-1.0, 1.0, (float(i) + j + 1.0) / float(n + 1));
        ivec2 q = clamp(p + ivec2(round(vn * t)), ivec2(0), last);
        float dist = length(vec2(q - p));
        vec4 y = texelFetch(u_velocity, q, 0);
        float ly = max(length(y.rg), 0.5);
        float f = in_front(y.b, x.b), b = in_front(x.b, y.b);
        // In front: Y's sweep covers X. Behind: seen where X's own sweep uncovers it. Level:
        // the mean of the two.
        float a = f * (1.0 - b) * sweep(dist, ly) + b * (1.0 - f) * sweep(dist, lx)
                + f * b * 0.5 * (sweep(dist, ly) + sweep(dist, lx));
        a *= per_sample;
        sum += a * sanitize_hdr(texelFetch(u_color, q, 0).rgb);
        weight += a;
    }
    o_color = vec4(sanitize_hdr(sum / weight), cx.a);
}
