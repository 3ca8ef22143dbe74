// One face of a cube map from an equirectangular (latitude-longitude) image: row 0 is the
// zenith (+Y), the centre column looks along -Z, u grows toward +X (glfx_effects::ibl::equirect_uv).
#VERTEX
#include "../common/fullscreen.glsl"

#FRAGMENT
#include "cube.glsl"
#include "../common/color.glsl"
uniform sampler2D u_equirect;
uniform float u_lod; // the image's mip whose texels match a face texel
out vec4 o_color;

void main() {
    vec3 d = fragment_direction();
    const float PI = 3.14159265358979;
    vec2 uv = vec2(0.5 + atan(d.x, -d.z) / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
    o_color = vec4(sanitize_hdr(textureLod(u_equirect, uv, u_lod).rgb), 1.0);
}
