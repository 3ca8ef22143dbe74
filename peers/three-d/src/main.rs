//! `three-d-bench`: glfx's own benchmark harness for the peer renderer three-d 0.19.0.
//!
//! It draws the bench scene "spheres" (README.md) into offscreen textures: K warm-up frames
//! that are thrown away, then N timed frames, each a shadow-map pass and a main pass with a
//! `glFinish` after each. stdout gets min/median/max of the frame and of both passes, and as its
//! last line one JSON object for `scripts/peer_compare.sh`; GL info and setup times go to stderr.
//!
//! three-d 0.19 has no headless context, so the harness opens one itself: SDL2 with the
//! `offscreen` video driver (EGL, no X server), a hidden window owning a GL 4.3 core context,
//! handed to three-d through `Context::from_gl_context`.

use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use glow::HasContext;
use three_d::{
    degrees, vec3, AmbientLight, Camera, ClearState, Context, CpuMesh, DepthTexture2D, DirectionalLight,
    GeometryFunction, Gm, InnerSpace, Interpolation, LightingModel, Mat4, Mesh, NormalDistributionFunction,
    PhysicalMaterial, RenderTarget, Srgba, Texture2D, Viewport, Wrapping,
};

/// The renderer under test; must agree with the `=` pin in Cargo.toml.
const PEER_VERSION: &str = "0.19.0";

const HELP: &str = "\
usage: three-d-bench [--width W] [--height H] [--frames N] [--warmup K] [--screenshot out.png] [--static-shadows]

Renders three-d's version of glfx's bench scene \"spheres\" offscreen and times it.
  --width W, --height H  size of the offscreen target (default 1280x720)
  --frames N             timed frames (default 100)
  --warmup K             frames rendered and discarded first (default 10)
  --screenshot FILE      write the last frame as an RGBA PNG
  --static-shadows       draw the shadow map once before the loop, not in every frame
The last line of stdout is one JSON object; GL info and setup times go to stderr.";

/// The scene "spheres", as README.md describes it.
mod spec {
    /// Spheres per side of the grid.
    pub const GRID: usize = 7;
    pub const SPHERE_RADIUS: f32 = 0.4;
    pub const SPHERE_SPACING: f32 = 1.0;
    /// `CpuMesh::sphere(32)`: a UV sphere of 32 rings x 64 segments (3968 triangles).
    pub const SPHERE_RINGS: u32 = 32;
    /// three-d's GGX has no roughness floor (the highlight vanishes at 0), so column 0 gets this.
    pub const MIN_ROUGHNESS: f32 = 0.05;
    pub const SPHERE_ALBEDO: [f32; 3] = [0.8, 0.3, 0.2];
    /// Half the side of the 20x20 ground plane.
    pub const GROUND_HALF_SIDE: f32 = 10.0;
    pub const GROUND_ALBEDO: [f32; 3] = [0.5, 0.5, 0.5];
    pub const GROUND_ROUGHNESS: f32 = 0.8;
    /// Normalized where it is used.
    pub const SUN_DIRECTION: [f32; 3] = [-0.5, -1.0, -0.3];
    pub const SUN_INTENSITY: f32 = 3.0;
    pub const SHADOW_MAP_SIZE: u32 = 2048;
    pub const AMBIENT_INTENSITY: f32 = 0.1;
    pub const EYE: [f32; 3] = [0.0, 4.0, 9.0];
    pub const TARGET: [f32; 3] = [0.0, 0.0, 0.0];
    pub const FOV_Y_DEGREES: f32 = 60.0;
    pub const NEAR: f32 = 0.1;
    pub const FAR: f32 = 100.0;
}

// ------------------------------------------------------------------------------------- options

#[derive(Debug, Clone, PartialEq)]
struct Options {
    width: u32,
    height: u32,
    frames: usize,
    warmup: usize,
    screenshot: Option<String>,
    /// Draw the shadow map once before the loop instead of in every frame.
    static_shadows: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { width: 1280, height: 720, frames: 100, warmup: 10, screenshot: None, static_shadows: false }
    }
}

