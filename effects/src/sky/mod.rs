//! The sky behind the scene: a horizon-to-zenith gradient, the sun's glow and its disc (bright
//! enough to bloom, and what the light-scattering and lens-flare passes see as the light
//! source); or, as a skybox, an environment cube map.
//!
//! [`Sky::bake`] renders the same sky into a cube map for image-based lighting
//! ([`crate::ibl`]), so that the sky one sees is the light the scene gets. The bake leaves the
//! disc out: the sun's light reaches the scene as the lit pass's directional light (shadowed),
//! and the disc in the environment would add part of it a second time, unshadowed
//! (docs/effects/ibl.md gives how much). [`radiance`] is the same function on the CPU, for
//! references.

use std::cell::RefCell;
use std::collections::HashMap;

use glam::{Mat4, Vec3, Vec4};
use glfx_core::{Camera, Sun};
use glfx_gl::{gl, Context, Framebuffer, Shader, TextureCube, VertexArray};

use crate::tonemap::TonemapSettings;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[("sky/sky.glsl", include_str!("sky.glsl"))];

/// Angular radius of the drawn sun disc (the real sun's is 0.27°; larger reads better).
pub const SUN_RADIUS_DEG: f32 = 0.8;

/// What the sky pass draws.
#[derive(Clone, Copy)]
pub enum SkySource<'a> {
    /// The gradient with the sun's glow and disc (`None`: no sun).
    Gradient(Option<Sun>),
    /// A skybox: the cube map's level 0 times `intensity`.
    Environment(&'a TextureCube, f32),
}

/// The sky pass. Programs are built per variant on first use.
pub struct Sky {
    ctx: Context,
    programs: RefCell<HashMap<Vec<(String, String)>, Shader>>,
    vao: VertexArray,
}

/// The sky's radiance toward unit direction `dir` (the GLSL's `sky_radiance`), with the disc
/// when `disc`.
pub fn radiance(dir: Vec3, sun: Option<Sun>, disc: bool) -> Vec3 {
    let up = dir.y.clamp(0.0, 1.0);
    let (zenith, horizon) = (Vec3::new(0.16, 0.3, 0.65), Vec3::new(0.65, 0.72, 0.85));
    let mut sky = horizon.lerp(zenith, up.sqrt());
    if dir.y < 0.0 {
        sky = horizon.lerp(Vec3::new(0.2, 0.2, 0.22), (-dir.y * 4.0).clamp(0.0, 1.0));
    }
    sky *= twilight(sun);
    let (to_sun, sun_radiance) = sun_uniforms(sun);
    let c = dir.dot(to_sun);
    let c64 = c.clamp(0.0, 1.0).powi(64);
    let glow = c64 * 0.6 + c64.powi(16) * 4.0;
    let mut color = sky + sun_radiance * glow * 0.25;
    if disc && c > SUN_RADIUS_DEG.to_radians().cos() {
        color += sun_radiance * 40.0;
    }
    color
}

/// The sky gradient's scale at dusk: 1 with the sun 10° or more above the horizon (and with no
/// sun), falling as `t³` with `t = (elevation + 6°) / 16°` to 2% at civil twilight's end (6°
/// below), where it stays.
pub fn twilight(sun: Option<Sun>) -> f32 {
    let Some(sun) = sun else { return 1.0 };
    let t = ((sun.elevation().to_degrees() + 6.0) / 16.0).clamp(0.0, 1.0);
    (t * t * t).max(0.02)
}

fn sun_uniforms(sun: Option<Sun>) -> (Vec3, Vec3) {
    match sun {
        Some(s) => ((-s.direction).normalize_or(Vec3::Y), s.color * s.intensity),
        None => (Vec3::Y, Vec3::ZERO),
    }
}

