//! `glfx aa`'s temporal figures: flicker on a still camera and the error along a moving camera
//! path against each frame's own 4×4 supersampled truth (`super::aa` has the truth's method).
//!
//! - **Flicker**: the mean frame-to-frame change (8-bit codes, all pixels and channels) over 16
//!   frames of a still camera. `none` and the spatial methods are rendered with TAA's jitter
//!   sequence applied (the frames TAA would be fed), so the figure is what the jitter costs
//!   without a temporal filter; without jitter their frames do not change at all.
//! - **Moving**: the camera turns 0.3° and slides 1 cm to its right each frame for 40 frames;
//!   frames 16, 20, ..., 36 are compared with their own supersampled truth (mean, and over the
//!   pixels where that frame without AA is more than 8 codes off).

use anyhow::Result;
use glfx_core::{Camera, Scene};
use glfx_gl::Context;

use super::aa::{edges, errors, lit_only, renderer, truth_of};
use crate::presets::Preset;
use crate::renderer::Features;
use glfx::cli::{Aa, Args, Named, PresetName};
use glfx_effects::post::{PostFeatures, STAGES};
use glfx_effects::taa::TaaSettings;

/// One method's temporal figures.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TemporalPoint {
    /// `none` or the stage's name.
    pub method: String,
    /// The preset its settings came from.
    pub preset: String,
    /// Mean frame-to-frame change on a still camera, codes.
    pub flicker: f64,
    /// Mean error along the moving path, codes.
    pub moving_mean: f64,
    /// Mean error over each path frame's edge pixels, codes.
    pub moving_edge_mean: f64,
}

/// Frames of the path, and those that are measured.
const PATH_FRAMES: usize = 40;
const MEASURED: [usize; 6] = [16, 20, 24, 28, 32, 36];

fn path_camera(base: &Camera, k: usize) -> Camera {
    let mut c = *base;
    c.yaw += (0.3 * k as f32).to_radians();
    c.position += c.right() * (0.01 * k as f32);
    c
}

fn mean_change(a: &[u8], b: &[u8]) -> f64 {
    let d: u64 = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c]) as u64).sum::<u64>())
        .sum();
    d as f64 / (3.0 * (a.len() / 4).max(1) as f64)
}

/// Every method's temporal figures.
pub fn measure(ctx: &Context, args: &Args, scene: &Scene) -> Result<Vec<TemporalPoint>> {
    let size = (args.width, args.height);
    let mut plain = renderer(ctx, args, scene, (lit_only(), Preset::from_args(args)))?;
    let truths: Vec<(Vec<u8>, Vec<bool>)> = MEASURED
        .iter()
        .map(|&k| {
            let cam = path_camera(&scene.camera, k);
            let truth = truth_of(&mut plain, scene, &cam, size)?;
            plain.render(scene, &cam)?;
            let edge = edges(&plain.read_frame().2, &truth);
            Ok((truth, edge))
        })
        .collect::<Result<_>>()?;
    let jitter = TaaSettings::HIGH;
    let mut out = Vec::new();
    let base = Preset::from_args(args);
    let configs = super::aa::supported(ctx).flat_map(|aa| {
        let presets: &[(&str, PresetName)] =
            if aa.stage.is_some() { PresetName::NAMES } else { &[("-", PresetName::High)] };
        presets.iter().map(move |&(n, p)| (aa, n, p))
    });
    for (aa, preset_name, preset) in configs {
        let name = aa.name();
        let stage = aa.stage.map(|i| &STAGES[i].info);
        // Only the method's settings change with the preset.
        let mut p = base.clone();
        if let Some(s) = stage {
            p.post.take_stage(s.name, &Preset::named(preset).post);
        }
        let temporal = stage.is_some_and(|s| s.needs.history);
        let post = stage.map_or(PostFeatures::NONE, |s| PostFeatures::NONE.set(s.name, true).expect("registered"));
        let mut r = renderer(ctx, args, scene, (Features { post, msaa: aa.msaa, ..lit_only() }, p.clone()))?;
        // A still camera: converge, then 16 frames. The renderer jitters a temporal method's frames
        // itself; the others get the same sequence from here.
        let still =
            |k: usize| if temporal { scene.camera } else { scene.camera.jittered(jitter.jitter(k as u64), size) };
        let mut frames = Vec::new();
        for k in 0..64 + 17 {
            r.render(scene, &still(k))?;
            if k >= 64 {
                frames.push(r.read_frame().2);
            }
        }
        let flicker = frames.windows(2).map(|w| mean_change(&w[0], &w[1])).sum::<f64>() / 16.0;
        // The moving path, from a fresh history.
        let mut r = renderer(ctx, args, scene, (Features { post, msaa: aa.msaa, ..lit_only() }, p))?;
        let (mut mean, mut edge_mean) = (0.0, 0.0);
        for k in 0..PATH_FRAMES {
            r.render(scene, &path_camera(&scene.camera, k))?;
            if let Some(i) = MEASURED.iter().position(|&m| m == k) {
                let px = r.read_frame().2;
                let (m, e) = errors(&px, &truths[i].0, &truths[i].1);
                (mean, edge_mean) = (mean + m / MEASURED.len() as f64, edge_mean + e / MEASURED.len() as f64);
            }
        }
        eprintln!("{name} {preset_name}: flicker {flicker:.3}, moving mean {mean:.3}, edges {edge_mean:.2} codes");
        let (method, preset) = (name, preset_name.into());
        out.push(TemporalPoint { method, preset, flicker, moving_mean: mean, moving_edge_mean: edge_mean });
    }
    Ok(out)
}

