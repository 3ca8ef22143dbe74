//! P3, the submit cost: what glfx asks of the driver per frame for 100 to 10,000 objects
//! (GL calls and bytes uploaded, counted by glfx-gl's `counting` layer), batched against the
//! naive per-object loop. The wall-clock time is kept, but on llvmpipe vertex shading runs
//! inside the draw call on the calling thread, so there it measures the driver, not glfx.

use std::time::Instant;

use anyhow::Result;
use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_gl::counters::{self, GlCounters};
use glfx_gl::{gl, timing::median, Context};

use super::WARMUP;

/// One row of the submit table.
#[derive(Clone, Copy, Debug)]
pub struct SubmitRow {
    /// Objects (draw items) in the scene.
    pub objects: usize,
    /// Median wall ms of the batched lit pass (multi-draw indirect).
    pub batched_ms: f64,
    /// Median wall ms of the naive per-object loop.
    pub naive_ms: f64,
    /// GL calls and bytes of one batched lit pass.
    pub batched: GlCounters,
    /// GL calls and bytes of one naive loop.
    pub naive: GlCounters,
}

/// A grid of `n` small cubes over 10 materials.
fn many_objects(n: usize) -> Scene {
    let side = (n as f32).sqrt().ceil() as usize;
    let mut s = Scene::new(Camera::looking_at(
        Vec3::new(0.0, side as f32, side as f32),
        Vec3::ZERO,
        1.0,
        16.0 / 9.0,
        0.1,
        500.0,
    ));
    let cube = s.add_mesh(primitives::cube(0.5));
    let mats: Vec<_> = (0..10)
        .map(|i| s.add_material(Material { albedo: Vec3::new(0.1 * i as f32, 0.5, 0.5), ..Material::default() }))
        .collect();
    for i in 0..n {
        let p = Vec3::new((i % side) as f32 - side as f32 / 2.0, 0.0, (i / side) as f32 - side as f32 / 2.0);
        s.add_draw(cube, mats[i % 10], Mat4::from_translation(p));
    }
    s.sun = Some(Sun::new(Vec3::new(-0.3, -1.0, -0.2).normalize(), Vec3::ONE, 3.0));
    s
}

/// Runs `f`, returning its wall ms and the GL calls and bytes it issued.
fn counted(f: impl FnOnce() -> Result<()>) -> Result<(f64, GlCounters)> {
    unsafe { gl::Finish() };
    counters::reset();
    let t = Instant::now();
    f()?;
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let c = counters::get().unwrap_or_default();
    unsafe { gl::Finish() };
    Ok((ms, c))
}

/// The submit row for `n` objects.
pub fn submit_cost(ctx: &Context, n: usize) -> Result<SubmitRow> {
    let scene = many_objects(n);
    let gpu = glfx_effects::scene::GpuScene::new(ctx, &scene)?;
    let mut pbr = glfx_effects::pbr::Pbr::new(ctx, glfx_effects::pbr::PbrSettings::HIGH)?;
    let target = crate::renderer::ldr_target(ctx, (320, 180))?;
    let naive =
        glfx_effects::shader(ctx, "pbr/pbr.glsl", &[("HAS_SUN", String::new()), ("NAIVE_DRAW", String::new())])?;
    let (mut batched, mut looped) = (Vec::new(), Vec::new());
    let mut row = SubmitRow {
        objects: n,
        batched_ms: 0.0,
        naive_ms: 0.0,
        batched: Default::default(),
        naive: Default::default(),
    };
    for i in 0..WARMUP + 15 {
        let frame = glfx_effects::pbr::Frame::new(&scene, &scene.camera, None);
        let (b, bc) = counted(|| Ok(pbr.render(&gpu, &frame, &target)?))?;
        let (l, lc) = counted(|| {
            naive_loop(&naive, &gpu, &scene, &target);
            Ok(())
        })?;
        if i >= WARMUP {
            batched.push(b);
            looped.push(l);
            (row.batched, row.naive) = (bc, lc);
        }
    }
    row.batched_ms = median(batched.into_iter());
    row.naive_ms = median(looped.into_iter());
    Ok(row)
}

/// The per-object loop the batching replaces: material uniforms and the object index set
/// before each of `n` draw calls.
fn naive_loop(
    shader: &glfx_gl::Shader,
    gpu: &glfx_effects::scene::GpuScene,
    scene: &Scene,
    target: &glfx_gl::Framebuffer,
) {
    target.bind();
    let p = shader.bind();
    p.set_mat4("u_view_proj", &scene.camera.view_projection());
    p.set_vec3("u_camera_pos", scene.camera.position);
    if let Some(sun) = scene.sun {
        p.set_vec3("u_sun_to_light", -sun.direction);
        p.set_vec3("u_sun_radiance", sun.color * sun.intensity);
    }
    draw_naive(gpu, &p, |object| {
        let m = &scene.materials[scene.items[object].material.0 as usize];
        p.set_vec3("u_albedo", m.albedo);
        p.set_f32("u_roughness", m.roughness);
        p.set_f32("u_metallic", m.metallic);
    });
}

/// The naive reference loop: `per_object(item)` (which sets that item's uniforms), one
/// `glUniform` of the object index and one draw call per object, through
/// [`GpuScene::draw_items`](glfx_effects::scene::GpuScene::draw_items). The program must be built
/// with `NAIVE_DRAW` (it declares `uniform uint u_object` and reads the object buffer as the SSBO
/// at binding 0).
fn draw_naive(gpu: &glfx_effects::scene::GpuScene, program: &glfx_gl::Program, mut per_object: impl FnMut(usize)) {
    gpu.draw_items(program, |item| {
        per_object(item);
        true
    });
}

/// The markdown table.
pub fn table(rows: &[SubmitRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "\nP3, submit: what glfx asks of the driver per lit pass (GL calls and bytes uploaded, counted),\n\
         and the wall time (median ms; on llvmpipe it includes the driver's vertex shading):\n\n\
         | objects | GL calls batched | bytes batched | GL calls naive | bytes naive | wall ms batched | wall ms naive |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {:.3} | {:.3} |",
            r.objects,
            r.batched.calls,
            r.batched.upload_bytes,
            r.naive.calls,
            r.naive.upload_bytes,
            r.batched_ms,
            r.naive_ms
        );
    }
    if let (Some(first), Some(last)) = (rows.first(), rows.last()) {
        let _ = writeln!(
            s,
            "\nBatched GL calls, {} → {} objects: {:.2}x (target ≤ 2x); bytes {} → {}.",
            first.objects,
            last.objects,
            last.batched.calls as f64 / first.batched.calls.max(1) as f64,
            first.batched.upload_bytes,
            last.batched.upload_bytes
        );
    }
    s
}
