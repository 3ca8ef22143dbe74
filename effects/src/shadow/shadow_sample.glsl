// Sun shadow lookup for the lit shader (fragment stage). Include it, build the program with
// ShadowMap::defines() and call ShadowMap::bind_uniforms() before drawing.
//
//   float shadow_visibility(vec3 world_pos, vec3 world_normal, float view_depth)
//
// returns the fraction of the sun that reaches world_pos (0 shadowed .. 1 lit). view_depth is
// the distance along the camera's forward axis (-view-space z); it picks the cascade. Surfaces
// facing away from the sun get 0 (they receive no direct sun light anyway). Without
// HAS_SHADOWS it returns 1.
//
// Defines: HAS_SHADOWS, SHADOW_CASCADES (1..4), SHADOW_CASCADE_BLEND (only with cascades > 1:
// blend each cascade into the next over u_shadow_blend_start[i] .. u_shadow_split[i];
// + SHADOW_CASCADE_DITHER: by looking up one of the two, dithered), one of
// SHADOW_PCF_HARDWARE, SHADOW_PCF_GRID3, SHADOW_PCF_GRID5 (drawn as 4 / 9 compares between
// texel pairs; SHADOW_PCF_GRID_NAIVE draws the full 9 / 25), SHADOW_PCF_POISSON16 (+
// SHADOW_POISSON_TAPS, SHADOW_POISSON_RADIUS; the disk is rotated per pixel by interleaved
// gradient noise of gl_FragCoord, Jimenez 2014).
#ifdef HAS_SHADOWS
#ifndef SHADOW_CASCADES
#define SHADOW_CASCADES 1
#endif
uniform sampler2DShadow u_shadow_map;
// World -> (atlas u, v, depth 0..1), one per cascade.
uniform mat4 u_shadow_matrix[SHADOW_CASCADES];
// The cascade's tile in atlas uv (min.xy, max.xy), and the same shrunk by half a texel.
uniform vec4 u_shadow_tile[SHADOW_CASCADES];
uniform vec4 u_shadow_clamp[SHADOW_CASCADES];
// Normal-offset distance in world units (texel size x (offset + kernel radius)).
uniform float u_shadow_normal_offset[SHADOW_CASCADES];
// View distance where each cascade ends.
uniform float u_shadow_split[SHADOW_CASCADES];
#ifdef SHADOW_CASCADE_BLEND
// View distance where each cascade starts blending into the next (= its split for the last).
uniform float u_shadow_blend_start[SHADOW_CASCADES];
#endif
// 1 / atlas size.
uniform vec2 u_shadow_texel;
// Unit vector toward the sun.
uniform vec3 u_shadow_to_light;
// 1 when the map is current (sun above the horizon), else 0: no sun light at all.
uniform float u_shadow_active;

#if defined(SHADOW_PCF_GRID3)
#define SHADOW_GRID_RADIUS 1
#elif defined(SHADOW_PCF_GRID5)
#define SHADOW_GRID_RADIUS 2
#endif

// Interleaved gradient noise (Jimenez 2014) of the pixel centre in [0, 1): a cheap
// deterministic hash whose neighbouring values are well spread. Mirrored by
// glfx_effects::shadow::poisson::interleaved_gradient_noise.
float shadow_pixel_noise() {
    return fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
}

#ifdef SHADOW_PCF_POISSON16
const vec2 SHADOW_POISSON[16] = vec2[16](SHADOW_POISSON_TAPS);

// The disk's per-pixel rotation: a rotation by 2*pi*noise.
mat2 shadow_poisson_rotation() {
    float a = 6.28318531 * shadow_pixel_noise();
    float c = cos(a), s = sin(a);
    return mat2(c, s, -s, c);
}
#endif

// One hardware-filtered compare (2x2 texels), kept inside the cascade's tile.
float shadow_tap(vec2 uv, float depth, vec4 clamp_rect) {
    return texture(u_shadow_map, vec3(clamp(uv, clamp_rect.xy, clamp_rect.zw), depth));
}

#if defined(SHADOW_GRID_RADIUS) && !defined(SHADOW_PCF_GRID_NAIVE)
// Pair k (0..R) of one axis at sub-texel f: (weight, offset past texel -R + 2k). The grid of
// (2R+1)^2 taps one texel apart weighs each axis's 2R+2 texels (1-f, 1, ..., 1, f); one
// bilinear compare between each pair of neighbours gives the same weights (glfx_effects::shadow::pcf).
vec2 shadow_grid_pair(int k, float f) {
    float a = k == 0 ? 1.0 - f : 1.0;
    float b = k == SHADOW_GRID_RADIUS ? f : 1.0;
    return vec2(a + b, b / (a + b));
}
#endif