/// The spinning cube (`--scene cube`, 0.8 rad/s at 60 Hz) seen still, per method at the base
/// preset, TAA with and without the cube's motion vectors: `(label, mean, edge mean)` over
/// frames 16, 20, ..., 36 against each frame's truth.
pub fn spinning(ctx: &Context, args: &Args) -> Result<Vec<(String, f64, f64)>> {
    let cube_args = Args { scene: glfx::cli::SceneName::Cube, model: None, camera: None, ..args.clone() };
    let mut scene = crate::scenes::build(&cube_args)?;
    let size = (args.width, args.height);
    let spin_to = |scene: &mut Scene, k: usize| {
        let mut angle = 0.0;
        for _ in 0..k {
            crate::app::spin_cube(scene, &mut angle, 1.0 / 60.0);
        }
    };
    let mut plain = renderer(ctx, args, &scene, (lit_only(), Preset::from_args(args)))?;
    let mut truths = Vec::new();
    for &k in &MEASURED {
        spin_to(&mut scene, k);
        plain.gpu_scene().update_transforms(&scene);
        let truth = truth_of(&mut plain, &scene, &scene.camera, size)?;
        plain.render(&scene, &scene.camera)?;
        truths.push((truth.clone(), edges(&plain.read_frame().2, &truth)));
    }
    let mut out = Vec::new();
    for (label, aa, vectors) in [
        ("none", Aa::NONE, true),
        ("fxaa", Aa::from_name("fxaa").unwrap_or(Aa::NONE), true),
        ("smaa", Aa::from_name("smaa").unwrap_or(Aa::NONE), true),
        ("taa", Aa::from_name("taa").unwrap_or(Aa::NONE), true),
        ("taa without motion vectors", Aa::from_name("taa").unwrap_or(Aa::NONE), false),
    ] {
        let post = aa
            .stage
            .map_or(PostFeatures::NONE, |i| PostFeatures::NONE.set(STAGES[i].info.name, true).expect("registered"));
        let mut r = renderer(ctx, args, &scene, (Features { post, ..lit_only() }, Preset::from_args(args)))?;
        r.motion_vectors = vectors;
        let (mut angle, mut mean, mut edge_mean) = (0.0, 0.0, 0.0);
        let mut s = scene.clone();
        for k in 0..PATH_FRAMES {
            if k > 0 {
                crate::app::spin_cube(&mut s, &mut angle, 1.0 / 60.0);
            }
            r.gpu_scene().update_transforms(&s);
            r.render(&s, &s.camera)?;
            if let Some(i) = MEASURED.iter().position(|&m| m == k) {
                let (m, e) = errors(&r.read_frame().2, &truths[i].0, &truths[i].1);
                (mean, edge_mean) = (mean + m / MEASURED.len() as f64, edge_mean + e / MEASURED.len() as f64);
            }
        }
        eprintln!("spinning cube, {label}: mean {mean:.3}, edges {edge_mean:.2} codes");
        out.push((label.to_string(), mean, edge_mean));
    }
    Ok(out)
}

/// The markdown table.
pub fn table(points: &[TemporalPoint], spinning: &[(String, f64, f64)]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "\nTemporal (each method's presets; the rest of the frame at --preset): flicker = mean frame-to-frame change on a still camera, jittered;\n\
         moving = error along a turning, sliding camera path against each frame's 4x4 supersampled truth:\n\n\
         | method | preset | flicker codes | moving mean codes | moving edge mean codes |\n|---|---|---|---|---|\n",
    );
    for p in points {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:.2} |",
            p.method, p.preset, p.flicker, p.moving_mean, p.moving_edge_mean
        );
    }
    s.push_str("\nThe spinning cube (--scene cube, still camera) against each frame's truth:\n\n| method | mean codes | edge mean codes |\n|---|---|---|\n");
    for (label, mean, edge) in spinning {
        let _ = writeln!(s, "| {label} | {mean:.3} | {edge:.2} |");
    }
    s
}
