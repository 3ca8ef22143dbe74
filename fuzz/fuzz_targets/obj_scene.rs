//! OBJ and MTL text through to a validated scene: parsing (tobj behind our validation),
//! normals, tangents, the viewer's framing and `Scene::validate`. The bytes up to the first NUL
//! are the OBJ file, the rest is every material library it names.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let (obj, mtl) = text.split_once('\0').unwrap_or((&text, ""));
    let mtl = mtl.to_string();
    let read_mtl = move |_: &Path| Ok(mtl.clone());
    let path = Path::new("fuzz/model.obj");
    let Ok(model) = glfx_core::parse_obj(path, obj, &read_mtl) else {
        return;
    };
    for m in &model.meshes {
        m.data.validate().expect("a loaded mesh is valid");
        assert!(m.data.normals.iter().all(|n| n.is_finite()), "normals are finite");
        assert!(m.data.tangents.iter().all(|t| t.is_finite()), "tangents are finite");
    }
    if let Ok(scene) = glfx_core::viewer::model_scene(model, path, 16.0 / 9.0) {
        scene.validate().expect("a framed scene is valid");
        assert!(scene.camera.view_projection().is_finite());
    }
});
