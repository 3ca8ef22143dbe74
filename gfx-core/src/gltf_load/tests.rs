//! glTF files our own code writes (a box, a grid of metal/rough spheres, a textured GLB), read
//! back; and bad input: a truncated GLB, an accessor past its view, a missing image, a NaN
//! transform, an index past the vertices.

use std::path::PathBuf;

use glam::{Mat4, Vec3};

use super::{parse_gltf, GltfModel};
use crate::mesh::MeshData;
use crate::primitives;

/// Standard base64 with padding.
fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            s.push(if k <= c.len() { A[(n >> (18 - 6 * k) & 63) as usize] as char } else { '=' });
        }
    }
    s
}

/// A glTF document drawing `meshes` (each at its node matrix, with its material), every
/// attribute in one buffer: positions, normals, UVs, u32 indices.
pub(super) struct Writer {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
    meshes: Vec<String>,
    nodes: Vec<String>,
    materials: Vec<String>,
    pub(super) extra: String,
    /// The scene's root nodes (`None`: every node).
    pub(super) roots: Option<Vec<usize>>,
    pub(super) nodes_extra: Vec<String>,
}

impl Writer {
    fn new() -> Writer {
        Writer {
            bin: Vec::new(),
            views: vec![],
            accessors: vec![],
            meshes: vec![],
            nodes: vec![],
            materials: vec![],
            extra: String::new(),
            roots: None,
            nodes_extra: vec![],
        }
    }

    fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(format!(r#"{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#, self.bin.len(), bytes.len()));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    fn floats(&mut self, v: &[f32], ty: &str, count: usize, minmax: bool) -> usize {
        let bytes: Vec<u8> = v.iter().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let bounds = if minmax {
            let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
            for p in v.chunks(3) {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
            format!(r#","min":{lo:?},"max":{hi:?}"#)
        } else {
            String::new()
        };
        self.accessors
            .push(format!(r#"{{"bufferView":{view},"componentType":5126,"count":{count},"type":"{ty}"{bounds}}}"#));
        self.accessors.len() - 1
    }

    fn mesh(&mut self, m: &MeshData, matrix: Mat4, material: usize) {
        let n = m.positions.len();
        let pos = self.floats(&m.positions.iter().flat_map(|p| p.to_array()).collect::<Vec<_>>(), "VEC3", n, true);
        let nor = self.floats(&m.normals.iter().flat_map(|p| p.to_array()).collect::<Vec<_>>(), "VEC3", n, false);
        let uv = self.floats(&m.uvs.iter().flat_map(|p| p.to_array()).collect::<Vec<_>>(), "VEC2", n, false);
        let idx: Vec<u8> = m.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&idx);
        self.accessors.push(format!(
            r#"{{"bufferView":{view},"componentType":5125,"count":{},"type":"SCALAR"}}"#,
            m.indices.len()
        ));
        let ind = self.accessors.len() - 1;
        self.meshes.push(format!(
            r#"{{"primitives":[{{"attributes":{{"POSITION":{pos},"NORMAL":{nor},"TEXCOORD_0":{uv}}},"indices":{ind},"material":{material}}}]}}"#
        ));
        let cols: Vec<String> = matrix.to_cols_array().iter().map(|f| format!("{f:?}")).collect();
        self.nodes.push(format!(r#"{{"mesh":{},"matrix":[{}]}}"#, self.meshes.len() - 1, cols.join(",")));
    }

    fn material(&mut self, albedo: [f32; 3], metallic: f32, roughness: f32) -> usize {
        self.materials.push(format!(
            r#"{{"pbrMetallicRoughness":{{"baseColorFactor":[{},{},{},1.0],"metallicFactor":{metallic:?},"roughnessFactor":{roughness:?}}}}}"#,
            albedo[0], albedo[1], albedo[2]
        ));
        self.materials.len() - 1
    }

    /// The JSON, with the buffer as a data URI (`uri`) or the GLB's BIN chunk (`None`).
    fn json(&self, uri: Option<&str>) -> String {
        let all: Vec<String> = self.nodes.iter().chain(&self.nodes_extra).cloned().collect();
        let roots = self.roots.clone().unwrap_or_else(|| (0..all.len()).collect());
        let nodes: Vec<String> = roots.iter().map(|i| i.to_string()).collect();
        let buffer = match uri {
            Some(u) => format!(r#"{{"byteLength":{},"uri":"{u}"}}"#, self.bin.len()),
            None => format!(r#"{{"byteLength":{}}}"#, self.bin.len()),
        };
        format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[{}]}}],"nodes":[{}],"meshes":[{}],"materials":[{}],"accessors":[{}],"bufferViews":[{}],"buffers":[{buffer}]{}}}"#,
            nodes.join(","),
            all.join(","),
            self.meshes.join(","),
            self.materials.join(","),
            self.accessors.join(","),
            self.views.join(","),
            self.extra
        )
    }

    pub(super) fn gltf(&self) -> Vec<u8> {
        self.json(Some(&format!("data:application/octet-stream;base64,{}", base64(&self.bin)))).into_bytes()
    }

    fn glb(&self) -> Vec<u8> {
        let mut json = self.json(None).into_bytes();
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::new();
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        out.extend_from_slice(&(json.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&json);
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
        out
    }
}

fn path() -> PathBuf {
    PathBuf::from("test.gltf")
}

pub(super) fn parse(bytes: &[u8]) -> GltfModel {
    parse_gltf(bytes, &path()).unwrap_or_else(|e| panic!("{e}"))
}

pub(super) fn boxed() -> Writer {
    let mut w = Writer::new();
    let m = w.material([0.8, 0.2, 0.1], 0.0, 0.7);
    w.mesh(&primitives::cube(1.0), Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)), m);
    w
}

#[test]
fn a_box_reads_back_in_world_space_with_its_material() {
    let cube = primitives::cube(1.0);
    for bytes in [boxed().gltf(), boxed().glb()] {
        let m = parse(&bytes);
        assert_eq!(m.meshes.len(), 1);
        let d = &m.meshes[0].data;
        assert_eq!(d.indices, cube.indices);
        for (a, b) in d.positions.iter().zip(&cube.positions) {
            assert!((*a - (*b + Vec3::Y * 0.5)).length() < 1e-6, "the node's translation is applied");
        }
        assert_eq!(d.normals, cube.normals);
        assert_eq!(d.tangents.len(), d.positions.len(), "tangents are made when the file has none");
        let mat = &m.materials[0];
        assert_eq!((mat.albedo, mat.metallic, mat.roughness), (Vec3::new(0.8, 0.2, 0.1), 0.0, 0.7));
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    }
}

#[test]
fn a_grid_of_metal_and_rough_spheres_keeps_each_material() {
    let mut w = Writer::new();
    let sphere = primitives::uv_sphere(0.4, 16, 8);
    for row in 0..2 {
        for col in 0..5 {
            let m = w.material([1.0, 0.8, 0.3], row as f32, col as f32 / 4.0);
            w.mesh(&sphere, Mat4::from_translation(Vec3::new(col as f32, row as f32, 0.0)), m);
        }
    }
    let m = parse(&w.glb());
    assert_eq!(m.meshes.len(), 10);
    for (i, mesh) in m.meshes.iter().enumerate() {
        let mat = &m.materials[mesh.material.unwrap()];
        assert_eq!((mat.metallic, mat.roughness), ((i / 5) as f32, (i % 5) as f32 / 4.0));
        let c = mesh.data.aabb().center();
        assert!((c - Vec3::new((i % 5) as f32, (i / 5) as f32, 0.0)).length() < 1e-5);
    }
}

#[test]
fn a_mirroring_node_keeps_the_faces_front_facing() {
    let mut w = Writer::new();
    let m = w.material([1.0; 3], 0.0, 0.5);
    w.mesh(&primitives::cube(1.0), Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)), m);
    let d = &parse(&w.gltf()).meshes[0].data;
    // Each triangle's winding still agrees with its (transformed) normal.
    for t in d.indices.chunks(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| d.positions[i as usize]);
        let n = (b - a).cross(c - a);
        assert!(n.dot(d.normals[t[0] as usize]) > 0.0);
    }
}

