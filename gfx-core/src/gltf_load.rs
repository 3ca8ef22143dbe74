//! glTF 2.0 loading through the `gltf` crate: a `.gltf` file with its buffers and images
//! (files beside it or `data:` URIs), or a `.glb`. Every node's mesh comes out in world space
//! (the node hierarchy's transforms applied), one [`ObjMesh`] per triangle primitive, with its
//! `pbrMetallicRoughness` material: base colour, metallic and roughness factors and textures
//! (the metallic-roughness texture split into glfx's two single-channel maps), the normal,
//! occlusion (with its strength) and emissive textures, the emissive factor (times
//! `KHR_materials_emissive_strength`), the alpha mode (mask with its cutoff, blend) and
//! `KHR_texture_transform` (one transform a material: glfx's maps share their coordinates).
//!
//! Bad input is an error naming the file and the cause, checked before anything is read:
//! a truncated or malformed file, a buffer shorter than its views, an accessor past its view,
//! an index past the vertices, a missing or undecodable image, a non-finite transform. What
//! glfx does not draw (other extensions, maps of one material with different texture
//! transforms, non-triangle primitives, a second UV set) is a warning naming it, and the model
//! still loads.

use std::collections::HashMap;
use std::path::Path;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use gltf::buffer::Source as BufferSource;

use crate::error::CoreError;
use crate::mesh::MeshData;
use crate::mikktspace::mikktspace_tangents;
use crate::obj::ObjMesh;
use crate::scene::{AlphaMode, Material, TextureDesc, TextureSource};
use crate::texture_file::decode_image;

mod checks;
mod document;
mod lights;
#[cfg(test)]
mod lights_tests;
#[cfg(test)]
mod tests;

/// A loaded glTF model: world-space meshes, their materials and the textures they use.
#[derive(Clone, Debug, Default)]
pub struct GltfModel {
    /// One mesh per triangle primitive, node transforms applied.
    pub meshes: Vec<ObjMesh>,
    /// The file's materials (their texture handles `None`: see `material_textures`).
    pub materials: Vec<Material>,
    /// Indices into `textures` of each material's maps, parallel to `materials`.
    pub material_textures: Vec<GltfMaps>,
    /// Decoded textures (RGBA8).
    pub textures: Vec<TextureDesc>,
    /// `KHR_lights_punctual`'s point lights (candela, inverse square), in world space.
    pub point_lights: Vec<crate::PointLight>,
    /// Its spot lights.
    pub spot_lights: Vec<crate::SpotLight>,
    /// Its directional lights (lux), the first of which is the scene's sun
    /// ([`crate::Scene::add_gltf`]).
    pub suns: Vec<crate::Sun>,
    /// What was ignored, one line each.
    pub warnings: Vec<String>,
}

/// A material's maps, as indices into [`GltfModel::textures`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GltfMaps {
    /// Base colour (sRGB).
    pub albedo: Option<usize>,
    /// Roughness (the metallic-roughness texture's G, in R).
    pub roughness: Option<usize>,
    /// Metallic (its B, in R).
    pub metallic: Option<usize>,
    /// Tangent-space normals.
    pub normal: Option<usize>,
    /// Emission (sRGB).
    pub emissive: Option<usize>,
    /// Ambient occlusion (R).
    pub occlusion: Option<usize>,
}

/// Extensions whose data glfx reads.
const SUPPORTED: [&str; 3] = ["KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_texture_transform"];

/// Loads a `.gltf` or `.glb` file (at most 1 GiB).
pub fn load_gltf(path: &Path) -> Result<GltfModel, CoreError> {
    let bytes = checks::read_file(path).map_err(|m| CoreError::gltf(path, m))?;
    parse_gltf(&bytes, path)
}