#[derive(Debug, PartialEq)]
enum Command {
    Run(Options),
    Help,
}

/// Reads the arguments after the program name; an `Err` is the one line to print.
fn parse_options(args: impl IntoIterator<Item = String>) -> Result<Command, String> {
    let mut options = Options::default();
    let mut args = args.into_iter();
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--width" => options.width = positive(&flag, &value()?)?,
            "--height" => options.height = positive(&flag, &value()?)?,
            "--frames" => options.frames = positive(&flag, &value()?)?,
            "--warmup" => options.warmup = number(&flag, &value()?)?,
            "--screenshot" => options.screenshot = Some(value()?),
            "--static-shadows" => options.static_shadows = true,
            "-h" | "--help" => return Ok(Command::Help),
            _ => return Err(format!("unknown argument '{flag}'")),
        }
    }
    Ok(Command::Run(options))
}

fn number<T: std::str::FromStr>(flag: &str, text: &str) -> Result<T, String> {
    text.parse().map_err(|_| format!("{flag}: '{text}' is not a whole number"))
}

fn positive<T: std::str::FromStr + Default + PartialEq>(flag: &str, text: &str) -> Result<T, String> {
    let n: T = number(flag, text)?;
    if n == T::default() {
        return Err(format!("{flag} must be at least 1"));
    }
    Ok(n)
}

// ------------------------------------------------------------------------------------ GL context

/// The SDL objects that keep the GL context alive; dropped last, after everything three-d owns,
/// and in field order: the context before its window, SDL itself at the end.
struct GlHost {
    _context: sdl2::video::GLContext,
    _window: sdl2::video::Window,
    video: sdl2::VideoSubsystem,
    _sdl: sdl2::Sdl,
}

/// Opens a hidden SDL window with a current GL 4.3 core context. SDL stays on this thread.
fn open_gl(width: u32, height: u32) -> Result<GlHost, String> {
    if std::env::var_os("SDL_VIDEODRIVER").is_none() {
        // EGL without a display server; a caller's own choice is kept.
        std::env::set_var("SDL_VIDEODRIVER", "offscreen");
    }
    let sdl = sdl2::init().map_err(|e| format!("SDL init: {e}"))?;
    let video = sdl.video().map_err(|e| format!("SDL video: {e}"))?;
    let attr = video.gl_attr();
    attr.set_context_profile(sdl2::video::GLProfile::Core);
    attr.set_context_version(4, 3);
    // Nothing is drawn to the window's own framebuffer: no depth buffer, no multisampling.
    attr.set_depth_size(0);
    attr.set_multisample_buffers(0);
    let window = video
        .window("three-d-bench", width, height)
        .opengl()
        .hidden()
        .build()
        .map_err(|e| format!("SDL window: {e}"))?;
    let context = window.gl_create_context().map_err(|e| format!("GL 4.3 core context: {e}"))?;
    window.gl_make_current(&context).map_err(|e| format!("make GL context current: {e}"))?;
    Ok(GlHost { _context: context, _window: window, video, _sdl: sdl })
}

impl GlHost {
    /// The GL function table of the current context, in the type three-d is built on.
    fn load_glow(&self) -> glow::Context {
        // SAFETY: the context created in `open_gl` is current on this thread and outlives the
        // returned table (three-d's objects are dropped before the host).
        unsafe { glow::Context::from_loader_function(|name| self.video.gl_get_proc_address(name) as *const _) }
    }
}

fn gl_string(gl: &glow::Context, name: u32) -> String {
    // SAFETY: plain glGetString on the current context.
    unsafe { gl.get_parameter_string(name) }
}

fn gl_finish(gl: &glow::Context) {
    // SAFETY: plain glFinish on the current context.
    unsafe { gl.finish() }
}

// ----------------------------------------------------------------------------------------- scene

type Object = Gm<Mesh, PhysicalMaterial>;

