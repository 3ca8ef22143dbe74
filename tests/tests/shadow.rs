//! Render tests of `effects::shadow`: shadow visibility against an analytic ray-traced
//! reference, acne, peter-panning, degenerate suns, the below-horizon contract, and (ignored)
//! the presets' cost.

use std::time::Instant;

use effects::shadow::{ShadowCaster, ShadowMap, ShadowSettings};
use gfx_core::glam::{Mat4, Vec3, Vec4};
use gfx_core::primitives::{cube, plane, uv_sphere};
use gfx_core::{Aabb, Camera, MeshData, Sun};
use gfx_gl::{
    Buffer, BufferTarget, BufferUsage, Context, Framebuffer, GpuMesh, Shader, Texture2D, TextureDesc, TextureFormat,
};
use glfx_tests::quad::gl;
use glfx_tests::with_gl;

// ---------------------------------------------------------------------------------------------
// The scene: boxes (unit cubes under an affine model matrix) on square planes.

#[derive(Clone, Copy, Debug)]
enum Shape {
    /// `plane(size, size)` at local y = 0.
    Plane(f32),
    /// `cube(1)`: local [-0.5, 0.5]^3.
    Box,
    /// `uv_sphere(0.5, 48, 24)` (the CPU reference treats it as the exact sphere).
    Sphere,
}

#[derive(Clone, Copy, Debug)]
struct Object {
    shape: Shape,
    model: Mat4,
}

fn boxed(centre: Vec3, size: Vec3, yaw_deg: f32) -> Object {
    let model = Mat4::from_translation(centre) * Mat4::from_rotation_y(yaw_deg.to_radians()) * Mat4::from_scale(size);
    Object { shape: Shape::Box, model }
}

fn ground(size: f32) -> Object {
    Object { shape: Shape::Plane(size), model: Mat4::IDENTITY }
}

/// A plane, standing, lying and floating boxes (one rotated), so shadows fall on the ground and
/// on other boxes.
fn box_scene() -> Vec<Object> {
    vec![
        ground(20.0),
        boxed(Vec3::new(-2.0, 1.0, 0.0), Vec3::new(1.0, 2.0, 1.0), 0.0),
        boxed(Vec3::new(2.0, 0.5, -1.5), Vec3::new(2.0, 1.0, 2.0), 30.0),
        boxed(Vec3::new(0.0, 1.5, -4.0), Vec3::new(0.6, 3.0, 0.6), 0.0),
        boxed(Vec3::new(0.5, 2.5, 2.0), Vec3::new(1.5, 0.5, 1.5), 0.0),
        boxed(Vec3::new(-4.0, 0.25, 3.0), Vec3::splat(0.5), 15.0),
        boxed(Vec3::new(3.5, 0.75, 2.5), Vec3::new(0.5, 1.5, 3.0), -20.0),
    ]
}

fn box_scene_sun() -> Sun {
    Sun::from_angles(50f32.to_radians(), 0.6, Vec3::ONE, 1.0)
}

fn box_scene_camera() -> Camera {
    Camera::looking_at(Vec3::new(7.0, 8.0, 11.0), Vec3::new(0.0, 0.5, -0.5), 50f32.to_radians(), 1.0, 0.1, 100.0)
}

// ---------------------------------------------------------------------------------------------
// The GPU side: a ShadowCaster following the geometry contract of common/object.glsl.

struct TestCaster {
    meshes: Vec<GpuMesh>,
    draws: Vec<(usize, u32)>,
    _ids: Buffer,
    objects: Buffer,
    bounds: Aabb,
}

