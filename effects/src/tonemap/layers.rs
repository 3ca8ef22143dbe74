//! The post chain's composites folded into the tone-mapping pass: bloom, light-scattering rays
//! and lens-flare sprites are added to the HDR input in the same full-screen pass that tone maps
//! it, so the chain pays one full-resolution pass instead of one per effect (and stores no
//! intermediate HDR image, so nothing is rounded to fp16 in between).
//!
//! Each layer is a `#define` (`BLOOM_ADD`/`BLOOM_MIX`, `RAYS`, `LENS`); a frame without a layer
//! runs the plain program. The math is the effects' own composites: bloom `c + s·b` (Gaussian) or
//! `mix(c, b, s)` (mip chain), `+ rays`, `+ lens` (the flare's sprites drawn over black), with the
//! input sanitised first as the unfolded chain's first composite did.
//!
//! The sprites are rasterised into the flare's lens target ([`crate::flare::Flare::render_lens`])
//! rather than evaluated per pixel here: a loop over ten quads with explicit-gradient atlas
//! lookups in every pixel cost llvmpipe 13× a copy pass, the clear plus the sprites' own pixels
//! well under one.

use glfx_gl::{Program, Texture2D};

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
    /// The lens flare's sprites over black, the input's size (texel for texel), added.
    pub lens: Option<&'a Texture2D>,
}

impl Layers<'_> {
    /// Nothing composited.
    pub const NONE: Layers<'static> = Layers { bloom: None, rays: None, lens: None };
}

/// The `#define`-selected part of a program variant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(super) struct LayerKey {
    bloom: u8,
    rays: bool,
    lens: bool,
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
            lens: l.lens.is_some(),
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
        if self.lens {
            d.push(("LENS", "1".into()));
        }
        d
    }
}

/// Texture units: 0 input, 1 adapted luminance, then these.
const BLOOM_UNIT: u32 = 2;
const RAYS_UNIT: u32 = 3;
const LENS_UNIT: u32 = 4;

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
    if let Some(tex) = l.lens {
        tex.bind(LENS_UNIT);
        p.set_i32("u_lens", LENS_UNIT as i32);
    }
}
