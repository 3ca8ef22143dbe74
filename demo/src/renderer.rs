//! Assembles the effects into one frame: shadow → lit HDR → post → tone map → present.

use anyhow::Result;
use glfx_core::{Camera, Scene};
use glfx_gl::{gl, Context, Framebuffer, PassTimer, Texture2D, TextureDesc, TextureFormat};

use glfx_effects::features::{FeatureSet, SceneFeatures, SceneFrame, SCENE_FEATURES};
use glfx_effects::hdr::{HdrTarget, MsaaResolve, MsaaTarget};
use glfx_effects::motion::{MotionCameras, MotionVectors};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;

use glfx_effects::post::{Group, PostChain, PostFeatures, PostInput, SceneDepth, STAGES};

use glfx::cli::{Aa, Effect};

use crate::debug_views::{DebugViews, Shown};
use crate::presets::Preset;
use glfx_effects::sky::Sky;

/// Which effects run. A disabled effect runs no pass and adds no shader code.
#[derive(Clone, Debug, PartialEq)]
pub struct Features {
    /// Lit with PBR (off: albedo only — the "no effects" row of the benchmark).
    pub lighting: bool,
    /// Normal maps.
    pub normal_maps: bool,
    /// The scene features (shadows, AO, image-based lighting, ...; the registry's).
    pub scene: SceneFeatures,
    /// The post chain's stages.
    pub post: PostFeatures,
    /// Samples per pixel of the lit pass (1: no MSAA).
    pub msaa: u32,
}

impl Features {
    /// From the `--effects` list.
    pub fn from_effects(list: &[Effect]) -> Features {
        let has = |e: Effect| list.contains(&e);
        let mut post = PostFeatures::NONE;
        for (i, e) in STAGES.iter().enumerate() {
            post = post.set(e.info.name, has(Effect::Stage(i))).expect("a registered name");
        }
        let scene = (0..SCENE_FEATURES.len()).fold(SceneFeatures::NONE, |f, i| f.set_index(i, has(Effect::Feature(i))));
        Features { lighting: true, normal_maps: has(Effect::NormalMaps), scene, post, msaa: 1 }
    }

    /// From `--effects` with the anti-aliasing method `aa` (replacing any in the list).
    pub fn from_effects_and_aa(list: &[Effect], aa: Aa) -> Features {
        let list: Vec<Effect> = list
            .iter()
            .copied()
            .filter(|e| e.group() != Some(Group::AntiAliasing))
            .chain(aa.stage.map(Effect::Stage))
            .collect();
        Features { msaa: aa.msaa, ..Features::from_effects(&list) }
    }

    /// From the command line: `--effects`, with `--aa`'s method. Without `--aa`, an explicit
    /// `--effects` list is the whole list (a like-for-like run gets no AA it did not name); the
    /// default list takes the preset's method.
    pub fn from_args(args: &glfx::cli::Args) -> Features {
        match (args.aa, args.effects_given) {
            (Some(aa), _) => Features::from_effects_and_aa(&args.effects, aa),
            (None, true) => Features::from_effects(&args.effects),
            (None, false) => {
                Features::from_effects_and_aa(&args.effects, crate::presets::Preset::named(args.preset).aa)
            }
        }
    }

    /// Switches to the next anti-aliasing method (`none`, then each of the chain's); returns it.
    pub fn next_aa(&mut self) -> Aa {
        let all: Vec<Aa> = Aa::every().collect();
        let on = |a: &Aa| match a.stage {
            Some(i) => self.post.has_name(STAGES[i].info.name),
            None => a.msaa == self.msaa && a.msaa > 1,
        };
        let now = all.iter().position(on).unwrap_or(0);
        let next = all[(now + 1) % all.len()];
        for i in all.iter().filter_map(|a| a.stage) {
            self.post = self.post.set(STAGES[i].info.name, false).expect("a registered name");
        }
        if let Some(i) = next.stage {
            self.post = self.post.set(STAGES[i].info.name, true).expect("a registered name");
        }
        self.msaa = next.msaa;
        next
    }

    /// The scene features that run: none when unlit.
    pub fn scene_on(&self) -> SceneFeatures {
        if self.lighting {
            self.scene
        } else {
            SceneFeatures::NONE
        }
    }

