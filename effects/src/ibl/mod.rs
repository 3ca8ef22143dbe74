//! Image-based lighting: the environment's diffuse and specular light by the split sum.
//!
//! [`Ibl::bake`] turns an environment cube map (a baked sky, an equirect `.hdr` through
//! [`environment::from_equirect`], or anything a host renders) into
//! - **diffuse irradiance** `E(n)/π`, as 9 SH coefficients ([`sh`]; Ramamoorthi and Hanrahan
//!   2001) or as an irradiance cube (cosine-importance-sampled);
//! - a **GGX-prefiltered specular cube**, roughness 0 at level 0 to 1 at the last, each texel
//!   the radiance around its direction weighted by the GGX lobe with `n = v = r` (Karis 2013),
//!   from importance-sampled directions each read at the source mip its pdf calls for
//!   (Colbert and Křivánek, GPU Gems 3 ch. 20), so that few samples do not alias;
//! - and uses a **DFG LUT** (`(A, B)`, integrated on the CPU, [`math::dfg_lut`]) or Karis'
//!   analytic fit, with **multi-scatter energy compensation** (Fdez-Agüera 2019, as in
//!   Filament) so that rough metals keep their energy in a white furnace.
//!
//! The lit pass reads them through `ibl/ibl.glsl` when [`crate::pbr::Frame::ibl`] is set: the
//! environment replaces the scene's constant ambient; AO multiplies the diffuse term and,
//! through Lagarde and de Rousiers' specular occlusion (2014), the specular one. A host binds
//! the same maps in its own shaders ([`Ibl::specular`], [`Ibl::irradiance_sh`],
//! [`Ibl::irradiance_cube`], [`Ibl::dfg_lut`]; docs/HOST.md).
//!
//! Known error of the method (docs/effects/ibl.md gives the measured figures): the split sum
//! assumes `n = v = r` when prefiltering, so the lobe's stretch at grazing angles is lost; the
//! reflection vector is not bent toward the normal for rough surfaces.

pub mod environment;
mod feature;
pub mod math;
pub mod settings;
pub mod sh;

use glam::Vec3;
use glfx_gl::{Context, Framebuffer, Program, Shader, Texture2D, TextureCube, TextureDesc, TextureFormat};

use crate::common::FullscreenTriangle;
use crate::Result;
pub use feature::{ImageLighting, IMAGE_CUBE_SIZE};
pub use settings::{Dfg, Diffuse, IblSettings};

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("ibl/cube.glsl", include_str!("cube.glsl")),
    ("ibl/sampling.glsl", include_str!("sampling.glsl")),
    ("ibl/prefilter.glsl", include_str!("prefilter.glsl")),
    ("ibl/irradiance.glsl", include_str!("irradiance.glsl")),
    ("ibl/equirect.glsl", include_str!("equirect.glsl")),
    ("ibl/ibl.glsl", include_str!("ibl.glsl")),
];

/// Texture units the lit pass binds the maps on (after [`crate::pbr::units`]).
pub mod units {
    /// The prefiltered specular cube.
    pub const SPECULAR: u32 = 6;
    /// The irradiance cube ([`super::Diffuse::Cube`]).
    pub const IRRADIANCE: u32 = 7;
    /// The DFG LUT ([`super::Dfg::Lut`]).
    pub const DFG: u32 = 8;
}

/// The largest environment level the SH projection reads back (its faces' edge).
const SH_SOURCE_SIZE: u32 = 32;

/// The maps of one environment and the passes that build them.
pub struct Ibl {
    ctx: Context,
    settings: IblSettings,
    specular: TextureCube,
    /// One framebuffer per (level, face) of `specular`.
    specular_faces: Vec<Framebuffer>,
    irradiance: Option<(TextureCube, Vec<Framebuffer>)>,
    sh: [Vec3; 9],
    dfg: Option<Texture2D>,
    prefilter: Shader,
    convolve: Option<Shader>,
    triangle: FullscreenTriangle,
}

