//! The light sweep (`glfx bench --scene lights`): the frame, the lit pass and the light list's
//! CPU step against the number of lights, from 1 to 1,024, without culling (a loop over every
//! light: from uniforms up to 16, then from the buffer) and with clusters at every count.

use std::fmt::Write;

use anyhow::Result;
use glfx::cli::Args;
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
            };
            eprintln!("{n} lights, {}: lit {:.2} ms", if culled { "clustered" } else { "every light" }, row.lit_ms);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The table, in ms and in copy passes.
pub fn table(rows: &[LightRow], copy_ms: f64) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "\nLights: the lit pass against the number of lights (--scene lights; GPU ms, and x one copy pass):\n\n\
         | lights | every light: lit pass | clustered: lit pass | clustered: light list (CPU) | frame, every light | frame, clustered |\n\
         |---|---|---|---|---|---|\n",
    );
    let c = |ms: f64| format!("{ms:.2} ({:.1}x)", ms / copy_ms.max(1e-9));
    for n in COUNTS {
        let (Some(all), Some(cl)) =
            (rows.iter().find(|r| r.lights == n && !r.culled), rows.iter().find(|r| r.lights == n && r.culled))
        else {
            continue;
        };
        let _ = writeln!(
            s,
            "| {n} | {} | {} | {:.3} | {:.1} | {:.1} |",
            c(all.lit_ms),
            c(cl.lit_ms),
            cl.list_ms,
            all.frame_ms,
            cl.frame_ms
        );
    }
    s
}