struct Scene {
    spheres: Vec<Object>,
    ground: Object,
    sun: DirectionalLight,
    ambient: AmbientLight,
    camera: Camera,
}

/// three-d keeps material colours as 8-bit sRGB and decodes them in the shader, so a linear
/// colour is stored as its nearest sRGB code.
fn srgb8(linear: [f32; 3]) -> Srgba {
    let encode = |c: f32| {
        let c = c.clamp(0.0, 1.0);
        let s = if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
        (s * 255.0).round() as u8
    };
    Srgba::new_opaque(encode(linear[0]), encode(linear[1]), encode(linear[2]))
}

/// Metallic/roughness material lit with Cook-Torrance (GGX NDF, Smith-Schlick-GGX geometry)
/// instead of three-d's default Blinn model.
fn cook_torrance(albedo: Srgba, metallic: f32, roughness: f32) -> PhysicalMaterial {
    PhysicalMaterial {
        albedo,
        metallic,
        roughness,
        lighting_model: LightingModel::Cook(
            NormalDistributionFunction::TrowbridgeReitzGGX,
            GeometryFunction::SmithSchlickGGX,
        ),
        ..Default::default()
    }
}

/// The 7x7 grid: `col` runs along +x (roughness), `row` along +z (metallic); row 0 is the far one.
fn build_spheres(context: &Context) -> Vec<Object> {
    use spec::*;
    let cpu_mesh = CpuMesh::sphere(SPHERE_RINGS);
    let albedo = srgb8(SPHERE_ALBEDO);
    let last = (GRID - 1) as f32;
    let mut spheres = Vec::with_capacity(GRID * GRID);
    for row in 0..GRID {
        for col in 0..GRID {
            let x = (col as f32 - last / 2.0) * SPHERE_SPACING;
            let z = (row as f32 - last / 2.0) * SPHERE_SPACING;
            let mut mesh = Mesh::new(context, &cpu_mesh);
            mesh.set_transformation(
                Mat4::from_translation(vec3(x, SPHERE_RADIUS, z)) * Mat4::from_scale(SPHERE_RADIUS),
            );
            let roughness = (col as f32 / last).max(MIN_ROUGHNESS);
            let metallic = row as f32 / last;
            spheres.push(Gm::new(mesh, cook_torrance(albedo, metallic, roughness)));
        }
    }
    spheres
}

/// three-d's square spans [-1, 1]² in the xy plane facing +z: turned to face +y, scaled to 20x20.
fn build_ground(context: &Context) -> Object {
    let mut mesh = Mesh::new(context, &CpuMesh::square());
    mesh.set_transformation(Mat4::from_angle_x(degrees(-90.0)) * Mat4::from_scale(spec::GROUND_HALF_SIDE));
    Gm::new(mesh, cook_torrance(srgb8(spec::GROUND_ALBEDO), 0.0, spec::GROUND_ROUGHNESS))
}

fn build_scene(context: &Context, width: u32, height: u32) -> Scene {
    let [dx, dy, dz] = spec::SUN_DIRECTION;
    let sun = DirectionalLight::new(context, spec::SUN_INTENSITY, Srgba::WHITE, vec3(dx, dy, dz).normalize());
    let [ex, ey, ez] = spec::EYE;
    let [tx, ty, tz] = spec::TARGET;
    let camera = Camera::new_perspective(
        Viewport::new_at_origo(width, height),
        vec3(ex, ey, ez),
        vec3(tx, ty, tz),
        vec3(0.0, 1.0, 0.0),
        degrees(spec::FOV_Y_DEGREES),
        spec::NEAR,
        spec::FAR,
    );
    Scene {
        spheres: build_spheres(context),
        ground: build_ground(context),
        sun,
        ambient: AmbientLight::new(context, spec::AMBIENT_INTENSITY, Srgba::WHITE),
        camera,
    }
}

impl Scene {
    /// Shadow pass: every object casts; three-d fits the light's frustum to all of them.
    fn draw_shadow_map(&mut self) -> Result<(), String> {
        let casters = self.spheres.iter().chain([&self.ground]).map(|object| &object.geometry);
        self.sun.generate_shadow_map(spec::SHADOW_MAP_SIZE, casters).map_err(|e| format!("shadow map: {e:?}"))
    }

