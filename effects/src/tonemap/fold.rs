//! The fold without tone mapping: layers composited onto a linear HDR image, written as linear
//! HDR. It is the post chain reduced to its layer stages and no tone mapping, and it is how a
//! layer effect's standalone `apply` composites (bloom, scattering, the flare): the same program
//! text as the chain's tone-mapping pass (`tonemap.glsl` with `HDR_OUT`), so an effect
//! composites alone exactly as it does inside the chain, and no effect keeps a composite shader
//! of its own.
//!
//! The input is sanitised (NaN → 0, clamped to `[0, 65504]`) before the layers, and the result
//! after them; alpha is copied (NaN → 1, clamped to `[0, 1]`).

use std::cell::RefCell;
use std::collections::HashMap;

use glfx_gl::{Context, DebugGroup, Framebuffer, Shader, Texture2D};

use super::layers::{self, LayerKey, Layers};
use crate::common::FullscreenTriangle;
use crate::Result;

/// Programs of the fold, one per layer combination used (built on first use, so `apply` borrows
/// the fold only shared, next to the effect's own targets).
pub struct LayerFold {
    ctx: Context,
    programs: RefCell<HashMap<LayerKey, Shader>>,
    tri: FullscreenTriangle,
}

impl LayerFold {
    /// Builds the plain program (no layers: a sanitised copy); others on first use.
    pub fn new(ctx: &Context) -> Result<LayerFold> {
        let _state = ctx.guard();
        let programs = RefCell::new(HashMap::new());
        let fold = LayerFold { ctx: ctx.clone(), programs, tri: FullscreenTriangle::new(ctx) };
        fold.build(LayerKey::default())?;
        Ok(fold)
    }

    fn build(&self, key: LayerKey) -> Result<()> {
        if !self.programs.borrow().contains_key(&key) {
            let mut defines = vec![("HDR_OUT", "1".to_string()), ("OP_NONE", "1".to_string())];
            defines.extend(key.defines());
            let shader = crate::shader(&self.ctx, "tonemap/tonemap.glsl", &defines)?;
            self.programs.borrow_mut().insert(key, shader);
        }
        Ok(())
    }

    /// Writes `input` with `layers` composited in order into `output` (an HDR target, or its
    /// viewport, of the input's size). A new layer combination's program is compiled here; a
    /// compile failure is the error.
    pub fn apply(&self, input: &Texture2D, layers: &Layers, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        if output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("fold");
        let key = LayerKey::of(layers);
        self.build(key)?;
        let programs = self.programs.borrow();
        let p = programs[&key].bind();
        layers::bind(&p, layers);
        input.bind(0);
        p.set_i32("u_input", 0);
        self.tri.draw_to(output);
        Ok(())
    }
}
