//! Auto exposure's GPU state: the log-luminance mip chain and the 1x1 adapted-luminance
//! ping-pong, plus the adaptation math as plain functions.

use glfx_gl::{Context, DebugGroup, Filter, Framebuffer, Shader, Texture2D, TextureDesc, TextureFormat, Wrap};

use super::settings::AutoExposureSettings;
use crate::common::FullscreenTriangle;
use crate::error::Result;

/// Side of the power-of-two log-luminance texture (one nearest input sample per texel).
pub const LOG_LUMINANCE_SIZE: u32 = 256;

/// The fraction of the way the adapted value moves in one frame of `dt` seconds.
pub fn blend_factor(dt: f32, speed: f32) -> f32 {
    1.0 - (-dt.max(0.0) * speed).exp()
}

/// One adaptation step in log2 luminance, as `adapt.glsl` computes it.
pub fn adapt_log_luminance(previous: f32, measured: f32, dt: f32, speed: f32) -> f32 {
    previous + (measured - previous) * blend_factor(dt, speed)
}

/// The mip chain and adaptation targets.
pub(crate) struct AutoExposurePass {
    log_luminance: Framebuffer,
    adapted: [Framebuffer; 2],
    current: usize,
    first_frame: bool,
    luminance_shader: Shader,
    adapt_shader: Shader,
}

impl AutoExposurePass {
    pub(crate) fn new(ctx: &Context) -> Result<AutoExposurePass> {
        let n = LOG_LUMINANCE_SIZE;
        let desc = TextureDesc {
            width: n,
            height: n,
            format: TextureFormat::R32f,
            mip_levels: 0,
            filter: Filter::Nearest,
            wrap: Wrap::Clamp,
            label: "tonemap-log-luminance".into(),
        };
        let log_luminance = Framebuffer::new(ctx, vec![Texture2D::new(ctx, &desc)?], None, "tonemap-log-luminance")?;
        let adapted = |i: usize| -> Result<Framebuffer> {
            let label = format!("tonemap-adapted-{i}");
            let mut d = TextureDesc::target(1, 1, TextureFormat::R32f, &label);
            d.filter = Filter::Nearest;
            let fb = Framebuffer::new(ctx, vec![Texture2D::new(ctx, &d)?], None, &label)?;
            fb.clear([0.0; 4]);
            Ok(fb)
        };
        Ok(AutoExposurePass {
            log_luminance,
            adapted: [adapted(0)?, adapted(1)?],
            current: 0,
            first_frame: true,
            luminance_shader: crate::shader(ctx, "tonemap/luminance.glsl", &[])?,
            adapt_shader: crate::shader(ctx, "tonemap/adapt.glsl", &[])?,
        })
    }

    /// Makes the next frame start from the measured value instead of adapting towards it.
    pub(crate) fn reset(&mut self) {
        self.first_frame = true;
    }

    /// Measures `input` and adapts; afterwards [`AutoExposurePass::adapted`] holds the result.
    pub(crate) fn update(&mut self, input: &Texture2D, tri: &FullscreenTriangle, dt: f32, s: &AutoExposureSettings) {
        let _group = DebugGroup::new("auto-exposure");
        {
            let p = self.luminance_shader.bind();
            p.set_i32("u_input", 0);
            p.set_vec2("u_log_range", glam::Vec2::new(s.min_luminance.log2(), s.max_luminance.log2()));
            input.bind(0);
            tri.draw_to(&self.log_luminance);
        }
        let lum = self.log_luminance.color(0);
        lum.generate_mips();
        let next = 1 - self.current;
        {
            let p = self.adapt_shader.bind();
            p.set_i32("u_log_luminance", 0);
            p.set_i32("u_top_level", lum.desc().mip_levels as i32 - 1);
            p.set_i32("u_previous", 1);
            p.set_f32("u_blend", if self.first_frame { 1.0 } else { blend_factor(dt, s.speed) });
            lum.bind(0);
            self.adapted[self.current].color(0).bind(1);
            tri.draw_to(&self.adapted[next]);
        }
        self.current = next;
        self.first_frame = false;
    }

    /// The 1x1 R32F texture holding log2 of the adapted luminance.
    pub(crate) fn adapted(&self) -> &Texture2D {
        self.adapted[self.current].color(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adaptation_is_exponential_in_time_and_frame_rate_independent() {
        let (from, to, speed) = (1.0f32, -3.0f32, 2.0f32);
        // 60 frames of 1/60 s and 30 frames of 1/30 s reach the same point: exp(-speed * 1 s).
        let run = |frames: u32, dt: f32| (0..frames).fold(from, |l, _| adapt_log_luminance(l, to, dt, speed));
        let expected = to + (from - to) * (-speed).exp();
        assert!((run(60, 1.0 / 60.0) - expected).abs() < 1e-4);
        assert!((run(30, 1.0 / 30.0) - expected).abs() < 1e-4);
        assert_eq!(blend_factor(0.0, speed), 0.0);
        assert!((blend_factor(100.0, speed) - 1.0).abs() < 1e-6);
    }
}