    /// Main pass into the offscreen target, cleared to opaque black. A render target per frame
    /// is three-d's usual idiom (it creates and deletes a framebuffer object).
    fn draw_main(&self, targets: &Targets) {
        let objects = self.spheres.iter().chain([&self.ground]);
        targets.render_target().clear(ClearState::color_and_depth(0.0, 0.0, 0.0, 1.0, 1.0)).render(
            &self.camera,
            objects,
            &[&self.sun, &self.ambient],
        );
    }
}

/// RGBA8 colour (no mipmaps, so three-d builds none after a pass) and 32-bit float depth.
struct Targets {
    color: Texture2D,
    depth: DepthTexture2D,
}

impl Targets {
    fn new(context: &Context, width: u32, height: u32) -> Self {
        let color = Texture2D::new_empty::<[u8; 4]>(
            context,
            width,
            height,
            Interpolation::Nearest,
            Interpolation::Nearest,
            None,
            Wrapping::ClampToEdge,
            Wrapping::ClampToEdge,
        );
        let depth = DepthTexture2D::new::<f32>(context, width, height, Wrapping::ClampToEdge, Wrapping::ClampToEdge);
        Targets { color, depth }
    }

    fn render_target(&self) -> RenderTarget<'_> {
        RenderTarget::new(self.color.as_color_target(None), self.depth.as_depth_target())
    }

    /// The colour texture as RGBA bytes, top row first (three-d flips GL's bottom-up rows).
    fn read_rgba(&self) -> Vec<u8> {
        self.render_target().read_color::<[u8; 4]>().into_iter().flatten().collect()
    }
}

// ---------------------------------------------------------------------------------------- timing

/// Per timed frame, in milliseconds.
#[derive(Default)]
struct Timings {
    frame: Vec<f64>,
    shadow: Vec<f64>,
    main: Vec<f64>,
}

fn ms_between(start: Instant, end: Instant) -> f64 {
    (end - start).as_secs_f64() * 1e3
}

/// Warm-up frames, then the timed ones. With `--static-shadows` the shadow pass is only the
/// `glFinish` (the map was drawn before the loop), so a frame is in effect the main pass.
fn run_frames(context: &Context, scene: &mut Scene, targets: &Targets, options: &Options) -> Result<Timings, String> {
    let mut timings = Timings::default();
    for index in 0..options.warmup + options.frames {
        let start = Instant::now();
        if !options.static_shadows {
            scene.draw_shadow_map()?;
        }
        gl_finish(context);
        let shadow_done = Instant::now();
        scene.draw_main(targets);
        gl_finish(context);
        let end = Instant::now();
        if index == 0 {
            // three-d compiles its programs on first use, so this frame includes that.
            eprintln!("first frame (with shader compilation): {:.1} ms", ms_between(start, end));
        }
        if index >= options.warmup {
            timings.frame.push(ms_between(start, end));
            timings.shadow.push(ms_between(start, shadow_done));
            timings.main.push(ms_between(shadow_done, end));
        }
    }
    Ok(timings)
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Stats {
    min: f64,
    median: f64,
    max: f64,
}

/// Min, median (mean of the middle two for an even count) and max of a non-empty list.
fn stats(values: &[f64]) -> Stats {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let median = if n % 2 == 1 { sorted[n / 2] } else { (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0 };
    Stats { min: sorted[0], median, max: sorted[n - 1] }
}

// ------------------------------------------------------------------------------------------- CPU

struct CpuInfo {
    model: String,
    cores: usize,
    isa: Vec<&'static str>,
}

fn detect_cpu() -> CpuInfo {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| model_name(&text))
        .unwrap_or_else(|| "unknown".to_string());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    CpuInfo { model, cores, isa: isa_features() }
}

/// The value of the first `model name` line of a `/proc/cpuinfo` text.
fn model_name(cpuinfo: &str) -> Option<String> {
    cpuinfo
        .lines()
        .filter_map(|line| line.split_once(':'))
        .find(|(key, _)| key.trim() == "model name")
        .map(|(_, value)| value.trim().to_string())
        .filter(|value| !value.is_empty())
}

#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
fn isa_features() -> Vec<&'static str> {
    let detected = [
        ("SSE4.2", std::arch::is_x86_feature_detected!("sse4.2")),
        ("AVX", std::arch::is_x86_feature_detected!("avx")),
        ("AVX2", std::arch::is_x86_feature_detected!("avx2")),
        ("FMA", std::arch::is_x86_feature_detected!("fma")),
        ("AVX-512F", std::arch::is_x86_feature_detected!("avx512f")),
    ];
    detected.into_iter().filter(|&(_, present)| present).map(|(name, _)| name).collect()
}

