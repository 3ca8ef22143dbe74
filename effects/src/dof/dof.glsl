// Depth of field (dof/mod.rs): one gather of DOF_TAPS texels on an equal-area spiral over a
// disc of u_max_radius pixels, split into a far field (level with the pixel or behind it,
// blurred onto it by at most the pixel's own circle) and a near field (in front, spread by its
// own circle, with the share of its disc each tap stands for as coverage); the near field over
// the far one by that coverage. Defines: DOF_TAPS, DOF_TAP_LIST (vec2[] on the unit disc),
// DEPTH_REVERSED (reverse-Z, see ao/linear_depth.glsl).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
#include "../ao/linear_depth.glsl"
uniform sampler2D u_color;    // linear HDR
uniform sampler2D u_depth;    // the scene depth, raw (nearest, no comparison)
uniform float u_coc_scale;    // the circle's diameter in pixels per unit of (1/s - 1/d)
uniform float u_inv_focus;    // 1/s
uniform float u_max_radius;   // pixels
in vec2 v_uv;
out vec4 o_color;

const vec2 TAP[DOF_TAPS] = DOF_TAP_LIST;
const float PI = 3.14159265;

// The circle of confusion's radius in pixels at linear depth d, up to the gather's disc.
float coc_radius(float d) {
    return min(abs(0.5 * u_coc_scale * (u_inv_focus - 1.0 / d)), u_max_radius);
}

// How much of a pixel at distance rho a disc of radius r covers (a one-pixel soft edge).
float covers(float r, float rho) {
    return clamp(r - rho + 0.5, 0.0, 1.0);
}

void main() {
    ivec2 size = textureSize(u_color, 0), last = size - 1;
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), last);
    vec4 c0 = texelFetch(u_color, p, 0);
    float d0 = linear_depth(texelFetch(u_depth, p, 0).r);
    float r0 = coc_radius(d0);
    vec3 far = sanitize_hdr(c0.rgb), near = vec3(0.0);
    float far_w = 1.0, near_w = 0.0;
    // The share of the gather's disc one tap stands for.
    float tap_area = PI * u_max_radius * u_max_radius / float(DOF_TAPS);
    for (int i = 0; i < DOF_TAPS; ++i) {
        ivec2 o = ivec2(round(TAP[i] * u_max_radius));
        if (o == ivec2(0)) {
            continue; // the pixel itself is in the far field already
        }
        float rho = length(vec2(o));
        ivec2 q = clamp(p + o, ivec2(0), last);
        vec3 c = sanitize_hdr(texelFetch(u_color, q, 0).rgb);
        float d = linear_depth(texelFetch(u_depth, q, 0).r);
        float r = coc_radius(d);
        if (d < 0.98 * d0) {
            float w = covers(r, rho) * min(tap_area / (PI * max(r * r, 0.25)), 1.0);
            near += w * c;
            near_w += w;
        } else {
            float w = covers(min(r, r0), rho);
            far += w * c;
            far_w += w;
        }
    }
    float alpha = min(near_w, 1.0);
    vec3 near_c = near_w > 0.0 ? near / near_w : vec3(0.0);
    vec3 result = mix(far / far_w, near_c, alpha);
    o_color = vec4(min(result, vec3(FP16_MAX)), isnan(c0.a) ? 1.0 : clamp(c0.a, 0.0, 1.0));
}
