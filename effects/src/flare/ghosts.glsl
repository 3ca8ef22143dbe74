// Lens flare: the ghosts, halo and starburst as instanced textured quads, blended additively.
// Instance k reads u_quad[k] (xy centre, zw half size, NDC) and u_color[k] (rgb colour, w the
// atlas channel: 0 ring, 1 hexagon, 2 halo, 3 starburst). Defines: MAX_SPRITES.
#VERTEX
uniform vec4 u_quad[MAX_SPRITES];
uniform vec4 u_color[MAX_SPRITES];
out vec2 v_local;
flat out vec4 v_color;
void main() {
    vec2 corner = vec2(gl_VertexID & 1, (gl_VertexID >> 1) & 1) * 2.0 - 1.0;
    vec4 q = u_quad[gl_InstanceID];
    v_local = corner * 0.5 + 0.5;
    v_color = u_color[gl_InstanceID];
    gl_Position = vec4(q.xy + corner * q.zw, 0.0, 1.0);
}

#FRAGMENT
uniform sampler2D u_atlas;
in vec2 v_local;
flat in vec4 v_color;
out vec4 o_color;
void main() {
    float mask = texture(u_atlas, v_local)[int(v_color.w)];
    o_color = vec4(v_color.rgb * mask, 0.0);
}
