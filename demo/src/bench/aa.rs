//! `glfx aa`: every anti-aliasing method at every preset against the ground truth, on one
//! frame (the default scene's sun view unless `--camera` is given).
//!
//! **The ground truth.** The frame with anti-aliasing off, rendered 16 times with the
//! projection moved to the 16 sample positions of a 4×4 ordered grid inside each pixel
//! ([`glfx_core::Camera::jittered`]); each render is tone-mapped and display-encoded, decoded
//! back to linear display light, the 16 are averaged, and the mean is encoded. That is 4×4
//! supersampling of everything geometric (edges, shadow edges, thin features) resolved after
//! tone mapping, without a target larger than the frame; textures are filtered at the frame's
//! own footprint, as in the frame being judged. Bloom, scattering and the flare are off: each
//! of them would be the same blur of a different image.
//!
//! **Per method and preset:** the mean error in 8-bit codes over all pixels and channels; the
//! mean over the edge pixels (those where the no-AA frame is more than 8 codes off the truth
//! in some channel); and the cost of its passes in copy passes (one full-screen RGBA16F copy
//! of the same size, timed the same way).

use std::fmt::Write as _;

use anyhow::{Context as _, Result};
use glam::Vec2;
use glfx_core::{Camera, Scene};
use glfx_effects::post::{PostFeatures, STAGES};
use glfx_gl::{Context, PassTimer};

use super::{copy_cost, WARMUP};
use crate::app::{open_context, timing_mode};
use crate::presets::Preset;
use crate::renderer::{Features, Renderer};
use glfx::cli::{Aa, Args, Named, PresetName};
use glfx_effects::hdr::MsaaResolve;

/// The edge threshold: a pixel whose no-AA value is more than this many codes off the truth.
pub const EDGE_CODES: u8 = 8;

/// One measured method at one preset.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AaPoint {
    /// `none` or the stage's name.
    pub method: String,
    /// The preset its settings came from.
    pub preset: String,
    /// Mean |error| over all pixels and channels, 8-bit codes.
    pub mean: f64,
    /// Mean |error| over the edge pixels' channels.
    pub edge_mean: f64,
    /// Median ms of the method's passes.
    pub ms: f64,
    /// `ms` in copy passes.
    pub copies: f64,
}

/// The whole measurement.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AaReport {
    /// The CPU it ran on.
    pub cpu: String,
    /// Frame size.
    pub size: (u32, u32),
    /// Pixels counted as edges.
    pub edge_pixels: usize,
    /// Median ms of one copy pass.
    pub copy_ms: f64,
    /// Every point, `none` first.
    pub points: Vec<AaPoint>,
    /// Flicker and the moving camera, per method at the preset's settings.
    pub temporal: Vec<super::aa_temporal::TemporalPoint>,
    /// The spinning cube: `(method, mean, edge mean)` codes against each frame's truth.
    pub spinning: Vec<(String, f64, f64)>,
}

/// The features of the measured frame: the bench's last step before `+post` (lit, normal
/// maps, shadows); no layer stage.
pub(super) fn lit_only() -> Features {
    super::lit_step()
}

/// A renderer of `config` for `args`' size and timing mode.
pub(super) fn renderer(ctx: &Context, args: &Args, scene: &Scene, config: (Features, Preset)) -> Result<Renderer> {
    let timer = PassTimer::new(ctx, timing_mode(args.timing, ctx));
    Renderer::new(ctx, scene, (args.width, args.height), config.0, config.1, timer)
}

/// Renders `warmup` frames of the scene's camera, then `--frames` timed ones; returns the last
/// frame's RGBA8 pixels.
fn frames(r: &mut Renderer, args: &Args, scene: &Scene, warmup: usize) -> Result<Vec<u8>> {
    for i in 0..warmup + args.frames.unwrap_or(10) as usize {
        if i == warmup {
            r.timer.reset();
        }
        r.render(scene, &scene.camera)?;
    }
    Ok(r.read_frame().2)
}

/// A new renderer of `config` after [`frames`] (a temporal method converges in the warm-up).
fn render_after(
    ctx: &Context,
    args: &Args,
    scene: &Scene,
    config: (Features, Preset),
    warmup: usize,
) -> Result<(Renderer, Vec<u8>)> {
    let mut r = renderer(ctx, args, scene, config)?;
    let px = frames(&mut r, args, scene, warmup)?;
    Ok((r, px))
}

