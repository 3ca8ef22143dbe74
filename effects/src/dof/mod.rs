//! # Depth of field: a thin lens's blur, gathered with a near and a far field
//!
//! An HDR stage over the scene's linear radiance and depth, before bloom and tone mapping.
//! Each pixel's circle of confusion follows from the lens alone ([`glfx_core::lens::ThinLens`]:
//! `c(d) = A v_s (1/s - 1/d)`, no free strength) and its depth, read back to a linear distance
//! through the camera's projection. A first pass packs each pixel's colour and linear depth
//! into one RGBA16F texel; two small passes find the largest circle in each
//! `max_blur_px`-square tile and within a tile of it (Jimenez's tile maximum); the last gathers
//! up to `taps` packed texels on an equal-area spiral over the disc the neighbourhood's largest
//! circle can reach (at most [`DofSettings::max_blur_px`]; a copy where it is under half a
//! pixel), at least a quarter of `taps` however small the disc, and splits them in two fields,
//! after Jimenez's near/far separation:
//! - the **far field** (texels level with the pixel or behind it) blurs onto the pixel only as
//!   far as the pixel's own circle reaches: a texel behind an in-focus object cannot show
//!   through it, so an in-focus silhouette stays sharp over a blurred background;
//! - the **near field** (texels in front of the pixel) spreads by its own circle: each tap whose
//!   disc covers the pixel adds its colour with the share of the disc's area the tap stands for,
//!   and the sum of those shares is how much of the pixel's view the near field covers (its
//!   alpha), so a blurred foreground spreads over sharp ground.
//!
//! The result is the near field over the far one by that alpha. Texels are fetched, not
//! filtered (a filtered depth would invent a surface between two), and sanitised.
//!
//! The error against an accumulation of pinhole renders over the aperture and the cost are in
//! `docs/effects/dof.md`, asserted by `tests/tests/dof.rs`.
//!
//! References: J. Jimenez, "Next Generation Post Processing in Call of Duty: Advanced Warfare"
//! (SIGGRAPH 2014 course), the near/far split and scatter-as-gather; M. McGuire, "The Skylanders
//! SWAP Force Depth-of-Field Shader" (2014), the background's blur bounded by the pixel's own;
//! Potmesil and Chakravarty (SIGGRAPH 1981), the circle of confusion in rendering.

mod settings;
mod stage;

pub use crate::common::projection::depth_params;
pub use settings::DofSettings;

use glam::{Mat4, Vec2};
use glfx_gl::{Context, DebugGroup, Framebuffer, Sampler, Shader, Texture2D, TextureFormat};

use crate::common::{DepthConvention, FullscreenTriangle};
use crate::post::SceneDepth;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[("dof/dof.glsl", include_str!("dof.glsl"))];

/// What the pass reads: the linear HDR colour, the scene depth of the same size and the
/// world → clip matrix it was rendered with (a perspective one; its jitter does not matter).
pub struct DofInput<'a> {
    /// Linear HDR colour.
    pub color: &'a Texture2D,
    /// The scene depth and its convention.
    pub depth: SceneDepth<'a>,
    /// The camera's world → clip matrix.
    pub view_projection: Mat4,
}

/// `taps` offsets on the unit disc, an equal-area (Vogel) spiral: radius `sqrt((i + 0.5) / n)`,
/// angle `i` times the golden angle; the gather makes the same taps as it loops.
pub fn spiral(taps: u32) -> Vec<Vec2> {
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    (0..taps)
        .map(|i| {
            let r = ((i as f32 + 0.5) / taps as f32).sqrt();
            let a = i as f32 * golden;
            r * Vec2::new(a.cos(), a.sin())
        })
        .collect()
}

/// The depth-of-field passes and their one target.
pub struct Dof {
    ctx: Context,
    size: (u32, u32),
    settings: DofSettings,
    /// The pack pass, by depth convention (standard, reversed); built on first use.
    pack: [Option<Shader>; 2],
    /// The gather, of the settings' tap count; built on first use.
    gather: Option<Shader>,
    /// The colour and linear depth (RGBA16F) the gather reads; made on first use.
    packed: Option<Framebuffer>,
    /// The largest circle in each tile, and within a tile of each tile: the passes and their
    /// targets (one texel a `max_blur_px` tile), built on first use.
    tile_passes: Option<[Shader; 2]>,
    tiles: Option<[Framebuffer; 2]>,
    raw: Sampler,
    tri: FullscreenTriangle,
}

impl Dof {
    /// Validates `settings`; the programs and the target are made on first use.
    pub fn new(ctx: &Context, size: (u32, u32), settings: DofSettings) -> Result<Dof> {
        let _state = ctx.guard();
        settings.validate()?;
        let (raw, tri) = (Sampler::raw(ctx), FullscreenTriangle::new(ctx));
        let (pack, tile_passes, tiles) = ([None, None], None, None);
        Ok(Dof { ctx: ctx.clone(), size, settings, pack, gather: None, packed: None, tile_passes, tiles, raw, tri })
    }

    /// Records the new size (the target is made again at it).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        (self.packed, self.tiles) = (None, None);
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &DofSettings {
        &self.settings
    }