/// Parses glTF `bytes` read from `path` (external buffers and images are resolved beside it).
pub fn parse_gltf(bytes: &[u8], path: &Path) -> Result<GltfModel, CoreError> {
    let fail = |m: String| CoreError::gltf(path, m);
    checks::glb_header(bytes).map_err(fail)?;
    // Parsed without the crate's validation, which indexes unchecked: `document::check` does
    // the checks the loader needs instead.
    let gltf =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| fail(format!("not a valid glTF file: {e}")))?;
    document::check(gltf.as_json()).map_err(fail)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut model = GltfModel::default();
    for ext in gltf.extensions_required() {
        if !SUPPORTED.contains(&ext) {
            return Err(fail(format!("requires extension {ext}, which glfx does not support")));
        }
    }
    for ext in gltf.extensions_used().filter(|e| !SUPPORTED.contains(e)) {
        model.warnings.push(format!("{}: extension {ext} is not supported; ignored", path.display()));
    }
    let buffers = load_buffers(&gltf, dir).map_err(fail)?;
    checks::accessors(&gltf.document, &buffers).map_err(fail)?;
    let mut images = Images { buffers: &buffers, dir, made: HashMap::new() };
    for m in gltf.materials() {
        let maps = material(&mut model, &m, &mut images).map_err(fail)?;
        model.material_textures.push(maps);
    }
    let roots: Vec<gltf::Node> = match gltf.default_scene().or_else(|| gltf.scenes().next()) {
        Some(scene) => scene.nodes().collect(),
        None => gltf.nodes().collect(),
    };
    let mut seen = vec![false; gltf.nodes().count()];
    for node in roots {
        visit(&mut model, &node, Mat4::IDENTITY, &buffers, path, &mut seen).map_err(fail)?;
    }
    if model.meshes.is_empty() {
        return Err(fail("no triangles to draw".into()));
    }
    if model.suns.len() > 1 {
        let n = model.suns.len() - 1;
        model
            .warnings
            .push(format!("{}: glfx lights a scene with one sun; {n} more directional lights ignored", path.display()));
    }
    Ok(model)
}

fn load_buffers(gltf: &gltf::Gltf, dir: &Path) -> Result<Vec<Vec<u8>>, String> {
    gltf.buffers()
        .map(|b| {
            let data = match b.source() {
                BufferSource::Bin => gltf
                    .blob
                    .clone()
                    .ok_or_else(|| format!("buffer {} is the GLB's BIN chunk, which is missing", b.index()))?,
                BufferSource::Uri(uri) => {
                    checks::read_uri(uri, dir).map_err(|e| format!("buffer {}: {e}", b.index()))?
                }
            };
            if data.len() < b.length() {
                return Err(format!(
                    "buffer {} holds {} bytes, {} declared (truncated?)",
                    b.index(),
                    data.len(),
                    b.length()
                ));
            }
            Ok(data)
        })
        .collect()
}

/// What reading textures needs: the buffers, the file's folder, and the textures made so far
/// by (image, use), so an image used twice the same way is decoded once.
struct Images<'a> {
    buffers: &'a [Vec<u8>],
    dir: &'a Path,
    made: HashMap<(usize, Use), usize>,
}

/// How a texture's pixels are used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Use {
    Albedo,
    Roughness,
    Metallic,
    Normal,
    Emissive,
    Occlusion,
}

impl Images<'_> {
    /// The texture of `image` for `use_`, decoded once.
    fn texture(
        &mut self,
        model: &mut GltfModel,
        image: gltf::Image,
        use_: Use,
        label: String,
    ) -> Result<usize, String> {
        if let Some(&i) = self.made.get(&(image.index(), use_)) {
            return Ok(i);
        }
        let bytes = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let b = &self.buffers[view.buffer().index()];
                b[view.offset()..view.offset() + view.length()].to_vec()
            }
            gltf::image::Source::Uri { uri, .. } => checks::read_uri(uri, self.dir)?,
        };
        let img = decode_image(&bytes).map_err(|e| format!("image {}: {e}", image.index()))?;
        let mut pixels = img.pixels;
        // glfx's roughness and metallic maps read R: glTF packs them in G and B.
        match use_ {
            Use::Roughness => pixels.chunks_exact_mut(4).for_each(|p| {
                let v = p[1];
                p[..3].fill(v)
            }),
            Use::Metallic => pixels.chunks_exact_mut(4).for_each(|p| {
                let v = p[2];
                p[..3].fill(v)
            }),
            Use::Albedo | Use::Normal | Use::Emissive | Use::Occlusion => {}
        }
        let source = TextureSource::Rgba8 { width: img.width, height: img.height, pixels };
        let srgb = matches!(use_, Use::Albedo | Use::Emissive);
        model.textures.push(TextureDesc { source, srgb, label });
        let i = model.textures.len() - 1;
        self.made.insert((image.index(), use_), i);
        Ok(i)
    }
}

