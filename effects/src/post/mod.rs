//! # The post-processing chain
//!
//! A list of stages ([`STAGES`], see [`stage`]) around one tone-mapping pass, assembled the
//! way a host wants it: hand [`PostChain::apply`] the scene's linear HDR colour (and depth, for
//! the stages that need it) and an output framebuffer, your own or borrowed.
//!
//! **HDR stages, first.** A stage over the scene's linear HDR colour (the lens's vignette and
//! chromatic aberration) runs before everything else, each on the previous one's output through
//! the chain's two RGBA16F targets; the layer stages and the tone mapper then read the last
//! one's output as the frame's colour. With none enabled no HDR target exists.
//!
//! **A meter, read by the tone mapper.** A meter stage (auto exposure) reads the frame's colour
//! after the HDR stages and returns a 1×1 texture holding the exposure; the tone-mapping pass
//! reads it (one texel fetch) in place of its fixed exposure. It writes no image. Adaptation
//! follows [`PostChain::set_frame_time`].
//!
//! **Layer stages, folded.** Bloom renders its reduced-resolution bloom texture, scattering its
//! reduced-resolution rays, the flare draws its sprites over black into its lens target; then
//! one full-resolution pass adds all of them to the input and tone maps the sum
//! ([`crate::tonemap::Tonemap::apply_layers`]): no intermediate HDR image, nothing rounded to
//! fp16 in between. Each stage declares its own [`crate::tonemap::LayerOp`].
//!
//! **Display stages, ping-ponged.** A stage over the tone-mapped image (anti-aliasing) reads
//! one of the chain's two LDR targets and writes the other, or the output when it is last; with
//! none enabled the tone mapper writes the output directly and no LDR target exists.
//!
//! Nothing is made before it is needed: each stage is created on the first frame that enables
//! it, and an enabled stage with nothing to show (scattering or flare with the sun off screen
//! or behind a wall) runs no pass and adds no shader code (each layer is a `#define`). A stage
//! that needs the scene depth is skipped without it. A reverse-Z depth buffer works as well as
//! GL's default one: [`SceneDepth::reversed`] says which value is the sky, and the frame is the
//! same.
//!
//! The whole chain runs under one [`glfx_gl::StateGuard`]: the host's GL state is recorded once
//! and restored once per [`PostChain::apply`], however many passes run.

mod registry;
mod settings;
pub mod stage;

pub use crate::common::DepthConvention;
pub use registry::STAGES;
pub use settings::{PostFeatures, PostSettings, StageSettingsSet};
pub use stage::{Group, PostStage, Quality, Slot, Stage, StageInfo, StageSettings};

use glfx_core::Sun;
use glfx_gl::{Context, Framebuffer, PassTimer, Texture2D, TextureFormat};

use crate::tonemap::Layers;
use glam::{Mat4, Vec2, Vec3};

use crate::common::sun::{sun_screen, SunScreen};
use crate::tonemap::{Operator, Tonemap, View};
use crate::Result;
use stage::{AsAny, DebugTexture, StageFrame, StageTimer};

/// One frame's input to the chain.
#[derive(Clone, Copy)]
pub struct PostInput<'a> {
    /// The scene's linear HDR colour, of the chain's size. Owned or borrowed; never written.
    pub color: &'a Texture2D,
    /// The scene depth of the same size and its convention, for light scattering and the
    /// flare's occlusion query. `None` skips both.
    pub depth: Option<SceneDepth<'a>>,
    /// The camera's world → clip matrix, without the jitter.
    pub view_projection: Mat4,
    /// The sub-pixel jitter the frame was rendered with, in pixels (x right, y up; zero for
    /// none): what [`PostChain::jitter`] returned for it.
    pub jitter: Vec2,
    /// Moving objects' screen motion for TAA, or `None` (everything moves with the camera): an
    /// `RG16F`/`RGBA16F` texture of the chain's size, `rg = uv_prev - uv_curr` (unjittered), and
    /// `a = 1` where written.
    pub motion: Option<&'a Texture2D>,
    /// The camera position in world space.
    pub eye: Vec3,
    /// The sun. `None`, or a sun on or below the horizon, shows no rays and no flare.
    pub sun: Option<Sun>,
}

