//! # Vignette: the cosine-fourth law of natural vignetting
//!
//! An HDR stage: the scene's linear radiance is scaled by `cosⁿθ` before bloom and tone mapping,
//! where θ is the angle between the pixel's ray and the optical axis. With `n = 4` this is the
//! natural vignetting of an ideal lens: the illuminance of an off-axis image point falls as
//! `cos⁴θ` (the inverse square of the longer path, the obliquity at the sensor, and the
//! aperture's foreshortening seen from the point). It happens in the lens, so it scales the
//! light the sensor receives: a highlight darkens before it blooms, and the tone curve sees the
//! darkened value. θ follows from the camera's field of view alone. At NDC `(x, y)`,
//! `tan θ = |(x tan(fov_x/2), y tan(fov_y/2))|` and `cosⁿθ = (1 + tan²θ)^(-n/2)`. There is no free
//! radius or softness; an orthographic camera (all rays parallel to the axis) has none.
//!
//! One full-screen pass, one texel fetch a pixel; NaN becomes 0 and values clamp to the fp16
//! maximum, as the layers' composite does.
//!
//! The falloff against its closed form and the cost are in `docs/effects/lens.md`, asserted by
//! `tests/tests/lens.rs`.
//!
//! References: the cosine-fourth law, e.g. D. A. Kerr, "Derivation of the Cosine Fourth Law for
//! Falloff of Illuminance Across a Camera Image" (2007); S. F. Ray, "Applied Photographic
//! Optics" (3rd ed., 2002), on natural vignetting.

mod settings;
mod stage;

pub use crate::common::projection::tan_half_fov;
pub use settings::VignetteSettings;

use glam::Vec2;
use glfx_gl::{Context, DebugGroup, Framebuffer, Shader, Texture2D};

use crate::common::FullscreenTriangle;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[("vignette/vignette.glsl", include_str!("vignette.glsl"))];

/// `cosⁿθ` at `ndc` for a camera whose half field of view has tangents `tan_half` (x, y): the
/// factor the pass applies. 1 on the axis; `(1 + |ndc · tan_half|²)^(-n/2)` elsewhere.
pub fn falloff(ndc: Vec2, tan_half: Vec2, power: f32) -> f32 {
    let t = ndc * tan_half;
    (1.0 + t.dot(t)).powf(-0.5 * power)
}

/// The vignette pass.
pub struct Vignette {
    ctx: Context,
    size: (u32, u32),
    settings: VignetteSettings,
    shader: Shader,
    tri: FullscreenTriangle,
    tan_half: Vec2,
}

impl Vignette {
    /// Validates `settings` and builds the pass. Until [`Vignette::set_lens`] is called, the
    /// field of view is 60° vertically at `size`'s aspect.
    pub fn new(ctx: &Context, size: (u32, u32), settings: VignetteSettings) -> Result<Vignette> {
        let _state = ctx.guard();
        settings.validate()?;
        let shader = crate::shader(ctx, "vignette/vignette.glsl", &[])?;
        let t = (std::f32::consts::PI / 6.0).tan();
        let aspect = if size.1 > 0 { size.0 as f32 / size.1 as f32 } else { 1.0 };
        let tri = FullscreenTriangle::new(ctx);
        Ok(Vignette { ctx: ctx.clone(), size, settings, shader, tri, tan_half: Vec2::new(t * aspect, t) })
    }

    /// Records the new size.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &VignetteSettings {
        &self.settings
    }

    /// Validates and applies new settings (on error nothing changes).
    pub fn set_settings(&mut self, settings: VignetteSettings) -> Result<()> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// The camera: `tan_half` from [`tan_half_fov`] (non-finite or negative values are taken as
    /// 0, no falloff).
    pub fn set_lens(&mut self, tan_half: Vec2) {
        let clean = |v: f32| if v.is_finite() { v.max(0.0) } else { 0.0 };
        self.tan_half = Vec2::new(clean(tan_half.x), clean(tan_half.y));
    }

    /// Vignettes `input` (linear HDR, the size given to `new`) into `output` (its viewport, of
    /// the same size; RGBA16F or wider).
    pub fn apply(&mut self, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("vignette");
        let p = self.shader.bind();
        input.bind(0);
        p.set_i32("u_input", 0);
        p.set_vec2("u_tan_half", self.tan_half);
        p.set_f32("u_power", self.settings.power);
        self.tri.draw_to(output);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::falloff;
    use glam::{Vec2, Vec3};

    #[test]
    fn falloff_is_the_cosine_power_of_the_ray_angle() {
        let tan_half = Vec2::new(0.9, 0.6);
        for ndc in [Vec2::ZERO, Vec2::new(1.0, 1.0), Vec2::new(-0.3, 0.8), Vec2::new(1.0, -1.0)] {
            // The ray through the pixel, on a plane at distance 1.
            let ray = Vec3::new(ndc.x * tan_half.x, ndc.y * tan_half.y, 1.0);
            let cos = ray.z / ray.length();
            for n in [0.0, 1.0, 4.0, 8.0] {
                assert!((falloff(ndc, tan_half, n) - cos.powf(n)).abs() < 1e-6, "{ndc} {n}");
            }
        }
        assert_eq!(falloff(Vec2::new(1.0, 1.0), Vec2::ZERO, 4.0), 1.0);
    }
}
