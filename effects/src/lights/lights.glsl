// Point and spot lights in one form (lights/mod.rs packs them), three vec4s per light:
//   a = (position, 1 / range; 0 when unbounded; negated when the light casts shadows)
//   b = (colour * intensity, c)           c = 1: Karis' smooth falloff, 0: KHR's inverse square
//   s = (axis * cone scale, cone offset)  read only with SPOT_LIGHTS
// attenuation = saturate(1 - (d / range)^4)^2 / max(d^2 + c, MIN_DISTANCE^2)
//             * saturate(dot(-l, s.xyz) + s.w)^2                    (KHR_lights_punctual)
// Variants (set by glfx_effects::pbr from glfx_effects::lights):
//   NUM_LIGHTS n     - n lights in uniforms, every pixel loops over all of them (0: no loop)
//   LIGHT_BUFFER     - u_light_count lights in a storage buffer (binding 1)
//   LIGHT_CLUSTERS   - with LIGHT_BUFFER: a pixel loops over its cluster's list (binding 2)
//   SPOT_LIGHTS      - the cone term (off when no light is a spot)
//   LIGHT_SHADOWS    - spot and point shadows (light_shadows/light_shadows.glsl)
// Needs light_contribution(n, v, l, albedo, rough, metal) defined before the include.

#ifndef NUM_LIGHTS
#define NUM_LIGHTS 0
#endif

// MIN_DISTANCE = 0.01 m (glfx_core::punctual::MIN_DISTANCE), squared.
#define LIGHT_MIN_DISTANCE2 1e-4

#if defined(LIGHT_BUFFER)
layout(std430, binding = 1) readonly buffer LightList {
    vec4 u_lights[];
};
#elif NUM_LIGHTS > 0
uniform vec4 u_lights[3 * NUM_LIGHTS];
#endif
#ifdef LIGHT_SHADOWS
#include "../light_shadows/light_shadows.glsl"
#endif
#if defined(LIGHT_CLUSTERS)
// Per cluster (offset, count) into the same array, then the lists (lights/clusters.rs).
layout(std430, binding = 2) readonly buffer LightClusters {
    uint u_clusters[];
};
uniform ivec3 u_cluster_dims;  // tiles across, tiles down, depth slices
uniform vec3 u_cluster_params; // tile edge in pixels, slice = ln(depth) * y + z
#elif defined(LIGHT_BUFFER)
uniform int u_light_count;
#endif

vec3 punctual_light(int i, vec3 p, vec3 n, vec3 v, vec3 albedo, float rough, float metal) {
    vec4 a = u_lights[3 * i];
    vec4 b = u_lights[3 * i + 1];
    vec3 d = a.xyz - p;
    float d2 = dot(d, d);
    vec3 l = d2 > 1e-20 ? d * inversesqrt(d2) : n;
    float r2 = d2 * a.w * a.w;
    float w = clamp(1.0 - r2 * r2, 0.0, 1.0);
    float att = w * w / max(d2 + b.w, LIGHT_MIN_DISTANCE2);
#ifdef SPOT_LIGHTS
    vec4 s = u_lights[3 * i + 2];
    float t = clamp(dot(-l, s.xyz) + s.w, 0.0, 1.0);
    att *= t * t;
#endif
#ifdef LIGHT_SHADOWS
    if (att > 0.0 && a.w < 0.0) {
        att *= light_shadow(i, a.xyz, p, n, l, sqrt(d2));
    }
#endif
    return att * b.rgb * light_contribution(n, v, l, albedo, rough, metal);
}

// The sum of every point and spot light's reflected radiance at p (view depth view_depth).
vec3 punctual_lighting(vec3 p, vec3 n, vec3 v, vec3 albedo, float rough, float metal, float view_depth) {
    vec3 sum = vec3(0.0);
#if defined(LIGHT_CLUSTERS)
    ivec2 tile = min(ivec2(gl_FragCoord.xy / u_cluster_params.x), u_cluster_dims.xy - 1);
    float s = floor(log(max(view_depth, 1e-6)) * u_cluster_params.y + u_cluster_params.z);
    int slice = clamp(int(s), 0, u_cluster_dims.z - 1);
    int c = (slice * u_cluster_dims.y + tile.y) * u_cluster_dims.x + tile.x;
    uint offset = u_clusters[2 * c];
    uint count = u_clusters[2 * c + 1];
    for (uint k = 0u; k < count; ++k) {
        sum += punctual_light(int(u_clusters[offset + k]), p, n, v, albedo, rough, metal);
    }
#elif defined(LIGHT_BUFFER)
    for (int i = 0; i < u_light_count; ++i) {
        sum += punctual_light(i, p, n, v, albedo, rough, metal);
    }
#else
    for (int i = 0; i < NUM_LIGHTS; ++i) {
        sum += punctual_light(i, p, n, v, albedo, rough, metal);
    }
#endif
    return sum;
}
