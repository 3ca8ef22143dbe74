//! The light sweep (`glfx bench --scene lights`): the frame, the lit pass and the light list's
//! CPU step against the number of lights, from 1 to 1,024, without culling (a loop over every
//! light: from uniforms up to 16, then from the buffer) and with clusters at every count; then
//! the frame, the light shadows' faces and the lit pass against the number of lights that cast
//! shadows, from 0 to 8, redrawn every frame.

use std::fmt::Write;

use anyhow::Result;
use glfx::cli::{Args, Named, PresetName};
use glfx_effects::light_shadows::LightShadowSettings;
use glfx_effects::lights::LightSettings;
use glfx_gl::Context;

use super::{run_frames, Features};
use crate::presets::Preset;

/// The light counts measured.
pub const COUNTS: [usize; 6] = [1, 4, 16, 64, 256, 1024];

/// One measurement.
pub struct LightRow {
    pub lights: usize,
    /// Culled per cluster (at every count), or every light looped over.
    pub culled: bool,
    pub frame_ms: f64,
    pub lit_ms: f64,
    pub list_ms: f64,
    /// This row's own copy pass ms.
    pub copy_ms: f64,
}

/// The lights scene at each of [`COUNTS`], both ways, with `features`.
pub fn sweep(ctx: &Context, args: &Args, features: &Features, frames: usize) -> Result<Vec<LightRow>> {
    let aspect = args.width as f32 / args.height as f32;
    let mut rows = Vec::new();
    for n in COUNTS {
        let scene = crate::scenes::lights_with(aspect, n);
        for culled in [false, true] {
            let mut preset = Preset::from_args(args);
            if let Some(l) = preset.scene.get_mut::<LightSettings>() {
                *l = if culled {
                    LightSettings { direct_up_to: 0, culling: true, ..l.clone() }
                } else {
                    LightSettings { culling: false, ..l.clone() }
                };
            }
            let run = run_frames(ctx, args, preset, &scene, features.clone(), frames)?;
            let pass = |name: &str| run.passes().iter().find(|p| p.0 == name).map_or(0.0, |p| p.2);
            let row = LightRow {
                lights: n,
                culled,
                frame_ms: run.frame_ms,
                lit_ms: pass("lit"),
                list_ms: pass("light-list"),
                copy_ms: run.copy_ms,
            };
            eprintln!("{n} lights, {}: lit {:.2} ms", if culled { "clustered" } else { "every light" }, row.lit_ms);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The table, in ms and in copy passes.
pub fn table(rows: &[LightRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "\nLights: the lit pass against the number of lights (--scene lights; GPU ms, and x the row's own copy pass):\n\n\
         | lights | every light: lit pass | clustered: lit pass | clustered: light list (CPU) | frame, every light | frame, clustered |\n\
         |---|---|---|---|---|---|\n",
    );
    let c = |ms: f64, r: &LightRow| format!("{ms:.2} ({:.1}x)", ms / r.copy_ms.max(1e-9));
    for n in COUNTS {
        let (Some(all), Some(cl)) =
            (rows.iter().find(|r| r.lights == n && !r.culled), rows.iter().find(|r| r.lights == n && r.culled))
        else {
            continue;
        };
        let _ = writeln!(
            s,
            "| {n} | {} | {} | {:.3} | {:.1} | {:.1} |",
            c(all.lit_ms, all),
            c(cl.lit_ms, cl),
            cl.list_ms,
            all.frame_ms,
            cl.frame_ms
        );
    }
    s
}

/// The numbers of casting lights measured: the street lamp (a spot, one face), then the
/// lantern, then field lights (points, six faces each).
pub const CASTERS: [usize; 5] = [0, 1, 2, 4, 8];

/// One measurement of the shadow sweep.
pub struct ShadowRow {
    pub preset: PresetName,
    pub casters: usize,
    /// Shadow-map faces drawn each frame.
    pub faces: usize,
    pub frame_ms: f64,
    pub shadow_ms: f64,
    pub lit_ms: f64,
    /// This row's own copy pass ms.
    pub copy_ms: f64,
}

/// `--scene lights` at each preset with the first `k` of [`CASTERS`]' lights casting (a budget
/// of `k`, the maps redrawn every frame) and the others not, with `features`.
pub fn shadow_sweep(ctx: &Context, args: &Args, features: &Features, frames: usize) -> Result<Vec<ShadowRow>> {
    let aspect = args.width as f32 / args.height as f32;
    let mut rows = Vec::new();
    for &(_, preset_name) in PresetName::NAMES {
        for k in CASTERS {
            let mut scene = crate::scenes::lights(aspect);
            let spots = scene.spot_lights.len();
            for (i, spot) in scene.spot_lights.iter_mut().enumerate() {
                spot.shadows = i < k;
            }
            for (i, point) in scene.point_lights.iter_mut().enumerate() {
                point.shadows = spots + i < k;
            }
            let mut preset = Preset::from_args(&Args { preset: preset_name, ..args.clone() });
            if let Some(l) = preset.scene.get_mut::<LightShadowSettings>() {
                *l = LightShadowSettings { budget: k.max(1), cache: false, ..l.clone() };
            }
            let run = run_frames(ctx, args, preset, &scene, features.clone(), frames)?;
            let pass = |name: &str| run.passes().iter().find(|p| p.0 == name).map_or(0.0, |p| p.2);
            let row = ShadowRow {
                preset: preset_name,
                casters: k,
                faces: k.min(spots) + 6 * k.saturating_sub(spots),
                frame_ms: run.frame_ms,
                shadow_ms: pass("light-shadows"),
                lit_ms: pass("lit"),
                copy_ms: run.copy_ms,
            };
            eprintln!(
                "{} with {k} casting lights: faces {:.2} ms, lit {:.2} ms",
                preset_name.name(),
                row.shadow_ms,
                row.lit_ms
            );
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The shadow sweep's table: per number of casting lights, each preset's faces and lit pass
/// in ms and in copy passes.
pub fn shadow_table(rows: &[ShadowRow]) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "\nLight shadows against the number of casting lights (--scene lights, redrawn every frame; GPU ms, and x the row's own copy pass):\n\n\
         | casting lights | faces | preset | light-shadow faces | lit pass | frame |\n\
         |---|---|---|---|---|---|\n",
    );
    for k in CASTERS {
        for r in rows.iter().filter(|r| r.casters == k) {
            let c = |ms: f64| format!("{ms:.2} ({:.1}x)", ms / r.copy_ms.max(1e-9));
            let (shadow, lit) = (c(r.shadow_ms), c(r.lit_ms));
            let _ = writeln!(s, "| {k} | {} | {} | {shadow} | {lit} | {:.1} |", r.faces, r.preset.name(), r.frame_ms);
        }
    }
    s
}
