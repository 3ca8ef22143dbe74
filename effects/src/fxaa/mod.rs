//! # FXAA: fast approximate anti-aliasing
//!
//! A post-chain display stage over the tone-mapped, display-encoded image: per pixel, the luma
//! contrast of its 4 neighbours decides whether it is on an edge; if so, the 3×3 neighbourhood
//! gives the edge's direction, a search along the edge (the preset's step table,
//! [`FxaaPreset`]) finds its ends, and the pixel is resampled across the edge by its distance
//! to the nearer end, or by the sub-pixel low-pass term when that is larger. One full-screen
//! pass, 9 to 33 bilinear fetches a pixel; no depth, no history.
//!
//! The error against 4×4 supersampling and the cost, per preset, are in `docs/effects/aa.md`
//! and asserted by `demo/tests/aa.rs`.
//!
//! References: T. Lottes, "FXAA" (NVIDIA white paper, 2009) and FXAA 3.11 (2011), the
//! quality variant's algorithm, presets and tunables.

mod settings;
mod stage;

pub use settings::{FxaaPreset, FxaaSettings};

use glfx_gl::{Context, DebugGroup, Framebuffer, Shader, Texture2D};

use crate::common::FullscreenTriangle;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[("fxaa/fxaa.glsl", include_str!("fxaa.glsl"))];

/// The FXAA pass.
pub struct Fxaa {
    ctx: Context,
    size: (u32, u32),
    settings: FxaaSettings,
    shader: Shader,
    tri: FullscreenTriangle,
}

impl Fxaa {
    /// Validates `settings` and builds the preset's program. FXAA keeps no targets: `size` is
    /// only recorded (a zero dimension makes `apply` do nothing).
    pub fn new(ctx: &Context, size: (u32, u32), settings: FxaaSettings) -> Result<Fxaa> {
        let _state = ctx.guard();
        settings.validate()?;
        let shader = crate::shader(ctx, "fxaa/fxaa.glsl", &settings.defines())?;
        Ok(Fxaa { ctx: ctx.clone(), size, settings, shader, tri: FullscreenTriangle::new(ctx) })
    }

    /// Records the new size.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &FxaaSettings {
        &self.settings
    }

    /// Validates and applies new settings (a new preset rebuilds the program; on error nothing
    /// changes).
    pub fn set_settings(&mut self, settings: FxaaSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        if settings.preset != self.settings.preset {
            self.shader = crate::shader(&self.ctx, "fxaa/fxaa.glsl", &settings.defines())?;
        }
        self.settings = settings;
        Ok(())
    }

    /// Anti-aliases `input` (display-encoded LDR, bilinear-filtered, the size given to `new`)
    /// into `output` (its viewport, of the same size).
    pub fn apply(&mut self, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("fxaa");
        let s = &self.settings;
        let p = self.shader.bind();
        input.bind(0);
        p.set_i32("u_input", 0);
        p.set_f32("u_subpixel", s.subpixel);
        p.set_f32("u_edge_threshold", s.edge_threshold);
        p.set_f32("u_edge_threshold_min", s.edge_threshold_min);
        self.tri.draw_to(output);
        Ok(())
    }
}
