//! The Khronos glTF 2.0 sample models committed under `assets/models/khronos/` (see its
//! README for their source and licence): `glfx_core::load_gltf` reads them with the counts,
//! materials and texture their JSON declares, and the viewer scene the demo's `--model` builds
//! from them renders finite pixels, with the model on screen and the textured box's texture
//! visible.

use std::path::{Path, PathBuf};

use glam::Vec3;
use glfx_core::{AlphaMode, GltfModel, TextureSource};
use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_tests::with_gl;

/// The render target's side, in pixels.
const SIZE: u32 = 128;

/// `assets/models/khronos/<model>/<model>.gltf`.
fn sample(model: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../assets/models/khronos/{model}/{model}.gltf"))
}

fn load(model: &str) -> GltfModel {
    let path = sample(model);
    glfx_core::load_gltf(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Checks what both boxes share: one mesh of 12 triangles (36 indices over 24 vertices, four
/// per face), its world-space bounds the unit cube centred at the origin (the root node's
/// Z-up to Y-up rotation keeps the box on itself), unit normals that point out of their face
/// (`n · p = 0.5` at every vertex), and triangles wound counter-clockwise seen from outside
/// (each one's geometric normal along its vertices' normal).
fn check_box_geometry(name: &str, m: &GltfModel) {
    assert_eq!(m.meshes.len(), 1, "{name}: one mesh");
    let d = &m.meshes[0].data;
    assert_eq!(d.triangle_count(), 12, "{name}: 12 triangles");
    assert_eq!((d.indices.len(), d.positions.len()), (36, 24), "{name}: indices, vertices");
    assert_eq!(m.meshes[0].material, Some(0), "{name}: the primitive's material");
    for p in &d.positions {
        assert!(p.abs().abs_diff_eq(Vec3::splat(0.5), 1e-6), "{name}: vertex {p} is not a unit-cube corner");
    }
    for (n, p) in d.normals.iter().zip(&d.positions) {
        assert!((n.length() - 1.0).abs() < 1e-6, "{name}: normal {n} is not unit");
        assert!((n.dot(*p) - 0.5).abs() < 1e-6, "{name}: normal {n} at {p} does not point out of its face");
    }
    for t in d.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| d.positions[t[k] as usize]);
        let geometric = (b - a).cross(c - a).normalize();
        let n = d.normals[t[0] as usize];
        assert!(geometric.dot(n) > 0.999, "{name}: triangle {t:?} is wound clockwise seen from outside");
    }
}

/// `Box.gltf`: 1 mesh, 12 triangles, no textures and no warnings; its one material is the
/// JSON's `baseColorFactor` [0.800000011920929, 0, 0, 1] (0.8 as f32) with glTF's defaults for
/// what the file leaves out: metallic 1, roughness 1, no emission, opaque.
#[test]
fn box_loads_with_its_material() {
    let m = load("Box");
    check_box_geometry("Box", &m);
    assert_eq!(m.warnings, Vec::<String>::new(), "Box: warnings");
    assert!(m.textures.is_empty(), "Box: no textures");
    assert_eq!(m.materials.len(), 1);
    let mat = &m.materials[0];
    assert_eq!(mat.albedo, Vec3::new(0.8, 0.0, 0.0), "baseColorFactor rgb");
    assert_eq!(mat.opacity, 1.0, "baseColorFactor alpha");
    assert_eq!((mat.metallic, mat.roughness), (1.0, 1.0), "glTF's default metallic and roughness factors");
    assert_eq!(mat.emissive, Vec3::ZERO);
    assert_eq!(mat.alpha_mode, AlphaMode::Opaque);
    assert_eq!(m.material_textures[0], Default::default(), "Box: no maps");
}

/// `BoxTextured.gltf`: 1 mesh, 12 triangles, no warnings; its material has the default factors
/// (the JSON gives only `baseColorTexture`: base colour 1, metallic 1, roughness 1) and a base
/// colour map: the embedded 211×211 palette PNG (the Cesium logo), decoded to sRGB RGBA8 at its
/// real size. The decode is checked against the PNG's own pixels (counted with a standalone
/// decoder): top-left texel (220, 220, 220), centre (105, 105) white, and 14,514 grey
/// (220, 220, 220), 13,481 blue (108, 173, 223) and 11,436 green (92, 135, 39) texels of
/// 44,521. Its texture coordinates span u 0..6, v 0..1, as the accessor's min/max say.
#[test]
fn box_textured_loads_with_its_texture() {
    let m = load("BoxTextured");
    check_box_geometry("BoxTextured", &m);
    assert_eq!(m.warnings, Vec::<String>::new(), "BoxTextured: warnings");
    assert_eq!(m.materials.len(), 1);
    let mat = &m.materials[0];
    assert_eq!((mat.albedo, mat.opacity), (Vec3::ONE, 1.0), "default baseColorFactor");
    assert_eq!((mat.metallic, mat.roughness), (1.0, 1.0), "default metallic and roughness factors");
    assert_eq!(mat.alpha_mode, AlphaMode::Opaque);
    let maps = m.material_textures[0];
    assert_eq!(maps, glfx_core::GltfMaps { albedo: Some(0), ..Default::default() }, "only a base colour map");
    assert_eq!(m.textures.len(), 1);
    let tex = &m.textures[0];
    assert!(tex.srgb, "base colour is sRGB");
    let TextureSource::Rgba8 { width, height, pixels } = &tex.source else {
        panic!("the embedded PNG is decoded: {:?}", tex.label)
    };
    assert_eq!((*width, *height), (211, 211), "the PNG's real size");
    assert_eq!(pixels.len(), 211 * 211 * 4);
    let texel = |x: usize, y: usize| <[u8; 4]>::try_from(&pixels[(y * 211 + x) * 4..][..4]).unwrap();
    assert_eq!(texel(0, 0), [220, 220, 220, 255], "top-left texel");
    assert_eq!(texel(105, 105), [255, 255, 255, 255], "centre texel");
    let count = |rgb: [u8; 3]| pixels.chunks_exact(4).filter(|p| p[..3] == rgb && p[3] == 255).count();
    assert_eq!(
        [count([220, 220, 220]), count([108, 173, 223]), count([92, 135, 39])],
        [14_514, 13_481, 11_436],
        "the logo's grey, blue and green texels"
    );
    let uvs = &m.meshes[0].data.uvs;
    let (lo, hi) = uvs.iter().fold((glam::Vec2::MAX, glam::Vec2::MIN), |(lo, hi), uv| (lo.min(*uv), hi.max(*uv)));
    assert!(lo.abs_diff_eq(glam::Vec2::ZERO, 1e-6) && hi.abs_diff_eq(glam::Vec2::new(6.0, 1.0), 1e-6), "{lo}..{hi}");
}

/// What a render of a sample measured.
struct Render {
    /// Pixels the model covers (its own depth below the clear value), of `SIZE`².
    covered: usize,
    /// The lit colour of those pixels (linear RGB, from the full viewer scene).
    colours: Vec<Vec3>,
}

/// Renders `model` as the demo's `--model` does (the viewer scene: framed camera, ground, sun
/// and eye light) into a `SIZE`² RGBA16F target with the PBR pass, asserting every value read
/// back is finite. The model's coverage comes from a second render of the same scene without
/// the ground: the pixels whose depth is nearer than the far plane.
fn render(model: &str) -> Render {
    let path = sample(model);
    let scene = glfx_core::viewer::gltf_scene(load(model), &path, 1.0).unwrap_or_else(|e| panic!("{e}"));
    let mut alone = scene.clone();
    alone.items.retain(|i| scene.materials[i.material.0 as usize].name != "ground");
    assert_eq!(alone.items.len(), 1, "{model}: the scene is the model's one mesh and the ground");
    with_gl(|ctx| {
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        let hdr = HdrTarget::new(ctx, (SIZE, SIZE), HdrFormat::Rgba16f).unwrap();
        let mut draw = |s: &glfx_core::Scene| {
            let gpu = GpuScene::new(ctx, s).unwrap();
            hdr.clear();
            pbr.render(&gpu, &Frame::new(s, &s.camera, None), hdr.framebuffer()).unwrap();
            (hdr.framebuffer().read_rgba_f32(0), hdr.depth().read_rgba_f32(0))
        };
        let (colour, _) = draw(&scene);
        let bad = colour.iter().filter(|v| !v.is_finite()).count();
        assert_eq!(bad, 0, "{model}: {bad} NaN or infinite values read back");
        let (alone_colour, depth) = draw(&alone);
        assert!(alone_colour.iter().all(|v| v.is_finite()), "{model} alone: NaN or infinite values");
        let colours: Vec<Vec3> = depth
            .chunks_exact(4)
            .zip(colour.chunks_exact(4))
            .filter(|(d, _)| d[0] < 1.0)
            .map(|(_, c)| Vec3::new(c[0], c[1], c[2]))
            .collect();
        Render { covered: colours.len(), colours }
    })
}

/// Variance of the chromaticity (each channel over r + g + b), summed over the channels:
/// shading scales a pixel's channels together and leaves it unchanged, so it measures how
/// much the surface's colour varies, not its lighting.
fn chroma_variance(colours: &[Vec3]) -> f32 {
    let chroma: Vec<Vec3> = colours.iter().filter(|c| c.element_sum() > 1e-4).map(|c| *c / c.element_sum()).collect();
    let mean = chroma.iter().copied().sum::<Vec3>() / chroma.len() as f32;
    chroma.iter().map(|c| (*c - mean).length_squared()).sum::<f32>() / chroma.len() as f32
}

/// Share of the render target a box covers in the viewer's framing: measured 0.2958 (4,846
/// of 16,384 pixels) for both boxes, which share their geometry and so their framing.
const COVERAGE: std::ops::Range<f32> = 0.25..0.35;

/// Both boxes render finite pixels (no NaN or infinity in the full scene's read-back or the
/// model's alone), cover 0.2958 of the 128×128 target (4,846 pixels; asserted within
/// [`COVERAGE`]) and are lit (mean linear luminance over the box measured 0.057 for Box and
/// 0.168 for BoxTextured; asserted within 0.01..10). The untextured Box is one colour, its red
/// factor: chromaticity variance measured 6.9e-10 (asserted under 1e-4) and no pixel green- or
/// blue-dominant. BoxTextured shows its texture: chromaticity variance 5.3e-2 (asserted over
/// 1e-2 and 1,000 times the Box's), and the logo's green and blue each dominate a fifth of its
/// pixels at least (measured 1,922 and 1,789 of 4,846: 39.7 % and 36.9 %).
#[test]
fn the_samples_render() {
    let plain = render("Box");
    let textured = render("BoxTextured");
    let total = (SIZE * SIZE) as f32;
    let mut stats = Vec::new();
    for (name, r) in [("Box", &plain), ("BoxTextured", &textured)] {
        let share = r.covered as f32 / total;
        let v = chroma_variance(&r.colours);
        let luminance =
            r.colours.iter().map(|c| c.dot(Vec3::new(0.2126, 0.7152, 0.0722))).sum::<f32>() / r.covered as f32;
        let green = r.colours.iter().filter(|c| c.y > c.x && c.y > c.z).count();
        let blue = r.colours.iter().filter(|c| c.z > c.x && c.z > c.y).count();
        println!(
            "{name}: covers {share:.4} ({} pixels), mean luminance {luminance:.3}, chroma variance {v:.3e}, \
             green-dominant {green}, blue-dominant {blue}",
            r.covered
        );
        assert!(COVERAGE.contains(&share), "{name}: covers {share:.4} of the target, outside {COVERAGE:?}");
        assert!(
            (0.01..10.0).contains(&luminance),
            "{name}: mean luminance {luminance} over the box: unlit or blown out"
        );
        stats.push((v, green, blue, r.covered));
    }
    let [(plain_v, plain_green, plain_blue, _), (tex_v, tex_green, tex_blue, tex_covered)] = stats[..] else {
        unreachable!()
    };
    assert!(plain_v < 1e-4, "Box: chromaticity variance {plain_v:e}: not one colour");
    assert_eq!((plain_green, plain_blue), (0, 0), "Box: green- or blue-dominant pixels in a red box");
    assert!(
        tex_v > 1e-2 && tex_v > 1000.0 * plain_v,
        "BoxTextured: chromaticity variance {tex_v:e} vs Box's {plain_v:e}"
    );
    for (colour, n) in [("green", tex_green), ("blue", tex_blue)] {
        assert!(
            n * 5 >= tex_covered,
            "BoxTextured: {n} of {tex_covered} pixels {colour}-dominant: the logo is missing"
        );
    }
}
