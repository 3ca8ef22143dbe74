//! The window loop: events, a fixed-rate update tick decoupled from rendering, the title.

use std::time::{Duration, Instant};

use anyhow::{Context as _, Result};
use glam::Mat4;
use glfx_gl::{Context, ContextConfig, PassTimer, SdlWindow, TimingMode};
use sdl2::event::{Event, WindowEvent};
use sdl2::keyboard::{Keycode, Mod};

use crate::input::FlyInput;
use crate::presets::Preset;
use crate::renderer::{Features, Renderer};
use glfx::cli::{Args, DebugView, Effect, SceneName, Timing};

/// Picks the timing mode from `--timing` and the renderer.
pub fn timing_mode(flag: Timing, ctx: &Context) -> TimingMode {
    match flag {
        Timing::Sync => TimingMode::Sync,
        Timing::Async => TimingMode::Async,
        Timing::Off => TimingMode::Off,
        Timing::Auto => TimingMode::auto(ctx.info()),
    }
}

/// Opens the context (window or headless) and adds the shader override folder (checked to be a
/// folder by `cli::check_files`).
pub fn open_context(args: &Args) -> Result<Context> {
    let config = if args.headless {
        ContextConfig::headless(args.width, args.height)
    } else {
        ContextConfig::windowed("glfx", args.width, args.height)
    };
    let ctx = Context::new(&config).context("creating the OpenGL 4.3 context")?;
    let driver = ctx.window().map_or("none", |w| w.video().current_video_driver());
    eprintln!("GL: {} | {} | {} | video driver: {driver}", ctx.info().renderer, ctx.info().version, ctx.info().vendor);
    if let Some(dir) = &args.shader_dir {
        ctx.shaders().borrow_mut().set_override_root(dir);
    }
    Ok(ctx)
}

/// The SDL window of a context made by [`open_context`].
fn window(ctx: &Context) -> Result<&SdlWindow> {
    ctx.window().context("the demo's GL context has no SDL window")
}

/// The fixed update tick, decoupled from rendering: how many ticks of `dt` are due.
struct FixedTick {
    dt: Duration,
    last: Instant,
    lag: Duration,
}

impl FixedTick {
    fn new(rate_hz: f64) -> FixedTick {
        FixedTick { dt: Duration::from_secs_f64(1.0 / rate_hz), last: Instant::now(), lag: Duration::ZERO }
    }

    /// Ticks due since the last call.
    fn due(&mut self) -> u32 {
        let now = Instant::now();
        self.lag += now - self.last;
        self.last = now;
        let mut n = 0;
        while self.lag >= self.dt {
            self.lag -= self.dt;
            n += 1;
        }
        n
    }
}

/// The `cube` scene's rotation, advanced per tick.
pub(crate) fn spin_cube(scene: &mut glfx_core::Scene, angle: &mut f32, dt: f32) {
    *angle += dt * 0.8;
    scene.items[0].transform = Mat4::from_rotation_y(*angle) * Mat4::from_rotation_x(*angle * 0.5);
}

/// Runs the showcase until Esc, the window closes, or `--frames` frames were drawn.
pub fn run(args: &Args, mut scene: glfx_core::Scene) -> Result<()> {
    let ctx = open_context(args)?;
    let timer = PassTimer::new(&ctx, timing_mode(args.timing, &ctx));
    let features = Features::from_args(args);
    let mut renderer =
        Renderer::new(&ctx, &scene, (args.width, args.height), features, Preset::from_args(args), timer)?;
    apply_debug_flag(&args.debug, &mut renderer)?;
    renderer.debug.feature_view = args.debug_feature.map(|i| Effect::Feature(i).name());
    let mut events = window(&ctx)?.sdl().event_pump().map_err(anyhow::Error::msg)?;
    let (mut input, mut clock) = (FlyInput::new(), FixedTick::new(args.tick_rate));
    let animated = args.scene == SceneName::Cube && args.model.is_none();
    let (mut frames, mut title_at, mut frame_times, mut spin) = (0u64, Instant::now(), Vec::new(), 0.0f32);
    let mut shown = Instant::now();
    'frames: while args.frames.is_none_or(|n| frames < n) {
        for event in events.poll_iter() {
            if !handle_event(&event, &ctx, &mut renderer, &mut input, &mut scene)? {
                break 'frames;
            }
        }
        for _ in 0..clock.due() {
            let dt = clock.dt.as_secs_f32();
            input.tick(&events.keyboard_state(), &mut scene.camera, dt);
            if animated {
                spin_cube(&mut scene, &mut spin, dt);
            }
        }
        if animated {
            renderer.gpu_scene().update_transforms(&scene);
        }
        ctx.poll_shaders();
        let start = Instant::now();
        // What adapts over time (auto exposure) follows the frame interval; a scripted run
        // (`--frames`) is a 60 Hz film, the same on any machine.
        let interval = if args.frames.is_some() { 1.0 / 60.0 } else { shown.elapsed().as_secs_f32() };
        shown = start;
        renderer.post().set_frame_time(interval);
        let camera = scene.camera;
        renderer.render(&scene, &camera)?;
        window(&ctx)?.swap();
        frame_times.push(start.elapsed().as_secs_f64());
        frames += 1;
        if title_at.elapsed() > Duration::from_millis(500) {
            let fps = update_title(&ctx, &renderer, &mut frame_times);
            renderer.hud = vec![format!("{fps:.1} FPS ({:.2} ms)   tick {} Hz", 1e3 / fps.max(1e-9), args.tick_rate)];
            title_at = Instant::now();
        }
    }
    if let (Some(path), true) = (&args.screenshot, args.frames.is_some_and(|n| frames >= n)) {
        save_screenshot(&renderer, path)?;
    }
    print_camera(&scene.camera);
    if let Some(ae) = renderer.post().stage::<glfx_effects::exposure::AutoExposure>() {
        let r = ae.reading();
        println!("auto exposure: {:.5} (EV100 {:.2}, metered {:.2})", r.exposure, r.ev, r.metered_ev);
    }
    Ok(())
}