/// The inverse view-projection whose near-to-far rays through NDC `(s, t)` point along face
/// `face`'s direction for texel coordinate `(s, t)` (GL's cube layout), for drawing a
/// full-screen pass into one face.
pub fn cube_face_inverse_view_projection(face: u32) -> Mat4 {
    let dir = |s: f32, t: f32| Vec3::from(glfx_gl::texture_cube::face_direction(face, s, t));
    let forward = dir(0.0, 0.0);
    let right = dir(1.0, 0.0) - forward;
    let up = dir(0.0, 1.0) - forward;
    // (x, y, z, 1) ↦ (right·x + up·y + forward, w = (3 − z) / 2): the near point (w = 2) and
    // the far point (w = 1) lie on one ray from the origin along the face texel's direction.
    Mat4::from_cols(right.extend(0.0), up.extend(0.0), Vec4::new(0.0, 0.0, 0.0, -0.5), forward.extend(1.5))
}

impl Sky {
    /// Builds the pass (programs are compiled on first use, from `sky/sky.glsl`).
    pub fn new(ctx: &Context) -> Result<Sky> {
        let _state = ctx.guard();
        crate::register_shaders(ctx);
        let sky = Sky { ctx: ctx.clone(), programs: RefCell::default(), vao: VertexArray::new(ctx, "sky") };
        sky.program(&[])?;
        Ok(sky)
    }

    fn program(&self, defines: &[(String, String)]) -> Result<Shader> {
        let key = defines.to_vec();
        if let Some(s) = self.programs.borrow().get(&key) {
            return Ok(s.clone());
        }
        let shader = Shader::load(&self.ctx, "sky/sky.glsl", defines)?;
        self.programs.borrow_mut().insert(key, shader.clone());
        Ok(shader)
    }

    fn defines(display: Option<&TonemapSettings>, srgb: bool, source: &SkySource, disc: bool) -> Result<Vec<(String, String)>> {
        let mut d: Vec<(String, String)> = match display {
            None => Vec::new(),
            Some(t) => crate::tonemap::display_defines(t)
                .ok_or_else(|| crate::EffectError::Setting {
                    effect: "sky",
                    field: "display output",
                    value: "auto exposure or a debug view".into(),
                    range: "tone mapping without auto exposure or a debug view",
                })?
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
        };
        if srgb {
            d.push(("ENCODE_BY_TARGET".into(), String::new()));
        }
        if matches!(source, SkySource::Environment(..)) {
            d.push(("ENVIRONMENT_MAP".into(), String::new()));
        }
        if !disc {
            d.push(("NO_SUN_DISC".into(), String::new()));
        }
        Ok(d)
    }

    /// Whether the display-output variant for `display` into `target` can be built (a broken
    /// `sky.glsl` under hot reload cannot build a new variant: the frame then takes the HDR
    /// path, whose program keeps the last good build). Prints the error.
    pub fn supports_display(&self, display: &TonemapSettings, target: &Framebuffer, source: SkySource) -> bool {
        let srgb = crate::tonemap::encodes_in_target(display, target);
        match Sky::defines(Some(display), srgb, &source, true).and_then(|d| self.program(&d)) {
            Ok(_) => true,
            Err(e) => {
                eprintln!("sky: no display-output variant, drawing through the HDR target: {e:#}");
                false
            }
        }
    }

