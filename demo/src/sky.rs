//! The sky behind the scene: a gradient and the sun's disc (bright enough to bloom, and what the
//! light-scattering and lens-flare passes see as the light source).

use anyhow::Result;
use glfx_core::{Camera, Sun};
use glfx_effects::tonemap::TonemapSettings;
use glfx_gl::{gl, Context, Framebuffer, Shader, VertexArray};

/// Angular radius of the drawn sun disc (the real sun's is 0.27°; larger reads better).
const SUN_RADIUS_DEG: f32 = 0.8;

/// A display-output program and the defines it was built with.
type DisplayVariant = (Vec<(String, String)>, Shader);

/// The sky pass.
pub struct Sky {
    ctx: Context,
    shader: Shader,
    /// The display-output variant and the defines it was built with.
    display: std::cell::RefCell<Option<DisplayVariant>>,
    vao: VertexArray,
}

impl Sky {
    /// Builds the program (from `demo/src/sky.glsl`, hot-reloadable in a checkout).
    pub fn new(ctx: &Context) -> Result<Sky> {
        glfx_effects::register_shaders(ctx);
        {
            let lib = ctx.shaders();
            let mut lib = lib.borrow_mut();
            lib.add_embedded(&[("sky.glsl", include_str!("sky.glsl"))]);
            lib.add_root(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src").as_path());
        }
        let shader = glfx_gl::Shader::load(ctx, "sky.glsl", &[])?;
        Ok(Sky { ctx: ctx.clone(), shader, display: Default::default(), vao: VertexArray::new(ctx, "sky") })
    }

    /// Whether the display-output variant for `display` into `target` can be built (a broken
    /// `sky.glsl` under hot reload cannot build a new variant: the frame then takes the HDR
    /// path, whose program keeps the last good build). Prints the error.
    pub fn supports_display(&self, display: &TonemapSettings, target: &Framebuffer) -> bool {
        let srgb = glfx_effects::tonemap::encodes_in_target(display, target);
        match self.program(Some(display), srgb) {
            Ok(_) => true,
            Err(e) => {
                eprintln!("sky: no display-output variant, drawing through the HDR target: {e:#}");
                false
            }
        }
    }

    /// The program: linear HDR, or tone-mapped by `display` into an LDR target.
    fn program(&self, display: Option<&TonemapSettings>, srgb_target: bool) -> Result<Shader> {
        let Some(t) = display else { return Ok(self.shader.clone()) };
        let mut defines: Vec<(String, String)> = glfx_effects::tonemap::display_defines(t)
            .ok_or_else(|| anyhow::anyhow!("the sky cannot tone-map with auto exposure or a debug view"))?
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect();
        if srgb_target {
            defines.push(("ENCODE_BY_TARGET".into(), String::new()));
        }
        let mut cached = self.display.borrow_mut();
        if cached.as_ref().map(|(d, _)| d) != Some(&defines) {
            let shader = glfx_gl::Shader::load(&self.ctx, "sky.glsl", &defines)?;
            *cached = Some((defines, shader));
        }
        Ok(cached.as_ref().expect("set above").1.clone())
    }

    /// Draws the sky where `target`'s depth is still 1 (after the lit pass): linear HDR, or
    /// with `display` tone-mapped and encoded (a frame with no post effect).
    pub fn draw(
        &self,
        target: &Framebuffer,
        camera: &Camera,
        sun: Option<Sun>,
        display: Option<&TonemapSettings>,
    ) -> Result<()> {
        let _g = glfx_gl::DebugGroup::new("sky");
        let srgb = display.is_some_and(|t| glfx_effects::tonemap::encodes_in_target(t, target));
        let shader = self.program(display, srgb)?;
        target.bind();
        if srgb {
            unsafe { gl::Enable(gl::FRAMEBUFFER_SRGB) };
        }
        let p = shader.bind();
        if let Some(t) = display {
            glfx_effects::tonemap::set_display_uniforms(&p, t);
        }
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
            gl::Disable(gl::FRAMEBUFFER_SRGB);
        }
        Ok(())
    }
}