fn apply_debug_flag(views: &[DebugView], r: &mut Renderer) -> Result<()> {
    use glfx_effects::debug::VertexAttribute as A;
    for v in views {
        match v {
            DebugView::NanInf => {
                r.post().toggle_nan_view()?;
            }
            DebugView::Hud => r.debug.hud = true,
            DebugView::Normals => r.debug.vertex = Some(A::Normal),
            DebugView::Tangents => r.debug.vertex = Some(A::Tangent),
            DebugView::Bitangents => r.debug.vertex = Some(A::Bitangent),
            DebugView::Uvs => r.debug.vertex = Some(A::Uv),
            DebugView::Tbn => r.debug.tbn = true,
            DebugView::Buffers => r.debug.buffers = true,
        }
    }
    Ok(())
}

/// The final pose, in `--camera` syntax (scripts compare it with the start).
fn print_camera(c: &glfx_core::Camera) {
    let p = c.position;
    println!("camera: {:.3},{:.3},{:.3},{:.2},{:.2}", p.x, p.y, p.z, c.yaw.to_degrees(), c.pitch.to_degrees());
}

fn update_title(ctx: &Context, r: &Renderer, frame_times: &mut Vec<f64>) -> f64 {
    if frame_times.is_empty() {
        return 0.0;
    }
    let avg = frame_times.iter().sum::<f64>() / frame_times.len() as f64;
    frame_times.clear();
    let cpu: f64 = r.timer.latest().iter().map(|t| t.cpu_ms).sum();
    let gpu: f64 = r.timer.latest().iter().filter_map(|t| t.gpu_ms).sum();
    let fps = 1.0 / avg.max(1e-9);
    if let Some(w) = ctx.window() {
        w.set_title(&format!(
            "glfx | {fps:.0} FPS | frame {:.0} us | CPU {:.0} us | GPU {:.0} us",
            avg * 1e6,
            cpu * 1e3,
            gpu * 1e3
        ));
    }
    fps
}

/// Writes the last frame as a PNG.
pub fn save_screenshot(r: &Renderer, path: &std::path::Path) -> Result<()> {
    let (w, h, px) = r.read_frame();
    image::save_buffer(path, &px, w, h, image::ExtendedColorType::Rgba8)
        .with_context(|| format!("writing screenshot {}", path.display()))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// Handles one event; false means quit.
fn handle_event(
    event: &Event,
    ctx: &Context,
    r: &mut Renderer,
    input: &mut FlyInput,
    scene: &mut glfx_core::Scene,
) -> Result<bool> {
    match event {
        Event::Quit { .. } => return Ok(false),
        Event::KeyDown { keycode: Some(Keycode::Escape), .. } => return Ok(false),
        Event::KeyDown { keycode: Some(key), keymod, repeat: false, .. } => on_key(*key, *keymod, ctx, r, input)?,
        Event::MouseMotion { xrel, yrel, .. } if window(ctx)?.sdl().mouse().relative_mouse_mode() => {
            input.mouse_moved(*xrel, *yrel)
        }
        Event::MouseWheel { y, .. } => input.scale_speed(1.2f32.powi(*y)),
        Event::Window { win_event: WindowEvent::SizeChanged(w, h), .. } => {
            let size = ((*w).max(0) as u32, (*h).max(0) as u32);
            r.resize(size)?;
            if size.1 > 0 {
                scene.camera.set_viewport(size.0, size.1);
            }
        }
        _ => {}
    }
    Ok(true)
}

/// The effect toggled by `key` (each scene feature and post stage declares its key).
fn effect_of_key(key: Keycode) -> Option<Effect> {
    let name = key.name().to_ascii_lowercase();
    let mut chars = name.chars();
    match (chars.next(), chars.next()) {
        (Some(k), None) => Effect::of_key(k),
        _ => None,
    }
}

fn on_key(key: Keycode, keymod: Mod, ctx: &Context, r: &mut Renderer, input: &mut FlyInput) -> Result<()> {
    let ctrl = keymod.intersects(Mod::LCTRLMOD | Mod::RCTRLMOD);
    let alt = keymod.intersects(Mod::LALTMOD | Mod::RALTMOD);
    match key {
        Keycode::D if ctrl => r.debug.cycle_vertex(),
        Keycode::D if alt => r.debug.hud = !r.debug.hud,
        Keycode::N if ctrl => r.debug.tbn = !r.debug.tbn,
        Keycode::B if ctrl => r.debug.buffers = !r.debug.buffers,
        Keycode::I if ctrl => eprintln!("NaN/Inf view: {}", r.post().toggle_nan_view()?),
        Keycode::G => {
            let mouse = window(ctx)?.sdl().mouse();
            mouse.set_relative_mouse_mode(!mouse.relative_mouse_mode());
        }
        Keycode::Plus | Keycode::KpPlus | Keycode::Equals => input.scale_speed(1.25),
        Keycode::Minus | Keycode::KpMinus => input.scale_speed(0.8),
        Keycode::X => eprintln!("anti-aliasing: {}", r.features.next_aa().name()),
        k if !ctrl && effect_of_key(k).is_some() => r.features.flip(effect_of_key(k).expect("checked")),
        Keycode::T => eprintln!("tone mapper: {:?}", r.post().next_operator()?),
        Keycode::F12 => {
            let name = format!(
                "glfx-{}.png",
                std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0)
            );
            save_screenshot(r, std::path::Path::new(&name))?;
        }
        _ => {}
    }
    Ok(())
}