float shadow_filter(vec3 p, vec4 clamp_rect) {
#if defined(SHADOW_GRID_RADIUS) && !defined(SHADOW_PCF_GRID_NAIVE)
    vec2 t = p.xy / u_shadow_texel - 0.5;
    vec2 base = floor(t);
    vec2 f = t - base;
    float sum = 0.0;
    for (int y = 0; y <= SHADOW_GRID_RADIUS; ++y) {
        vec2 py = shadow_grid_pair(y, f.y);
        for (int x = 0; x <= SHADOW_GRID_RADIUS; ++x) {
            vec2 px = shadow_grid_pair(x, f.x);
            vec2 texel = base + vec2(2 * x, 2 * y) - float(SHADOW_GRID_RADIUS) + vec2(px.y, py.y) + 0.5;
            sum += px.x * py.x * shadow_tap(texel * u_shadow_texel, p.z, clamp_rect);
        }
    }
    float side = float(2 * SHADOW_GRID_RADIUS + 1);
    return sum / (side * side);
#elif defined(SHADOW_GRID_RADIUS)
    // The full grid (SHADOW_PCF_GRID_NAIVE: the reference the paired taps are tested against).
    float sum = 0.0;
    for (int y = -SHADOW_GRID_RADIUS; y <= SHADOW_GRID_RADIUS; ++y) {
        for (int x = -SHADOW_GRID_RADIUS; x <= SHADOW_GRID_RADIUS; ++x) {
            sum += shadow_tap(p.xy + vec2(x, y) * u_shadow_texel, p.z, clamp_rect);
        }
    }
    float side = float(2 * SHADOW_GRID_RADIUS + 1);
    return sum / (side * side);
#elif defined(SHADOW_PCF_POISSON16)
    float sum = 0.0;
    vec2 scale = u_shadow_texel * SHADOW_POISSON_RADIUS;
    mat2 rotation = shadow_poisson_rotation();
    for (int i = 0; i < 16; ++i) {
        sum += shadow_tap(p.xy + (rotation * SHADOW_POISSON[i]) * scale, p.z, clamp_rect);
    }
    return sum / 16.0;
#else
    return shadow_tap(p.xy, p.z, clamp_rect);
#endif
}

// One cascade's uniforms. shadow_cascade(c) reads every cascade's at a constant index and
// keeps cascade c's: read at the per-pixel index c, the arrays would be a per-lane gather on a
// CPU rasteriser (llvmpipe), where a constant index is one load for all lanes. The same values,
// so the same result.
struct ShadowCascade {
    mat4 matrix;
    vec4 tile;
    vec4 clamp_rect;
    float normal_offset;
};

ShadowCascade shadow_cascade_at(int i) {
    return ShadowCascade(u_shadow_matrix[i], u_shadow_tile[i], u_shadow_clamp[i], u_shadow_normal_offset[i]);
}

ShadowCascade shadow_cascade(int c) {
    ShadowCascade s = shadow_cascade_at(0);
    for (int i = 1; i < SHADOW_CASCADES; ++i) {
        if (c == i) {
            s = shadow_cascade_at(i);
        }
    }
    return s;
}

// Visibility of world_pos (unit normal n) in cascade c, before u_shadow_active.
float shadow_cascade_visibility(int c, vec3 world_pos, vec3 n) {
    ShadowCascade s = shadow_cascade(c);
    vec3 p = (s.matrix * vec4(world_pos + n * s.normal_offset, 1.0)).xyz;
    vec4 tile = s.tile;
    if (any(lessThan(p.xy, tile.xy)) || any(greaterThan(p.xy, tile.zw)) || any(isnan(p))) {
        return 1.0; // outside the light box: no caster can reach it
    }
    // Nearer than every caster: lit; beyond them all: compare against the farthest depth.
    p.z = clamp(p.z, 0.0, 1.0);
    return clamp(shadow_filter(p, s.clamp_rect), 0.0, 1.0);
}

float shadow_visibility(vec3 world_pos, vec3 world_normal, float view_depth) {
    float len2 = dot(world_normal, world_normal);
    vec3 n = len2 > 1e-20 ? world_normal * inversesqrt(len2) : u_shadow_to_light;
    if (!(dot(n, u_shadow_to_light) > 0.0)) {
        return 0.0; // faces away from the sun (or a NaN normal)
    }
    int c = 0;
#if SHADOW_CASCADES > 1
    // Cascade c's split and blend start, read at constant indices (see shadow_cascade).
    float split = u_shadow_split[0];
#ifdef SHADOW_CASCADE_BLEND
    float start = u_shadow_blend_start[0];
#endif
    for (int i = 0; i < SHADOW_CASCADES - 1; ++i) {
        if (view_depth > u_shadow_split[i]) {
            c = i + 1;
            split = u_shadow_split[i + 1];
#ifdef SHADOW_CASCADE_BLEND
            start = u_shadow_blend_start[i + 1];
#endif
        }
    }
    if (!(view_depth <= u_shadow_split[SHADOW_CASCADES - 1])) {
        return u_shadow_active; // beyond the last cascade: no shadow
    }
#endif
#ifdef SHADOW_CASCADE_BLEND
    // In the band at the far end of cascade c (t in 0..1), mix in cascade c + 1 (fitted to
    // cover the band).
    float t = (view_depth - start) / max(split - start, 1e-20);
    bool band = c < SHADOW_CASCADES - 1 && t > 0.0;
#ifdef SHADOW_CASCADE_DITHER
    // One lookup: the next cascade with probability t. (A branch costs both sides for every
    // lane of a CPU rasteriser's SIMD group, so the mix below is paid by every pixel there.)
    if (band && t > shadow_pixel_noise()) {
        c += 1;
    }
    float vis = shadow_cascade_visibility(c, world_pos, n);
#else
    float vis = shadow_cascade_visibility(c, world_pos, n);
    if (band) {
        vis = mix(vis, shadow_cascade_visibility(c + 1, world_pos, n), min(t, 1.0));
    }
#endif
#else
    float vis = shadow_cascade_visibility(c, world_pos, n);
#endif
    return vis * u_shadow_active;
}
#else
float shadow_visibility(vec3 world_pos, vec3 world_normal, float view_depth) {
    return 1.0;
}
#endif
