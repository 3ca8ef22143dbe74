//! A short `glfx soak`: two cycles of resizes (1x1, 0x0, 4096x2160), effect toggles, tone
//! mappers, presets and a broken-then-good shader reload, checking the GL object count after
//! each cycle. The 10,000-frame figures are in docs/RELIABILITY.md.

use std::process::Command;

#[test]
fn soak_360_frames_keeps_the_object_count() {
    let t = std::time::Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_glfx"))
        .args(["soak", "--frames", "360", "-w", "64", "-h", "64", "--preset", "low"])
        .output()
        .expect("run the soak");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "soak failed:\n{stdout}\n{stderr}");
    assert!(stdout.contains("soak done: 360 frames, 1 full cycles;"), "{stdout}");
    assert!(stdout.contains("0 reports with GL errors"), "{stdout}");
    // The broken shader was reported and the good one reloaded, each cycle.
    assert!(stderr.matches("shader reload failed").count() >= 2, "{stderr}");
    assert!(stderr.matches("shader reloaded: sky/sky.glsl").count() >= 2, "{stderr}");
    eprintln!("soak took {:?}", t.elapsed());
}
