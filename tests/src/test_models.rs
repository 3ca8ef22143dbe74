//! The glTF test models glfx's own code writes (`assets/models/generated/`, checked by
//! `tests/tests/gltf_models.rs` to be exactly what these functions write):
//! - `box.gltf`: the unit cube, one rough red material;
//! - `metal_rough_spheres.gltf`: a 5 × 5 grid of spheres, metallic 0 to 1 by row and roughness
//!   0 to 1 by column (after Khronos' MetalRoughSpheres), factors only;
//! - `bunny_textured.gltf`: the committed Stanford bunny with spherical UVs and every texture
//!   slot glfx reads (base colour through a `KHR_texture_transform`, metallic-roughness, normal,
//!   occlusion, emissive), beside an alpha-masked card and a blended pane.

use glam::{Vec2, Vec3};
use glfx_core::{primitives, MeshData};

use crate::gltf_write::{png, Geometry, GltfWriter, Slot, WMaterial};

/// The generator string written into each file.
pub const GENERATOR: &str = "glfx-tests test_models";

/// The committed files' folder.
pub fn generated_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/models/generated")
}

fn add(w: &mut GltfWriter, m: &MeshData, material: usize, at: Vec3, uvs: bool) -> Geometry {
    let uv = uvs.then_some(m.uvs.as_slice());
    w.mesh(&m.positions, &m.normals, uv, &m.indices, material, at)
}

/// `box.gltf`.
pub fn box_model() -> String {
    let mut w = GltfWriter::default();
    let red = w.material(&WMaterial {
        name: "red".into(),
        base_color: [0.8, 0.1, 0.05, 1.0],
        metallic: 0.0,
        roughness: 0.5,
        ..WMaterial::default()
    });
    add(&mut w, &primitives::cube(1.0), red, Vec3::ZERO, true);
    w.finish(GENERATOR)
}

/// The grid's (metallic, roughness) at row `r`, column `c`.
pub fn sphere_grid_factors(r: u32, c: u32) -> (f32, f32) {
    (r as f32 / 4.0, c as f32 / 4.0)
}

/// Where sphere (`r`, `c`) of the grid sits.
pub fn sphere_grid_position(r: u32, c: u32) -> Vec3 {
    Vec3::new(c as f32 - 2.0, 2.0 - r as f32, 0.0)
}

/// The grid's sphere mesh.
pub fn grid_sphere() -> MeshData {
    primitives::uv_sphere(0.4, 32, 16)
}

/// `metal_rough_spheres.gltf`.
pub fn metal_rough_spheres() -> String {
    let mut w = GltfWriter::default();
    let sphere = grid_sphere();
    let mut geometry = None;
    for r in 0..5 {
        for c in 0..5 {
            let (metallic, roughness) = sphere_grid_factors(r, c);
            let m = w.material(&WMaterial {
                name: format!("sphere-{r}-{c}"),
                base_color: [0.9, 0.6, 0.5, 1.0],
                metallic,
                roughness,
                ..WMaterial::default()
            });
            // One set of accessors drawn 25 times, each with its own material.
            match geometry {
                None => geometry = Some(add(&mut w, &sphere, m, sphere_grid_position(r, c), false)),
                Some(g) => w.instance(g, m, sphere_grid_position(r, c)),
            }
        }
    }
    w.finish(GENERATOR)
}

/// A `n`² RGBA8 image from `f(u, v)` (u, v in 0..1 at texel centres, top row first).
fn image(n: u32, f: impl Fn(f32, f32) -> [u8; 4]) -> Vec<u8> {
    let texels = (0..n * n).flat_map(|i| f(((i % n) as f32 + 0.5) / n as f32, ((i / n) as f32 + 0.5) / n as f32));
    png(n, n, &texels.collect::<Vec<u8>>())
}

fn slot(png: Vec<u8>) -> Slot {
    Slot { png, transform: None }
}

