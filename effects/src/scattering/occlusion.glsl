// Light scattering, pass 1: the occlusion (light) buffer at 1/DOWNSAMPLE resolution, one
// channel. Each output texel is the box average of its DOWNSAMPLE x DOWNSAMPLE block of scene
// depth texels: a texel is lit (1) when it is sky (depth == 1.0; 0.0 with DEPTH_REVERSED) and
// inside the sun disk (angular radius u_radius around the sun), 0 otherwise. The lit fraction,
// k / 4 or k / 16, is exact in R16F; the radial blur multiplies its sum by the sun's colour.
// Defines: DOWNSAMPLE (2 or 4), DEPTH_REVERSED (a reverse-Z scene depth).
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
#include "../common/color.glsl"

uniform sampler2D u_depth;      // the scene depth (compare mode off), full resolution
uniform vec2 u_sun_uv;          // sun position in screen uv
uniform mat2 u_radian_per_uv;   // inverse of SunScreen.uv_per_radian
uniform float u_radius;         // sun disk angular radius, radians

in vec2 v_uv;
out float o_lit;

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
    o_lit = lit / float(DOWNSAMPLE * DOWNSAMPLE);
}
