//! The HDR render target: a framebuffer with a floating-point colour texture and a depth
//! texture, into which the scene is lit. Lit output is linear (colour textures are decoded by
//! the sampler, `GL_SRGB8_ALPHA8`); [`crate::tonemap`] maps it to the display.
//!
//! Formats: `GL_RGBA16F` (10 mantissa bits, max 65504) by default, or `GL_R11F_G11F_B10F` for
//! the Low preset (half the memory and bandwidth, no alpha, 6/6/5 mantissa bits, same 5-bit
//! exponent: max 65024 in R/G, 64512 in B; relative error at most 2^-6 = 1.56% in R/G and
//! 2^-5 = 3.1% in B when truncated, half that when rounded: the render test
//! `tests/tests/hdr.rs` measures what the driver does). Depth is always `GL_DEPTH_COMPONENT32F`.
//!
//! A zero-sized target (minimised window) keeps a 1x1 placeholder, so binding and clearing it
//! stays valid; [`HdrTarget::size`] reports the requested size.
//!
//! [`MsaaTarget`] is the lit pass's multisampled variant (2, 4 or 8 samples), resolved into an
//! `HdrTarget` before the post chain: the mean of the HDR samples, or Karis' tone-mapped-weighted
//! mean ([`MsaaResolve`]); `docs/effects/aa.md` measures both.
//!
//! References: the thesis (section 2.5.4, "HDR kadro buferis"); Khronos, OpenGL 4.3 core
//! specification, section 2.3.4 (unsigned 11- and 10-bit floats).

mod msaa;

pub use msaa::{MsaaResolve, MsaaTarget};

use glfx_gl::{Context, DebugGroup, Framebuffer, Texture2D, TextureDesc, TextureFormat};

use crate::error::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[("hdr/resolve.glsl", include_str!("resolve.glsl"))];

/// The depth format of every [`HdrTarget`].
pub const DEPTH_FORMAT: TextureFormat = TextureFormat::Depth32f;

/// Colour format of an [`HdrTarget`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HdrFormat {
    /// `GL_RGBA16F`: 8 bytes per pixel, 10 mantissa bits, alpha kept. Default.
    Rgba16f,
    /// `GL_R11F_G11F_B10F`: 4 bytes per pixel, 6/6/5 mantissa bits, no alpha (reads as 1),
    /// no sign. The Low preset's target.
    R11g11b10f,
}

impl HdrFormat {
    /// The texture format.
    pub fn texture_format(self) -> TextureFormat {
        match self {
            HdrFormat::Rgba16f => TextureFormat::Rgba16f,
            HdrFormat::R11g11b10f => TextureFormat::R11g11b10f,
        }
    }

    /// Stored mantissa bits of R, G and B.
    pub fn mantissa_bits(self) -> [u32; 3] {
        match self {
            HdrFormat::Rgba16f => [10; 3],
            HdrFormat::R11g11b10f => [6, 6, 5],
        }
    }

    /// Largest relative error of a stored normal value per channel when the conversion
    /// truncates (`2^-bits`); round-to-nearest halves it.
    pub fn max_relative_error(self) -> [f32; 3] {
        self.mantissa_bits().map(|b| 2f32.powi(-(b as i32)))
    }

    /// Bytes per pixel of the colour texture.
    pub fn bytes_per_pixel(self) -> u32 {
        match self {
            HdrFormat::Rgba16f => 8,
            HdrFormat::R11g11b10f => 4,
        }
    }
}

/// The HDR framebuffer: colour (`format`) + depth ([`DEPTH_FORMAT`]).
pub struct HdrTarget {
    ctx: Context,
    format: HdrFormat,
    size: (u32, u32),
    fb: Framebuffer,
}

impl HdrTarget {
    /// Allocates a `size` target; a zero dimension gives the 1x1 placeholder.
    pub fn new(ctx: &Context, size: (u32, u32), format: HdrFormat) -> Result<HdrTarget> {
        let _state = ctx.guard();
        let fb = Self::allocate(ctx, size, format)?;
        Ok(HdrTarget { ctx: ctx.clone(), format, size, fb })
    }

    fn allocate(ctx: &Context, size: (u32, u32), format: HdrFormat) -> Result<Framebuffer> {
        let (w, h) = if size.0 == 0 || size.1 == 0 { (1, 1) } else { size };
        let color = Texture2D::new(ctx, &TextureDesc::target(w, h, format.texture_format(), "hdr-color"))?;
        let depth = Texture2D::new(ctx, &TextureDesc::target(w, h, DEPTH_FORMAT, "hdr-depth"))?;
        Ok(Framebuffer::new(ctx, vec![color], Some(depth), "hdr")?)
    }

    /// Reallocates for a new size (nothing happens when it is unchanged). A zero dimension
    /// gives the 1x1 placeholder. The contents are undefined afterwards: clear before drawing.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        let _state = self.ctx.guard();
        if size == self.size {
            return Ok(());
        }
        self.fb = Self::allocate(&self.ctx, size, self.format)?;
        self.size = size;
        Ok(())
    }

    /// Binds the framebuffer and clears colour to 0 and depth to 1.
    pub fn clear(&self) {
        let _state = self.ctx.guard();
        self.clear_to([0.0, 0.0, 0.0, 1.0]);
    }

    /// Binds the framebuffer and clears colour to `rgba` (linear) and depth to 1.
    pub fn clear_to(&self, rgba: [f32; 4]) {
        let _state = self.ctx.guard();
        let _group = DebugGroup::new("hdr-clear");
        self.fb.clear(rgba);
    }

    /// The framebuffer (binds with the full viewport).
    pub fn framebuffer(&self) -> &Framebuffer {
        &self.fb
    }

    /// The colour texture (the tone-mapping input).
    pub fn color(&self) -> &Texture2D {
        self.fb.color(0)
    }

    /// The depth texture.
    pub fn depth(&self) -> &Texture2D {
        self.fb.depth().expect("an HdrTarget always has depth")
    }

    /// The requested size (may have a zero dimension; the textures are then 1x1).
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// True when the requested size has a zero dimension.
    pub fn is_empty(&self) -> bool {
        self.size.0 == 0 || self.size.1 == 0
    }

    /// The colour format.
    pub fn format(&self) -> HdrFormat {
        self.format
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truncates a positive normal f32 to `bits` mantissa bits, as a CPU model of the packing.
    fn truncate_mantissa(x: f32, bits: u32) -> f32 {
        f32::from_bits(x.to_bits() & !((1u32 << (23 - bits)) - 1))
    }

    #[test]
    fn error_bounds_hold_for_a_truncating_model() {
        for format in [HdrFormat::Rgba16f, HdrFormat::R11g11b10f] {
            let bound = format.max_relative_error();
            for (c, &bits) in format.mantissa_bits().iter().enumerate() {
                let worst = (0..=200_000)
                    .map(|i| 10f32.powf(-4.0 + 8.6 * i as f32 / 200_000.0))
                    .map(|x| (x - truncate_mantissa(x, bits)).abs() / x)
                    .fold(0.0f32, f32::max);
                assert!(worst <= bound[c] && worst > 0.9 * bound[c], "{format:?} channel {c}: {worst} vs {}", bound[c]);
            }
        }
        assert_eq!(HdrFormat::R11g11b10f.max_relative_error(), [1.0 / 64.0, 1.0 / 64.0, 1.0 / 32.0]);
    }
}
