//! Tone mapping and the display encode: the final pass from the linear HDR target to an LDR
//! (UNORM, e.g. RGBA8) framebuffer or the window.
//!
//! Per pixel: `c = sanitize(exposure * hdr)` (NaN → 0, clamp to [0, 65504]), then one
//! [`Operator`] (the thesis's exponential `1 - exp(-c)` and Reinhard `c/(c+1)`; Narkowicz's
//! ACES fit; AgX with Wrensch's polynomial fit of the base curve; Khronos PBR Neutral; none),
//! clamp to [0, 1], then the [`Encode`]: the exact piecewise sRGB curve (default) or the
//! thesis's `pow(x, 1/g)`. Colour textures are decoded by the sampler (`GL_SRGB8_ALPHA8`), so
//! lighting is linear throughout; `GL_FRAMEBUFFER_SRGB` is off during this pass because the
//! shader encodes.
//!
//! Each operator / encode / view / auto-exposure combination is its own program, built from
//! `#define`s when [`Tonemap::new`] or [`Tonemap::set_settings`] first selects it and cached
//! afterwards. Optional auto exposure averages log2 luminance through a mip chain (the
//! geometric mean) and adapts it exponentially in time (see [`AutoExposureSettings`]); when off
//! it allocates nothing and costs no pass. [`View::NanInf`] highlights NaN and Inf input.
//!
//! References: the thesis (sections 3.5.3-3.5.4, eqs. 1-3); K. Narkowicz, "ACES Filmic Tone
//! Mapping Curve" (2015); T. Sobotka, AgX, and B. Wrensch, "Minimal AgX Implementation" (2023);
//! Khronos PBR Neutral specification (KhronosGroup/ToneMapping); IEC 61966-2-1 (sRGB);
//! Reinhard et al., "Photographic Tone Reproduction" (2002) for the key / log-average
//! luminance. [`curves`] holds the CPU reference of every formula.

pub mod auto_exposure;
mod blit;
pub mod curves;
mod fold;
pub mod layers;
pub mod settings;

use std::collections::HashMap;

pub use blit::Blit;
pub use fold::LayerFold;
pub use layers::{Layer, LayerOp, Layers, MAX_LAYERS};
pub use settings::{AutoExposureSettings, Encode, Operator, TonemapSettings, View};

use glfx_gl::{gl, Context, DebugGroup, Framebuffer, Shader, Texture2D};

use crate::common::FullscreenTriangle;
use crate::error::Result;
use auto_exposure::AutoExposurePass;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("tonemap/tonemap.glsl", include_str!("tonemap.glsl")),
    ("tonemap/operators.glsl", include_str!("operators.glsl")),
    ("tonemap/luminance.glsl", include_str!("luminance.glsl")),
    ("tonemap/adapt.glsl", include_str!("adapt.glsl")),
    ("tonemap/copy.glsl", include_str!("copy.glsl")),
    ("tonemap/display.glsl", include_str!("display.glsl")),
    ("tonemap/encode.glsl", include_str!("encode.glsl")),
    ("tonemap/srgb8_table.glsl", include_str!("srgb8_table.glsl")),
];

/// The `#define`s for `tonemap/display.glsl` (tone mapping inside the lit and sky shaders, for
/// a frame with no post effect: no HDR target, no pass): `DISPLAY_OUTPUT`, the operator's and
/// the encode's. `None` when the settings need the pass: auto exposure (it measures the HDR
/// frame) or a debug view.
pub fn display_defines(s: &TonemapSettings) -> Option<Vec<(&'static str, String)>> {
    if s.auto_exposure.is_some() || s.view != View::Tonemapped {
        return None;
    }
    let mut d = vec![("DISPLAY_OUTPUT", String::new())];
    d.extend(Variant::of(s).defines());
    Some(d)
}

/// Whether display output into `target` can leave the sRGB encode to GL: the exact sRGB curve
/// and an `SRGB8_ALPHA8` colour attachment, written with `GL_FRAMEBUFFER_SRGB` on. The shader
/// then skips its three `pow`s per pixel (`ENCODE_BY_TARGET`).
pub fn encodes_in_target(s: &TonemapSettings, target: &glfx_gl::Framebuffer) -> bool {
    matches!(s.encode, Encode::Srgb)
        && target.color_count() > 0
        && target.color(0).desc().format == glfx_gl::TextureFormat::Srgb8Alpha8
}

/// Sets `tonemap/display.glsl`'s uniforms on the bound `program`.
pub fn set_display_uniforms(program: &glfx_gl::Program, s: &TonemapSettings) {
    program.set_f32("u_exposure", s.exposure);
    if let Encode::Gamma(g) = s.encode {
        program.set_f32("u_inv_gamma", 1.0 / g);
    }
}

/// Frame time assumed for adaptation until [`Tonemap::set_frame_time`] is called.
pub const DEFAULT_FRAME_TIME: f32 = 1.0 / 60.0;

