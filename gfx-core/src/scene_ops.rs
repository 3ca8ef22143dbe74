//! [`Scene`] construction, queries and validation.

use crate::aabb::Aabb;
use crate::error::CoreError;
use crate::mesh::MeshData;
use crate::obj::ObjModel;
use crate::scene::{DrawItem, Material, MaterialId, MeshId, Scene, SceneStats, TextureDesc, TextureId, TextureSource};
use glam::Mat4;
use std::collections::HashMap;
use std::path::PathBuf;

fn id32(len: usize) -> u32 {
    u32::try_from(len).unwrap_or(u32::MAX)
}

impl Scene {
    /// An empty scene viewed by `camera`, with a dim ambient term (0.03).
    pub fn new(camera: crate::camera::Camera) -> Scene {
        Scene { camera, ambient: glam::Vec3::splat(0.03), ..Default::default() }
    }

    /// Adds a mesh and returns its handle.
    pub fn add_mesh(&mut self, mesh: MeshData) -> MeshId {
        self.meshes.push(mesh);
        MeshId(id32(self.meshes.len() - 1))
    }

    /// Adds a mesh with its levels of detail (finest first, errors growing; at least one) and
    /// returns the handle of its full-detail level.
    pub fn add_mesh_with_lods(&mut self, mut levels: Vec<crate::lod::LodLevel>) -> MeshId {
        assert!(!levels.is_empty(), "a mesh has at least one level");
        let full = levels.remove(0);
        let id = self.add_mesh(full.mesh);
        if !levels.is_empty() {
            self.lods.push(crate::scene::MeshLods { mesh: id, base_error: full.error, coarser: levels });
        }
        id
    }

    /// The errors of `mesh`'s levels, finest (the full mesh) first: `[0.0]` without levels.
    pub fn lod_errors(&self, mesh: MeshId) -> Vec<f32> {
        match self.lods.iter().find(|l| l.mesh == mesh) {
            Some(l) => std::iter::once(l.base_error).chain(l.coarser.iter().map(|c| c.error)).collect(),
            None => vec![0.0],
        }
    }

    /// Adds a material and returns its handle.
    pub fn add_material(&mut self, material: Material) -> MaterialId {
        self.materials.push(material);
        MaterialId(id32(self.materials.len() - 1))
    }

    /// Adds a texture and returns its handle.
    pub fn add_texture(&mut self, texture: TextureDesc) -> TextureId {
        self.textures.push(texture);
        TextureId(id32(self.textures.len() - 1))
    }

    /// Adds a draw item and returns its index in [`Scene::items`].
    pub fn add_item(&mut self, item: DrawItem) -> usize {
        self.items.push(item);
        self.items.len() - 1
    }

    /// Shorthand for [`Scene::add_item`] from its parts.
    pub fn add_draw(&mut self, mesh: MeshId, material: MaterialId, transform: Mat4) -> usize {
        self.add_item(DrawItem { mesh, material, transform })
    }

    /// The mesh of `id`, if it exists.
    pub fn mesh(&self, id: MeshId) -> Option<&MeshData> {
        self.meshes.get(id.0 as usize)
    }

    /// The material of `id`, if it exists.
    pub fn material(&self, id: MaterialId) -> Option<&Material> {
        self.materials.get(id.0 as usize)
    }

    /// The texture of `id`, if it exists.
    pub fn texture(&self, id: TextureId) -> Option<&TextureDesc> {
        self.textures.get(id.0 as usize)
    }

    /// Adds every mesh of an OBJ model as a draw item at the identity
    /// transform. See [`Scene::add_obj_with_transform`].
    pub fn add_obj(&mut self, model: ObjModel) -> Vec<usize> {
        self.add_obj_with_transform(model, Mat4::IDENTITY)
    }