impl<'a> PostInput<'a> {
    /// The colour and camera alone: no depth (no scattering, flare or TAA), no sun, no jitter,
    /// no motion vectors. Set the other fields with struct update syntax.
    pub fn new(color: &'a Texture2D, view_projection: Mat4, eye: Vec3) -> PostInput<'a> {
        PostInput { color, depth: None, view_projection, jitter: Vec2::ZERO, motion: None, eye, sun: None }
    }
}

/// A host's scene depth: a `Depth24`/`Depth32f` texture (compare mode off) and which way its
/// values run.
#[derive(Clone, Copy)]
pub struct SceneDepth<'a> {
    /// The depth texture.
    pub texture: &'a Texture2D,
    /// Where the far plane (the sky) is: 1 ([`DepthConvention::Standard`]) or 0 (reverse-Z).
    pub convention: DepthConvention,
}

impl<'a> SceneDepth<'a> {
    /// GL's default depth: near 0, far 1 (cleared to 1, `GL_LESS`).
    pub fn standard(texture: &'a Texture2D) -> SceneDepth<'a> {
        SceneDepth { texture, convention: DepthConvention::Standard }
    }

    /// Reverse-Z: near 1, far 0 (cleared to 0, `GL_GREATER`).
    pub fn reversed(texture: &'a Texture2D) -> SceneDepth<'a> {
        SceneDepth { texture, convention: DepthConvention::Reversed }
    }
}

/// The assembled chain. See the module documentation.
pub struct PostChain {
    ctx: Context,
    size: (u32, u32),
    settings: PostSettings,
    /// One slot per registered stage, created on first use.
    stages: Vec<Option<Box<dyn Stage>>>,
    /// A depth-only FBO over the input depth texture (for the flare's query), by texture name.
    depth_fbo: Option<(u32, Framebuffer)>,
    /// The LDR ping-pong targets, made when a display stage first runs.
    ldr: Vec<Framebuffer>,
    /// The HDR ping-pong targets (RGBA16F), made when an HDR stage first runs.
    hdr: Vec<Framebuffer>,
    tonemap: Tonemap,
    frame_time: f32,
}

impl PostChain {
    /// Validates the settings and builds the tone mapper; the stages and the ping-pong targets
    /// are created on first use. A zero dimension makes `apply` do nothing until resized.
    pub fn new(ctx: &Context, size: (u32, u32), settings: PostSettings) -> Result<PostChain> {
        let _state = ctx.guard();
        settings.validate()?;
        let tonemap = Tonemap::new(ctx, size, settings.tonemap.clone())?;
        let stages = STAGES.iter().map(|_| None).collect();
        Ok(PostChain {
            ctx: ctx.clone(),
            size,
            settings,
            stages,
            depth_fbo: None,
            ldr: Vec::new(),
            hdr: Vec::new(),
            tonemap,
            frame_time: crate::tonemap::DEFAULT_FRAME_TIME,
        })
    }

    /// Resizes every live stage.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        let _state = self.ctx.guard();
        self.size = size;
        self.depth_fbo = None;
        self.ldr.clear();
        self.hdr.clear();
        self.tonemap.resize(size)?;
        for s in self.stages.iter_mut().flatten() {
            s.resize(size)?;
        }
        Ok(())
    }

    /// The size given to `new` / `resize`.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// The settings in use.
    pub fn settings(&self) -> &PostSettings {
        &self.settings
    }

    /// Turns stages on or off. Off costs nothing: no pass runs, and a stage never enabled was
    /// never created.
    pub fn set_features(&mut self, features: PostFeatures) {
        self.settings.features = features;
    }

    /// Replaces one stage's settings (validated; on error nothing changes), for the live stage,
    /// if any, and for one created later.
    pub fn set_stage_settings<T: StageSettings>(&mut self, value: T) -> Result<()> {
        let _state = self.ctx.guard();
        StageSettings::check(&value)?;
        let i = self.settings.index_of_type(std::any::TypeId::of::<T>());
        if let Some(stage) = i.and_then(|i| self.stages[i].as_mut()) {
            stage.update(&value)?;
        }
        self.settings.set(value);
        Ok(())
    }

    /// Replaces the tone-mapping settings (validated; on error nothing changes).
    pub fn set_tonemap(&mut self, settings: crate::tonemap::TonemapSettings) -> Result<()> {
        let _state = self.ctx.guard();
        self.tonemap.set_settings(settings.clone())?;
        self.settings.tonemap = settings;
        Ok(())
    }

    /// Switches to the next tone-mapping operator; returns it.
    pub fn next_operator(&mut self) -> Result<Operator> {
        let all = Operator::ALL;
        let mut t = self.settings.tonemap.clone();
        let i = all.iter().position(|o| *o == t.operator).unwrap_or(0);
        t.operator = all[(i + 1) % all.len()];
        self.set_tonemap(t)?;
        Ok(self.settings.tonemap.operator)
    }

    /// Toggles the NaN/Inf debug view of the tone mapper's input; returns whether it is on.
    pub fn toggle_nan_view(&mut self) -> Result<bool> {
        let mut t = self.settings.tonemap.clone();
        t.view = if t.view == View::NanInf { View::Tonemapped } else { View::NanInf };
        self.set_tonemap(t)?;
        Ok(self.settings.tonemap.view == View::NanInf)
    }

    /// The sub-pixel jitter (pixels, x right, y up) to render frame `frame` with: nonzero only
    /// while a stage that accumulates jittered frames (TAA) is enabled. Apply it with
    /// [`glfx_core::Camera::jittered`] and pass it back in [`PostInput::jitter`].
    pub fn jitter(&self, frame: u64) -> Vec2 {
        let mut on = (0..STAGES.len()).filter(|&i| self.settings.features.has_index(i));
        on.find_map(|i| self.settings.stage_settings(i).jitter(frame)).unwrap_or(Vec2::ZERO)
    }

    /// Seconds since the previous frame, for the stages and the tone mapper that adapt over
    /// time (auto exposure); 1/60 until set. NaN and negative values count as 0; values are
    /// capped at 1 s.
    pub fn set_frame_time(&mut self, seconds: f32) {
        self.frame_time = if seconds.is_nan() { 0.0 } else { seconds.clamp(0.0, 1.0) };
        self.tonemap.set_frame_time(self.frame_time);
    }

    /// Whether an enabled stage reads the previous frame (TAA, motion blur): a host then passes
    /// moving objects' motion in [`PostInput::motion`] when something moved.
    pub fn needs_motion(&self) -> bool {
        (0..STAGES.len()).any(|i| self.settings.features.has_index(i) && STAGES[i].info.needs.history)
    }

    /// Drops every stage's history (TAA's, auto exposure's adaptation): call after a camera cut.
    pub fn reset_history(&mut self) {
        for s in self.stages.iter_mut().flatten() {
            s.idle();
        }
    }

    /// Stage `S`, once the chain has created it.
    pub fn stage<S: PostStage>(&self) -> Option<&S> {
        // Through `dyn Stage` explicitly: the `Box` is `Any` too, and would downcast as itself.
        self.stages.iter().flatten().find_map(|s| <dyn Stage as AsAny>::as_any(s.as_ref()).downcast_ref::<S>())
    }

    /// The live stages' intermediate textures, for a debug view.
    pub fn debug_textures(&self) -> Vec<DebugTexture<'_>> {
        let on = self.stages.iter().enumerate().filter(|(i, _)| self.settings.features.has_index(*i));
        on.filter_map(|(_, s)| s.as_ref()).flat_map(|s| s.debug_textures()).collect()
    }

