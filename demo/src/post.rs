//! The post-processing chain: bloom → light scattering → lens flare → tone mapping + gamma.
//! Each effect reads the previous result and writes the next of two HDR ping-pong targets; a
//! disabled effect (or one with nothing to show, like scattering with the sun off-screen) runs
//! no pass and allocates nothing.

use anyhow::Result;
use gfx_core::{Camera, Scene};
use gfx_gl::{Context, Framebuffer, PassTimer, Texture2D};

use effects::bloom::{Bloom, BloomSettings};
use effects::common::sun::{sun_screen, SunScreen};
use effects::debug::OverlayMode;
use effects::flare::{Flare, FlareSettings};
use effects::hdr::{HdrFormat, HdrTarget};
use effects::scattering::{Scattering, ScatteringSettings};
use effects::tonemap::{Operator, Tonemap, TonemapSettings, View};

use crate::debug_views::Shown;

/// Which post effects run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PostFeatures {
    /// Bloom.
    pub bloom: bool,
    /// Volumetric light scattering.
    pub scattering: bool,
    /// Lens flare.
    pub flare: bool,
}

/// Settings of every post effect (from the quality preset and the CLI).
#[derive(Clone, Debug)]
pub struct PostSettings {
    /// Bloom.
    pub bloom: BloomSettings,
    /// Light scattering.
    pub scattering: ScatteringSettings,
    /// Lens flare.
    pub flare: FlareSettings,
    /// Tone mapping and gamma.
    pub tonemap: TonemapSettings,
    /// The HDR target's format.
    pub hdr_format: HdrFormat,
}

/// The chain's targets and effects.
pub struct PostChain {
    ctx: Context,
    size: (u32, u32),
    settings: PostSettings,
    ping: Vec<Framebuffer>,
    bloom: Option<Bloom>,
    scattering: Option<Scattering>,
    flare: Option<Flare>,
    tonemap: Tonemap,
}

fn ping_targets(ctx: &Context, size: (u32, u32), format: HdrFormat) -> Result<Vec<Framebuffer>> {
    (0..2)
        .map(|i| {
            let label = format!("post-ping-{i}");
            Ok(Framebuffer::color_target(ctx, size.0, size.1, format.texture_format(), &label)?)
        })
        .collect()
}

/// The chain's current image: the HDR target (`None`) or ping target `i`.
fn pick<'a>(hdr: &'a HdrTarget, ping: &'a [Framebuffer], src: Option<usize>) -> &'a Texture2D {
    src.map_or(hdr.color(), |i| ping[i].color(0))
}

impl PostChain {
    /// Builds the tone mapper; the other effects are created on first use.
    pub fn new(ctx: &Context, size: (u32, u32), settings: PostSettings) -> Result<PostChain> {
        let tonemap = Tonemap::new(ctx, size, settings.tonemap.clone())?;
        Ok(PostChain {
            ctx: ctx.clone(),
            size,
            settings,
            ping: Vec::new(),
            bloom: None,
            scattering: None,
            flare: None,
            tonemap,
        })
    }

    /// Resizes every live effect and target (a zero size is passed on: the effects skip).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.ping.clear();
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

    /// Switches to the next tone-mapping operator; returns it.
    pub fn next_operator(&mut self) -> Result<Operator> {
        let all = Operator::ALL;
        let i = all.iter().position(|o| *o == self.settings.tonemap.operator).unwrap_or(0);
        self.settings.tonemap.operator = all[(i + 1) % all.len()];
        self.tonemap.set_settings(self.settings.tonemap.clone())?;
        Ok(self.settings.tonemap.operator)
    }

    /// Toggles the NaN/Inf debug view of the tone mapper's input; returns whether it is on.
    pub fn toggle_nan_view(&mut self) -> Result<bool> {
        let t = &mut self.settings.tonemap;
        t.view = if t.view == View::NanInf { View::Tonemapped } else { View::NanInf };
        self.tonemap.set_settings(t.clone())?;
        Ok(t.view == View::NanInf)
    }

