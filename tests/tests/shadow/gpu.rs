//! The GPU side: a ShadowCaster following the geometry contract of common/object.glsl, the
//! visibility and probe shaders, and the helpers that render and check their images.

use glfx_core::glam::Vec3;
use glfx_core::primitives::{cube, plane, uv_sphere};
use glfx_core::{Aabb, Camera, MeshData, Sun};
use glfx_effects::scene::DepthCulling;
use glfx_effects::shadow::{ShadowCaster, ShadowMap, ShadowSettings};
use glfx_gl::{
    Buffer, BufferTarget, BufferUsage, Context, Framebuffer, GpuMesh, Shader, Texture2D, TextureDesc, TextureFormat,
};
use glfx_tests::quad::gl;

use crate::scene::{to_sun, Object, Shape};

pub(crate) struct TestCaster {
    meshes: Vec<GpuMesh>,
    draws: Vec<(usize, u32)>,
    /// Per draw: a closed mesh with an unmirrored transform (its back faces may be culled).
    closed: Vec<bool>,
    _ids: Buffer,
    _objects: Buffer,
    bounds: Aabb,
}

impl TestCaster {
    pub(crate) fn new(ctx: &Context, scene: &[Object]) -> TestCaster {
        let mut datas: Vec<MeshData> = Vec::new();
        let mut draws = Vec::new();
        let mut matrices = Vec::new();
        let mut bounds = Aabb::empty();
        let mut closed = Vec::new();
        for (i, o) in scene.iter().enumerate() {
            let data = match o.shape {
                Shape::Plane(s) => plane(s, s, 4, 1.0),
                Shape::Box => cube(1.0),
                Shape::Sphere => uv_sphere(0.5, 48, 24),
            };
            bounds = bounds.union(&data.aabb().transformed(&o.model));
            draws.push((datas.len(), i as u32));
            closed.push(data.is_closed() && o.model.determinant() > 0.0);
            datas.push(data);
            matrices.push(o.model);
            matrices.push(o.model.inverse().transpose());
        }
        let ids: Vec<u32> = (0..scene.len() as u32).collect();
        let ids = Buffer::with_data(ctx, BufferTarget::Vertex, &ids, BufferUsage::Static, "test-object-ids");
        let meshes: Vec<GpuMesh> = datas.iter().map(|d| GpuMesh::new(ctx, d, "test-mesh")).collect();
        let objects = Buffer::with_data(ctx, BufferTarget::Vertex, &matrices, BufferUsage::Static, "test-objects");
        for m in &meshes {
            m.bind();
            glfx_effects::common::bind_object_attributes(&ids, &objects);
            unsafe { gl::BindVertexArray(0) };
        }
        TestCaster { meshes, draws, closed, _ids: ids, _objects: objects, bounds }
    }

    /// Draws every object; with `cull_closed`, closed ones with their back faces culled.
    fn draw(&self, cull_closed: bool) {
        for (&(mesh, object), &closed) in self.draws.iter().zip(&self.closed) {
            let m = &self.meshes[mesh];
            m.bind();
            // Without cull_closed the pass's own face culling (cull_front_faces) stays as set.
            if cull_closed {
                unsafe {
                    if closed {
                        gl::Enable(gl::CULL_FACE);
                        gl::CullFace(gl::BACK);
                    } else {
                        gl::Disable(gl::CULL_FACE);
                    }
                }
            }
            unsafe {
                gl::DrawElementsInstancedBaseInstance(
                    gl::TRIANGLES,
                    m.index_count(),
                    gl::UNSIGNED_INT,
                    std::ptr::null(),
                    1,
                    object,
                )
            };
        }
        unsafe {
            if cull_closed {
                gl::Disable(gl::CULL_FACE);
            }
            gl::BindVertexArray(0);
        }
    }
}

impl ShadowCaster for TestCaster {
    fn draw_geometry(&self) {
        self.draw(false);
    }

    fn draw_depth(&self, cull: DepthCulling, _clip_from_world: &glfx_core::glam::Mat4) {
        self.draw(cull.closed_back_faces);
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }
}

/// Draws the scene and writes `(shadow_visibility, object index + 1, n·l, 1)` of the visible
/// surface (G = 0 is background).
pub(crate) const VISIBILITY_GLSL: &str = r#"
#VERTEX
#include "../common/object.glsl"
uniform mat4 u_view_projection;
out vec3 v_world;
out vec3 v_normal;
flat out uint v_object;
void main() {
    v_object = a_object;
    vec4 w = object_model() * vec4(a_position, 1.0);
    v_world = w.xyz;
    v_normal = object_normal_matrix() * a_normal;
    gl_Position = u_view_projection * w;
}
#FRAGMENT
#include "../shadow/shadow_sample.glsl"
uniform vec3 u_cam_pos;
uniform vec3 u_cam_forward;
uniform vec3 u_to_sun;
in vec3 v_world;
in vec3 v_normal;
flat in uint v_object;
out vec4 o_color;
void main() {
    vec3 n = normalize(v_normal);
    float view_depth = dot(v_world - u_cam_pos, u_cam_forward);
    o_color = vec4(shadow_visibility(v_world, n, view_depth), float(v_object + 1u), max(dot(n, u_to_sun), 0.0), 1.0);
}
"#;

