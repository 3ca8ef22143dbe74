//! # Motion blur: McGuire et al.'s reconstruction filter, with tile maxima
//!
//! An HDR stage before bloom and tone mapping: a point blurs over `shutter_angle / 360` of its
//! motion from the previous frame to this one, centred on the rendered instant, as a film
//! camera's rotary shutter exposes it. The motion is the camera's (the depth reprojected into
//! the previous frame's camera) or, where the host drew one, a moving object's own motion vector
//! ([`crate::post::PostInput::motion`], the one TAA reads).
//!
//! Four passes:
//! 1. **Velocity.** Each pixel's blur vector (half its motion during the exposure, in pixels,
//!    shortened to `max_blur_px`) and linear depth, RGBA16F.
//! 2. **Tile max.** The longest vector in each `max_blur_px`² tile.
//! 3. **Neighbour max.** The longest of the 3×3 tiles around: no blur reaches a pixel from
//!    farther away.
//! 4. **Reconstruction.** Up to `samples` pixels (at most two a pixel) along the
//!    neighbourhood's longest vector, gathered as McGuire et al. (2012) do, each weighted by
//!    the share of the shutter it covers the pixel: by its own sweep when in front, by the
//!    pixel's sweep uncovering it when behind. A moving object blurs over a still background,
//!    and a still object in front of a moving background stays sharp. Where the neighbourhood
//!    moves less than half a pixel the colour is copied.
//!
//! A frame whose camera did not move and that has no moving object runs one copy instead. The
//! result against the average of renders over the shutter interval, per preset, and the cost
//! are in `docs/effects/motion_blur.md`, asserted by `tests/tests/motion_blur.rs`.
//!
//! References: M. McGuire, P. Hennessy, M. Bukowski and B. Osman, "A Reconstruction Filter for
//! Plausible Motion Blur" (I3D 2012); J. Jimenez, "Next Generation Post Processing in Call of
//! Duty: Advanced Warfare" (SIGGRAPH 2014), on its interleaved gradient noise; Haeberli and
//! Akeley, "The Accumulation Buffer" (SIGGRAPH 1990), on the reference.

mod settings;
mod stage;

pub use settings::MotionBlurSettings;

use glam::{Mat4, Vec2};
use glfx_gl::{Context, DebugGroup, Framebuffer, Shader, Texture2D, TextureFormat};

use crate::common::projection::{depth_params, reprojection};
use crate::common::{DepthConvention, FullscreenTriangle};
use crate::post::SceneDepth;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("motion_blur/velocity.glsl", include_str!("velocity.glsl")),
    ("motion_blur/tiles.glsl", include_str!("tiles.glsl")),
    ("motion_blur/reconstruct.glsl", include_str!("reconstruct.glsl")),
];

/// One frame of motion blur's input.
#[derive(Clone, Copy)]
pub struct MotionBlurInput<'a> {
    /// The scene's linear HDR colour.
    pub color: &'a Texture2D,
    /// The scene depth and its convention, of the colour's size.
    pub depth: SceneDepth<'a>,
    /// Moving objects' motion (`rg = uv_prev - uv_curr`, `a = 1` where written), or `None`.
    pub motion: Option<&'a Texture2D>,
    /// This frame's world → clip matrix, without the jitter.
    pub view_projection: Mat4,
    /// The sub-pixel jitter the depth was rendered with, in pixels.
    pub jitter: Vec2,
    /// The previous frame's world → clip matrix, without its jitter; `None`: the camera did not
    /// move (the first frame, or after a cut).
    pub previous: Option<Mat4>,
}

/// The passes' programs and their targets.
pub struct MotionBlur {
    ctx: Context,
    size: (u32, u32),
    settings: MotionBlurSettings,
    /// The velocity pass by (object motion, reverse-Z).
    velocity: [[Option<Shader>; 2]; 2],
    tile_max: Option<Shader>,
    neighbor_max: Option<Shader>,
    reconstruct: Option<Shader>,
    copy: Shader,
    /// Velocity (full size), tile max and neighbour max (tile size).
    targets: Option<[Framebuffer; 3]>,
    /// The view-projection of the last frame the stage ran, for the next one's camera motion.
    previous: Option<Mat4>,
    tri: FullscreenTriangle,
}

impl MotionBlur {
    /// Validates `settings` and builds the copy; the other passes and the targets are made on
    /// the first frame with motion.
    pub fn new(ctx: &Context, size: (u32, u32), settings: MotionBlurSettings) -> Result<MotionBlur> {
        let _state = ctx.guard();
        settings.validate()?;
        Ok(MotionBlur {
            ctx: ctx.clone(),
            size,
            settings,
            velocity: Default::default(),
            tile_max: None,
            neighbor_max: None,
            reconstruct: None,
            copy: crate::shader(ctx, "motion_blur/reconstruct.glsl", &[("COPY", "1".to_string())])?,
            targets: None,
            previous: None,
            tri: FullscreenTriangle::new(ctx),
        })
    }