    fn ensure(&mut self, f: PostFeatures) -> Result<()> {
        let (ctx, size) = (&self.ctx, self.size);
        if (f.bloom || f.scattering || f.flare) && self.ping.is_empty() {
            self.ping = ping_targets(ctx, size, self.settings.hdr_format)?;
        }
        if f.bloom && self.bloom.is_none() {
            self.bloom = Some(Bloom::new(ctx, size, self.settings.bloom.clone())?);
        }
        if f.scattering && self.scattering.is_none() {
            self.scattering = Some(Scattering::new(ctx, size, self.settings.scattering.clone())?);
        }
        if f.flare && self.flare.is_none() {
            self.flare = Some(Flare::new(ctx, size, self.settings.flare.clone())?);
        }
        Ok(())
    }

    /// Runs the enabled effects on `hdr` and tone-maps the result into `ldr`.
    pub fn run(
        &mut self,
        timer: &mut PassTimer,
        hdr: &HdrTarget,
        scene: &Scene,
        camera: &Camera,
        f: PostFeatures,
        ldr: &Framebuffer,
    ) -> Result<()> {
        self.ensure(f)?;
        let sun = scene.sun.filter(|s| s.is_above_horizon());
        let screen = sun
            .map(|s| sun_screen(camera.view_projection(), camera.position, s.direction))
            .unwrap_or(SunScreen::HIDDEN);
        let sun_color = sun.map(|s| s.color * s.intensity).unwrap_or_default();
        // `src` None = the HDR target; Some(i) = ping target i.
        let mut src: Option<usize> = None;
        let next = |src: Option<usize>| src.map_or(0, |i| 1 - i);
        if let (true, Some(b)) = (f.bloom, self.bloom.as_mut()) {
            let (i, o) = (pick(hdr, &self.ping, src), next(src));
            timer.time("bloom", || b.apply(i, &self.ping[o]));
            src = Some(o);
        }
        if let (true, Some(s)) = (f.scattering, self.scattering.as_mut()) {
            if s.is_visible(&screen) {
                let (i, o) = (pick(hdr, &self.ping, src), next(src));
                timer.time("scattering", || s.apply(i, hdr.depth(), &screen, sun_color, &self.ping[o]));
                src = Some(o);
            }
        }
        if let (true, Some(fl)) = (f.flare, self.flare.as_mut()) {
            timer.time("flare-query", || fl.query_visibility(hdr.framebuffer(), &screen));
            if fl.is_visible(&screen) {
                let (i, o) = (pick(hdr, &self.ping, src), next(src));
                timer.time("flare", || fl.apply(i, &screen, sun_color, &self.ping[o]));
                src = Some(o);
            }
        }
        let (i, tonemap) = (pick(hdr, &self.ping, src), &mut self.tonemap);
        timer.time("tonemap", || tonemap.apply(i, ldr));
        Ok(())
    }

    /// Intermediate buffers for the debug overlay.
    pub fn shown(&self) -> Vec<Shown<'_>> {
        let mut v = Vec::new();
        if let Some(t) = self.bloom.as_ref().and_then(|b| b.bright_texture()) {
            v.push(Shown { name: "bright pass", texture: t, mode: OverlayMode::Color { scale: 1.0 } });
        }
        if let Some(t) = self.scattering.as_ref().and_then(|s| s.occlusion_texture()) {
            v.push(Shown { name: "light / occlusion", texture: t, mode: OverlayMode::Color { scale: 1.0 } });
        }
        if let Some(t) = self.bloom.as_ref().and_then(|b| b.mip_textures().get(2).copied()) {
            v.push(Shown { name: "bloom mip 2", texture: t, mode: OverlayMode::Color { scale: 4.0 } });
        }
        v
    }
}
