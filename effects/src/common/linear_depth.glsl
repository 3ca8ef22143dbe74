// A scene depth value as linear view depth (distance along -z). NDC z is 2d - 1 (GL's default)
// or, with DEPTH_REVERSED (reverse-Z with ZERO_TO_ONE), d itself; linear = p32 / (z_ndc + p22).
// The sky (d at the far value) and anything beyond u_far_cap are u_far_cap, which no occluder
// test can reach.
#pragma once
uniform float u_p22, u_p32;
uniform float u_far_cap;

float linear_depth(float d) {
#if defined(DEPTH_REVERSED)
    bool sky = d <= 0.0;
    float z_ndc = d;
#else
    bool sky = d >= 1.0;
    float z_ndc = 2.0 * d - 1.0;
#endif
    float z = u_p32 / (z_ndc + u_p22);
    // NaN, negative (behind the eye) or beyond the cap: as far as the sky.
    return (sky || !(z > 0.0) || z > u_far_cap) ? u_far_cap : z;
}
