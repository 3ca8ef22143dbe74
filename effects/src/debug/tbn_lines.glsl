// Draws each vertex's normal (blue), tangent (red) and bitangent (green) as lines, from a
// geometry shader over the scene's triangles.
#include "../common/object.glsl"
uniform mat4 u_view_proj;
uniform float u_length;

#VERTEX
out vec3 v_n;
out vec3 v_t;
out vec3 v_b;
void main() {
    mat4 model = object_model();
    vec3 n = normalize(object_normal_matrix() * a_normal + vec3(1e-20));
    vec3 t = normalize(mat3(model) * a_tangent.xyz + vec3(1e-20));
    v_n = n;
    v_t = t;
    v_b = cross(n, t) * (a_tangent.w < 0.0 ? -1.0 : 1.0);
    gl_Position = model * vec4(a_position, 1.0); // world space; projected in the GS
}

#GEOMETRY
layout(triangles) in;
layout(line_strip, max_vertices = 18) out;
in vec3 v_n[];
in vec3 v_t[];
in vec3 v_b[];
out vec3 g_color;

void segment(vec3 p, vec3 dir, vec3 color) {
    g_color = color;
    gl_Position = u_view_proj * vec4(p, 1.0);
    EmitVertex();
    gl_Position = u_view_proj * vec4(p + dir * u_length, 1.0);
    EmitVertex();
    EndPrimitive();
}

void main() {
    for (int i = 0; i < 3; ++i) {
        vec3 p = gl_in[i].gl_Position.xyz;
        segment(p, v_n[i], vec3(0.0, 0.0, 1.0));
        segment(p, v_t[i], vec3(1.0, 0.0, 0.0));
        segment(p, v_b[i], vec3(0.0, 1.0, 0.0));
    }
}

#FRAGMENT
in vec3 g_color;
out vec4 o_color;
void main() {
    o_color = vec4(g_color, 1.0);
}
