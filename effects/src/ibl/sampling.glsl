// Hammersley points and importance sampling, the formulas of glfx_effects::ibl::math.
const float IBL_PI = 3.14159265358979;
const float LOD_BIAS = -0.5; // glfx_effects::ibl::math::LOD_BIAS

vec2 hammersley(uint i, uint n) {
    return vec2(float(i) / float(n), float(bitfieldReverse(i)) * 2.3283064365386963e-10);
}

// A GGX half vector around +Z (pdf over half vectors D(h) n.h).
vec3 sample_ggx(vec2 u, float a) {
    float phi = 2.0 * IBL_PI * u.x;
    float cos2 = clamp((1.0 - u.y) / (1.0 + (a * a - 1.0) * u.y), 0.0, 1.0);
    float s = sqrt(1.0 - cos2);
    return vec3(s * cos(phi), s * sin(phi), sqrt(cos2));
}

// A cosine-distributed direction around +Z (pdf cos / pi).
vec3 sample_cosine(vec2 u) {
    float phi = 2.0 * IBL_PI * u.x;
    float r = sqrt(u.y);
    return vec3(r * cos(phi), r * sin(phi), sqrt(max(1.0 - u.y, 0.0)));
}

// A frame whose Z is n.
mat3 frame_around(vec3 n) {
    vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 t = normalize(cross(up, n));
    return mat3(t, cross(n, t), n);
}

// The source level for one of `samples` directions of density `pdf` from a cube of `size`²
// faces: 0.5 log2(omega_s / omega_p) + LOD_BIAS (Colbert and Krivanek, GPU Gems 3 ch. 20, whose
// bias is +1). Measured against Monte Carlo truth (docs/effects/ibl.md): +1 blurs a bright
// source into the tails of the lobe (the prefiltered error doubles); -0.5 halves it against +1
// at every preset, and -1 is no better at 16 samples.
float source_lod(float pdf, float samples, float size) {
    float omega_s = 1.0 / (samples * max(pdf, 1e-8));
    float omega_p = 4.0 * IBL_PI / (6.0 * size * size);
    return max(0.5 * log2(omega_s / omega_p) + LOD_BIAS, 0.0);
}