    /// Flips effect `e`.
    pub fn flip(&mut self, e: Effect) {
        match e {
            Effect::NormalMaps => self.normal_maps = !self.normal_maps,
            Effect::Feature(i) => self.scene = self.scene.set_index(i, !self.scene.has_index(i)),
            Effect::Stage(i) => {
                let name = STAGES[i].info.name;
                self.post = self.post.set(name, !self.post.has_name(name)).expect("a registered name");
            }
        }
    }
}

/// The HDR target's clear colour (the sky shader draws over it).
const SKY_CLEAR: [f32; 4] = [0.45, 0.6, 0.85, 1.0];

/// How MSAA resolves by default: the order docs/effects/aa.md measured better.
pub const MSAA_RESOLVE: MsaaResolve = MsaaResolve::Tonemapped;

/// The frame's GPU resources and passes.
pub struct Renderer {
    ctx: Context,
    size: (u32, u32),
    gpu: GpuScene,
    pbr: Pbr,
    /// The scene features made so far (each on its first frame on).
    scene_features: FeatureSet,
    preset: Preset,
    hdr: HdrTarget,
    sky: Sky,
    post: PostChain,
    ldr: Framebuffer,
    /// Per-pass timings.
    pub timer: PassTimer,
    /// What runs.
    pub features: Features,
    /// Debug views.
    pub debug: DebugViews,
    /// Extra overlay lines from the app (FPS, camera).
    pub hud: Vec<String>,
    /// Frames rendered: the index of TAA's jitter sequence.
    frame: u64,
    /// Moving objects' motion for TAA, made when something first moves under it.
    motion: Option<MotionVectors>,
    /// The lit pass's multisampled target while `features.msaa > 1`.
    msaa: Option<MsaaTarget>,
    /// How MSAA samples resolve (docs/effects/aa.md measures both).
    pub msaa_resolve: MsaaResolve,
    /// Whether TAA gets moving objects' motion vectors (off: everything reprojects with the
    /// camera, for the ghosting comparison of `glfx aa`).
    pub motion_vectors: bool,
    /// Each item's model matrix and the unjittered view-projection of the previous frame.
    previous: Option<(Vec<glam::Mat4>, glam::Mat4)>,
}

/// The displayed frame: RGBA8 (the tone mapper encodes) with a depth buffer for debug lines.
pub fn ldr_target(ctx: &Context, size: (u32, u32)) -> Result<Framebuffer> {
    let (w, h) = (size.0.max(1), size.1.max(1));
    // sRGB storage: the no-post path lets GL encode (GL_FRAMEBUFFER_SRGB on); every other writer
    // encodes in its shader with it off, which stores the bytes as written.
    let color = Texture2D::new(ctx, &TextureDesc::target(w, h, TextureFormat::Srgb8Alpha8, "ldr-color"))?;
    let depth = Texture2D::new(ctx, &TextureDesc::target(w, h, glfx_effects::hdr::DEPTH_FORMAT, "ldr-depth"))?;
    Ok(Framebuffer::new(ctx, vec![color], Some(depth), "ldr")?)
}

impl Renderer {
    /// Uploads `scene` and builds the passes for `size`.
    pub fn new(
        ctx: &Context,
        scene: &Scene,
        size: (u32, u32),
        features: Features,
        preset: Preset,
        timer: PassTimer,
    ) -> Result<Renderer> {
        let gpu = GpuScene::new(ctx, scene)?;
        let pbr = Pbr::new(ctx, PbrSettings::HIGH)?;
        let hdr = HdrTarget::new(ctx, size, preset.hdr_format)?;
        let post = PostChain::new(ctx, size, preset.post.clone())?;
        let sky = Sky::new(ctx)?;
        let ldr = ldr_target(ctx, size)?;
        let debug = DebugViews::default();
        Ok(Renderer {
            ctx: ctx.clone(),
            size,
            gpu,
            pbr,
            scene_features: FeatureSet::new(ctx, size),
            preset,
            hdr,
            sky,
            post,
            ldr,
            timer,
            features,
            debug,
            hud: Vec::new(),
            frame: 0,
            motion: None,
            msaa: None,
            msaa_resolve: MSAA_RESOLVE,
            motion_vectors: true,
            previous: None,
        })
    }

