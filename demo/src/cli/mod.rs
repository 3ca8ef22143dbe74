//! Command-line options, parsed with `lexopt` into typed values once. [`parse`] is a pure
//! function of the argument list (the fuzz target calls it); [`check_files`] then checks the
//! paths. Both run before the GL context exists, and both are usage errors (exit code 2).

use std::ffi::OsString;
use std::path::PathBuf;

mod check;
mod names;

pub use check::check_files;

pub use names::{
    all_effects, default_effects, feature_views, Aa, DebugView, Effect, Gamma, Named, PresetName, SceneName, Timing,
    ToneMapper, GAMMA_RANGE,
};

/// A usage error: one line naming the input and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// Builds a [`UsageError`] from a `format!` argument list.
macro_rules! usage {
    ($($t:tt)*) => { $crate::cli::UsageError(format!($($t)*)) };
}
pub(crate) use usage;

/// What the demo runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The showcase, windowed or `--headless`.
    Run,
    /// `glfx bench`: the cost table.
    Bench,
    /// `glfx soak`: resizes, toggles and reloads for `--frames` frames, checking for leaks.
    Soak,
    /// `glfx aa`: every anti-aliasing method against 4×4 supersampling.
    Aa,
}

/// All options.
#[derive(Clone, Debug, PartialEq)]
pub struct Args {
    pub mode: Mode,
    pub width: u32,
    pub height: u32,
    pub tick_rate: f64,
    pub scene: SceneName,
    pub model: Option<PathBuf>,
    /// `--environment`: the light the scene gets from its surroundings (None: the scene's
    /// default, [`Args::environment`]).
    pub environment: Option<EnvironmentArg>,
    /// `--multi-scatter on|off`: image-based lighting's energy compensation (default on).
    pub multi_scatter: bool,
    pub preset: PresetName,
    pub effects: Vec<Effect>,
    /// `--aa`: the anti-aliasing method (None: the preset's).
    pub aa: Option<Aa>,
    pub tonemap: Option<ToneMapper>,
    pub exposure: f32,
    /// `--lod`: the level-of-detail error bound in pixels (None: the preset's; 0: full detail).
    pub lod: Option<f32>,
    /// `--ao-radius`: the AO radius in metres (None: the preset's).
    pub ao_radius: Option<f32>,
    /// `--ao-falloff`: the AO falloff (None: the preset's).
    pub ao_falloff: Option<f32>,
    /// `--focus`: depth of field's focus distance in metres (None: the lens's default).
    pub focus: Option<f32>,
    /// `--f-stop`: depth of field's f-number (None: the lens's default).
    pub f_stop: Option<f32>,
    /// `--focal-length`: depth of field's focal length in millimetres (None: the lens's default).
    pub focal_length_mm: Option<f32>,
    /// `--ev-compensation`: auto exposure's compensation in EV (None: the preset's, 0).
    pub ev_compensation: Option<f32>,
    /// `--shutter`: motion blur's shutter angle in degrees (None: the preset's, 180).
    pub shutter: Option<f32>,
    pub gamma: Gamma,
    pub camera: Option<[f32; 5]>,
    pub headless: bool,
    pub frames: Option<u64>,
    pub screenshot: Option<PathBuf>,
    pub shader_dir: Option<PathBuf>,
    pub timing: Timing,
    pub json: Option<PathBuf>,
    pub debug: Vec<DebugView>,
    /// `--debug NAME` of a scene feature's full-screen view: its index in `SCENE_FEATURES`.
    pub debug_feature: Option<usize>,
    pub all_presets: bool,
    /// (bench) Where `--all-presets` writes its SVG plot (default `pareto.svg`).
    pub plot: Option<PathBuf>,
    /// Keep the shadow map while nothing it depends on changed (`ShadowSettings::cache`);
    /// `--dynamic-shadows` redraws it every frame, as a dynamic scene (and the peer by default) does.
    pub static_shadows: bool,
    /// `--effects` was given (bench: time that configuration as its own row).
    pub effects_given: bool,
    /// (bench) Time only the `--effects` configuration: the like-for-like run against a peer.
    pub only_selected: bool,
    /// `--pan`: (bench) metres the camera slides to its right each frame (0: still).
    pub pan: f32,
    pub help: bool,
}

