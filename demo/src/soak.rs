//! `glfx soak --frames N`: the default scene, headless, for N frames. Every few frames one step
//! of a cycle runs: resizes (1x1, 0x0, back, and 4096x2160 in the second cycle), every effect
//! toggled, every tone mapper and preset, and the sky shader reloaded broken and then good from
//! a temporary `--shader-dir`. Each cycle ends in the start state, where the GL live-object
//! count must equal its start value; RSS must not grow by more than 1% after the warm-up (the
//! first two cycles). Every 500 frames it prints the object count, RSS and GL errors.

use std::path::PathBuf;

use anyhow::{bail, Context as _, Result};
use glfx::cli::{Args, Effect, Named, PresetName, ToneMapper};
use glfx_core::Scene;
use glfx_gl::{Context, PassTimer};

use crate::app::{open_context, timing_mode};
use crate::presets::{operator, Preset};
use crate::renderer::{Features, Renderer};

/// Frames between two steps.
const STEP_FRAMES: u64 = 5;
/// Frames between two reports.
const REPORT_FRAMES: u64 = 500;
/// Cycles before the RSS baseline is taken.
const WARMUP_CYCLES: u64 = 2;
/// RSS is the least of this many last cycle ends.
const SETTLE_CYCLES: usize = 3;
/// The largest allowed RSS growth after the warm-up.
const MAX_RSS_GROWTH: f64 = 0.01;
/// The hot-reloaded shader and its good text.
const SHADER_NAME: &str = "sky/sky.glsl";

/// The sky shader's embedded source (the file the soak breaks and mends under the override).
fn sky_source() -> &'static str {
    glfx_effects::SHADERS.iter().flat_map(|f| f.iter()).find(|(n, _)| *n == SHADER_NAME).map_or("", |(_, s)| s)
}

/// One perturbation.
#[derive(Clone, Copy, Debug)]
enum Step {
    Resize(u32, u32),
    ResizeBack,
    /// Turns the effect off if it is on, on if it is off.
    EffectFlip(Effect),
    EffectsBack,
    ToneMapper(ToneMapper),
    ToneMapperBack,
    Preset(PresetName),
    PresetBack,
    Shader {
        broken: bool,
    },
    /// Compares the object count with the previous checkpoint of the same cycle.
    Checkpoint,
}

/// Resizes, effect flips, tone mappers and a shader reload, ending in the start state.
fn perturb(s: &mut Vec<Step>, big: bool) {
    s.extend([Step::Resize(1, 1), Step::Resize(0, 0), Step::ResizeBack]);
    if big {
        s.extend([Step::Resize(4096, 2160), Step::ResizeBack]);
    }
    s.push(Step::Shader { broken: true });
    s.extend(Effect::every().map(Step::EffectFlip));
    s.push(Step::EffectsBack);
    s.push(Step::Shader { broken: false });
    s.extend(ToneMapper::NAMES.iter().map(|&(_, t)| Step::ToneMapper(t)));
    s.push(Step::ToneMapperBack);
}

/// The steps of cycle `n`. The perturbations run twice on one renderer: the first pass may
/// create objects that are kept for reuse (a tone mapper's program), the second must create
/// none, which the checkpoints compare. Then every other preset, and back: a new renderer, so
/// the cycle ends with the object count of the first frame.
fn cycle(n: u64, start: PresetName) -> Vec<Step> {
    let mut s = Vec::new();
    perturb(&mut s, n == 1);
    s.push(Step::Checkpoint);
    perturb(&mut s, false);
    s.push(Step::Checkpoint);
    s.extend(PresetName::NAMES.iter().filter(|(_, p)| *p != start).map(|&(_, p)| Step::Preset(p)));
    s.push(Step::PresetBack);
    s
}

/// The soak's state: the renderer and what the steps change.
struct Soak<'a> {
    ctx: Context,
    args: &'a Args,
    scene: Scene,
    renderer: Renderer,
    shader_dir: PathBuf,
}

