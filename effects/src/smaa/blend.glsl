// SMAA pass 3, neighbourhood blending (Jimenez et al. 2012, §2.3): each pixel mixes with the
// neighbour across its strongest edge by the area the weights pass gave it, in linear
// display light (decoded by the tone mapper's own encode), then is encoded again.
// Defines: ENCODE_GAMMA (the display encode is pow(x, 1/g)); else exact sRGB.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../tonemap/encode.glsl"
uniform sampler2D u_input;   // display-encoded LDR
uniform sampler2D u_weights; // the weights pass: rg across the y-1 edge, ba across the x-1 edge
out vec4 o_color;

vec3 linear_at(ivec2 p) {
    ivec2 last = textureSize(u_input, 0) - 1;
    return display_decode(texelFetch(u_input, clamp(p, ivec2(0), last), 0).rgb);
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 last = textureSize(u_weights, 0) - 1;
    vec4 own = texelFetch(u_weights, p, 0);
    // What p takes from each neighbour: its own weights for the edges behind it, the next
    // pixels' weights for the edges ahead of it.
    float from_y_back = own.r, from_x_back = own.b;
    float from_y_ahead = p.y < last.y ? texelFetch(u_weights, p + ivec2(0, 1), 0).g : 0.0;
    float from_x_ahead = p.x < last.x ? texelFetch(u_weights, p + ivec2(1, 0), 0).a : 0.0;
    vec3 c = texelFetch(u_input, p, 0).rgb;
    float x_max = max(from_x_back, from_x_ahead), y_max = max(from_y_back, from_y_ahead);
    if (max(x_max, y_max) == 0.0) {
        o_color = vec4(c, 1.0);
        return;
    }
    // Blend along one axis only, the one with the larger weight (as the paper does).
    bool across_x = x_max > y_max;
    ivec2 axis = across_x ? ivec2(1, 0) : ivec2(0, 1);
    vec2 w = across_x ? vec2(from_x_back, from_x_ahead) : vec2(from_y_back, from_y_ahead);
    vec3 m = display_decode(c);
    vec3 back = mix(m, linear_at(p - axis), w.x);
    vec3 ahead = mix(m, linear_at(p + axis), w.y);
    o_color = vec4(display_encode((w.x * back + w.y * ahead) / (w.x + w.y)), 1.0);
}
