//! host-sdl: an app that owns its window, GL context, scene and framebuffers, and uses glfx only
//! for its effects.
//!
//! The host opens an SDL2 window and a GL 4.3 core context with the `sdl2` crate itself, draws
//! its own scene with raw `gl` calls into its own RGBA16F texture and depth texture
//! ([`scene::HostScene`]), then hands those to glfx as borrowed handles: bloom, light scattering
//! and tone mapping run through [`glfx_effects::post::PostChain`] and present into the host's default
//! framebuffer. glfx creates no window and no context, deletes nothing of the host's, and leaves
//! the host's GL state as it found it.
//!
//! ```sh
//! cargo run --release -p host-sdl -- --headless --frames 5 --screenshot out.png
//! ```

mod scene;

use glam::{Mat4, Vec3};
use glfx_core::Sun;
use glfx_effects::flare::Flare;
use glfx_effects::post::{PostChain, PostFeatures, PostInput, PostSettings, SceneDepth};
use glfx_effects::scattering::ScatteringSettings;
use glfx_gl::{AdoptOptions, Context, Framebuffer, Texture2D, TextureFormat};
use sdl2::video::GLProfile;

struct Args {
    headless: bool,
    frames: Option<u64>,
    screenshot: Option<std::path::PathBuf>,
    size: (u32, u32),
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args { headless: false, frames: None, screenshot: None, size: (960, 540) };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match flag.as_str() {
            "--headless" => a.headless = true,
            "--frames" => a.frames = Some(value("--frames")?.parse().map_err(|e| format!("--frames: {e}"))?),
            "--screenshot" => a.screenshot = Some(value("--screenshot")?.into()),
            "--width" => a.size.0 = value("--width")?.parse().map_err(|e| format!("--width: {e}"))?,
            "--height" => a.size.1 = value("--height")?.parse().map_err(|e| format!("--height: {e}"))?,
            "--help" => {
                println!("host-sdl [--headless] [--frames N] [--screenshot PATH] [--width W] [--height H]");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument '{other}' (see --help)")),
        }
    }
    if a.size.0 == 0 || a.size.1 == 0 || a.size.0 > 8192 || a.size.1 > 8192 {
        return Err(format!("size {}x{} must be within 1..=8192", a.size.0, a.size.1));
    }
    Ok(a)
}

/// On Mesa's llvmpipe with glibc: keep freed heap memory, or llvmpipe's per-pass scene bins
/// fault back in every frame (docs/HOST.md, "Software GL and the allocator").
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn mallopt(param: i32, value: i32) -> i32;
        }
        // SAFETY: sets one allocator parameter, before any other thread exists.
        unsafe {
            mallopt(-1 /* M_TRIM_THRESHOLD */, 256 << 20)
        };
    }
}

fn main() {
    keep_freed_memory();
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("host-sdl: {e}");
            std::process::exit(2);
        }
    };
    if let Err(e) = run(&args) {
        eprintln!("host-sdl: {e}");
        std::process::exit(1);
    }
}

/// The host's camera: looking from the front at the pillars with the sun low behind them.
fn camera(size: (u32, u32), t: f32) -> (Mat4, Vec3) {
    let eye = Vec3::new(0.6 * (t * 0.3).sin(), 1.4, 7.0);
    let aspect = size.0 as f32 / size.1 as f32;
    let cam = glfx_core::Camera::looking_at(eye, Vec3::new(0.0, 2.2, 0.0), 55f32.to_radians(), aspect, 0.1, 100.0);
    (cam.view_projection(), eye)
}