impl Soak<'_> {
    fn renderer(ctx: &Context, args: &Args, scene: &Scene, preset: PresetName, size: (u32, u32)) -> Result<Renderer> {
        let timer = PassTimer::new(ctx, timing_mode(args.timing, ctx));
        let preset = Preset::from_args(&Args { preset, ..args.clone() });
        Renderer::new(ctx, scene, size, Features::from_args(args), preset, timer)
    }

    fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.renderer.resize(size)?;
        if size.0 > 0 && size.1 > 0 {
            self.scene.camera.set_viewport(size.0, size.1);
        }
        Ok(())
    }

    fn apply(&mut self, step: Step) -> Result<()> {
        let base = (self.args.width, self.args.height);
        let f = &mut self.renderer.features;
        match step {
            Step::EffectFlip(e) => f.flip(e),
            Step::EffectsBack => *f = Features::from_args(self.args),
            _ => {}
        }
        match step {
            Step::Resize(w, h) => self.resize((w, h))?,
            Step::ResizeBack => self.resize(base)?,
            Step::EffectFlip(_) | Step::EffectsBack | Step::Checkpoint => {}
            Step::ToneMapper(t) => self.set_operator(operator(t))?,
            Step::ToneMapperBack => {
                let t = Preset::from_args(self.args).post.tonemap.operator;
                self.set_operator(t)?
            }
            Step::Preset(p) => self.rebuild(p)?,
            Step::PresetBack => self.rebuild(self.args.preset)?,
            Step::Shader { broken } => self.write_shader(broken)?,
        }
        Ok(())
    }

    fn set_operator(&mut self, op: glfx_effects::tonemap::Operator) -> Result<()> {
        let post = self.renderer.post();
        let t = glfx_effects::tonemap::TonemapSettings { operator: op, ..post.settings().tonemap.clone() };
        Ok(post.set_tonemap(t)?)
    }

    /// A new renderer for `preset`; the old one and every GL object it held are dropped.
    fn rebuild(&mut self, preset: PresetName) -> Result<()> {
        let features = self.renderer.features.clone();
        let size = (self.args.width, self.args.height);
        self.renderer = Soak::renderer(&self.ctx, self.args, &self.scene, preset, size)?;
        self.renderer.features = features;
        Ok(())
    }

    /// Writes the sky shader into the override folder: broken (a `#error`) or good.
    fn write_shader(&self, broken: bool) -> Result<()> {
        let (name, good) = (SHADER_NAME, sky_source());
        let text = if broken { format!("{good}\n#error soak: broken on purpose\n") } else { good.to_string() };
        let path = self.shader_dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))
    }
}

/// Resident set size in bytes, from `/proc/self/statm` (pages of 4 KiB), after glibc has given
/// its free heap memory back to the system: what is measured is the memory in use, not the
/// allocator's cache (a freed 64 MiB arena heap otherwise lingers for a few cycles).
fn rss_bytes() -> u64 {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn malloc_trim(pad: usize) -> i32;
        }
        // SAFETY: glibc's malloc_trim takes no pointers and may be called at any time.
        unsafe { malloc_trim(0) };
    }
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    statm.split_whitespace().nth(1).and_then(|p| p.parse::<u64>().ok()).unwrap_or(0) * 4096
}

fn mib(bytes: u64) -> f64 {
    bytes as f64 / (1024.0 * 1024.0)
}

/// Runs the soak; an error (exit code 1) on a leak, RSS growth or GL error.
pub fn run(args: &Args, scene: Scene) -> Result<()> {
    let frames = args.frames.context("soak needs --frames")?;
    let shader_dir = std::env::temp_dir().join(format!("glfx-soak-{}", std::process::id()));
    std::fs::create_dir_all(&shader_dir).with_context(|| format!("creating {}", shader_dir.display()))?;
    let result = soak(args, scene, frames, shader_dir.clone());
    let _ = std::fs::remove_dir_all(&shader_dir);
    result
}

fn soak(args: &Args, scene: Scene, frames: u64, shader_dir: PathBuf) -> Result<()> {
    let args = Args { headless: true, shader_dir: Some(shader_dir.clone()), ..args.clone() };
    std::fs::create_dir_all(shader_dir.join("sky"))?;
    std::fs::write(shader_dir.join(SHADER_NAME), sky_source())?;
    let ctx = open_context(&args)?;
    let renderer = Soak::renderer(&ctx, &args, &scene, args.preset, (args.width, args.height))?;
    let mut s = Soak { ctx: ctx.clone(), args: &args, scene, renderer, shader_dir };
    let window = ctx.window().context("the soak's context has no SDL window")?;
    let mut monitor = Monitor::default();
    let (mut n, mut steps, mut step_i) = (0u64, cycle(0, args.preset), 0usize);
    for frame in 0..frames {
        if frame > 0 && frame % STEP_FRAMES == 0 {
            if step_i == steps.len() {
                monitor.end_of_cycle(&ctx, n, frame)?;
                (n, step_i) = (n + 1, 0);
                steps = cycle(n, args.preset);
            }
            match steps[step_i] {
                Step::Checkpoint => monitor.checkpoint(&ctx, n, frame)?,
                step => s.apply(step)?,
            }
            step_i += 1;
        }
        ctx.poll_shaders();
        let camera = s.scene.camera;
        s.renderer.render(&s.scene, &camera)?;
        window.swap();
        if frame == 0 {
            monitor.start(&ctx);
        }
        if (frame + 1) % REPORT_FRAMES == 0 || frame + 1 == frames {
            monitor.report(&ctx, frame + 1)?;
        }
    }
    monitor.summary(&ctx, frames, n)
}

