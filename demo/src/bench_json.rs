//! `glfx bench --json`: the table as JSON, written with `serde_json` (which escapes every
//! string and writes non-finite numbers as `null`). Field names are a contract with the
//! scripts that read the file: add fields, never rename.

use glfx::cli::{Args, Named};
use serde::Serialize;

use crate::bench::{GeometryRow, LodRow, Step, SubmitRow};

/// The whole file.
#[derive(Serialize)]
pub struct Report<'a> {
    pub scene: &'static str,
    /// Set when `--model` replaced the scene.
    pub model: Option<String>,
    pub preset: &'static str,
    pub width: u32,
    pub height: u32,
    pub frames: usize,
    pub renderer: &'a str,
    pub gl_version: &'a str,
    pub vendor: &'a str,
    /// The CPU it ran on: `{ model, cores, isa }` (llvmpipe's costs depend on it).
    pub cpu: crate::cpu::CpuInfo,
    /// Median ms of one full-screen RGBA16F copy pass, timed on its own (each step has its own
    /// figure too, `steps[].copy_ms`).
    pub copy_ms: f64,
    pub steps: Vec<StepJson<'a>>,
    pub submit: Vec<Submit>,
    /// P4: frame and depth-only ms against triangles.
    pub geometry: Vec<Geometry<'a>>,
    /// The level-of-detail sweep.
    pub lod: Vec<Lod>,
}

/// One bound of the level-of-detail sweep.
#[derive(Serialize)]
pub struct Lod {
    pub max_error_px: f32,
    pub frame_ms: f64,
    pub triangles: usize,
    pub mean_error_codes: f64,
    pub max_error_codes: u8,
    /// Fraction of pixels with a channel off by more than 5 codes.
    pub over5: f64,
    /// `null` for an identical frame.
    pub psnr_db: f64,
}

/// One configuration of the table.
#[derive(Serialize)]
pub struct StepJson<'a> {
    pub step: &'a str,
    pub frame_ms: f64,
    pub passes: Vec<Pass<'a>>,
    /// GL calls in one frame.
    pub gl_calls: u64,
    /// Bytes uploaded in one frame (buffers, textures, uniform values).
    pub upload_bytes: u64,
    /// Median ms of one copy pass timed between this step's frames: divide by this one.
    pub copy_ms: f64,
}

/// One pass's medians.
#[derive(Serialize)]
pub struct Pass<'a> {
    pub name: &'a str,
    pub cpu_ms: f64,
    pub gpu_ms: f64,
}

/// The CPU submit cost for `objects` draws.
#[derive(Serialize)]
pub struct Submit {
    pub objects: usize,
    pub batched_ms: f64,
    pub naive_ms: f64,
    pub batched_gl_calls: u64,
    pub batched_upload_bytes: u64,
    pub naive_gl_calls: u64,
    pub naive_upload_bytes: u64,
}

/// One P4 point.
#[derive(Serialize)]
pub struct Geometry<'a> {
    pub mesh: &'a str,
    pub triangles: usize,
    pub frame_ms: f64,
    pub depth_ms: f64,
}

