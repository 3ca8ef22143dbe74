// Per-object geometry inputs shared by every scene pass (lit, depth, debug views).
// Vertices are glfx_core::Vertex; `a_object` is a per-instance attribute (divisor 1) whose value
// comes from the draw's baseInstance, so one glMultiDrawElementsIndirect draws many objects
// with no per-object uniform (GL 4.3 has no gl_DrawID).
#ifdef STAGE_VERTEX
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tangent;
#ifdef NAIVE_DRAW
// Benchmark reference only: the object index set by glUniform before each draw call.
uniform uint u_object;
#define OBJECT_INDEX u_object
#else
layout(location = 4) in uint a_object;
#define OBJECT_INDEX a_object
#endif

struct ObjectData {
    mat4 model;
    mat4 normal_matrix;
};
layout(std430, binding = 0) readonly buffer Objects {
    ObjectData objects[];
};

mat4 object_model() {
    return objects[OBJECT_INDEX].model;
}

mat3 object_normal_matrix() {
    return mat3(objects[OBJECT_INDEX].normal_matrix);
}
#endif
