//! # Ambient occlusion: GTAO from depth
//!
//! Ground-truth-based ambient occlusion over a depth buffer, in four passes:
//! 1. **linear depth MIP chain** (R32F): linear view depth from the scene depth (either
//!    convention), then up to 4 more levels, each the nearest of 2×2, so that the wide samples
//!    of a large radius read a small level instead of thrashing level 0. At half resolution
//!    the first level written is level 1, straight from the scene depth: nothing reads a
//!    full-resolution level there;
//! 2. **GTAO** ([`AoSettings::slices`] directions, [`AoSettings::steps`] samples each way, at
//!    full or half resolution): per slice the two horizons within the world-space radius, the
//!    cosine-weighted visibility between them integrated analytically ([`math`]). It writes
//!    the texel's depth beside its AO, so the next two passes gather both;
//! 3. **denoise**: a depth-aware 4×4 box at the estimate's resolution that averages the
//!    per-pixel rotation pattern away;
//! 4. (half resolution) **upsample** by depth to the scene's size; then intensity and power,
//!    into an R8 texture of the scene's size (255 = unoccluded).
//!
//! Normals come from the depth (the smaller one-sided difference on each axis, as Filament's
//! SAO reconstructs them) unless the caller has view-space normals ([`AoInput::normals`]).
//! With `falloff = 0` the estimate is of the cosine-weighted visibility within the radius,
//! the definition `glfx_tests::ao_reference` ray-casts.
//!
//! References: J. Jimenez, X. Wu, A. Pesce, A. Jarabo, "Practical Real-Time Strategies for
//! Accurate Indirect Occlusion" (SIGGRAPH 2016 course; the slice integral, eq. 10, and the
//! distance falloff); F. Filip, XeGTAO (Intel, 2021: the depth MIP chain and its sampling
//! offset); M. McGuire et al., "Scalable Ambient Obscurance" (HPG 2012: normals from depth).

mod feature;
pub mod math;
mod settings;

pub use settings::{AoResolution, AoSettings};

use std::collections::HashMap;

use glam::Mat4;
use glfx_gl::{Context, DebugGroup, Filter, Framebuffer, Shader, Texture2D, TextureDesc, TextureFormat, Wrap};

use crate::common::{DepthConvention, FullscreenTriangle};
use crate::post::SceneDepth;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("ao/linearize.glsl", include_str!("linearize.glsl")),
    ("ao/downsample.glsl", include_str!("downsample.glsl")),
    ("ao/gtao.glsl", include_str!("gtao.glsl")),
    ("ao/denoise.glsl", include_str!("denoise.glsl")),
    ("ao/upsample.glsl", include_str!("upsample.glsl")),
    ("ao/shape.glsl", include_str!("shape.glsl")),
];

/// Levels of the depth MIP chain, at most.
const DEPTH_LEVELS: u32 = 5;
/// The linear depth written for the sky and anything beyond it.
const FAR_CAP: f32 = 1.0e6;

/// What the AO reads.
#[derive(Clone, Copy)]
pub struct AoInput<'a> {
    /// The scene depth and its convention, of the size given to `new`.
    pub depth: SceneDepth<'a>,
    /// The camera's view → clip matrix that depth was rendered with (a perspective one).
    pub projection: Mat4,
    /// View-space unit normals (rgb), the depth's size, when the caller has them.
    pub normals: Option<&'a Texture2D>,
}

/// The depth chain, the raw AO and the result.
struct Targets {
    /// One framebuffer per depth level (dropped before the texture they draw into).
    levels: Vec<Framebuffer>,
    depth: Texture2D,
    raw: Framebuffer,
    /// The denoised AO at half resolution, before the upsample (none at full resolution).
    denoised: Option<Framebuffer>,
    out: Framebuffer,
}

/// The GTAO passes and their targets.
pub struct Ao {
    ctx: Context,
    size: (u32, u32),
    settings: AoSettings,
    programs: HashMap<String, Shader>,
    tri: FullscreenTriangle,
    targets: Option<Targets>,
}

impl Ao {
    /// Validates `settings` and builds the programs they use; the targets of `size` are made on
    /// the first `apply`.
    pub fn new(ctx: &Context, size: (u32, u32), settings: AoSettings) -> Result<Ao> {
        let _state = ctx.guard();
        settings.validate()?;
        let mut ao = Ao { ctx: ctx.clone(), size, settings, programs: HashMap::new(), tri: FullscreenTriangle::new(ctx), targets: None };
        ao.build(false, false)?;
        Ok(ao)
    }

