// Temporal anti-aliasing over the tone-mapped, display-encoded image (Karis, "High Quality
// Temporal Supersampling", SIGGRAPH 2014; Salvi's variance clipping, GDC 2016 / Playdead's
// clip toward the box centre, 2016). Per pixel: the nearest depth of the 3x3 neighbourhood
// gives the reprojection (depth and camera motion, or the host's motion vector where one is
// written); the history sample is clipped to the neighbourhood's YCoCg box and blended with
// the current sample. Samples are decoded to linear display light first and the history holds
// linear values (RGBA16F), so the accumulation is the average a supersampled resolve takes: an
// edge pixel's mean in encoded values would be up to ~50 codes darker.
// Defines: ENCODE_GAMMA (the display encode is pow(x, 1/g); else exact sRGB); DEPTH_REVERSED (reverse-Z: the sky at 0, ndc z = depth); MOTION (u_motion is read);
// HISTORY_CATMULL_ROM (a 5-tap Catmull-Rom history fetch instead of one bilinear one);
// INPUT_UNORM8 (u_current is RGBA8: with the exact sRGB curve each neighbour is decoded by one
// table read per channel instead of a pow, 27 a pixel).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
uniform sampler2D u_current; // this frame, jittered, display-encoded
uniform sampler2D u_history; // the previous output (RGBA16F), bilinear
uniform sampler2D u_depth;   // this frame's depth (compare mode off), clamped to the edge
#ifdef MOTION
uniform sampler2D u_motion;  // rg: uv_prev - uv_curr, a: 1 where written
#endif
uniform mat4 u_reproject;    // previous clip from this frame's (jittered) NDC
uniform vec2 u_jitter_uv;    // this frame's jitter in UV units
uniform float u_feedback;    // the history's weight on a still pixel
uniform float u_moving_feedback; // ... and on one moving 0.5 px a frame or more
uniform float u_reset;       // 1: no usable history
#include "../tonemap/encode.glsl" // display_decode, by the tone mapper's own encode defines
#if defined(INPUT_UNORM8) && !defined(ENCODE_GAMMA)
#include "../tonemap/srgb8_table.glsl"
vec3 decode_input(vec3 c) { return srgb8_to_linear(c); }
#else
vec3 decode_input(vec3 c) { return display_decode(c); }
#endif
in vec2 v_uv;
out vec4 o_color;
#ifndef VARIANCE_GAMMA
#define VARIANCE_GAMMA 1.0
#endif

vec3 to_ycocg(vec3 c) {
    return vec3(dot(c, vec3(0.25, 0.5, 0.25)), dot(c, vec3(0.5, 0.0, -0.5)), dot(c, vec3(-0.25, 0.5, -0.25)));
}
vec3 from_ycocg(vec3 c) {
    return vec3(c.x + c.y - c.z, c.x + c.z, c.x - c.y - c.z);
}

#ifdef DEPTH_REVERSED
bool nearer(float a, float b) { return a > b; }
float ndc_z(float d) { return d; }
#else
bool nearer(float a, float b) { return a < b; }
float ndc_z(float d) { return 2.0 * d - 1.0; }
#endif

#ifdef HISTORY_CATMULL_ROM
// Catmull-Rom in 5 bilinear taps (the corners' weights dropped), as in Jimenez's filmic SMAA.
vec3 history_at(vec2 uv) {
    vec2 size = vec2(textureSize(u_history, 0));
    vec2 p = uv * size;
    vec2 c = floor(p - 0.5) + 0.5;
    vec2 f = p - c;
    vec2 w0 = f * (-0.5 + f * (1.0 - 0.5 * f));
    vec2 w1 = 1.0 + f * f * (-2.5 + 1.5 * f);
    vec2 w2 = f * (0.5 + f * (2.0 - 1.5 * f));
    vec2 w3 = f * f * (-0.5 + 0.5 * f);
    vec2 w12 = w1 + w2;
    vec2 t0 = (c - 1.0) / size, t3 = (c + 2.0) / size, t12 = (c + w2 / w12) / size;
    vec3 s = textureLod(u_history, vec2(t12.x, t0.y), 0.0).rgb * (w12.x * w0.y)
           + textureLod(u_history, vec2(t0.x, t12.y), 0.0).rgb * (w0.x * w12.y)
           + textureLod(u_history, t12, 0.0).rgb * (w12.x * w12.y)
           + textureLod(u_history, vec2(t3.x, t12.y), 0.0).rgb * (w3.x * w12.y)
           + textureLod(u_history, vec2(t12.x, t3.y), 0.0).rgb * (w12.x * w3.y);
    float w = w12.x * w0.y + w0.x * w12.y + w12.x * w12.y + w3.x * w12.y + w12.x * w3.y;
    return max(s / w, vec3(0.0));
}
#else
vec3 history_at(vec2 uv) {
    return textureLod(u_history, uv, 0.0).rgb;
}
#endif

