//! The post chain's composites folded into the tone-mapping pass: bloom, light-scattering rays
//! and lens-flare sprites are added to the HDR input in the same full-screen pass that tone maps
//! it, so the chain pays one full-resolution pass instead of one per effect (and stores no
//! intermediate HDR image, so nothing is rounded to fp16 in between).
//!
//! Each layer is a `#define` (`BLOOM_ADD`/`BLOOM_MIX`, `RAYS`, `SPRITES`); a frame without a layer
//! runs the plain program. The math is the effects' own composites: bloom `c + s·b` (Gaussian) or
//! `mix(c, b, s)` (mip chain), `+ rays`, `+ Σ sprite colour × atlas mask`, with the input
//! sanitised first as the unfolded chain's first composite did.

use gfx_gl::{gl, Program, Texture2D};

use crate::flare::layout::{Sprite, MAX_SPRITES};

/// How the bloom texture combines with the input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BloomBlend {
    /// `c + strength · bloom` (Gaussian bloom).
    Add(f32),
    /// `mix(c, bloom, strength)` (mip-chain bloom: energy conserving).
    Mix(f32),
}

/// What is composited onto the input before tone mapping. [`Layers::NONE`] is the plain pass.
#[derive(Clone, Copy, Default)]
pub struct Layers<'a> {
    /// The bloom texture (any size: sampled bilinearly) and how it blends.
    pub bloom: Option<(&'a Texture2D, BloomBlend)>,
    /// The light-scattering rays (any size: sampled bilinearly), added.
    pub rays: Option<&'a Texture2D>,
    /// Lens-flare sprites (at most [`MAX_SPRITES`]; more are ignored), added; needs `atlas`.
    pub sprites: &'a [Sprite],
    /// The flare's sprite atlas.
    pub atlas: Option<&'a Texture2D>,
}

impl Layers<'_> {
    /// Nothing composited.
    pub const NONE: Layers<'static> = Layers { bloom: None, rays: None, sprites: &[], atlas: None };
}

/// The `#define`-selected part of a program variant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(super) struct LayerKey {
    bloom: u8,
    rays: bool,
    sprites: bool,
}

impl LayerKey {
    pub(super) fn of(l: &Layers) -> LayerKey {
        LayerKey {
            bloom: match l.bloom {
                None => 0,
                Some((_, BloomBlend::Add(_))) => 1,
                Some((_, BloomBlend::Mix(_))) => 2,
            },
            rays: l.rays.is_some(),
            sprites: !l.sprites.is_empty() && l.atlas.is_some(),
        }
    }

    pub(super) fn defines(self) -> Vec<(&'static str, String)> {
        let mut d = Vec::new();
        match self.bloom {
            1 => d.push(("BLOOM_ADD", "1".into())),
            2 => d.push(("BLOOM_MIX", "1".into())),
            _ => {}
        }
        if self.rays {
            d.push(("RAYS", "1".into()));
        }
        if self.sprites {
            d.push(("SPRITES", "1".into()));
            d.push(("MAX_SPRITES", MAX_SPRITES.to_string()));
        }
        d
    }
}

/// Texture units: 0 input, 1 adapted luminance, then these.
const BLOOM_UNIT: u32 = 2;
const RAYS_UNIT: u32 = 3;
const ATLAS_UNIT: u32 = 4;

/// Binds the layers' textures and sets their uniforms on the bound program `p`.
pub(super) fn bind(p: &Program, l: &Layers) {
    if let Some((tex, blend)) = l.bloom {
        tex.bind(BLOOM_UNIT);
        p.set_i32("u_bloom", BLOOM_UNIT as i32);
        p.set_f32(
            "u_bloom_strength",
            match blend {
                BloomBlend::Add(s) | BloomBlend::Mix(s) => s,
            },
        );
    }
    if let Some(tex) = l.rays {
        tex.bind(RAYS_UNIT);
        p.set_i32("u_rays", RAYS_UNIT as i32);
    }
    if let (false, Some(atlas)) = (l.sprites.is_empty(), l.atlas) {
        let sprites = &l.sprites[..l.sprites.len().min(MAX_SPRITES)];
        let quads: Vec<f32> =
            sprites.iter().flat_map(|s| [s.center.x, s.center.y, s.half_size.x, s.half_size.y]).collect();
        let colors: Vec<f32> =
            sprites.iter().flat_map(|s| [s.color.x, s.color.y, s.color.z, s.shape.channel() as f32]).collect();
        atlas.bind(ATLAS_UNIT);
        p.set_i32("u_atlas", ATLAS_UNIT as i32);
        p.set_i32("u_sprite_count", sprites.len() as i32);
        unsafe {
            gl::Uniform4fv(p.location("u_quad"), sprites.len() as i32, quads.as_ptr());
            gl::Uniform4fv(p.location("u_color"), sprites.len() as i32, colors.as_ptr());
        }
    }
}
