//! Layers folded into the tone-mapping pass: textures that the post chain's effects render
//! (at any resolution) and that are combined with the HDR input in the same full-screen pass
//! that tone maps it, so the chain pays one full-resolution pass instead of one per effect (and
//! stores no intermediate HDR image, so nothing is rounded to fp16 in between).
//!
//! Tone mapping knows layers, not effects: a layer is a texture and a [`LayerOp`], applied in
//! order to the sanitised input. Each slot is a `#define` (`LAYER0` .. `LAYER3`, valued by the
//! op), so a frame without layers runs the plain program and a layer costs its own fetch only.
//! Which effect renders which layer, and with which op, is each effect's own declaration.

use glfx_gl::{Program, Texture2D};

use crate::error::{check_setting, Result};

/// Slots of one tone-mapping pass.
pub const MAX_LAYERS: usize = 4;
/// Each slot's `#define`, sampler and strength uniform.
const SLOTS: [(&str, &str, &str); MAX_LAYERS] = [
    ("LAYER0", "u_layer0", "u_layer0_strength"),
    ("LAYER1", "u_layer1", "u_layer1_strength"),
    ("LAYER2", "u_layer2", "u_layer2_strength"),
    ("LAYER3", "u_layer3", "u_layer3_strength"),
];

/// How a layer's texture combines with the running colour `c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LayerOp {
    /// `c + strength · t`, the texture sampled bilinearly (any size).
    Add(f32),
    /// `mix(c, t, strength)`, bilinear (any size): an energy-conserving blend.
    Mix(f32),
    /// `c + t`, texel for texel (the texture has the input's size).
    AddTexels,
}

impl LayerOp {
    /// The value of the slot's `#define` (`tonemap.glsl`'s `LAYER_ADD`, `LAYER_MIX`,
    /// `LAYER_ADD_TEXELS`).
    fn code(self) -> u8 {
        match self {
            LayerOp::Add(_) => 1,
            LayerOp::Mix(_) => 2,
            LayerOp::AddTexels => 3,
        }
    }

    fn strength(self) -> f32 {
        match self {
            LayerOp::Add(s) | LayerOp::Mix(s) => s,
            LayerOp::AddTexels => 1.0,
        }
    }
}

/// One texture and how it combines.
#[derive(Clone, Copy)]
pub struct Layer<'a> {
    /// The layer's texture (linear HDR).
    pub texture: &'a Texture2D,
    /// Its combination with what came before.
    pub op: LayerOp,
}

/// What is composited onto the input before tone mapping, in order. [`Layers::NONE`] is the
/// plain pass.
#[derive(Clone, Copy, Default)]
pub struct Layers<'a> {
    slots: [Option<Layer<'a>>; MAX_LAYERS],
}

impl<'a> Layers<'a> {
    /// Nothing composited.
    pub const NONE: Layers<'static> = Layers { slots: [None; MAX_LAYERS] };

    /// `layers` in order; more than [`MAX_LAYERS`] is an error.
    pub fn new(layers: impl IntoIterator<Item = Layer<'a>>) -> Result<Layers<'a>> {
        let mut slots = [None; MAX_LAYERS];
        let mut n = 0;
        for layer in layers {
            if let Some(slot) = slots.get_mut(n) {
                *slot = Some(layer);
            }
            n += 1;
        }
        check_setting("tonemap", "layers", n, n <= MAX_LAYERS, "0..=4 layers")?;
        Ok(Layers { slots })
    }
}

/// The `#define`-selected part of a program variant: each slot's op code (0: empty).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(super) struct LayerKey([u8; MAX_LAYERS]);

impl LayerKey {
    pub(super) fn of(l: &Layers) -> LayerKey {
        LayerKey(l.slots.map(|s| s.map_or(0, |l| l.op.code())))
    }

    pub(super) fn defines(self) -> Vec<(&'static str, String)> {
        (self.0.iter().zip(SLOTS))
            .filter(|(&code, _)| code != 0)
            .map(|(code, (define, ..))| (define, code.to_string()))
            .collect()
    }
}

/// Texture units: 0 input, 1 adapted luminance, then one per slot.
const FIRST_UNIT: u32 = 2;

/// Binds the layers' textures and sets their uniforms on the bound program `p`.
pub(super) fn bind(p: &Program, l: &Layers) {
    for (unit, (layer, (_, sampler, strength))) in (FIRST_UNIT..).zip(l.slots.iter().zip(SLOTS)) {
        if let Some(layer) = layer {
            layer.texture.bind(unit);
            p.set_i32(sampler, unit as i32);
            p.set_f32(strength, layer.op.strength());
        }
    }
}
