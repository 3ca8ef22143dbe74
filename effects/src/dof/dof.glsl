// Depth of field (dof/mod.rs), four passes by define:
// - PACK: the colour, sanitised, and the linear depth in alpha, into RGBA16F, so that each tap
//   of the gather is one texel with nothing to convert;
// - TILE_MAX: the largest circle radius in each DOF_TILE-square tile of the pack; NEIGHBOR_MAX:
//   the largest of the 3x3 tiles around (r);
// - else the gather: up to DOF_TAPS texels on an equal-area spiral over a disc of u_max_radius
//   pixels, split into a far field (level with the pixel or behind it, blurred onto it by at
//   most the pixel's own circle) and a near field (in front, spread by its own circle, with the
//   share of its disc each tap stands for as coverage); the near field over the far one by that
//   coverage. The input's alpha comes through from u_alpha.
// The gather spreads its taps over the disc the neighbourhood's largest circle can reach (at the
// whole disc's density or more, at least a quarter of DOF_TAPS), and copies a pixel where that
// circle is under half a pixel.
// Defines: DOF_TAPS, DOF_TILE, DEPTH_REVERSED
// (reverse-Z, see common/linear_depth.glsl; the pack pass).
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
#elif defined(TILE_MAX) || defined(NEIGHBOR_MAX)
uniform sampler2D u_input;    // TILE_MAX: the pack pass; NEIGHBOR_MAX: the tile maxima
uniform float u_coc_scale, u_inv_focus, u_max_radius;

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_input, 0) - 1;
    float r = 0.0;
#if defined(TILE_MAX)
    // The depths of 2x2 texels a gather (clamped at the image's edge; an odd tile's last row
    // and column also read the next tile's first: a larger maximum, never a smaller one).
    vec2 texel = 1.0 / vec2(last + 1);
    for (int y = 0; y < DOF_TILE; y += 2) {
        for (int x = 0; x < DOF_TILE; x += 2) {
            vec4 d = textureGather(u_input, vec2(t * DOF_TILE + ivec2(x, y) + 1) * texel, 3);
            vec4 c = abs(0.5 * u_coc_scale * (vec4(u_inv_focus) - 1.0 / d));
            r = max(r, max(max(c.x, c.y), max(c.z, c.w)));
        }
    }
    r = min(r, u_max_radius);
#else
    for (int y = -1; y <= 1; ++y) {
        for (int x = -1; x <= 1; ++x) {
            r = max(r, texelFetch(u_input, clamp(t + ivec2(x, y), ivec2(0), last), 0).r);
        }
    }
#endif
    o_color = vec4(r, 0.0, 0.0, 0.0);
}
#else
uniform sampler2D u_packed;   // the pack pass: colour, linear depth
uniform sampler2D u_neighbor; // the largest circle within a tile of each tile (r)
uniform sampler2D u_alpha;    // the input, for its alpha
uniform float u_coc_scale;    // the circle's diameter in pixels per unit of (1/s - 1/d)
uniform float u_inv_focus;    // 1/s
uniform float u_max_radius;   // pixels

const float PI = 3.14159265;
// The taps: an equal-area (Vogel) spiral of n taps on a disc, tap i at radius sqrt((i + 0.5) / n)
// and angle i times the golden angle (dof::spiral), made as the loop runs (a constant array
// would be set up for every pixel, used or not).
const float GOLDEN = PI * (3.0 - 2.2360679775);

// The circle of confusion's radius in pixels at linear depth d, up to the gather's disc.
float coc_radius(float d) {
    return min(abs(0.5 * u_coc_scale * (u_inv_focus - 1.0 / d)), u_max_radius);
}

// How much of a pixel at distance rho a disc of radius r covers (a one-pixel soft edge).
float covers(float r, float rho) {
    return clamp(r - rho + 0.5, 0.0, 1.0);
}

// The share of the gather's disc one tap stands for, in pixels (set per pixel by main).
float tap_area;
vec3 far, near;
float far_w, near_w;

// One tap at `offset` pixels from p: into the far field (level or behind, blurred onto p by at
// most p's own circle r0) or the near field (in front, spread by its own circle).
void tap(vec2 offset, ivec2 p, ivec2 last, float d0, float r0) {
    ivec2 o = ivec2(round(offset));
    if (o == ivec2(0)) {
        return; // the pixel itself is in the far field already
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

void main() {
    ivec2 size = textureSize(u_packed, 0), last = size - 1;
    ivec2 p = clamp(ivec2(v_uv * vec2(size)), ivec2(0), last);
    vec4 t0 = texelFetch(u_packed, p, 0);
    float a0 = texelFetch(u_alpha, p, 0).a;
    a0 = isnan(a0) ? 1.0 : clamp(a0, 0.0, 1.0);
    // The largest circle within a tile of this pixel's: no tap beyond it (and its soft edge)
    // can reach the pixel. Under half a pixel, the pixel and all around it are in focus.
    float reach = texelFetch(u_neighbor, p / DOF_TILE, 0).r;
    if (reach < 0.5) {
        o_color = vec4(t0.rgb, a0);
        return;
    }
    float d0 = t0.a, r0 = coc_radius(d0);
    far = t0.rgb;
    near = vec3(0.0);
    far_w = 1.0;
    near_w = 0.0;
    // Only texels within the reach, its soft edge and a rounding (0.71 px) can weigh anything:
    // the taps go there, as many as keep the whole disc's density, and at least a quarter of
    // DOF_TAPS so that a circle of a pixel or two is not one tap.
    float q = min((reach + 1.25) / u_max_radius, 1.0);
    int n = min(DOF_TAPS, max(int(ceil(float(DOF_TAPS) * q * q)), max(DOF_TAPS / 4, 4)));
    float radius = q * u_max_radius;
    tap_area = PI * radius * radius / float(n);
    mat2 turn = mat2(cos(GOLDEN), sin(GOLDEN), -sin(GOLDEN), cos(GOLDEN));
    vec2 dir = vec2(1.0, 0.0);
    for (int i = 0; i < n; ++i) {
        tap(dir * (sqrt((float(i) + 0.5) / float(n)) * radius), p, last, d0, r0);
        dir = turn * dir;
    }
    float alpha = min(near_w, 1.0);
    vec3 near_c = near_w > 0.0 ? near / near_w : vec3(0.0);
    vec3 result = mix(far / far_w, near_c, alpha);
    o_color = vec4(min(result, vec3(FP16_MAX)), a0);
}
#endif