pub(super) fn decode(c: u8) -> f64 {
    let c = c as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

pub(super) fn encode(l: f64) -> u8 {
    let l = l.clamp(0.0, 1.0);
    let c = if l <= 0.003_130_8 { 12.92 * l } else { 1.055 * l.powf(1.0 / 2.4) - 0.055 };
    (c * 255.0).round() as u8
}

/// The 4×4 supersampled frame of `camera` (see the module documentation), rendered by `r` (no
/// AA, no temporal state): one render per sample position.
pub(super) fn truth_of(r: &mut Renderer, scene: &Scene, camera: &Camera, size: (u32, u32)) -> Result<Vec<u8>> {
    let mut sum: Vec<f64> = Vec::new();
    for j in 0..16 {
        // Sample (i + 0.5) / 4 of the pixel: the image moves the other way.
        let o = Vec2::new((j % 4) as f32 + 0.5, (j / 4) as f32 + 0.5) / 4.0 - Vec2::splat(0.5);
        r.render(scene, &camera.jittered(-o, size))?;
        let px = r.read_frame().2;
        sum.resize(px.len(), 0.0);
        for (s, &c) in sum.iter_mut().zip(&px) {
            *s += decode(c);
        }
    }
    Ok(sum.iter().enumerate().map(|(i, s)| if i % 4 == 3 { 255 } else { encode(s / 16.0) }).collect())
}

/// The 4×4 supersampled frame of the scene's camera at `args`' preset.
pub fn ground_truth(ctx: &Context, args: &Args, scene: &Scene) -> Result<Vec<u8>> {
    let mut r = renderer(ctx, args, scene, (lit_only(), Preset::from_args(args)))?;
    truth_of(&mut r, scene, &scene.camera, (args.width, args.height))
}

/// The edge mask: pixels where `frame` is more than [`EDGE_CODES`] off `truth` in a channel.
pub fn edges(frame: &[u8], truth: &[u8]) -> Vec<bool> {
    let px = frame.chunks_exact(4).zip(truth.chunks_exact(4));
    px.map(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > EDGE_CODES)).collect()
}

/// Mean |error| of `frame` against `truth` over all pixels, and over the `edge` ones.
pub fn errors(frame: &[u8], truth: &[u8], edge: &[bool]) -> (f64, f64) {
    let (mut all, mut on_edges, mut n_edges) = (0u64, 0u64, 0usize);
    for ((a, b), &e) in frame.chunks_exact(4).zip(truth.chunks_exact(4)).zip(edge) {
        let d: u64 = (0..3).map(|c| a[c].abs_diff(b[c]) as u64).sum();
        all += d;
        if e {
            on_edges += d;
            n_edges += 1;
        }
    }
    let n = (frame.len() / 4).max(1) as f64;
    (all as f64 / (3.0 * n), on_edges as f64 / (3.0 * n_edges.max(1) as f64))
}

/// The still-frame sweep: the truth, its edge mask, the copy pass's ms, and every method at
/// every preset with its frame (`none` first).
pub struct Still {
    /// The 4×4 supersampled frame.
    pub truth: Vec<u8>,
    /// Where the no-AA frame is more than [`EDGE_CODES`] off it.
    pub edge: Vec<bool>,
    /// Median ms of one copy pass.
    pub copy_ms: f64,
    /// Each point and its frame.
    pub points: Vec<(AaPoint, Vec<u8>)>,
}