    /// The uploaded scene.
    pub fn gpu_scene(&mut self) -> &mut GpuScene {
        &mut self.gpu
    }

    /// The post chain (tone-mapper cycling).
    pub fn post(&mut self) -> &mut PostChain {
        &mut self.post
    }

    /// Resizes the targets; a zero size (minimised window) skips frames until a real size.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        if size == self.size {
            return Ok(());
        }
        self.size = size;
        if size.0 == 0 || size.1 == 0 {
            return Ok(());
        }
        self.hdr.resize(size)?;
        self.post.resize(size)?;
        if let Some(m) = &mut self.motion {
            m.resize(size)?;
        }
        if let Some(m) = &mut self.msaa {
            m.resize(size)?;
        }
        self.scene_features.resize(size)?;
        self.ldr = ldr_target(&self.ctx, size)?;
        Ok(())
    }

    fn pbr_settings(&self) -> PbrSettings {
        if !self.features.lighting {
            return PbrSettings::UNLIT;
        }
        // Shadows need no flag: the lit pass gets the shadow map only when the shadow
        // feature ran this frame (`Frame::with_features`).
        PbrSettings { normal_maps: self.features.normal_maps, ..PbrSettings::HIGH }
    }

    /// The tone mapping for the lit and sky shaders when nothing runs between them and the
    /// display (no post effect, no buffer or vertex debug view, no auto exposure); `None` keeps
    /// the HDR target and the tone-mapping pass.
    fn display_output(&mut self) -> Option<glfx_effects::tonemap::TonemapSettings> {
        let f = self.features.post;
        if f.any() || self.features.msaa > 1 || self.debug.buffers || self.debug.vertex.is_some() {
            return None;
        }
        let t = self.post.tonemap().settings().clone();
        glfx_effects::tonemap::display_defines(&t)?;
        self.sky.supports_display(&t, &self.ldr, self.scene_features.sky_source(None)).then_some(t)
    }

    /// Renders one frame into the window's framebuffer. The order is fixed here, in one place
    /// (docs/ARCHITECTURE.md): the level of detail; a depth prepass when a scene feature needs
    /// one; the scene features in registry order; the lit pass and the sky; then, unless the lit
    /// and sky shaders tone-map straight into the display target, the MSAA resolve, the motion
    /// vectors and the post chain.
    pub fn render(&mut self, scene: &Scene, camera: &Camera) -> Result<()> {
        if self.size.0 == 0 || self.size.1 == 0 {
            return Ok(());
        }
        self.pbr.set_settings(self.pbr_settings())?;
        self.post.set_features(self.features.post);
        self.ensure_msaa()?;
        // TAA's sub-pixel jitter moves the lit and sky passes; the shadow fit, the level of
        // detail and the chain's camera stay unjittered.
        let jitter = self.post.jitter(self.frame);
        self.frame += 1;
        let jittered = if jitter == glam::Vec2::ZERO { *camera } else { camera.jittered(jitter, self.size) };
        self.gpu.select_lod(scene, camera, self.size.1, self.preset.lod_error_px);
        // Nothing between the lit pass and the display: the lit and sky shaders tone-map into
        // the LDR target; no HDR target, no tone-mapping pass.
        let display = self.display_output();
        self.pbr.set_display_output(display.as_ref())?;
        let on = self.features.scene_on();
        self.scene_features.begin(on, &self.preset.scene)?;
        let (hdr, ldr, msaa) = (&self.hdr, &self.ldr, self.msaa.as_ref());
        // The lit pass's target (the multisampled one under MSAA, resolved into `hdr` below)
        // and the single-sample target a depth prepass fills.
        let (target, prepass_target): (&Framebuffer, &Framebuffer) = match (&display, msaa) {
            (Some(_), _) => (ldr, ldr),
            (None, Some(m)) => (m.framebuffer(), hdr.framebuffer()),
            (None, None) => (hdr.framebuffer(), hdr.framebuffer()),
        };
        let clear = || match (&display, msaa) {
            (Some(_), _) => ldr.clear([0.0, 0.0, 0.0, 1.0]),
            (None, Some(m)) => m.clear_to(SKY_CLEAR),
            (None, None) => hdr.clear_to(SKY_CLEAR),
        };
        self.timer.time("clear", clear);
        let (pbr, gpu, sky) = (&mut self.pbr, &self.gpu, &self.sky);
        let depth_texture = prepass_target.depth().filter(|_| FeatureSet::needs(on).depth_prepass);
        if depth_texture.is_some() {
            let frame = Frame::new(scene, &jittered, None);
            self.timer.time("depth-prepass", || pbr.render_depth(gpu, &frame, prepass_target))?;
        }
        let sun = scene.sun.filter(|s| s.is_above_horizon() && self.features.lighting);
        let environment = &self.preset.environment;
        let depth = depth_texture.map(SceneDepth::standard);
        let features_frame = SceneFrame { gpu, scene, camera, jittered: &jittered, sun, depth, sky, environment };
        self.scene_features.prepare(&features_frame, Some(&mut self.timer))?;
        let mut frame = Frame::new(scene, &jittered, None).with_features(&self.scene_features);
        // Under MSAA the prepass filled the single-sample depth for the features only (the
        // resolve overwrites it); otherwise the lit pass tests against it.
        frame.depth_prepass = depth_texture.is_some() && (display.is_some() || msaa.is_none());
        let sky_source = self.scene_features.sky_source(sun);
        self.timer.time("lit", || pbr.render(gpu, &frame, target))?;
        self.timer.time("sky", || sky.draw(target, &jittered, sky_source, display.as_ref()))?;
        if display.is_none() {
            if let Some(m) = self.msaa.as_mut() {
                let (mode, exposure) = (self.msaa_resolve, self.post.settings().tonemap.exposure);
                self.timer.time("msaa-resolve", || m.resolve(&self.hdr, mode, exposure))?;
            }
            let motion = self.motion_pass(scene, camera, &jittered)?;
            let input = PostInput {
                color: self.hdr.color(),
                depth: Some(SceneDepth::standard(self.hdr.depth())),
                view_projection: camera.view_projection(),
                jitter,
                motion: motion.then(|| self.motion.as_ref().and_then(|m| m.texture())).flatten(),
                eye: camera.position,
                sun: scene.sun,
            };
            self.post.apply_timed(&input, &self.ldr, &mut self.timer)?;
        }
        self.debug_pass(scene, camera)?;
        let (w, h) = self.size;
        let ldr = &self.ldr;
        self.timer.time("present", || blit(ldr, 0, (w, h), gl::COLOR_BUFFER_BIT, gl::LINEAR));
        self.timer.end_frame();
        Ok(())
    }

    /// The multisampled target when MSAA is on (made, or remade for a new sample count, here);
    /// `None` frees it.
    fn ensure_msaa(&mut self) -> Result<()> {
        let samples = self.features.msaa;
        if samples <= 1 {
            self.msaa = None;
        } else if self.msaa.as_ref().is_none_or(|m| m.samples() != samples) {
            self.msaa = Some(MsaaTarget::new(&self.ctx, self.size, self.preset.hdr_format, samples)?);
        }
        Ok(())
    }

    /// The motion of the items that moved since the previous frame, for TAA and motion blur:
    /// true when the motion target holds this frame's. Nothing moved, or no stage reading the
    /// previous frame: no pass.
    fn motion_pass(&mut self, scene: &Scene, camera: &Camera, jittered: &Camera) -> Result<bool> {
        let models: Vec<glam::Mat4> = scene.items.iter().map(|i| i.transform).collect();
        let current = camera.view_projection();
        let previous = self.previous.replace((models, current));
        let wanted = (jittered.jitter != glam::Vec2::ZERO || self.post.needs_motion()) && self.motion_vectors;
        let Some((models, previous_vp)) = previous.filter(|_| wanted) else {
            return Ok(false);
        };
        let moved: Vec<(usize, glam::Mat4)> = scene
            .items
            .iter()
            .enumerate()
            .filter(|(i, it)| models.get(*i).is_some_and(|m| *m != it.transform))
            .map(|(i, _)| (i, models[i]))
            .collect();
        if moved.is_empty() {
            return Ok(false);
        }
        if self.motion.is_none() {
            self.motion = Some(MotionVectors::new(&self.ctx, self.size)?);
        }
        let cameras = MotionCameras { jittered: jittered.view_projection(), current, previous: previous_vp };
        let (m, gpu, depth) = (self.motion.as_mut().expect("made above"), &self.gpu, self.hdr.depth());
        Ok(self.timer.time("motion", || m.render(gpu, depth, &cameras, &moved))?.is_some())
    }

    fn debug_pass(&mut self, scene: &Scene, camera: &Camera) -> Result<()> {
        let vp = camera.view_projection();
        if self.debug.tbn && self.debug.vertex.is_none() {
            // The scene depth, so debug lines hide behind geometry (same depth format).
            blit(self.hdr.framebuffer(), self.ldr.id(), self.ldr.size(), gl::DEPTH_BUFFER_BIT, gl::NEAREST);
        }
        self.debug.draw_scene_views(&self.ctx, &self.gpu, &vp, &self.ldr)?;
        if let Some(t) = self.debug.feature_view.and_then(|name| self.scene_features.debug_view(name)) {
            self.debug.draw_full_screen(&self.ctx, &self.ldr, t)?;
        }
        let features = self.scene_features.debug_textures().into_iter();
        let mut shown: Vec<Shown> =
            features.map(|d| Shown { name: d.name, texture: d.texture, mode: d.mode }).collect();
        shown.extend(post_shown(&self.post));
        let lines = if self.debug.hud { self.hud_lines(scene, camera) } else { Vec::new() };
        self.debug.draw_overlays(&self.ctx, &self.ldr, &shown, &lines)
    }

    fn hud_lines(&self, scene: &Scene, camera: &Camera) -> Vec<String> {
        let mut lines = self.hud.clone();
        lines.push(self.ctx.info().renderer.clone());
        for t in self.timer.latest() {
            let gpu = t.gpu_ms.map(|g| format!("{g:7.3}")).unwrap_or_else(|| "    n/a".into());
            lines.push(format!("{:<12} cpu {:7.3} ms  gpu {gpu} ms", t.name, t.cpu_ms));
        }
        let p = camera.position;
        let (yaw, pitch) = (camera.yaw.to_degrees(), camera.pitch.to_degrees());
        lines.push(format!("camera {:.2},{:.2},{:.2} yaw {yaw:.1} pitch {pitch:.1}", p.x, p.y, p.z));
        let st = scene.stats();
        lines.push(format!(
            "scene: {} objects, {} triangles, {} materials, {} point lights, {} draw groups",
            st.items,
            st.triangles,
            st.materials,
            st.point_lights,
            self.gpu.groups().len()
        ));
        lines
    }

    /// The last frame as top-row-first RGBA8 (display encoded).
    pub fn read_frame(&self) -> (u32, u32, Vec<u8>) {
        let (w, h) = self.ldr.size();
        let px = self.ldr.read_rgba8(0);
        let row = (w * 4) as usize;
        (w, h, px.chunks_exact(row).rev().flatten().copied().collect())
    }
}

/// The chain's intermediate buffers for the debug overlay (each stage names its own).
fn post_shown(post: &PostChain) -> Vec<Shown<'_>> {
    post.debug_textures().into_iter().map(|d| Shown { name: d.name, texture: d.texture, mode: d.mode }).collect()
}

/// Blits all of `src` onto framebuffer `dst` (0 = the window) scaled to `w` x `h`.
fn blit(src: &Framebuffer, dst: u32, (w, h): (u32, u32), mask: gl::types::GLbitfield, filter: gl::types::GLenum) {
    let (sw, sh) = src.size();
    unsafe {
        gl::BindFramebuffer(gl::READ_FRAMEBUFFER, src.id());
        gl::BindFramebuffer(gl::DRAW_FRAMEBUFFER, dst);
        gl::BlitFramebuffer(0, 0, sw as i32, sh as i32, 0, 0, w as i32, h as i32, mask, filter);
        gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
    }
}
