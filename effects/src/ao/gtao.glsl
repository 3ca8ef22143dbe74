// AO pass 3: ground-truth-based ambient occlusion (Jimenez et al. 2016). For each of SLICES
// screen directions through the pixel, search STEPS depth samples on each side for the
// horizon (the highest occluder within the radius, its weight faded by distance), and
// integrate the cosine-weighted visibility between the two horizons analytically, weighted by
// the projected normal's length (ao/math.rs holds the same formulas, tested on the CPU).
// Slice angles and step offsets are rotated per pixel by a 4x4 pattern that the denoise pass
// averages away. Output, at the target's size: red, the visibility, 1 unoccluded on average
// (one pixel's slices may exceed it); green, the texel's linear depth, which the denoise and
// the upsample read with it (one gather gives both's four texels).
// Defines: SLICES, STEPS; BASE_LEVEL (the depth MIP level of the target's size: 0 full, 1
// half resolution); NORMALS (view-space normals in u_normals; else from the depth).
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
uniform sampler2D u_depth;  // linear view depth MIP chain (R32F, nearest, nearest mip)
#if defined(NORMALS)
uniform sampler2D u_normals; // view-space unit normals in rgb, the full-resolution size
#endif
uniform vec4 u_proj;        // P[0][0], P[1][1], P[2][0], P[2][1] of the projection
uniform float u_radius;     // R, world (= view) units
uniform float u_falloff;    // share of R over which an occluder's weight fades
uniform float u_far_cap;    // linear depth of the sky
uniform float u_max_level;  // the chain's last level
out vec2 o_ao;

const float PI = 3.14159265358979;
const float HALF_PI = 1.57079632679490;

// View-space position of the point at uv with linear depth z.
vec3 view_position(vec2 uv, float z) {
    vec2 ndc = 2.0 * uv - 1.0;
    return vec3((ndc.x + u_proj.z) * z / u_proj.x, (ndc.y + u_proj.w) * z / u_proj.y, -z);
}

float depth_at(ivec2 p) {
    ivec2 last = textureSize(u_depth, BASE_LEVEL) - 1;
    return texelFetch(u_depth, clamp(p, ivec2(0), last), BASE_LEVEL).r;
}

// The normal of the depth surface: of each axis' two one-sided differences, the one with the
// smaller depth step (so an edge does not bend the normal), facing the viewer.
vec3 depth_normal(ivec2 p, vec3 c, vec2 texel) {
    vec2 uv = (vec2(p) + 0.5) * texel;
    vec3 l = view_position(uv - vec2(texel.x, 0.0), depth_at(p - ivec2(1, 0)));
    vec3 r = view_position(uv + vec2(texel.x, 0.0), depth_at(p + ivec2(1, 0)));
    vec3 d = view_position(uv - vec2(0.0, texel.y), depth_at(p - ivec2(0, 1)));
    vec3 u = view_position(uv + vec2(0.0, texel.y), depth_at(p + ivec2(0, 1)));
    vec3 dx = abs(r.z - c.z) < abs(c.z - l.z) ? r - c : c - l;
    vec3 dy = abs(u.z - c.z) < abs(c.z - d.z) ? u - c : c - d;
    vec3 n = cross(dx, dy);
    float len = length(n);
    n = len > 1e-20 ? n / len : normalize(-c);
    return dot(n, -c) < 0.0 ? -n : n;
}

// A 4x4 ordered pattern in [0, 1): every value once per 4x4 block.
float pattern(ivec2 p, int shuffle) {
    int i = ((p.x & 3) + 4 * (p.y & 3)) * shuffle & 15;
    int bayer[16] = int[16](0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5);
    return (float(bayer[i]) + 0.5) / 16.0;
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec2 size = vec2(textureSize(u_depth, BASE_LEVEL));
    vec2 texel = 1.0 / size;
    vec2 uv = (vec2(p) + 0.5) * texel;
    float z = depth_at(p);
    if (z >= u_far_cap) {
        o_ao = vec2(1.0, z);
        return;
    }
    vec3 c = view_position(uv, z);
    vec3 v = normalize(-c);
#if defined(NORMALS)
    vec3 n = texture(u_normals, uv).xyz;
    n = dot(n, n) > 1e-12 ? normalize(n) : depth_normal(p, c, texel);
#else
    vec3 n = depth_normal(p, c, texel);
#endif
    // R projected to the screen at this depth, in pixels of the target.
    float radius_px = u_radius * u_proj.y * 0.5 * size.y / z;
    float slice_noise = pattern(p, 1), step_noise = pattern(p, 7);
    float visibility = 0.0;
    for (int s = 0; s < SLICES; ++s) {
        float phi = (float(s) + slice_noise) * PI / float(SLICES);
        vec2 omega = vec2(cos(phi), sin(phi));
        vec3 dir = vec3(omega, 0.0);
        vec3 axis = normalize(cross(dir, v));
        vec3 np = n - axis * dot(n, axis);
        float np_len = length(np);
        float cos_n = clamp(dot(np, v) / max(np_len, 1e-6), -1.0, 1.0);
        vec3 ortho = dir - dot(dir, v) * v;
        float n_angle = sign(dot(np, ortho)) * acos(cos_n);
        // Horizon cosines toward -omega and +omega, starting at the tangent plane.
        vec2 low = vec2(cos(n_angle - HALF_PI), cos(n_angle + HALF_PI));
        vec2 horizon = low;
        for (int side = 0; side < 2; ++side) {
            float sgn = side == 0 ? -1.0 : 1.0;
            for (int k = 0; k < STEPS; ++k) {
                float t = (float(k) + step_noise) / float(STEPS);
                float offset = max(t * t * radius_px, float(k) + 1.0);
                vec2 q = uv + sgn * omega * offset * texel;
                if (any(lessThan(q, vec2(0.0))) || any(greaterThan(q, vec2(1.0)))) {
                    break;
                }
                float level = clamp(float(BASE_LEVEL) + log2(offset) - 3.3, float(BASE_LEVEL), u_max_level);
                vec3 sp = view_position(q, textureLod(u_depth, q, level).r);
                vec3 d = sp - c;
                float dist = length(d);
                float w = clamp((u_radius - dist) / max(u_radius * u_falloff, 1e-6), 0.0, 1.0);
                float h = mix(low[side], dot(d, v) / max(dist, 1e-6), w);
                horizon[side] = max(horizon[side], h);
            }
        }
        float h0 = -acos(clamp(horizon.x, -1.0, 1.0));
        float h1 = acos(clamp(horizon.y, -1.0, 1.0));
        h0 = n_angle + max(h0 - n_angle, -HALF_PI);
        h1 = n_angle + min(h1 - n_angle, HALF_PI);
        float arc0 = 0.25 * (cos_n + 2.0 * h0 * sin(n_angle) - cos(2.0 * h0 - n_angle));
        float arc1 = 0.25 * (cos_n + 2.0 * h1 * sin(n_angle) - cos(2.0 * h1 - n_angle));
        visibility += np_len * (arc0 + arc1);
    }
    // Not clamped to 1: one slice's share of the integral can exceed it where another pixel's
    // falls short (only the mean over slice angles is 1 for an open hemisphere); the denoise
    // averages the 4x4 pattern's angles first and clamps after.
    o_ao = vec2(max(visibility / float(SLICES), 0.0), z);
}
