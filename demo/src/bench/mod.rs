//! `glfx bench`: the thesis's table (no effects, +PBR, +shadows, +post) with the median frame
//! time of each step and of each pass, and the issue-8 figures from the same run:
//! - P1: with `--effects LIST`, that configuration as its own row (the peer's run is
//!   `--scene spheres --preset medium --effects shadows --dynamic-shadows`; `--only-selected`
//!   times nothing else);
//! - P2: the post chain in copy passes;
//! - P3: GL calls and bytes uploaded per frame, per row and for 100 to 10,000 objects;
//! - P4: frame time against triangles on the dragon ([`geometry`]);
//! - the level-of-detail sweep: frame time and image error per error bound ([`lod`]).

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{Context as _, Result};
use glfx_core::Scene;
use glfx_gl::counters::{self, GlCounters};
use glfx_gl::{gl, timing::median, Context, PassTimer};

use crate::app::{open_context, timing_mode};
use crate::presets::Preset;
use crate::renderer::{Features, Renderer};
use glfx::cli::{Aa, Args, Named, PresetName};
use glfx_effects::features::{BenchRow, SceneFeatures, SCENE_FEATURES};
use glfx_effects::post::{PostFeatures, Slot, STAGES};

pub mod aa;
mod aa_temporal;
mod geometry;
mod lights;
mod lod;
mod pareto;
mod submit;

pub use geometry::GeometryRow;
pub use lod::LodRow;
pub use submit::SubmitRow;

/// Warm-up frames before measuring each step.
pub(crate) const WARMUP: usize = 3;

/// `(pass, median CPU ms, median GPU ms)`.
pub type PassRow = (String, f64, f64);

/// One row of the table.
pub struct Step {
    pub name: String,
    pub frame_ms: f64,
    pub passes: Vec<PassRow>,
    /// GL calls and bytes uploaded in one frame (the last).
    pub counts: GlCounters,
    /// Median ms of one copy pass timed between this step's frames: its own unit.
    pub copy_ms: f64,
}

/// The thesis's cumulative rows: no effects, `+PBR`, one row per scene feature that declares
/// a step ([`BenchRow::Step`]: `+shadows`), `+post`.
fn steps() -> Vec<(&'static str, Features)> {
    let base =
        Features { lighting: false, normal_maps: false, scene: SceneFeatures::NONE, post: PostFeatures::NONE, msaa: 1 };
    let mut f = Features { lighting: true, normal_maps: true, ..base.clone() };
    let mut rows = vec![("no effects", base), ("+PBR", f.clone())];
    for (i, e) in SCENE_FEATURES.iter().enumerate() {
        if let BenchRow::Step(label) = e.info.bench {
            f.scene = f.scene.set_index(i, true);
            rows.push((label, f.clone()));
        }
    }
    rows.push(("+post", Features { post: PostFeatures::defaults(), ..f }));
    rows
}

/// The `+post` row's features.
fn post_step() -> Features {
    steps().pop().expect("the +post row").1
}

/// The last step before `+post`: lit, with the stepped scene features, no post.
pub(crate) fn lit_step() -> Features {
    let mut rows = steps();
    rows.truncate(rows.len() - 1);
    rows.pop().expect("a row before +post").1
}

/// A renderer after [`run_frames`].
pub(crate) struct Run {
    pub renderer: Renderer,
    /// Median frame ms.
    pub frame_ms: f64,
    /// GL calls and bytes of the last frame.
    pub counts: GlCounters,
    /// Median ms of the copy passes timed before each frame and after the last.
    pub copy_ms: f64,
}

impl Run {
    /// Every pass's `(name, median CPU ms, median GPU ms)`.
    pub fn passes(&self) -> Vec<PassRow> {
        let t = &self.renderer.timer;
        t.latest()
            .iter()
            .map(|p| {
                let (cpu, gpu) = t.median(&p.name).unwrap_or((f64::NAN, f64::NAN));
                (p.name.clone(), cpu, gpu)
            })
            .collect()
    }
}

