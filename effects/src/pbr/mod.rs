//! Forward physically based lighting.
//!
//! Cook-Torrance microfacet specular with the GGX distribution, height-correlated Smith
//! visibility (in the `V` form, so no `1/(4·n·v·n·l)` division) and Schlick Fresnel with
//! `F0 = mix(0.04, albedo, metallic)`, plus Lambert diffuse scaled by `(1-F)(1-metallic)`.
//! Point and spot lights come from [`crate::lights`] (which says which falloff each uses); ambient is a
//! constant environment, `ambient · mix(albedo, F0, metallic)`, or with [`Frame::ibl`] the
//! environment's image-based lighting ([`crate::ibl`]).
//!
//! The diffuse term at fractional metallic, `(1-F)(1-metallic)·albedo/π`, is the glTF Sample
//! Viewer's choice, not the glTF specification's: the spec (Appendix B) mixes whole BRDFs,
//! `mix(dielectric, metal, metallic)`, whose diffuse part is `(1-F_d)(1-metallic)·albedo/π` with
//! the dielectric Fresnel `F_d = Schlick(0.04, v·h)`. The specular parts agree (Schlick is linear
//! in `F0`); the diffuse differs by the factor `(1-F0)/0.96`, so at `metallic = 0.5` it is
//! `(albedo/2 - 0.02)/0.96` darker: 45% at albedo 0.9, 50% at albedo 1. At metallic 0 and 1 the
//! two agree. The shading (and its CPU reference) deliberately keeps the Sample Viewer's form.
//!
//! References: B. Karis, "Real Shading in Unreal Engine 4", SIGGRAPH 2013; E. Heitz,
//! "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs", JCGT 2014;
//! R. Guy and M. Agopian, "Physically Based Rendering in Filament".
//!
//! Numerical guards: perceptual roughness is clamped to 0.045 (Filament's desktop minimum: at
//! `a = r²` D's peak `1/(π a²)` is 77,600, still finite in fp32; the output is then clamped to
//! the fp16 maximum 65,504 so no Inf reaches an RGBA16F target); `n·v ≥ 1e-4`; every `pow` base
//! is saturated; zero normals and tangents fall back to finite unit vectors.
//!
//! Batching: see [`crate::scene`]. Program variants come from `#define`s: a material without a
//! normal map runs no TBN code, a scene without point or spot lights has no light loop.

pub mod settings;

use std::collections::HashMap;

use glfx_core::{Camera, Scene};
use glfx_gl::{gl, Context, Framebuffer, Program, Shader};

pub use settings::PbrSettings;

use crate::scene::{DrawGroup, GpuScene, MaterialFeatures};
use crate::ao::Ao;
use crate::features::FeatureSet;
use crate::ibl::ImageLighting;
use crate::light_shadows::LightShadows;
use crate::lights::{FrameLights, SceneLights};
use crate::shadow::{ShadowMap, ShadowSource};
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] =
    &[("pbr/pbr.glsl", include_str!("pbr.glsl")), ("pbr/depth.glsl", include_str!("depth.glsl"))];

/// Texture units used by the lit program.
pub mod units {
    /// Albedo map.
    pub const ALBEDO: u32 = 0;
    /// Normal map.
    pub const NORMAL: u32 = 1;
    /// Roughness map.
    pub const ROUGHNESS: u32 = 2;
    /// Metallic map.
    pub const METALLIC: u32 = 3;
    /// Shadow map.
    pub const SHADOW: u32 = 4;
    /// Ambient occlusion.
    pub const AO: u32 = 5;
    /// Emissive map (after the image-based lighting's units 6 to 8).
    pub const EMISSIVE: u32 = 9;
    /// Occlusion map.
    pub const OCCLUSION: u32 = 10;
    /// Spot and point shadows' atlas.
    pub const LIGHT_SHADOWS: u32 = 11;
}

/// What one lit frame needs besides the geometry.
pub struct Frame<'a> {
    /// Lights, materials, ambient.
    pub scene: &'a Scene,
    /// The viewer.
    pub camera: &'a Camera,
    /// The sun's shadow map, when shadows are on and the sun is up.
    pub shadow: Option<&'a dyn ShadowSource>,
    /// Ambient occlusion of this view (R, 1 = unoccluded, the target's size, e.g.
    /// [`crate::ao::Ao::render`]'s): it darkens the ambient term only, never a light's.
    pub ao: Option<&'a glfx_gl::Texture2D>,
    /// The target's depth already holds this view's geometry ([`Pbr::render_depth`]): the lit
    /// pass then tests `GL_LEQUAL` without writing depth, so each pixel is shaded once.
    pub depth_prepass: bool,
    /// Image-based lighting ([`crate::ibl::Ibl`], baked): the environment then replaces the
    /// scene's constant ambient, and AO multiplies its diffuse and specular terms.
    pub ibl: Option<&'a crate::ibl::Ibl>,
    /// How the scene's point and spot lights are shaded ([`FrameLights::Direct`] by default).
    pub lights: FrameLights<'a>,
    /// Spot and point shadows ([`LightShadows::render`] for this view), when some light casts.
    pub light_shadows: Option<&'a LightShadows>,
}

