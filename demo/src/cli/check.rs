//! Checks of each value (ranges, names, lists) and, in [`check_files`], of the paths.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use super::{usage, Aa, Args, DebugView, Effect, Gamma, Mode, Named, UsageError, GAMMA_RANGE, MAX_SIZE};

fn number<T: std::str::FromStr>(flag: &str, s: &str) -> Result<T, UsageError> {
    s.trim().parse().map_err(|_| usage!("{flag} '{s}': not a number"))
}

/// A width or height: 1..=[`MAX_SIZE`].
pub fn size(flag: &str, s: &str) -> Result<u32, UsageError> {
    let n: u64 = number(flag, s)?;
    if n == 0 || n > MAX_SIZE as u64 {
        return Err(usage!("{flag} '{s}': must be within 1..={MAX_SIZE}"));
    }
    Ok(n as u32)
}

/// `--tick-rate`: (0, 10000] Hz.
pub fn tick_rate(s: &str) -> Result<f64, UsageError> {
    let v: f64 = number("--tick-rate", s)?;
    if !(v.is_finite() && v > 0.0 && v <= 10_000.0) {
        return Err(usage!("--tick-rate '{s}': must be within (0, 10000] Hz"));
    }
    Ok(v)
}

/// `--exposure`: a finite number > 0.
pub fn exposure(s: &str) -> Result<f32, UsageError> {
    let v: f32 = number("--exposure", s)?;
    if !(v.is_finite() && v > 0.0) {
        return Err(usage!("--exposure '{s}': must be a finite number > 0"));
    }
    Ok(v)
}

/// A number within `range`; out of it, an error naming the flag, the value and `what` the
/// range is (`"0..=16 pixels (0: full detail)"`).
fn within(flag: &str, s: &str, range: std::ops::RangeInclusive<f32>, what: &str) -> Result<f32, UsageError> {
    let v: f32 = number(flag, s)?;
    if !range.contains(&v) {
        return Err(usage!("{flag} '{s}': must be within {what}"));
    }
    Ok(v)
}

/// `--lod`: a screen-space error bound in pixels, 0 (full detail) to 16.
pub fn lod(s: &str) -> Result<f32, UsageError> {
    within("--lod", s, 0.0..=16.0, "0..=16 pixels (0: full detail)")
}

/// `--ao-radius`: the AO's world-space radius in metres, within `AoSettings`' range.
pub fn ao_radius(s: &str) -> Result<f32, UsageError> {
    within("--ao-radius", s, 0.01..=100.0, "0.01..=100 metres")
}

/// `--ao-falloff`: the share of the AO radius over which an occluder fades, 0 to 1.
pub fn ao_falloff(s: &str) -> Result<f32, UsageError> {
    within("--ao-falloff", s, 0.0..=1.0, "0..=1 (0: a hard cutoff at the radius)")
}

/// `--focus`: the focus distance in metres, 0.01 to 10 km (beyond the focal length: checked
/// with the lens, [`lens`]).
pub fn focus(s: &str) -> Result<f32, UsageError> {
    within("--focus", s, 0.01..=10_000.0, "0.01..=10000 metres")
}

/// `--f-stop`: the f-number, within `ThinLens`' range.
pub fn f_stop(s: &str) -> Result<f32, UsageError> {
    within("--f-stop", s, 0.5..=64.0, "0.5..=64")
}

/// `--ev-compensation`: auto exposure's compensation in EV, within its setting's range.
pub fn ev_compensation(s: &str) -> Result<f32, UsageError> {
    within("--ev-compensation", s, -8.0..=8.0, "-8..=8 EV")
}

/// `--shutter`: motion blur's shutter angle in degrees.
pub fn shutter(s: &str) -> Result<f32, UsageError> {
    within("--shutter", s, 0.0..=360.0, "0..=360 degrees")
}

/// `--pan`: the bench camera's slide per frame in metres.
pub fn pan(s: &str) -> Result<f32, UsageError> {
    within("--pan", s, 0.0..=10.0, "0..=10 metres a frame")
}

/// `--focal-length`: millimetres, within `ThinLens`' range.
pub fn focal_length(s: &str) -> Result<f32, UsageError> {
    within("--focal-length", s, 1.0..=1000.0, "1..=1000 mm")
}

