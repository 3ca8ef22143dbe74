//! Volumetric light scattering as a post-process ("god rays"), after Kenny Mitchell, *Volumetric
//! Light Scattering as a Post-Process*, GPU Gems 3, chapter 13 (2007).
//!
//! Three passes:
//! 1. **Occlusion** at 1/2 or 1/4 resolution (`occlusion.glsl`, one R16F channel): from the
//!    scene depth, a texel is lit (1) where the scene shows sky (depth == 1.0) inside a sun disk
//!    of angular radius `sun_radius` around the sun's screen position, 0 elsewhere. Each texel
//!    box-averages its 2×2 or 4×4 block of depth texels, so the disk edge and the occluders'
//!    silhouettes are antialiased. (The HDR input's own sky brightness is not used: the light
//!    source is the analytic disk only, which keeps the buffer independent of tone and bloom.)
//! 2. **Radial blur** toward the sun (`radial_blur.glsl`), at the same reduced resolution: for
//!    a pixel at `uv`, sample `i = 0..N-1` lies at `uv - (i + 1/2)·Δ`, `Δ = (uv - sun)·density/N`,
//!    and weighs `decay'^(i + 1/2)`: the midpoint rule over the march, where Mitchell places
//!    sample `i` at `(i + 1)·Δ` and weighs it `decay^i`. The sum is multiplied by
//!    `exposure · weight · 100/N · fade` and by the sun colour × intensity. Mitchell's sum
//!    grows linearly with `N`; here it is **normalised by the sample count** (to the demo's
//!    N = 100) and `decay' = decay^(100/N)`
//!    (`ScatteringSettings::step_decay`, `sum_scale`, `sample_weights`), so every preset shows
//!    the same brightness and only the sampling noise changes. Samples off the screen count as
//!    black.
//! 3. **Composite**: `output = input + rays` (bilinear upsample), NaN → 0, clamped to
//!    `[0, 65504]`: the post chain's fold with the rays as its one layer
//!    ([`crate::tonemap::LayerFold`]), the same program the chain's tone mapping folds them in.
//!
//! The rays fade out with [`SunScreen::fade`] as the sun leaves the screen or goes behind the
//! camera. When [`Scattering::is_visible`] is false (fade 0, disabled, or a zero size) the caller
//! should run no pass at all and use its input directly; `apply` then does a plain sanitised copy
//! so it stays correct if called anyway.
//!
//! References: Mitchell, GPU Gems 3 ch. 13 (demo values exposure 0.0034, decay 1.0, density
//! 0.84, weight 5.65, N = 100); the project's `REFERENCES.md`, "Light scattering".

mod settings;
mod stage;

pub use settings::{ScatteringSettings, MAX_SAMPLES, REFERENCE_SAMPLES};

use glfx_core::glam::{Mat2, Vec3};
use glfx_gl::{gl, Context, DebugGroup, Framebuffer, Shader, Texture2D, TextureDesc, TextureFormat};

use crate::common::sun::SunScreen;
use crate::common::{DepthConvention, FullscreenTriangle};
use crate::error::Result;
use crate::tonemap::{Layer, LayerFold, LayerOp, Layers};

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("scattering/occlusion.glsl", include_str!("occlusion.glsl")),
    ("scattering/radial_blur.glsl", include_str!("radial_blur.glsl")),
];

/// The reduced-resolution buffers.
struct Targets {
    occlusion: Framebuffer,
    rays: Framebuffer,
}

/// The light-scattering effect: owns its two reduced-resolution buffers and four programs.
pub struct Scattering {
    ctx: Context,
    settings: ScatteringSettings,
    size: (u32, u32),
    targets: Option<Targets>,
    occlusion: Shader,
    /// The scene depth's convention the occlusion program is built for.
    depth_convention: DepthConvention,
    blur: Shader,
    /// The standalone composite: the chain's fold with the rays as its one layer.
    fold: LayerFold,
    triangle: FullscreenTriangle,
}

/// Size of the reduced buffers for a full size and divisor (rounded up, at least 1).
pub fn reduced_size(size: (u32, u32), downsample: u32) -> (u32, u32) {
    let d = downsample.max(1);
    (size.0.div_ceil(d).max(1), size.1.div_ceil(d).max(1))
}