/// Six framebuffers, one per face of `level` of `cube`.
fn face_targets(ctx: &Context, cube: &TextureCube, level: u32) -> Result<Vec<Framebuffer>> {
    (0..6).map(|f| Ok(Framebuffer::cube_face(ctx, cube, f, level, &format!("{}-{level}-{f}", cube.label()))?)).collect()
}

impl Ibl {
    /// Allocates the maps for `settings` and builds the programs; the DFG LUT is integrated
    /// here (once per process and LUT size). Nothing is lit until [`Ibl::bake`].
    pub fn new(ctx: &Context, settings: IblSettings) -> Result<Ibl> {
        settings.validate()?;
        let _state = ctx.guard();
        crate::register_shaders(ctx);
        let s = &settings;
        let specular = TextureCube::new(ctx, s.specular_size, TextureFormat::Rgba16f, s.specular_levels, "ibl-specular")?;
        let mut specular_faces = Vec::new();
        for level in 0..s.specular_levels {
            specular_faces.extend(face_targets(ctx, &specular, level)?);
        }
        let (irradiance, convolve) = match s.diffuse {
            Diffuse::Sh => (None, None),
            Diffuse::Cube { size, .. } => {
                let cube = TextureCube::new(ctx, size, TextureFormat::Rgba16f, 1, "ibl-irradiance")?;
                let faces = face_targets(ctx, &cube, 0)?;
                (Some((cube, faces)), Some(crate::shader(ctx, "ibl/irradiance.glsl", &[])?))
            }
        };
        let dfg = match s.dfg {
            Dfg::Lut { size, samples } => Some(dfg_texture(ctx, size, samples)?),
            Dfg::Analytic => None,
        };
        let prefilter = crate::shader(ctx, "ibl/prefilter.glsl", &[])?;
        Ok(Ibl {
            ctx: ctx.clone(),
            settings,
            specular,
            specular_faces,
            irradiance,
            sh: [Vec3::ZERO; 9],
            dfg,
            prefilter,
            convolve,
            triangle: FullscreenTriangle::new(ctx),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &IblSettings {
        &self.settings
    }

    /// Filters `env` into the maps. `env`'s levels 1.. are regenerated from level 0 first (the
    /// PDF-based lookups read them); a single-level `env` works, with more aliasing.
    pub fn bake(&mut self, env: &TextureCube) -> Result<()> {
        let _state = self.ctx.guard();
        let _g = glfx_gl::DebugGroup::new("ibl-bake");
        env.generate_mips();
        let levels = self.settings.specular_levels;
        let p = self.prefilter.bind();
        env.bind(0);
        p.set_i32("u_env", 0);
        p.set_f32("u_env_size", env.size() as f32);
        p.set_i32("u_samples", self.settings.specular_samples as i32);
        for (i, fb) in self.specular_faces.iter().enumerate() {
            let (level, face) = (i as u32 / 6, i as u32 % 6);
            p.set_i32("u_face", face as i32);
            p.set_f32("u_face_size", self.specular.level_size(level) as f32);
            p.set_f32("u_roughness", math::level_roughness(level, levels));
            self.triangle.draw_to(fb);
        }
        if let (Some((cube, faces)), Some(shader), Diffuse::Cube { samples, .. }) =
            (&self.irradiance, &self.convolve, self.settings.diffuse)
        {
            let p = shader.bind();
            p.set_i32("u_env", 0);
            p.set_f32("u_env_size", env.size() as f32);
            p.set_i32("u_samples", samples as i32);
            p.set_f32("u_face_size", cube.size() as f32);
            for (face, fb) in faces.iter().enumerate() {
                p.set_i32("u_face", face as i32);
                self.triangle.draw_to(fb);
            }
        } else {
            self.sh = project_env(env)?;
        }
        Ok(())
    }

    /// The prefiltered specular cube: level `l` holds perceptual roughness
    /// `l / (levels − 1)` ([`math::level_roughness`]).
    pub fn specular(&self) -> &TextureCube {
        &self.specular
    }

    /// The irradiance cube (`E(n)/π`), with [`Diffuse::Cube`].
    pub fn irradiance_cube(&self) -> Option<&TextureCube> {
        self.irradiance.as_ref().map(|(c, _)| c)
    }

    /// The SH coefficients `c_i` of `E(n)/π = Σ c_i Y_i(n)` ([`sh::eval`]), with [`Diffuse::Sh`]
    /// (zeros before the first bake).
    pub fn irradiance_sh(&self) -> &[Vec3; 9] {
        &self.sh
    }

    /// The DFG LUT (RG16F `(A, B)` by `(n·v, roughness)`), with [`Dfg::Lut`].
    pub fn dfg_lut(&self) -> Option<&Texture2D> {
        self.dfg.as_ref()
    }

    /// The lit program's `#define`s for these settings (`ibl/ibl.glsl`).
    pub fn defines(&self) -> Vec<(&'static str, String)> {
        let mut d = vec![("HAS_IBL", String::new())];
        if self.settings.diffuse == Diffuse::Sh {
            d.push(("IBL_SH", String::new()));
        }
        if self.dfg.is_some() {
            d.push(("IBL_DFG_LUT", String::new()));
        }
        if self.settings.multi_scatter {
            d.push(("IBL_MULTI_SCATTER", String::new()));
        }
        d
    }

    /// Binds the maps on [`units`] and sets `ibl/ibl.glsl`'s uniforms on the bound program.
    pub fn bind_uniforms(&self, p: &Program) {
        self.specular.bind(units::SPECULAR);
        p.set_i32("u_ibl_specular", units::SPECULAR as i32);
        p.set_f32("u_ibl_max_lod", (self.settings.specular_levels - 1) as f32);
        p.set_f32("u_ibl_intensity", self.settings.intensity);
        match &self.irradiance {
            Some((cube, _)) => {
                cube.bind(units::IRRADIANCE);
                p.set_i32("u_ibl_irradiance", units::IRRADIANCE as i32);
            }
            None => {
                for (i, c) in self.sh.iter().enumerate() {
                    p.set_vec3(&format!("u_ibl_sh[{i}]"), *c);
                }
            }
        }
        if let Some(lut) = &self.dfg {
            lut.bind(units::DFG);
            p.set_i32("u_ibl_dfg", units::DFG as i32);
        }
    }
}

/// The SH coefficients of `env` from its largest level of at most [`SH_SOURCE_SIZE`]².
fn project_env(env: &TextureCube) -> Result<[Vec3; 9]> {
    let level = (0..env.mip_levels()).find(|&l| env.level_size(l) <= SH_SOURCE_SIZE).unwrap_or(env.mip_levels() - 1);
    let faces = (0..6).map(|f| env.read_face_rgba_f32(f, level)).collect::<glfx_gl::Result<Vec<_>>>()?;
    Ok(sh::irradiance_sh(&sh::project_faces(&faces, env.level_size(level))))
}

/// The DFG LUT as an RG16F texture (the CPU integral is computed once per process and size).
fn dfg_texture(ctx: &Context, size: u32, samples: u32) -> Result<Texture2D> {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    /// LUT data by (size, samples).
    type Luts = Mutex<HashMap<(u32, u32), Vec<f32>>>;
    static LUTS: OnceLock<Luts> = OnceLock::new();
    let luts = LUTS.get_or_init(Default::default);
    let data = {
        let mut m = luts.lock().unwrap_or_else(|e| e.into_inner());
        m.entry((size, samples)).or_insert_with(|| math::dfg_lut(size, samples)).clone()
    };
    let tex = Texture2D::new(ctx, &TextureDesc::target(size, size, TextureFormat::Rg16f, "ibl-dfg"))?;
    tex.upload_f32(0, &data);
    Ok(tex)
}
