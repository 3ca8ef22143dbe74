//! Command-line options (hand-parsed: no extra dependency).

use anyhow::{anyhow, bail, Context as _, Result};
use std::path::PathBuf;

/// `demo --help`.
pub const HELP: &str = "\
glfx demo: a real-time OpenGL 4.3 scene with PBR, shadows and post effects

USAGE:
    demo [OPTIONS]            run the showcase (a window, or --headless)
    demo bench [OPTIONS]      render headless and print the cost of each effect

OPTIONS:
    -w, --width <N>           width in pixels (default 1280)
    -h, --height <N>          height in pixels (default 720)
        --tick-rate <HZ>      fixed update rate (default 60)
        --scene <NAME>        default | spheres | cube (default: default)
        --model <PATH.obj>    view any OBJ file, auto-framed, with the default lights
        --preset <P>          low | medium | high | ultra (default high)
        --effects <LIST>      comma list of normal-maps,shadows,bloom,scattering,flare; all; none
        --tonemap <OP>        exposure | reinhard | aces | agx | neutral | none
        --exposure <X>        exposure multiplier (default 1)
        --gamma <G>           srgb (exact curve, default) or a number for pow(1/G)
        --camera <x,y,z,yaw,pitch>  start pose (degrees)
        --headless            no window (SDL offscreen driver)
        --frames <N>          render N frames, then exit
        --screenshot <PATH>   write a PNG of the last frame (with --frames)
        --shader-dir <DIR>    read and hot-reload shaders from DIR
        --timing <MODE>       auto | sync | async (GPU pass timing)
        --debug <LIST>        start with debug views: hud,normals,tangents,bitangents,uvs,tbn,buffers,naninf
        --json <PATH>         (bench) also write the table as JSON
        --all-presets         (bench) also time every pass under each preset
        --help                this text

KEYS:
    W/A/S/D move, Space up, Left Shift down, mouse look; G grabs the mouse
    wheel or +/- speed; Esc quits; F12 screenshot
    Alt+D overlay (FPS, passes, camera, scene); Ctrl+D vertex debug view; Ctrl+N TBN vectors
    Ctrl+B intermediate buffers; Ctrl+I NaN/Inf view
    N normal maps, H shadows, B bloom, V light scattering, F lens flare, T next tone mapper";

/// All options.
#[derive(Clone, Debug)]
pub struct Args {
    pub bench: bool,
    pub width: u32,
    pub height: u32,
    pub tick_rate: f64,
    pub scene: String,
    pub model: Option<PathBuf>,
    pub preset: String,
    pub effects: Vec<String>,
    pub tonemap: Option<String>,
    pub exposure: f32,
    pub gamma: Option<String>,
    pub camera: Option<[f32; 5]>,
    pub headless: bool,
    pub frames: Option<u64>,
    pub screenshot: Option<PathBuf>,
    pub shader_dir: Option<PathBuf>,
    pub timing: String,
    pub json: Option<PathBuf>,
    pub debug: Vec<String>,
    pub all_presets: bool,
    pub help: bool,
}

/// Every effect `--effects` knows.
pub const ALL_EFFECTS: &[&str] = &["normal-maps", "shadows", "bloom", "scattering", "flare"];

impl Default for Args {
    fn default() -> Self {
        Args {
            bench: false,
            width: 1280,
            height: 720,
            tick_rate: 60.0,
            scene: "default".into(),
            model: None,
            preset: "high".into(),
            effects: ALL_EFFECTS.iter().map(|s| s.to_string()).collect(),
            tonemap: None,
            exposure: 1.0,
            gamma: None,
            camera: None,
            headless: false,
            frames: None,
            screenshot: None,
            shader_dir: None,
            timing: "auto".into(),
            json: None,
            debug: Vec::new(),
            all_presets: false,
            help: false,
        }
    }
}

fn value<'a>(it: &mut impl Iterator<Item = &'a String>, flag: &str) -> Result<&'a String> {
    it.next().ok_or_else(|| anyhow!("{flag} needs a value (see --help)"))
}

fn number<T: std::str::FromStr>(s: &str, flag: &str) -> Result<T> {
    s.parse().map_err(|_| anyhow!("{flag}: '{s}' is not a valid number"))
}