/// The lens of `--focus`, `--f-stop` and `--focal-length` over the default one. Without
/// `--focal-length`, the focal length that frames the scenes' field of view (the default
/// camera's 60°) at the focus distance, so that the blur matches the image; with it, the view
/// is framed through the lens. An error when the focus is not beyond the focal length (nothing
/// could be in focus).
pub fn lens(
    focus: Option<f32>,
    f_stop: Option<f32>,
    focal_length_mm: Option<f32>,
) -> Result<glfx_core::lens::ThinLens, UsageError> {
    let d = glfx_core::lens::ThinLens::default();
    let lens = glfx_core::lens::ThinLens {
        focus_distance: focus.unwrap_or(d.focus_distance),
        f_number: f_stop.unwrap_or(d.f_number),
        ..d
    };
    let lens = match focal_length_mm {
        Some(mm) => glfx_core::lens::ThinLens { focal_length: mm / 1000.0, ..lens },
        None => lens.with_fov_y(glfx_core::Camera::default().fov_y),
    };
    if lens.focus_distance <= lens.focal_length {
        return Err(usage!(
            "--focus {} m: must be beyond the focal length ({} mm)",
            lens.focus_distance,
            lens.focal_length * 1000.0
        ));
    }
    Ok(lens)
}

/// `--gamma`: `srgb` or a number in [`GAMMA_RANGE`].
pub fn gamma(s: &str) -> Result<Gamma, UsageError> {
    if s.trim().eq_ignore_ascii_case("srgb") {
        return Ok(Gamma::Srgb);
    }
    match s.trim().parse::<f32>() {
        Ok(v) if GAMMA_RANGE.contains(&v) => Ok(Gamma::Power(v)),
        _ => Err(usage!("--gamma '{s}': expected srgb or a number in 1..=3")),
    }
}

/// `--frames`: at least 1.
pub fn frames(s: &str) -> Result<u64, UsageError> {
    match number::<u64>("--frames", s)? {
        0 => Err(usage!("--frames '{s}': must be at least 1")),
        n => Ok(n),
    }
}

/// One named value (`--scene`, `--preset`, `--tonemap`, `--timing`).
pub fn named<T: Named>(flag: &str, s: &str) -> Result<T, UsageError> {
    T::from_name(s).ok_or_else(|| usage!("{flag} '{s}': unknown {}, expected {}", T::WHAT, T::expected()))
}

/// `--debug`: the built-in views, and at most one scene feature's full-screen view (its index
/// in `SCENE_FEATURES`).
pub fn debug(s: &str) -> Result<(Vec<DebugView>, Option<usize>), UsageError> {
    let (mut views, mut feature) = (Vec::new(), None);
    for item in s.split(',') {
        match super::feature_views().find(|(_, n)| n.eq_ignore_ascii_case(item.trim())) {
            Some((i, _)) if feature.is_some_and(|f| f != i) => {
                return Err(usage!("--debug: one scene feature's view at a time ('{}')", item.trim()));
            }
            Some((i, _)) => feature = Some(i),
            None => {
                let v: DebugView = named("--debug", item)?;
                if !views.contains(&v) {
                    views.push(v);
                }
            }
        }
    }
    Ok((views, feature))
}

/// `--effects`: `all`, `none` (or empty) or a list.
pub fn effects(s: &str) -> Result<Vec<Effect>, UsageError> {
    match s.trim() {
        "all" => Ok(super::all_effects()),
        "none" | "" => Ok(Vec::new()),
        _ => {
            let mut out = Vec::new();
            for item in s.split(',') {
                let e = Effect::from_name(item).ok_or_else(|| {
                    let names: Vec<&str> = Effect::every().map(Effect::name).collect();
                    usage!("--effects '{}': unknown effect, expected {}, all or none", item.trim(), names.join(", "))
                })?;
                if !out.contains(&e) {
                    out.push(e);
                }
            }
            Ok(out)
        }
    }
}

/// `--aa`: `none` or an anti-aliasing stage's name.
pub fn aa(s: &str) -> Result<Aa, UsageError> {
    Aa::from_name(s).ok_or_else(|| {
        usage!("--aa '{}': unknown anti-aliasing method, expected {}", s.trim(), Aa::choices().replace(" |", ","))
    })
}

