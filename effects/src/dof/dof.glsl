// Depth of field (dof/mod.rs), two passes by define:
// - PACK: the colour, sanitised, and the linear depth in alpha, into RGBA16F, so that each tap
//   of the gather is one texel with nothing to convert;
// - else the gather: DOF_TAPS texels on an equal-area spiral over a disc of u_max_radius
//   pixels, split into a far field (level with the pixel or behind it, blurred onto it by at
//   most the pixel's own circle) and a near field (in front, spread by its own circle, with the
//   share of its disc each tap stands for as coverage); the near field over the far one by that
//   coverage. The input's alpha comes through from u_alpha.
// Defines: DOF_TAPS, DOF_TAP_LIST (vec2[] on the unit disc), DEPTH_REVERSED (reverse-Z, see
// common/linear_depth.glsl; the pack pass).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../common/color.glsl"
in vec2 v_uv;
out vec4 o_color;
#if defined(PACK)
#include "../common/linear_depth.glsl"
uniform sampler2D u_color;    // linear HDR
uniform sampler2D u_depth;    // the scene depth, raw (nearest, no comparison)

void main() {
    ivec2 size = textureSize(u_color, 0);
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), size - 1);
    float d = linear_depth(texelFetch(u_depth, p, 0).r);
    o_color = vec4(sanitize_hdr(texelFetch(u_color, p, 0).rgb), min(d, FP16_MAX));
}
#else
uniform sampler2D u_packed;   // the pack pass: colour, linear depth
uniform sampler2D u_alpha;    // the input, for its alpha
uniform float u_coc_scale;    // the circle's diameter in pixels per unit of (1/s - 1/d)
uniform float u_inv_focus;    // 1/s
uniform float u_max_radius;   // pixels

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
    ivec2 size = textureSize(u_packed, 0), last = size - 1;
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), last);
    vec4 t0 = texelFetch(u_packed, p, 0);
    float d0 = t0.a, r0 = coc_radius(d0);
    vec3 far = t0.rgb, near = vec3(0.0);
    float far_w = 1.0, near_w = 0.0;
    // The share of the gather's disc one tap stands for.
    float tap_area = PI * u_max_radius * u_max_radius / float(DOF_TAPS);
    for (int i = 0; i < DOF_TAPS; ++i) {
        ivec2 o = ivec2(round(TAP[i] * u_max_radius));
        if (o == ivec2(0)) {
            continue; // the pixel itself is in the far field already
        }
        float rho = length(vec2(o));
        vec4 t = texelFetch(u_packed, clamp(p + o, ivec2(0), last), 0);
        float r = coc_radius(t.a);
        if (t.a < 0.98 * d0) {
            float w = covers(r, rho) * min(tap_area / (PI * max(r * r, 0.25)), 1.0);
            near += w * t.rgb;
            near_w += w;
        } else {
            float w = covers(min(r, r0), rho);
            far += w * t.rgb;
            far_w += w;
        }
    }
    float alpha = min(near_w, 1.0);
    vec3 near_c = near_w > 0.0 ? near / near_w : vec3(0.0);
    vec3 result = mix(far / far_w, near_c, alpha);
    float a = texelFetch(u_alpha, p, 0).a;
    o_color = vec4(min(result, vec3(FP16_MAX)), isnan(a) ? 1.0 : clamp(a, 0.0, 1.0));
}
#endif
