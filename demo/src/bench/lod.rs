//! The level-of-detail sweep: for each screen-space error bound, the frame time, the triangles
//! drawn, and the image error against the full-detail frame (mean and max per-pixel difference
//! in 8-bit codes, pixels off by more than 5 codes, PSNR).

use anyhow::Result;
use glfx_core::image_diff::{image_error, ImageError};
use glfx_core::Scene;
use glfx_gl::Context;

use super::run_frames;
use crate::presets::Preset;
use crate::renderer::Features;
use glfx::cli::Args;

/// The bounds swept, in pixels (0 = full detail, the reference).
pub const BOUNDS: [f32; 6] = [0.0, 0.25, 0.5, 1.0, 2.0, 4.0];

/// One bound's figures.
#[derive(Clone, Debug)]
pub struct LodRow {
    /// The bound in pixels.
    pub max_error_px: f32,
    /// Median frame ms.
    pub frame_ms: f64,
    /// Triangles drawn per pass.
    pub triangles: usize,
    /// The image error against full detail.
    pub error: ImageError,
}

/// One measured frame configuration.
pub struct Measured {
    /// Median frame ms.
    pub frame_ms: f64,
    /// Triangles drawn per pass.
    pub triangles: usize,
    /// The last frame (RGBA8, top row first).
    pub pixels: Vec<u8>,
    /// Each pass's median GPU ms.
    pub passes: Vec<(String, f64)>,
}

impl Measured {
    /// Summed median ms of the passes whose names start with one of `names`.
    pub fn passes_ms(&self, names: &[&str]) -> f64 {
        self.passes.iter().filter(|(n, _)| names.iter().any(|p| n.starts_with(p))).map(|(_, ms)| ms).sum()
    }
}

/// [`run_frames`] with `preset`, keeping the triangles and the last frame's pixels.
pub fn frame_with(
    ctx: &Context,
    args: &Args,
    preset: Preset,
    scene: &Scene,
    features: &Features,
    frames: usize,
) -> Result<Measured> {
    let mut run = run_frames(ctx, args, preset, scene, features.clone(), frames)?;
    let passes = run.passes().into_iter().map(|(name, _, gpu)| (name, gpu)).collect();
    let r = &mut run.renderer;
    Ok(Measured { frame_ms: run.frame_ms, triangles: r.gpu_scene().triangle_count(), pixels: r.read_frame().2, passes })
}

/// The sweep over [`BOUNDS`] with `features` at the chosen preset.
pub fn sweep(ctx: &Context, args: &Args, scene: &Scene, features: &Features, frames: usize) -> Result<Vec<LodRow>> {
    let mut rows = Vec::new();
    let mut reference = Vec::new();
    for b in BOUNDS {
        let a = Args { lod: Some(b), ..args.clone() };
        let Measured { frame_ms, triangles, pixels, .. } =
            frame_with(ctx, &a, Preset::from_args(&a), scene, features, frames)?;
        if b == 0.0 {
            reference = pixels.clone();
        }
        let error = image_error(&pixels, &reference);
        eprintln!("LOD {b} px: {frame_ms:.2} ms, {triangles} triangles, mean {:.3} codes", error.mean);
        rows.push(LodRow { max_error_px: b, frame_ms, triangles, error });
    }
    Ok(rows)
}

/// The markdown table.
pub fn table(rows: &[LodRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "\nLevel of detail (lit + shadows, no post; error against the full-detail frame, 8-bit codes):\n\n\
         | bound (px) | frame ms | triangles | mean | max | pixels > 5 codes | PSNR dB |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let e = &r.error;
        let _ = writeln!(
            s,
            "| {} | {:.2} | {} | {:.3} | {} | {:.3}% | {:.1} |",
            r.max_error_px,
            r.frame_ms,
            r.triangles,
            e.mean,
            e.max,
            e.over5 * 100.0,
            e.psnr
        );
    }
    s
}
