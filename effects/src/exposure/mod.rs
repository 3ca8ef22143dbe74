//! # Auto exposure: a metered histogram, adapted in time
//!
//! A camera's exposure meter, as a post-chain stage ([`crate::post::Slot::Meter`]): it reads the
//! frame's linear HDR colour after the HDR stages and hands the tone mapper the exposure it
//! applies, which replaces the fixed [`crate::tonemap::TonemapSettings::exposure`].
//!
//! 1. A compute pass bins every `sample_step`-th pixel's EV100 (`log2 L + 3`) into a histogram
//!    of `bins` bins over `[min_ev, max_ev]` (group-shared atomics, then one global add per
//!    non-empty bin).
//! 2. A 1×1 pass averages the bins between the `low_percentile` and `high_percentile` of the
//!    pixels (the darkest and brightest left out, as a spot meter ignores the sun), moves the
//!    adapted EV towards it (linearly at `speed_brighten`/`speed_darken` EV/s, exponentially
//!    within `transition_ev`), and writes the exposure `key / 2^(EV - 3) · 2^ev_compensation`.
//!
//! The state stays on the GPU: no read-back in a frame. [`AutoExposure::reading`] reads it for a
//! host (a sync). A black frame reads `min_ev`, a frame at the fp16 maximum about 19 EV, and
//! NaN/Inf pixels read as black/the maximum, so the exposure is always finite and within
//! `[key / 2^(max_ev - 3), key / 2^(min_ev - 3)] · 2^ev_compensation`.
//!
//! The arithmetic is in [`metering`], as plain functions. The metered EV against the exact
//! percentile mean of the read-back frame, the adaptation against [`metering::adapt_ev`], the
//! flicker and the cost are in `docs/effects/exposure.md`, asserted by `tests/tests/exposure.rs`.
//!
//! References: Bevy's `AutoExposure` (histogram, filter percentiles, compensation, separate
//! brighten/darken speeds and its exponential transition); S. Lagarde and C. de Rousiers,
//! "Moving Frostbite to PBR" (2014), on EV100 and metering; the reflected-light meter equation
//! `EV = log2(L S / K)`, with ISO 100 and K = 12.5 (ISO 2720).

pub mod metering;
mod settings;
mod stage;

pub use settings::ExposureSettings;

use glfx_gl::{Buffer, BufferTarget, BufferUsage, Context, DebugGroup, Filter, Framebuffer, Shader, Texture2D};
use glfx_gl::{TextureDesc, TextureFormat};

use crate::common::FullscreenTriangle;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("exposure/histogram.glsl", include_str!("histogram.glsl")),
    ("exposure/meter.glsl", include_str!("meter.glsl")),
    ("exposure/expose.glsl", include_str!("expose.glsl")),
];

/// What the meter holds after a frame, read back by [`AutoExposure::reading`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExposureReading {
    /// The factor the HDR colour is multiplied by before the tone curve.
    pub exposure: f32,
    /// The adapted EV100 the exposure was made from.
    pub ev: f32,
    /// This frame's metered EV100 (the percentile mean), which `ev` moves towards.
    pub metered_ev: f32,
}

/// The meter: its histogram, its 1×1 state ping-pong and its programs.
pub struct AutoExposure {
    ctx: Context,
    size: (u32, u32),
    settings: ExposureSettings,
    histogram_shader: Shader,
    meter_shader: Shader,
    expose_shader: Shader,
    histogram: Buffer,
    state: [Framebuffer; 2],
    current: usize,
    reset: bool,
    tri: FullscreenTriangle,
}

impl AutoExposure {
    /// Validates `settings` and builds the passes. The first metered frame sets the exposure at
    /// once; later ones adapt.
    pub fn new(ctx: &Context, size: (u32, u32), settings: ExposureSettings) -> Result<AutoExposure> {
        let _state = ctx.guard();
        settings.validate()?;
        let state = |i: usize| -> Result<Framebuffer> {
            let label = format!("auto-exposure-state-{i}");
            let mut d = TextureDesc::target(1, 1, TextureFormat::Rgba32f, &label);
            d.filter = Filter::Nearest;
            let fb = Framebuffer::new(ctx, vec![Texture2D::new(ctx, &d)?], None, &label)?;
            fb.clear([0.0; 4]);
            Ok(fb)
        };
        let (histogram_shader, meter_shader, histogram) = Self::build(ctx, &settings)?;
        Ok(AutoExposure {
            ctx: ctx.clone(),
            size,
            histogram_shader,
            meter_shader,
            expose_shader: crate::shader(ctx, "exposure/expose.glsl", &[])?,
            histogram,
            settings,
            state: [state(0)?, state(1)?],
            current: 0,
            reset: true,
            tri: FullscreenTriangle::new(ctx),
        })
    }

