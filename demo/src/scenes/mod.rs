//! The demo's scenes: `default` (the thesis's showcase), `spheres` (the fixed benchmark scene),
//! `cube` (the minimal lit cube) and `--model PATH.obj`.

use std::path::{Path, PathBuf};

use anyhow::Result;
use glam::{Mat4, Quat, Vec3};
use glfx::cli::{Args, SceneName};
use glfx_core::texgen::TextureSet;
use glfx_core::viewer::{textured_material, TEXTURE_SIZE};
use glfx_core::{primitives, Camera, Material, MaterialId, PointLight, Scene, Sun};

/// `--scene lights` (`glfx_core::viewer::lights`, where the tests build it too).
pub use glfx_core::viewer::{lights, lights_with};

/// Where [`assets_dir`] found the assets.
#[derive(Clone, Debug)]
pub struct Assets {
    /// The folder (it holds `models/`).
    pub dir: PathBuf,
    /// Which of the places it was: "next to the executable", "in the source tree" or "GLFX_ASSETS".
    pub found: &'static str,
}

/// The folder with the committed assets. Searched in this order, the first that holds `models/`
/// wins:
/// 1. `assets/` next to the executable (an unpacked release: `glfx`, `glfx.exe` beside `assets/`);
/// 2. the source tree's `assets/` (a path fixed at build time: a binary run from its checkout);
/// 3. `$GLFX_ASSETS`.
///
/// The error names every place searched.
pub fn assets_dir() -> Result<Assets> {
    let mut candidates: Vec<(&'static str, Option<PathBuf>)> = Vec::new();
    let exe = std::env::current_exe().ok().and_then(|e| e.parent().map(|d| d.join("assets")));
    candidates.push(("next to the executable", exe));
    candidates.push(("in the source tree", Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets"))));
    candidates.push(("GLFX_ASSETS", std::env::var_os("GLFX_ASSETS").map(PathBuf::from)));
    let mut searched = Vec::new();
    for (found, dir) in candidates {
        match dir {
            Some(dir) if dir.join("models").is_dir() => return Ok(Assets { dir, found }),
            Some(dir) => searched.push(format!("{} ({found})", dir.display())),
            None if found == "GLFX_ASSETS" => searched.push("$GLFX_ASSETS (not set)".into()),
            None => searched.push(format!("({found}: unknown)")),
        }
    }
    anyhow::bail!("no assets folder (one holding models/) found; searched: {}", searched.join(", "))
}

fn camera(position: Vec3, target: Vec3, aspect: f32) -> Camera {
    Camera::looking_at(position, target, 60f32.to_radians(), aspect, 0.1, 100.0)
}

fn scalar_material(scene: &mut Scene, name: &str, albedo: Vec3, roughness: f32, metallic: f32) -> MaterialId {
    scene.add_material(Material { name: name.into(), albedo, roughness, metallic, ..Material::default() })
}

fn trs(t: Vec3, r: Quat, s: Vec3) -> Mat4 {
    Mat4::from_scale_rotation_translation(s, r, t)
}

/// The benchmark scene (`glfx_core::viewer::spheres`, where the tests build it too).
pub fn spheres(aspect: f32) -> Scene {
    glfx_core::viewer::spheres(aspect)
}

/// A single lit cube (rotated by the demo each tick).
pub fn cube(aspect: f32) -> Scene {
    let mut s = Scene::new(camera(Vec3::new(2.2, 1.8, 3.0), Vec3::ZERO, aspect));
    let mesh = s.add_mesh(primitives::cube(1.0));
    let m = scalar_material(&mut s, "cube", Vec3::new(0.9, 0.35, 0.1), 0.35, 0.0);
    s.add_draw(mesh, m, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(-0.4, -1.0, -0.6).normalize(), Vec3::ONE, 3.0));
    s.point_lights.push(PointLight {
        position: Vec3::new(-1.5, 1.0, 1.5),
        color: Vec3::new(0.3, 0.5, 1.0),
        intensity: 4.0,
        range: 6.0,
        falloff: glfx_core::Falloff::Smooth,
        shadows: false,
    });
    s.ambient = Vec3::splat(0.08);
    s
}

/// The showcase: paved ground, a brick house with a tiled roof, steel cylinders, a solar
/// panel, the Stanford dragon, a roughness/metallic sphere grid, point lights and a low sun.
pub fn showcase(aspect: f32) -> Scene {
    let mut s = Scene::new(camera(Vec3::new(6.5, 2.6, 7.5), Vec3::new(-0.5, 0.9, -0.8), aspect));
    let pave = textured_material(&mut s, TextureSet::Pavement, TEXTURE_SIZE);
    let bricks = textured_material(&mut s, TextureSet::Bricks, TEXTURE_SIZE);
    let roof = textured_material(&mut s, TextureSet::RoofTiles, TEXTURE_SIZE);
    let steel = textured_material(&mut s, TextureSet::Steel, TEXTURE_SIZE);
    let panel = textured_material(&mut s, TextureSet::SolarPanel, TEXTURE_SIZE);
    let ground = s.add_mesh(primitives::plane(40.0, 40.0, 1, 10.0));
    s.add_draw(ground, pave, Mat4::IDENTITY);
    let cube = s.add_mesh(primitives::cube(1.0));
    // House: walls and a gabled roof of two tilted slabs.
    s.add_draw(cube, bricks, trs(Vec3::new(-3.0, 1.25, -2.0), Quat::IDENTITY, Vec3::new(4.0, 2.5, 3.0)));
    for side in [-1.0f32, 1.0] {
        let rot = Quat::from_rotation_x(side * 0.62);
        s.add_draw(cube, roof, trs(Vec3::new(-3.0, 3.05, -2.0 + side * 0.8), rot, Vec3::new(4.4, 0.12, 2.1)));
    }
    // Solar panel on a stand.
    s.add_draw(cube, panel, trs(Vec3::new(3.5, 1.2, -3.0), Quat::from_rotation_x(-0.7), Vec3::new(2.4, 0.06, 1.5)));
    s.add_draw(cube, steel, trs(Vec3::new(3.5, 0.45, -3.0), Quat::IDENTITY, Vec3::new(0.1, 0.9, 0.1)));
    let cylinder = s.add_mesh(primitives::cylinder(0.35, 2.0, 48));
    for i in 0..3 {
        s.add_draw(cylinder, steel, Mat4::from_translation(Vec3::new(1.0 + i as f32 * 1.0, 1.0, -4.5)));
    }
    add_dragon(&mut s);
    add_sphere_grid(&mut s, Vec3::new(-3.0, 0.0, 3.0), 5);
    for (p, c) in [
        (Vec3::new(0.0, 1.5, 2.0), Vec3::new(1.0, 0.6, 0.3)),
        (Vec3::new(-5.5, 1.2, 0.5), Vec3::new(0.3, 0.6, 1.0)),
        (Vec3::new(4.0, 1.0, 1.5), Vec3::new(0.4, 1.0, 0.5)),
    ] {
        s.point_lights.push(PointLight {
            position: p,
            color: c,
            intensity: 6.0,
            range: 8.0,
            falloff: glfx_core::Falloff::Smooth,
            shadows: false,
        });
    }
    s.sun = Some(Sun::from_angles(16f32.to_radians(), 215f32.to_radians(), Vec3::new(1.0, 0.92, 0.8), 4.0));
    s.ambient = Vec3::new(0.06, 0.07, 0.09);
    s
}

/// The white furnace: albedo-1 spheres, metallic 0 (front row) and 1 (back row), roughness 0
/// to 1 left to right; no ground, sun, point light or ambient, so that the environment alone
/// lights them and is their background. In a uniform environment a lossless BRDF makes every
/// sphere vanish into it.
pub fn furnace(aspect: f32) -> Scene {
    let mut s = Scene::new(camera(Vec3::new(0.0, 0.0, 4.2), Vec3::new(0.0, 0.0, 0.0), aspect));
    let sphere = s.add_mesh(primitives::uv_sphere(0.4, 48, 24));
    for (row, metallic) in [(0, 0.0f32), (1, 1.0)] {
        for col in 0..FURNACE_COLUMNS {
            let roughness = col as f32 / (FURNACE_COLUMNS - 1) as f32;
            let m = scalar_material(&mut s, &format!("furnace-{row}-{col}"), Vec3::ONE, roughness, metallic);
            let pos = Vec3::new((col as f32 - 2.5) * 1.0, 0.55 - row as f32 * 1.1, 0.0);
            s.add_draw(sphere, m, Mat4::from_translation(pos));
        }
    }
    s.sun = None;
    s.ambient = Vec3::ZERO;
    s
}

/// Spheres per row of [`furnace`].
pub const FURNACE_COLUMNS: u32 = 6;

fn add_sphere_grid(s: &mut Scene, origin: Vec3, n: u32) {
    let sphere = s.add_mesh_with_lods(glfx_core::lod::uv_sphere_levels(0.3, 32, 16));
    for row in 0..n {
        for col in 0..n {
            let r = (col as f32 / (n - 1) as f32).max(glfx_core::brdf::MIN_PERCEPTUAL_ROUGHNESS);
            let m = row as f32 / (n - 1) as f32;
            let mat = scalar_material(s, &format!("grid-{row}-{col}"), Vec3::new(0.95, 0.64, 0.54), r, m);
            let p = origin + Vec3::new(col as f32 * 0.75, 0.3, row as f32 * 0.75);
            s.add_draw(sphere, mat, Mat4::from_translation(p));
        }
    }
}

fn add_dragon(s: &mut Scene) {
    let transform = trs(Vec3::new(1.5, 0.0, 1.0), Quat::from_rotation_y(-0.6), Vec3::splat(2.5));
    let jade = scalar_material(s, "dragon", Vec3::new(0.25, 0.6, 0.35), 0.3, 0.0);
    let model = assets_dir().and_then(|a| {
        eprintln!("assets: {} ({})", a.dir.display(), a.found);
        let path = a.dir.join("models/dragon_48k.obj");
        Ok(glfx_core::load_obj(&path)?)
    });
    match model {
        Ok(model) => {
            for m in model.meshes {
                let mesh = s.add_mesh(m.data);
                s.add_draw(mesh, jade, transform);
            }
        }
        Err(e) => {
            eprintln!("warning: {e:#}; the dragon is replaced by a sphere");
            let sphere = s.add_mesh(primitives::uv_sphere(0.5, 32, 16));
            s.add_draw(sphere, jade, Mat4::from_translation(Vec3::new(1.5, 0.5, 1.0)));
        }
    }
}

/// An OBJ or glTF file (`.gltf`, `.glb`) with the default lights, the camera framing its
/// bounds, its textures decoded.
pub fn model(path: &Path, aspect: f32) -> Result<Scene> {
    // glfx-core's errors name the file and the cause.
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    let mut s = if matches!(ext.as_deref(), Some("gltf" | "glb")) {
        let model = glfx_core::load_gltf(path).map_err(|e| anyhow::anyhow!("--model {e}"))?;
        for w in &model.warnings {
            eprintln!("warning: {w}");
        }
        glfx_core::viewer::gltf_scene(model, path, aspect).map_err(|e| anyhow::anyhow!("--model {e}"))?
    } else {
        let obj = glfx_core::load_obj(path).map_err(|e| anyhow::anyhow!("--model {e}"))?;
        glfx_core::viewer::model_scene(obj, path, aspect).map_err(|e| anyhow::anyhow!("--model {e}"))?
    };
    for w in s.decode_texture_files() {
        eprintln!("warning: {w}");
    }
    Ok(s)
}

/// Builds the scene named on the command line (`--scene` or `--model`), with `--camera`
/// applied. Reads every input file; needs no GL.
pub fn build(args: &Args) -> Result<Scene> {
    let aspect = args.width as f32 / args.height as f32;
    let mut scene = match (&args.model, args.scene) {
        (Some(p), _) => model(p, aspect)?,
        (None, SceneName::Spheres) => spheres(aspect),
        (None, SceneName::Cube) => cube(aspect),
        (None, SceneName::Default) => showcase(aspect),
        (None, SceneName::Furnace) => furnace(aspect),
        (None, SceneName::Lights) => lights(aspect),
    };
    for w in scene.check_lights() {
        eprintln!("warning: {w}");
    }
    // Given a focal length, depth of field frames the view through its lens (without one, the
    // lens is fitted to the view: glfx::cli::lens).
    if args.focal_length_mm.is_some() && args.effects.iter().any(|e| e.name() == "dof") {
        scene.camera.fov_y = glfx::cli::lens(args).fov_y();
    }
    if let Some([x, y, z, yaw, pitch]) = args.camera {
        let c = &mut scene.camera;
        c.position = Vec3::new(x, y, z);
        c.yaw = yaw.to_radians();
        c.pitch = pitch.to_radians().clamp(-glfx_core::camera::MAX_PITCH, glfx_core::camera::MAX_PITCH);
    }
    Ok(scene)
}
