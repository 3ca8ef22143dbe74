// Vertex-parameter debug view: normals, tangents, bitangents or UVs as colours.
// One of DEBUG_SHOW_NORMAL, DEBUG_SHOW_TANGENT, DEBUG_SHOW_BITANGENT, DEBUG_SHOW_UV.
#include "../common/object.glsl"
uniform mat4 u_view_proj;

#VERTEX
out vec3 v_color;
void main() {
    mat4 model = object_model();
    vec3 n = normalize(object_normal_matrix() * a_normal + vec3(1e-20));
    vec3 t = normalize(mat3(model) * a_tangent.xyz + vec3(1e-20));
    vec3 b = cross(n, t) * (a_tangent.w < 0.0 ? -1.0 : 1.0);
#if defined(DEBUG_SHOW_NORMAL)
    v_color = n * 0.5 + 0.5;
#elif defined(DEBUG_SHOW_TANGENT)
    v_color = t * 0.5 + 0.5;
#elif defined(DEBUG_SHOW_BITANGENT)
    v_color = b * 0.5 + 0.5;
#else
    v_color = vec3(fract(a_uv), 0.0);
#endif
    gl_Position = u_view_proj * (model * vec4(a_position, 1.0));
}

#FRAGMENT
in vec3 v_color;
out vec4 o_color;
void main() {
    o_color = vec4(v_color, 1.0);
}
