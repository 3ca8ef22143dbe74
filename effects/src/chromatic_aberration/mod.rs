//! # Chromatic aberration: lateral colour, stated in pixels at the image corner
//!
//! An HDR stage, before bloom and tone mapping: it happens in the lens, so it parts the light
//! the sensor receives. Lateral chromatic aberration is
//! a lens's magnification differing with wavelength: the red image is slightly larger than the
//! green one and the blue one slightly smaller, all about the optical axis. So a point's colours
//! part along the radius, by an amount proportional to its distance from the centre. The one
//! setting is that amount at the image corner, in pixels: red is displaced outward and blue
//! inward by `corner_px` there, and by `corner_px · r / r_corner` at radius `r`. Green stays.
//!
//! Each output pixel `q` takes red from `c + (q - c) / (1 + k)` and blue from `c + (q - c) /
//! (1 - k)`, `c` the image centre and `k = corner_px / r_corner`: the inverse of the two
//! magnifications, so that a point at `p` lands exactly at `c + (p - c)(1 ± k)`. Each channel is
//! read by one `textureGather` of its 2×2 texels, each texel sanitised (NaN to 0, clamped to
//! the fp16 maximum) before the bilinear filter so that a bad texel cannot spread; outside the
//! image the edge texels repeat (clamp to edge, through the pass's own sampler, whatever the
//! input's wrap mode). `k` is at most 0.5, which a target smaller than `4 · corner_px` across
//! reaches.
//!
//! The displacement of a point against its closed form and the cost are in
//! `docs/effects/lens.md`, asserted by `tests/tests/lens.rs`.
//!
//! References: W. J. Smith, "Modern Optical Engineering" (4th ed., 2008), on lateral colour
//! (the chromatic difference of magnification); Bevy's `ChromaticAberration`, for the setting
//! in screen units.

mod settings;
mod stage;

pub use settings::ChromaticAberrationSettings;

use glfx_gl::{Context, DebugGroup, Framebuffer, Sampler, Shader, Texture2D};

use crate::common::FullscreenTriangle;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] =
    &[("chromatic_aberration/chromatic_aberration.glsl", include_str!("chromatic_aberration.glsl"))];

/// The largest `k` (the relative magnification difference) the pass uses.
pub const MAX_MAGNIFICATION: f32 = 0.5;

/// `k`, the red image's magnification over green's minus one (and blue's deficit), for
/// `corner_px` at the corner of a `size` image: `corner_px` over the half diagonal, at most
/// [`MAX_MAGNIFICATION`]. 0 for an empty image.
pub fn magnification(corner_px: f32, size: (u32, u32)) -> f32 {
    let half_diagonal = 0.5 * ((size.0 as f32).powi(2) + (size.1 as f32).powi(2)).sqrt();
    if half_diagonal > 0.0 {
        (corner_px / half_diagonal).clamp(0.0, MAX_MAGNIFICATION)
    } else {
        0.0
    }
}

/// The chromatic aberration pass.
pub struct ChromaticAberration {
    ctx: Context,
    size: (u32, u32),
    settings: ChromaticAberrationSettings,
    shader: Shader,
    sampler: Sampler,
    tri: FullscreenTriangle,
}

impl ChromaticAberration {
    /// Validates `settings` and builds the pass.
    pub fn new(ctx: &Context, size: (u32, u32), settings: ChromaticAberrationSettings) -> Result<ChromaticAberration> {
        let _state = ctx.guard();
        settings.validate()?;
        let shader = crate::shader(ctx, "chromatic_aberration/chromatic_aberration.glsl", &[])?;
        let (sampler, tri) = (Sampler::raw(ctx), FullscreenTriangle::new(ctx));
        Ok(ChromaticAberration { ctx: ctx.clone(), size, settings, shader, sampler, tri })
    }

    /// Records the new size.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &ChromaticAberrationSettings {
        &self.settings
    }

    /// Validates and applies new settings (on error nothing changes).
    pub fn set_settings(&mut self, settings: ChromaticAberrationSettings) -> Result<()> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// Parts the colours of `input` (linear HDR, the size given to `new`) into `output` (its
    /// viewport, of the same size; RGBA16F or wider).
    pub fn apply(&mut self, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("chromatic-aberration");
        let p = self.shader.bind();
        input.bind(0);
        self.sampler.bind(0);
        p.set_i32("u_input", 0);
        p.set_f32("u_k", magnification(self.settings.corner_px, self.size));
        self.tri.draw_to(output);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{magnification, MAX_MAGNIFICATION};

    #[test]
    fn the_magnification_puts_corner_px_at_the_corner_and_stays_bounded() {
        let (w, h) = (1280u32, 720u32);
        let r = 0.5 * ((w * w + h * h) as f32).sqrt();
        let k = magnification(3.0, (w, h));
        assert!((r * k - 3.0).abs() < 1e-4, "{}", r * k);
        assert_eq!(magnification(0.0, (w, h)), 0.0);
        assert_eq!(magnification(32.0, (1, 1)), MAX_MAGNIFICATION);
        assert_eq!(magnification(2.0, (0, 0)), 0.0);
        assert_eq!(magnification(2.0, (0, 5)), 0.8f32.min(MAX_MAGNIFICATION));
    }
}