    /// Validates and applies new settings (a new tap count rebuilds the gather; on error nothing
    /// changes).
    pub fn set_settings(&mut self, settings: DofSettings) -> Result<()> {
        settings.validate()?;
        if settings.taps != self.settings.taps || settings.max_blur_px != self.settings.max_blur_px {
            self.gather = None;
        }
        if settings.max_blur_px != self.settings.max_blur_px {
            (self.tile_passes, self.tiles) = (None, None);
        }
        self.settings = settings;
        Ok(())
    }

    /// Builds what `apply` needs and has not been built yet: the pack pass of the depth
    /// convention, the gather and the packed target.
    fn ensure(&mut self, reversed: bool) -> Result<()> {
        let pack = &mut self.pack[usize::from(reversed)];
        if pack.is_none() {
            let mut defines = vec![("PACK", "1".to_string())];
            if reversed {
                defines.push(("DEPTH_REVERSED", "1".to_string()));
            }
            *pack = Some(crate::shader(&self.ctx, "dof/dof.glsl", &defines)?);
        }
        if self.gather.is_none() {
            let defines = [("DOF_TAPS", self.settings.taps.to_string()), ("DOF_TILE", self.tile().to_string())];
            self.gather = Some(crate::shader(&self.ctx, "dof/dof.glsl", &defines)?);
        }
        if self.tile_passes.is_none() {
            let tile = [("TILE_MAX", "1".to_string()), ("DOF_TILE", self.tile().to_string())];
            let around = [("NEIGHBOR_MAX", "1".to_string())];
            let (a, b) = (crate::shader(&self.ctx, "dof/dof.glsl", &tile)?, crate::shader(&self.ctx, "dof/dof.glsl", &around)?);
            self.tile_passes = Some([a, b]);
        }
        let (w, h) = self.size;
        if self.packed.is_none() {
            self.packed = Some(Framebuffer::color_target(&self.ctx, w, h, TextureFormat::Rgba16f, "dof-packed")?);
        }
        if self.tiles.is_none() {
            let (tw, th) = (w.div_ceil(self.tile()), h.div_ceil(self.tile()));
            let target = |label: &str| Framebuffer::color_target(&self.ctx, tw, th, TextureFormat::Rgba16f, label);
            self.tiles = Some([target("dof-tile-max")?, target("dof-neighbor-max")?]);
        }
        Ok(())
    }

    /// The tile side in pixels: the gather's reach, so that the 3×3 tiles around a pixel hold
    /// every circle that can reach it.
    fn tile(&self) -> u32 {
        (self.settings.max_blur_px.ceil() as u32).max(1)
    }

    /// Blurs `input.color` by the lens into `output` (RGBA16F or wider, its viewport of the
    /// input's size). A matrix that is not perspective blurs nothing: the colour is copied.
    pub fn apply(&mut self, input: &DofInput, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("dof");
        let reversed = input.depth.convention == DepthConvention::Reversed;
        self.ensure(reversed)?;
        let lens = self.settings.lens;
        let (p22, p32, scale) = match depth_params(input.view_projection) {
            Some((p22, p32)) => (p22, p32, lens.aperture() * lens.image_distance() / lens.sensor_height * self.size.1 as f32),
            None => (1.0, 1.0, 0.0),
        };
        let packed = self.packed.as_ref().expect("made by ensure");
        {
            let p = self.pack[usize::from(reversed)].as_ref().expect("built by ensure").bind();
            input.color.bind(0);
            input.depth.texture.bind(1);
            self.raw.bind(1);
            p.set_i32("u_color", 0);
            p.set_i32("u_depth", 1);
            p.set_f32("u_p22", p22);
            p.set_f32("u_p32", p32);
            p.set_f32("u_far_cap", 1e7);
            self.tri.draw_to(packed);
        }
        let (passes, tiles) = (self.tile_passes.as_ref().expect("built by ensure"), self.tiles.as_ref().expect("made"));
        for (k, src) in [packed, &tiles[0]].into_iter().enumerate() {
            let p = passes[k].bind();
            src.color(0).bind(0);
            p.set_i32("u_input", 0);
            p.set_f32("u_coc_scale", scale);
            p.set_f32("u_inv_focus", 1.0 / lens.focus_distance);
            p.set_f32("u_max_radius", self.settings.max_blur_px);
            self.tri.draw_to(&tiles[k]);
        }
        let p = self.gather.as_ref().expect("built by ensure").bind();
        packed.color(0).bind(0);
        input.color.bind(1);
        tiles[1].color(0).bind(2);
        p.set_i32("u_packed", 0);
        p.set_i32("u_alpha", 1);
        p.set_i32("u_neighbor", 2);
        p.set_f32("u_coc_scale", scale);
        p.set_f32("u_inv_focus", 1.0 / lens.focus_distance);
        p.set_f32("u_max_radius", self.settings.max_blur_px);
        self.tri.draw_to(output);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::spiral;

    #[test]
    fn the_spiral_covers_the_disc_with_equal_areas() {
        let s = spiral(64);
        assert!(s.iter().all(|t| t.length() < 1.0));
        let r2 = s.iter().map(|t| t.length_squared()).sum::<f32>() / 64.0;
        assert!((r2 - 0.5).abs() < 1e-3, "{r2}");
        let mean = s.iter().copied().sum::<glam::Vec2>() / 64.0;
        assert!(mean.length() < 0.05, "{mean}");
    }
}
