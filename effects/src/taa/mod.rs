//! # TAA: temporal anti-aliasing
//!
//! A post-chain display stage over the tone-mapped, display-encoded image. The host moves its
//! projection by a sub-pixel jitter each frame (Halton(2, 3), [`TaaSettings::jitter`], via
//! [`crate::post::PostChain::jitter`] and [`glfx_core::Camera::jittered`]) and passes the
//! jitter it used and its unjittered view-projection in [`crate::post::PostInput`]; TAA keeps
//! the previous output (RGBA16F) and the previous view-projection, reprojects each pixel from
//! the nearest depth of its 3×3 neighbourhood and the camera motion (or from the host's motion
//! vector where one is written: moving objects), clips the history to the neighbourhood's
//! YCoCg box, and blends it with the current sample by [`TaaSettings::feedback`]. A still
//! camera thus accumulates the jittered samples into a supersampled image; history that
//! falls off the screen or follows a cut is dropped.
//!
//! Two passes: the resolve into the new history, and a copy of it into the output.
//!
//! References: B. Karis, "High Quality Temporal Supersampling" (SIGGRAPH 2014 course);
//! L. Pedersen, "Temporal Reprojection Anti-Aliasing in INSIDE" (GDC 2016: clipping toward the
//! box centre); M. Salvi, "An Excursion in Temporal Supersampling" (GDC 2016); J. Jimenez,
//! "Filmic SMAA" (SIGGRAPH 2016: the 5-tap Catmull-Rom history fetch).

mod settings;
mod stage;

pub use settings::{halton, TaaSettings};

use std::collections::HashMap;

use glam::{Mat4, Vec2};
use glfx_gl::{Context, DebugGroup, Framebuffer, Shader, Texture2D, TextureFormat};

use crate::common::{DepthConvention, FullscreenTriangle};
use crate::post::SceneDepth;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] =
    &[("taa/taa.glsl", include_str!("taa.glsl")), ("taa/output.glsl", include_str!("output.glsl"))];

/// What selects a resolve program: reversed depth, motion vectors, the Catmull-Rom history, a
/// gamma encode, and an RGBA8 input (decoded by table).
type ProgramKey = (bool, bool, bool, bool, bool);

/// One frame's input besides the image: what the resolve reprojects with.
#[derive(Clone, Copy)]
pub struct TaaFrame<'a> {
    /// This frame's depth, of the input's size. Read by `textureGather` with the texture's own
    /// wrap mode: clamp to the edge, as glfx's targets and borrowed textures are sampled.
    pub depth: SceneDepth<'a>,
    /// Moving objects' screen motion (`rg = uv_prev - uv_curr`, `a = 1` where written), or
    /// `None`: everything moves with the camera.
    pub motion: Option<&'a Texture2D>,
    /// The camera's world → clip matrix without the jitter.
    pub view_projection: Mat4,
    /// The jitter this frame was rendered with, in pixels (x right, y up).
    pub jitter: Vec2,
    /// The input's display encode: `pow(x, 1/g)` with this `g`, or `None` for exact sRGB.
    pub gamma: Option<f32>,
}

/// The TAA resolve and its history.
pub struct Taa {
    ctx: Context,
    size: (u32, u32),
    settings: TaaSettings,
    programs: HashMap<ProgramKey, Shader>,
    /// The output encode, by whether it is a gamma power.
    encoders: HashMap<bool, Shader>,
    tri: FullscreenTriangle,
    history: Vec<Framebuffer>,
    /// Which of `history` holds the previous output.
    current: usize,
    /// The previous frame's unjittered view-projection, while its history is usable.
    previous: Option<Mat4>,
}

impl Taa {
    /// Validates `settings` and builds the default program; the two RGBA16F history targets of
    /// `size` are made on the first `apply`.
    pub fn new(ctx: &Context, size: (u32, u32), settings: TaaSettings) -> Result<Taa> {
        let _state = ctx.guard();
        settings.validate()?;
        let mut taa = Taa {
            ctx: ctx.clone(),
            size,
            settings,
            programs: HashMap::new(),
            encoders: HashMap::new(),
            tri: FullscreenTriangle::new(ctx),
            history: Vec::new(),
            current: 0,
            previous: None,
        };
        taa.program((false, false, taa.settings.catmull_rom, false, true))?;
        taa.encoder(false)?;
        Ok(taa)
    }

    /// Drops the history (the next frame starts over) and resizes it.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.history.clear();
        self.previous = None;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &TaaSettings {
        &self.settings
    }