impl TestCaster {
    fn new(ctx: &Context, scene: &[Object]) -> TestCaster {
        let mut datas: Vec<MeshData> = Vec::new();
        let mut draws = Vec::new();
        let mut matrices = Vec::new();
        let mut bounds = Aabb::empty();
        for (i, o) in scene.iter().enumerate() {
            let data = match o.shape {
                Shape::Plane(s) => plane(s, s, 4, 1.0),
                Shape::Box => cube(1.0),
                Shape::Sphere => uv_sphere(0.5, 48, 24),
            };
            bounds = bounds.union(&data.aabb().transformed(&o.model));
            draws.push((datas.len(), i as u32));
            datas.push(data);
            matrices.push(o.model);
            matrices.push(o.model.inverse().transpose());
        }
        let ids: Vec<u32> = (0..scene.len() as u32).collect();
        let ids = Buffer::with_data(ctx, BufferTarget::Vertex, &ids, BufferUsage::Static, "test-object-ids");
        let meshes: Vec<GpuMesh> = datas.iter().map(|d| GpuMesh::new(ctx, d, "test-mesh")).collect();
        for m in &meshes {
            m.bind();
            unsafe {
                gl::BindBuffer(gl::ARRAY_BUFFER, ids.id());
                gl::EnableVertexAttribArray(4);
                gl::VertexAttribIPointer(4, 1, gl::UNSIGNED_INT, 4, std::ptr::null());
                gl::VertexAttribDivisor(4, 1);
                gl::BindVertexArray(0);
            }
        }
        let objects = Buffer::with_data(ctx, BufferTarget::Storage, &matrices, BufferUsage::Static, "test-objects");
        TestCaster { meshes, draws, _ids: ids, objects, bounds }
    }
}

impl ShadowCaster for TestCaster {
    fn draw_geometry(&self) {
        self.objects.bind_base(0);
        for &(mesh, object) in &self.draws {
            let m = &self.meshes[mesh];
            m.bind();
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
        unsafe { gl::BindVertexArray(0) };
    }

    fn bounds(&self) -> Aabb {
        self.bounds
    }
}

/// Draws the scene and writes `(shadow_visibility, object index + 1, n·l, 1)` of the visible
/// surface (G = 0 is background).
const VISIBILITY_GLSL: &str = r#"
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
const PROBE_GLSL: &str = r#"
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

fn test_shader(ctx: &Context, name: &'static str, src: &'static str, defines: Vec<(&'static str, String)>) -> Shader {
    effects::register_shaders(ctx);
    ctx.shaders().add_embedded(&[(name, src)]);
    let defines: Vec<(String, String)> = defines.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    Shader::load(ctx, name, &defines).unwrap_or_else(|e| panic!("{e}"))
}

fn camera_target(ctx: &Context, w: u32, h: u32) -> Framebuffer {
    let color = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Rgba32f, "vis-color")).unwrap();
    let depth = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Depth32f, "vis-depth")).unwrap();
    Framebuffer::new(ctx, vec![color], Some(depth), "vis-fbo").unwrap()
}