    /// The tone mapper.
    pub fn tonemap(&mut self) -> &mut Tonemap {
        &mut self.tonemap
    }

    /// Runs the enabled stages on `input`, tone maps, and writes the result into `output`.
    pub fn apply(&mut self, input: &PostInput, output: &Framebuffer) -> Result<()> {
        self.run(input, output, None)
    }

    /// [`PostChain::apply`], timing each pass with `timer` (each stage's
    /// [`StageInfo::passes`], and "tonemap").
    pub fn apply_timed(&mut self, input: &PostInput, output: &Framebuffer, timer: &mut PassTimer) -> Result<()> {
        self.run(input, output, Some(timer))
    }

    /// Whether registered stage `i` runs on a frame with (or without) depth.
    fn runs(&self, i: usize, has_depth: bool) -> bool {
        let needs = STAGES[i].info.needs;
        self.settings.features.has_index(i) && (has_depth || !(needs.depth || needs.depth_target))
    }

    /// Creates the stages that run this frame (`on`, by registry index), the depth FBO and the
    /// LDR targets they need.
    fn ensure(&mut self, depth: Option<SceneDepth>, on: &[bool]) -> Result<()> {
        let mut depth_target = false;
        for (i, e) in STAGES.iter().enumerate() {
            if on[i] {
                if self.stages[i].is_none() {
                    self.stages[i] = Some((e.new)(&self.ctx, self.size, self.settings.stage_settings(i))?);
                }
                depth_target |= e.info.needs.depth_target;
            }
        }
        if let (true, Some(d)) = (depth_target, depth.map(|d| d.texture)) {
            if self.depth_fbo.as_ref().is_none_or(|(id, _)| *id != d.id()) {
                let (w, h) = d.size();
                let view = Texture2D::borrowed(&self.ctx, d.id(), w, h, d.desc().format)?;
                let fbo = Framebuffer::new(&self.ctx, vec![], Some(view), "post-scene-depth")?;
                self.depth_fbo = Some((d.id(), fbo));
            }
        }
        let (w, h) = self.size;
        for (slot, format, targets) in
            [(Slot::Display, TextureFormat::Rgba8, &mut self.ldr), (Slot::Hdr, TextureFormat::Rgba16f, &mut self.hdr)]
        {
            let needed = (0..STAGES.len()).filter(|&i| on[i] && STAGES[i].info.slot == slot).count().min(2);
            while targets.len() < needed {
                let label =
                    format!("post-{}-{}", if slot == Slot::Hdr { "hdr" } else { "ldr" }, ["a", "b"][targets.len()]);
                targets.push(Framebuffer::color_target(&self.ctx, w, h, format, &label)?);
            }
        }
        Ok(())
    }

