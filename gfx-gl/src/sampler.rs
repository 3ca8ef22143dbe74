//! Sampler objects: sampling state that overrides a texture's own when bound to a unit.

use crate::gl;
use gl::types::GLuint;

use crate::context::Context;

/// A sampler object. Deleted on drop.
pub struct Sampler {
    ctx: Context,
    id: GLuint,
}

impl Sampler {
    /// Nearest filtering, clamped, depth comparison off: reads raw values of any texture, for
    /// example a shadow map whose own state compares.
    pub fn raw(ctx: &Context) -> Sampler {
        let mut id = 0;
        unsafe {
            gl::GenSamplers(1, &mut id);
            gl::SamplerParameteri(id, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
            gl::SamplerParameteri(id, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
            gl::SamplerParameteri(id, gl::TEXTURE_WRAP_S, gl::CLAMP_TO_EDGE as i32);
            gl::SamplerParameteri(id, gl::TEXTURE_WRAP_T, gl::CLAMP_TO_EDGE as i32);
            gl::SamplerParameteri(id, gl::TEXTURE_COMPARE_MODE, gl::NONE as i32);
        }
        ctx.track(1);
        Sampler { ctx: ctx.clone(), id }
    }

    /// Binds to texture unit `unit`, until a texture bound there next unbinds it.
    pub fn bind(&self, unit: u32) {
        self.ctx.state().bind_sampler(unit, self.id);
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        self.ctx.state().forget(crate::state::Kind::Sampler, self.id);
        unsafe { gl::DeleteSamplers(1, &self.id) };
        self.ctx.track(-1);
    }
}