/// What selects a program: everything that is a `#define`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Variant {
    operator: Operator,
    gamma: bool,
    view: View,
    auto: bool,
    /// The exposure comes from a meter's 1×1 texture (`METERED_EXPOSURE`), in place of the
    /// fixed one and of `auto`.
    metered: bool,
    layers: layers::LayerKey,
    /// The exact sRGB curve into an `SRGB8_ALPHA8` target: GL encodes (`ENCODE_BY_TARGET`).
    target_encodes: bool,
}

impl Variant {
    fn of(s: &TonemapSettings) -> Variant {
        Variant {
            operator: s.operator,
            gamma: matches!(s.encode, Encode::Gamma(_)),
            view: s.view,
            auto: s.auto_exposure.is_some(),
            metered: false,
            layers: layers::LayerKey::default(),
            target_encodes: false,
        }
    }

    /// This variant for drawing into `output`.
    fn for_target(self, s: &TonemapSettings, output: &Framebuffer) -> Variant {
        Variant { target_encodes: s.view == View::Tonemapped && encodes_in_target(s, output), ..self }
    }

    fn defines(self) -> Vec<(&'static str, String)> {
        let mut d = vec![(self.operator.define(), "1".to_string())];
        if self.gamma {
            d.push(("ENCODE_GAMMA", "1".into()));
        }
        if self.view == View::NanInf {
            d.push(("VIEW_NAN_INF", "1".into()));
        }
        if self.metered {
            d.push(("METERED_EXPOSURE", "1".into()));
        } else if self.auto {
            d.push(("AUTO_EXPOSURE", "1".into()));
        }
        if self.target_encodes {
            d.push(("ENCODE_BY_TARGET", "1".into()));
        }
        d.extend(self.layers.defines());
        d
    }
}

/// The tone-mapping pass. See the module documentation.
pub struct Tonemap {
    ctx: Context,
    size: (u32, u32),
    settings: TonemapSettings,
    programs: HashMap<Variant, Shader>,
    tri: FullscreenTriangle,
    auto: Option<AutoExposurePass>,
    frame_time: f32,
}

impl Tonemap {
    /// Validates `settings` and builds the program they select (and the auto-exposure targets
    /// when enabled). `size` is the output size; a zero dimension makes [`Tonemap::apply`] a
    /// no-op until [`Tonemap::resize`].
    pub fn new(ctx: &Context, size: (u32, u32), settings: TonemapSettings) -> Result<Tonemap> {
        let _state = ctx.guard();
        crate::register_shaders(ctx);
        let mut t = Tonemap {
            ctx: ctx.clone(),
            size,
            settings: TonemapSettings::THESIS,
            programs: HashMap::new(),
            tri: FullscreenTriangle::new(ctx),
            auto: None,
            frame_time: DEFAULT_FRAME_TIME,
        };
        t.set_settings(settings)?;
        Ok(t)
    }

    /// The current settings.
    pub fn settings(&self) -> &TonemapSettings {
        &self.settings
    }

    /// Validates and applies new settings, compiling their program on first use. Enabling auto
    /// exposure allocates its targets (the first frame then starts at the measured luminance);
    /// disabling it frees them. On error nothing changes.
    pub fn set_settings(&mut self, settings: TonemapSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        let variant = Variant::of(&settings);
        if !self.programs.contains_key(&variant) {
            let shader = crate::shader(&self.ctx, "tonemap/tonemap.glsl", &variant.defines())?;
            self.programs.insert(variant, shader);
        }
        match (&settings.auto_exposure, self.auto.is_some()) {
            (Some(_), false) => self.auto = Some(AutoExposurePass::new(&self.ctx)?),
            (None, true) => self.auto = None,
            _ => {}
        }
        self.settings = settings;
        Ok(())
    }

    /// Number of programs compiled so far (one per operator / encode / view / auto combination
    /// used).
    pub fn compiled_variants(&self) -> usize {
        self.programs.len()
    }

