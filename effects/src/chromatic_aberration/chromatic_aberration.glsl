// Lateral chromatic aberration (chromatic_aberration/mod.rs): red read from c + (q - c)/(1 + k),
// blue from c + (q - c)/(1 - k), green at the pixel; each channel's 2x2 texels gathered, decoded
// to linear display light and filtered bilinearly there, then encoded. Defines: ENCODE_GAMMA
// (the display encode is pow(x, 1/g)); else exact sRGB.
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../tonemap/encode.glsl"
uniform sampler2D u_input; // display-encoded LDR, of the output's size; nearest, clamp to edge
uniform float u_k;         // the relative magnification difference, in [0, 0.5]
in vec2 v_uv;
out vec4 o_color;

vec4 decode4(vec4 v) {
    return vec4(display_decode(v.xyz), display_decode(v.www).x);
}

// The bilinear weights of the 2x2 footprint textureGather reads at uv, applied to its texels in
// gather order (i0 j1, i1 j1, i1 j0, i0 j0).
float bilinear(vec4 g, vec2 uv, vec2 size) {
    vec2 f = fract(uv * size - 0.5);
    return mix(mix(g.w, g.z, f.x), mix(g.x, g.y, f.x), f.y);
}

void main() {
    ivec2 isize = textureSize(u_input, 0);
    vec2 size = vec2(isize);
    vec2 d = v_uv - 0.5; // from the centre, in uv
    vec2 uv_r = 0.5 + d / (1.0 + u_k);
    vec2 uv_b = 0.5 + d / (1.0 - u_k);
    float r = bilinear(decode4(textureGather(u_input, uv_r, 0)), uv_r, size);
    float b = bilinear(decode4(textureGather(u_input, uv_b, 2)), uv_b, size);
    vec3 c = texelFetch(u_input, clamp(ivec2(v_uv * size), ivec2(0), isize - 1), 0).rgb;
    float g = display_decode(c).g;
    o_color = vec4(display_encode(vec3(r, g, b)), 1.0);
}
