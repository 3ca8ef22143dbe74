// Forward physically based lighting: Cook-Torrance GGX, metallic/roughness (Karis 2013).
// Variants (set by glfx_effects::pbr from the material and the scene):
//   HAS_ALBEDO_MAP, HAS_NORMAL_MAP, HAS_ROUGHNESS_MAP, HAS_METALLIC_MAP,
//   HAS_EMISSIVE_MAP, HAS_OCCLUSION_MAP                                  - material maps
//   HAS_UV_TRANSFORM                                                     - maps read at u_uv_transform * uv
//   ALPHA_MASK, ALPHA_BLEND                                              - opacity: discard below the
//                                         cutoff, or blend (the pass draws those groups last)
//   HAS_SUN                                                              - a sun above the horizon
//   NUM_LIGHTS n, LIGHT_BUFFER, LIGHT_CLUSTERS, SPOT_LIGHTS              - point and spot lights
//                                         (lights/lights.glsl; no light: no loop)
//   HAS_SHADOWS (+ the shadow module's defines)                          - sun shadow map
//   UNLIT                                                                - albedo only (no lighting)
//   HAS_AO                                                               - u_ao darkens the ambient term
//   HAS_IBL (+ ibl/ibl.glsl's defines)                                   - the environment replaces
//                                         the constant ambient
//   DISPLAY_OUTPUT (+ the tone mapper's defines)                         - write display-encoded
//                                         colour (tonemap/display.glsl) instead of linear HDR
#include "../common/object.glsl"

uniform mat4 u_view_proj;
uniform mat4 u_view;
uniform vec3 u_camera_pos;

#VERTEX
// The same position as the depth prepass (pbr/depth.glsl), bit for bit, so GL_LEQUAL passes.
invariant gl_Position;
out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
#ifdef HAS_NORMAL_MAP
out vec4 v_tangent;
#endif

void main() {
    mat4 model = object_model();
    vec4 world = model * vec4(a_position, 1.0);
    v_world = world.xyz;
    v_normal = object_normal_matrix() * a_normal;
    v_uv = a_uv;
#ifdef HAS_NORMAL_MAP
    // A mirroring transform flips the bitangent.
    float mirror = determinant(mat3(model)) < 0.0 ? -1.0 : 1.0;
    v_tangent = vec4(mat3(model) * a_tangent.xyz, a_tangent.w * mirror);
#endif
    gl_Position = u_view_proj * world;
}

#FRAGMENT
#include "../common/brdf.glsl"
#include "../common/color.glsl"
#ifdef DISPLAY_OUTPUT
#include "../tonemap/display.glsl"
#endif
#ifdef HAS_SHADOWS
#include "../shadow/shadow_sample.glsl"
#endif
#ifdef HAS_IBL
#if defined(HAS_AO) || defined(HAS_OCCLUSION_MAP)
#define IBL_OCCLUSION
#endif
#include "../ibl/ibl.glsl"
#endif

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
#ifdef HAS_NORMAL_MAP
in vec4 v_tangent;
#endif
out vec4 o_color;

uniform vec3 u_albedo;
uniform float u_roughness;
uniform float u_metallic;
uniform vec3 u_emissive;
uniform vec3 u_ambient;
#ifdef HAS_AO
uniform sampler2D u_ao; // the view's ambient occlusion, the target's size
#endif
uniform sampler2D u_albedo_map;
uniform sampler2D u_normal_map;
uniform sampler2D u_roughness_map;
uniform sampler2D u_metallic_map;
uniform sampler2D u_emissive_map;
uniform sampler2D u_occlusion_map;
uniform float u_occlusion_strength;
uniform float u_opacity;
#ifdef ALPHA_MASK
uniform float u_alpha_cutoff;
#endif
#ifdef HAS_UV_TRANSFORM
uniform mat3 u_uv_transform;
#endif
#ifdef HAS_SUN
uniform vec3 u_sun_to_light;  // unit vector toward the sun
uniform vec3 u_sun_radiance;  // colour * intensity
#endif

// Zero-length vectors (degenerate normals or tangents) fall back instead of giving NaN.
vec3 safe_normalize(vec3 v, vec3 fallback) {
    float l2 = dot(v, v);
    return l2 > 1e-20 ? v * inversesqrt(l2) : fallback;
}

