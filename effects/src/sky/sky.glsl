// The sky: a horizon-to-zenith gradient, the sun's glow and its disc (glfx_effects::sky::radiance
// on the CPU), drawn where the lit pass left the far plane (depth test LEQUAL at depth 1). HDR,
// linear; with DISPLAY_OUTPUT tone-mapped and encoded (a frame with no post effect).
// Variants: NO_SUN_DISC (the baked environment: the sun light is the disc), ENVIRONMENT_MAP (a
// skybox: u_env's radiance instead of the gradient and sun).
#VERTEX
uniform mat4 u_inv_view_proj;
// The view ray (far point - near point): on the near and far planes clip w is constant, so the
// world points are affine in NDC and the ray interpolates exactly; the fragment normalises it.
out vec3 v_ray;
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0;
    vec4 a = u_inv_view_proj * vec4(p, -1.0, 1.0);
    vec4 b = u_inv_view_proj * vec4(p, 1.0, 1.0);
    v_ray = b.xyz / b.w - a.xyz / a.w;
    gl_Position = vec4(p, 1.0, 1.0); // on the far plane
}

#FRAGMENT
#include "../common/color.glsl"
#ifdef DISPLAY_OUTPUT
#include "../tonemap/display.glsl"
#endif
in vec3 v_ray;
out vec4 o_color;
uniform vec3 u_to_sun;        // unit vector toward the sun
uniform vec3 u_sun_radiance;  // colour * intensity
uniform float u_twilight;     // the gradient's scale at dusk (glfx_effects::sky::twilight)
uniform float u_sun_cos;      // cos of the disc's angular radius

#ifdef ENVIRONMENT_MAP
uniform samplerCube u_env;
uniform float u_env_intensity;
#endif

vec3 sky_radiance(vec3 dir) {
    float up = clamp(dir.y, 0.0, 1.0);
    vec3 zenith = vec3(0.16, 0.3, 0.65);
    vec3 horizon = vec3(0.65, 0.72, 0.85);
    vec3 sky = mix(horizon, zenith, sqrt(up));
    if (dir.y < 0.0) {
        sky = mix(horizon, vec3(0.2, 0.2, 0.22), clamp(-dir.y * 4.0, 0.0, 1.0));
    }
    sky *= u_twilight;
    float c = dot(dir, u_to_sun);
    // c^64 and c^1024 by squaring (no pow: two log2/exp2 pairs per pixel on a CPU rasteriser).
    float c64 = clamp(c, 0.0, 1.0);
    for (int i = 0; i < 6; ++i) {
        c64 *= c64;
    }
    float c1024 = c64;
    for (int i = 0; i < 4; ++i) {
        c1024 *= c1024;
    }
    float glow = c64 * 0.6 + c1024 * 4.0;
    vec3 color = sky + u_sun_radiance * glow * 0.25;
#ifndef NO_SUN_DISC
    if (c > u_sun_cos) {
        color += u_sun_radiance * 40.0;
    }
#endif
    return color;
}

void main() {
    float l = length(v_ray);
    vec3 dir = l > 0.0 ? v_ray / l : vec3(0.0, 1.0, 0.0);
#ifdef ENVIRONMENT_MAP
    vec3 color = textureLod(u_env, dir, 0.0).rgb * u_env_intensity;
#else
    vec3 color = sky_radiance(dir);
#endif
#ifdef DISPLAY_OUTPUT
    o_color = vec4(display_output(sanitize_hdr(color)), 1.0);
#else
    o_color = vec4(sanitize_hdr(color), 1.0);
#endif
}