impl<'a> Frame<'a> {
    /// A frame with no ambient occlusion and no depth prepass.
    pub fn new(scene: &'a Scene, camera: &'a Camera, shadow: Option<&'a dyn ShadowSource>) -> Frame<'a> {
        Frame { scene, camera, shadow, ao: None, depth_prepass: false, ibl: None, lights: FrameLights::Direct, light_shadows: None }
    }

    /// `self` with what the scene features that ran this frame made for the lit pass: the
    /// sun's shadow map, the AO and the environment's maps (each left as it was when its
    /// feature did not run), and the point and spot lights ([`FrameLights::None`] when the
    /// lights feature did not run).
    pub fn with_features(mut self, features: &'a FeatureSet) -> Frame<'a> {
        self.lights = features.get::<SceneLights>().map_or(FrameLights::None, SceneLights::frame_lights);
        if let Some(s) = features.get::<LightShadows>() {
            self.light_shadows = Some(s);
        }
        if let Some(s) = features.get::<ShadowMap>() {
            self.shadow = Some(s);
        }
        if let Some(ao) = features.get::<Ao>().and_then(Ao::texture) {
            self.ao = Some(ao);
        }
        if let Some(ibl) = features.get::<ImageLighting>().and_then(ImageLighting::ibl) {
            self.ibl = Some(ibl);
        }
        self
    }
}

/// The frame-level half of a program variant: the same for every draw group of a frame.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct SceneVariant {
    lit: bool,
    sun: bool,
    lights: LightVariant,
    shadow: Vec<(&'static str, String)>,
    /// The spot and point shadows' defines; empty without.
    light_shadows: Vec<(&'static str, String)>,
    /// The ambient term reads the AO texture.
    ao: bool,
    /// The environment's defines ([`crate::ibl::Ibl::defines`]); empty without IBL.
    ibl: Vec<(&'static str, String)>,
    /// The tone mapper's defines when the pass writes display colour.
    display: Vec<(&'static str, String)>,
}

/// How a variant shades point and spot lights.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum LightVariant {
    /// `count` lights from uniforms (0: no loop).
    Direct { count: usize, spots: bool },
    /// From the light buffer, culled or not.
    Buffer { spots: bool, clustered: bool },
}

/// The forward lit pass. Builds one program per variant actually used, on first use.
pub struct Pbr {
    ctx: Context,
    settings: PbrSettings,
    /// Programs by scene variant, then by the material's features.
    programs: HashMap<SceneVariant, HashMap<MaterialFeatures, Shader>>,
    /// Tone map in the shader and write display colour (see [`Pbr::set_display_output`]).
    display: Option<(crate::tonemap::TonemapSettings, Vec<(&'static str, String)>)>,
    /// Objects the last [`Pbr::render`] drew (after view culling).
    drawn: usize,
    /// The depth prepass's program, built on first use.
    depth: Option<Shader>,
}

impl Pbr {
    /// Creates the pass; programs are compiled lazily for the variants a scene uses.
    pub fn new(ctx: &Context, settings: PbrSettings) -> Result<Pbr> {
        settings.validate()?;
        let _state = ctx.guard();
        crate::register_shaders(ctx);
        Ok(Pbr { ctx: ctx.clone(), settings, programs: HashMap::new(), display: None, drawn: 0, depth: None })
    }

    /// With `Some(tonemap)`, the pass tone-maps and encodes in its own shader and writes display
    /// colour into an LDR target (`tonemap/display.glsl`): a frame with no post effect then
    /// needs no HDR target and no tone-mapping pass. The colour is the tone-mapping pass's
    /// without the fp16 rounding of the HDR target in between. Into an `SRGB8_ALPHA8` target
    /// with the exact sRGB curve, GL does the encode ([`crate::tonemap::encodes_in_target`]).
    /// `None` (the default) writes
    /// linear HDR. Settings that need the pass (auto exposure, a debug view) are an error.
    pub fn set_display_output(&mut self, tonemap: Option<&crate::tonemap::TonemapSettings>) -> Result<()> {
        self.display = match tonemap {
            None => None,
            Some(t) => match crate::tonemap::display_defines(t) {
                Some(d) => Some((t.clone(), d)),
                None => {
                    return Err(crate::EffectError::Setting {
                        effect: "pbr",
                        field: "display output",
                        value: "auto exposure or a debug view".into(),
                        range: "tone mapping without auto exposure or a debug view",
                    })
                }
            },
        };
        Ok(())
    }

    /// The settings.
    pub fn settings(&self) -> &PbrSettings {
        &self.settings
    }

    /// Validates and changes the settings (variants are built as needed). On error nothing
    /// changes.
    pub fn set_settings(&mut self, settings: PbrSettings) -> Result<()> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// The variant parts decided by the frame (lights, shadows), computed once per render.
    fn scene_variant(&self, frame: &Frame) -> SceneVariant {
        let lit = self.settings.lighting;
        let sun = lit && frame.scene.sun.is_some_and(|s| s.is_above_horizon());
        let lights = match frame.lights {
            _ if !(lit && self.settings.point_lights) => LightVariant::Direct { count: 0, spots: false },
            FrameLights::None => LightVariant::Direct { count: 0, spots: false },
            FrameLights::Direct => {
                let lights = self.direct_lights(frame.scene);
                LightVariant::Direct { count: lights.len(), spots: crate::lights::any_spot(&lights) }
            }
            FrameLights::Buffer(b) => LightVariant::Buffer { spots: b.has_spots(), clustered: b.grid().is_some() },
        };
        let shadow = match frame.shadow {
            Some(s) if sun && self.settings.shadows && s.is_active() => s.defines(),
            _ => Vec::new(),
        };
        let display = self.display.as_ref().map(|(_, d)| d.clone()).unwrap_or_default();
        let ibl = match frame.ibl {
            Some(i) if lit => i.defines(),
            _ => Vec::new(),
        };
        let casting = !matches!(lights, LightVariant::Direct { count: 0, .. });
        let light_shadows = match frame.light_shadows {
            Some(s) if casting && self.settings.shadows => s.defines(),
            _ => Vec::new(),
        };
        SceneVariant { lit, sun, lights, light_shadows, shadow, ao: lit && frame.ao.is_some(), ibl, display }
    }

    /// The lights [`FrameLights::Direct`] shades: the scene's first `max_point_lights`.
    fn direct_lights(&self, scene: &Scene) -> Vec<glfx_core::punctual::Punctual> {
        scene.punctual_lights().take(self.settings.max_point_lights).collect()
    }

    /// The maps a group samples under the current settings.
    fn features(&self, group: &DrawGroup) -> MaterialFeatures {
        let lit = self.settings.lighting;
        let mut f = group.features;
        f.normal_map &= self.settings.normal_maps && lit;
        f.roughness_map &= lit;
        f.metallic_map &= lit;
        f.occlusion_map &= lit;
        f
    }

    fn program(&mut self, scene: &SceneVariant, features: MaterialFeatures) -> Result<Shader> {
        if let Some(s) = self.programs.get(scene).and_then(|m| m.get(&features)) {
            return Ok(s.clone());
        }
        let mut defines = features.defines();
        if !scene.lit {
            defines.push(("UNLIT", String::new()));
        }
        if scene.sun {
            defines.push(("HAS_SUN", String::new()));
        }
        defines.extend(light_defines(scene.lights));
        defines.extend(scene.light_shadows.iter().cloned());
        if scene.ao {
            defines.push(("HAS_AO", String::new()));
        }
        defines.extend(scene.shadow.iter().cloned());
        defines.extend(scene.ibl.iter().cloned());
        defines.extend(scene.display.iter().cloned());
        let shader = crate::shader(&self.ctx, "pbr/pbr.glsl", &defines)?;
        self.programs.entry(scene.clone()).or_default().insert(features, shader.clone());
        Ok(shader)
    }

    /// Objects the last [`Pbr::render`] drew: all of them, or with
    /// [`PbrSettings::cull_objects`] those that reach the view frustum.
    pub fn objects_drawn(&self) -> usize {
        self.drawn
    }

    /// Draws every group of `gpu` into `target` (which must have a depth attachment).
    pub fn render(&mut self, gpu: &GpuScene, frame: &Frame, target: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        let _g = glfx_gl::DebugGroup::new("pbr");
        target.bind();
        let (func, write) = if frame.depth_prepass { (gl::LEQUAL, gl::FALSE) } else { (gl::LESS, gl::TRUE) };
        unsafe {
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(func);
            gl::DepthMask(write);
            gl::Enable(gl::CULL_FACE);
            gl::CullFace(gl::BACK);
            gl::Disable(gl::BLEND);
        }
        gpu.bind();
        let mut scene = self.scene_variant(frame);
        let direct = match scene.lights {
            LightVariant::Direct { count, .. } if count > 0 => crate::lights::pack(&self.direct_lights(frame.scene)),
            _ => Vec::new(),
        };
        if let (LightVariant::Buffer { .. }, FrameLights::Buffer(b)) = (scene.lights, frame.lights) {
            b.bind();
        }
        if self.display.as_ref().is_some_and(|(t, _)| crate::tonemap::encodes_in_target(t, target)) {
            scene.display.push(("ENCODE_BY_TARGET", String::new()));
            unsafe { gl::Enable(gl::FRAMEBUFFER_SRGB) };
        }
        let mut current: Option<MaterialFeatures> = None;
        let mut alpha: Option<(bool, bool)> = None;
        let view_projection = frame.camera.view_projection();
        self.drawn = 0;
        let mut order = gpu.draw_order(frame.camera.position);
        // Blended groups sort last (their feature bit is the highest): back to front.
        let opaque = order.iter().take_while(|&&g| !gpu.groups()[g].features.alpha_blend).count();
        order[opaque..].reverse();
        for g in order {
            let group = &gpu.groups()[g];
            let features = self.features(group);
            let state = (features.alpha_blend, features.alpha_mask);
            if alpha != Some(state) {
                set_alpha_state(&features, frame.depth_prepass);
                alpha = Some(state);
            }
            let shader = self.program(&scene, features)?;
            let program = shader.bind();
            if current != Some(features) {
                set_frame_uniforms(&program, frame, &scene, &direct);
                if let Some((t, _)) = &self.display {
                    crate::tonemap::set_display_uniforms(&program, t);
                }
                current = Some(features);
            }
            set_material(&program, gpu, frame.scene, group, &features);
            self.drawn += if self.settings.cull_objects {
                gpu.draw_group_in(group, &view_projection)
            } else {
                gpu.draw_group(group);
                group.count
            };
        }
        unsafe {
            gl::Disable(gl::CULL_FACE);
            gl::Disable(gl::FRAMEBUFFER_SRGB);
            gl::Disable(gl::BLEND);
            gl::DepthMask(gl::TRUE);
            gl::DepthFunc(gl::LESS);
        }
        Ok(())
    }

    /// The depth prepass: every group `render` would draw (the same culling and levels), depth
    /// only, into `target`'s depth, for an effect that needs the view's depth before the lit
    /// pass (ambient occlusion); `render` with [`Frame::depth_prepass`] then shades each pixel
    /// once. Colour is not written.
    pub fn render_depth(&mut self, gpu: &GpuScene, frame: &Frame, target: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        let _g = glfx_gl::DebugGroup::new("depth-prepass");
        if self.depth.is_none() {
            self.depth = Some(crate::shader(&self.ctx, "pbr/depth.glsl", &[])?);
        }
        target.bind();
        unsafe {
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LESS);
            gl::DepthMask(gl::TRUE);
            gl::Enable(gl::CULL_FACE);
            gl::CullFace(gl::BACK);
            gl::Disable(gl::BLEND);
            gl::ColorMask(gl::FALSE, gl::FALSE, gl::FALSE, gl::FALSE);
        }
        gpu.bind();
        let view_projection = frame.camera.view_projection();
        let program = self.depth.as_ref().expect("built above").bind();
        program.set_mat4("u_view_proj", &view_projection);
        // Masked and blended groups are not in the prepass: their depth depends on the alpha the
        // lit pass computes (a masked group writes its depth there).
        for group in gpu.groups().iter().filter(|g| !g.features.alpha_mask && !g.features.alpha_blend) {
            if self.settings.cull_objects {
                gpu.draw_group_in(group, &view_projection);
            } else {
                gpu.draw_group(group);
            }
        }
        unsafe {
            gl::ColorMask(gl::TRUE, gl::TRUE, gl::TRUE, gl::TRUE);
            gl::Disable(gl::CULL_FACE);
        }
        Ok(())
    }
}

fn set_frame_uniforms(p: &Program, frame: &Frame, key: &SceneVariant, direct: &[glam::Vec4]) {
    let cam = frame.camera;
    p.set_mat4("u_view_proj", &cam.view_projection());
    p.set_mat4("u_view", &cam.view());
    p.set_vec3("u_camera_pos", cam.position);
    p.set_vec3("u_ambient", frame.scene.ambient);
    if let (true, Some(sun)) = (key.sun, frame.scene.sun) {
        p.set_vec3("u_sun_to_light", (-sun.direction).normalize_or(glam::Vec3::Y));
        p.set_vec3("u_sun_radiance", sun.color * sun.intensity);
    }
    if !direct.is_empty() {
        p.set_vec4_array("u_lights", direct);
    }
    if let (LightVariant::Buffer { .. }, FrameLights::Buffer(b)) = (key.lights, frame.lights) {
        b.set_uniforms(p);
    }
    if let (false, Some(s)) = (key.light_shadows.is_empty(), frame.light_shadows) {
        s.bind_uniforms(p, units::LIGHT_SHADOWS);
    }
    if !key.shadow.is_empty() {
        if let Some(s) = frame.shadow {
            s.bind_uniforms(p, units::SHADOW);
        }
    }
    if let (true, Some(ao)) = (key.ao, frame.ao) {
        ao.bind(units::AO);
        p.set_i32("u_ao", units::AO as i32);
    }
    if let (false, Some(ibl)) = (key.ibl.is_empty(), frame.ibl) {
        ibl.bind_uniforms(p);
    }
}

/// `lights/lights.glsl`'s defines for a variant (`NUM_LIGHTS` is always set).
fn light_defines(v: LightVariant) -> Vec<(&'static str, String)> {
    let mut d = Vec::new();
    let spots = match v {
        LightVariant::Direct { count, spots } => {
            d.push(("NUM_LIGHTS", count.to_string()));
            spots
        }
        LightVariant::Buffer { spots, clustered } => {
            d.push(("NUM_LIGHTS", "0".to_string()));
            d.push(("LIGHT_BUFFER", String::new()));
            if clustered {
                d.push(("LIGHT_CLUSTERS", String::new()));
            }
            spots
        }
    };
    if spots {
        d.push(("SPOT_LIGHTS", String::new()));
    }
    d
}

/// Blending and depth writes for a group: a blended one blends over what is behind without
/// writing depth; a masked one writes its depth even after a depth prepass (it is not in it).
fn set_alpha_state(f: &MaterialFeatures, depth_prepass: bool) {
    unsafe {
        if f.alpha_blend {
            gl::Enable(gl::BLEND);
            gl::BlendFuncSeparate(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA, gl::ONE, gl::ONE_MINUS_SRC_ALPHA);
            gl::DepthMask(gl::FALSE);
        } else {
            gl::Disable(gl::BLEND);
            gl::DepthMask(if depth_prepass && !f.alpha_mask { gl::FALSE } else { gl::TRUE });
        }
    }
}

fn set_material(p: &Program, gpu: &GpuScene, scene: &Scene, group: &DrawGroup, f: &MaterialFeatures) {
    let m = &scene.materials[group.material.0 as usize];
    p.set_vec3("u_albedo", m.albedo);
    p.set_f32("u_roughness", m.roughness);
    p.set_f32("u_metallic", m.metallic);
    p.set_vec3("u_emissive", m.emissive);
    p.set_f32("u_opacity", m.opacity);
    if let glfx_core::AlphaMode::Mask { cutoff } = m.alpha_mode {
        p.set_f32("u_alpha_cutoff", cutoff);
    }
    p.set_f32("u_occlusion_strength", m.occlusion_strength);
    if let Some(t) = m.uv_transform {
        p.set_mat3("u_uv_transform", &t);
    }
    let maps = [
        (f.albedo_map, m.albedo_map, units::ALBEDO, "u_albedo_map"),
        (f.normal_map, m.normal_map, units::NORMAL, "u_normal_map"),
        (f.roughness_map, m.roughness_map, units::ROUGHNESS, "u_roughness_map"),
        (f.metallic_map, m.metallic_map, units::METALLIC, "u_metallic_map"),
        (f.emissive_map, m.emissive_map, units::EMISSIVE, "u_emissive_map"),
        (f.occlusion_map, m.occlusion_map, units::OCCLUSION, "u_occlusion_map"),
    ];
    for (on, id, unit, name) in maps {
        if let (true, Some(tex)) = (on, id.and_then(|id| gpu.texture(id))) {
            tex.bind(unit);
            p.set_i32(name, unit as i32);
        }
    }
}
