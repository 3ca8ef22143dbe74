//! Bad input through the demo binary: one line on stderr naming the input and the cause, exit
//! code 2, and nothing of GL started (no `GL:` line): every argument is checked before the
//! context exists. These are the rows of docs/RELIABILITY.md.

use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("glfx-demo-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the demo headless for one frame with `args`; (exit code, stderr).
fn demo(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_glfx"))
        .args(["--headless", "--frames", "1", "-w", "32", "-h", "32"])
        .args(args)
        .output()
        .expect("run the demo");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Asserts a usage error: exit 2, exactly `error: {want}` on stderr, no GL started.
fn usage(args: &[&str], want: &str) {
    let (code, err) = demo(args);
    assert_eq!(err.trim_end(), format!("error: {want}"), "{args:?}");
    assert_eq!(code, 2, "{args:?}: {err}");
}

#[test]
fn bad_values_exit_2_before_gl() {
    usage(&["-w", "0"], "--width '0': must be within 1..=16384");
    usage(&["-h", "100000"], "--height '100000': must be within 1..=16384");
    usage(&["--exposure", "NaN"], "--exposure 'NaN': must be a finite number > 0");
    usage(&["--exposure", "-1"], "--exposure '-1': must be a finite number > 0");
    usage(&["--gamma", "0"], "--gamma '0': expected srgb or a number in 1..=3");
    usage(&["--camera", "1,2,3"], "--camera '1,2,3': expected 5 numbers x,y,z,yaw,pitch, got 3");
    usage(&["--camera", "1,2,3,nan,0"], "--camera '1,2,3,nan,0': 'nan' is not a finite number");
    usage(&["--tick-rate", "0"], "--tick-rate '0': must be within (0, 10000] Hz");
    usage(&["--scene", "moon"], "--scene 'moon': unknown scene, expected default, spheres, cube, furnace or lights");
}

#[test]
fn bad_paths_exit_2_before_gl() {
    let d = temp_dir("paths");
    let ds = d.display().to_string();
    usage(&["--model", &ds], &format!("--model {ds}: is a folder, expected an .obj, .gltf or .glb file"));
    usage(&["--model", &format!("{ds}/none.obj")], &format!("--model {ds}/none.obj: no such file or folder"));
    usage(&["--shader-dir", &format!("{ds}/none")], &format!("--shader-dir {ds}/none: no such file or folder"));
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn bad_obj_files_exit_2_naming_the_file() {
    let d = temp_dir("obj");
    let p = write(&d, "nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    usage(&["--model", &p], &format!("--model {p}: no faces ('f' lines) among 3 vertices: nothing to draw"));
    let p = write(&d, "empty.obj", "# nothing\n");
    usage(&["--model", &p], &format!("--model {p}: no vertices ('v' lines): nothing to draw"));
    let p = write(&d, "oob.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    let want = format!("--model {p}:4: face vertex index '9' in '9' is invalid or out of range (have 3)");
    usage(&["--model", &p], &want);
}

#[test]
fn missing_texture_renders_with_a_warning() {
    let d = temp_dir("tex");
    write(&d, "m.mtl", "newmtl a\nmap_Kd gone.png\n");
    let p = write(&d, "m.obj", "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
    let shot = d.join("shot.png");
    let (code, err) = demo(&["--model", &p, "--screenshot", &shot.display().to_string()]);
    assert_eq!(code, 0, "{err}");
    let warning = format!("warning: {}: cannot read texture", d.join("gone.png").display());
    assert!(err.contains(&warning) && err.contains("using a 1-pixel default [255, 255, 255, 255]"), "{err}");
    let img = image::open(&shot).expect("a frame was rendered").to_rgba8();
    let lit = img.pixels().filter(|p| p.0[..3].iter().any(|&c| c > 32)).count();
    assert!(lit * 2 > img.pixels().len(), "a black frame: {lit} of {} pixels lit", img.pixels().len());
}

#[test]
fn shader_include_cycle_and_missing_include_name_the_file_and_line() {
    let d = temp_dir("shaders");
    write(&d, "sky/sky.glsl", "#include \"loop.glsl\"\n#VERTEX\nvoid main() {}\n#FRAGMENT\nvoid main() {}\n");
    write(&d, "sky/loop.glsl", "#include \"sky.glsl\"\n");
    let (code, err) = demo(&["--scene", "cube", "--shader-dir", &d.display().to_string()]);
    assert!(err.contains("sky/loop.glsl:1: include cycle: sky/sky.glsl -> sky/loop.glsl -> sky/sky.glsl"), "{err}");
    assert_eq!(code, 1, "a shader that does not build is a runtime error: {err}");
    write(&d, "sky/loop.glsl", "#include \"gone.glsl\"\n");
    let (code, err) = demo(&["--scene", "cube", "--shader-dir", &d.display().to_string()]);
    assert!(err.contains("sky/loop.glsl:1: included file \"sky/gone.glsl\" not found"), "{err}");
    assert_eq!(code, 1);
}

/// `glfx --help | head -1`: stdout is a pipe whose reader is already gone, so the help text's
/// write fails; the process ends (by SIGPIPE, as a C tool's would) without a panic message.
#[test]
fn a_closed_stdout_is_no_panic() {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_glfx")).arg("--help").stdout(writer).output().expect("run the demo");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "stderr: {err}");
}

/// A one-triangle glTF with its buffer as a data URI.
const TRIANGLE_GLTF: &str = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]}"#;

#[test]
fn a_gltf_model_renders_and_bad_gltf_exits_2_naming_the_file() {
    let d = temp_dir("gltf");
    let p = write(&d, "tri.gltf", TRIANGLE_GLTF);
    let shot = d.join("shot.png");
    let (code, err) = demo(&["--model", &p, "--screenshot", &shot.display().to_string()]);
    assert_eq!(code, 0, "{err}");
    assert!(shot.is_file(), "the frame was written");
    let bad = TRIANGLE_GLTF.replace(r#""count":3"#, r#""count":300"#);
    let p = write(&d, "past.gltf", &bad);
    usage(
        &["--model", &p],
        &format!("--model {p}: accessor 0 (300 x 12 bytes, stride 12, at 0) runs past its view of 36 bytes"),
    );
    let p = write(&d, "cut.glb", "glTF\u{2}\0\0\0");
    let (code, err) = demo(&["--model", &p]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim_end(), format!("error: --model {p}: a GLB header of 8 bytes (12 expected): truncated"));
}

#[test]
fn bad_environment_files_exit_2_naming_the_file() {
    let d = temp_dir("hdr");
    let ds = d.display().to_string();
    usage(
        &["--environment", &format!("{ds}/none.hdr")],
        &format!("--environment {ds}/none.hdr: no such file or folder"),
    );
    usage(
        &["--environment", "sky.png"],
        "--environment sky.png: expected sky, none, uniform or a path to a Radiance .hdr file",
    );
    let p = write(&d, "text.hdr", "not an image\n");
    usage(
        &["--environment", &p],
        &format!("--environment {p}: not a Radiance .hdr file (it does not start with \"#?\")"),
    );
    // A valid header and half of the RLE scanlines.
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 16\n".to_vec();
    bytes.extend([2, 2, 0, 16, 128 + 16, 100]);
    let p = d.join("truncated.hdr");
    std::fs::write(&p, &bytes).unwrap();
    let (code, err) = demo(&["--environment", &p.display().to_string()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.starts_with(&format!("error: --environment {}: cannot decode the image", p.display())), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
}

#[test]
fn an_hdr_environment_lights_the_scene_and_is_the_sky() {
    // A 16x8 equirect: the upper half bright blue, the lower half dark.
    let d = temp_dir("hdr-ok");
    let rgb: Vec<f32> = (0..16 * 8).flat_map(|i| if i < 64 { [0.2, 0.4, 1.0] } else { [0.05, 0.05, 0.05] }).collect();
    let p = d.join("sky.hdr");
    std::fs::write(&p, glfx_core::hdr_file::encode_hdr(16, 8, &rgb).unwrap()).unwrap();
    let shot = d.join("shot.png");
    let (code, err) = demo(&[
        "--scene",
        "cube",
        "--environment",
        &p.display().to_string(),
        "-w",
        "96",
        "-h",
        "64",
        "--screenshot",
        &shot.display().to_string(),
    ]);
    assert_eq!(code, 0, "{err}");
    let img = image::open(&shot).unwrap().to_rgba8();
    // The top row is the image's sky: blue, not the gradient's pale horizon.
    let top = img.get_pixel(2, 0).0;
    assert!(top[2] > top[0] + 40, "the skybox is the .hdr: {top:?}");
}
