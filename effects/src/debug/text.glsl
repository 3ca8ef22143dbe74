// Bitmap-font text (8x16 glyphs in an R8 atlas) in pixel coordinates.
uniform vec2 u_screen;

#VERTEX
layout(location = 0) in vec2 a_pos;  // pixels, origin top-left
layout(location = 1) in vec2 a_uv;   // atlas texels
out vec2 v_uv;
void main() {
    v_uv = a_uv;
    vec2 ndc = vec2(a_pos.x / u_screen.x * 2.0 - 1.0, 1.0 - a_pos.y / u_screen.y * 2.0);
    gl_Position = vec4(ndc, 0.0, 1.0);
}

#FRAGMENT
in vec2 v_uv;
out vec4 o_color;
uniform sampler2D u_font;
void main() {
    float a = texelFetch(u_font, ivec2(v_uv), 0).r;
    // A dark box behind the glyphs keeps them readable on any background.
    o_color = vec4(vec3(a), 0.55 + 0.45 * a);
}