#[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
fn isa_features() -> Vec<&'static str> {
    Vec::new()
}

// ---------------------------------------------------------------------------------------- output

/// `text` as a JSON string literal, quotes included.
fn json_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if u32::from(c) < 0x20 => out.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

struct Report<'a> {
    options: &'a Options,
    frame: Stats,
    shadow: Stats,
    main: Stats,
    gl_renderer: &'a str,
    cpu: &'a CpuInfo,
}

impl Report<'_> {
    fn shadows(&self) -> &'static str {
        if self.options.static_shadows {
            "static"
        } else {
            "per-frame"
        }
    }

    /// The machine-readable summary: one JSON object on one line.
    fn json(&self) -> String {
        let o = self.options;
        let isa: Vec<String> = self.cpu.isa.iter().map(|name| json_string(name)).collect();
        let fields = [
            ("peer", json_string("three-d")),
            ("version", json_string(PEER_VERSION)),
            ("width", o.width.to_string()),
            ("height", o.height.to_string()),
            ("frames", o.frames.to_string()),
            ("warmup", o.warmup.to_string()),
            ("shadows", json_string(self.shadows())),
            ("median_ms", format!("{:.3}", self.frame.median)),
            ("min_ms", format!("{:.3}", self.frame.min)),
            ("max_ms", format!("{:.3}", self.frame.max)),
            ("shadow_median_ms", format!("{:.3}", self.shadow.median)),
            ("main_median_ms", format!("{:.3}", self.main.median)),
            ("gl_renderer", json_string(self.gl_renderer)),
            ("cpu_model", json_string(&self.cpu.model)),
            ("cpu_cores", self.cpu.cores.to_string()),
            ("cpu_isa", format!("[{}]", isa.join(","))),
        ];
        let body: Vec<String> = fields.iter().map(|(key, value)| format!("{}:{value}", json_string(key))).collect();
        format!("{{{}}}", body.join(","))
    }

    fn print(&self) {
        let o = self.options;
        println!(
            "three-d {PEER_VERSION} {}x{}, {} frames after {} warm-up, shadows {}",
            o.width,
            o.height,
            o.frames,
            o.warmup,
            self.shadows()
        );
        for (name, s) in [("frame ", self.frame), ("shadow", self.shadow), ("main  ", self.main)] {
            println!("{name} ms: min {:8.2}  median {:8.2}  max {:8.2}", s.min, s.median, s.max);
        }
        println!("{}", self.json());
    }
}

fn write_png(path: &str, width: u32, height: u32, rgba: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{path}: {e}"))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| format!("{path}: {e}"))?;
    writer.write_image_data(rgba).map_err(|e| format!("{path}: {e}"))?;
    writer.finish().map_err(|e| format!("{path}: {e}"))
}

// ------------------------------------------------------------------------------------------ main

