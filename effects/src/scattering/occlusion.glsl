// Light scattering, pass 1: the occlusion (light) buffer at 1/DOWNSAMPLE resolution.
// Each output texel is the box average of its DOWNSAMPLE x DOWNSAMPLE block of scene depth
// texels: a texel is lit (sun colour) when it is sky (depth == 1.0; 0.0 with DEPTH_REVERSED)
// and inside the sun disk (angular radius u_radius around the sun), black otherwise. Defines:
// DOWNSAMPLE (2 or 4), DEPTH_REVERSED (a reverse-Z scene depth).
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
#include "../common/color.glsl"

uniform sampler2D u_depth;      // the scene depth (compare mode off), full resolution
uniform vec2 u_sun_uv;          // sun position in screen uv
uniform mat2 u_radian_per_uv;   // inverse of SunScreen.uv_per_radian
uniform float u_radius;         // sun disk angular radius, radians
uniform vec3 u_sun_color;       // colour x intensity, sanitised on the CPU

in vec2 v_uv;
out vec4 o_color;

void main() {
    ivec2 dsize = textureSize(u_depth, 0);
    ivec2 base = ivec2(gl_FragCoord.xy) * DOWNSAMPLE;
    float lit = 0.0;
    for (int j = 0; j < DOWNSAMPLE; ++j) {
        for (int i = 0; i < DOWNSAMPLE; ++i) {
            ivec2 t = min(base + ivec2(i, j), dsize - 1);
#ifdef DEPTH_REVERSED
            float sky = step(texelFetch(u_depth, t, 0).r, 0.0); // reverse-Z: the sky is 0
#else
            float sky = step(1.0, texelFetch(u_depth, t, 0).r);
#endif
            vec2 uv = (vec2(t) + 0.5) / vec2(dsize);
            vec2 ang = u_radian_per_uv * (uv - u_sun_uv);
            float disk = step(dot(ang, ang), u_radius * u_radius);
            lit += sky * disk;
        }
    }
    o_color = vec4(sanitize_hdr(u_sun_color * (lit / float(DOWNSAMPLE * DOWNSAMPLE))), 1.0);
}