/// Renders `frames` frames with `preset` after [`WARMUP`], each between two `glFinish`es, with
/// a copy pass timed before each frame and after the last: the machine's speed drifts, so each
/// run carries its own unit.
pub(crate) fn run_frames(
    ctx: &Context,
    args: &Args,
    preset: Preset,
    scene: &Scene,
    features: Features,
    frames: usize,
) -> Result<Run> {
    let timer = PassTimer::new(ctx, timing_mode(args.timing, ctx));
    let mut r = Renderer::new(ctx, scene, (args.width, args.height), features, preset, timer)?;
    let probe = CopyProbe::new(ctx, (args.width, args.height))?;
    let (mut times, mut copies) = (Vec::new(), Vec::new());
    let mut counts = GlCounters::default();
    let mut camera = scene.camera;
    for i in 0..WARMUP + frames {
        // `--pan`: a moving frame, for what depends on motion (motion blur).
        camera.move_local(0.0, args.pan, 0.0);
        if i == WARMUP {
            r.timer.reset();
        }
        if i >= WARMUP {
            copies.push(probe.time());
        }
        unsafe { gl::Finish() };
        counters::reset();
        let t = Instant::now();
        r.render(scene, &camera)?;
        unsafe { gl::Finish() };
        if i >= WARMUP {
            times.push(t.elapsed().as_secs_f64() * 1e3);
            counts = counters::get().unwrap_or_default();
        }
    }
    copies.push(probe.time());
    Ok(Run { renderer: r, frame_ms: median(times.into_iter()), counts, copy_ms: median(copies.into_iter()) })
}

/// [`run_frames`] with the preset of `args`: the median frame ms, every pass's medians, and the
/// last frame's GL counts.
pub(crate) fn measure(ctx: &Context, args: &Args, scene: &Scene, features: Features, frames: usize) -> Result<Step> {
    let run = run_frames(ctx, args, Preset::from_args(args), scene, features, frames)?;
    Ok(Step {
        name: String::new(),
        frame_ms: run.frame_ms,
        passes: run.passes(),
        counts: run.counts,
        copy_ms: run.copy_ms,
    })
}

fn named(name: impl Into<String>, step: Step) -> Step {
    eprintln!("{}: {:.2} ms", name.into(), step.frame_ms);
    step
}

/// The `--effects` configuration, named after its list.
fn selected(ctx: &Context, args: &Args, scene: &Scene, frames: usize) -> Result<Step> {
    let list: Vec<&str> = args.effects.iter().map(|e| e.name()).collect();
    let shadows = if args.static_shadows { "cached shadows" } else { "shadows redrawn" };
    let name =
        format!("selected: --effects {} ({shadows})", if list.is_empty() { "none".into() } else { list.join(",") });
    let mut step = measure(ctx, args, scene, Features::from_args(args), frames)?;
    step.name = name.clone();
    Ok(named(name, step))
}

