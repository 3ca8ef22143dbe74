//! `demo bench`: the thesis's table (no effects, +PBR, +shadows, +post) with the median frame
//! time of each step and of each pass, and the CPU submit cost of batched against naive draws.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{Context as _, Result};
use gfx_core::{primitives, Camera, Material, Scene, Sun};
use gfx_gl::{gl, timing::median, Context, PassTimer};
use glam::{Mat4, Vec3};

use crate::app::{open_context, timing_mode};
use crate::presets::Preset;
use crate::renderer::{Features, Renderer};
use demo::cli::{Args, Named, PresetName};
use effects::post::PostFeatures;

/// Warm-up frames before measuring each step.
const WARMUP: usize = 3;

/// `(pass, median CPU ms, median GPU ms)`.
pub type PassRow = (String, f64, f64);

/// One row of the table.
pub struct Step {
    pub name: &'static str,
    pub frame_ms: f64,
    pub passes: Vec<PassRow>,
}

fn steps() -> Vec<(&'static str, Features)> {
    let none = PostFeatures { bloom: false, scattering: false, flare: false };
    let base = Features { lighting: false, normal_maps: false, shadows: false, post: none };
    let pbr = Features { lighting: true, normal_maps: true, ..base.clone() };
    let shadows = Features { shadows: true, ..pbr.clone() };
    let all = PostFeatures { bloom: true, scattering: true, flare: true };
    let post = Features { post: all, ..shadows.clone() };
    vec![("no effects", base), ("+PBR", pbr), ("+shadows", shadows), ("+post", post)]
}