impl<'a> Report<'a> {
    /// The report of one bench run.
    pub fn new(
        args: &Args,
        info: &'a glfx_gl::GlInfo,
        frames: usize,
        rows: &'a [Step],
        submit: &[SubmitRow],
        geometry: &'a [GeometryRow],
        copy_ms: f64,
    ) -> Report<'a> {
        let steps = rows
            .iter()
            .map(|r| StepJson {
                step: &r.name,
                frame_ms: r.frame_ms,
                passes: r.passes.iter().map(|(n, c, g)| Pass { name: n, cpu_ms: *c, gpu_ms: *g }).collect(),
                gl_calls: r.counts.calls,
                upload_bytes: r.counts.upload_bytes,
                copy_ms: r.copy_ms,
            })
            .collect();
        Report {
            scene: args.scene.name(),
            model: args.model.as_ref().map(|p| p.display().to_string()),
            preset: args.preset.name(),
            width: args.width,
            height: args.height,
            frames,
            renderer: &info.renderer,
            gl_version: &info.version,
            vendor: &info.vendor,
            cpu: crate::cpu::CpuInfo::detect(),
            copy_ms,
            steps,
            submit: submit
                .iter()
                .map(|r| Submit {
                    objects: r.objects,
                    batched_ms: r.batched_ms,
                    naive_ms: r.naive_ms,
                    batched_gl_calls: r.batched.calls,
                    batched_upload_bytes: r.batched.upload_bytes,
                    naive_gl_calls: r.naive.calls,
                    naive_upload_bytes: r.naive.upload_bytes,
                })
                .collect(),
            geometry: geometry
                .iter()
                .map(|g| Geometry { mesh: &g.name, triangles: g.triangles, frame_ms: g.frame_ms, depth_ms: g.depth_ms })
                .collect(),
            lod: Vec::new(),
        }
    }

    /// Adds the level-of-detail sweep.
    pub fn with_lod(mut self, rows: &[LodRow]) -> Report<'a> {
        self.lod = rows
            .iter()
            .map(|r| Lod {
                max_error_px: r.max_error_px,
                frame_ms: r.frame_ms,
                triangles: r.triangles,
                mean_error_codes: r.error.mean,
                max_error_codes: r.error.max,
                over5: r.error.over5,
                psnr_db: r.error.psnr,
            })
            .collect();
        self
    }

    /// The JSON text, one line and a newline.
    pub fn to_json(&self) -> serde_json::Result<String> {
        serde_json::to_string(self).map(|s| s + "\n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_is_kept_and_control_characters_are_escaped() {
        let info = glfx_gl::GlInfo {
            renderer: "llvm\u{1}pipe \"x\" \\ \n".into(),
            vendor: "Mesa".into(),
            version: "4.5".into(),
            glsl: "4.50".into(),
            major_minor: (4, 5),
            core_profile: true,
            clip_control: true,
        };
        let counts = glfx_gl::counters::GlCounters { calls: 250, upload_bytes: 208 };
        let passes = vec![("lit".into(), 0.25, f64::NAN)];
        let rows = [Step { name: "+PBR".into(), frame_ms: 1.5, passes, counts, copy_ms: 0.375 }];
        let submit =
            [SubmitRow { objects: 100, batched_ms: 0.5, naive_ms: 2.0, batched: counts, naive: Default::default() }];
        let geometry = [GeometryRow { name: "dragon_11k x1".into(), triangles: 11_000, frame_ms: 3.0, depth_ms: 1.0 }];
        let report = Report::new(&Args::default(), &info, 20, &rows, &submit, &geometry, 0.125);
        let text = report.to_json().unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        assert_eq!(v["renderer"], "llvm\u{1}pipe \"x\" \\ \n");
        for key in ["scene", "preset", "width", "height", "renderer", "copy_ms", "steps", "submit"] {
            assert!(v.get(key).is_some(), "missing {key}");
        }
        assert_eq!(
            (v["scene"].as_str(), v["preset"].as_str(), v["width"].as_u64()),
            (Some("default"), Some("high"), Some(1280))
        );
        let step = &v["steps"][0];
        assert_eq!((step["step"].as_str(), step["frame_ms"].as_f64()), (Some("+PBR"), Some(1.5)));
        let pass = &step["passes"][0];
        assert_eq!((pass["name"].as_str(), pass["cpu_ms"].as_f64()), (Some("lit"), Some(0.25)));
        assert!(pass["gpu_ms"].is_null(), "NaN is written as null");
        let s = &v["submit"][0];
        assert_eq!(
            (s["objects"].as_u64(), s["batched_ms"].as_f64(), s["naive_ms"].as_f64()),
            (Some(100), Some(0.5), Some(2.0))
        );
        assert_eq!((v["copy_ms"].as_f64(), step["copy_ms"].as_f64()), (Some(0.125), Some(0.375)));
        assert_eq!((step["gl_calls"].as_u64(), step["upload_bytes"].as_u64()), (Some(250), Some(208)));
        assert_eq!((s["batched_gl_calls"].as_u64(), s["naive_gl_calls"].as_u64()), (Some(250), Some(0)));
        let g = &v["geometry"][0];
        assert_eq!((g["mesh"].as_str(), g["triangles"].as_u64()), (Some("dragon_11k x1"), Some(11_000)));
        let cpu = &v["cpu"];
        assert!(cpu["model"].is_string() && cpu["cores"].as_u64() >= Some(1) && cpu["isa"].is_array(), "{cpu}");
    }
}
