//! # The post-processing chain
//!
//! bloom → light scattering → lens flare → tone mapping and the display encode, assembled the
//! way a host wants it: hand [`PostChain::apply`] the scene's linear HDR colour (and depth, for
//! the effects that need it) and an output framebuffer, your own or borrowed.
//!
//! **Folded composites.** Bloom renders its reduced-resolution bloom texture, scattering its
//! reduced-resolution rays, the flare draws its sprites over black into its lens target (a clear
//! and the sprites' own pixels); then one full-resolution pass adds all three to the input and
//! tone maps the sum
//! ([`crate::tonemap::Tonemap::apply_layers`]). The unfolded chain ran a full-resolution
//! composite per effect and rounded each intermediate to fp16; this one has no intermediate HDR
//! image at all. The math is the effects' own composites, in the same order.
//!
//! Nothing is made before it is needed: each effect is created on the first frame that enables
//! it, and an enabled effect with nothing to show (scattering or flare with the sun off screen
//! or behind a wall) runs no pass and adds no shader code (each layer is a `#define`).
//! Scattering and flare need the scene depth; without it they are skipped. A reverse-Z depth
//! buffer works as well as GL's default one: [`SceneDepth::reversed`] says which value is the
//! sky, and the frame is the same.
//!
//! The whole chain runs under one [`glfx_gl::StateGuard`]: the host's GL state is recorded once
//! and restored once per [`PostChain::apply`], however many passes run.

mod settings;

pub use crate::common::DepthConvention;
pub use settings::{PostFeatures, PostSettings};

use glfx_core::Sun;
use glfx_gl::{Context, Framebuffer, PassTimer, Texture2D, TextureFormat};

use crate::tonemap::{Layer, Layers};
use glam::{Mat4, Vec3};

use crate::bloom::Bloom;
use crate::common::sun::{sun_screen, SunScreen};
use crate::flare::Flare;
use crate::scattering::Scattering;
use crate::tonemap::{Operator, Tonemap, View};
use crate::Result;

/// One frame's input to the chain.
#[derive(Clone, Copy)]
pub struct PostInput<'a> {
    /// The scene's linear HDR colour, of the chain's size. Owned or borrowed; never written.
    pub color: &'a Texture2D,
    /// The scene depth of the same size and its convention, for light scattering and the
    /// flare's occlusion query. `None` skips both.
    pub depth: Option<SceneDepth<'a>>,
    /// The camera's world → clip matrix.
    pub view_projection: Mat4,
    /// The camera position in world space.
    pub eye: Vec3,
    /// The sun. `None`, or a sun on or below the horizon, shows no rays and no flare.
    pub sun: Option<Sun>,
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
    bloom: Option<Bloom>,
    scattering: Option<Scattering>,
    flare: Option<Flare>,
    /// A depth-only FBO over the input depth texture (for the flare's query), by texture name.
    depth_fbo: Option<(u32, Framebuffer)>,
    tonemap: Tonemap,
}

/// Runs `f`, timed under `name` when a timer is given.
fn timed<R>(timer: &mut Option<&mut PassTimer>, name: &str, f: impl FnOnce() -> R) -> R {
    match timer {
        Some(t) => t.time(name, f),
        None => f(),
    }
}

impl PostChain {
    /// Validates the settings and builds the tone mapper; the other effects and the ping-pong
    /// targets are created on first use. A zero dimension makes `apply` do nothing until resized.
    pub fn new(ctx: &Context, size: (u32, u32), settings: PostSettings) -> Result<PostChain> {
        let _state = ctx.guard();
        settings.validate()?;
        let tonemap = Tonemap::new(ctx, size, settings.tonemap.clone())?;
        Ok(PostChain {
            ctx: ctx.clone(),
            size,
            settings,
            bloom: None,
            scattering: None,
            flare: None,
            depth_fbo: None,
            tonemap,
        })
    }