/// A fullscreen pass evaluating `shadow_visibility` at `u_start + i * u_step` for pixel column i.
pub(crate) const PROBE_GLSL: &str = r#"
#VERTEX
#include "../common/fullscreen.glsl"
#FRAGMENT
#include "../shadow/shadow_sample.glsl"
uniform vec3 u_start;
uniform vec3 u_step;
uniform vec3 u_normal;
uniform vec3 u_cam_pos;
uniform vec3 u_cam_forward;
out vec4 o_color;
void main() {
    vec3 p = u_start + u_step * floor(gl_FragCoord.x);
    o_color = vec4(shadow_visibility(p, u_normal, dot(p - u_cam_pos, u_cam_forward)), 0.0, 0.0, 1.0);
}
"#;

pub(crate) fn test_shader(
    ctx: &Context,
    name: &'static str,
    src: &'static str,
    defines: Vec<(&'static str, String)>,
) -> Shader {
    glfx_effects::register_shaders(ctx);
    ctx.shaders().borrow_mut().add_embedded(&[(name, src)]);
    let defines: Vec<(String, String)> = defines.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    Shader::load(ctx, name, &defines).unwrap_or_else(|e| panic!("{e}"))
}

pub(crate) fn camera_target(ctx: &Context, w: u32, h: u32) -> Framebuffer {
    let color = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba32f, "vis-color")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Depth32f, "vis-depth")).unwrap();
    Framebuffer::new(ctx, vec![color], Some(depth), "vis-fbo").unwrap()
}

/// Renders the visibility image (RGBA floats, bottom row first) through `camera`. `defines`
/// are the lit shader's (the shadow map's, or none for "no shadows").
pub(crate) fn render_visibility(
    ctx: &Context,
    shadow: &ShadowMap,
    defines: Vec<(&'static str, String)>,
    caster: &dyn ShadowCaster,
    camera: &Camera,
    to_sun: Vec3,
    fb: &Framebuffer,
) -> Vec<f32> {
    let shader = test_shader(ctx, "shadowtest/visibility.glsl", VISIBILITY_GLSL, defines);
    draw_visibility(&shader, shadow, caster, camera, to_sun, fb);
    fb.read_rgba_f32(0)
}

pub(crate) fn draw_visibility(
    shader: &Shader,
    shadow: &ShadowMap,
    caster: &dyn ShadowCaster,
    camera: &Camera,
    to_sun: Vec3,
    fb: &Framebuffer,
) {
    fb.clear([0.0; 4]);
    unsafe {
        gl::Enable(gl::DEPTH_TEST);
        gl::DepthFunc(gl::LESS);
    }
    let p = shader.bind();
    p.set_mat4("u_view_projection", &camera.view_projection());
    p.set_vec3("u_cam_pos", camera.position);
    p.set_vec3("u_cam_forward", camera.forward());
    p.set_vec3("u_to_sun", to_sun);
    shadow.bind_uniforms(&p, 4);
    caster.draw_geometry();
    unsafe { gl::Disable(gl::DEPTH_TEST) };
}

pub(crate) fn assert_finite_unit(name: &str, img: &[f32]) {
    for (i, px) in img.chunks(4).enumerate() {
        assert!(px.iter().all(|v| v.is_finite()), "{name}: pixel {i} is {px:?}");
        assert!((0.0..=1.0).contains(&px[0]), "{name}: visibility {} at pixel {i}", px[0]);
    }
}

/// Renders `scene` from `camera` with a fresh map of `settings`; returns the visibility image.
pub(crate) fn shadowed_image(
    ctx: &Context,
    settings: &ShadowSettings,
    scene: &[Object],
    sun: &Sun,
    camera: &Camera,
    size: u32,
) -> Vec<f32> {
    let caster = TestCaster::new(ctx, scene);
    let mut shadow = ShadowMap::new(ctx, settings.clone()).unwrap();
    assert!(shadow.render(&caster, sun, camera), "the sun is up");
    let fb = camera_target(ctx, size, size);
    render_visibility(ctx, &shadow, shadow.defines(), &caster, camera, to_sun(sun), &fb)
}

/// Evaluates `shadow_visibility` at `n` points `start + i*step` with normal `normal`.
pub(crate) fn probe(
    ctx: &Context,
    shadow: &ShadowMap,
    camera: &Camera,
    start: Vec3,
    step: Vec3,
    normal: Vec3,
    n: u32,
) -> Vec<f32> {
    let shader = test_shader(ctx, "shadowtest/probe.glsl", PROBE_GLSL, shadow.defines());
    let fb = glfx_tests::quad::target(ctx, n, 1, TextureFormat::Rgba32f);
    let p = shader.bind();
    p.set_vec3("u_start", start);
    p.set_vec3("u_step", step);
    p.set_vec3("u_normal", normal);
    p.set_vec3("u_cam_pos", camera.position);
    p.set_vec3("u_cam_forward", camera.forward());
    shadow.bind_uniforms(&p, 4);
    glfx_tests::quad::draw_fullscreen(ctx, &fb);
    fb.read_rgba_f32(0).chunks(4).map(|p| p[0]).collect()
}

/// The cascade of `shadow` that shades point `p` seen by `camera`.
pub(crate) fn cascade_at(shadow: &ShadowMap, camera: &Camera, p: Vec3) -> usize {
    let depth = (p - camera.position).dot(camera.forward());
    shadow.cascades().iter().position(|c| depth <= c.split_far).expect("inside the last cascade")
}
