// Image-based lighting for the lit pass (split sum, Karis 2013; Filament's evaluateIBL): the
// environment's diffuse and specular light for a surface, from glfx_effects::ibl::Ibl's maps.
// Variants:
//   IBL_SH             diffuse from 9 SH coefficients (else the irradiance cube)
//   IBL_DFG_LUT        DFG from the LUT (else Karis' analytic fit)
//   IBL_MULTI_SCATTER  multi-scatter energy compensation (Fdez-Aguera 2019)
//   IBL_OCCLUSION      ibl_lighting's ao argument applies (the includer defines it)
uniform samplerCube u_ibl_specular;
uniform float u_ibl_max_lod;    // the specular cube's last level: roughness 1
uniform float u_ibl_intensity;
#ifdef IBL_SH
uniform vec3 u_ibl_sh[9];       // E(n)/pi = sum c_i Y_i(n)
#else
uniform samplerCube u_ibl_irradiance;
#endif
#ifdef IBL_DFG_LUT
uniform sampler2D u_ibl_dfg;    // (A, B) by (n.v, perceptual roughness)
#endif

// E(n)/pi: the Lambertian outgoing radiance for albedo 1.
vec3 ibl_diffuse(vec3 n) {
#ifdef IBL_SH
    vec3 e = u_ibl_sh[0] * 0.282095
        + u_ibl_sh[1] * (0.488603 * n.y) + u_ibl_sh[2] * (0.488603 * n.z) + u_ibl_sh[3] * (0.488603 * n.x)
        + u_ibl_sh[4] * (1.092548 * n.x * n.y) + u_ibl_sh[5] * (1.092548 * n.y * n.z)
        + u_ibl_sh[6] * (0.315392 * (3.0 * n.z * n.z - 1.0)) + u_ibl_sh[7] * (1.092548 * n.x * n.z)
        + u_ibl_sh[8] * (0.546274 * (n.x * n.x - n.y * n.y));
    return clamp(e, vec3(0.0), vec3(65504.0)); // ringing can dip below 0 and round above fp16
#else
    return textureLod(u_ibl_irradiance, n, 0.0).rgb;
#endif
}

// The prefiltered radiance around r for perceptual roughness `rough`.
vec3 ibl_prefiltered(vec3 r, float rough) {
    return textureLod(u_ibl_specular, r, rough * u_ibl_max_lod).rgb;
}

// Karis' (A, B): the specular lobe's directional albedo is F0 A + B.
vec2 ibl_dfg(float n_dot_v, float rough) {
#ifdef IBL_DFG_LUT
    return texture(u_ibl_dfg, vec2(n_dot_v, rough)).rg;
#else
    const vec4 c0 = vec4(-1.0, -0.0275, -0.572, 0.022);
    const vec4 c1 = vec4(1.0, 0.0425, 1.04, -0.04);
    vec4 r = rough * c0 + c1;
    float a004 = min(r.x * r.x, exp2(-9.28 * n_dot_v)) * r.x + r.y;
    return vec2(-1.04, 1.04) * a004 + r.zw;
#endif
}

// Specular occlusion from AO (Lagarde and de Rousiers 2014, eq. 12).
float ibl_specular_occlusion(float n_dot_v, float ao, float rough) {
    return clamp(pow(n_dot_v + ao, exp2(-16.0 * rough - 1.0)) - 1.0 + ao, 0.0, 1.0);
}

// The environment's outgoing radiance toward v: diffuse (1 - E) albedo (1 - metallic) E(n)/pi
// (times ao with IBL_OCCLUSION), and specular E prefiltered(r) times the energy compensation (and
// with IBL_OCCLUSION the specular occlusion), with E = F0 A + B.
vec3 ibl_lighting(vec3 n, vec3 v, vec3 albedo, float perceptual_roughness, float metallic, float ao) {
    float nv = clamp(dot(n, v), 1e-4, 1.0);
    float rough = clamp(perceptual_roughness, 0.045, 1.0);
    vec3 f0 = mix(vec3(0.04), albedo, metallic);
    vec2 ab = ibl_dfg(nv, rough);
    vec3 e = f0 * ab.x + ab.y;
    vec3 spec = e * ibl_prefiltered(reflect(-v, n), rough);
#ifdef IBL_MULTI_SCATTER
    spec *= 1.0 + f0 * (1.0 / max(ab.x + ab.y, 1e-4) - 1.0);
#endif
    vec3 diffuse = (1.0 - e) * (1.0 - metallic) * albedo * ibl_diffuse(n);
#ifdef IBL_OCCLUSION
    spec *= ibl_specular_occlusion(nv, ao, rough);
    diffuse *= ao;
#endif
    // Within fp16 for a host that writes it straight to an RGBA16F target.
    return min((diffuse + spec) * u_ibl_intensity, vec3(65504.0));
}