    /// Adds an OBJ model: registers its texture files (albedo as sRGB, the
    /// rest linear; the same file is registered once), its materials, its
    /// meshes, and one draw item per mesh at `transform`. Meshes without a
    /// material get one shared [`Material::default`]. Returns the indices of
    /// the new items in [`Scene::items`].
    pub fn add_obj_with_transform(&mut self, model: ObjModel, transform: Mat4) -> Vec<usize> {
        let mut cache: HashMap<(PathBuf, bool), TextureId> = HashMap::new();
        let mut material_ids = Vec::with_capacity(model.materials.len());
        for (i, mut material) in model.materials.into_iter().enumerate() {
            let paths = model.material_paths.get(i).cloned().unwrap_or_default();
            let mut tex = |path: Option<PathBuf>, srgb: bool, what: &str| {
                let path = path?;
                let label = format!("{}/{what}", material.name);
                Some(*cache.entry((path.clone(), srgb)).or_insert_with(|| {
                    self.add_texture(TextureDesc { source: TextureSource::File(path), srgb, label })
                }))
            };
            material.albedo_map = tex(paths.albedo, true, "albedo").or(material.albedo_map);
            material.roughness_map = tex(paths.roughness, false, "roughness").or(material.roughness_map);
            material.metallic_map = tex(paths.metallic, false, "metallic").or(material.metallic_map);
            material.normal_map = tex(paths.normal, false, "normal").or(material.normal_map);
            material_ids.push(self.add_material(material));
        }
        self.add_meshes(model.meshes, &material_ids, transform)
    }

    /// Adds each mesh with its material (one shared [`Material::default`] for those without)
    /// and a draw item at `transform`; the new items' indices.
    fn add_meshes(&mut self, meshes: Vec<crate::ObjMesh>, material_ids: &[MaterialId], transform: Mat4) -> Vec<usize> {
        let mut fallback = None;
        let mut items = Vec::with_capacity(meshes.len());
        for mesh in meshes {
            let material = match mesh.material.and_then(|m| material_ids.get(m).copied()) {
                Some(id) => id,
                None => *fallback.get_or_insert_with(|| self.add_material(Material::default())),
            };
            let mesh_id = self.add_mesh(mesh.data);
            items.push(self.add_draw(mesh_id, material, transform));
        }
        items
    }

    /// Adds a glTF model: its decoded textures, its materials with their maps, its (world-space)
    /// meshes, one draw item each at the identity, and its `KHR_lights_punctual` lights (point
    /// and spot lights added, the first directional light the sun). Meshes without a material
    /// get one shared [`Material::default`]. Returns the indices of the new items in
    /// [`Scene::items`].
    pub fn add_gltf(&mut self, model: crate::GltfModel) -> Vec<usize> {
        let textures: Vec<TextureId> = model.textures.into_iter().map(|t| self.add_texture(t)).collect();
        let id = |i: Option<usize>| i.and_then(|i| textures.get(i).copied());
        let mut material_ids = Vec::with_capacity(model.materials.len());
        for (i, mut material) in model.materials.into_iter().enumerate() {
            let maps = model.material_textures.get(i).copied().unwrap_or_default();
            material.albedo_map = id(maps.albedo);
            material.roughness_map = id(maps.roughness);
            material.metallic_map = id(maps.metallic);
            material.normal_map = id(maps.normal);
            material.emissive_map = id(maps.emissive);
            material.occlusion_map = id(maps.occlusion);
            material_ids.push(self.add_material(material));
        }
        self.point_lights.extend(model.point_lights);
        self.spot_lights.extend(model.spot_lights);
        if let Some(&sun) = model.suns.first() {
            self.sun = Some(sun);
        }
        self.add_meshes(model.meshes, &material_ids, Mat4::IDENTITY)
    }

    /// World-space box of every item (empty if there are none; items with a
    /// missing mesh are skipped).
    pub fn bounds(&self) -> Aabb {
        self.items.iter().fold(Aabb::empty(), |acc, item| match self.mesh(item.mesh) {
            Some(m) => acc.union(&m.aabb().transformed(&item.transform)),
            None => acc,
        })
    }

    /// Counts for a debug overlay.
    pub fn stats(&self) -> SceneStats {
        SceneStats {
            items: self.items.len(),
            triangles: self.items.iter().filter_map(|i| self.mesh(i.mesh)).map(MeshData::triangle_count).sum(),
            meshes: self.meshes.len(),
            materials: self.materials.len(),
            textures: self.textures.len(),
            point_lights: self.point_lights.len(),
            spot_lights: self.spot_lights.len(),
        }
    }