/// `--camera x,y,z,yaw,pitch`: five finite numbers.
pub fn camera(s: &str) -> Result<[f32; 5], UsageError> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 5 {
        return Err(usage!("--camera '{s}': expected 5 numbers x,y,z,yaw,pitch, got {}", parts.len()));
    }
    let mut out = [0.0f32; 5];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = match p.trim().parse::<f32>() {
            Ok(v) if v.is_finite() => v,
            _ => return Err(usage!("--camera '{s}': '{}' is not a finite number", p.trim())),
        };
    }
    Ok(out)
}

/// A path value: present and not empty.
pub fn path(flag: &str, v: Result<OsString, lexopt::Error>) -> Result<PathBuf, UsageError> {
    let v = v.map_err(|_| usage!("{flag} needs a value (see --help)"))?;
    if v.is_empty() {
        return Err(usage!("{flag}: the path is empty"));
    }
    Ok(PathBuf::from(v))
}

/// Options that only make sense together.
pub fn combination(a: &Args) -> Result<(), UsageError> {
    if a.mode == Mode::Soak && a.frames.is_none() {
        return Err(usage!("soak: --frames <N> is required"));
    }
    if a.mode != Mode::Run && a.debug.contains(&DebugView::NanInf) {
        return Err(usage!("--debug naninf: only in the showcase, not in bench or soak"));
    }
    if let Some(i) = a.debug_feature.filter(|&i| !a.effects.contains(&Effect::Feature(i))) {
        let name = Effect::Feature(i).name();
        return Err(usage!("--debug {name}: {name} is not in --effects, so there is nothing to show"));
    }
    lens(a.focus, a.f_stop, a.focal_length_mm)?;
    Ok(())
}

/// `on` or `off`.
pub fn on_off(flag: &str, s: &str) -> Result<bool, UsageError> {
    match s.trim().to_ascii_lowercase().as_str() {
        "on" => Ok(true),
        "off" => Ok(false),
        other => Err(usage!("{flag} {other}: expected on or off")),
    }
}

/// `--environment`: `sky`, `none`, `uniform` or a path ending in `.hdr`.
pub fn environment(v: Result<OsString, lexopt::Error>) -> Result<super::EnvironmentArg, UsageError> {
    use super::EnvironmentArg as E;
    let v = path("--environment", v)?.into_os_string();
    match v.to_str().map(str::trim) {
        Some(s) if s.eq_ignore_ascii_case("sky") => Ok(E::Sky),
        Some(s) if s.eq_ignore_ascii_case("none") => Ok(E::None),
        Some(s) if s.eq_ignore_ascii_case("uniform") => Ok(E::Uniform),
        _ => {
            let p = std::path::PathBuf::from(v);
            let hdr = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("hdr"));
            if !hdr {
                return Err(usage!(
                    "--environment {}: expected sky, none, uniform or a path to a Radiance .hdr file",
                    p.display()
                ));
            }
            Ok(E::Hdr(p))
        }
    }
}

/// Checks every path named on the command line: the model and environment are readable files,
/// the shader folder a folder, and the outputs' folders exist.
pub fn check_files(a: &Args) -> Result<(), UsageError> {
    if let Some(super::EnvironmentArg::Hdr(h)) = &a.environment {
        let meta = std::fs::metadata(h).map_err(|e| usage!("--environment {}: {}", h.display(), io_cause(&e)))?;
        if meta.is_dir() {
            return Err(usage!("--environment {}: is a folder, expected a .hdr file", h.display()));
        }
    }
    if let Some(m) = &a.model {
        let meta = std::fs::metadata(m).map_err(|e| usage!("--model {}: {}", m.display(), io_cause(&e)))?;
        if meta.is_dir() {
            return Err(usage!("--model {}: is a folder, expected an .obj, .gltf or .glb file", m.display()));
        }
    }
    if let Some(d) = &a.shader_dir {
        match std::fs::metadata(d) {
            Ok(meta) if meta.is_dir() => {}
            Ok(_) => return Err(usage!("--shader-dir {}: not a folder", d.display())),
            Err(e) => return Err(usage!("--shader-dir {}: {}", d.display(), io_cause(&e))),
        }
    }
    for (flag, out) in [("--screenshot", &a.screenshot), ("--json", &a.json)] {
        if let Some(p) = out {
            let parent = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
            if !parent.is_dir() {
                return Err(usage!("{flag} {}: folder {} does not exist", p.display(), parent.display()));
            }
        }
    }
    Ok(())
}

/// The OS error without its `(os error N)` suffix.
fn io_cause(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file or folder".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
}
