//! The speed/accuracy picture (`--all-presets`): for each effect, every preset of that effect
//! with every other effect at ULTRA, and the level-of-detail sweep. Each point is one frame:
//! the cost of the passes the effect changes (in copy passes; the whole frame moves too much
//! with this machine's drift) against the frame's mean error (8-bit codes) from the all-ULTRA,
//! full-detail frame of the same run. Each series runs its points in 3 interleaved rounds and
//! takes the median cost. Written as an SVG scatter plot, one polyline per effect.

use std::fmt::Write as _;

use anyhow::{Context as _, Result};
use glfx_core::Scene;
use glfx_gl::Context;

use glfx_core::image_diff::{image_error, ImageError};

use super::lod::frame_with;
use crate::presets::Preset;
use crate::renderer::Features;
use glfx::cli::{Args, PresetName};
use glfx_effects::features::SCENE_FEATURES;
use glfx_effects::post::{Slot, StageInfo, STAGES};

/// One point: `(series, label, ms of the passes the series changes, error)`.
pub type Point = (&'static str, String, f64, ImageError);

const PRESETS: [(&str, PresetName); 4] = [
    ("low", PresetName::Low),
    ("medium", PresetName::Medium),
    ("high", PresetName::High),
    ("ultra", PresetName::Ultra),
];

/// `base` (ULTRA, shadows redrawn every frame so their cost shows) with `series`'s setting
/// taken from `p`.
fn with_one(base: &Preset, series: &str, p: &Preset) -> Preset {
    let mut out = base.clone();
    match series {
        "hdr format" => out.hdr_format = p.hdr_format,
        // A scene feature's (`p` has the same command-line options as `base`), else a stage's.
        name => {
            if !out.scene.take_feature(name, &p.scene) {
                out.post.take_stage(name, &p.post);
            }
        }
    }
    out
}

/// The scene features with a series (each declares the passes its presets change).
fn feature_series() -> impl Iterator<Item = (&'static str, &'static [&'static str])> {
    SCENE_FEATURES.iter().filter_map(|e| e.info.pareto.map(|passes| (e.info.name, passes)))
}

/// The post stages with a series: the layer stages (an anti-aliasing method is measured against
/// the supersampled frame instead, docs/effects/aa.md).
fn stage_series() -> impl Iterator<Item = &'static StageInfo> {
    STAGES.iter().map(|e| &e.info).filter(|i| i.slot == Slot::Layer)
}

/// The passes each series changes: a stage's own and the tone mapping it composites in.
fn series_passes(series: &str) -> Vec<&'static str> {
    if let Some(stage) = stage_series().find(|i| i.name == series) {
        return stage.passes.iter().copied().chain(["tonemap"]).collect();
    }
    if let Some((_, passes)) = feature_series().find(|(name, _)| *name == series) {
        return passes.to_vec();
    }
    match series {
        "lod" => vec!["shadow", "lit"],
        _ => ["clear", "lit", "sky"]
            .into_iter()
            .chain(stage_series().flat_map(|i| i.passes.iter().copied()))
            .chain(["tonemap"])
            .collect(),
    }
}

/// Interleaved rounds per series: each point's cost is the median of its rounds, so a drift
/// of the machine's speed during one series hits all of its points alike.
const ROUNDS: usize = 3;