    /// Checks that every handle is in range, every mesh is valid, every
    /// RGBA8 texture has `width * height * 4` bytes, and transforms are finite.
    pub fn validate(&self) -> Result<(), CoreError> {
        for (i, mesh) in self.meshes.iter().enumerate() {
            mesh.validate().map_err(|e| CoreError::scene(format!("mesh {i}: {e}")))?;
        }
        for l in &self.lods {
            if self.mesh(l.mesh).is_none() {
                return Err(CoreError::scene(format!(
                    "levels of detail for mesh {} of {}",
                    l.mesh.0,
                    self.meshes.len()
                )));
            }
            for (j, c) in l.coarser.iter().enumerate() {
                c.mesh.validate().map_err(|e| CoreError::scene(format!("mesh {} level {}: {e}", l.mesh.0, j + 1)))?;
                if !(c.error >= 0.0 && c.error.is_finite()) {
                    return Err(CoreError::scene(format!("mesh {} level {} error is {}", l.mesh.0, j + 1, c.error)));
                }
            }
        }
        for (i, t) in self.textures.iter().enumerate() {
            if let TextureSource::Rgba8 { width, height, pixels } = &t.source {
                let need = *width as u64 * *height as u64 * 4;
                if pixels.len() as u64 != need || need == 0 {
                    return Err(CoreError::scene(format!(
                        "texture {i} '{}' is {width}x{height} but has {} bytes (need {need})",
                        t.label,
                        pixels.len()
                    )));
                }
            }
        }
        for (i, m) in self.materials.iter().enumerate() {
            for (what, map) in [
                ("albedo", m.albedo_map),
                ("roughness", m.roughness_map),
                ("metallic", m.metallic_map),
                ("normal", m.normal_map),
                ("emissive", m.emissive_map),
                ("occlusion", m.occlusion_map),
            ] {
                if let Some(id) = map.filter(|id| self.texture(*id).is_none()) {
                    return Err(CoreError::scene(format!(
                        "material {i} '{}' {what} map is texture {} but there are {} textures",
                        m.name,
                        id.0,
                        self.textures.len()
                    )));
                }
            }
        }
        self.validate_materials()?;
        self.validate_items()
    }

    /// Every material's scalars finite and in range.
    fn validate_materials(&self) -> Result<(), CoreError> {
        for (i, m) in self.materials.iter().enumerate() {
            let cutoff = match m.alpha_mode {
                crate::scene::AlphaMode::Mask { cutoff } => cutoff,
                _ => 0.5,
            };
            let in_unit = |x: f32| (0.0..=1.0).contains(&x);
            let bad = if !in_unit(m.opacity) {
                Some(format!("opacity {}", m.opacity))
            } else if !in_unit(m.occlusion_strength) {
                Some(format!("occlusion strength {}", m.occlusion_strength))
            } else if !cutoff.is_finite() {
                Some(format!("alpha cutoff {cutoff}"))
            } else if m.uv_transform.is_some_and(|t| !t.is_finite()) {
                Some("a non-finite texture transform".into())
            } else {
                None
            };
            if let Some(b) = bad {
                return Err(CoreError::scene(format!(
                    "material {i} '{}' has {b} (opacity and strength are 0..=1)",
                    m.name
                )));
            }
        }
        Ok(())
    }

    fn validate_items(&self) -> Result<(), CoreError> {
        for (i, item) in self.items.iter().enumerate() {
            if self.mesh(item.mesh).is_none() {
                return Err(CoreError::scene(format!(
                    "item {i} uses mesh {} but there are {} meshes",
                    item.mesh.0,
                    self.meshes.len()
                )));
            }
            if self.material(item.material).is_none() {
                return Err(CoreError::scene(format!(
                    "item {i} uses material {} but there are {} materials",
                    item.material.0,
                    self.materials.len()
                )));
            }
            if !item.transform.is_finite() {
                return Err(CoreError::scene(format!("item {i} has a non-finite transform")));
            }
        }
        Ok(())
    }
}