    /// Draws the sky where `target`'s depth is still 1 (after the lit pass): linear HDR, or
    /// with `display` tone-mapped and encoded (a frame with no post effect).
    pub fn draw(
        &self,
        target: &Framebuffer,
        camera: &Camera,
        source: SkySource,
        display: Option<&TonemapSettings>,
    ) -> Result<()> {
        let _state = self.ctx.guard();
        let _g = glfx_gl::DebugGroup::new("sky");
        let srgb = display.is_some_and(|t| crate::tonemap::encodes_in_target(t, target));
        let shader = self.program(&Sky::defines(display, srgb, &source, true)?)?;
        target.bind();
        unsafe {
            if srgb {
                gl::Enable(gl::FRAMEBUFFER_SRGB);
            }
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LEQUAL);
            gl::DepthMask(gl::FALSE);
        }
        let p = shader.bind();
        if let Some(t) = display {
            crate::tonemap::set_display_uniforms(&p, t);
        }
        self.draw_rays(&p, camera.view_projection().inverse(), source);
        Ok(())
    }

    /// Sets the source's uniforms and draws the full-screen triangle on the far plane.
    fn draw_rays(&self, p: &glfx_gl::Program, inverse_view_projection: Mat4, source: SkySource) {
        p.set_mat4("u_inv_view_proj", &inverse_view_projection);
        let sun = match source {
            SkySource::Gradient(s) => s,
            SkySource::Environment(env, intensity) => {
                env.bind(0);
                p.set_i32("u_env", 0);
                p.set_f32("u_env_intensity", intensity);
                None
            }
        };
        let (to_sun, radiance) = sun_uniforms(sun);
        p.set_vec3("u_to_sun", to_sun);
        p.set_vec3("u_sun_radiance", radiance);
        p.set_f32("u_twilight", twilight(sun));
        p.set_f32("u_sun_cos", SUN_RADIUS_DEG.to_radians().cos());
        self.vao.bind();
        unsafe { gl::DrawArrays(gl::TRIANGLES, 0, 3) };
    }

    /// Renders the gradient sky with `sun`'s glow, without its disc, into level 0 of every
    /// face of `cube` and regenerates its mips: the environment [`crate::ibl::Ibl::bake`]
    /// filters.
    pub fn bake(&self, cube: &TextureCube, sun: Option<Sun>) -> Result<()> {
        let _state = self.ctx.guard();
        let _g = glfx_gl::DebugGroup::new("sky-bake");
        let source = SkySource::Gradient(sun);
        let shader = self.program(&Sky::defines(None, false, &source, false)?)?;
        let p = shader.bind();
        for face in 0..6 {
            let fb = Framebuffer::cube_face(&self.ctx, cube, face, 0, "sky-bake")?;
            fb.bind();
            self.draw_rays(&p, cube_face_inverse_view_projection(face), source);
        }
        cube.generate_mips();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sky_darkens_at_dusk_only() {
        let at = |deg: f32| twilight(Some(Sun::from_angles(deg.to_radians(), 0.0, Vec3::ONE, 1.0)));
        assert_eq!((at(90.0), at(16.0), at(10.0), twilight(None)), (1.0, 1.0, 1.0, 1.0));
        assert!((at(2.0) - 0.125).abs() < 1e-4, "{}", at(2.0));
        assert_eq!((at(-6.0), at(-30.0)), (0.02, 0.02));
        let mut last = 0.0;
        for d in -10..=20 {
            assert!(at(d as f32) >= last);
            last = at(d as f32);
        }
    }

    #[test]
    fn face_matrices_cast_each_texel_along_its_cube_direction() {
        for face in 0..6 {
            let m = cube_face_inverse_view_projection(face);
            for (s, t) in [(0.0f32, 0.0f32), (0.5, -0.25), (-0.9, 0.9), (1.0, -1.0)] {
                let a = m * Vec4::new(s, t, -1.0, 1.0);
                let b = m * Vec4::new(s, t, 1.0, 1.0);
                let ray = (b.truncate() / b.w - a.truncate() / a.w).normalize();
                let want = Vec3::from(glfx_gl::texture_cube::face_direction(face, s, t)).normalize();
                assert!((ray - want).length() < 1e-5, "face {face} ({s}, {t}): {ray} vs {want}");
            }
        }
    }

    #[test]
    fn the_disc_is_left_out_on_request() {
        let sun = Sun::new(Vec3::new(0.0, -1.0, 0.0), Vec3::ONE, 3.0);
        let with = radiance(Vec3::Y, Some(sun), true);
        let without = radiance(Vec3::Y, Some(sun), false);
        assert!((with - without - Vec3::splat(120.0)).abs().max_element() < 1e-3);
        assert_eq!(radiance(Vec3::Y, None, true), radiance(Vec3::Y, None, false));
    }
}
