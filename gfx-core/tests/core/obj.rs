use crate::mesh::{tbn_error, MAX_TBN_ERROR};
use crate::util::temp_dir;
use glfx_core::glam::{Vec2, Vec3};
use glfx_core::{load_obj, CoreError, Scene, TextureSource};
use std::fs;

const QUAD: &str = "\
# a unit quad facing +Z
o quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1 4/4/1
";

#[test]
fn loads_positions_normals_uvs_and_tangents() {
    let dir = temp_dir("quad");
    let path = dir.join("quad.obj");
    fs::write(&path, QUAD).unwrap();
    let model = load_obj(&path).unwrap();
    assert_eq!(model.meshes.len(), 1);
    let m = &model.meshes[0];
    assert_eq!(m.name, "quad");
    assert_eq!(m.material, None);
    let d = &m.data;
    assert_eq!((d.vertex_count(), d.triangle_count()), (4, 2));
    d.validate().unwrap();
    assert!(d.positions.contains(&Vec3::new(1.0, 1.0, 0.0)));
    assert!(d.normals.iter().all(|n| *n == Vec3::Z));
    for (p, uv) in d.positions.iter().zip(&d.uvs) {
        assert_eq!(*uv, Vec2::new(p.x, p.y));
    }
    assert!(d.tangents.iter().all(|t| (t.truncate() - Vec3::X).length() < 1e-6 && t.w == 1.0));
    assert!(tbn_error(d) < MAX_TBN_ERROR);
}

#[test]
fn missing_normals_are_computed() {
    let dir = temp_dir("nonormals");
    let path = dir.join("tri.obj");
    fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 0 -1\nv 0 1 0\nf 1 2 3\nf 1 3 4 2\n").unwrap();
    let model = load_obj(&path).unwrap();
    let d = &model.meshes[0].data;
    assert_eq!(d.triangle_count(), 3);
    assert!(d.uvs.is_empty());
    let err = tbn_error(d);
    assert!(err < MAX_TBN_ERROR, "TBN error {err}");
    // (1,0,0) touches the +Y triangle (area 1/2) and a -Z one (area 1/2): y > 0.
    let i = d.positions.iter().position(|p| *p == Vec3::new(1.0, 0.0, 0.0)).unwrap();
    assert!(d.normals[i].y > 0.0);
}

#[test]
fn mtl_pbr_keys_and_relative_texture_paths() {
    let dir = temp_dir("pbr");
    fs::create_dir_all(dir.join("mats")).unwrap();
    let mtl = "\
newmtl steel
Kd 0.5 0.25 0.125
Ke 1 2 3
Pr 0.3
Pm 1.0
map_Kd tex/albedo.png
map_Pr tex/rough.png
map_Pm tex/metal.png
norm tex/normal.png

newmtl bumpy
Kd 1 1 1
map_Bump -bm 0.5 bump.png
";
    fs::write(dir.join("mats/lib.mtl"), mtl).unwrap();
    let obj = format!("mtllib mats/lib.mtl\n{}usemtl steel\n", &QUAD[..QUAD.find("f ").unwrap()])
        + "f 1/1/1 2/2/1 3/3/1\nusemtl bumpy\nf 1/1/1 3/3/1 4/4/1\n";
    let path = dir.join("model.obj");
    fs::write(&path, obj).unwrap();
    let model = load_obj(&path).unwrap();
    assert_eq!(model.materials.len(), 2);
    assert_eq!(model.meshes.len(), 2);
    let steel = &model.materials[0];
    assert_eq!(steel.name, "steel");
    assert_eq!(steel.albedo, Vec3::new(0.5, 0.25, 0.125));
    assert_eq!(steel.emissive, Vec3::new(1.0, 2.0, 3.0));
    assert_eq!((steel.roughness, steel.metallic), (0.3, 1.0));
    let p = &model.material_paths[0];
    let tex = dir.join("mats").join("tex");
    assert_eq!(p.albedo.as_deref(), Some(tex.join("albedo.png").as_path()));
    assert_eq!(p.roughness.as_deref(), Some(tex.join("rough.png").as_path()));
    assert_eq!(p.metallic.as_deref(), Some(tex.join("metal.png").as_path()));
    assert_eq!(p.normal.as_deref(), Some(tex.join("normal.png").as_path()));
    assert_eq!(model.material_paths[1].normal, Some(dir.join("mats").join("bump.png")));
    assert_eq!(model.materials[1].roughness, 0.5, "default roughness");
    assert_eq!(model.meshes[0].material, Some(0));
    assert_eq!(model.meshes[1].material, Some(1));

    let mut scene = Scene::default();
    let items = scene.add_obj(model);
    assert_eq!(items, vec![0, 1]);
    assert_eq!(scene.textures.len(), 5);
    scene.validate().unwrap();
    let m0 = scene.material(scene.items[0].material).unwrap();
    let albedo = scene.texture(m0.albedo_map.unwrap()).unwrap();
    assert!(albedo.srgb);
    assert_eq!(albedo.source, TextureSource::File(tex.join("albedo.png")));
    assert!(!scene.texture(m0.normal_map.unwrap()).unwrap().srgb);
}