impl Default for Args {
    fn default() -> Self {
        Args {
            mode: Mode::Run,
            width: 1280,
            height: 720,
            tick_rate: 60.0,
            scene: SceneName::Default,
            model: None,
            environment: None,
            multi_scatter: true,
            preset: PresetName::High,
            effects: default_effects(),
            aa: None,
            tonemap: None,
            exposure: 1.0,
            lod: None,
            ao_radius: None,
            ao_falloff: None,
            focus: None,
            f_stop: None,
            focal_length_mm: None,
            ev_compensation: None,
            shutter: None,
            gamma: Gamma::Srgb,
            camera: None,
            headless: false,
            frames: None,
            screenshot: None,
            shader_dir: None,
            timing: Timing::Auto,
            json: None,
            debug: Vec::new(),
            debug_feature: None,
            all_presets: false,
            plot: None,
            static_shadows: true,
            effects_given: false,
            only_selected: false,
            pan: 0.0,
            help: false,
        }
    }
}

impl Args {
    /// True when `--effects` has `e`.
    pub fn has(&self, e: Effect) -> bool {
        self.effects.contains(&e)
    }

    /// The environment: `--environment`, else the white furnace's uniform one for
    /// `--scene furnace` and the baked sky for every other scene.
    pub fn environment(&self) -> EnvironmentArg {
        match (&self.environment, self.scene) {
            (Some(e), _) => e.clone(),
            (None, SceneName::Furnace) => EnvironmentArg::Uniform,
            (None, _) => EnvironmentArg::Sky,
        }
    }
}

/// `--environment`.
#[derive(Clone, Debug, PartialEq)]
pub enum EnvironmentArg {
    /// The sky pass baked into a cube map (re-baked when the sun changes).
    Sky,
    /// No image-based lighting: the scene's constant ambient.
    None,
    /// A constant radiance of [`UNIFORM_RADIANCE`] in every direction (the white furnace).
    Uniform,
    /// An equirectangular Radiance `.hdr` image, also drawn as the skybox.
    Hdr(PathBuf),
}

/// The radiance of `--environment uniform`: mid-grey after the exact sRGB encode (188 of 255),
/// so that a sphere brighter or darker than the background shows either way.
pub const UNIFORM_RADIANCE: f32 = 0.5;

/// The largest accepted width and height.
pub const MAX_SIZE: u32 = 16384;

/// The depth of field's lens: `--focus`, `--f-stop` and `--focal-length` over the default
/// `ThinLens`, its focal length fitted to the scenes' field of view unless given (validated by
/// [`parse`]; the default lens for a combination it would refuse).
pub fn lens(a: &Args) -> glfx_core::lens::ThinLens {
    check::lens(a.focus, a.f_stop, a.focal_length_mm).unwrap_or_default()
}