/// The figures the soak checks.
#[derive(Default)]
struct Monitor {
    start_objects: i64,
    checkpoint: Option<i64>,
    start_rss: u64,
    warm_rss: Option<u64>,
    recent_rss: Vec<u64>,
    settled_rss: u64,
    end_objects: i64,
    max_rss: u64,
    gl_errors: u64,
}

impl Monitor {
    fn start(&mut self, ctx: &Context) {
        (self.start_objects, self.start_rss) = (ctx.live_objects(), rss_bytes());
        println!("soak start: {} GL objects, RSS {:.1} MiB", self.start_objects, mib(self.start_rss));
        let flips: Vec<&str> = Effect::every().map(Effect::name).collect();
        println!("soak flips each cycle: {}", flips.join(", "));
    }

    /// The first checkpoint of a cycle records the object count, the second compares.
    fn checkpoint(&mut self, ctx: &Context, n: u64, frame: u64) -> Result<()> {
        let objects = ctx.live_objects();
        match self.checkpoint.take() {
            None => self.checkpoint = Some(objects),
            Some(first) if first != objects => bail!(
                "soak: cycle {n} (frame {frame}): {objects} GL objects after the second pass, {first} after the first"
            ),
            Some(_) => {}
        }
        Ok(())
    }

    /// Called in the start state after cycle `n`.
    fn end_of_cycle(&mut self, ctx: &Context, n: u64, frame: u64) -> Result<()> {
        let objects = ctx.live_objects();
        if objects != self.start_objects {
            bail!(
                "soak: after cycle {n} (frame {frame}) {objects} GL objects are alive, {} at the start",
                self.start_objects
            );
        }
        self.end_objects = objects;
        // The driver frees deleted resources once the GPU (llvmpipe's threads) is done with them.
        unsafe { glfx_gl::gl::Finish() };
        let rss = rss_bytes();
        self.max_rss = self.max_rss.max(rss);
        self.recent_rss.push(rss);
        if self.recent_rss.len() > SETTLE_CYCLES {
            self.recent_rss.remove(0);
        }
        // A leak raises every sample; a transient peak (a driver's deferred free) only one.
        let settled = self.recent_rss.iter().copied().min().unwrap_or(rss);
        self.settled_rss = settled;
        match self.warm_rss {
            None if n + 1 >= WARMUP_CYCLES => self.warm_rss = Some(settled),
            Some(warm) if settled as f64 > warm as f64 * (1.0 + MAX_RSS_GROWTH) => bail!(
                "soak: RSS grew from {:.1} MiB after the warm-up to {:.1} MiB (the least of the last {SETTLE_CYCLES} cycle ends) after cycle {n} (limit +{}%)",
                mib(warm),
                mib(settled),
                MAX_RSS_GROWTH * 100.0
            ),
            _ => {}
        }
        Ok(())
    }

    fn report(&mut self, ctx: &Context, frame: u64) -> Result<()> {
        let errors = match ctx.check_gl_errors() {
            Ok(()) => "none".to_string(),
            Err(e) => {
                self.gl_errors += 1;
                e.lines().next().unwrap_or("").to_string()
            }
        };
        let rss = rss_bytes();
        println!("soak frame {frame}: {} GL objects, RSS {:.1} MiB, GL errors: {errors}", ctx.live_objects(), mib(rss));
        Ok(())
    }

    fn summary(&self, ctx: &Context, frames: u64, cycles: u64) -> Result<()> {
        let warm = self.warm_rss.map_or("-".into(), |w| format!("{:.1} MiB", mib(w)));
        println!(
            "soak done: {frames} frames, {cycles} full cycles; GL objects {} at the start, {} at the last cycle end, \
             {} now; RSS {:.1} MiB at the start, {warm} after the warm-up, {:.1} MiB at the last cycle ends \
             (highest single cycle end {:.1} MiB), {:.1} MiB now; {} reports with GL errors",
            self.start_objects,
            self.end_objects,
            ctx.live_objects(),
            mib(self.start_rss),
            mib(self.settled_rss),
            mib(self.max_rss),
            mib(rss_bytes()),
            self.gl_errors
        );
        if self.gl_errors > 0 {
            bail!("soak: GL errors were reported");
        }
        Ok(())
    }
}