    /// The programs and buffer of a bin count (`BINS` is a `#define`).
    fn build(ctx: &Context, s: &ExposureSettings) -> Result<(Shader, Shader, Buffer)> {
        let bins = [("BINS", s.bins.to_string())];
        let histogram = crate::shader(ctx, "exposure/histogram.glsl", &bins)?;
        let meter = crate::shader(ctx, "exposure/meter.glsl", &bins)?;
        let bytes = 4 * s.bins as usize;
        let buffer = Buffer::with_size(ctx, BufferTarget::Storage, bytes, BufferUsage::Dynamic, "auto-exposure-histogram");
        Ok((histogram, meter, buffer))
    }

    /// Records the new size (nothing is sized by it: the histogram is the same at any size).
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &ExposureSettings {
        &self.settings
    }

    /// Validates and applies new settings (on error nothing changes); a new bin count rebuilds
    /// the programs. The adapted state carries over.
    pub fn set_settings(&mut self, settings: ExposureSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        if settings.bins != self.settings.bins {
            (self.histogram_shader, self.meter_shader, self.histogram) = Self::build(&self.ctx, &settings)?;
        }
        self.settings = settings;
        Ok(())
    }

    /// Makes the next metered frame set the exposure at once instead of adapting (after a cut).
    pub fn reset(&mut self) {
        self.reset = true;
    }

    /// Meters `input` (linear HDR) and adapts by `dt` seconds (NaN or negative: 0; capped at
    /// 1 s). Afterwards [`AutoExposure::state`] holds the exposure.
    pub fn meter(&mut self, input: &Texture2D, dt: f32) -> Result<()> {
        let _state = self.ctx.guard();
        let (w, h) = input.size();
        if w == 0 || h == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("auto-exposure");
        let s = &self.settings;
        let range = glam::Vec2::new(s.min_ev, s.max_ev);
        self.histogram.clear_zero();
        self.histogram.bind_base(0);
        {
            let p = self.histogram_shader.bind();
            input.bind(0);
            p.set_i32("u_input", 0);
            p.set_i32("u_step", s.sample_step as i32);
            p.set_vec2("u_ev_range", range);
            let step = s.sample_step * 16;
            p.dispatch(w.div_ceil(step), h.div_ceil(step), 1);
        }
        glfx_gl::storage_barrier();
        let next = 1 - self.current;
        {
            let p = self.meter_shader.bind();
            self.state[self.current].color(0).bind(0);
            p.set_i32("u_previous", 0);
            p.set_vec2("u_ev_range", range);
            p.set_vec2("u_percentiles", glam::Vec2::new(s.low_percentile, s.high_percentile));
            p.set_vec2("u_speeds", glam::Vec2::new(s.speed_brighten, s.speed_darken));
            p.set_f32("u_transition", s.transition_ev);
            p.set_f32("u_dt", if dt.is_nan() { 0.0 } else { dt.clamp(0.0, 1.0) });
            p.set_f32("u_log2_key", s.key.log2() + 3.0 + s.ev_compensation);
            p.set_i32("u_reset", self.reset as i32);
            self.tri.draw_to(&self.state[next]);
        }
        self.current = next;
        self.reset = false;
        Ok(())
    }

    /// The 1×1 RGBA32F state the tone mapper reads: `r` = log2 of the exposure, `g` = the
    /// adapted EV, `b` = the metered EV, `a` = 1 once a frame was metered (0 before: exposure 1).
    pub fn state(&self) -> &Texture2D {
        self.state[self.current].color(0)
    }

    /// Reads the state back (a GPU sync: for a host's read-out, tests and overlays). Before the
    /// first metered frame: exposure 1, EV 0.
    pub fn reading(&self) -> ExposureReading {
        let _state = self.ctx.guard();
        let v = self.state().read_rgba_f32(0);
        ExposureReading { exposure: v[0].exp2(), ev: v[1], metered_ev: v[2] }
    }

    /// The histogram of the last metered frame, bin counts from `min_ev` up (a GPU sync).
    pub fn histogram(&self) -> Vec<u32> {
        let _state = self.ctx.guard();
        self.histogram.read()
    }

    /// Meters `input` as [`AutoExposure::meter`] does with a 60 Hz frame, and writes it
    /// times the exposure into `output` (RGBA16F or wider, of `input`'s size): exposed linear HDR
    /// for a host's own tone mapper. In the post chain the tone mapper reads
    /// [`AutoExposure::state`] instead, with no pass of its own.
    pub fn apply(&mut self, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        self.meter(input, 1.0 / 60.0)?;
        let _state = self.ctx.guard();
        if output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let p = self.expose_shader.bind();
        input.bind(0);
        self.state().bind(1);
        p.set_i32("u_input", 0);
        p.set_i32("u_state", 1);
        self.tri.draw_to(output);
        Ok(())
    }
}