/// Parses the arguments after the program name. Pure: no file system access, no panics.
pub fn parse<I: IntoIterator<Item = OsString>>(argv: I) -> Result<Args, UsageError> {
    use lexopt::Arg::{Long, Short, Value};
    // The thesis's single-dash `-tick_rate` is kept as a spelling of `--tick-rate`.
    let argv = argv.into_iter().map(|a| if a == "-tick_rate" { "--tick-rate".into() } else { a });
    let mut p = lexopt::Parser::from_args(argv);
    let mut a = Args::default();
    while let Some(arg) = p.next().map_err(|e| usage!("{e} (see --help)"))? {
        match arg {
            Value(v) if a.mode == Mode::Run && v == "bench" => a.mode = Mode::Bench,
            Value(v) if a.mode == Mode::Run && v == "soak" => a.mode = Mode::Soak,
            Value(v) if a.mode == Mode::Run && v == "aa" => a.mode = Mode::Aa,
            Value(v) => return Err(usage!("unexpected argument '{}' (see --help)", v.to_string_lossy())),
            Short('w') | Long("width") => a.width = check::size("--width", &text(&mut p, "--width")?)?,
            Short('h') | Long("height") => a.height = check::size("--height", &text(&mut p, "--height")?)?,
            Long("tick-rate") => a.tick_rate = check::tick_rate(&text(&mut p, "--tick-rate")?)?,
            Long("scene") => a.scene = check::named("--scene", &text(&mut p, "--scene")?)?,
            Long("model") => a.model = Some(check::path("--model", p.value())?),
            Long("environment") => a.environment = Some(check::environment(p.value())?),
            Long("multi-scatter") => {
                a.multi_scatter = check::on_off("--multi-scatter", &text(&mut p, "--multi-scatter")?)?
            }
            Long("preset") => a.preset = check::named("--preset", &text(&mut p, "--preset")?)?,
            Long("effects") => {
                a.effects = check::effects(&text(&mut p, "--effects")?)?;
                a.effects_given = true;
            }
            Long("aa") => a.aa = Some(check::aa(&text(&mut p, "--aa")?)?),
            Long("tonemap") => a.tonemap = Some(check::named("--tonemap", &text(&mut p, "--tonemap")?)?),
            Long("exposure") => a.exposure = check::exposure(&text(&mut p, "--exposure")?)?,
            Long("lod") => a.lod = Some(check::lod(&text(&mut p, "--lod")?)?),
            Long("gamma") => a.gamma = check::gamma(&text(&mut p, "--gamma")?)?,
            Long("ao-radius") => a.ao_radius = Some(check::ao_radius(&text(&mut p, "--ao-radius")?)?),
            Long("ao-falloff") => a.ao_falloff = Some(check::ao_falloff(&text(&mut p, "--ao-falloff")?)?),
            Long("focus") => a.focus = Some(check::focus(&text(&mut p, "--focus")?)?),
            Long("f-stop") => a.f_stop = Some(check::f_stop(&text(&mut p, "--f-stop")?)?),
            Long("focal-length") => a.focal_length_mm = Some(check::focal_length(&text(&mut p, "--focal-length")?)?),
            Long("ev-compensation") => {
                a.ev_compensation = Some(check::ev_compensation(&text(&mut p, "--ev-compensation")?)?)
            }
            Long("shutter") => a.shutter = Some(check::shutter(&text(&mut p, "--shutter")?)?),
            Long("camera") => a.camera = Some(check::camera(&text(&mut p, "--camera")?)?),
            Long("headless") => a.headless = true,
            Long("frames") => a.frames = Some(check::frames(&text(&mut p, "--frames")?)?),
            Long("screenshot") => a.screenshot = Some(check::path("--screenshot", p.value())?),
            Long("shader-dir") => a.shader_dir = Some(check::path("--shader-dir", p.value())?),
            Long("timing") => a.timing = check::named("--timing", &text(&mut p, "--timing")?)?,
            Long("json") => a.json = Some(check::path("--json", p.value())?),
            Long("debug") => (a.debug, a.debug_feature) = check::debug(&text(&mut p, "--debug")?)?,
            Long("all-presets") => a.all_presets = true,
            Long("plot") => a.plot = Some(check::path("--plot", p.value())?),
            Long("dynamic-shadows") => a.static_shadows = false,
            Long("static-shadows") => a.static_shadows = true,
            Long("only-selected") => a.only_selected = true,
            Long("pan") => a.pan = check::pan(&text(&mut p, "--pan")?)?,
            Long("help") | Short('?') => a.help = true,
            other => return Err(usage!("{} (see --help)", other.unexpected())),
        }
    }
    check::combination(&a)?;
    Ok(a)
}

/// The flag's value as UTF-8 text.
fn text(p: &mut lexopt::Parser, flag: &str) -> Result<String, UsageError> {
    let v = p.value().map_err(|_| usage!("{flag} needs a value (see --help)"))?;
    v.into_string().map_err(|v| usage!("{flag} '{}': not valid UTF-8", v.to_string_lossy()))
}