/// Parses `argv[1..]`.
pub fn parse(argv: &[String]) -> Result<Args> {
    let mut a = Args::default();
    let mut it = argv.iter();
    while let Some(arg) = it.next() {
        let flag = arg.as_str();
        match flag {
            "bench" if !a.bench => a.bench = true,
            "-w" | "--width" => a.width = number(value(&mut it, flag)?, flag)?,
            "-h" | "--height" => a.height = number(value(&mut it, flag)?, flag)?,
            "--tick-rate" | "-tick_rate" => a.tick_rate = number(value(&mut it, flag)?, flag)?,
            "--scene" => a.scene = value(&mut it, flag)?.clone(),
            "--model" => a.model = Some(value(&mut it, flag)?.into()),
            "--preset" => a.preset = value(&mut it, flag)?.to_ascii_lowercase(),
            "--effects" => a.effects = parse_effects(value(&mut it, flag)?)?,
            "--tonemap" => a.tonemap = Some(value(&mut it, flag)?.to_ascii_lowercase()),
            "--exposure" => a.exposure = number(value(&mut it, flag)?, flag)?,
            "--gamma" => a.gamma = Some(value(&mut it, flag)?.clone()),
            "--camera" => a.camera = Some(parse_camera(value(&mut it, flag)?)?),
            "--headless" => a.headless = true,
            "--frames" => a.frames = Some(number(value(&mut it, flag)?, flag)?),
            "--screenshot" => a.screenshot = Some(value(&mut it, flag)?.into()),
            "--shader-dir" => a.shader_dir = Some(value(&mut it, flag)?.into()),
            "--timing" => a.timing = value(&mut it, flag)?.clone(),
            "--json" => a.json = Some(value(&mut it, flag)?.into()),
            "--debug" => a.debug = parse_debug(value(&mut it, flag)?)?,
            "--all-presets" => a.all_presets = true,
            "--help" | "-?" => a.help = true,
            other => bail!("unknown option '{other}' (see --help)"),
        }
    }
    validate(&a)?;
    Ok(a)
}

fn validate(a: &Args) -> Result<()> {
    if a.width == 0 || a.height == 0 || a.width > 16384 || a.height > 16384 {
        bail!("window size {}x{} must be within 1..=16384", a.width, a.height);
    }
    if !(a.tick_rate.is_finite() && a.tick_rate > 0.0 && a.tick_rate <= 10_000.0) {
        bail!("--tick-rate {} must be within (0, 10000]", a.tick_rate);
    }
    if !["low", "medium", "high", "ultra"].contains(&a.preset.as_str()) {
        bail!("--preset '{}': expected low, medium, high or ultra", a.preset);
    }
    if !["default", "spheres", "cube"].contains(&a.scene.as_str()) {
        bail!("--scene '{}': expected default, spheres or cube", a.scene);
    }
    if !["auto", "sync", "async", "off"].contains(&a.timing.as_str()) {
        bail!("--timing '{}': expected auto, sync, async or off", a.timing);
    }
    if !(a.exposure.is_finite() && a.exposure > 0.0) {
        bail!("--exposure {} must be a positive number", a.exposure);
    }
    Ok(())
}

fn parse_effects(list: &str) -> Result<Vec<String>> {
    match list {
        "all" => return Ok(ALL_EFFECTS.iter().map(|s| s.to_string()).collect()),
        "none" | "" => return Ok(Vec::new()),
        _ => {}
    }
    parse_list(list, ALL_EFFECTS, "--effects", "effect")
}

/// Splits a comma list, each name one of `known`.
fn parse_list(list: &str, known: &[&str], flag: &str, what: &str) -> Result<Vec<String>> {
    list.split(',')
        .map(|v| {
            let v = v.trim();
            if known.contains(&v) {
                Ok(v.to_string())
            } else {
                Err(anyhow!("{flag}: unknown {what} '{v}'; known: {}", known.join(",")))
            }
        })
        .collect()
}

/// Debug views `--debug` knows.
pub const DEBUG_VIEWS: &[&str] = &["hud", "normals", "tangents", "bitangents", "uvs", "tbn", "buffers", "naninf"];

fn parse_debug(list: &str) -> Result<Vec<String>> {
    parse_list(list, DEBUG_VIEWS, "--debug", "view")
}

fn parse_camera(s: &str) -> Result<[f32; 5]> {
    let v: Vec<f32> = s
        .split(',')
        .map(|x| x.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("--camera '{s}': expected x,y,z,yaw,pitch"))?;
    let arr: [f32; 5] = v.try_into().map_err(|_| anyhow!("--camera '{s}': expected 5 numbers x,y,z,yaw,pitch"))?;
    if arr.iter().any(|x| !x.is_finite()) {
        bail!("--camera '{s}': numbers must be finite");
    }
    Ok(arr)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Result<Args> {
        parse(&s.split_whitespace().map(String::from).collect::<Vec<_>>())
    }

    #[test]
    fn defaults_and_flags() {
        let a = args("").unwrap();
        assert_eq!((a.width, a.height, a.tick_rate), (1280, 720, 60.0));
        let a = args("-w 640 -h 360 --tick-rate 120 --effects shadows,bloom --headless --frames 3").unwrap();
        assert_eq!((a.width, a.height, a.tick_rate, a.frames), (640, 360, 120.0, Some(3)));
        assert_eq!(a.effects, ["shadows", "bloom"]);
        assert!(args("bench --scene spheres --json x.json").unwrap().bench);
    }

    #[test]
    fn bad_input_is_a_clear_error() {
        assert!(args("-w 0").unwrap_err().to_string().contains("1..=16384"));
        assert!(args("--effects fog").unwrap_err().to_string().contains("unknown effect 'fog'"));
        assert!(args("--camera 1,2,3").unwrap_err().to_string().contains("5 numbers"));
        assert!(args("--frobnicate").unwrap_err().to_string().contains("unknown option"));
        assert!(args("-w").unwrap_err().to_string().contains("needs a value"));
        assert!(args("--tick-rate nan").is_err());
    }
}
