//! Bad OBJ, MTL and texture files: each is one clear error (or, for a texture, a warning and a
//! 1-pixel default) that names the file and the cause; none panics or exhausts memory.

use crate::util::temp_dir;
use glfx_core::texture_file::{decode_image, MAX_TEXTURE_SIZE};
use glfx_core::{load_obj, parse_obj, viewer, Scene, TextureSource};
use std::fs;
use std::path::Path;

/// Parses `text` as `m.obj` with no material libraries; the error's text.
fn obj_error(text: &str) -> String {
    let no_mtl = |p: &Path| Err(format!("{} not here", p.display()));
    let path = Path::new("m.obj");
    match parse_obj(path, text, &no_mtl) {
        Err(e) => e.to_string(),
        Ok(model) => match viewer::model_scene(model, path, 1.5) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{text:?} loaded and framed"),
        },
    }
}

#[test]
fn obj_without_faces_or_vertices_names_the_file_and_cause() {
    assert_eq!(
        obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n"),
        "m.obj: no faces ('f' lines) among 3 vertices: nothing to draw"
    );
    assert_eq!(obj_error(""), "m.obj: no vertices ('v' lines): nothing to draw");
    assert_eq!(obj_error("# only a comment\no thing\n"), "m.obj: no vertices ('v' lines): nothing to draw");
}

#[test]
fn obj_indices_out_of_range_or_absurd_name_the_line() {
    let base = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    let e = obj_error(&format!("{base}f 1 2 4\n"));
    assert!(e.starts_with("m.obj:4: ") && e.contains("'4'") && e.contains("out of range (have 3)"), "{e}");
    let e = obj_error(&format!("{base}f 1 2 99999999999999999999\n"));
    assert!(e.starts_with("m.obj:4: ") && e.contains("99999999999999999999"), "{e}");
    let e = obj_error(&format!("{base}f 1 2 -7\n"));
    assert!(e.starts_with("m.obj:4: ") && e.contains("'-7'"), "{e}");
    let e = obj_error(&format!("{base}f 1 2\n"));
    assert!(e.starts_with("m.obj:4: "), "{e}");
}

#[test]
fn obj_with_absurd_coordinates_is_not_framed() {
    let e = obj_error("v 0 0 0\nv 3e38 0 0\nv 0 3e38 0\nf 1 2 3\n");
    assert!(e.starts_with("m.obj: cannot frame the model: its bounding box"), "{e}");
    let e = obj_error("v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n");
    assert!(e.starts_with("m.obj"), "{e}");
}

#[test]
fn good_obj_is_framed_and_valid() {
    let no_mtl = |_: &Path| Err(String::new());
    let model = parse_obj(Path::new("t.obj"), "v 0 0 0\nv 2 0 0\nv 0 2 0\nf 1 2 3\n", &no_mtl).unwrap();
    let s = viewer::model_scene(model, Path::new("t.obj"), 16.0 / 9.0).unwrap();
    s.validate().unwrap();
    assert!(s.camera.view_projection().is_finite());
    assert_eq!(s.items.len(), 2, "the model and the ground");
}

#[test]
fn a_device_or_folder_is_not_read_as_obj() {
    assert_eq!(
        load_obj(Path::new("/dev/zero")).unwrap_err().to_string(),
        "/dev/zero: cannot read OBJ file: not a regular file"
    );
    let dir = temp_dir("obj-folder");
    let e = load_obj(&dir).unwrap_err().to_string();
    assert!(e.ends_with("cannot read OBJ file: not a regular file"), "{e}");
}

/// CRC-32 (IEEE) for hand-made PNG chunks.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
        }
    }
    !c
}

/// A PNG whose header claims `w` x `h` RGBA8 pixels, with one tiny (wrong) data chunk.
fn png_claiming(w: u32, h: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        out.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(data);
        out.extend(&body);
        out.extend(crc32(&body).to_be_bytes());
    };
    let mut ihdr = Vec::new();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    chunk(b"IEND", &[]);
    out
}

#[test]
fn huge_claiming_images_are_refused_before_decoding() {
    for (w, h) in [(100_000, 100_000), (MAX_TEXTURE_SIZE + 1, 1), (16384, 16384), (u32::MAX >> 1, 2)] {
        let e = decode_image(&png_claiming(w, h)).unwrap_err();
        assert!(e.contains("limit") || e.contains("more than"), "{w}x{h}: {e}");
    }
    assert_eq!(decode_image(b"hello, not an image").unwrap_err(), "not a PNG or JPEG image");
    assert!(decode_image(&png_claiming(2, 2)).is_err(), "truncated data is an error, not a panic");
}

#[test]
fn mtl_textures_missing_not_images_or_huge_fall_back_to_one_pixel() {
    let dir = temp_dir("bad-mtl");
    fs::write(dir.join("junk.png"), "this is text").unwrap();
    fs::write(dir.join("huge.png"), png_claiming(100_000, 100_000)).unwrap();
    fs::write(dir.join("m.mtl"), "newmtl a\nmap_Kd missing.png\nnorm junk.png\nmap_Pr huge.png\nmap_Pm sub\n").unwrap();
    fs::create_dir_all(dir.join("sub")).unwrap();
    fs::write(dir.join("m.obj"), "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n").unwrap();
    let model = load_obj(&dir.join("m.obj")).unwrap();
    let mut scene = Scene::new(glfx_core::Camera::default());
    scene.add_obj(model);
    let warnings = scene.decode_texture_files();
    assert_eq!(warnings.len(), 4, "{warnings:#?}");
    let find =
        |name: &str| warnings.iter().find(|w| w.contains(name)).unwrap_or_else(|| panic!("{name}: {warnings:#?}"));
    assert!(find("missing.png").contains("cannot read texture"));
    assert!(find("junk.png").contains("not a PNG or JPEG image; using a 1-pixel default [128, 128, 255, 255]"));
    let huge = find("huge.png");
    assert!(huge.contains("100000x100000"), "{huge}");
    assert!(find("sub").contains("not a regular file"));
    for t in &scene.textures {
        assert!(matches!(&t.source, TextureSource::Rgba8 { width: 1, height: 1, pixels } if pixels.len() == 4));
    }
    scene.validate().unwrap();
}

#[test]
fn mtl_colour_with_two_values_is_a_warning_not_a_tobj_panic() {
    // Fuzz regression (obj_scene): tobj 4.0.5 panics in parse_float3 on `Kd 0.8 0.21`.
    for bad in ["Kd 0.8 0.21", "Ka", "Ks 1", "Ke 1 2"] {
        let mtl = format!("newmtl a\n{bad}\n");
        let read = move |_: &Path| Ok(mtl.clone());
        let obj = "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let model = parse_obj(Path::new("m.obj"), obj, &read).expect(bad);
        assert!(model.materials.is_empty(), "{bad}: the library is skipped with a warning");
        assert_eq!(model.meshes[0].material, None);
    }
}