#[test]
fn missing_mtl_is_a_warning() {
    let dir = temp_dir("nomtl");
    let path = dir.join("m.obj");
    fs::write(&path, format!("mtllib nothere.mtl\nusemtl gone\n{QUAD}")).unwrap();
    let model = load_obj(&path).unwrap();
    assert!(model.materials.is_empty());
    assert_eq!(model.meshes[0].material, None);
    let mut scene = Scene::default();
    scene.add_obj(model);
    assert_eq!(scene.materials.len(), 1, "one default material");
    scene.validate().unwrap();
}

fn expect_obj_error(text: &str, want_line: usize) -> String {
    let dir = temp_dir("bad");
    let path = dir.join("broken_model.obj");
    fs::write(&path, text).unwrap();
    let err = load_obj(&path).unwrap_err();
    let msg = err.to_string();
    match &err {
        CoreError::Obj { path: p, line, .. } => {
            assert_eq!(p, &path);
            assert_eq!(*line, Some(want_line), "{msg}");
        }
        other => panic!("unexpected error {other:?}"),
    }
    assert!(msg.contains("broken_model.obj") && msg.contains(&format!(":{want_line}:")), "{msg}");
    msg
}

#[test]
fn malformed_lines_are_located() {
    let msg = expect_obj_error("v 0 0 0\nv 1 0 0\n# ok\n\nv 1 abc 0\nf 1 2 3\n", 5);
    println!("{msg}");
    let msg = expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 2 9\n", 6);
    println!("{msg}");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 x\nf 1 2 3\n", 4);
}

#[test]
fn missing_file_names_the_file() {
    let path = temp_dir("missing").join("does_not_exist.obj");
    let msg = load_obj(&path).unwrap_err().to_string();
    assert!(msg.contains("does_not_exist.obj"), "{msg}");
}

/// A UV mapping of a position relative to the model's centre.
type UvMapping = fn(Vec3) -> Vec2;

/// The scanned models under `assets/models` (positions only): the loader's smooth normals and
/// tangents form orthonormal frames, and so do tangents from UV derivatives once the models get
/// UVs: a top-down projection (degenerate on vertical faces), the same mirrored in u (w = -1),
/// and a spherical mapping (a seam, poles, and both handednesses).
#[test]
fn the_committed_models_have_orthonormal_tbn() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/models");
    for name in ["bunny.obj", "dragon_11k.obj", "dragon_48k.obj"] {
        let model = load_obj(&dir.join(name)).unwrap_or_else(|e| panic!("{e}"));
        assert!(!model.meshes.is_empty(), "{name}");
        for mesh in &model.meshes {
            let d = &mesh.data;
            d.validate().unwrap();
            assert!(d.uvs.is_empty(), "{name}: the committed models have no UVs");
            let loaded = tbn_error(d);
            assert!(loaded < MAX_TBN_ERROR, "{name}: TBN error {loaded} as loaded");
            assert!(d.tangents.iter().all(|t| t.w == 1.0), "{name}: no UVs, no mirroring");
            let centre = d.aabb().center();
            let mappings: [(&str, UvMapping); 3] = [
                ("top-down", |p| Vec2::new(p.x + 0.5, 0.5 - p.z)),
                ("top-down mirrored", |p| Vec2::new(0.5 - p.x, 0.5 - p.z)),
                ("spherical", |p| {
                    let q = p.normalize_or(Vec3::Y);
                    Vec2::new(
                        0.5 + q.z.atan2(q.x) / std::f32::consts::TAU,
                        q.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI,
                    )
                }),
            ];
            let mut top_down_w = Vec::new();
            for (what, uv) in mappings {
                let mut m = d.clone();
                m.uvs = m.positions.iter().map(|p| uv(*p - centre)).collect();
                m.compute_tangents();
                let err = tbn_error(&m);
                let w: Vec<f32> = m.tangents.iter().map(|t| t.w).collect();
                let negative = w.iter().filter(|w| **w < 0.0).count();
                let flipped = w.iter().zip(&top_down_w).filter(|(a, b)| a != b).count();
                println!(
                    "{name} {what}: {} verts, TBN error {err:.2e} (as loaded {loaded:.2e}), {negative} with w = -1, {flipped} flipped",
                    m.vertex_count()
                );
                assert!(err < MAX_TBN_ERROR, "{name} {what}: TBN error {err}");
                match what {
                    "top-down" => top_down_w = w,
                    "top-down mirrored" => {
                        assert_eq!(flipped, m.vertex_count(), "{name}: mirroring u flips every vertex's handedness")
                    }
                    _ => {}
                }
            }
        }
    }
}
