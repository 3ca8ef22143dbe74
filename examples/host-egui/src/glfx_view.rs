//! What the paint callback draws: a small lit scene through glfx (PBR into glfx's own HDR
//! target, then bloom and tone mapping) into egui's framebuffer, inside the callback's viewport.
//!
//! glfx's GL handles are `Rc`-based and not `Send`; egui's callbacks must be `Send + Sync`. The
//! state therefore lives in a thread-local on the paint thread (eframe paints on the main
//! thread), created with the context and dropped in `on_exit` while the context is current.

use std::cell::RefCell;

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene, Sun};
use glfx_effects::bloom::{Bloom, BloomSettings};
use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::post::{PostChain, PostFeatures, PostInput, PostSettings, SceneDepth};
use glfx_effects::scene::GpuScene;
use glfx_gl::{Context, Framebuffer};

/// glfx's objects, on the paint thread only.
pub struct GlfxView {
    ctx: Context,
    scene: Scene,
    gpu: GpuScene,
    pbr: Pbr,
    hdr: Option<HdrTarget>,
    post: PostChain,
}

thread_local! {
    static VIEW: RefCell<Option<GlfxView>> = const { RefCell::new(None) };
}

fn scene() -> Scene {
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 1.6, 4.5), Vec3::new(0.0, 0.4, 0.0), 0.9, 1.6, 0.1, 50.0));
    let sphere = s.add_mesh(primitives::uv_sphere(0.5, 48, 24));
    let ground = s.add_mesh(primitives::plane(12.0, 12.0, 1, 1.0));
    for (i, (albedo, roughness, metallic)) in [
        (Vec3::new(0.9, 0.3, 0.2), 0.3, 0.0),
        (Vec3::new(0.95, 0.8, 0.4), 0.2, 1.0),
        (Vec3::new(0.2, 0.5, 0.9), 0.6, 0.0),
    ]
    .into_iter()
    .enumerate()
    {
        let m = s.add_material(Material { albedo, roughness, metallic, ..Material::default() });
        s.add_draw(sphere, m, Mat4::from_translation(Vec3::new(i as f32 * 1.3 - 1.3, 0.5, 0.0)));
    }
    let glow = Material { albedo: Vec3::ONE, emissive: Vec3::new(30.0, 18.0, 6.0), ..Material::default() };
    let glow = s.add_material(glow);
    s.add_draw(sphere, glow, Mat4::from_translation(Vec3::new(0.0, 1.6, -1.5)) * Mat4::from_scale(Vec3::splat(0.25)));
    let floor = s.add_material(Material { albedo: Vec3::splat(0.4), roughness: 0.8, ..Material::default() });
    s.add_draw(ground, floor, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(0.4, -1.0, -0.5), Vec3::ONE, 3.0));
    s.ambient = Vec3::splat(0.08);
    s
}

/// Creates the view for the context current on this thread. Call once, with the context current.
pub fn init(ctx: Context) -> Result<(), String> {
    let scene = scene();
    let err = |e: glfx_effects::EffectError| e.to_string();
    let gpu = GpuScene::new(&ctx, &scene).map_err(err)?;
    let pbr = Pbr::new(&ctx, PbrSettings { shadows: false, ..PbrSettings::HIGH }).map_err(err)?;
    let settings = PostSettings { features: PostFeatures::NONE.with::<Bloom>(), ..PostSettings::default() };
    let post = PostChain::new(&ctx, (0, 0), settings).map_err(err)?;
    VIEW.with(|v| *v.borrow_mut() = Some(GlfxView { ctx, scene, gpu, pbr, hdr: None, post }));
    Ok(())
}

/// Drops every glfx object (the context must be current: call from `on_exit`).
pub fn shutdown() {
    VIEW.with(|v| v.borrow_mut().take());
}

/// Draws into the framebuffer and viewport egui bound for the callback. `t` animates the camera.
pub fn paint(exposure: f32, bloom: f32, t: f32) -> Result<(), String> {
    VIEW.with(|v| {
        let mut v = v.borrow_mut();
        let Some(view) = v.as_mut() else { return Err("glfx view not initialised".into()) };
        view.paint(exposure, bloom, t).map_err(|e| e.to_string())
    })
}

impl GlfxView {
    fn paint(&mut self, exposure: f32, bloom: f32, t: f32) -> glfx_effects::Result<()> {
        let target = Framebuffer::current(&self.ctx)?;
        let size = target.size();
        if self.hdr.as_ref().is_none_or(|h| h.size() != size) {
            self.hdr = Some(HdrTarget::new(&self.ctx, size, HdrFormat::Rgba16f)?);
            self.post.resize(size)?;
        }
        let tm = self.post.settings().tonemap.clone();
        if tm.exposure != exposure {
            self.post.set_tonemap(glfx_effects::tonemap::TonemapSettings { exposure, ..tm })?;
        }
        let b = self.post.settings().get::<BloomSettings>().cloned().unwrap_or_default();
        if b.strength != bloom {
            // Only the strength: a uniform, nothing is rebuilt.
            self.post.set_stage_settings(BloomSettings { strength: bloom, ..b })?;
        }
        let cam = &mut self.scene.camera;
        cam.position = Vec3::new(4.5 * (0.2 * t).sin(), 1.6, 4.5 * (0.2 * t).cos());
        *cam =
            Camera::looking_at(cam.position, Vec3::new(0.0, 0.5, 0.0), 0.9, size.0 as f32 / size.1 as f32, 0.1, 50.0);
        let hdr = self.hdr.as_ref().expect("made above");
        hdr.clear_to([0.02, 0.025, 0.04, 1.0]);
        let frame = Frame::new(&self.scene, &self.scene.camera, None);
        self.pbr.render(&self.gpu, &frame, hdr.framebuffer())?;
        let cam = &self.scene.camera;
        let input = PostInput {
            color: hdr.color(),
            depth: Some(SceneDepth::standard(hdr.depth())),
            view_projection: cam.view_projection(),
            jitter: glam::Vec2::ZERO,
            motion: None,
            eye: cam.position,
            sun: self.scene.sun,
        };
        self.post.apply(&input, &target)
    }
}