/// Measures every method at every preset on `scene`'s camera (see the module documentation).
pub fn still_points(ctx: &Context, args: &Args, scene: &Scene) -> Result<Still> {
    let truth = ground_truth(ctx, args, scene)?;
    let base = Preset::from_args(args);
    let (r, none) = render_after(ctx, args, scene, (lit_only(), base.clone()), WARMUP)?;
    let none_ms = scene_ms(&r);
    let edge = edges(&none, &truth);
    let copy_ms = copy_cost(ctx, (args.width, args.height), args.frames.unwrap_or(10) as usize)?;
    let (mean, edge_mean) = errors(&none, &truth, &edge);
    let none_point = AaPoint { method: "none".into(), preset: "-".into(), mean, edge_mean, ms: 0.0, copies: 0.0 };
    let mut points = vec![(none_point, none)];
    for aa in supported(ctx).filter(|a| a.msaa > 1) {
        for resolve in [MsaaResolve::Hdr, MsaaResolve::Tonemapped] {
            let (point, px) = msaa_point(ctx, args, scene, (&base, aa, resolve), (&truth, &edge, copy_ms, none_ms))?;
            points.push((point, px));
        }
    }
    for aa in Aa::every().filter(|a| a.stage.is_some()) {
        let stage = &STAGES[aa.stage.expect("filtered")].info;
        for &(preset_name, preset) in PresetName::NAMES {
            // Only the method's settings change with the preset; the frame is the truth's.
            let mut p = base.clone();
            p.post.take_stage(stage.name, &Preset::named(preset).post);
            let features =
                Features { post: PostFeatures::NONE.set(stage.name, true).expect("registered"), ..lit_only() };
            // A temporal method gets 64 frames to converge before the timed ones.
            let warmup = if stage.needs.history { 64 } else { WARMUP };
            let (r, px) = render_after(ctx, args, scene, (features, p), warmup)?;
            let times: Vec<f64> = stage.passes.iter().filter_map(|p| r.timer.median(p)).map(|(_, gpu)| gpu).collect();
            let ms = times.iter().sum::<f64>();
            let (mean, edge_mean) = errors(&px, &truth, &edge);
            eprintln!("{} {preset_name}: mean {mean:.3}, edges {edge_mean:.2} codes, {ms:.3} ms", stage.name);
            let copies = ms / copy_ms.max(1e-9);
            let (method, preset) = (stage.name.into(), preset_name.into());
            points.push((AaPoint { method, preset, mean, edge_mean, ms, copies }, px));
        }
    }
    Ok(Still { truth, edge, copy_ms, points })
}

/// The methods this context can run: MSAA up to its sample limit (llvmpipe: 4); the others
/// are reported once and skipped.
pub fn supported(ctx: &Context) -> impl Iterator<Item = Aa> {
    let max = glfx_effects::hdr::MsaaTarget::max_samples(ctx);
    for aa in Aa::every().filter(|a| a.msaa > max) {
        eprintln!("{}: skipped, the driver allows at most {max} samples", aa.name());
    }
    Aa::every().filter(move |a| a.msaa <= max)
}

/// Median ms of the scene passes that MSAA changes (lit and sky, and the resolve).
fn scene_ms(r: &Renderer) -> f64 {
    ["lit", "sky", "msaa-resolve"].iter().filter_map(|p| r.timer.median(p)).map(|(_, gpu)| gpu).sum()
}

/// MSAA with `resolve`: its cost is what its scene passes and resolve add to `none`'s.
fn msaa_point(
    ctx: &Context,
    args: &Args,
    scene: &Scene,
    (base, aa, resolve): (&Preset, Aa, MsaaResolve),
    (truth, edge, copy_ms, none_ms): (&[u8], &[bool], f64, f64),
) -> Result<(AaPoint, Vec<u8>)> {
    let mut r = renderer(ctx, args, scene, (Features { msaa: aa.msaa, ..lit_only() }, base.clone()))?;
    r.msaa_resolve = resolve;
    let px = frames(&mut r, args, scene, WARMUP)?;
    let ms = (scene_ms(&r) - none_ms).max(0.0);
    let (mean, edge_mean) = errors(&px, truth, edge);
    let preset = match resolve {
        MsaaResolve::Hdr => "hdr resolve",
        MsaaResolve::Tonemapped => "tone-mapped resolve",
    };
    eprintln!("{} {preset}: mean {mean:.3}, edges {edge_mean:.2} codes, +{ms:.3} ms", aa.name());
    let point =
        AaPoint { method: aa.name(), preset: preset.into(), mean, edge_mean, ms, copies: ms / copy_ms.max(1e-9) };
    Ok((point, px))
}