    /// Follows the frame's size (the targets are remade on the next frame with motion).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.targets = None;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &MotionBlurSettings {
        &self.settings
    }

    /// Validates and applies new settings (on error nothing changes); a new sample count or
    /// tile size rebuilds the passes that depend on it.
    pub fn set_settings(&mut self, settings: MotionBlurSettings) -> Result<()> {
        settings.validate()?;
        if settings.max_blur_px != self.settings.max_blur_px {
            (self.tile_max, self.targets) = (None, None);
        }
        if settings.samples != self.settings.samples || settings.max_blur_px != self.settings.max_blur_px {
            self.reconstruct = None;
        }
        self.settings = settings;
        Ok(())
    }

    /// Forgets the previous camera: the next frame blurs only its moving objects (after a cut).
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// The stage's own step: blurs `input` by this frame's motion against the camera of the last
    /// frame it ran ([`MotionBlur::reset`] forgets it), then remembers this frame's camera.
    pub fn blur_frame(&mut self, input: &MotionBlurInput, output: &Framebuffer) -> Result<()> {
        let input = MotionBlurInput { previous: self.previous, ..*input };
        self.apply(&input, output)?;
        self.previous = Some(input.view_projection);
        Ok(())
    }

    /// Blurs `input.color` by its motion into `output` (RGBA16F or wider, its viewport of the
    /// input's size). With no camera motion (`previous` `None` or equal to `view_projection`)
    /// and no motion texture, or a shutter of 0, the colour is copied.
    pub fn apply(&mut self, input: &MotionBlurInput, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        let (w, h) = self.size;
        if w == 0 || h == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("motion-blur");
        let still = input.previous.is_none_or(|p| p == input.view_projection) && input.motion.is_none();
        if still || self.settings.shutter_angle == 0.0 {
            let p = self.copy.bind();
            input.color.bind(0);
            p.set_i32("u_color", 0);
            self.tri.draw_to(output);
            return Ok(());
        }
        let (object_motion, reversed) = (input.motion.is_some(), input.depth.convention == DepthConvention::Reversed);
        self.ensure(object_motion, reversed)?;
        let [velocity, tiles, neighbors] = self.targets.as_ref().expect("made by ensure");
        {
            let p = self.velocity[usize::from(object_motion)][usize::from(reversed)].as_ref().expect("built").bind();
            input.depth.texture.bind(0);
            p.set_i32("u_depth", 0);
            if let Some(m) = input.motion {
                m.bind(1);
                p.set_i32("u_motion", 1);
            }
            let (p22, p32) = depth_params(input.view_projection).unwrap_or((1.0, 1.0));
            p.set_f32("u_p22", p22);
            p.set_f32("u_p32", p32);
            p.set_f32("u_far_cap", 1e7);
            let reproject = reprojection(input.view_projection, input.jitter, self.size, input.previous);
            p.set_mat4("u_reproject", &reproject);
            let scale = Vec2::new(w as f32, h as f32) * (self.settings.shutter_angle / 360.0 * 0.5);
            p.set_vec2("u_scale", scale);
            p.set_f32("u_max", self.settings.max_blur_px as f32);
            self.tri.draw_to(velocity);
        }
        for (shader, src, dst) in [(&self.tile_max, velocity, tiles), (&self.neighbor_max, tiles, neighbors)] {
            let p = shader.as_ref().expect("built").bind();
            src.color(0).bind(0);
            p.set_i32("u_input", 0);
            self.tri.draw_to(dst);
        }
        let p = self.reconstruct.as_ref().expect("built").bind();
        input.color.bind(0);
        velocity.color(0).bind(1);
        neighbors.color(0).bind(2);
        p.set_i32("u_color", 0);
        p.set_i32("u_velocity", 1);
        p.set_i32("u_neighbor", 2);
        self.tri.draw_to(output);
        Ok(())
    }

    /// Builds the programs and targets a frame with motion needs and that are not built yet.
    fn ensure(&mut self, object_motion: bool, reversed: bool) -> Result<()> {
        let tile = self.settings.max_blur_px;
        let velocity = &mut self.velocity[usize::from(object_motion)][usize::from(reversed)];
        if velocity.is_none() {
            let mut defines = Vec::new();
            if object_motion {
                defines.push(("OBJECT_MOTION", "1".to_string()));
            }
            if reversed {
                defines.push(("DEPTH_REVERSED", "1".to_string()));
            }
            *velocity = Some(crate::shader(&self.ctx, "motion_blur/velocity.glsl", &defines)?);
        }
        if self.tile_max.is_none() {
            let defines = [("TILE_MAX", "1".to_string()), ("TILE", tile.to_string())];
            self.tile_max = Some(crate::shader(&self.ctx, "motion_blur/tiles.glsl", &defines)?);
        }
        if self.neighbor_max.is_none() {
            self.neighbor_max = Some(crate::shader(&self.ctx, "motion_blur/tiles.glsl", &[])?);
        }
        if self.reconstruct.is_none() {
            let defines = [("SAMPLES", self.settings.samples.to_string()), ("TILE", tile.to_string())];
            self.reconstruct = Some(crate::shader(&self.ctx, "motion_blur/reconstruct.glsl", &defines)?);
        }
        if self.targets.is_none() {
            let (w, h) = self.size;
            let (tw, th) = (w.div_ceil(tile), h.div_ceil(tile));
            let f = TextureFormat::Rgba16f;
            self.targets = Some([
                Framebuffer::color_target(&self.ctx, w, h, f, "motion-blur-velocity")?,
                Framebuffer::color_target(&self.ctx, tw, th, f, "motion-blur-tile-max")?,
                Framebuffer::color_target(&self.ctx, tw, th, f, "motion-blur-neighbor-max")?,
            ]);
        }
        Ok(())
    }

    /// The velocity target (blur vectors and linear depth), once a frame with motion made it.
    pub fn velocity_texture(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t[0].color(0))
    }
}