    fn run(&mut self, input: &PostInput, output: &Framebuffer, timer: Option<&mut PassTimer>) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        check_input(input, self.size)?;
        let on: Vec<bool> = (0..STAGES.len()).map(|i| self.runs(i, input.depth.is_some())).collect();
        self.ensure(input.depth, &on)?;
        let sun = input.sun.filter(|s| s.is_above_horizon());
        let mut frame = StageFrame {
            color: input.color,
            depth: input.depth,
            depth_target: self.depth_fbo.as_ref().map(|(_, fb)| fb),
            view_projection: input.view_projection,
            jitter: input.jitter,
            motion: input.motion,
            encode: self.settings.tonemap.encode,
            eye: input.eye,
            sun: sun.map(|s| sun_screen(input.view_projection, input.eye, s.direction)).unwrap_or(SunScreen::HIDDEN),
            sun_color: sun.map(|s| s.color * s.intensity).unwrap_or_default(),
            frame_time: self.frame_time,
        };
        let mut timer = StageTimer(timer);
        for (i, s) in self.stages.iter_mut().enumerate() {
            if let (false, Some(s)) = (on[i], s.as_mut()) {
                s.idle();
            }
        }
        let of_slot = |slot: Slot| -> Vec<usize> {
            (0..STAGES.len()).filter(|&i| on[i] && STAGES[i].info.slot == slot).collect()
        };
        let (hdrs, displays) = (of_slot(Slot::Hdr), of_slot(Slot::Display));
        for (n, &i) in hdrs.iter().enumerate() {
            let dst = &self.hdr[n % 2];
            let stage = self.stages[i].as_mut().expect("created by ensure");
            timer.time(STAGES[i].info.passes[0], || stage.hdr(&frame, frame.color, dst))?;
            frame.color = dst.color(0);
        }
        {
            let (mut layers, mut exposure) = (Vec::new(), None);
            for (i, s) in self.stages.iter_mut().enumerate() {
                match (on[i], STAGES[i].info.slot, s.as_mut()) {
                    (true, Slot::Layer, Some(s)) => layers.extend(s.layer(&frame, &mut timer)?),
                    (true, Slot::Meter, Some(s)) => exposure = s.meter(&frame, &mut timer)?.or(exposure),
                    _ => {}
                }
            }
            let layers = Layers::new(layers)?;
            let tonemapped = if displays.is_empty() { output } else { &self.ldr[0] };
            let tonemap = &mut self.tonemap;
            timer.time("tonemap", || tonemap.apply_metered(frame.color, &layers, exposure, tonemapped))?;
        }
        for (n, &i) in displays.iter().enumerate() {
            let src = &self.ldr[n % 2];
            let dst = if n + 1 == displays.len() { output } else { &self.ldr[(n + 1) % 2] };
            let stage = self.stages[i].as_mut().expect("created by ensure");
            timer.time(STAGES[i].info.passes[0], || stage.display(&frame, src.color(0), dst))?;
        }
        Ok(())
    }
}

/// The input must match the chain's size, and the depth the colour's.
fn check_input(input: &PostInput, size: (u32, u32)) -> Result<()> {
    let bad = |what: &str, got: (u32, u32)| {
        Err(glfx_gl::GlError::Invalid {
            what: format!("post chain input {what}"),
            message: format!("is {}x{}, the chain is {}x{} (call resize)", got.0, got.1, size.0, size.1),
        }
        .into())
    };
    if input.color.size() != size {
        return bad("colour", input.color.size());
    }
    if let Some(d) = input.depth.map(|d| d.texture) {
        if d.size() != size {
            return bad("depth", d.size());
        }
        if !matches!(d.desc().format, TextureFormat::Depth24 | TextureFormat::Depth32f) {
            return Err(glfx_gl::GlError::Invalid {
                what: "post chain input depth".into(),
                message: format!("format {:?} is not a depth format", d.desc().format),
            }
            .into());
        }
    }
    Ok(())
}
