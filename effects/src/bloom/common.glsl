// Bloom helpers: the NaN/Inf guard and the soft-knee bright curve (see kernels.rs).
#include "../common/color.glsl"

// NaN -> 0 by a bit test (a compiler may fold `x != x`), then clamp to [0, hi] (+Inf -> hi).
vec3 bloom_sanitize(vec3 c, float hi) {
    uvec3 mag = floatBitsToUint(c) & uvec3(0x7fffffffu);
    c = mix(c, vec3(0.0), greaterThan(mag, uvec3(0x7f800000u)));
    return clamp(c, vec3(0.0), vec3(hi));
}

#ifdef THRESHOLD
// (t, t - k, 2k, 0.25 / (k + 1e-5)), k = t * soft_knee.
uniform vec4 u_threshold;

// Quadratic soft knee on the max channel (Unity, Bevy); scales the colour, keeping its hue.
vec3 bloom_soft_threshold(vec3 c) {
    float b = max(c.r, max(c.g, c.b));
    float soft = clamp(b - u_threshold.y, 0.0, u_threshold.z);
    soft = soft * soft * u_threshold.w;
    float response = max(max(b - u_threshold.x, soft), 0.0);
    return c * (response / max(b, 1e-5));
}
#endif

uniform float u_highlight;

// What every input texel goes through before any filtering.
vec3 bloom_prefilter(vec3 c) {
    c = bloom_sanitize(c, u_highlight);
#ifdef THRESHOLD
    c = bloom_soft_threshold(c);
#endif
    return c;
}
