//! `--effects ao` in the showcase: a frame without AO runs no AO pass and no prepass; with it
//! both run; `--debug ao` writes the AO buffer itself (grey, white where unoccluded, darker in
//! the contact creases).

use std::process::Command;

fn glfx(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_glfx"))
        .args(args)
        .env("SDL_VIDEODRIVER", "offscreen")
        .output()
        .expect("run glfx");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "glfx {args:?} failed:\n{stdout}\n{stderr}");
    stdout.into_owned()
}

/// The pass names of the benchmark's per-pass table for `--effects list`.
fn passes(list: &str) -> Vec<String> {
    let bench = glfx(&["bench", "-w", "64", "-h", "48", "--frames", "1", "--only-selected", "--effects", list]);
    bench
        .lines()
        .filter_map(|l| l.strip_prefix("| "))
        .filter_map(|l| l.split(" |").next())
        .map(str::to_string)
        .collect()
}

#[test]
fn ao_runs_only_when_on() {
    let off = passes("normal-maps,shadows");
    assert!(off.iter().any(|p| p == "lit"), "{off:?}");
    assert!(!off.iter().any(|p| p == "ao" || p == "depth-prepass"), "AO off ran {off:?}");
    let on = passes("normal-maps,shadows,ao");
    assert!(on.iter().any(|p| p == "ao") && on.iter().any(|p| p == "depth-prepass"), "AO on: {on:?}");
}

#[test]
fn debug_ao_shows_the_ao_buffer() {
    let path = std::env::temp_dir().join(format!("glfx-debug-ao-{}.png", std::process::id()));
    let p = path.to_str().unwrap();
    glfx(&[
        "--headless",
        "-w",
        "160",
        "-h",
        "90",
        "--frames",
        "2",
        "--effects",
        "normal-maps,shadows,ao",
        "--debug",
        "ao",
        "--screenshot",
        p,
    ]);
    let img = image::open(&path).unwrap().to_rgba8();
    let _ = std::fs::remove_file(&path);
    let px: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    assert!(px.iter().all(|p| p[0] == p[1] && p[1] == p[2]), "the AO view is grey");
    let white = px.iter().filter(|p| p[0] == 255).count();
    let dark = px.iter().filter(|p| p[0] < 200).count();
    assert!(white > px.len() / 2, "most of the view is unoccluded: {white} of {}", px.len());
    assert!(dark > 20, "the contact creases are occluded: {dark} pixels under 200");
}
