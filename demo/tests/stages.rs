//! Every registered post-chain stage reaches the demo's lists without being named in the
//! demo: `--help` (and so `--effects`), a `bench` row's passes and the soak's flips. A stage
//! added by its registry line alone is covered here.

use std::process::Command;

use glfx_effects::post::STAGES;

fn glfx(args: &[&str]) -> (String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_glfx")).args(args).env("SDL_VIDEODRIVER", "offscreen").output().unwrap();
    let (stdout, stderr) =
        (String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned());
    assert!(out.status.success(), "glfx {args:?} failed:\n{stdout}\n{stderr}");
    (stdout, stderr)
}

/// `glfx bench` of one frame at 64×64, the configuration `args` selects alone.
fn bench_64(args: &[&str]) -> String {
    let base = ["bench", "-w", "64", "-h", "64", "--frames", "1", "--only-selected"];
    glfx(&base.iter().copied().chain(args.iter().copied()).collect::<Vec<_>>()).0
}

#[test]
fn every_stage_is_in_help_bench_and_soak() {
    let (help, _) = glfx(&["--help"]);
    let names: Vec<&str> = STAGES.iter().map(|e| e.info.name).collect();
    for n in &names {
        assert!(help.contains(n), "--help does not list stage {n}");
    }
    // One group member at a time (a group holds one): the layer stages plus each alternative.
    let plain: Vec<&str> = STAGES.iter().filter(|e| e.info.group.is_none()).map(|e| e.info.name).collect();
    for e in STAGES.iter().filter(|e| e.info.group.is_some()).chain(STAGES.iter().take(1)) {
        let list = plain.iter().copied().chain([e.info.name]).collect::<Vec<_>>().join(",");
        // The default scene toward the sun, so the sun's stages run.
        let bench = bench_64(&["--camera", "0.3,1.6,-9.5,-128,4", "--effects", &list]);
        for s in STAGES.iter().filter(|s| list.split(',').any(|n| n == s.info.name)) {
            let row = format!("| {} |", s.info.passes[0]);
            assert!(bench.contains(&row), "bench --effects {list}: no pass row {row}\n{bench}");
        }
    }
    // Off, a stage costs nothing: no pass of any stage runs in a frame that lists none.
    let bench = bench_64(&["--effects", "shadows", "--aa", "none"]);
    for s in STAGES.iter() {
        for pass in s.info.passes {
            assert!(!bench.contains(&format!("| {pass} |")), "bench --effects shadows: a {pass} row\n{bench}");
        }
    }
    let (soak, _) = glfx(&["soak", "--frames", "2", "-w", "32", "-h", "32", "--preset", "low"]);
    let flips = soak.lines().find(|l| l.starts_with("soak flips each cycle:")).expect("the soak lists its flips");
    for n in &names {
        assert!(flips.split([':', ',']).any(|f| f.trim() == *n), "the soak does not flip {n}: {flips}");
    }
}

/// Every declared scene feature reaches the demo's lists without being named in the demo:
/// `--help` (`--effects` and the key help), a bench row of its passes, and the soak's flips.
#[test]
fn every_scene_feature_is_in_help_bench_and_soak() {
    use glfx_effects::features::SCENE_FEATURES;
    let (help, _) = glfx(&["--help"]);
    let effects_line = help.lines().find(|l| l.contains("--effects <LIST>")).expect("--help has --effects");
    for e in SCENE_FEATURES {
        let n = e.info.name;
        assert!(effects_line.contains(&format!(",{n},")), "--effects does not list feature {n}: {effects_line}");
        if let Some(k) = e.info.key {
            let key = format!("{} {}", k.to_ascii_uppercase(), e.info.label);
            assert!(help.contains(&key), "--help's keys do not list {key}");
        }
        let list = format!("normal-maps,{n}");
        let bench_on = |scene: &str| {
            let args = ["bench", "--scene", scene, "-w", "48", "-h", "32", "--frames", "1", "--only-selected"];
            glfx(&[&args[..], &["--effects", &list]].concat()).0
        };
        // A feature with nothing to do in the default scene (the light shadows: no point or spot
        // light there casts) runs no pass and so has no row (tests/lights.rs asserts it costs
        // nothing); `--scene lights` gives every feature something to do.
        let mut bench = bench_on("default");
        if e.info.passes.iter().any(|pass| !bench.contains(&format!("| {pass} |"))) {
            bench = bench_on("lights");
        }
        for pass in e.info.passes {
            assert!(bench.contains(&format!("| {pass} |")), "bench --effects {list}: no pass row {pass}\n{bench}");
        }
    }
    let (soak, _) = glfx(&["soak", "--frames", "2", "-w", "32", "-h", "32", "--preset", "low"]);
    let flips = soak.lines().find(|l| l.starts_with("soak flips each cycle:")).expect("the soak lists its flips");
    for e in SCENE_FEATURES {
        assert!(
            flips.split([':', ',']).any(|f| f.trim() == e.info.name),
            "the soak does not flip {}: {flips}",
            e.info.name
        );
    }
}