    /// Drops the targets; the next `apply` makes them at `size`.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.targets = None;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &AoSettings {
        &self.settings
    }

    /// Validates and applies new settings (a new resolution remakes the targets; on error
    /// nothing changes).
    pub fn set_settings(&mut self, settings: AoSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        let old = std::mem::replace(&mut self.settings, settings);
        if let Err(e) = self.build(false, false) {
            self.settings = old;
            return Err(e);
        }
        if old.resolution != self.settings.resolution {
            self.targets = None;
        }
        Ok(())
    }

    /// The AO of the last [`Ao::render`] (R8, the scene's size, 1 = unoccluded).
    pub fn texture(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.out.color(0))
    }

    /// The raw AO before the denoise (RG32F, the estimate's resolution: the AO in red, the
    /// linear depth in green), for inspection.
    pub fn raw_texture(&self) -> Option<&Texture2D> {
        self.targets.as_ref().map(|t| t.raw.color(0))
    }

    /// The depth level the estimate runs at: 0, or 1 at half resolution where the size has
    /// a second level.
    fn base_level(&self) -> u32 {
        let wanted = match self.settings.resolution {
            AoResolution::Full => 0,
            AoResolution::Half => 1,
        };
        wanted.min(depth_levels(self.size) - 1)
    }

    /// Compiles (once) the programs of this settings' variant: the GTAO pass for its slices,
    /// steps and level, with or without normals, and the passes that read the scene depth for
    /// `reversed`.
    fn build(&mut self, reversed: bool, normals: bool) -> Result<()> {
        let scene = depth_defines(reversed);
        let mut variants = vec![("ao/downsample.glsl", Vec::new()), ("ao/gtao.glsl", self.gtao_defines(normals))];
        if self.base_level() == 0 {
            variants.push(("ao/linearize.glsl", scene));
            variants.push(("ao/denoise.glsl", vec![("FINAL", "1".to_string())]));
        } else {
            variants.push(("ao/downsample.glsl", from_scene(&scene)));
            variants.push(("ao/denoise.glsl", Vec::new()));
            variants.push(("ao/upsample.glsl", scene));
        }
        for (file, defines) in variants {
            let key = format!("{file}{defines:?}");
            if !self.programs.contains_key(&key) {
                let shader = crate::shader(&self.ctx, file, &defines)?;
                self.programs.insert(key, shader);
            }
        }
        Ok(())
    }

    /// The GTAO pass's variant: the settings' slices and steps, the level, the normals input.
    fn gtao_defines(&self, normals: bool) -> Vec<(&'static str, String)> {
        let s = &self.settings;
        let mut d = vec![
            ("SLICES", s.slices.to_string()),
            ("STEPS", s.steps.to_string()),
            ("BASE_LEVEL", self.base_level().to_string()),
        ];
        if normals {
            d.push(("NORMALS", "1".to_string()));
        }
        d
    }

    fn program(&self, file: &str, defines: &[(&str, String)]) -> &Shader {
        &self.programs[&format!("{file}{defines:?}")]
    }

    /// Estimates the AO of `input` into the effect's own texture ([`Ao::texture`]) and returns
    /// it; `None` at a zero size.
    pub fn render(&mut self, input: &AoInput) -> Result<Option<&Texture2D>> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 {
            return Ok(None);
        }
        self.passes(input, None)?;
        Ok(self.texture())
    }

    /// Estimates the AO of `input` and writes it into `output`'s red channel (its viewport, of
    /// the size given to `new`): 1 unoccluded, 0 fully occluded.
    pub fn apply(&mut self, input: &AoInput, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        if self.size.0 == 0 || self.size.1 == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        self.passes(input, Some(output))
    }

    fn passes(&mut self, input: &AoInput, output: Option<&Framebuffer>) -> Result<()> {
        let reversed = input.depth.convention == DepthConvention::Reversed;
        self.build(reversed, input.normals.is_some())?;
        if self.targets.is_none() {
            self.targets = Some(targets(&self.ctx, self.size, self.base_level())?);
        }
        let _group = DebugGroup::new("ao");
        self.depth_chain(input, reversed);
        self.gtao(input);
        let t = self.targets.as_ref().expect("made above");
        let out = output.unwrap_or(&t.out);
        let Some(denoised) = &t.denoised else {
            let p = self.program("ao/denoise.glsl", &[("FINAL", "1".to_string())]).bind();
            t.raw.color(0).bind(0);
            p.set_i32("u_ao", 0);
            p.set_f32("u_intensity", self.settings.intensity);
            p.set_f32("u_power", self.settings.power);
            self.tri.draw_to(out);
            return Ok(());
        };
        let p = self.program("ao/denoise.glsl", &[]).bind();
        t.raw.color(0).bind(0);
        p.set_i32("u_ao", 0);
        self.tri.draw_to(denoised);
        let p = self.program("ao/upsample.glsl", &depth_defines(reversed)).bind();
        denoised.color(0).bind(0);
        p.set_i32("u_ao", 0);
        input.depth.texture.bind(1);
        p.set_i32("u_depth", 1);
        set_linear_depth(&p, input);
        p.set_f32("u_intensity", self.settings.intensity);
        p.set_f32("u_power", self.settings.power);
        self.tri.draw_to(out);
        Ok(())
    }

    /// The linear depth chain from the scene depth: level 0 at full resolution; at half, level
    /// 1 from the scene depth's 2×2s (level 0 is then never written), then each level from the
    /// one above.
    fn depth_chain(&self, input: &AoInput, reversed: bool) {
        let t = self.targets.as_ref().expect("made by passes");
        let scene = depth_defines(reversed);
        let first = self.base_level() as usize;
        let p = if first == 0 {
            self.program("ao/linearize.glsl", &scene).bind()
        } else {
            let p = self.program("ao/downsample.glsl", &from_scene(&scene)).bind();
            p.set_i32("u_source", 0);
            p
        };
        input.depth.texture.bind(0);
        p.set_i32("u_depth", 0);
        set_linear_depth(&p, input);
        self.tri.draw_to(&t.levels[first]);
        let p = self.program("ao/downsample.glsl", &[]).bind();
        t.depth.bind(0);
        p.set_i32("u_depth", 0);
        for (level, fb) in t.levels.iter().enumerate().skip(first + 1) {
            p.set_i32("u_source", level as i32 - 1);
            self.tri.draw_to(fb);
        }
    }

    fn gtao(&self, input: &AoInput) {
        let (t, s) = (self.targets.as_ref().expect("made by passes"), &self.settings);
        let p = self.program("ao/gtao.glsl", &self.gtao_defines(input.normals.is_some())).bind();
        t.depth.bind(0);
        p.set_i32("u_depth", 0);
        if let Some(n) = input.normals {
            n.bind(1);
            p.set_i32("u_normals", 1);
        }
        let m = input.projection;
        p.set_vec4("u_proj", glam::Vec4::new(m.x_axis.x, m.y_axis.y, m.z_axis.x, m.z_axis.y));
        p.set_f32("u_radius", s.radius);
        p.set_f32("u_falloff", s.falloff);
        p.set_f32("u_far_cap", FAR_CAP);
        p.set_f32("u_max_level", (t.levels.len() - 1) as f32);
        self.tri.draw_to(&t.raw);
    }
}