    /// Resizes every live effect.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        let _state = self.ctx.guard();
        self.size = size;
        self.depth_fbo = None;
        self.tonemap.resize(size)?;
        if let Some(b) = &mut self.bloom {
            b.resize(size)?;
        }
        if let Some(s) = &mut self.scattering {
            s.resize(size)?;
        }
        if let Some(f) = &mut self.flare {
            f.resize(size)?;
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

    /// Turns effects on or off. Off costs nothing: no pass runs, and an effect never enabled was
    /// never created.
    pub fn set_features(&mut self, features: PostFeatures) {
        self.settings.features = features;
    }

    /// Bloom strength (mip chain: the mix factor; Gaussian: the additive weight), `[0, 1]` for
    /// the mix. Applies to the live bloom, if any, and to one created later.
    pub fn set_bloom_strength(&mut self, strength: f32) -> Result<()> {
        let mut s = self.settings.bloom.clone();
        s.strength = strength;
        s.validate()?;
        if let Some(b) = &mut self.bloom {
            b.set_strength(strength)?;
        }
        self.settings.bloom = s;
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

    /// The bloom effect, once the chain has created it.
    pub fn bloom(&self) -> Option<&Bloom> {
        self.bloom.as_ref()
    }

    /// The light-scattering effect, once created.
    pub fn scattering(&self) -> Option<&Scattering> {
        self.scattering.as_ref()
    }

    /// The lens flare, once created.
    pub fn flare(&self) -> Option<&Flare> {
        self.flare.as_ref()
    }

    /// The tone mapper.
    pub fn tonemap(&mut self) -> &mut Tonemap {
        &mut self.tonemap
    }

    /// Runs the enabled effects on `input` and tone-maps the result into `output`.
    pub fn apply(&mut self, input: &PostInput, output: &Framebuffer) -> Result<()> {
        self.run(input, output, None)
    }

    /// [`PostChain::apply`], timing each pass with `timer` ("bloom", "scattering",
    /// "flare-query", "flare", "tonemap").
    pub fn apply_timed(&mut self, input: &PostInput, output: &Framebuffer, timer: &mut PassTimer) -> Result<()> {
        self.run(input, output, Some(timer))
    }

    fn ensure(&mut self, depth: Option<SceneDepth>) -> Result<()> {
        let (ctx, size, f) = (&self.ctx, self.size, self.settings.features);
        if f.bloom && self.bloom.is_none() {
            self.bloom = Some(Bloom::new(ctx, size, self.settings.bloom.clone())?);
        }
        if f.scattering && self.scattering.is_none() {
            self.scattering = Some(Scattering::new(ctx, size, self.settings.scattering.clone())?);
        }
        if f.flare && self.flare.is_none() {
            self.flare = Some(Flare::new(ctx, size, self.settings.flare.clone())?);
        }
        if let (Some(s), Some(d)) = (self.scattering.as_mut(), depth) {
            s.set_depth_convention(d.convention)?;
        }
        if let (Some(fl), Some(d)) = (self.flare.as_mut(), depth) {
            fl.set_depth_convention(d.convention);
        }
        if let (true, Some(d)) = (f.flare, depth.map(|d| d.texture)) {
            if self.depth_fbo.as_ref().is_none_or(|(id, _)| *id != d.id()) {
                let (w, h) = d.size();
                let view = Texture2D::borrowed(ctx, d.id(), w, h, d.desc().format)?;
                self.depth_fbo = Some((d.id(), Framebuffer::new(ctx, vec![], Some(view), "post-scene-depth")?));
            }
        }
        Ok(())
    }

    fn run(&mut self, input: &PostInput, output: &Framebuffer, mut timer: Option<&mut PassTimer>) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        check_input(input, self.size)?;
        self.ensure(input.depth)?;
        let f = self.settings.features;
        let sun = input.sun.filter(|s| s.is_above_horizon());
        let screen =
            sun.map(|s| sun_screen(input.view_projection, input.eye, s.direction)).unwrap_or(SunScreen::HIDDEN);
        let sun_color = sun.map(|s| s.color * s.intensity).unwrap_or_default();
        let bloom = match (f.bloom, self.bloom.as_mut()) {
            (true, Some(b)) => {
                let blend = b.blend();
                timed(&mut timer, "bloom", || b.render(input.color)).map(|t| (t, blend))
            }
            _ => None,
        };
        let rays = match (f.scattering, self.scattering.as_mut(), input.depth.map(|d| d.texture)) {
            (true, Some(s), Some(depth)) if s.is_visible(&screen) => {
                timed(&mut timer, "scattering", || s.render_rays(depth, &screen, sun_color))
            }
            _ => None,
        };
        let lens = match (f.flare, self.flare.as_mut(), self.depth_fbo.as_ref()) {
            (true, Some(fl), Some((_, depth_fb))) => {
                timed(&mut timer, "flare-query", || fl.query_visibility(depth_fb, &screen));
                if fl.is_visible(&screen) {
                    timed(&mut timer, "flare", || fl.render_lens(&screen, sun_color))?
                } else {
                    None
                }
            }
            _ => None,
        };
        let rays = rays.map(|t| (t, Scattering::LAYER));
        let lens = lens.map(|t| (t, Flare::LAYER));
        let layers = Layers::new([bloom, rays, lens].into_iter().flatten().map(|(texture, op)| Layer { texture, op }))?;
        let tonemap = &mut self.tonemap;
        timed(&mut timer, "tonemap", || tonemap.apply_layers(input.color, &layers, output))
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