fn run(options: &Options) -> Result<(), String> {
    let started = Instant::now();
    let host = open_gl(options.width, options.height)?;
    let gl = host.load_glow();
    let gl_renderer = gl_string(&gl, glow::RENDERER);
    eprintln!("GL_RENDERER: {gl_renderer}");
    eprintln!("GL_VERSION:  {}", gl_string(&gl, glow::VERSION));
    let context = Context::from_gl_context(Arc::new(gl)).map_err(|e| format!("three-d context: {e:?}"))?;
    eprintln!("GL context: {:.1} ms", ms_between(started, Instant::now()));

    let setup = Instant::now();
    let mut scene = build_scene(&context, options.width, options.height);
    let targets = Targets::new(&context, options.width, options.height);
    eprintln!("scene setup: {:.1} ms", ms_between(setup, Instant::now()));
    if options.static_shadows {
        let start = Instant::now();
        scene.draw_shadow_map()?;
        gl_finish(&context);
        eprintln!("shadow map, drawn once: {:.1} ms", ms_between(start, Instant::now()));
    }

    let timings = run_frames(&context, &mut scene, &targets, options)?;
    if let Some(path) = &options.screenshot {
        write_png(path, options.width, options.height, &targets.read_rgba())?;
        eprintln!("screenshot: {path}");
    }
    let cpu = detect_cpu();
    Report {
        options,
        frame: stats(&timings.frame),
        shadow: stats(&timings.shadow),
        main: stats(&timings.main),
        gl_renderer: &gl_renderer,
        cpu: &cpu,
    }
    .print();
    Ok(())
}

fn main() -> ExitCode {
    match parse_options(std::env::args().skip(1)) {
        Ok(Command::Help) => {
            println!("{HELP}");
            ExitCode::SUCCESS
        }
        Ok(Command::Run(options)) => match run(&options) {
            Ok(()) => ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("three-d-bench: {message}");
                ExitCode::FAILURE
            }
        },
        Err(message) => {
            eprintln!("three-d-bench: {message} (--help for usage)");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Command, String> {
        parse_options(args.iter().map(|s| s.to_string()))
    }

    #[test]
    fn defaults_and_flags() {
        assert_eq!(parse(&[]), Ok(Command::Run(Options::default())));
        let all = ["--width", "640", "--height", "360", "--frames", "5", "--warmup", "0"];
        let Ok(Command::Run(o)) = parse(&[&all[..], &["--screenshot", "a.png", "--static-shadows"]].concat()) else {
            panic!("should parse");
        };
        assert_eq!((o.width, o.height, o.frames, o.warmup), (640, 360, 5, 0));
        assert_eq!((o.screenshot.as_deref(), o.static_shadows), (Some("a.png"), true));
        assert_eq!(parse(&["--help"]), Ok(Command::Help));
    }

    #[test]
    fn bad_arguments_are_errors() {
        for bad in [&["--width"][..], &["--width", "0"], &["--frames", "-3"], &["--warmup", "x"], &["--fast"]] {
            assert!(parse(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn json_escaping() {
        assert_eq!(json_string("a\"b\\c\nd\u{1}"), "\"a\\\"b\\\\c\\nd\\u0001\"");
        assert_eq!(json_string("llvmpipe (LLVM 15.0.6, 256 bits)"), "\"llvmpipe (LLVM 15.0.6, 256 bits)\"");
    }

    #[test]
    fn stats_and_cpu_model() {
        assert_eq!(stats(&[3.0, 1.0, 2.0]), Stats { min: 1.0, median: 2.0, max: 3.0 });
        assert_eq!(stats(&[4.0, 1.0, 2.0, 3.0]).median, 2.5);
        let cpuinfo = "processor\t: 0\nmodel\t\t: 1\nmodel name\t: AMD EPYC 7B13\n\nmodel name\t: other\n";
        assert_eq!(model_name(cpuinfo).as_deref(), Some("AMD EPYC 7B13"));
        assert_eq!(model_name("processor\t: 0\n"), None);
    }

    #[test]
    fn srgb_codes() {
        assert_eq!(srgb8(spec::SPHERE_ALBEDO), Srgba::new_opaque(231, 149, 124));
        assert_eq!(srgb8(spec::GROUND_ALBEDO), Srgba::new_opaque(188, 188, 188));
    }
}
