//! Wavefront OBJ/MTL loading (through `tobj`).
//!
//! Faces are triangulated and attributes re-indexed to a single index
//! buffer. Meshes without normals get smooth normals; every mesh gets
//! tangents. MTL keys: `Kd` albedo, `map_Kd` albedo map, `Ke` emissive, and
//! the PBR extension `Pr`/`map_Pr` (roughness), `Pm`/`map_Pm` (metallic),
//! `norm`/`map_Bump`/`bump` (normal map). Texture paths are resolved
//! relative to the MTL file's folder; leading options (`-bm 0.5 file.png`)
//! are skipped. A missing or unreadable MTL file is a warning on stderr and
//! its materials fall back to [`Material::default`].

use crate::error::CoreError;
use crate::mesh::MeshData;
use crate::obj_scan::{find_bad_line, find_bad_mtl_line};
use crate::scene::{Material, MaterialPaths};
use crate::tangents::unit_or;
use glam::{Vec2, Vec3};
use std::cell::RefCell;
use std::io::Cursor;
use std::path::{Path, PathBuf};

/// One mesh (an `o`/`g` group with one material) of an OBJ file.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjMesh {
    /// The object or group name.
    pub name: String,
    /// Geometry with normals, UVs (empty if the file has none) and tangents.
    pub data: MeshData,
    /// Index into [`ObjModel::materials`], if the mesh uses a known material.
    pub material: Option<usize>,
}

/// Everything loaded from one OBJ file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjModel {
    /// The meshes in file order.
    pub meshes: Vec<ObjMesh>,
    /// Materials from the MTL file(s); their texture handles are `None` (the
    /// maps are paths, in `material_paths`, until [`crate::Scene::add_obj`]
    /// registers them).
    pub materials: Vec<Material>,
    /// Texture paths of each material, parallel to `materials`.
    pub material_paths: Vec<MaterialPaths>,
}

/// The largest OBJ or MTL file read (1 GiB): a bigger one, or a device such as `/dev/zero`
/// that never ends, is an error instead of an exhausted memory.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Reads a regular file of at most `limit` bytes; the message names `what` and the cause.
pub(crate) fn read_bytes(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, String> {
    use std::io::Read as _;
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read {what}: {e}"))?;
    if !meta.is_file() {
        return Err(format!("cannot read {what}: not a regular file"));
    }
    let mut bytes = Vec::new();
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read {what}: {e}"))?;
    file.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("cannot read {what}: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!("{what} is larger than {limit} bytes"));
    }
    Ok(bytes)
}

/// Reads a regular file of at most [`MAX_FILE_BYTES`] as UTF-8 text.
pub(crate) fn read_text(path: &Path, what: &str) -> Result<String, String> {
    let bytes = read_bytes(path, MAX_FILE_BYTES, what)?;
    String::from_utf8(bytes).map_err(|e| format!("{what} is not UTF-8 text ({e})"))
}

/// Loads an OBJ file and the MTL files it names.
///
/// Errors name the file and, for a parse error, the first bad line found
/// by a scan of the file (`CoreError::Obj`). A file without faces or without vertices is an
/// error too: there would be nothing to draw or frame.
pub fn load_obj(path: &Path) -> Result<ObjModel, CoreError> {
    let text = read_text(path, "OBJ file").map_err(|m| CoreError::obj(path, None, m))?;
    parse_obj(path, &text, &|mtl: &Path| read_text(mtl, "material library"))
}

/// Parses OBJ `text` (named `path` in errors; MTL paths are relative to its folder), reading
/// each material library through `read_mtl`. Pure when `read_mtl` is: the fuzz target's entry.
pub fn parse_obj(
    path: &Path,
    text: &str,
    read_mtl: &dyn Fn(&Path) -> Result<String, String>,
) -> Result<ObjModel, CoreError> {
    // Validate first: tobj accepts some bad statements silently (`f 1 2` becomes a degenerate
    // triangle) and its errors do not say where.
    if let Some((line, detail)) = find_bad_line(text) {
        return Err(CoreError::obj(path, Some(line), detail));
    }
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let obj_dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
    // The folder of each loaded material, in tobj's merge order.
    let material_dirs: RefCell<Vec<PathBuf>> = RefCell::new(Vec::new());
    let loader = |mtl: &Path| {
        let full = obj_dir.join(mtl);
        let loaded = read_mtl(&full).and_then(|text| match find_bad_mtl_line(&text) {
            // Validated first: tobj panics on some bad lines (see `find_bad_mtl_line`).
            Some((line, detail)) => Err(format!("line {line}: {detail}")),
            None => tobj::load_mtl_buf(&mut Cursor::new(text.as_bytes())).map_err(|e| e.to_string()),
        });
        match loaded {
            Ok((mats, names)) => {
                let dir = full.parent().unwrap_or(Path::new("")).to_path_buf();
                material_dirs.borrow_mut().extend(std::iter::repeat_n(dir, mats.len()));
                Ok((mats, names))
            }
            Err(e) => {
                eprintln!(
                    "warning: {}: material library {} could not be loaded ({e}); using default materials",
                    path.display(),
                    full.display()
                );
                Err(tobj::LoadError::OpenFileFailed)
            }
        }
    };
    let (models, materials) = tobj::load_obj_buf(&mut Cursor::new(text.as_bytes()), &options, loader)
        .map_err(|e| parse_error(path, text, e))?;
    let materials = materials.unwrap_or_default();
    let dirs = material_dirs.into_inner();
    let mut model = ObjModel::default();
    for (i, m) in materials.iter().enumerate() {
        let dir = dirs.get(i).map(PathBuf::as_path).unwrap_or(&obj_dir);
        let (material, paths) = convert_material(m, dir);
        model.materials.push(material);
        model.material_paths.push(paths);
    }
    for m in models {
        let material = m.mesh.material_id.filter(|&id| id < model.materials.len());
        let data =
            convert_mesh(&m.mesh).map_err(|msg| CoreError::obj(path, None, format!("mesh '{}': {msg}", m.name)))?;
        model.meshes.push(ObjMesh { name: m.name, data, material });
    }
    check_drawable(path, text, &model)?;
    Ok(model)
}

/// A model with no triangles has nothing to draw and an empty box to frame.
fn check_drawable(path: &Path, text: &str, model: &ObjModel) -> Result<(), CoreError> {
    if model.meshes.iter().any(|m| m.data.triangle_count() > 0) {
        return Ok(());
    }
    let (v, f) = count_statements(text);
    let message = match (v, f) {
        (0, _) => "no vertices ('v' lines): nothing to draw".to_string(),
        (v, 0) => format!("no faces ('f' lines) among {v} vertices: nothing to draw"),
        (v, f) => format!("no triangles from {f} faces and {v} vertices: nothing to draw"),
    };
    Err(CoreError::obj(path, None, message))
}

/// `v` and `f` statements in `text`.
fn count_statements(text: &str) -> (usize, usize) {
    let mut counts = (0, 0);
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => counts.0 += 1,
            Some("f") => counts.1 += 1,
            _ => {}
        }
    }
    counts
}