/// Renders the visibility image (RGBA floats, bottom row first) through `camera`. `defines`
/// are the lit shader's (the shadow map's, or none for "no shadows").
fn render_visibility(
    ctx: &Context,
    shadow: &ShadowMap,
    defines: Vec<(&'static str, String)>,
    caster: &TestCaster,
    camera: &Camera,
    to_sun: Vec3,
    fb: &Framebuffer,
) -> Vec<f32> {
    let shader = test_shader(ctx, "shadowtest/visibility.glsl", VISIBILITY_GLSL, defines);
    draw_visibility(&shader, shadow, caster, camera, to_sun, fb);
    fb.read_rgba_f32(0)
}

fn draw_visibility(
    shader: &Shader,
    shadow: &ShadowMap,
    caster: &TestCaster,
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

// ---------------------------------------------------------------------------------------------
// The CPU reference: camera rays and sun rays against the same objects, analytically.

/// Nearest hit `(t, world normal)` of the ray `o + t d` (t > `t_min`) with one object.
fn hit_object(obj: &Object, o: Vec3, d: Vec3, t_min: f32) -> Option<(f32, Vec3)> {
    let inv = obj.model.inverse();
    let (lo, ld) = (inv.transform_point3(o), inv.transform_vector3(d));
    let (t, local_n) = match obj.shape {
        Shape::Plane(size) => {
            if ld.y.abs() < 1e-12 {
                return None;
            }
            let t = -lo.y / ld.y;
            let p = lo + ld * t;
            if p.x.abs() > size * 0.5 || p.z.abs() > size * 0.5 {
                return None;
            }
            (t, Vec3::Y)
        }
        Shape::Box => slab(lo, ld)?,
        Shape::Sphere => {
            // |lo + t ld| = 0.5
            let (a, b, c) = (ld.dot(ld), lo.dot(ld), lo.dot(lo) - 0.25);
            let disc = b * b - a * c;
            if disc < 0.0 {
                return None;
            }
            let t = (-b - disc.sqrt()) / a;
            let t = if t > t_min { t } else { (-b + disc.sqrt()) / a };
            (t, (lo + ld * t).normalize())
        }
    };
    if t <= t_min {
        return None;
    }
    let n = (inv.transpose().transform_vector3(local_n)).normalize();
    Some((t, n))
}

/// Ray against the unit cube [-0.5, 0.5]^3: entry distance and outward normal (the exit when
/// the origin is inside).
fn slab(o: Vec3, d: Vec3) -> Option<(f32, Vec3)> {
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    let (mut n0, mut n1) = (Vec3::ZERO, Vec3::ZERO);
    for a in 0..3 {
        let inv = 1.0 / d[a];
        let (mut ta, mut tb) = ((-0.5 - o[a]) * inv, (0.5 - o[a]) * inv);
        let mut axis = Vec3::ZERO;
        axis[a] = 1.0;
        let (mut na, mut nb) = (-axis, axis);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
            std::mem::swap(&mut na, &mut nb);
        }
        if ta > t0 {
            (t0, n0) = (ta, na);
        }
        if tb < t1 {
            (t1, n1) = (tb, nb);
        }
    }
    if t0 > t1 || t1 < 0.0 {
        return None;
    }
    Some(if t0 > 0.0 { (t0, n0) } else { (t1, n1) })
}

/// Nearest hit: `(t, world normal, object index)`.
fn trace(scene: &[Object], o: Vec3, d: Vec3, t_min: f32) -> Option<(f32, Vec3, usize)> {
    scene
        .iter()
        .enumerate()
        .filter_map(|(i, obj)| hit_object(obj, o, d, t_min).map(|(t, n)| (t, n, i)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// Per pixel (bottom row first): `None` for background, else the visible object and whether
/// the visible point is lit by the sun (faces it and nothing blocks the ray toward it).
fn reference(scene: &[Object], camera: &Camera, to_sun: Vec3, w: u32, h: u32) -> Vec<Option<(usize, bool)>> {
    let inv = camera.view_projection().inverse();
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let ndc = (Vec3::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32, 0.0) * 2.0 - 1.0).truncate();
            let a = inv * Vec4::new(ndc.x, ndc.y, -1.0, 1.0);
            let b = inv * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
            let (a, b) = (a.truncate() / a.w, b.truncate() / b.w);
            let d = (b - a).normalize();
            out.push(trace(scene, a, d, 0.0).map(|(t, n, i)| {
                let p = a + d * t;
                (i, n.dot(to_sun) > 0.0 && trace(scene, p + n * 1e-4, to_sun, 0.0).is_none())
            }));
        }
    }
    out
}

/// The reference's lit/shadowed classification where the GPU shows the same object as the
/// reference (`None` for background and for the silhouette pixels where rasterisation and the
/// ray tracer disagree on the object). Asserts those are under 2% of the covered pixels.
fn matched(gpu: &[f32], cpu: &[Option<(usize, bool)>]) -> Vec<Option<bool>> {
    let out: Vec<Option<bool>> = gpu
        .chunks(4)
        .zip(cpu)
        .map(|(px, r)| r.filter(|(i, _)| (px[1] - (*i as f32 + 1.0)).abs() < 0.25).map(|(_, lit)| lit))
        .collect();
    let covered = cpu.iter().filter(|r| r.is_some()).count();
    let kept = out.iter().filter(|r| r.is_some()).count();
    assert!(covered - kept <= covered / 50, "{} of {covered} pixels show another object", covered - kept);
    out
}

/// Misclassified fraction of the pixels covered in both images, and the covered count.
fn misclassified(gpu: &[f32], cpu: &[Option<bool>]) -> (f64, usize) {
    let (mut bad, mut covered) = (0usize, 0usize);
    for (px, r) in gpu.chunks(4).zip(cpu) {
        if let (Some(lit), true) = (r, px[1] > 0.5) {
            covered += 1;
            bad += ((px[0] > 0.5) != *lit) as usize;
        }
    }
    (bad as f64 / covered.max(1) as f64, covered)
}

fn assert_finite_unit(name: &str, img: &[f32]) {
    for (i, px) in img.chunks(4).enumerate() {
        assert!(px.iter().all(|v| v.is_finite()), "{name}: pixel {i} is {px:?}");
        assert!((0.0..=1.0).contains(&px[0]), "{name}: visibility {} at pixel {i}", px[0]);
    }
}

fn to_sun(sun: &Sun) -> Vec3 {
    -sun.direction.normalize()
}

/// Renders `scene` from `camera` with a fresh map of `settings`; returns the visibility image.
fn shadowed_image(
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

// ---------------------------------------------------------------------------------------------
// Tests.

const SIZE: u32 = 256;

/// The two views of the accuracy test: the whole scene, and a close-up of the tall box's base
/// and shadow (where the map's resolution shows).
fn accuracy_views() -> [(&'static str, Camera); 2] {
    let close =
        Camera::looking_at(Vec3::new(-1.0, 1.5, 3.0), Vec3::new(-2.4, 0.2, 0.7), 50f32.to_radians(), 1.0, 0.1, 100.0);
    [("overview", box_scene_camera()), ("close-up", close)]
}

/// Misclassified-pixel bounds per view: (LOW, HIGH, every other configuration). About 1.5x
/// the figures measured on llvmpipe (see docs/effects/shadow.md).
/// Measured: overview LOW 0.167%, HIGH 0.181%, worst other 0.226% (LOW+cull_front); close-up
/// LOW 0.334%, HIGH 0.257%, worst other 0.507% (LOW+cull_front).
const ACCURACY_BOUNDS: [(f64, f64, f64); 2] = [(0.0025, 0.0028, 0.0035), (0.005, 0.004, 0.0075)];

fn accuracy_configs() -> Vec<(String, ShadowSettings)> {
    let mut configs: Vec<(String, ShadowSettings)> =
        ShadowSettings::PRESETS.iter().map(|(n, s)| (n.to_string(), s.clone())).collect();
    configs.push(("LOW+cull_front".into(), ShadowSettings { cull_front_faces: true, ..ShadowSettings::LOW }));
    configs
}

#[test]
fn presets_match_the_ray_traced_reference() {
    with_gl(|ctx| {
        let (scene, sun) = (box_scene(), box_scene_sun());
        let mut failures = Vec::new();
        for ((view, camera), (low, high, any)) in accuracy_views().into_iter().zip(ACCURACY_BOUNDS) {
            let cpu = reference(&scene, &camera, to_sun(&sun), SIZE, SIZE);
            let shadowed = cpu.iter().filter(|r| matches!(r, Some((_, false)))).count();
            assert!(shadowed > 4000, "{view}: the reference has {shadowed} shadowed pixels");
            for (name, settings) in accuracy_configs() {
                let gpu = shadowed_image(ctx, &settings, &scene, &sun, &camera, SIZE);
                assert_finite_unit(&name, &gpu);
                let cpu = matched(&gpu, &cpu);
                let (frac, covered) = misclassified(&gpu, &cpu);
                println!("shadow accuracy {view} {name}: {:.3}% of {covered} pixels misclassified", frac * 100.0);
                assert!(covered > 40000, "{view} {name}: only {covered} covered pixels");
                let bound = match name.as_str() {
                    "LOW" => low,
                    "HIGH" => high,
                    _ => any,
                };
                if frac > bound {
                    let path = save_classification(&format!("{view}-{name}"), &gpu, &cpu);
                    let pct = (frac * 100.0, bound * 100.0);
                    failures.push(format!(
                        "{view} {name}: {:.3}% misclassified > {:.3}% ({})",
                        pct.0,
                        pct.1,
                        path.display()
                    ));
                }
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    });
}

/// Writes `shadow-NAME-actual.png`: the GPU visibility in grey, pixels the GPU lights but the
/// reference shadows in red, the reverse in blue. Returns the path.
fn save_classification(name: &str, gpu: &[f32], cpu: &[Option<bool>]) -> std::path::PathBuf {
    save_classification_sized(name, gpu, cpu, SIZE)
}
fn save_classification_sized(name: &str, gpu: &[f32], cpu: &[Option<bool>], size: u32) -> std::path::PathBuf {
    let mut img = Vec::with_capacity(gpu.len());
    for (px, r) in gpu.chunks(4).zip(cpu) {
        let v = (px[0].clamp(0.0, 1.0) * 200.0) as u8 + 30 * (px[1] > 0.5) as u8;
        img.extend_from_slice(&match (px[0] > 0.5, r) {
            (true, Some(false)) => [255, 0, 0, 255],
            (false, Some(true)) => [0, 0, 255, 255],
            _ => [v, v, v, 255],
        });
    }
    let path = glfx_tests::output_dir().join(format!("shadow-{name}-actual.png"));
    glfx_tests::compare::save_png(&path, &img, size, size);
    path
}

/// The least lit fraction any configuration may show on a plane facing the sun.
const MIN_LIT_FRACTION: f64 = 0.999;

/// Planes facing the sun, each seen by its own camera: the ground, a plane tilted to face the
/// sun, and a raised platform at the top of the light's depth range (where the depth format's
/// polygon-offset unit is smallest). The last field is the index of the plane under test,
/// which nothing shadows.
fn acne_cases() -> Vec<(&'static str, Vec<Object>, Sun, Vec3, usize)> {
    let zenith = Sun::new(Vec3::NEG_Y, Vec3::ONE, 1.0);
    let sun45 = |azimuth: f32| Sun::from_angles(45f32.to_radians(), azimuth, Vec3::ONE, 1.0);
    let tilted = Object { shape: Shape::Plane(20.0), model: Mat4::from_rotation_x(-45f32.to_radians()) };
    let platform = Object { shape: Shape::Plane(12.0), model: Mat4::from_translation(Vec3::Y * 2.0) };
    let (near, high) = (Vec3::new(0.0, 6.0, 10.0), Vec3::new(0.0, 9.0, 12.0));
    vec![
        ("ground, sun at the zenith", vec![ground(40.0)], zenith, near, 0),
        ("ground, sun at 45 degrees", vec![ground(40.0)], sun45(0.4), near, 0),
        ("plane tilted to face a 45 degree sun", vec![tilted], sun45(0.0), Vec3::new(2.0, 7.0, -8.0), 0),
        ("raised platform, sun at the zenith", vec![ground(40.0), platform], zenith, high, 1),
        ("raised platform, sun at 45 degrees", vec![ground(40.0), platform], sun45(0.4), high, 1),
    ]
}

/// The fraction of the pixels showing object `tested` that the map lights, and their count.
fn lit_fraction(gpu: &[f32], tested: usize) -> (f64, usize) {
    let on: Vec<&[f32]> = gpu.chunks(4).filter(|p| (p[1] - (tested as f32 + 1.0)).abs() < 0.25).collect();
    let lit = on.iter().filter(|p| p[0] > 0.5).count();
    (lit as f64 / on.len().max(1) as f64, on.len())
}

#[test]
fn planes_facing_the_sun_have_no_acne() {
    with_gl(|ctx| {
        for (what, objects, sun, eye, tested) in acne_cases() {
            let camera = Camera::looking_at(eye, Vec3::ZERO, 60f32.to_radians(), 1.0, 0.1, 100.0);
            let cpu = reference(&objects, &camera, to_sun(&sun), SIZE, SIZE);
            assert!(!cpu.contains(&Some((tested, false))), "{what}: the reference shadows the plane");
            // The control: with no bias at all a sloped plane must show acne, or the check is blind.
            let unbiased = ShadowSettings {
                depth_bias_constant: 0.0,
                depth_bias_slope: 0.0,
                normal_offset_texels: 0.0,
                ..ShadowSettings::LOW
            };
            let configs = ShadowSettings::PRESETS.iter().cloned().chain([("no bias (control)", unbiased)]);
            for (name, settings) in configs {
                let gpu = shadowed_image(ctx, &settings, &objects, &sun, &camera, SIZE);
                assert_finite_unit(name, &gpu);
                let (lit, count) = lit_fraction(&gpu, tested);
                println!("acne {what} {name}: {:.4}% lit of {count} pixels", lit * 100.0);
                assert!(count > 20000, "{what} {name}: the plane covers {count} pixels");
                if !name.contains("control") {
                    assert!(lit >= MIN_LIT_FRACTION, "{what} {name}: only {:.3}% lit", lit * 100.0);
                } else if what.contains("45 degrees") {
                    assert!(lit < 0.9, "{what}: {:.3}% lit without any bias, the acne check is blind", lit * 100.0);
                }
            }
        }
    });
}

/// Evaluates `shadow_visibility` at `n` points `start + i*step` with normal `normal`.
fn probe(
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

/// Largest distance, in texels of the cascade, between an occluder's base and where its shadow
/// on the ground starts (peter-panning).
const MAX_START_GAP_TEXELS: f32 = 1.0;

/// The cascade of `shadow` that shades point `p` seen by `camera`.
fn cascade_at(shadow: &ShadowMap, camera: &Camera, p: Vec3) -> usize {
    let depth = (p - camera.position).dot(camera.forward());
    shadow.cascades().iter().position(|c| depth <= c.split_far).expect("inside the last cascade")
}

#[test]
fn shadows_start_at_the_occluder_base() {
    with_gl(|ctx| {
        // The sun travels along +X; the true shadow on the line z = 0 is x in [base, end].
        let cases = [
            ("unit box, sun at 45 degrees", boxed(Vec3::new(0.0, 0.5, 0.0), Vec3::ONE, 0.0), 45f32, 0.5f32, 1.5f32),
            (
                "thin wall, sun at 20 degrees",
                boxed(Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.05, 1.0, 2.0), 0.0),
                20.0,
                0.025,
                0.025 + 1.0 / 20f32.to_radians().tan(),
            ),
        ];
        let camera = Camera::looking_at(Vec3::new(-3.0, 4.0, 6.0), Vec3::new(1.0, 0.0, 0.0), 1.0, 1.0, 0.1, 100.0);
        for (what, occluder, elevation, base, end) in cases {
            let caster = TestCaster::new(ctx, &[ground(20.0), occluder]);
            let e = elevation.to_radians();
            let sun = Sun::new(Vec3::new(e.cos(), -e.sin(), 0.0), Vec3::ONE, 1.0);
            let n = 2048;
            let step = (end + 1.0 - base) / n as f32;
            for (name, settings) in ShadowSettings::PRESETS.iter() {
                let mut shadow = ShadowMap::new(ctx, settings.clone()).unwrap();
                assert!(shadow.render(&caster, &sun, &camera));
                let vis =
                    probe(ctx, &shadow, &camera, Vec3::new(base + 0.5 * step, 0.0, 0.0), Vec3::X * step, Vec3::Y, n);
                let dark: Vec<usize> = (0..n as usize).filter(|&i| vis[i] < 0.5).collect();
                let (first, last) = (*dark.first().expect("no shadow"), *dark.last().unwrap());
                let (x_start, x_end) = (base + first as f32 * step, base + (last + 1) as f32 * step);
                let t_start = shadow.texel_world_size(cascade_at(&shadow, &camera, Vec3::X * base));
                let t_end = shadow.texel_world_size(cascade_at(&shadow, &camera, Vec3::X * end));
                let gap = (x_start - base) / t_start;
                let end_error = (x_end - end).abs() / t_end;
                // The normal offset lifts the point by (offset + kernel radius) texels, which
                // moves its lookup 1/tan(elevation) as far along the ground: the shadow's far
                // end comes that much early (plus up to 2 texels of PCF blur and rounding).
                let offset = settings.normal_offset_texels + settings.pcf.radius_texels();
                let max_end_error = offset / e.tan() + 2.0;
                println!("peter-panning {what} {name}: shadow {x_start:.4}..{x_end:.4} (true {base}..{end:.4}); start gap {gap:.2} texels, end error {end_error:.2} texels (bound {max_end_error:.2})");
                assert!(gap <= MAX_START_GAP_TEXELS, "{what} {name}: the shadow starts {gap:.2} texels from the base");
                assert!(end_error <= max_end_error, "{what} {name}: the shadow ends {end_error:.2} texels off");
                assert_eq!(dark.len(), last - first + 1, "{what} {name}: the shadow has holes");
            }
        }
    });
}

/// Misclassified-pixel bounds for the degenerate suns (zenith, 1 degree), every preset.
/// Measured at most 0.027% (3 of ~11,000 pixels) for both.
const ZENITH_MAX_MISCLASSIFIED: f64 = 0.001;
const GRAZING_MAX_MISCLASSIFIED: f64 = 0.001;

#[test]
fn zenith_and_grazing_suns_are_finite_and_close_to_the_reference() {
    with_gl(|ctx| {
        let (scene, camera) = (box_scene(), box_scene_camera());
        let suns = [
            ("zenith", Sun::new(Vec3::NEG_Y, Vec3::ONE, 1.0), ZENITH_MAX_MISCLASSIFIED),
            (
                "1 degree above the horizon",
                Sun::from_angles(1f32.to_radians(), 2.0, Vec3::ONE, 1.0),
                GRAZING_MAX_MISCLASSIFIED,
            ),
        ];
        for (what, sun, bound) in suns {
            assert!(sun.direction.is_finite());
            let cpu = reference(&scene, &camera, to_sun(&sun), 128, 128);
            for (name, settings) in ShadowSettings::PRESETS.iter() {
                let gpu = shadowed_image(ctx, settings, &scene, &sun, &camera, 128);
                assert_finite_unit(&format!("{what} {name}"), &gpu);
                let (frac, covered) = misclassified(&gpu, &matched(&gpu, &cpu));
                let lit = gpu.chunks(4).filter(|p| p[1] > 0.5 && p[0] > 0.5).count() as f64 / covered as f64;
                println!("{what} {name}: {:.1}% lit, {:.3}% misclassified", lit * 100.0, frac * 100.0);
                assert!(frac <= bound, "{what} {name}: {:.3}% misclassified > {:.3}%", frac * 100.0, bound * 100.0);
            }
            ctx.check_gl_errors().unwrap();
        }
    });
}

#[test]
fn sun_below_the_horizon_issues_no_pass_and_no_sun_light() {
    with_gl(|ctx| {
        let (scene, camera) = (box_scene(), box_scene_camera());
        let caster = TestCaster::new(ctx, &scene);
        let mut shadow = ShadowMap::new(ctx, ShadowSettings { map_size: 256, ..ShadowSettings::LOW }).unwrap();
        assert!(!shadow.is_active(), "no pass yet");
        assert!(shadow.render(&caster, &box_scene_sun(), &camera));
        assert_eq!(shadow.pass_count(), 1);
        let before = shadow.depth_texture().read_rgba_f32(0);
        assert!(before.chunks(4).any(|p| p[0] < 1.0), "the pass wrote depth");
        let fb = camera_target(ctx, 64, 64);
        for dir in [Vec3::new(0.3, 0.2, 0.1), Vec3::new(1.0, 0.0, 0.0), Vec3::Y, Vec3::new(0.0, f32::NAN, 0.0)] {
            let sun = Sun { direction: dir, color: Vec3::ONE, intensity: 1.0 };
            assert!(!shadow.render(&caster, &sun, &camera), "{dir}: the sun is not up");
            assert!(!shadow.is_active());
            assert_eq!(shadow.pass_count(), 1, "{dir}: a pass was issued");
            assert_eq!(shadow.depth_texture().read_rgba_f32(0), before, "{dir}: the map was touched");
            // A lit shader that samples anyway gets no sun light at all.
            let gpu = render_visibility(ctx, &shadow, shadow.defines(), &caster, &camera, Vec3::Y, &fb);
            assert_finite_unit("below", &gpu);
            assert!(gpu.chunks(4).filter(|p| p[1] > 0.5).all(|p| p[0] == 0.0), "{dir}: visibility is not 0");
        }
        // Back up: active again.
        assert!(shadow.render(&caster, &box_scene_sun(), &camera));
        assert_eq!(shadow.pass_count(), 2);
    });
}

#[test]
fn out_of_range_settings_are_errors_not_panics() {
    with_gl(|ctx| {
        for bad in [
            ShadowSettings { map_size: 0, ..ShadowSettings::LOW },
            ShadowSettings { cascades: 9, ..ShadowSettings::LOW },
            ShadowSettings { depth_bias_constant: -1.0, ..ShadowSettings::LOW },
        ] {
            assert!(matches!(ShadowMap::new(ctx, bad.clone()), Err(effects::EffectError::Setting { .. })), "{bad:?}");
        }
        let mut shadow = ShadowMap::new(ctx, ShadowSettings { map_size: 128, ..ShadowSettings::LOW }).unwrap();
        assert!(shadow.set_settings(ShadowSettings { cascade_lambda: 2.0, ..ShadowSettings::LOW }).is_err());
        assert_eq!(shadow.settings().map_size, 128, "a rejected change keeps the old settings");
        shadow.set_settings(ShadowSettings { map_size: 256, cascades: 3, ..ShadowSettings::LOW }).unwrap();
        assert_eq!(shadow.depth_texture().size(), (256, 256));
        assert_eq!(shadow.defines().iter().find(|d| d.0 == "SHADOW_CASCADES").unwrap().1, "3");
    });
}

// ---------------------------------------------------------------------------------------------
// Cost (run with `cargo test -p glfx-tests --test shadow -- --ignored --nocapture`).

/// A moderately complex scene: a 60 m ground, 100 boxes and 60 spheres (about 135k
/// triangles in 161 draws).
fn cost_scene() -> Vec<Object> {
    let mut objs = vec![ground(60.0)];
    for i in 0..100 {
        let (x, z) = ((i % 10) as f32 * 5.0 - 22.5, (i / 10) as f32 * 5.0 - 22.5);
        let h = 0.5 + (i * 7 % 5) as f32 * 0.6;
        objs.push(boxed(Vec3::new(x, h * 0.5, z), Vec3::new(1.2, h, 1.2), (i * 13) as f32));
    }
    for i in 0..60 {
        let (x, z) = ((i % 10) as f32 * 5.0 - 20.0, (i / 10) as f32 * 7.0 - 20.0);
        let r = 0.6 + (i % 3) as f32 * 0.3;
        let model =
            Mat4::from_translation(Vec3::new(x, r + 0.2 * (i % 4) as f32, z)) * Mat4::from_scale(Vec3::splat(2.0 * r));
        objs.push(Object { shape: Shape::Sphere, model });
    }
    objs
}

/// Wall-clock milliseconds of `f` between two `glFinish`es.
fn time_ms(f: &mut dyn FnMut()) -> f64 {
    unsafe { gl::Finish() };
    let t = Instant::now();
    f();
    unsafe { gl::Finish() };
    t.elapsed().as_secs_f64() * 1e3
}

/// Runs the closures in turn `runs` times (after one warm-up round: llvmpipe compiles shader
/// variants on first use) and returns each one's best time. Interleaving keeps a load spike
/// from other processes from landing on one closure only.
fn best_interleaved(fs: &mut [&mut dyn FnMut()], runs: usize) -> Vec<f64> {
    for f in fs.iter_mut() {
        f();
    }
    let mut best = vec![f64::INFINITY; fs.len()];
    for _ in 0..runs {
        for (b, f) in best.iter_mut().zip(fs.iter_mut()) {
            *b = b.min(time_ms(*f));
        }
    }
    best
}

#[test]
#[ignore]
fn measure_preset_cost() {
    glfx_tests::with_gl_sized(64, 64, |ctx| {
        let scene = cost_scene();
        let caster = TestCaster::new(ctx, &scene);
        let sun = box_scene_sun();
        let eye = Vec3::new(20.0, 12.0, 30.0);
        let camera = Camera::looking_at(eye, Vec3::ZERO, 60f32.to_radians(), 16.0 / 9.0, 0.1, 200.0);
        let fb = camera_target(ctx, 1280, 720);
        println!("renderer: {}", ctx.info().renderer);
        let plain = ShadowMap::new(ctx, ShadowSettings::LOW).unwrap();
        let base_shader = test_shader(ctx, "shadowtest/visibility.glsl", VISIBILITY_GLSL, Vec::new());
        for (name, settings) in ShadowSettings::PRESETS.iter() {
            let mut shadow = ShadowMap::new(ctx, settings.clone()).unwrap();
            assert!(shadow.render(&caster, &sun, &camera));
            let shader = test_shader(ctx, "shadowtest/visibility.glsl", VISIBILITY_GLSL, shadow.defines());
            let mut pass = || assert!(shadow.render(&caster, &sun, &camera));
            let mut base = || draw_visibility(&base_shader, &plain, &caster, &camera, to_sun(&sun), &fb);
            let t = best_interleaved(&mut [&mut pass, &mut base], 25);
            let mut lit = || draw_visibility(&shader, &shadow, &caster, &camera, to_sun(&sun), &fb);
            let mut base = || draw_visibility(&base_shader, &plain, &caster, &camera, to_sun(&sun), &fb);
            let l = best_interleaved(&mut [&mut lit, &mut base], 25);
            let (pass, lit, base) = (t[0], l[0], l[1]);
            println!("cost {name}: shadow pass {pass:.2} ms, sampling {:.2} ms (lit pass {lit:.2} ms, without shadows {base:.2} ms)", lit - base);
        }
    });
}