/// `glfx --help`. The names of scenes, presets, tone mappers, effects, debug views and timing
/// modes come from their tables in [`names`].
pub fn help() -> String {
    format!(
        "\
glfx demo: a real-time OpenGL 4.3 scene with PBR, shadows and post effects

USAGE:
    glfx [OPTIONS]            run the showcase (a window, or --headless)
    glfx bench [OPTIONS]      render headless and print the cost of each effect
    glfx soak --frames <N>    render headless, resizing, toggling and reloading; fail on leaks
    glfx aa [OPTIONS]         measure every anti-aliasing method against 4x4 supersampling
                              (the sun view; --json, --screenshot: a strip of edge crops)

OPTIONS:
    -w, --width <N>           width in pixels (default 1280)
    -h, --height <N>          height in pixels (default 720)
        --tick-rate <HZ>      fixed update rate (default 60)
        --scene <NAME>        {scenes} (default: default)
        --model <PATH>        view an OBJ, glTF or GLB file, auto-framed, with the default lights
        --environment <ENV>   image-based lighting: sky (the sky baked, the default), none (constant
                              ambient), uniform (radiance 0.5 everywhere; furnace's default) or an
                              equirect PATH.hdr (also drawn as the sky)
        --multi-scatter <ON>  on (default) or off: the environment's multi-scatter energy
                              compensation (off: rough metals lose energy in --scene furnace)
        --preset <P>          {presets} (default high)
        --effects <LIST>      comma list of {effects}; all; none
                              (default: each one that is on by default)
        --aa <METHOD>         anti-aliasing: {aa} (default: the preset's, unless
                              --effects lists the whole set)
        --tonemap <OP>        {tonemaps}
        --exposure <X>        exposure multiplier (default 1)
        --lod <PX>            level-of-detail error bound in pixels (0: full detail; default: the preset's)
        --ao-radius <M>       ambient occlusion radius in metres (with --effects ao; default 0.5)
        --ao-falloff <F>      share of the radius over which an occluder fades, 0..=1 (0: exactly the
                              cosine-weighted visibility within the radius; default 0.3)
        --focus <M>           depth of field's focus distance in metres (with --effects dof; default 5)
        --f-stop <N>          depth of field's f-number, 0.5..=64 (default 2.8)
        --focal-length <MM>   depth of field's focal length in millimetres, 1..=1000, on a 24 mm
                              sensor; with dof on, the view is framed through it (default: the
                              focal length of the view's 60°, about 21 mm)
        --ev-compensation <EV> auto exposure's compensation, -8..=8 EV (with --effects auto-exposure,
                              which replaces --exposure; default 0)
        --shutter <DEG>       motion blur's shutter angle, 0..=360 degrees of the frame interval
                              (with --effects motion-blur; default 180)
        --gamma <G>           srgb (exact curve, default) or a number in 1..=3 for pow(1/G)
        --camera <x,y,z,yaw,pitch>  start pose (degrees)
        --headless            no visible window (SDL's offscreen EGL driver, else a hidden window)
        --frames <N>          render N frames, then exit
        --screenshot <PATH>   write a PNG of the last frame (with --frames)
        --shader-dir <DIR>    read and hot-reload shaders from DIR
        --timing <MODE>       {timings} (GPU pass timing)
        --debug <LIST>        start with debug views: {debug}
        --json <PATH>         (bench) also write the table as JSON
        --all-presets         (bench) also time every pass under each preset, and plot cost
                              against error for every effect's presets and the LOD bounds
        --plot <PATH>         (bench) where --all-presets writes the SVG plot (default pareto.svg)
        --only-selected       (bench) time only the --effects configuration (the peer's run)
        --pan <M>             (bench) slide the camera M metres to its right each frame, 0..=10
                              (what motion blur costs on a moving frame; default 0, still)
        --dynamic-shadows     redraw the shadow map every frame (default: keep it while the sun,
                              the casters and the cascade fit are unchanged; --static-shadows)
        --help                this text

KEYS:
    W/A/S/D move, Space up, Left Shift down, mouse look; G grabs the mouse
    wheel or +/- speed; Esc quits; F12 screenshot
    Alt+D overlay (FPS, passes, camera, scene); Ctrl+D vertex debug view; Ctrl+N TBN vectors
    Ctrl+B intermediate buffers; Ctrl+I NaN/Inf view
    {keys}, X next anti-aliasing method, T next tone mapper",
        scenes = SceneName::choices(),
        presets = PresetName::choices(),
        effects = Effect::choices(),
        aa = Aa::choices(),
        keys = effect_keys(),
        tonemaps = ToneMapper::choices(),
        timings = Timing::choices(),
        debug = DebugView::NAMES
            .iter()
            .map(|(n, _)| *n)
            .chain(feature_views().map(|(_, n)| n))
            .collect::<Vec<_>>()
            .join(","),
    )
}

/// `N normal maps, H shadows, ..., B bloom, ...`: each effect's declared toggle key.
fn effect_keys() -> String {
    let keys = Effect::every().filter_map(|e| e.key().map(|k| (k, e.label())));
    keys.map(|(k, label)| format!("{} {label}", k.to_ascii_uppercase())).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests;
