//! Quality presets and the CLI's tone-mapping options mapped to every effect's settings.

use glfx_effects::ao::AoSettings;
use glfx_effects::dof::DofSettings;
use glfx_effects::exposure::ExposureSettings;
use glfx_effects::features::{Environment, SceneSettings};
use glfx_effects::hdr::HdrFormat;
use glfx_effects::ibl::IblSettings;
use glfx_effects::motion_blur::MotionBlurSettings;
use glfx_effects::scattering::ScatteringSettings;
use glfx_effects::shadow::ShadowSettings;
use glfx_effects::tonemap::{Encode, Operator};

use glfx::cli::{Aa, Args, Gamma, PresetName, SceneName, ToneMapper};
use glfx_effects::post::{PostSettings, Quality};

/// The quality preset of every effect.
#[derive(Clone, Debug)]
pub struct Preset {
    /// Every scene feature's settings (shadow maps, AO, image-based lighting, ...).
    pub scene: SceneSettings,
    /// Post effects and tone mapping.
    pub post: PostSettings,
    /// The scene's HDR target (RGBA16F; R11G11B10F at low: half the bandwidth, 1.5-3% colour
    /// error).
    pub hdr_format: HdrFormat,
    /// Level-of-detail bound: each object draws the coarsest level whose geometric error
    /// projects to at most this many pixels (0: full detail). LOW 2, MEDIUM 1, HIGH 0.5,
    /// ULTRA 0. See docs/PERFORMANCE.md for the measured image error of each bound.
    pub lod_error_px: f32,
    /// The anti-aliasing method (`--aa` overrides it), picked by the measurements in
    /// docs/effects/aa.md.
    pub aa: Aa,
    /// What the scene is lit by besides its lights (`--environment`; the baked sky by default).
    pub environment: Environment,
}

/// Each preset's anti-aliasing method, by name (low, medium, high, ultra), as measured in
/// docs/effects/aa.md: TAA has the lowest edge error still, moving and on the spinning cube;
/// SMAA costs less, halves the edge error and beats FXAA's medium and high presets at less
/// cost; low keeps none (the cheapest method, FXAA low, would add about 40% to its llvmpipe
/// frame).
const AA: [&str; 4] = ["none", "smaa", "taa", "taa"];

impl Preset {
    /// The named preset with the default tone mapping (ACES, exact sRGB).
    pub fn named(name: PresetName) -> Preset {
        let lod_error_px = match name {
            PresetName::Low => 2.0,
            PresetName::Medium => 1.0,
            PresetName::High => 0.5,
            PresetName::Ultra => 0.0,
        };
        let (quality, hdr_format) = match name {
            PresetName::Low => (Quality::Low, HdrFormat::R11g11b10f),
            PresetName::Medium => (Quality::Medium, HdrFormat::Rgba16f),
            PresetName::High => (Quality::High, HdrFormat::Rgba16f),
            PresetName::Ultra => (Quality::Ultra, HdrFormat::Rgba16f),
        };
        // Every scene feature at this quality (the features' registry lists them).
        let scene = SceneSettings::preset(quality);
        // Every post stage at this quality (the chain's registry lists them).
        let mut post = PostSettings::preset(quality);
        // The showcase's sun disc is small; a wider, brighter source makes the shafts readable.
        if let Some(s) = post.get::<ScatteringSettings>() {
            post.set(ScatteringSettings { sun_radius: 0.045, sun_intensity: 2.0, ..s.clone() });
        }
        let aa = Aa::from_name(AA[name as usize]).unwrap_or(Aa::NONE);
        Preset { scene, post, hdr_format, lod_error_px, aa, environment: Environment::Sky }
    }

    /// The preset named by `--preset`, with `--tonemap`, `--exposure` and `--gamma` applied.
    pub fn from_args(args: &Args) -> Preset {
        let mut p = Preset::named(args.preset);
        // main read the file already (a bad one exits 2 there), so this reads the cached image.
        p.environment = crate::environment::load(args).unwrap_or_else(|e| {
            eprintln!("warning: {e:#}; lighting with the sky");
            Environment::Sky
        });
        if let Some(px) = args.lod {
            p.lod_error_px = px;
        }
        p.feature_options(args);
        let t = &mut p.post.tonemap;
        if let Some(op) = args.tonemap {
            t.operator = operator(op);
        }
        t.exposure = args.exposure;
        t.encode = match args.gamma {
            Gamma::Srgb => Encode::Srgb,
            Gamma::Power(g) => Encode::Gamma(g),
        };
        p
    }
}

impl Preset {
    /// The command line's options of single features: `--multi-scatter`, `--dynamic-shadows`
    /// (the sun's and the lights' maps),
    /// `--ao-radius`, `--ao-falloff`, the depth of field's lens (`--focus`, `--f-stop`,
    /// `--focal-length`), auto exposure's `--ev-compensation`, motion blur's `--shutter`, and
    /// the benchmark scene's shadow-map size.
    pub fn feature_options(&mut self, args: &Args) {
        if let Some(ibl) = self.scene.get_mut::<IblSettings>() {
            ibl.multi_scatter = args.multi_scatter;
        }
        if let Some(shadow) = self.scene.get_mut::<ShadowSettings>() {
            shadow.cache = args.static_shadows;
            if args.scene == SceneName::Spheres && args.model.is_none() {
                // The benchmark scene is specified with 2048² shadow maps (per cascade).
                shadow.map_size = if shadow.cascades == 1 { 2048 } else { 4096 };
            }
        }
        if let Some(light) = self.scene.get_mut::<glfx_effects::light_shadows::LightShadowSettings>() {
            light.cache = args.static_shadows;
        }
        if let Some(ao) = self.scene.get_mut::<AoSettings>() {
            ao.radius = args.ao_radius.unwrap_or(ao.radius);
            ao.falloff = args.ao_falloff.unwrap_or(ao.falloff);
        }
        if let (Some(ae), Some(ev)) = (self.post.get::<ExposureSettings>(), args.ev_compensation) {
            let ae = ExposureSettings { ev_compensation: ev, ..ae.clone() };
            self.post.set(ae);
        }
        if let (Some(mb), Some(shutter_angle)) = (self.post.get::<MotionBlurSettings>(), args.shutter) {
            let mb = MotionBlurSettings { shutter_angle, ..mb.clone() };
            self.post.set(mb);
        }
        if let Some(dof) = self.post.get::<DofSettings>() {
            let dof = DofSettings { lens: glfx::cli::lens(args), ..dof.clone() };
            self.post.set(dof);
        }
    }
}

/// The effects' operator of a `--tonemap` name.
pub fn operator(t: ToneMapper) -> Operator {
    match t {
        ToneMapper::Exposure => Operator::Exposure,
        ToneMapper::Reinhard => Operator::Reinhard,
        ToneMapper::Aces => Operator::Aces,
        ToneMapper::Agx => Operator::AgX,
        ToneMapper::Neutral => Operator::Neutral,
        ToneMapper::None => Operator::None,
    }
}
