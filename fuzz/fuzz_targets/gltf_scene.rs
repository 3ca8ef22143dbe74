//! glTF bytes (JSON or GLB) through to a validated scene: the `gltf` crate's parse behind our
//! checks of every buffer, view and accessor range, the meshes in world space, the material
//! maps, the viewer's framing and `Scene::validate`. A panic inside a dependency counts.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz/model.glb");
    let Ok(model) = glfx_core::gltf_load::parse_gltf(data, path) else {
        return;
    };
    for m in &model.meshes {
        m.data.validate().expect("a loaded mesh is valid");
        assert!(m.data.positions.iter().all(|p| p.is_finite()), "positions are finite");
        assert!(m.data.normals.iter().all(|n| n.is_finite()), "normals are finite");
        assert!(m.data.tangents.iter().all(|t| t.is_finite()), "tangents are finite");
    }
    if let Ok(scene) = glfx_core::viewer::gltf_scene(model, path, 16.0 / 9.0) {
        scene.validate().expect("a framed scene is valid");
        assert!(scene.camera.view_projection().is_finite());
    }
});