/// Runs the benchmark and prints (and optionally writes) the tables.
pub fn run(args: &Args, scene: Scene) -> Result<()> {
    let args = Args { headless: true, ..args.clone() };
    let ctx = open_context(&args)?;
    let frames = args.frames.unwrap_or(20) as usize;
    let mut rows = Vec::new();
    if args.effects_given || args.only_selected {
        rows.push(selected(&ctx, &args, &scene, frames)?);
    }
    let full = !args.only_selected;
    if full {
        for (name, features) in steps() {
            let step = measure(&ctx, &args, &scene, features, frames)?;
            rows.push(named(name, Step { name: name.into(), ..step }));
        }
        // Irrelevant effects cost nothing: +post with the stages that need the sun (and depth)
        // off. When the sun is not in view this equals +post (those passes did not run); when
        // it is, the gap is their cost.
        let sun = sun_stages();
        let post = sun.iter().fold(PostFeatures::defaults(), |f, n| f.set(n, false).expect("registered"));
        let step = measure(&ctx, &args, &scene, Features { post, ..post_step() }, frames)?;
        let name = format!("+post without {}", sun.join(" and "));
        rows.push(named(&name, Step { name: name.clone(), ..step }));
        rows.extend(on_post_rows(&ctx, &args, &scene, frames)?);
    }
    let copy_ms = copy_cost(&ctx, (args.width, args.height), frames)?;
    let mut submit = Vec::new();
    let (mut geometry, mut lods, mut lights, mut casters) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    if full && args.scene == glfx::cli::SceneName::Lights && args.model.is_none() {
        lights = lights::sweep(&ctx, &args, &lit_step(), frames)?;
        casters = lights::shadow_sweep(&ctx, &args, &lit_step(), frames)?;
    }
    if full {
        for n in [100, 1000, 10000] {
            submit.push(submit::submit_cost(&ctx, n)?);
        }
        geometry = geometry::run(&ctx, &args, &lit_step(), frames)?;
        lods = lod::sweep(&ctx, &args, &scene, &lit_step(), frames)?;
    }
    let info = ctx.info();
    let header = format!(
        "glfx bench | scene {} | preset {} | {}x{} | {} frames | {} | {} | CPU: {}",
        args.scene.name(),
        args.preset.name(),
        args.width,
        args.height,
        frames,
        info.renderer,
        info.version,
        crate::cpu::CpuInfo::detect().summary()
    );
    let mut table = markdown(&header, &rows);
    let _ = writeln!(table, "{}", copy_reference(&rows, (args.width, args.height), copy_ms));
    if full {
        table.push_str(&post_in_copies(&rows));
        table.push_str(&submit::table(&submit));
        table.push_str(&geometry::table(&geometry));
        table.push_str(&lod::table(&lods));
        table.push_str(&lights::table(&lights));
        table.push_str(&lights::shadow_table(&casters));
    }
    if args.all_presets {
        table.push_str(&preset_table(&ctx, &args, &scene, frames)?);
        let points = pareto::measure(&ctx, &args, &scene, frames)?;
        table.push_str(&pareto::table(&points, copy_ms));
        let path = args.plot.clone().unwrap_or_else(|| "pareto.svg".into());
        let title = format!(
            "glfx: cost against error, scene {}, {}x{}, {}",
            args.scene.name(),
            args.width,
            args.height,
            info.renderer
        );
        pareto::write(&path, &pareto::svg(&points, copy_ms, &title))?;
        eprintln!("wrote {}", path.display());
    }
    println!("{table}");
    if let Some(path) = &args.json {
        let report =
            crate::bench_json::Report::new(&args, info, frames, &rows, &submit, &geometry, copy_ms).with_lod(&lods);
        std::fs::write(path, report.to_json()?).with_context(|| format!("writing --json {}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The rows on top of `+post`: each anti-aliasing method, each stage that is off by default and
/// in no group, and each scene feature with a row of its own.
fn on_post_rows(ctx: &Context, args: &Args, scene: &Scene, frames: usize) -> Result<Vec<Step>> {
    let mut rows = Vec::new();
    // Each anti-aliasing method on top of +post.
    for aa in aa::supported(ctx).filter(|a| *a != Aa::NONE) {
        let post = match aa.stage {
            Some(i) => PostFeatures::defaults().set(STAGES[i].info.name, true).expect("registered"),
            None => PostFeatures::defaults(),
        };
        let step = measure(ctx, args, scene, Features { post, msaa: aa.msaa, ..post_step() }, frames)?;
        let name = format!("+post +{}", aa.name());
        rows.push(named(&name, Step { name: name.clone(), ..step }));
    }
    // Each stage that is off by default and in no group (the lens's) on top of +post.
    for e in STAGES.iter().filter(|e| e.info.group.is_none() && !e.info.on_by_default) {
        let post = PostFeatures::defaults().set(e.info.name, true).expect("registered");
        let step = measure(ctx, args, scene, Features { post, ..post_step() }, frames)?;
        let name = format!("+post +{}", e.info.name);
        rows.push(named(&name, Step { name: name.clone(), ..step }));
    }
    // Each scene feature with a row of its own ([`BenchRow::OnPost`]) on top of +post.
    for (i, e) in SCENE_FEATURES.iter().enumerate().filter(|(_, e)| e.info.bench == BenchRow::OnPost) {
        let post = post_step();
        let features = Features { scene: post.scene.set_index(i, true), ..post };
        let step = measure(ctx, args, scene, features, frames)?;
        let name = format!("+post +{}", e.info.name);
        rows.push(named(&name, Step { name: name.clone(), ..step }));
    }
    Ok(rows)
}

/// The default stages that need the scene depth: the sun's, which draw nothing with the sun
/// out of view.
fn sun_stages() -> Vec<&'static str> {
    let needs_depth = |n: &&str| STAGES.iter().any(|e| e.info.name == *n && e.info.needs.depth);
    PostFeatures::defaults().names().filter(needs_depth).collect()
}

/// The copy pass: each step's own figure (timed between its frames) and their spread, and the
/// figure timed once on its own (`alone`, the unit of the Pareto table and the AA still).
fn copy_reference(rows: &[Step], size: (u32, u32), alone: f64) -> String {
    let figures: Vec<f64> = rows.iter().map(|r| r.copy_ms).collect();
    let (lo, hi) = figures.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &c| (lo.min(c), hi.max(c)));
    let mut s = format!("\nReference: one full-screen RGBA16F copy pass at {}x{}:", size.0, size.1);
    if !figures.is_empty() {
        let mid = median(figures.iter().copied());
        let _ = write!(s, " {mid:.3} ms median over the steps (each timed between its own frames; {lo:.3}-{hi:.3}),");
    }
    let _ = write!(s, " {alone:.3} ms timed alone");
    s
}

/// P2: the post chain's passes in units of one copy pass (the +post row, in its own copy figure).
fn post_in_copies(rows: &[Step]) -> String {
    let Some(post) = rows.iter().find(|r| r.name == "+post") else { return String::new() };
    let copy_ms = post.copy_ms;
    let post_passes: Vec<&str> = STAGES
        .iter()
        .filter(|e| e.info.slot == Slot::Layer)
        .flat_map(|e| e.info.passes.iter().copied())
        .chain(["tonemap"])
        .collect();
    let mut s = String::from(
        "\nP2, the post chain in copy passes (+post row, GPU ms / the row's copy ms):\n\n| pass | ms | copies |\n|---|---|---|\n",
    );
    let mut total = 0.0;
    for (name, _, gpu) in post.passes.iter().filter(|p| post_passes.iter().any(|n| p.0.starts_with(n))) {
        total += gpu;
        let _ = writeln!(s, "| {name} | {gpu:.2} | {:.1} |", gpu / copy_ms.max(1e-9));
    }
    let _ = writeln!(s, "| whole chain | {total:.2} | {:.1} |", total / copy_ms.max(1e-9));
    let sun = sun_stages();
    if !post.passes.iter().any(|p| sun.iter().any(|n| p.0.starts_with(n))) {
        let _ = writeln!(
            s,
            "\nThe sun is not in view, so {} drew nothing; face it with --camera for P2.",
            sun.join(" and ")
        );
    }
    s
}

fn markdown(header: &str, rows: &[Step]) -> String {
    let mut s = format!(
        "{header}\n\n| configuration | frame (median ms) | effect's cost (ms) | GL calls | bytes uploaded |\n|---|---|---|---|---|\n"
    );
    let ms = |name: &str| rows.iter().find(|r| r.name == name).map(|r| r.frame_ms);
    let order: Vec<&str> = steps().iter().map(|(n, _)| *n).collect();
    for r in rows {
        let cost = match order.iter().position(|n| *n == r.name) {
            Some(i) if i > 0 => ms(order[i - 1]).map(|p| format!("{:+.2}", r.frame_ms - p)),
            // Compared with +post: what the sun's stages, or an AA method, cost in this view.
            _ if r.name.starts_with("+post ") => ms("+post").map(|p| format!("{:+.2} vs +post", r.frame_ms - p)),
            _ => None,
        };
        let cost = cost.unwrap_or_else(|| "–".into());
        let _ =
            writeln!(s, "| {} | {:.2} | {cost} | {} | {} |", r.name, r.frame_ms, r.counts.calls, r.counts.upload_bytes);
    }
    if let (Some(base), Some(post)) = (ms("no effects"), ms("+post")) {
        let _ = writeln!(s, "\nAll effects over the baseline: {:+.2} ms", post - base);
    }
    for r in rows {
        let _ = writeln!(s, "\n{} — per pass (median):\n\n| pass | CPU ms | GPU ms |\n|---|---|---|", r.name);
        for (name, cpu, gpu) in &r.passes {
            let _ = writeln!(s, "| {name} | {cpu:.3} | {gpu:.3} |");
        }
    }
    s
}

/// One full-screen RGBA16F copy pass: the floor for any post effect, and the unit of the
/// relative costs in docs/EFFECTS.md.
pub(crate) struct CopyProbe {
    src: glfx_gl::Framebuffer,
    dst: glfx_gl::Framebuffer,
    blit: glfx_effects::tonemap::Blit,
}

impl CopyProbe {
    pub(crate) fn new(ctx: &Context, size: (u32, u32)) -> Result<CopyProbe> {
        let mk = |label: &str| {
            glfx_gl::Framebuffer::color_target(ctx, size.0, size.1, glfx_gl::TextureFormat::Rgba16f, label)
        };
        Ok(CopyProbe { src: mk("copy-src")?, dst: mk("copy-dst")?, blit: glfx_effects::tonemap::Blit::new(ctx)? })
    }

    /// Ms of one copy, between two `glFinish`es.
    pub(crate) fn time(&self) -> f64 {
        unsafe { gl::Finish() };
        let t = Instant::now();
        self.blit.copy(self.src.color(0), &self.dst);
        unsafe { gl::Finish() };
        t.elapsed().as_secs_f64() * 1e3
    }
}

/// Median ms of one copy pass over `frames` copies after [`WARMUP`].
pub(crate) fn copy_cost(ctx: &Context, size: (u32, u32), frames: usize) -> Result<f64> {
    let probe = CopyProbe::new(ctx, size)?;
    let times: Vec<f64> = (0..WARMUP + frames).map(|_| probe.time()).collect();
    Ok(median(times.into_iter().skip(WARMUP)))
}

/// Every pass's median cost for each preset with all effects on, in ms and in copy passes.
fn preset_table(ctx: &Context, args: &Args, scene: &Scene, frames: usize) -> Result<String> {
    let all = post_step();
    let mut s = String::from("\nPer-pass cost by preset, all effects on (median ms, and x one copy pass):\n\n| pass |");
    let mut columns = Vec::new();
    for &(n, preset) in PresetName::NAMES {
        let a = Args { preset, ..args.clone() };
        let Step { frame_ms: frame, passes, copy_ms, .. } = measure(ctx, &a, scene, all.clone(), frames)?;
        eprintln!("preset {n}: {frame:.2} ms");
        columns.push((frame, passes, copy_ms));
        let _ = write!(s, " {n} |");
    }
    let _ = writeln!(s, "\n|---|{}", "---|".repeat(columns.len()));
    let pass_names: Vec<String> = columns[0].1.iter().map(|p| p.0.clone()).collect();
    for pass in pass_names {
        let _ = write!(s, "| {pass} |");
        for (_, passes, copy_ms) in &columns {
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
    for (frame, _, _) in &columns {
        let _ = write!(s, " {frame:.2} |");
    }
    let _ = write!(s, "\n| copy pass (its unit) |");
    for (_, _, copy_ms) in &columns {
        let _ = write!(s, " {copy_ms:.3} |");
    }
    s.push('\n');
    Ok(s)
}