fn measure(
    ctx: &Context,
    args: &Args,
    scene: &Scene,
    features: Features,
    frames: usize,
) -> Result<(f64, Vec<PassRow>)> {
    let timer = PassTimer::new(ctx, timing_mode(args.timing, ctx));
    let mut r = Renderer::new(ctx, scene, (args.width, args.height), features, Preset::from_args(args), timer)?;
    let mut times = Vec::new();
    for i in 0..WARMUP + frames {
        if i == WARMUP {
            r.timer.reset();
        }
        unsafe { gl::Finish() };
        let t = Instant::now();
        r.render(scene, &scene.camera)?;
        unsafe { gl::Finish() };
        if i >= WARMUP {
            times.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    let passes = r
        .timer
        .latest()
        .iter()
        .map(|p| {
            let (cpu, gpu) = r.timer.median(&p.name).unwrap_or((f64::NAN, f64::NAN));
            (p.name.clone(), cpu, gpu)
        })
        .collect();
    Ok((median(times.into_iter()), passes))
}

/// A grid of `n` small cubes over 10 materials, for the submit benchmark.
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

/// Median CPU submit ms per frame, batched and naive, for `n` objects.
fn submit_cost(ctx: &Context, n: usize) -> Result<(f64, f64)> {
    let scene = many_objects(n);
    let gpu = effects::pbr::GpuScene::new(ctx, &scene)?;
    let mut pbr = effects::pbr::Pbr::new(ctx, effects::pbr::PbrSettings::HIGH)?;
    let target = crate::renderer::ldr_target(ctx, (320, 180))?;
    let naive = effects::shader(ctx, "pbr/pbr.glsl", &[("HAS_SUN", String::new()), ("NAIVE_DRAW", String::new())])?;
    let (mut batched, mut looped) = (Vec::new(), Vec::new());
    for i in 0..WARMUP + 15 {
        unsafe { gl::Finish() };
        let t = Instant::now();
        let frame = effects::pbr::Frame { scene: &scene, camera: &scene.camera, shadow: None };
        pbr.render(&gpu, &frame, &target)?;
        let b = t.elapsed().as_secs_f64() * 1e3;
        unsafe { gl::Finish() };
        let t = Instant::now();
        naive_loop(&naive, &gpu, &scene, &target);
        let l = t.elapsed().as_secs_f64() * 1e3;
        unsafe { gl::Finish() };
        if i >= WARMUP {
            batched.push(b);
            looped.push(l);
        }
    }
    Ok((median(batched.into_iter()), median(looped.into_iter())))
}

/// The per-object loop the batching replaces: material uniforms and the object index set
/// before each of `n` draw calls.
fn naive_loop(shader: &gfx_gl::Shader, gpu: &effects::pbr::GpuScene, scene: &Scene, target: &gfx_gl::Framebuffer) {
    target.bind();
    let p = shader.bind();
    p.set_mat4("u_view_proj", &scene.camera.view_projection());
    p.set_vec3("u_camera_pos", scene.camera.position);
    if let Some(sun) = scene.sun {
        p.set_vec3("u_sun_to_light", -sun.direction);
        p.set_vec3("u_sun_radiance", sun.color * sun.intensity);
    }
    gpu.draw_naive(&p, |object| {
        let m = &scene.materials[scene.items[object].material.0 as usize];
        p.set_vec3("u_albedo", m.albedo);
        p.set_f32("u_roughness", m.roughness);
        p.set_f32("u_metallic", m.metallic);
    });
}

/// Runs the benchmark and prints (and optionally writes) the tables.
pub fn run(args: &Args, scene: Scene) -> Result<()> {
    let args = Args { headless: true, ..args.clone() };
    let ctx = open_context(&args)?;
    let frames = args.frames.unwrap_or(20) as usize;
    let mut rows = Vec::new();
    for (name, features) in steps() {
        let (frame_ms, passes) = measure(&ctx, &args, &scene, features, frames)?;
        eprintln!("{name}: {frame_ms:.2} ms");
        rows.push(Step { name, frame_ms, passes });
    }
    // Irrelevant effects cost nothing: +post with scattering and flare off. When the sun is not
    // in view this equals +post (those passes did not run); when it is, the gap is their cost.
    let bloom_only =
        Features { post: PostFeatures { bloom: true, scattering: false, flare: false }, ..steps()[3].1.clone() };
    let (frame_ms, passes) = measure(&ctx, &args, &scene, bloom_only, frames)?;
    rows.push(Step { name: "+post without scattering and flare", frame_ms, passes });
    let copy_ms = copy_cost(&ctx, (args.width, args.height), frames)?;
    let mut submit = Vec::new();
    for n in [100, 1000, 10000] {
        let (b, l) = submit_cost(&ctx, n)?;
        submit.push((n, b, l));
    }
    let info = ctx.info();
    let header = format!(
        "glfx bench | scene {} | preset {} | {}x{} | {} frames | {} | {}",
        args.scene.name(),
        args.preset.name(),
        args.width,
        args.height,
        frames,
        info.renderer,
        info.version
    );
    let mut table = markdown(&header, &rows, &submit);
    let _ = writeln!(
        table,
        "\nReference: one full-screen RGBA16F copy pass at {}x{}: {copy_ms:.3} ms (median)",
        args.width, args.height
    );
    if args.all_presets {
        table.push_str(&preset_table(&ctx, &args, &scene, frames, copy_ms)?);
    }
    println!("{table}");
    if let Some(path) = &args.json {
        let report = crate::bench_json::Report::new(&args, info, frames, &rows, &submit, copy_ms);
        std::fs::write(path, report.to_json()?).with_context(|| format!("writing --json {}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn markdown(header: &str, rows: &[Step], submit: &[(usize, f64, f64)]) -> String {
    let mut s = format!("{header}\n\n| configuration | frame (median ms) | effect's cost (ms) |\n|---|---|---|\n");
    let base = rows.first().map(|r| r.frame_ms).unwrap_or(0.0);
    for (i, r) in rows.iter().enumerate() {
        let cost = match i {
            0 => "–".to_string(),
            // Compared with +post: what scattering and flare cost in this view.
            4 => format!("{:+.2} vs +post", r.frame_ms - rows[3].frame_ms),
            _ => format!("{:+.2}", r.frame_ms - rows[i - 1].frame_ms),
        };
        let _ = writeln!(s, "| {} | {:.2} | {} |", r.name, r.frame_ms, cost);
    }
    let total = rows.get(3).map(|r| r.frame_ms).unwrap_or(base) - base;
    let _ = writeln!(s, "\nAll effects over the baseline: {total:+.2} ms");
    for r in rows {
        let _ = writeln!(s, "\n{} — per pass (median):\n\n| pass | CPU ms | GPU ms |\n|---|---|---|", r.name);
        for (name, cpu, gpu) in &r.passes {
            let _ = writeln!(s, "| {name} | {cpu:.3} | {gpu:.3} |");
        }
    }
    let _ = writeln!(s, "\nCPU submit time per frame (median ms):\n\n| objects | batched (multi-draw indirect) | naive per-object uniforms | ratio |\n|---|---|---|---|");
    for (n, b, l) in submit {
        let _ = writeln!(s, "| {n} | {b:.3} | {l:.3} | {:.1}x |", l / b.max(1e-9));
    }
    s
}

/// Median ms of one full-screen copy pass: the floor for any post effect, and the unit of the
/// relative costs in docs/EFFECTS.md.
fn copy_cost(ctx: &Context, size: (u32, u32), frames: usize) -> Result<f64> {
    let mk =
        |label: &str| gfx_gl::Framebuffer::color_target(ctx, size.0, size.1, gfx_gl::TextureFormat::Rgba16f, label);
    let (a, b) = (mk("copy-src")?, mk("copy-dst")?);
    let blit = effects::tonemap::Blit::new(ctx)?;
    let mut times = Vec::new();
    for i in 0..WARMUP + frames {
        unsafe { gl::Finish() };
        let t = Instant::now();
        blit.copy(a.color(0), &b);
        unsafe { gl::Finish() };
        if i >= WARMUP {
            times.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok(median(times.into_iter()))
}

/// Every pass's median cost for each preset with all effects on, in ms and in copy passes.
fn preset_table(ctx: &Context, args: &Args, scene: &Scene, frames: usize, copy_ms: f64) -> Result<String> {
    let all = Features { post: PostFeatures { bloom: true, scattering: true, flare: true }, ..steps()[2].1.clone() };
    let mut s = String::from("\nPer-pass cost by preset, all effects on (median ms, and x one copy pass):\n\n| pass |");
    let mut columns = Vec::new();
    for &(n, preset) in PresetName::NAMES {
        let a = Args { preset, ..args.clone() };
        let (frame, passes) = measure(ctx, &a, scene, all.clone(), frames)?;
        eprintln!("preset {n}: {frame:.2} ms");
        columns.push((frame, passes));
        let _ = write!(s, " {n} |");
    }
    let _ = writeln!(s, "\n|---|{}", "---|".repeat(columns.len()));
    let pass_names: Vec<String> = columns[0].1.iter().map(|p| p.0.clone()).collect();
    for pass in pass_names {
        let _ = write!(s, "| {pass} |");
        for (_, passes) in &columns {
            match passes.iter().find(|p| p.0 == pass) {
                Some((_, _, gpu)) => {
                    let _ = write!(s, " {gpu:.2} ({:.1}x) |", gpu / copy_ms.max(1e-9));
                }
                None => s.push_str(" – |"),
            }
        }
        s.push('\n');
    }
    let _ = write!(s, "| whole frame |");
    for (frame, _) in &columns {
        let _ = write!(s, " {frame:.2} |");
    }
    s.push('\n');
    Ok(s)
}