fn error(bytes: &[u8]) -> String {
    match parse_gltf(bytes, &path()) {
        Ok(_) => panic!("bad input was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_input_is_an_error_naming_the_file_and_the_cause() {
    let glb = boxed().glb();
    let truncated = error(&glb[..glb.len() - 40]);
    assert!(truncated.starts_with("test.gltf: "), "{truncated}");
    let mut w = boxed();
    w.accessors[0] = w.accessors[0].replace(r#""count":24"#, r#""count":2400"#);
    let past = error(&w.gltf());
    assert!(past.contains("accessor 0") && past.contains("runs past its view"), "{past}");
    let mut w = boxed();
    // JSON has no NaN: a value past f32's range is what reaches the transform as non-finite.
    w.nodes[0] = w.nodes[0].replacen("[1.0", "[1e39", 1);
    let nan = error(&w.gltf());
    assert!(nan.contains("non-finite transform"), "{nan}");
    println!("{truncated}\n{past}\n{nan}");
    let mut w = boxed();
    w.extra = r#","images":[{"uri":"missing.png"}],"textures":[{"source":0}]"#.into();
    w.materials[0] =
        w.materials[0].replace(r#""metallicFactor""#, r#""baseColorTexture":{"index":0},"metallicFactor""#);
    let missing = error(&w.gltf());
    assert!(missing.contains("missing.png"), "{missing}");
    println!("{missing}");
    // An accessor of the wrong type for its attribute (the `gltf` crate's readers assert on it:
    // found by the gltf_scene fuzz target).
    let mut w = boxed();
    w.accessors[0] = w.accessors[0].replace(r#""type":"VEC3""#, r#""type":"VEC2""#);
    let ty = error(&w.gltf());
    assert!(ty.contains("Positions accessor 0 is Vec2"), "{ty}");
    let mut w = boxed();
    w.accessors[3] = w.accessors[3].replace(r#""count":36"#, r#""count":0"#);
    assert!(error(&w.gltf()).contains("count 0"));
    // A node that is its own child.
    let mut w = boxed();
    w.nodes[0] = w.nodes[0].replace(r#"{"mesh":0,"#, r#"{"mesh":0,"children":[0],"#);
    assert!(error(&w.gltf()).contains("reached twice"));
    // A reference past the end of an array.
    let mut w = boxed();
    w.meshes[0] = w.meshes[0].replace(r#""POSITION":0"#, r#""POSITION":7"#);
    assert!(error(&w.gltf()).contains("refers to accessor 7, but there are 4"));
    // The last index points past the 24 vertices.
    let mut w = boxed();
    let at = w.bin.len() - 4;
    w.bin[at..].copy_from_slice(&999u32.to_le_bytes());
    let index = error(&w.gltf());
    assert!(index.contains("past the vertices"), "{index}");
    println!("{index}");
    assert!(error(b"").starts_with("test.gltf: "));
    assert!(error(b"glTF\x02\0\0\0\x04\0\0\0").contains("less than the header"), "a GLB declaring 4 bytes");
    assert!(error(b"{\"asset\":{\"version\":\"2.0\"}}").contains("no triangles"));
}

#[test]
fn an_embedded_texture_is_decoded_and_the_metallic_roughness_map_split() {
    // A 2x1 PNG: left pixel G=50 B=200, right G=100 B=10.
    let img = image::RgbaImage::from_raw(2, 1, vec![9, 50, 200, 255, 9, 100, 10, 255]).unwrap();
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    let mut w = boxed();
    w.extra = format!(r#","images":[{{"uri":"data:image/png;base64,{}"}}],"textures":[{{"source":0}}]"#, base64(&png));
    w.materials[0] = w.materials[0].replace(
        r#""metallicFactor""#,
        r#""baseColorTexture":{"index":0},"metallicRoughnessTexture":{"index":0},"metallicFactor""#,
    );
    let m = parse(&w.gltf());
    let maps = m.material_textures[0];
    let pixels = |i: Option<usize>| match &m.textures[i.unwrap()].source {
        crate::scene::TextureSource::Rgba8 { pixels, .. } => pixels.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(pixels(maps.albedo), vec![9, 50, 200, 255, 9, 100, 10, 255]);
    assert_eq!(pixels(maps.roughness), vec![50, 50, 50, 255, 100, 100, 100, 255], "G into R");
    assert_eq!(pixels(maps.metallic), vec![200, 200, 200, 255, 10, 10, 10, 255], "B into R");
    assert!(m.textures[maps.albedo.unwrap()].srgb && !m.textures[maps.roughness.unwrap()].srgb);
}

#[test]
fn texture_transform_follows_the_extensions_example() {
    // KHR_texture_transform's example: offset (0, 1), rotation 90°, scale 0.5 "utilizes only
    // the lower left quadrant of the source image, rotated clockwise 90°" (UV origin top left).
    let m = super::uv_transform([0.0, 1.0], std::f32::consts::FRAC_PI_2, [0.5, 0.5]);
    for (u, v) in [(0.0f32, 0.0f32), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.3, 0.7)] {
        let p = m * glam::Vec3::new(u, v, 1.0);
        assert!((-1e-6..=0.5 + 1e-6).contains(&p.x) && (0.5 - 1e-6..=1.0 + 1e-6).contains(&p.y), "({u}, {v}) -> {p}");
    }
    // The image's top-left corner (0, 0) lands at the quadrant's bottom-left (0, 1): clockwise.
    let corner = m * glam::Vec3::new(0.0, 0.0, 1.0);
    assert!((corner - glam::Vec3::new(0.0, 1.0, 1.0)).length() < 1e-6, "{corner}");
}
