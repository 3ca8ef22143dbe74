//! `demo bench --json`: the table as JSON, written with `serde_json` (which escapes every
//! string and writes non-finite numbers as `null`). Field names are a contract with the
//! scripts that read the file: add fields, never rename.

use demo::cli::{Args, Named};
use serde::Serialize;

use crate::bench::Step;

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
    /// Median ms of one full-screen RGBA16F copy pass.
    pub copy_ms: f64,
    pub steps: Vec<StepJson<'a>>,
    pub submit: Vec<Submit>,
}

/// One configuration of the table.
#[derive(Serialize)]
pub struct StepJson<'a> {
    pub step: &'static str,
    pub frame_ms: f64,
    pub passes: Vec<Pass<'a>>,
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
}

impl<'a> Report<'a> {
    /// The report of one bench run.
    pub fn new(
        args: &Args,
        info: &'a gfx_gl::GlInfo,
        frames: usize,
        rows: &'a [Step],
        submit: &[(usize, f64, f64)],
        copy_ms: f64,
    ) -> Report<'a> {
        let steps = rows
            .iter()
            .map(|r| StepJson {
                step: r.name,
                frame_ms: r.frame_ms,
                passes: r.passes.iter().map(|(n, c, g)| Pass { name: n, cpu_ms: *c, gpu_ms: *g }).collect(),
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
            copy_ms,
            steps,
            submit: submit
                .iter()
                .map(|&(objects, batched_ms, naive_ms)| Submit { objects, batched_ms, naive_ms })
                .collect(),
        }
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
        let info = gfx_gl::GlInfo {
            renderer: "llvm\u{1}pipe \"x\" \\ \n".into(),
            vendor: "Mesa".into(),
            version: "4.5".into(),
            glsl: "4.50".into(),
            major_minor: (4, 5),
            core_profile: true,
        };
        let rows = [Step { name: "+PBR", frame_ms: 1.5, passes: vec![("lit".into(), 0.25, f64::NAN)] }];
        let report = Report::new(&Args::default(), &info, 20, &rows, &[(100, 0.5, 2.0)], 0.125);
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
        assert_eq!(v["copy_ms"].as_f64(), Some(0.125));
    }
}
