// The composite into the output. Additive (Gaussian mode): input + strength * bloom.
// MIX (mip-chain mode, energy conserving): mix(input, bloom, strength). The input texel is read
// exactly and sanitized; the reduced-resolution bloom is sampled bilinearly.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "common.glsl"
uniform sampler2D u_input;
uniform sampler2D u_bloom;
uniform float u_strength;
out vec4 o_color;

void main() {
    ivec2 size = textureSize(u_input, 0);
    vec4 src = texelFetch(u_input, min(ivec2(gl_FragCoord.xy), size - 1), 0);
    vec3 hdr = bloom_sanitize(src.rgb, FP16_MAX);
    vec3 bloom = textureLod(u_bloom, gl_FragCoord.xy / vec2(size), 0.0).rgb;
#ifdef MIX
    vec3 c = mix(hdr, bloom, u_strength);
#else
    vec3 c = hdr + u_strength * bloom;
#endif
    float alpha = bloom_sanitize(vec3(src.a), FP16_MAX).x;
    o_color = vec4(clamp(c, vec3(0.0), vec3(FP16_MAX)), alpha);
}
