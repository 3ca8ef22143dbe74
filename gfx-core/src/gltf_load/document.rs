//! The glTF document's own checks, before any of the `gltf` crate's accessors touch it: every
//! index the loader follows is in range and every enumerated field it reads is valid. The
//! crate indexes its arrays unchecked (in its validation too: found by the gltf_scene fuzz
//! target), so the file is parsed without the crate's validation and checked here instead.

use gltf::json::validation::Checked;
use gltf::json::{Index, Root};

/// `index` into an array of `len` named `what`, for an error naming `whose`.
fn within<T>(index: Index<T>, len: usize, what: &str, whose: &str) -> Result<(), String> {
    if index.value() < len {
        Ok(())
    } else {
        Err(format!("{whose} refers to {what} {}, but there are {len}", index.value()))
    }
}

fn valid<T>(c: &Checked<T>, whose: &str, field: &str) -> Result<(), String> {
    match c {
        Checked::Valid(_) => Ok(()),
        Checked::Invalid => Err(format!("{whose} has an invalid {field}")),
    }
}

/// Checks the references and enumerations of `root` that the loader reads.
pub(super) fn check(root: &Root) -> Result<(), String> {
    for (i, v) in root.buffer_views.iter().enumerate() {
        within(v.buffer, root.buffers.len(), "buffer", &format!("buffer view {i}"))?;
    }
    for (i, a) in root.accessors.iter().enumerate() {
        let whose = format!("accessor {i}");
        if let Some(v) = a.buffer_view {
            within(v, root.buffer_views.len(), "buffer view", &whose)?;
        }
        valid(&a.component_type, &whose, "componentType")?;
        valid(&a.type_, &whose, "type")?;
    }
    for (i, img) in root.images.iter().enumerate() {
        if let Some(v) = img.buffer_view {
            within(v, root.buffer_views.len(), "buffer view", &format!("image {i}"))?;
        }
    }
    for (i, t) in root.textures.iter().enumerate() {
        within(t.source, root.images.len(), "image", &format!("texture {i}"))?;
    }
    for (i, m) in root.materials.iter().enumerate() {
        let whose = format!("material {i}");
        valid(&m.alpha_mode, &whose, "alphaMode")?;
        let pbr = &m.pbr_metallic_roughness;
        let textures = [
            pbr.base_color_texture.as_ref().map(|t| t.index),
            pbr.metallic_roughness_texture.as_ref().map(|t| t.index),
            m.normal_texture.as_ref().map(|t| t.index),
            m.occlusion_texture.as_ref().map(|t| t.index),
            m.emissive_texture.as_ref().map(|t| t.index),
        ];
        for t in textures.into_iter().flatten() {
            within(t, root.textures.len(), "texture", &whose)?;
        }
    }
    for (i, mesh) in root.meshes.iter().enumerate() {
        for (k, p) in mesh.primitives.iter().enumerate() {
            let whose = format!("mesh {i} primitive {k}");
            valid(&p.mode, &whose, "mode")?;
            for a in p.attributes.values().copied().chain(p.indices) {
                within(a, root.accessors.len(), "accessor", &whose)?;
            }
            if let Some(m) = p.material {
                within(m, root.materials.len(), "material", &whose)?;
            }
        }
    }
    let lights = root.extensions.as_ref().and_then(|e| e.khr_lights_punctual.as_ref()).map_or(&[][..], |k| &k.lights);
    for (i, l) in lights.iter().enumerate() {
        use gltf::json::extensions::scene::khr_lights_punctual::Type;
        let whose = format!("KHR_lights_punctual light {i}");
        valid(&l.type_, &whose, "type")?;
        if matches!(l.type_, Checked::Valid(Type::Spot)) && l.spot.is_none() {
            return Err(format!("{whose} is a spot without its \"spot\" cone"));
        }
    }
    for (i, node) in root.nodes.iter().enumerate() {
        let whose = format!("node {i}");
        if let Some(m) = node.mesh {
            within(m, root.meshes.len(), "mesh", &whose)?;
        }
        if let Some(l) = node.extensions.as_ref().and_then(|e| e.khr_lights_punctual.as_ref()) {
            within(l.light, lights.len(), "KHR_lights_punctual light", &whose)?;
        }
        for &c in node.children.iter().flatten() {
            within(c, root.nodes.len(), "node", &whose)?;
        }
    }
    for (i, s) in root.scenes.iter().enumerate() {
        for &node in &s.nodes {
            within(node, root.nodes.len(), "node", &format!("scene {i}"))?;
        }
    }
    if let Some(s) = root.scene {
        within(s, root.scenes.len(), "scene", "the file's default scene")?;
    }
    Ok(())
}