/// Measures every point.
pub fn measure(ctx: &Context, args: &Args, scene: &Scene, frames: usize) -> Result<Vec<Point>> {
    let features = Features::from_effects(&glfx::cli::all_effects());
    let ultra_args = Args { preset: PresetName::Ultra, static_shadows: false, lod: None, ..args.clone() };
    let base = Preset::from_args(&ultra_args);
    let reference = frame_with(ctx, args, base.clone(), scene, &features, frames)?;
    let run = Run { ctx, args, scene, features: &features, frames, reference: &reference.pixels };
    let mut points: Vec<Point> = Vec::new();
    let series_names =
        feature_series().map(|(name, _)| name).chain(stage_series().map(|i| i.name)).chain(["hdr format"]);
    for series in series_names {
        let configs = PRESETS
            .iter()
            .map(|&(name, preset)| {
                let p = Preset::from_args(&Args { preset, ..ultra_args.clone() });
                (name.to_string(), with_one(&base, series, &p))
            })
            .collect();
        points.extend(run.series(series, configs)?);
    }
    let lods = super::lod::BOUNDS.iter().map(|&b| (format!("{b} px"), Preset { lod_error_px: b, ..base.clone() }));
    points.extend(run.series("lod", lods.collect())?);
    // Anti-aliasing: error against the 4x4 supersampled frame, not the all-ultra one (every
    // method would be "wrong" against a frame without AA); one round.
    let still = super::aa::still_points(ctx, &Args { frames: Some(frames as u64), ..args.clone() }, scene)?;
    for (p, px) in still.points {
        let label = if p.method == "none" { "none".to_string() } else { format!("{} {}", p.method, p.preset) };
        eprintln!("pareto aa {label}: {:.2} ms, mean error {:.3} codes", p.ms, p.mean);
        points.push(("aa (vs 4x4 supersampling)", label, p.ms, image_error(&px, &still.truth)));
    }
    Ok(points)
}

/// What every point of a run shares.
struct Run<'a> {
    ctx: &'a Context,
    args: &'a Args,
    scene: &'a Scene,
    features: &'a Features,
    frames: usize,
    reference: &'a [u8],
}

impl Run<'_> {
    /// One series' points: `ROUNDS` interleaved rounds of every configuration.
    fn series(&self, series: &'static str, configs: Vec<(String, Preset)>) -> Result<Vec<Point>> {
        let mut costs = vec![Vec::new(); configs.len()];
        let mut errors = vec![None; configs.len()];
        for _ in 0..ROUNDS {
            for (i, (_, preset)) in configs.iter().enumerate() {
                let m = frame_with(self.ctx, self.args, preset.clone(), self.scene, self.features, self.frames)?;
                costs[i].push(m.passes_ms(&series_passes(series)));
                errors[i].get_or_insert_with(|| image_error(&m.pixels, self.reference));
            }
        }
        let points = configs.into_iter().zip(costs).zip(errors).map(|(((label, _), mut ms), e)| {
            ms.sort_by(f64::total_cmp);
            let (ms, e) = (ms[ms.len() / 2], e.unwrap_or_default());
            eprintln!("pareto {series} {label}: {ms:.2} ms, mean error {:.3} codes", e.mean);
            (series, label, ms, e)
        });
        Ok(points.collect())
    }
}

/// The markdown table of the points (cost in copy passes).
pub fn table(points: &[Point], copy_ms: f64) -> String {
    let mut s = String::from(
        "\nSpeed against accuracy: one effect's preset varied, the rest at ultra (shadows redrawn every frame);\n\
         cost = the passes the effect changes (shadows, lod: shadow + lit; bloom, scattering, flare: their passes +\n\
         tonemap, where they composite; hdr format: every pass; aa: the method's passes); error against the all-ultra\n\
         frame (aa: against the 4x4 supersampled frame, lit and shadowed, no layer stage):\n\n\
         | effect | preset | passes ms | copies | mean codes | pixels > 5 codes | PSNR dB |\n|---|---|---|---|---|---|---|\n",
    );
    for (series, label, ms, e) in points {
        let _ = writeln!(
            s,
            "| {series} | {label} | {ms:.1} | {:.1} | {:.3} | {:.2}% | {:.1} |",
            ms / copy_ms.max(1e-9),
            e.mean,
            e.over5 * 100.0,
            e.psnr
        );
    }
    s
}