void main() {
    ivec2 size = textureSize(u_current, 0);
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1);
    vec3 lo = vec3(1e9), hi = vec3(-1e9), center = vec3(0.0), m1 = vec3(0.0), m2 = vec3(0.0);
    // The 3x3 depths in four gathers (one per 2x2 quad around p) rather than nine fetches;
    // a gather's texels: x (i0, j1), y (i1, j1), z (i1, j0), w (i0, j0). glfx samples every
    // texture clamped to the edge, as the clamped fetches were.
    vec2 ts = 1.0 / vec2(size);
    vec4 g00 = textureGather(u_depth, vec2(p) * ts);
    vec4 g10 = textureGather(u_depth, vec2(p + ivec2(1, 0)) * ts);
    vec4 g01 = textureGather(u_depth, vec2(p + ivec2(0, 1)) * ts);
    vec4 g11 = textureGather(u_depth, vec2(p + ivec2(1, 1)) * ts);
    float depths[9] = float[9](g00.w, g00.z, g10.z, g00.x, g00.y, g10.y, g01.x, g01.y, g11.y);
    float closest = depths[4];
    ivec2 cp = p;
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            ivec2 q = clamp(p + ivec2(x, y), ivec2(0), size - 1);
            vec3 c = to_ycocg(decode_input(texelFetch(u_current, q, 0).rgb));
            center = (x == 0 && y == 0) ? c : center;
            lo = min(lo, c);
            hi = max(hi, c);
            m1 += c;
            m2 += c * c;
            float d = depths[(y + 1) * 3 + x + 1];
            if (nearer(d, closest)) {
                closest = d;
                cp = q;
            }
        }
    }
    vec2 uv_c = (vec2(cp) + 0.5) / vec2(size);
    vec4 prev = u_reproject * vec4(uv_c * 2.0 - 1.0, ndc_z(closest), 1.0);
    // Unjittered motion: the sample at uv_c shows what uv_c - jitter showed without jitter.
    vec2 motion = prev.w > 1e-6 ? (prev.xy / prev.w * 0.5 + 0.5) - uv_c + u_jitter_uv : vec2(0.0);
#ifdef MOTION
    vec4 m = texelFetch(u_motion, cp, 0);
    motion = m.a > 0.5 ? m.rg : motion;
#endif
    vec2 uv_prev = v_uv + motion;
    bool outside = any(lessThan(uv_prev, vec2(0.0))) || any(greaterThan(uv_prev, vec2(1.0)));
    if (u_reset > 0.5 || outside || any(isnan(uv_prev))) {
        o_color = vec4(max(from_ycocg(center), 0.0), 1.0);
        return;
    }
    vec3 h = to_ycocg(history_at(uv_prev));
    // Clip the history toward the box centre (not a per-channel clamp, which shifts hue).
    // Salvi's variance box (mean ± VARIANCE_GAMMA sigma), inside the min/max box.
    vec3 mean = m1 / 9.0, sigma = sqrt(max(m2 / 9.0 - mean * mean, 0.0));
    lo = max(lo, mean - VARIANCE_GAMMA * sigma);
    hi = min(hi, mean + VARIANCE_GAMMA * sigma);
    vec3 mid = 0.5 * (lo + hi), ext = 0.5 * (hi - lo) + 1e-4;
    vec3 v = h - mid;
    float k = max(max(abs(v.x) / ext.x, abs(v.y) / ext.y), abs(v.z) / ext.z);
    h = k > 1.0 ? mid + v / k : h;
    // Each frame's resample of a moving history blurs it a little; a shorter history under
    // motion keeps that from compounding (most at half a pixel of motion, where bilinear
    // weights are flattest).
    float speed = length(motion * vec2(size));
    float fb = mix(u_feedback, u_moving_feedback, clamp(speed / 0.5, 0.0, 1.0));
    vec3 c = mix(center, h, fb);
    o_color = vec4(clamp(from_ycocg(c), 0.0, 1.0), 1.0); // linear: the copy encodes
}