/// `v` with NaN → 0 and each channel clamped to `[0, 65504]`.
pub fn sanitize_color(v: Vec3) -> Vec3 {
    let f = |x: f32| if x.is_nan() { 0.0 } else { x.clamp(0.0, glfx_core::brdf::FP16_MAX) };
    Vec3::new(f(v.x), f(v.y), f(v.z))
}

impl Scattering {
    /// Builds the programs and, for a non-zero `size`, the buffers.
    pub fn new(ctx: &Context, size: (u32, u32), settings: ScatteringSettings) -> Result<Scattering> {
        let _state = ctx.guard();
        settings.validate()?;
        let mut s = Scattering {
            ctx: ctx.clone(),
            occlusion: occlusion_shader(ctx, settings.downsample, DepthConvention::Standard)?,
            depth_convention: DepthConvention::Standard,
            blur: crate::shader(ctx, "scattering/radial_blur.glsl", &[])?,
            fold: LayerFold::new(ctx)?,
            triangle: FullscreenTriangle::new(ctx),
            settings,
            size: (0, 0),
            targets: None,
        };
        s.resize(size)?;
        Ok(s)
    }

    /// Reallocates the buffers for a new full size. A zero dimension frees them; the effect then
    /// only copies until resized to a real size.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        let _state = self.ctx.guard();
        self.size = size;
        self.targets = None;
        if size.0 == 0 || size.1 == 0 {
            return Ok(());
        }
        let (w, h) = reduced_size(size, self.settings.downsample);
        let target = |label: &str, format: TextureFormat| -> Result<Framebuffer> {
            let tex = Texture2D::new(&self.ctx, &TextureDesc::target(w, h, format, label))?;
            Ok(Framebuffer::new(&self.ctx, vec![tex], None, &format!("{label}-fbo"))?)
        };
        self.targets = Some(Targets {
            occlusion: target("scattering-occlusion", TextureFormat::R16f)?,
            rays: target("scattering-rays", TextureFormat::Rgba16f)?,
        });
        Ok(())
    }

    /// The current settings.
    pub fn settings(&self) -> &ScatteringSettings {
        &self.settings
    }

    /// Replaces the settings (validated first; a new `downsample` rebuilds the occlusion program
    /// and the buffers).
    pub fn set_settings(&mut self, settings: ScatteringSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        let rebuild = settings.downsample != self.settings.downsample;
        if rebuild {
            self.occlusion = occlusion_shader(&self.ctx, settings.downsample, self.depth_convention)?;
        }
        self.settings = settings;
        if rebuild {
            self.resize(self.size)?;
        }
        Ok(())
    }

    /// How [`Scattering::render_rays`]' texture combines with the input, as a tone-mapping
    /// layer: added (the composite's `input + rays`).
    pub const LAYER: LayerOp = LayerOp::Add(1.0);

    /// Which depth value is the sky in the scene depth that `apply` and `render_rays` get
    /// (default [`DepthConvention::Standard`]); a change rebuilds the occlusion program.
    pub fn set_depth_convention(&mut self, convention: DepthConvention) -> Result<()> {
        if convention != self.depth_convention {
            let _state = self.ctx.guard();
            self.occlusion = occlusion_shader(&self.ctx, self.settings.downsample, convention)?;
            self.depth_convention = convention;
        }
        Ok(())
    }

    /// True when the rays have something to show: enabled, a non-zero size, `sun.fade > 0` and
    /// a non-zero sun intensity. When false, the caller should skip the effect entirely (no
    /// pass); `apply` would only copy.
    pub fn is_visible(&self, sun: &SunScreen) -> bool {
        let s = &self.settings;
        s.enabled
            && self.targets.is_some()
            && sun.in_front
            && sun.fade > 0.0
            && s.sun_intensity > 0.0
            && s.exposure * s.weight > 0.0
    }

    /// The light/occlusion buffer of the last `apply` (for the debug overlay): the lit fraction
    /// of each reduced texel (R16F, 1 where all of its block shows the sun disk); `None` at a
    /// zero size.
    pub fn occlusion_texture(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.occlusion.color(0))
    }

    /// The blurred rays of the last `apply` (reduced resolution, before the composite).
    pub fn rays_texture(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.rays.color(0))
    }

    /// Writes `input + rays` into `output`. `depth` is the scene depth (Depth24/Depth32f, compare
    /// mode off) at the effect's size; `sun_color` is linear (multiplied by `sun_intensity`).
    /// With nothing to show (see [`Scattering::is_visible`]) this is a sanitised copy.
    pub fn apply(
        &mut self,
        input: &Texture2D,
        depth: &Texture2D,
        sun: &SunScreen,
        sun_color: Vec3,
        output: &Framebuffer,
    ) -> Result<()> {
        let _state = self.ctx.guard();
        let _group = DebugGroup::new("scattering");
        let rays = self.rays_pass(depth, sun, sun_color).map(|t| Layer { texture: t.rays.color(0), op: Self::LAYER });
        // With nothing to show, the fold with no layer: a sanitised copy.
        self.fold.apply(input, &Layers::new(rays)?, output)
    }

    /// Computes the rays without compositing them: the reduced-resolution texture to add to the
    /// input (the post chain adds it inside its tone-mapping pass). `None` when there is nothing
    /// to show ([`Scattering::is_visible`]): then no pass runs.
    pub fn render_rays(&mut self, depth: &Texture2D, sun: &SunScreen, sun_color: Vec3) -> Option<&Texture2D> {
        let _state = self.ctx.guard();
        let _group = DebugGroup::new("scattering");
        self.rays_pass(depth, sun, sun_color).map(|t| t.rays.color(0))
    }

    fn rays_pass(&self, depth: &Texture2D, sun: &SunScreen, sun_color: Vec3) -> Option<&Targets> {
        if !self.is_visible(sun) {
            return None;
        }
        let targets = self.targets.as_ref()?;
        self.occlusion_pass(targets, depth, sun);
        self.blur_pass(targets, sun, sun_color);
        Some(targets)
    }

    fn occlusion_pass(&self, targets: &Targets, depth: &Texture2D, sun: &SunScreen) {
        let _pass = DebugGroup::new("scattering-occlusion");
        let j = sun.uv_per_radian;
        let det = j.determinant();
        // A degenerate Jacobian (never the case for a visible sun) shows no disk.
        let (inv, radius) = if det.is_finite() && det.abs() > 1e-12 {
            (j.inverse(), self.settings.sun_radius)
        } else {
            (Mat2::ZERO, -1.0)
        };
        let p = self.occlusion.bind();
        depth.bind(0);
        p.set_i32("u_depth", 0);
        p.set_vec2("u_sun_uv", sun.uv);
        p.set_f32("u_radius", radius);
        unsafe { gl::UniformMatrix2fv(p.location("u_radian_per_uv"), 1, gl::FALSE, inv.as_ref().as_ptr()) };
        self.triangle.draw_to(&targets.occlusion);
    }

    fn blur_pass(&self, targets: &Targets, sun: &SunScreen, sun_color: Vec3) {
        let _pass = DebugGroup::new("scattering-radial-blur");
        let s = &self.settings;
        let p = self.blur.bind();
        targets.occlusion.color(0).bind(0);
        p.set_i32("u_occlusion", 0);
        p.set_vec2("u_sun_uv", sun.uv);
        p.set_i32("u_samples", s.samples as i32);
        p.set_vec3("u_sun_color", sanitize_color(sun_color * s.sun_intensity));
        p.set_f32("u_density", s.density);
        p.set_f32("u_step_decay", s.step_decay());
        p.set_f32("u_scale", s.sum_scale() * sun.fade.clamp(0.0, 1.0));
        self.triangle.draw_to(&targets.rays);
    }
}

fn occlusion_shader(ctx: &Context, downsample: u32, depth: DepthConvention) -> Result<Shader> {
    let mut defines = vec![("DOWNSAMPLE", downsample.to_string())];
    if depth == DepthConvention::Reversed {
        defines.push(("DEPTH_REVERSED", String::new()));
    }
    crate::shader(ctx, "scattering/occlusion.glsl", &defines)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduced_size_rounds_up_and_never_zero() {
        assert_eq!(reduced_size((1280, 720), 2), (640, 360));
        assert_eq!(reduced_size((1281, 721), 4), (321, 181));
        assert_eq!(reduced_size((1, 1), 4), (1, 1));
        assert_eq!(reduced_size((0, 5), 2), (1, 3));
    }

    #[test]
    fn sanitize_color_clamps() {
        let v = sanitize_color(Vec3::new(f32::NAN, f32::INFINITY, -3.0));
        assert_eq!(v, Vec3::new(0.0, 65504.0, 0.0));
    }
}