fn parse_error(path: &Path, text: &str, e: tobj::LoadError) -> CoreError {
    match find_bad_line(text) {
        Some((line, detail)) => CoreError::obj(path, Some(line), format!("{e}: {detail}")),
        None => CoreError::obj(path, None, e.to_string()),
    }
}

fn convert_mesh(mesh: &tobj::Mesh) -> Result<MeshData, String> {
    let positions: Vec<Vec3> = mesh.positions.chunks_exact(3).map(Vec3::from_slice).collect();
    let n = positions.len();
    let mut data = MeshData { positions, indices: mesh.indices.clone(), ..Default::default() };
    if mesh.texcoords.len() == n * 2 {
        data.uvs = mesh.texcoords.chunks_exact(2).map(Vec2::from_slice).collect();
    }
    data.validate().map_err(|e| e.to_string())?;
    data.compute_smooth_normals();
    if mesh.normals.len() == n * 3 {
        // Keep the file's normals; replace zero or invalid ones by the smooth normal.
        let smooth = std::mem::take(&mut data.normals);
        data.normals = mesh.normals.chunks_exact(3).zip(smooth).map(|(v, s)| unit_or(Vec3::from_slice(v), s)).collect();
    }
    data.compute_tangents();
    Ok(data)
}

/// A texture statement's file name: the value without leading `-option args`.
fn texture_path(value: &str, dir: &Path) -> Option<PathBuf> {
    let value = value.trim();
    let file = if value.starts_with('-') { value.split_whitespace().last()? } else { value };
    (!file.is_empty()).then(|| dir.join(file))
}

fn scalar(m: &tobj::Material, key: &str) -> Option<f32> {
    let v = m.unknown_param.get(key)?.split_whitespace().next()?.parse::<f32>().ok()?;
    v.is_finite().then_some(v)
}

fn convert_material(m: &tobj::Material, dir: &Path) -> (Material, MaterialPaths) {
    let d = Material::default();
    let finite3 = |v: Option<[f32; 3]>| v.map(Vec3::from).filter(|v| v.is_finite());
    let material = Material {
        name: m.name.clone(),
        albedo: finite3(m.diffuse).unwrap_or(d.albedo),
        roughness: scalar(m, "Pr").unwrap_or(d.roughness).clamp(0.0, 1.0),
        metallic: scalar(m, "Pm").unwrap_or(d.metallic).clamp(0.0, 1.0),
        emissive: finite3(m.emissive).unwrap_or(d.emissive),
        ..d
    };
    let param = |key: &str| m.unknown_param.get(key).and_then(|v| texture_path(v, dir));
    let paths = MaterialPaths {
        albedo: m.diffuse_texture.as_deref().and_then(|v| texture_path(v, dir)),
        roughness: param("map_Pr"),
        metallic: param("map_Pm"),
        normal: param("norm").or_else(|| m.normal_texture.as_deref().and_then(|v| texture_path(v, dir))),
    };
    (material, paths)
}