/// The bunny scaled to 1 m tall on y = 0, with spherical UVs about its centre.
pub fn bunny_mesh() -> MeshData {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/models/bunny.obj");
    let obj = glfx_core::load_obj(std::path::Path::new(path)).expect("assets/models/bunny.obj");
    let mut m = obj.meshes.into_iter().next().expect("one mesh").data;
    let b = m.aabb();
    let scale = 1.0 / (b.max.y - b.min.y);
    let centre = b.center();
    for p in &mut m.positions {
        *p = (*p - Vec3::new(centre.x, b.min.y, centre.z)) * scale;
    }
    m.uvs = m
        .positions
        .iter()
        .map(|p| {
            let d = *p - Vec3::new(0.0, 0.5, 0.0);
            Vec2::new(0.5 + d.z.atan2(d.x) / std::f32::consts::TAU, 1.0 - p.y.clamp(0.0, 1.0))
        })
        .collect();
    m
}

/// `bunny_textured.gltf`.
pub fn bunny_textured() -> String {
    let mut w = GltfWriter::default();
    let n = 64;
    let checker = |u: f32, v: f32| ((u * 8.0).floor() as i32 + (v * 8.0).floor() as i32) % 2 == 0;
    let base = image(n, |u, v| if checker(u, v) { [230, 200, 150, 255] } else { [150, 90, 60, 255] });
    // Roughness (G) from 0.2 to 1 across u; metallic (B) on one band of v.
    let mr = image(n, |u, v| [0, (50.0 + 205.0 * u) as u8, if (0.4..0.6).contains(&v) { 255 } else { 0 }, 255]);
    let normal = image(n, |u, _| [(128.0 + 60.0 * (u * 40.0).sin()) as u8, 128, 230, 255]);
    let occlusion = image(n, |_, v| [(255.0 * (1.0 - 0.6 * v)) as u8, 0, 0, 255]);
    let emissive = image(n, |u, v| if (u - 0.25).hypot(v - 0.3) < 0.05 { [255, 120, 20, 255] } else { [0, 0, 0, 255] });
    let bunny = w.material(&WMaterial {
        name: "bunny".into(),
        base_color_texture: Some(Slot { png: base, transform: Some(([0.0, 0.0], 0.0, [2.0, 2.0])) }),
        metallic_roughness_texture: Some(slot(mr)),
        normal_texture: Some(slot(normal)),
        occlusion_texture: Some((slot(occlusion), 0.8)),
        emissive_texture: Some(slot(emissive)),
        emissive: [4.0, 4.0, 4.0],
        ..WMaterial::default()
    });
    add(&mut w, &bunny_mesh(), bunny, Vec3::ZERO, true);
    // A card whose alpha is 0 in stripes (masked), and a half-transparent blue pane (blended).
    let stripes = image(n, |u, _| if (u * 6.0).fract() < 0.5 { [60, 160, 60, 255] } else { [60, 160, 60, 0] });
    let card = w.material(&WMaterial {
        name: "card".into(),
        metallic: 0.0,
        roughness: 0.6,
        alpha_mode: "MASK",
        alpha_cutoff: 0.5,
        base_color_texture: Some(slot(stripes)),
        ..WMaterial::default()
    });
    let pane = w.material(&WMaterial {
        name: "pane".into(),
        base_color: [0.2, 0.4, 1.0, 0.35],
        metallic: 0.0,
        roughness: 0.1,
        alpha_mode: "BLEND",
        ..WMaterial::default()
    });
    let quad = add(&mut w, &vertical_quad(0.8), card, Vec3::new(-0.9, 0.0, 0.0), true);
    w.instance(quad, pane, Vec3::new(0.9, 0.0, 0.3));
    w.finish(GENERATOR)
}

/// A `size`-metre square in the XY plane facing +Z, its bottom edge on y = 0.
fn vertical_quad(size: f32) -> MeshData {
    let h = size / 2.0;
    MeshData {
        positions: vec![
            Vec3::new(-h, 0.0, 0.0),
            Vec3::new(h, 0.0, 0.0),
            Vec3::new(h, size, 0.0),
            Vec3::new(-h, size, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        uvs: vec![Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)],
        tangents: vec![glam::Vec4::new(1.0, 0.0, 0.0, 1.0); 4],
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

/// Every generated model: (file name, contents).
pub fn all() -> Vec<(&'static str, String)> {
    vec![
        ("box.gltf", box_model()),
        ("metal_rough_spheres.gltf", metal_rough_spheres()),
        ("bunny_textured.gltf", bunny_textured()),
    ]
}
