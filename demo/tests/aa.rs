//! `glfx aa` on the default scene's sun view at 128×128: each anti-aliasing method against
//! 4×4 supersampling, still, moving and on the spinning cube. The figures quoted in
//! docs/effects/aa.md are asserted here within 10×, and the order the issue asks for within
//! tighter bounds: every method beats `none` on the edge pixels by a third, no method makes
//! the still frame worse, TAA damps the jitter's flicker and keeps its edge gain while the
//! camera moves, and the cube's motion vectors are what keep a spinning object sharp.

use std::process::Command;

use serde_json::Value;

/// docs/effects/aa.md, 128×128: (method, preset, mean codes, edge mean codes).
const STILL: [(&str, &str, f64, f64); 17] = [
    ("none", "-", 0.832, 35.78),
    ("msaa2", "hdr resolve", 0.603, 18.33),
    ("msaa2", "tone-mapped resolve", 0.529, 12.67),
    ("msaa4", "hdr resolve", 0.603, 18.33),
    ("msaa4", "tone-mapped resolve", 0.529, 12.67),
    ("fxaa", "low", 0.742, 20.56),
    ("fxaa", "medium", 0.724, 18.19),
    ("fxaa", "high", 0.740, 18.01),
    ("fxaa", "ultra", 0.740, 18.01),
    ("smaa", "low", 0.595, 12.04),
    ("smaa", "medium", 0.595, 12.04),
    ("smaa", "high", 0.595, 12.04),
    ("smaa", "ultra", 0.591, 11.54),
    ("taa", "low", 0.471, 9.09),
    ("taa", "medium", 0.471, 9.09),
    ("taa", "high", 0.470, 9.15),
    ("taa", "ultra", 0.470, 9.15),
];
/// (method, preset, flicker, moving mean, moving edge mean).
const TEMPORAL: [(&str, &str, f64, f64, f64); 5] = [
    ("none", "-", 2.377, 0.866, 35.77),
    ("fxaa", "high", 2.131, 0.797, 20.18),
    ("smaa", "high", 2.345, 0.653, 14.41),
    ("taa", "high", 0.177, 0.737, 9.83),
    ("msaa4", "-", 2.360, 0.539, 11.27),
];
/// (method, mean, edge mean) on the spinning cube.
const SPINNING: [(&str, f64, f64); 5] = [
    ("none", 0.198, 18.51),
    ("fxaa", 0.157, 10.78),
    ("smaa", 0.141, 10.15),
    ("taa", 0.232, 6.07),
    ("taa without motion vectors", 0.343, 11.90),
];

fn within_10x(what: &str, got: f64, quoted: f64) {
    assert!(
        got >= quoted / 10.0 && got <= quoted * 10.0,
        "{what}: measured {got:.3}, docs quote {quoted} (outside 10x)"
    );
}

fn find<'a>(list: &'a Value, keys: &[(&str, &str)]) -> &'a Value {
    let hit = list.as_array().unwrap().iter().find(|p| keys.iter().all(|(k, v)| p[*k] == *v));
    hit.unwrap_or_else(|| panic!("no entry {keys:?}"))
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("no number {key} in {v}"))
}

#[test]
fn every_method_beats_none_as_quoted() {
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
    let report: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let _ = std::fs::remove_file(&json);
    assert!(report["edge_pixels"].as_u64().unwrap() > 100, "the sun view has edges at 128x128");

    let points = &report["points"];
    let none = find(points, &[("method", "none")]);
    for (method, preset, mean, edge) in STILL {
        let p = find(points, &[("method", method), ("preset", preset)]);
        within_10x(&format!("{method} {preset} mean"), f(p, "mean"), mean);
        within_10x(&format!("{method} {preset} edge mean"), f(p, "edge_mean"), edge);
        if method != "none" {
            assert!(f(p, "edge_mean") < f(none, "edge_mean") * 2.0 / 3.0, "{method} {preset}: edges {p}");
            assert!(f(p, "mean") <= f(none, "mean"), "{method} {preset}: mean {p}");
        }
    }
    // The medium preset runs SMAA because it beats FXAA at that preset (and costs no more,
    // docs/effects/aa.md): still and moving.
    let (smaa, fxaa) = (
        find(points, &[("method", "smaa"), ("preset", "medium")]),
        find(points, &[("method", "fxaa"), ("preset", "medium")]),
    );
    assert!(f(smaa, "edge_mean") < f(fxaa, "edge_mean"), "SMAA {smaa} against FXAA {fxaa}");
    // Of MSAA's two resolve orders, the tone-mapped one (the renderer's) is the better.
    for m in ["msaa2", "msaa4"] {
        let (hdr, tm) = (
            find(points, &[("method", m), ("preset", "hdr resolve")]),
            find(points, &[("method", m), ("preset", "tone-mapped resolve")]),
        );
        assert!(f(tm, "edge_mean") < f(hdr, "edge_mean"), "{m}: the tone-mapped resolve {tm} is not better than {hdr}");
    }
    let temporal = &report["temporal"];
    for (method, preset, flicker, mean, edge) in TEMPORAL {
        let p = find(temporal, &[("method", method), ("preset", preset)]);
        within_10x(&format!("{method} flicker"), f(p, "flicker"), flicker);
        within_10x(&format!("{method} moving mean"), f(p, "moving_mean"), mean);
        within_10x(&format!("{method} moving edge mean"), f(p, "moving_edge_mean"), edge);
    }
    let (t_none, taa) =
        (find(temporal, &[("method", "none")]), find(temporal, &[("method", "taa"), ("preset", "high")]));
    assert!(f(taa, "flicker") < f(t_none, "flicker") / 4.0, "TAA flickers: {taa} against {t_none}");
    assert!(f(taa, "moving_edge_mean") < f(t_none, "moving_edge_mean") / 2.0, "TAA moving: {taa}");
    assert!(f(taa, "moving_mean") <= f(t_none, "moving_mean") * 1.1, "TAA smears the moving frame: {taa}");

    let spinning: Vec<(String, f64, f64)> = serde_json::from_value(report["spinning"].clone()).unwrap();
    let get = |m: &str| spinning.iter().find(|s| s.0 == m).unwrap_or_else(|| panic!("no spinning {m}")).clone();
    for (method, mean, edge) in SPINNING {
        let s = get(method);
        within_10x(&format!("spinning {method} mean"), s.1, mean);
        within_10x(&format!("spinning {method} edge mean"), s.2, edge);
    }
    let (with, without) = (get("taa"), get("taa without motion vectors"));
    assert!(with.2 < without.2 * 0.75, "motion vectors do not help the spinning cube: {with:?} vs {without:?}");
    assert!(with.2 < get("none").2 / 2.0, "TAA on the spinning cube: {with:?}");

    // Every method in the report is `none`, MSAA or one the chain registers (the report is
    // derived, not listed), and every registered method is in it.
    let methods: Vec<&str> = points.as_array().unwrap().iter().map(|p| p["method"].as_str().unwrap()).collect();
    for m in &methods {
        let registered = glfx_effects::post::STAGES
            .iter()
            .any(|e| e.info.name == *m && e.info.group == Some(glfx_effects::post::Group::AntiAliasing));
        assert!(*m == "none" || m.starts_with("msaa") || registered, "unexpected method {m}");
    }
    for e in glfx_effects::post::STAGES.iter().filter(|e| e.info.group == Some(glfx_effects::post::Group::AntiAliasing))
    {
        assert!(methods.contains(&e.info.name), "{} is not measured", e.info.name);
    }
}