    /// Records the new output size. Nothing is size-dependent except that a zero dimension
    /// disables [`Tonemap::apply`].
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        Ok(())
    }

    /// The size given to `new` / `resize`.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Seconds since the previous frame, used by auto-exposure adaptation (default 1/60).
    /// NaN and negative values count as 0; values are capped at 1 s.
    pub fn set_frame_time(&mut self, seconds: f32) {
        self.frame_time = if seconds.is_nan() { 0.0 } else { seconds.clamp(0.0, 1.0) };
    }

    /// Makes the next auto-exposure frame start at the measured luminance (after a cut).
    pub fn reset_adaptation(&mut self) {
        if let Some(a) = &mut self.auto {
            a.reset();
        }
    }

    /// Reads back the adapted luminance (a GPU sync: for tests and debug overlays). `None`
    /// when auto exposure is off.
    pub fn adapted_luminance(&self) -> Option<f32> {
        let _state = self.ctx.guard();
        self.auto.as_ref().map(|a| a.adapted().read_rgba_f32(0)[0].exp2())
    }

    /// The exposure the last frame used: `exposure * key / adapted` with auto exposure (reads
    /// back, see [`Tonemap::adapted_luminance`]), else `exposure`.
    pub fn current_exposure(&self) -> f32 {
        match (&self.settings.auto_exposure, self.adapted_luminance()) {
            (Some(a), Some(l)) => self.settings.exposure * a.key / l,
            _ => self.settings.exposure,
        }
    }

    /// Tone-maps `input` (linear HDR) into `output`: an LDR target (its full size), or a borrowed
    /// framebuffer such as the window's or a host's (its viewport rectangle). With auto exposure
    /// this first measures `input` and adapts by one frame.
    pub fn apply(&mut self, input: &Texture2D, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 {
            return Ok(());
        }
        let _group = DebugGroup::new("tonemap");
        self.update_exposure(input);
        output.bind();
        // Into an sRGB target, the variant that leaves the encode to GL, built on first use; if it
        // cannot be built (a broken file under hot reload) the shader-encoding one draws.
        let base = Variant::of(&self.settings);
        let mut variant = base.for_target(&self.settings, output);
        if !self.programs.contains_key(&variant) {
            match crate::shader(&self.ctx, "tonemap/tonemap.glsl", &variant.defines()) {
                Ok(shader) => {
                    self.programs.insert(variant, shader);
                }
                Err(_) => variant = base,
            }
        }
        self.draw(input, variant, &Layers::NONE);
        Ok(())
    }

    /// [`Tonemap::apply`] with `layers` composited onto `input` in the same pass: the post
    /// chain's folded composites (see [`layers`]). Auto exposure meters
    /// `input` before the layers. A layer combination's program is compiled on first use; a
    /// compile failure is the error.
    pub fn apply_layers(&mut self, input: &Texture2D, layers: &Layers, output: &Framebuffer) -> Result<()> {
        self.apply_metered(input, layers, None, output)
    }

    /// [`Tonemap::apply_layers`] with the exposure read from `exposure`, a meter's 1×1 texture
    /// whose `r` is log2 of the factor (a [`crate::post::Slot::Meter`] stage's, such as
    /// [`crate::exposure::AutoExposure::state`]). It replaces the fixed exposure and this tone
    /// mapper's own auto exposure, which then runs no pass. `None`: [`Tonemap::apply_layers`].
    pub fn apply_metered(
        &mut self,
        input: &Texture2D,
        layers: &Layers,
        exposure: Option<&Texture2D>,
        output: &Framebuffer,
    ) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 {
            return Ok(());
        }
        let base = Variant { layers: layers::LayerKey::of(layers), ..Variant::of(&self.settings) };
        let variant = Variant { metered: exposure.is_some(), ..base }.for_target(&self.settings, output);
        if !self.programs.contains_key(&variant) {
            let shader = crate::shader(&self.ctx, "tonemap/tonemap.glsl", &variant.defines())?;
            self.programs.insert(variant, shader);
        }
        let _group = DebugGroup::new("tonemap");
        if exposure.is_none() {
            self.update_exposure(input);
        }
        output.bind();
        if let Some(e) = exposure {
            e.bind(1);
        }
        self.draw(input, variant, layers);
        Ok(())
    }

    fn update_exposure(&mut self, input: &Texture2D) {
        if let (Some(pass), Some(s)) = (&mut self.auto, &self.settings.auto_exposure) {
            pass.update(input, &self.tri, self.frame_time, s);
        }
    }

    /// Draws into the bound framebuffer and viewport.
    fn draw(&self, input: &Texture2D, variant: Variant, layers: &Layers) {
        let s = &self.settings;
        let Some(shader) = self.programs.get(&variant) else { return };
        let p = shader.bind();
        layers::bind(&p, layers);
        p.set_i32("u_input", 0);
        p.set_f32("u_exposure", s.exposure);
        if let Encode::Gamma(g) = s.encode {
            p.set_f32("u_inv_gamma", 1.0 / g);
        }
        input.bind(0);
        if variant.metered {
            // Bound to unit 1 by `apply_metered`.
            p.set_i32("u_metered", 1);
        } else if let (Some(pass), Some(a)) = (&self.auto, &s.auto_exposure) {
            p.set_i32("u_adapted", 1);
            p.set_f32("u_key", a.key);
            pass.adapted().bind(1);
        }
        // The state guard's baseline has `GL_FRAMEBUFFER_SRGB` off: the shader encodes, unless
        // this variant leaves the encode to an sRGB target.
        if variant.target_encodes {
            unsafe { gl::Enable(gl::FRAMEBUFFER_SRGB) };
        }
        self.tri.draw();
        if variant.target_encodes {
            unsafe { gl::Disable(gl::FRAMEBUFFER_SRGB) };
        }
    }
}
