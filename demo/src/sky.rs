//! The sky behind the scene: a gradient and the sun's disc (bright enough to bloom, and what the
//! light-scattering and lens-flare passes see as the light source).

use anyhow::Result;
use gfx_core::{Camera, Sun};
use gfx_gl::{gl, Context, Framebuffer, Shader, VertexArray};

/// Angular radius of the drawn sun disc (the real sun's is 0.27°; larger reads better).
const SUN_RADIUS_DEG: f32 = 0.8;

/// The sky pass.
pub struct Sky {
    shader: Shader,
    vao: VertexArray,
}

impl Sky {
    /// Builds the program (from `demo/src/sky.glsl`, hot-reloadable in a checkout).
    pub fn new(ctx: &Context) -> Result<Sky> {
        effects::register_shaders(ctx);
        {
            let lib = ctx.shaders();
            let mut lib = lib.borrow_mut();
            lib.add_embedded(&[("sky.glsl", include_str!("sky.glsl"))]);
            lib.add_root(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src").as_path());
        }
        Ok(Sky { shader: gfx_gl::Shader::load(ctx, "sky.glsl", &[])?, vao: VertexArray::new(ctx, "sky") })
    }

    /// Draws the sky where `target`'s depth is still 1 (after the lit pass).
    pub fn draw(&self, target: &Framebuffer, camera: &Camera, sun: Option<Sun>) {
        let _g = gfx_gl::DebugGroup::new("sky");
        target.bind();
        let p = self.shader.bind();
        p.set_mat4("u_inv_view_proj", &camera.view_projection().inverse());
        let (to_sun, radiance) = match sun {
            Some(s) => (-s.direction, s.color * s.intensity),
            None => (glam::Vec3::Y, glam::Vec3::ZERO),
        };
        p.set_vec3("u_to_sun", to_sun.normalize_or(glam::Vec3::Y));
        p.set_vec3("u_sun_radiance", radiance);
        p.set_f32("u_sun_cos", SUN_RADIUS_DEG.to_radians().cos());
        self.vao.bind();
        unsafe {
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LEQUAL);
            gl::DepthMask(gl::FALSE);
            gl::DrawArrays(gl::TRIANGLES, 0, 3);
            gl::DepthMask(gl::TRUE);
            gl::DepthFunc(gl::LESS);
        }
    }
}
