//! Renders a reference scene's depth and view-space normals with a minimal program: the GPU
//! AO's input for exactly the triangles the ray tracer sees.

use std::collections::HashMap;

use glam::{Mat3, Mat4};
use glfx_core::mesh::MeshData;
use glfx_gl::preprocess::preprocess;
use glfx_gl::{gl, Context, Filter, Framebuffer, GpuMesh, Program, Texture2D, TextureDesc, TextureFormat};

const SOURCE: &str = "#VERTEX
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_clip_from_object;
uniform mat3 u_view_normal;
out vec3 v_normal;
void main() {
    v_normal = u_view_normal * a_normal;
    gl_Position = u_clip_from_object * vec4(a_position, 1.0);
}
#FRAGMENT
in vec3 v_normal;
out vec4 o_normal;
void main() {
    vec3 n = normalize(v_normal);
    o_normal = vec4(gl_FrontFacing ? n : -n, 1.0);
}
";

/// A scene's depth (Depth32F, standard convention) and view-space normals (RGBA16F).
pub struct Rendered {
    pub fb: Framebuffer,
}

impl Rendered {
    pub fn depth(&self) -> &Texture2D {
        self.fb.depth().expect("has depth")
    }
    pub fn normals(&self) -> &Texture2D {
        self.fb.color(0)
    }
}

/// Draws `instances` seen through `view` and `projection` into a new `w`×`h` target.
pub fn render(
    ctx: &Context,
    instances: &[(MeshData, Mat4)],
    view: Mat4,
    projection: Mat4,
    (w, h): (u32, u32),
) -> Rendered {
    let mut files = HashMap::new();
    files.insert("ao-scene.glsl".to_string(), SOURCE.to_string());
    let program = Program::new(ctx, &preprocess("ao-scene.glsl", &files, &[]).unwrap()).unwrap();
    let normals = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba16f, "ao-normals")).unwrap();
    let depth_desc =
        TextureDesc { filter: Filter::Nearest, ..TextureDesc::target(w, h, TextureFormat::Depth32f, "ao-depth-in") };
    let depth = Texture2D::new(ctx, &depth_desc).unwrap();
    let fb = Framebuffer::new(ctx, vec![normals], Some(depth), "ao-scene").unwrap();
    fb.clear([0.0; 4]);
    program.bind();
    unsafe {
        gl::Enable(gl::DEPTH_TEST);
        gl::DepthFunc(gl::LESS);
        gl::Disable(gl::CULL_FACE);
    }
    for (mesh, model) in instances {
        // A mesh loaded without normals (the bunny's positions only) gets smooth ones.
        let mut mesh = mesh.clone();
        if mesh.normals.len() != mesh.positions.len() {
            mesh.compute_smooth_normals();
        }
        let gpu = GpuMesh::new(ctx, &mesh, "ao-scene-mesh");
        program.set_mat4("u_clip_from_object", &(projection * view * *model));
        let normal = Mat3::from_mat4(view * *model).inverse().transpose();
        unsafe {
            gl::UniformMatrix3fv(program.location("u_view_normal"), 1, gl::FALSE, normal.to_cols_array().as_ptr());
        }
        gpu.bind();
        gpu.draw();
    }
    unsafe { gl::Disable(gl::DEPTH_TEST) };
    Rendered { fb }
}
