//! Layers folded into the tone-mapping pass: textures that the post chain's effects render
//! (at any resolution) and that are combined with the HDR input in the same full-screen pass
//! that tone maps it, so the chain pays one full-resolution pass instead of one per effect (and
//! stores no intermediate HDR image, so nothing is rounded to fp16 in between).
//!
//! Tone mapping knows layers, not effects: a layer is a texture and a [`LayerOp`], applied in
//! order to the sanitised input. The count and the ops are `#define`s (`LAYER_COUNT`, and
//! `LAYER_OPS` the list of op codes), so a frame without layers runs the plain program, each
//! layer compiles to its one op and costs its own fetch only, and any number of layers up to
//! [`MAX_LAYERS`] folds into the one pass.
//! Which effect renders which layer, and with which op, is each effect's own declaration.

use glfx_gl::{Program, Texture2D};

use crate::error::{check_setting, Result};

/// Layers of one tone-mapping pass: one texture unit each, after the input's and the adapted
/// luminance's, among the units the state guard restores ([`glfx_gl::state::SAVED_UNITS`],
/// within the 16 that GL 4.3 guarantees a fragment shader).
pub const MAX_LAYERS: usize = (glfx_gl::state::SAVED_UNITS - FIRST_UNIT) as usize;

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
        check_setting("tonemap", "layers", n, n <= MAX_LAYERS, "0..=10 layers (one texture unit each)")?;
        Ok(Layers { slots })
    }
}

/// The `#define`-selected part of a program variant: each layer's op code, in order (0: no
/// layer; the layers fill the first slots).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub(super) struct LayerKey([u8; MAX_LAYERS]);

impl LayerKey {
    pub(super) fn of(l: &Layers) -> LayerKey {
        LayerKey(l.slots.map(|s| s.map_or(0, |l| l.op.code())))
    }

    pub(super) fn defines(self) -> Vec<(&'static str, String)> {
        let ops: Vec<String> = self.0.iter().take_while(|&&code| code != 0).map(u8::to_string).collect();
        if ops.is_empty() {
            return Vec::new();
        }
        vec![("LAYER_COUNT", ops.len().to_string()), ("LAYER_OPS", ops.join(", "))]
    }
}

/// Texture units: 0 input, 1 the adapted luminance or a meter's exposure, then one per layer.
const FIRST_UNIT: u32 = 2;

/// Binds the layers' textures and sets their uniforms (`u_layers[i]`, `u_layer_strength[i]`)
/// on the bound program `p`.
pub(super) fn bind(p: &Program, l: &Layers) {
    for (i, layer) in l.slots.iter().map_while(|s| s.as_ref()).enumerate() {
        let unit = FIRST_UNIT + i as u32;
        layer.texture.bind(unit);
        p.set_i32(&format!("u_layers[{i}]"), unit as i32);
        p.set_f32(&format!("u_layer_strength[{i}]"), layer.op.strength());
    }
}

#[cfg(test)]
mod tests {
    use super::MAX_LAYERS;

    #[test]
    fn the_error_message_states_the_budget() {
        // The range text of `Layers::new`'s error is a literal: it must say MAX_LAYERS.
        let src = include_str!("layers.rs");
        assert!(src.contains(&format!("\"0..={MAX_LAYERS} layers")), "MAX_LAYERS is {MAX_LAYERS}");
    }
}
