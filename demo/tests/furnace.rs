//! The white furnace (`--scene furnace`): albedo-1 spheres, metallic 0 and 1, roughness 0 to 1,
//! in a uniform environment, tone mapping off (a clamp, then the exact sRGB encode). With
//! multi-scatter compensation every sphere pixel matches the background within the bound
//! docs/effects/ibl.md states; without it the rough metals are visibly darker, which is what
//! the compensation is for (and what makes this test able to fail).

use std::process::Command;

/// The largest difference from the background, in 8-bit codes, with compensation on: 2% of the
/// background's linear radiance (0.5 → 188 of 255) is about 2 codes after the encode.
const BOUND_CODES: i32 = 3;

fn furnace(compensation: &str) -> (Vec<[u8; 4]>, u32) {
    let path = std::env::temp_dir().join(format!("glfx-furnace-{compensation}-{}.png", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_glfx"))
        .args(["--headless", "--scene", "furnace", "--tonemap", "none", "--exposure", "1", "-w", "240", "-h", "120"])
        .args([
            "--effects",
            "ibl",
            "--aa",
            "none",
            "--frames",
            "2",
            "--multi-scatter",
            compensation,
            "--screenshot",
            path.to_str().unwrap(),
        ])
        .env("SDL_VIDEODRIVER", "offscreen")
        .output()
        .expect("run glfx");
    assert!(out.status.success(), "glfx failed: {}", String::from_utf8_lossy(&out.stderr));
    let img = image::open(&path).unwrap().to_rgba8();
    let _ = std::fs::remove_file(&path);
    let w = img.width();
    (img.pixels().map(|p| p.0).collect(), w)
}

/// The largest per-channel difference from the corner (background) pixel, over the image and
/// over the right half of the lower row (the roughest metals).
fn worst(px: &[[u8; 4]], w: u32) -> (i32, i32) {
    let bg = px[0];
    let d = |p: &[u8; 4]| (0..3).map(|c| (p[c] as i32 - bg[c] as i32).abs()).max().unwrap();
    let h = px.len() as u32 / w;
    let rough_metals = px
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let (x, y) = (*i as u32 % w, *i as u32 / w);
            x > w / 2 && y > h / 2
        })
        .map(|(_, p)| d(p))
        .max()
        .unwrap();
    (px.iter().map(d).max().unwrap(), rough_metals)
}

#[test]
fn spheres_vanish_into_a_uniform_environment() {
    let (on, w) = furnace("on");
    assert!((186..=190).contains(&on[0][0]), "background {:?}: radiance 0.5 encodes to 188", on[0]);
    let (all, _) = worst(&on, w);
    assert!(all <= BOUND_CODES, "a sphere differs from the background by {all} codes (bound {BOUND_CODES})");
    let (off, w) = furnace("off");
    let (_, rough) = worst(&off, w);
    println!("furnace: worst {all} codes with compensation; rough metals {rough} codes without");
    assert!(rough >= 30, "without compensation the rough metals should lose energy: {rough} codes");
}