fn run(args: &Args) -> Result<(), String> {
    // The host's own window and context: nothing of glfx is involved yet.
    if args.headless {
        sdl2::hint::set("SDL_VIDEODRIVER", "offscreen");
    }
    let sdl = sdl2::init()?;
    let video = sdl.video()?;
    let attr = video.gl_attr();
    attr.set_context_profile(GLProfile::Core);
    attr.set_context_version(4, 3);
    let mut builder = video.window("host-sdl (glfx effects)", args.size.0, args.size.1);
    builder.opengl();
    if args.headless {
        builder.hidden();
    }
    let window = builder.build().map_err(|e| e.to_string())?;
    let _gl_context = window.gl_create_context()?;
    gl::load_with(|s| video.gl_get_proc_address(s) as *const _);
    let host = scene::HostScene::new(args.size)?;

    // glfx adopts the current context and borrows the host's textures and default framebuffer.
    let ctx = unsafe { Context::from_loader(|s| video.gl_get_proc_address(s) as *const _, AdoptOptions::default()) }
        .map_err(|e| e.to_string())?;
    let (w, h) = args.size;
    let color = Texture2D::borrowed(&ctx, host.color, w, h, TextureFormat::Rgba16f).map_err(|e| e.to_string())?;
    let depth = Texture2D::borrowed(&ctx, host.depth, w, h, TextureFormat::Depth32f).map_err(|e| e.to_string())?;
    let window_fb = Framebuffer::borrowed(&ctx, 0, [0, 0, w as i32, h as i32]).map_err(|e| e.to_string())?;
    // A wide, bright source so the shafts between the pillars read.
    let scattering = ScatteringSettings { sun_radius: 0.03, sun_intensity: 0.6, ..ScatteringSettings::HIGH };
    let features = PostFeatures::defaults().without::<Flare>();
    let settings = PostSettings { features, ..PostSettings::default() }.with(scattering);
    let mut post = PostChain::new(&ctx, args.size, settings).map_err(|e| e.to_string())?;

    let sun = Sun::new(Vec3::new(0.0, -0.12, 1.0), Vec3::new(1.0, 0.95, 0.85), 4.0);
    let mut events = sdl.event_pump()?;
    let (mut frame, start) = (0u64, std::time::Instant::now());
    'frames: while args.frames.is_none_or(|n| frame < n) {
        for e in events.poll_iter() {
            if matches!(e, sdl2::event::Event::Quit { .. }) {
                break 'frames;
            }
        }
        let (view_proj, eye) = camera(args.size, start.elapsed().as_secs_f32());
        host.draw(view_proj, -sun.direction);
        let input = PostInput {
            color: &color,
            depth: Some(SceneDepth::standard(&depth)),
            view_projection: view_proj,
            jitter: glam::Vec2::ZERO,
            motion: None,
            eye,
            sun: Some(sun),
        };
        post.apply(&input, &window_fb).map_err(|e| e.to_string())?;
        frame += 1;
        if args.frames == Some(frame) {
            if let Some(path) = &args.screenshot {
                save_back_buffer(path, args.size)?;
            }
        }
        window.gl_swap_window();
    }
    ctx.check_gl_errors()?;
    eprintln!("host-sdl: {frame} frames on {}", ctx.info().renderer);
    Ok(())
}

/// Reads the host's back buffer (before the swap) and writes it as a PNG, top row first.
fn save_back_buffer(path: &std::path::Path, (w, h): (u32, u32)) -> Result<(), String> {
    let mut px = vec![0u8; (w * h * 4) as usize];
    unsafe {
        gl::BindFramebuffer(gl::READ_FRAMEBUFFER, 0);
        gl::ReadBuffer(gl::BACK);
        gl::PixelStorei(gl::PACK_ALIGNMENT, 1);
        gl::ReadPixels(0, 0, w as i32, h as i32, gl::RGBA, gl::UNSIGNED_BYTE, px.as_mut_ptr() as *mut _);
    }
    let row = (w * 4) as usize;
    let flipped: Vec<u8> = px.chunks_exact(row).rev().flatten().copied().collect();
    image::save_buffer(path, &flipped, w, h, image::ExtendedColorType::Rgba8)
        .map_err(|e| format!("writing {}: {e}", path.display()))?;
    eprintln!("host-sdl: wrote {}", path.display());
    Ok(())
}
