// Per-object geometry inputs shared by every scene pass (lit, depth, debug views).
// Vertices are glfx_core::Vertex. The object's matrices are per-instance attributes (divisor 1)
// read from the object buffer at the draw's baseInstance, so one glMultiDrawElementsIndirect
// draws many objects with no per-object uniform (GL 4.3 has no gl_DrawID). They are not read
// from a buffer indexed by the object index: a shader compiler that cannot prove the index the
// same for every lane (llvmpipe) turns such a read into a per-vertex gather, where it fetches
// an instanced attribute once per draw (common::bind_object_attributes sets them up; the
// locations are common::object_attrib).
#ifdef STAGE_VERTEX
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tangent;
#ifdef NAIVE_DRAW
// Benchmark reference only: the object index set by glUniform before each draw call, the same
// for every lane, and the object buffer bound as an SSBO.
uniform uint u_object;
struct ObjectData {
    mat4 model;
    mat4 normal_matrix;
};
layout(std430, binding = 0) readonly buffer Objects {
    ObjectData objects[];
};

mat4 object_model() {
    return objects[u_object].model;
}

mat3 object_normal_matrix() {
    return mat3(objects[u_object].normal_matrix);
}
#else
layout(location = 4) in uint a_object;
layout(location = 5) in mat4 a_model;
layout(location = 9) in mat3 a_normal_matrix;

mat4 object_model() {
    return a_model;
}

mat3 object_normal_matrix() {
    return a_normal_matrix;
}
#endif
#endif