fn material(model: &mut GltfModel, m: &gltf::Material, images: &mut Images) -> Result<GltfMaps, String> {
    let name = m.name().map_or_else(|| format!("material {}", m.index().unwrap_or(0)), str::to_string);
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, a] = pbr.base_color_factor();
    let alpha_mode = match m.alpha_mode() {
        gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
        gltf::material::AlphaMode::Mask => AlphaMode::Mask { cutoff: m.alpha_cutoff().unwrap_or(0.5) },
        gltf::material::AlphaMode::Blend => AlphaMode::Blend,
    };
    let emissive = Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0);
    let occlusion = m.occlusion_texture();
    let mut uses: Vec<(gltf::Texture, u32, Use, Option<Mat3>)> = Vec::new();
    let transform =
        |t: Option<gltf::texture::TextureTransform>| t.map(|t| uv_transform(t.offset(), t.rotation(), t.scale()));
    if let Some(i) = pbr.base_color_texture() {
        uses.push((i.texture(), i.tex_coord(), Use::Albedo, transform(i.texture_transform())));
    }
    if let Some(i) = pbr.metallic_roughness_texture() {
        let t = transform(i.texture_transform());
        uses.push((i.texture(), i.tex_coord(), Use::Roughness, t));
        uses.push((i.texture(), i.tex_coord(), Use::Metallic, t));
    }
    if let Some(i) = m.normal_texture() {
        uses.push((i.texture(), i.tex_coord(), Use::Normal, None));
    }
    if let Some(i) = &occlusion {
        uses.push((i.texture(), i.tex_coord(), Use::Occlusion, None));
    }
    if let Some(i) = m.emissive_texture() {
        uses.push((i.texture(), i.tex_coord(), Use::Emissive, transform(i.texture_transform())));
    }
    let uv_transform = uses.iter().find_map(|u| u.3);
    model.materials.push(Material {
        name: name.clone(),
        albedo: Vec3::new(r, g, b),
        roughness: pbr.roughness_factor(),
        metallic: pbr.metallic_factor(),
        emissive,
        opacity: a.clamp(0.0, 1.0),
        alpha_mode,
        occlusion_strength: occlusion.as_ref().map_or(1.0, |o| o.strength().clamp(0.0, 1.0)),
        uv_transform,
        ..Material::default()
    });
    let mut maps = GltfMaps::default();
    for (tex, set, use_, t) in uses {
        if set != 0 {
            model.warnings.push(format!("{name}: its {use_:?} texture uses UV set {set}; glfx reads set 0"));
        }
        if t.is_some() && t != uv_transform {
            model.warnings.push(format!(
                "{name}: its {use_:?} texture has its own texture transform; glfx applies the material's first"
            ));
        }
        let i = images.texture(model, tex.source(), use_, format!("{name}/{use_:?}"))?;
        let slot = match use_ {
            Use::Albedo => &mut maps.albedo,
            Use::Roughness => &mut maps.roughness,
            Use::Metallic => &mut maps.metallic,
            Use::Normal => &mut maps.normal,
            Use::Emissive => &mut maps.emissive,
            Use::Occlusion => &mut maps.occlusion,
        };
        *slot = Some(i);
    }
    Ok(maps)
}