    /// Validates and applies new settings (the history is kept).
    pub fn set_settings(&mut self, settings: TaaSettings) -> Result<()> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// Forgets the history: after a camera cut, or when frames were skipped.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// The resolved history of the last `apply` (RGBA16F, display-encoded).
    pub fn history_texture(&self) -> Option<&Texture2D> {
        self.history.get(self.current).map(|f| f.color(0))
    }

    fn encoder(&mut self, gamma: bool) -> Result<()> {
        if !self.encoders.contains_key(&gamma) {
            let defines = if gamma { vec![("ENCODE_GAMMA", "1".to_string())] } else { Vec::new() };
            self.encoders.insert(gamma, crate::shader(&self.ctx, "taa/output.glsl", &defines)?);
        }
        Ok(())
    }

    fn program(&mut self, key: ProgramKey) -> Result<&Shader> {
        if !self.programs.contains_key(&key) {
            let (reversed, motion, catmull_rom, gamma, unorm8) = key;
            let flags = [
                ("DEPTH_REVERSED", reversed),
                ("MOTION", motion),
                ("HISTORY_CATMULL_ROM", catmull_rom),
                ("ENCODE_GAMMA", gamma),
                ("INPUT_UNORM8", unorm8),
            ];
            let defines: Vec<(&str, String)> = flags
                    .into_iter()
                    .filter(|(_, on)| *on)
                    .map(|(d, _)| (d, "1".to_string()))
                    .collect();
            let shader = crate::shader(&self.ctx, "taa/taa.glsl", &defines)?;
            self.programs.insert(key, shader);
        }
        Ok(&self.programs[&key])
    }

    /// Resolves `input` (this frame, display-encoded, the size given to `new`) against the
    /// history into `output`, and keeps the result as the next frame's history.
    pub fn apply(&mut self, input: &Texture2D, frame: &TaaFrame, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        let (w, h) = self.size;
        if w == 0 || h == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        if self.history.is_empty() {
            for label in ["taa-history-a", "taa-history-b"] {
                self.history.push(Framebuffer::color_target(&self.ctx, w, h, TextureFormat::Rgba16f, label)?);
            }
            self.previous = None;
        }
        let _group = DebugGroup::new("taa");
        let reversed = frame.depth.convention == DepthConvention::Reversed;
        let unorm8 = input.desc().format == TextureFormat::Rgba8;
        let key = (reversed, frame.motion.is_some(), self.settings.catmull_rom, frame.gamma.is_some(), unorm8);
        self.encoder(frame.gamma.is_some())?;
        let reproject = reprojection(frame, self.size, self.previous);
        let (feedback, reset) = (self.settings.feedback, self.previous.is_none());
        let next = 1 - self.current;
        self.program(key)?;
        {
            let p = self.programs[&key].bind();
            input.bind(0);
            p.set_i32("u_current", 0);
            self.history[self.current].color(0).bind(1);
            p.set_i32("u_history", 1);
            frame.depth.texture.bind(2);
            p.set_i32("u_depth", 2);
            if let Some(m) = frame.motion {
                m.bind(3);
                p.set_i32("u_motion", 3);
            }
            p.set_mat4("u_reproject", &reproject);
            p.set_vec2("u_jitter_uv", jitter_uv(frame.jitter, self.size));
            p.set_f32("u_feedback", feedback);
            p.set_f32("u_moving_feedback", self.settings.moving_feedback);
            p.set_f32("u_reset", if reset { 1.0 } else { 0.0 });
            if let Some(g) = frame.gamma {
                p.set_f32("u_inv_gamma", 1.0 / g);
            }
            self.tri.draw_to(&self.history[next]);
        }
        {
            let p = self.encoders[&frame.gamma.is_some()].bind();
            self.history[next].color(0).bind(0);
            p.set_i32("u_input", 0);
            if let Some(g) = frame.gamma {
                p.set_f32("u_inv_gamma", 1.0 / g);
            }
            self.tri.draw_to(output);
        }
        self.current = next;
        self.previous = Some(frame.view_projection);
        Ok(())
    }
}

/// The jitter in UV units.
fn jitter_uv(pixels: Vec2, (w, h): (u32, u32)) -> Vec2 {
    pixels / Vec2::new(w.max(1) as f32, h.max(1) as f32)
}

/// The previous frame's clip position of this frame's (jittered) NDC
/// ([`crate::common::projection::reprojection`] of the frame's camera and jitter).
pub fn reprojection(frame: &TaaFrame, size: (u32, u32), previous: Option<Mat4>) -> Mat4 {
    crate::common::projection::reprojection(frame.view_projection, frame.jitter, size, previous)
}