vec3 shading_normal(vec3 v, vec2 uv) {
    vec3 n = safe_normalize(v_normal, v);
#ifdef HAS_NORMAL_MAP
    vec3 t = v_tangent.xyz - n * dot(n, v_tangent.xyz);
    t = safe_normalize(t, abs(n.x) < 0.9 ? normalize(cross(n, vec3(1, 0, 0))) : normalize(cross(n, vec3(0, 1, 0))));
    vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 m = texture(u_normal_map, uv).xyz * 2.0 - 1.0;
    m = safe_normalize(m, vec3(0.0, 0.0, 1.0));
    n = safe_normalize(mat3(t, b, n) * m, n);
#endif
    return n;
}

// Linear HDR (finite, within fp16) for the HDR target, or display-encoded with DISPLAY_OUTPUT.
vec3 output_color(vec3 hdr) {
#ifdef DISPLAY_OUTPUT
    return display_output(sanitize_hdr(hdr));
#else
    return sanitize_hdr(hdr);
#endif
}

vec3 light_contribution(vec3 n, vec3 v, vec3 l, vec3 albedo, float rough, float metal) {
    vec3 h = safe_normalize(v + l, n);
    return brdf_eval(dot(n, v), dot(n, l), dot(n, h), clamp(dot(v, h), 0.0, 1.0), rough, metal, albedo);
}

#if defined(LIGHT_BUFFER) || NUM_LIGHTS > 0
#define HAS_LIGHTS
#include "../lights/lights.glsl"
#endif

void main() {
#ifdef HAS_UV_TRANSFORM
    vec2 uv = (u_uv_transform * vec3(v_uv, 1.0)).xy;
#else
    vec2 uv = v_uv;
#endif
    vec3 albedo = u_albedo;
    float alpha = u_opacity;
    float rough = u_roughness;
    float metal = u_metallic;
#ifdef HAS_ALBEDO_MAP
    vec4 base = texture(u_albedo_map, uv);
    albedo *= base.rgb;
    alpha *= base.a;
#endif
#ifdef ALPHA_MASK
    if (alpha < u_alpha_cutoff) {
        discard;
    }
#endif
#ifdef ALPHA_BLEND
    float out_alpha = clamp(alpha, 0.0, 1.0);
#else
    float out_alpha = 1.0;
#endif
    vec3 emissive = u_emissive;
#ifdef HAS_EMISSIVE_MAP
    emissive *= texture(u_emissive_map, uv).rgb;
#endif
#ifdef UNLIT
    o_color = vec4(output_color(albedo + emissive), out_alpha);
    return;
#endif
    vec3 v = safe_normalize(u_camera_pos - v_world, vec3(0.0, 0.0, 1.0));
    vec3 n = shading_normal(v, uv);
#ifdef HAS_ROUGHNESS_MAP
    rough *= texture(u_roughness_map, uv).r;
#endif
#ifdef HAS_METALLIC_MAP
    metal *= texture(u_metallic_map, uv).r;
#endif
    metal = clamp(metal, 0.0, 1.0);
    float ao = 1.0;
#ifdef HAS_AO
    // Occlusion darkens the ambient term only: never the sun's or a point light's direct term.
    ao = texelFetch(u_ao, ivec2(gl_FragCoord.xy), 0).r;
#endif
#ifdef HAS_OCCLUSION_MAP
    // glTF's occlusion: 1 + strength (map - 1), on the ambient and environment light only.
    ao *= 1.0 + u_occlusion_strength * (texture(u_occlusion_map, uv).r - 1.0);
#endif
#ifdef HAS_IBL
    vec3 ambient = ibl_lighting(n, v, albedo, rough, metal, ao);
#else
    // Ambient: a constant environment, diffuse for dielectrics and F0 tint for metals.
    vec3 ambient = u_ambient * mix(albedo, mix(vec3(0.04), albedo, metal), metal) * ao;
#endif
    vec3 color = ambient + emissive;
#if defined(HAS_SHADOWS) || defined(LIGHT_CLUSTERS)
    float view_depth = -(u_view * vec4(v_world, 1.0)).z;
#else
    float view_depth = 0.0;
#endif
#ifdef HAS_SUN
    float vis = 1.0;
#ifdef HAS_SHADOWS
    vis = shadow_visibility(v_world, safe_normalize(v_normal, n), view_depth);
#endif
    color += vis * u_sun_radiance * light_contribution(n, v, u_sun_to_light, albedo, rough, metal);
#endif
#ifdef HAS_LIGHTS
    color += punctual_lighting(v_world, n, v, albedo, rough, metal, view_depth);
#endif
    o_color = vec4(output_color(color), out_alpha);
}