/// The SVG plot: x = frame cost in copy passes, y = mean error in codes.
pub fn svg(points: &[Point], copy_ms: f64, title: &str) -> String {
    let (w, h, m) = (900.0, 560.0, 110.0);
    let xs: Vec<f64> = points.iter().map(|p| p.2 / copy_ms.max(1e-9)).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.3.mean).collect();
    let (x0, x1) = (xs.iter().cloned().fold(f64::MAX, f64::min) * 0.95, xs.iter().cloned().fold(0.0, f64::max) * 1.05);
    // Log scale from FLOOR codes (an exact frame is drawn on the floor) to the largest error.
    const FLOOR: f64 = 1e-3;
    let l1 = ys.iter().cloned().fold(0.1, f64::max).log10().ceil();
    let l0 = FLOOR.log10();
    let px = |x: f64| m + (x - x0) / (x1 - x0).max(1e-9) * (w - 2.0 * m);
    let py = |y: f64| h - m - (y.max(FLOOR).log10() - l0) / (l1 - l0) * (h - 2.0 * m);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{m}\" y=\"30\" font-size=\"15\">{}</text>\n\
         <line x1=\"{m}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/>\n<line x1=\"{m}\" y1=\"{m}\" x2=\"{m}\" y2=\"{}\" stroke=\"black\"/>\n\
         <text x=\"{}\" y=\"{}\" text-anchor=\"middle\">cost of the passes the effect changes (full-screen RGBA16F copy passes)</text>\n\
         <text x=\"20\" y=\"{}\" transform=\"rotate(-90 20 {})\" text-anchor=\"middle\">mean error vs all-ultra frame (8-bit codes, log)</text>\n",
        xml(title),
        h - m,
        w - m,
        h - m,
        h - m,
        w / 2.0,
        h - 25.0,
        h / 2.0,
        h / 2.0
    );
    for i in 0..=5 {
        let x = x0 + (x1 - x0) * i as f64 / 5.0;
        let _ = writeln!(s, "<text x=\"{:.1}\" y=\"{}\" text-anchor=\"middle\">{x:.1}</text>", px(x), h - m + 18.0);
    }
    for e in (l0 as i32)..=(l1 as i32) {
        let y = 10f64.powi(e);
        let label = if e == l0 as i32 { "≤0.001 (exact)".to_string() } else { format!("{y}") };
        let _ = writeln!(s, "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{label}</text>", m - 6.0, py(y) + 4.0);
        let _ =
            writeln!(s, "<line x1=\"{m}\" y1=\"{:.1}\" x2=\"{}\" y2=\"{:.1}\" stroke=\"#ddd\"/>", py(y), w - m, py(y));
    }
    let colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#000000"];
    let mut series: Vec<&str> = points.iter().map(|p| p.0).collect();
    series.dedup();
    for (k, name) in series.iter().enumerate() {
        let c = colours[k % colours.len()];
        let pts: Vec<(f64, f64, &str)> = points
            .iter()
            .filter(|p| p.0 == *name)
            .map(|p| (px(p.2 / copy_ms.max(1e-9)), py(p.3.mean), p.1.as_str()))
            .collect();
        let line: Vec<String> = pts.iter().map(|(x, y, _)| format!("{x:.1},{y:.1}")).collect();
        let _ = writeln!(s, "<polyline points=\"{}\" fill=\"none\" stroke=\"{c}\"/>", line.join(" "));
        for (x, y, label) in &pts {
            let _ = writeln!(s, "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{c}\"/>");
            let _ = writeln!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{c}\" font-size=\"10\">{}</text>",
                x + 5.0,
                y - 5.0,
                xml(label)
            );
        }
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" fill=\"{c}\">{}</text>",
            w - m - 120.0,
            m + 16.0 * k as f64,
            xml(name)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Writes the plot.
pub fn write(path: &std::path::Path, svg: &str) -> Result<()> {
    std::fs::write(path, svg).with_context(|| format!("writing the plot {}", path.display()))
}