/// `KHR_texture_transform`'s matrix `T · R · S`: `uv' = M (u, v, 1)`, the rotation
/// counter-clockwise in UV space as the extension defines it.
pub fn uv_transform(offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> Mat3 {
    let [ox, oy] = offset;
    let [sx, sy] = scale;
    let (s, c) = rotation.sin_cos();
    let translation = Mat3::from_cols(Vec3::X, Vec3::Y, Vec3::new(ox, oy, 1.0));
    let rotation = Mat3::from_cols(Vec3::new(c, -s, 0.0), Vec3::new(s, c, 0.0), Vec3::Z);
    let scale = Mat3::from_diagonal(Vec3::new(sx, sy, 1.0));
    translation * rotation * scale
}

/// Adds `node`'s meshes and its children's, under `parent`. A node reached twice (`seen`) is
/// an error: glTF's nodes form a tree, and a cycle or a shared child would repeat it (without
/// end, or exponentially).
fn visit(
    model: &mut GltfModel,
    node: &gltf::Node,
    parent: Mat4,
    buffers: &[Vec<u8>],
    path: &Path,
    seen: &mut [bool],
) -> Result<(), String> {
    if std::mem::replace(&mut seen[node.index()], true) {
        return Err(format!("node {} is reached twice: the node hierarchy is not a tree", node.index()));
    }
    let local = Mat4::from_cols_array_2d(&node.transform().matrix());
    let world = parent * local;
    if !world.is_finite() {
        return Err(format!("node {} has a non-finite transform", node.index()));
    }
    if let Some(mesh) = node.mesh() {
        for p in mesh.primitives() {
            if p.mode() != gltf::mesh::Mode::Triangles {
                model.warnings.push(format!(
                    "{}: mesh {} has a {:?} primitive; only triangles are drawn",
                    path.display(),
                    mesh.index(),
                    p.mode()
                ));
                continue;
            }
            let data = primitive(&p, buffers, &world).map_err(|e| format!("mesh {}: {e}", mesh.index()))?;
            let name = mesh.name().map_or_else(|| format!("mesh {}", mesh.index()), str::to_string);
            model.meshes.push(ObjMesh { name, data, material: p.material().index() });
        }
    }
    if let Some(light) = node.light() {
        lights::add(model, &light, &world, path);
    }
    for child in node.children() {
        visit(model, &child, world, buffers, path, seen)?;
    }
    Ok(())
}

/// One triangle primitive in world space (`world` applied; its winding kept front-facing).
fn primitive(p: &gltf::Primitive, buffers: &[Vec<u8>], world: &Mat4) -> Result<MeshData, String> {
    checks::primitive_types(p)?;
    let reader = p.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let positions: Vec<Vec3> = reader.read_positions().ok_or("a primitive has no POSITION")?.map(Vec3::from).collect();
    let n = positions.len();
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..n as u32).collect(),
    };
    if !indices.len().is_multiple_of(3) || indices.iter().any(|&i| i as usize >= n) {
        return Err(format!("{} indices for {n} vertices: not whole triangles, or past the vertices", indices.len()));
    }
    let mut m = MeshData { positions, indices, ..MeshData::default() };
    if let Some(uv) = reader.read_tex_coords(0) {
        m.uvs = uv.into_f32().map(Vec2::from).collect();
    }
    let normals: Option<Vec<Vec3>> = reader.read_normals().map(|i| i.map(Vec3::from).collect());
    let tangents: Option<Vec<Vec4>> = reader.read_tangents().map(|i| i.map(Vec4::from).collect());
    let normal_matrix = Mat3::from_mat4(*world).inverse().transpose();
    let flip = Mat3::from_mat4(*world).determinant() < 0.0;
    m.positions.iter_mut().for_each(|p| *p = world.transform_point3(*p));
    if !m.positions.iter().all(|p| p.is_finite()) {
        return Err(
            "a vertex is not finite in world space (a non-finite position, or a transform past f32's range)".into()
        );
    }
    match normals {
        Some(ns) if ns.len() == n => m.normals = ns.iter().map(|v| (normal_matrix * *v).normalize_or_zero()).collect(),
        _ => m.compute_smooth_normals(),
    }
    if flip {
        m.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    }
    let has_uvs = m.uvs.len() == n;
    if !has_uvs {
        m.uvs = vec![Vec2::ZERO; n];
    }
    match tangents {
        Some(ts) if ts.len() == n && !flip => {
            m.tangents =
                ts.iter().map(|t| (Mat3::from_mat4(*world) * t.truncate()).normalize_or_zero().extend(t.w)).collect()
        }
        // glTF 2.0: without TANGENT, clients should compute MikkTSpace (what normal maps are baked in).
        _ if has_uvs => m.tangents = mikktspace_tangents(&m.positions, &m.normals, &m.uvs, &m.indices),
        _ => m.compute_tangents(),
    }
    m.validate().map_err(|e| e.to_string())?;
    Ok(m)
}
