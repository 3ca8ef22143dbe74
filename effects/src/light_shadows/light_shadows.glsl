// Spot and point shadows (glfx_effects::light_shadows), included by lights/lights.glsl under
// LIGHT_SHADOWS. The table: u_light_shadow[i] for light i is (first face or -1, faces, texel
// size one metre from the light, 0); face f's atlas matrix and clamp rectangle are the five
// vec4s from u_light_shadow_base + 5 f.
// LIGHT_SHADOW_PCF n: n x n bilinear compare taps.

#ifndef LIGHT_SHADOW_PCF
#define LIGHT_SHADOW_PCF 1
#endif

layout(std430, binding = 3) readonly buffer LightShadowTable {
    vec4 u_light_shadow[];
};
uniform sampler2DShadow u_light_shadow_atlas;
uniform int u_light_shadow_base;   // the number of lights: where the faces start
uniform vec2 u_light_shadow_texel; // 1 / the atlas size
uniform vec2 u_light_shadow_bias;  // normal offset (x sin theta), depth offset, in texels

// The cube face of direction d: its major axis, ties to x then y (faces.rs's face_of).
int light_shadow_face(vec3 d) {
    vec3 a = abs(d);
    if (a.x >= a.y && a.x >= a.z) {
        return d.x < 0.0 ? 1 : 0;
    }
    if (a.y >= a.z) {
        return d.y < 0.0 ? 3 : 2;
    }
    return d.z < 0.0 ? 5 : 4;
}

// The visibility of light i (at light_pos) from p, normal n, l toward the light, dist away.
float light_shadow(int i, vec3 light_pos, vec3 p, vec3 n, vec3 l, float dist) {
    vec4 info = u_light_shadow[i];
    if (info.x < 0.0) {
        return 1.0;
    }
    float texel = info.z * max(dist, 1e-3);
    float nl = clamp(dot(n, l), 0.0, 1.0);
    float sin_t = sqrt(max(1.0 - nl * nl, 0.0));
    vec3 q = p + n * (texel * u_light_shadow_bias.x * sin_t) + l * (texel * u_light_shadow_bias.y);
    int face = int(info.x) + (info.y > 1.5 ? light_shadow_face(q - light_pos) : 0);
    int b = u_light_shadow_base + 5 * face;
    mat4 m = mat4(u_light_shadow[b], u_light_shadow[b + 1], u_light_shadow[b + 2], u_light_shadow[b + 3]);
    vec4 c = m * vec4(q, 1.0);
    if (c.w <= 0.0) {
        return 1.0;
    }
    vec3 s = c.xyz / c.w;
    vec4 rect = u_light_shadow[b + 4];
    float sum = 0.0;
    for (int y = 0; y < LIGHT_SHADOW_PCF; ++y) {
        for (int x = 0; x < LIGHT_SHADOW_PCF; ++x) {
            vec2 o = (vec2(x, y) - 0.5 * float(LIGHT_SHADOW_PCF - 1)) * u_light_shadow_texel;
            sum += texture(u_light_shadow_atlas, vec3(clamp(s.xy + o, rect.xy, rect.zw), s.z));
        }
    }
    return sum / float(LIGHT_SHADOW_PCF * LIGHT_SHADOW_PCF);
}
