// Cook-Torrance with GGX D, height-correlated Smith visibility and Schlick Fresnel
// (Karis 2013, "Real Shading in Unreal Engine 4"; Heitz 2014; Filament's "Physically Based
// Rendering in Filament"). Mirrors glfx_core::brdf on the CPU, which the render tests compare.
const float PI = 3.14159265358979;
// Perceptual roughness floor: a = r^2 must keep D's peak 1/(pi a^2) finite in fp16 math.
const float MIN_PERCEPTUAL_ROUGHNESS = 0.045;
const float MIN_N_DOT_V = 1e-4;

float d_ggx(float n_dot_h, float a) {
    float a2 = a * a;
    // (n·h)²(a² − 1) + 1 rewritten as (1 − n·h)(1 + n·h) + (n·h)² a²: the naive form cancels
    // near the peak at low roughness (in fp32: 0.59% error at r = 0.045, up to 1.5% just above
    // that floor, e.g. r = 0.0453); this one is exact at n·h = 1.
    float f = (1.0 - n_dot_h) * (1.0 + n_dot_h) + n_dot_h * n_dot_h * a2;
    return a2 / (PI * f * f);
}

float v_smith_ggx_correlated(float n_dot_v, float n_dot_l, float a) {
    float a2 = a * a;
    float gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    float gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-7);
}

vec3 f_schlick(vec3 f0, float v_dot_h) {
    float x = clamp(1.0 - v_dot_h, 0.0, 1.0); // a negative base would give NaN in pow
    float x2 = x * x;
    return f0 + (1.0 - f0) * (x2 * x2 * x);
}

// Outgoing radiance factor for a unit light: (diffuse + specular) * NdotL.
vec3 brdf_eval(float n_dot_v, float n_dot_l, float n_dot_h, float v_dot_h,
               float perceptual_roughness, float metallic, vec3 albedo) {
    if (n_dot_l <= 0.0) {
        return vec3(0.0);
    }
    n_dot_v = max(n_dot_v, MIN_N_DOT_V);
    n_dot_l = min(n_dot_l, 1.0);
    n_dot_h = clamp(n_dot_h, 0.0, 1.0);
    float r = clamp(perceptual_roughness, MIN_PERCEPTUAL_ROUGHNESS, 1.0);
    float a = r * r;
    vec3 f0 = mix(vec3(0.04), albedo, metallic);
    vec3 F = f_schlick(f0, v_dot_h);
    vec3 spec = d_ggx(n_dot_h, a) * v_smith_ggx_correlated(n_dot_v, n_dot_l, a) * F;
    vec3 diff = (1.0 - F) * (1.0 - metallic) * albedo / PI;
    return (diff + spec) * n_dot_l;
}