/// The variant of a pass that linearizes the scene depth: its convention.
fn depth_defines(reversed: bool) -> Vec<(&'static str, String)> {
    if reversed {
        vec![("DEPTH_REVERSED", "1".to_string())]
    } else {
        Vec::new()
    }
}

/// The downsample's variant that reads the scene depth (`scene`: its convention).
fn from_scene(scene: &[(&'static str, String)]) -> Vec<(&'static str, String)> {
    let mut d = scene.to_vec();
    d.push(("FROM_SCENE", "1".to_string()));
    d
}

/// common/linear_depth.glsl's uniforms for `input`'s projection.
fn set_linear_depth(p: &glfx_gl::program::Program, input: &AoInput) {
    p.set_f32("u_p22", input.projection.z_axis.z);
    p.set_f32("u_p32", input.projection.w_axis.z);
    p.set_f32("u_far_cap", FAR_CAP);
}

/// Levels of the depth chain for `size` (at least 1).
fn depth_levels((w, h): (u32, u32)) -> u32 {
    DEPTH_LEVELS.min(glfx_gl::texture::mip_count(w, h)).max(1)
}

/// The depth chain of `size` (up to [`DEPTH_LEVELS`] levels), the raw AO at `base`'s level
/// size and the R8 result.
fn targets(ctx: &Context, (w, h): (u32, u32), base: u32) -> Result<Targets> {
    let levels = depth_levels((w, h));
    let desc = TextureDesc { mip_levels: levels, filter: Filter::Nearest, wrap: Wrap::Clamp, ..TextureDesc::target(w, h, TextureFormat::R32f, "ao-depth") };
    let depth = Texture2D::new(ctx, &desc)?;
    let fbs: Result<Vec<Framebuffer>> =
        (0..levels).map(|l| Ok(Framebuffer::mip_level(ctx, &depth, l, &format!("ao-depth-{l}"))?)).collect();
    let (rw, rh) = depth.level_size(base.min(levels - 1));
    let raw = Framebuffer::color_target(ctx, rw, rh, TextureFormat::Rg32f, "ao-raw")?;
    let denoised = if base.min(levels - 1) > 0 {
        Some(Framebuffer::color_target(ctx, rw, rh, TextureFormat::Rg32f, "ao-denoised")?)
    } else {
        None
    };
    let out = Framebuffer::color_target(ctx, w, h, TextureFormat::R8, "ao")?;
    Ok(Targets { levels: fbs?, depth, raw, denoised, out })
}