/// Runs the measurement and prints the table; `--json` writes the report, `--screenshot` a
/// PNG of the densest edge crop under every method.
pub fn run(args: &Args, mut scene: Scene) -> Result<()> {
    let args = Args { headless: true, ..args.clone() };
    if args.camera.is_none() && args.scene == glfx::cli::SceneName::Default && args.model.is_none() {
        // The sun view (docs/PERFORMANCE.md): the house's eaves, the panel and the dragon.
        let c = &mut scene.camera;
        c.position = glam::Vec3::new(0.3, 1.6, -9.5);
        (c.yaw, c.pitch) = ((-128f32).to_radians(), 4f32.to_radians());
    }
    let ctx = open_context(&args)?;
    let still = still_points(&ctx, &args, &scene)?;
    let (truth, edge, copy_ms) = (still.truth, still.edge, still.copy_ms);
    let mut crops = vec![("truth".to_string(), truth.clone())];
    let mut points = Vec::new();
    for (p, px) in still.points {
        crops.push((if p.method == "none" { "none".to_string() } else { format!("{} {}", p.method, p.preset) }, px));
        points.push(p);
    }
    let edge_pixels = edge.iter().filter(|e| **e).count();
    let temporal = super::aa_temporal::measure(&ctx, &args, &scene)?;
    let spinning = super::aa_temporal::spinning(&ctx, &args)?;
    let report = AaReport {
        cpu: crate::cpu::CpuInfo::detect().summary(),
        size: (args.width, args.height),
        edge_pixels,
        copy_ms,
        points,
        temporal,
        spinning,
    };
    println!("{}", table(&report));
    println!("{}", super::aa_temporal::table(&report.temporal, &report.spinning));
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&report)?;
        std::fs::write(path, json).with_context(|| format!("writing --json {}", path.display()))?;
    }
    if let Some(path) = &args.screenshot {
        write_crops(path, (args.width, args.height), &edge, &crops)?;
    }
    Ok(())
}

/// The markdown table.
pub fn table(r: &AaReport) -> String {
    let mut s = format!(
        "Anti-aliasing against 4x4 supersampling, {}x{}, {} edge pixels (> {EDGE_CODES} codes off without AA); {}:\n\n\
         | method | preset | mean codes | edge mean codes | ms | copies |\n|---|---|---|---|---|---|\n",
        r.size.0, r.size.1, r.edge_pixels, r.cpu
    );
    for p in &r.points {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.2} | {:.3} | {:.2} |",
            p.method, p.preset, p.mean, p.edge_mean, p.ms, p.copies
        );
    }
    s
}

/// A strip of the 32×32 crop with the most edge pixels, 4× enlarged, one tile per frame.
fn write_crops(path: &std::path::Path, (w, h): (u32, u32), edge: &[bool], frames: &[(String, Vec<u8>)]) -> Result<()> {
    const C: u32 = 32;
    const ZOOM: u32 = 4;
    let count = |x0: u32, y0: u32| {
        (y0..y0 + C)
            .flat_map(|y| (x0..x0 + C).map(move |x| (x, y)))
            .filter(|&(x, y)| edge[(y * w + x) as usize])
            .count()
    };
    let (mut best, mut at) = (0, (0, 0));
    for y0 in (0..h.saturating_sub(C)).step_by(8) {
        for x0 in (0..w.saturating_sub(C)).step_by(8) {
            let n = count(x0, y0);
            if n > best {
                (best, at) = (n, (x0, y0));
            }
        }
    }
    let tile = C * ZOOM;
    let mut img = image::RgbaImage::new(tile * frames.len() as u32, tile);
    for (k, (_, px)) in frames.iter().enumerate() {
        for y in 0..tile {
            for x in 0..tile {
                let (sx, sy) = ((at.0 + x / ZOOM).min(w - 1), (at.1 + y / ZOOM).min(h - 1));
                let i = ((sy * w + sx) * 4) as usize;
                img.put_pixel(k as u32 * tile + x, y, image::Rgba([px[i], px[i + 1], px[i + 2], 255]));
            }
        }
    }
    img.save(path).with_context(|| format!("writing --screenshot {}", path.display()))?;
    let names: Vec<&str> = frames.iter().map(|(n, _)| n.as_str()).collect();
    eprintln!("wrote {} (crop at {:?}, left to right: {})", path.display(), at, names.join(", "));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{decode, edges, encode, errors};

    #[test]
    fn srgb_round_trips_every_code() {
        for c in 0..=255u8 {
            assert_eq!(encode(decode(c)), c);
        }
    }

    #[test]
    fn edge_error_counts_only_the_edge_pixels() {
        let truth = vec![100u8; 4 * 4];
        let mut frame = truth.clone();
        frame[0] = 120; // pixel 0: 20 codes off in one channel
        frame[4] = 103; // pixel 1: 3 codes off, not an edge
        let e = edges(&frame, &truth);
        assert_eq!(e, [true, false, false, false]);
        let (all, on_edges) = errors(&frame, &truth, &e);
        assert!((all - 23.0 / 12.0).abs() < 1e-12);
        assert!((on_edges - 20.0 / 3.0).abs() < 1e-12);
    }
}
