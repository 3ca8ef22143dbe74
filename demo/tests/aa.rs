//! `glfx aa` on the default scene's sun view at 128×128: each anti-aliasing method against
//! 4×4 supersampling. The figures quoted in docs/effects/aa.md are asserted here within 10×,
//! and the order the issue asks for within tighter bounds: every method beats `none` on the
//! edge pixels by at least a third, and no method makes the whole frame worse.

use std::process::Command;

/// docs/effects/aa.md, 128×128: mean codes over all pixels / over the edge pixels.
const NONE: (f64, f64) = (0.832, 35.78);
const FXAA: [(&str, f64, f64); 4] =
    [("low", 0.742, 20.56), ("medium", 0.724, 18.19), ("high", 0.740, 18.01), ("ultra", 0.740, 18.01)];

fn within_10x(what: &str, got: f64, quoted: f64) {
    assert!(
        got >= quoted / 10.0 && got <= quoted * 10.0,
        "{what}: measured {got:.3}, docs quote {quoted} (outside 10x)"
    );
}

#[test]
fn every_method_beats_none_on_edges_as_quoted() {
    let json = std::env::temp_dir().join(format!("glfx-aa-{}.json", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_glfx"))
        .args(["aa", "-w", "128", "-h", "128", "--frames", "2", "--json"])
        .arg(&json)
        .env("SDL_VIDEODRIVER", "offscreen")
        .output()
        .expect("run glfx aa");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "glfx aa failed:\n{stdout}\n{stderr}");
    println!("{stdout}");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let _ = std::fs::remove_file(&json);
    let points = report["points"].as_array().unwrap();
    let get = |method: &str, preset: &str| {
        let p = points
            .iter()
            .find(|p| p["method"] == method && p["preset"] == preset)
            .unwrap_or_else(|| panic!("no {method} {preset}"));
        (p["mean"].as_f64().unwrap(), p["edge_mean"].as_f64().unwrap())
    };
    assert!(report["edge_pixels"].as_u64().unwrap() > 100, "the sun view has edges at 128x128");
    let none = get("none", "-");
    within_10x("none mean", none.0, NONE.0);
    within_10x("none edge mean", none.1, NONE.1);
    for (preset, mean, edge) in FXAA {
        let got = get("fxaa", preset);
        within_10x(&format!("fxaa {preset} mean"), got.0, mean);
        within_10x(&format!("fxaa {preset} edge mean"), got.1, edge);
        assert!(got.1 < none.1 * 2.0 / 3.0, "fxaa {preset}: edge error {:.2} against none's {:.2}", got.1, none.1);
        assert!(got.0 <= none.0, "fxaa {preset}: mean error {:.3} above none's {:.3}", got.0, none.0);
    }
    // Every method in the report is one the chain registers (the report is derived, not listed).
    for p in points {
        let m = p["method"].as_str().unwrap();
        assert!(
            m == "none" || glfx_effects::post::STAGES.iter().any(|e| e.info.name == m && e.info.group == Some("aa"))
        );
    }
}
