//! Directional (sun) shadow mapping.
//!
//! **Pass.** The casters are drawn depth-only from the sun into a `Depth32f` atlas (Williams
//! 1978, "Casting curved shadows on curved surfaces"). The light's orthographic box comes from
//! [`glfx_core::light`]: with one cascade it is fitted to the casters' bounds
//! ([`fit_directional`](glfx_core::light::fit_directional)); with 2–4 cascades the camera
//! frustum is split by Zhang's practical scheme ([`cascade_splits`](glfx_core::light::cascade_splits),
//! Zhang et al. 2006, "Parallel-split shadow maps") and each slice gets its own tile of the
//! atlas (Dimitrov 2007, "Cascaded Shadow Maps"). With `snap_to_texels` the boxes move in whole
//! texels (and cascades fit their slice's bounding sphere) so edges do not swim (Microsoft,
//! "Common Techniques to Improve Shadow Depth Maps"). The light orientation never uses
//! `lookAt(up = +Y)`, so a sun at the zenith is fine.
//!
//! **Bias.** Slope-scaled plus constant depth bias with `glPolygonOffset`; a normal offset in
//! the lookup (Holbert 2011, "Normal Offset Shadows"): the shaded point moves along its normal
//! by `(normal_offset_texels + kernel radius)` texels of its cascade; optional front-face
//! culling in the pass. `GL_DEPTH_CLAMP` keeps casters in front of the box's near plane.
//!
//! **Filtering.** The atlas is sampled through `sampler2DShadow` with linear filtering, so one
//! tap is a hardware 2×2 PCF (Reeves et al. 1987, "Rendering antialiased shadows with depth
//! maps"). Larger kernels, chosen by `#define`: 3×3 or 5×5 grids of hardware taps (Castaño
//! 2013, "Shadow Mapping Summary"), each drawn with 4 or 9 compares placed between texel
//! pairs ([`pcf`]) or a 16-tap Poisson disk of radius 2 texels, rotated per
//! pixel by an interleaved-gradient-noise angle (Jimenez 2014, "Next Generation Post Processing
//! in Call of Duty: Advanced Warfare") so its fixed pattern turns into fine noise instead of
//! banding. Taps are clamped half a texel inside their tile.
//!
//! **Cascade blending.** With `cascade_blend > 0`, the last `cascade_blend` of each cascade's
//! depth range (but the last cascade's) is a band where the lookup samples both that cascade
//! and the next and mixes them linearly by the position in the band, so the texel size does
//! not step at a split. The next cascade's slice is fitted from the start of the band, so it
//! covers it ([`fit_cascades`]).
//!
//! **Lit shader.** `shadow/shadow_sample.glsl` defines
//! `float shadow_visibility(vec3 world_pos, vec3 world_normal, float view_depth)`; build the
//! lit program with [`ShadowMap::defines`] and call [`ShadowMap::bind_uniforms`] on it.
//!
//! **Sun below the horizon** (`sun.direction.y >= 0`): [`ShadowMap::render`] issues no pass and
//! returns false; [`ShadowMap::is_active`] is false and, if the lit shader samples anyway, the
//! visibility is 0 everywhere: the lit shader gets no sun light.
//!
//! The pass leaves the default framebuffer bound; bind your target afterwards.

pub mod atlas;
mod caster;
mod feature;
pub mod fit;
pub mod pcf;
pub mod poisson;
pub mod settings;

use glam::{Mat4, Vec3};
use glfx_core::{Camera, Sun};
use glfx_gl::{
    gl, Context, DebugGroup, Filter, Framebuffer, Program, Shader, Texture2D, TextureDesc, TextureFormat, Wrap,
};

pub use atlas::{atlas_matrix, AtlasLayout};
pub use caster::ShadowCaster;
pub use fit::{fit_cascades, normal_offset_world, Cascade};
pub use settings::{PcfKernel, ShadowSettings, POISSON_RADIUS_TEXELS};

use crate::scene::DepthCulling;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("shadow/shadow_depth.glsl", include_str!("shadow_depth.glsl")),
    ("shadow/shadow_sample.glsl", include_str!("shadow_sample.glsl")),
];

/// What the lit pass needs of a shadow map. Implemented by [`ShadowMap`]; another app can plug
/// its own.
pub trait ShadowSource {
    /// False when no shadow pass ran (sun below the horizon): the variant then has no shadows.
    fn is_active(&self) -> bool;
    /// The `#define`s the sampling code (`shadow/shadow_sample.glsl`) needs.
    fn defines(&self) -> Vec<(&'static str, String)>;
    /// Binds the map to `unit` and sets the `u_shadow_*` uniforms on the bound program.
    fn bind_uniforms(&self, program: &Program, unit: u32);
}

/// What a cached map was drawn for: the casters' revision, the sun and every cascade's fit.
#[derive(Clone, Debug, PartialEq)]
struct CacheKey {
    revision: u64,
    to_light: [u32; 3],
    cascades: Vec<[u32; 16]>,
}

impl CacheKey {
    fn of(revision: u64, to_light: Vec3, cascades: &[Cascade]) -> CacheKey {
        CacheKey {
            revision,
            to_light: to_light.to_array().map(f32::to_bits),
            cascades: cascades.iter().map(|c| c.matrices.view_projection.to_cols_array().map(f32::to_bits)).collect(),
        }
    }
}

/// Per-cascade uniform names (GL 4.3 sets array elements by name).
const MATRIX: [&str; 4] = ["u_shadow_matrix[0]", "u_shadow_matrix[1]", "u_shadow_matrix[2]", "u_shadow_matrix[3]"];
const TILE: [&str; 4] = ["u_shadow_tile[0]", "u_shadow_tile[1]", "u_shadow_tile[2]", "u_shadow_tile[3]"];
const CLAMP: [&str; 4] = ["u_shadow_clamp[0]", "u_shadow_clamp[1]", "u_shadow_clamp[2]", "u_shadow_clamp[3]"];
const OFFSET: [&str; 4] = [
    "u_shadow_normal_offset[0]",
    "u_shadow_normal_offset[1]",
    "u_shadow_normal_offset[2]",
    "u_shadow_normal_offset[3]",
];
const SPLIT: [&str; 4] = ["u_shadow_split[0]", "u_shadow_split[1]", "u_shadow_split[2]", "u_shadow_split[3]"];
const BLEND: [&str; 4] =
    ["u_shadow_blend_start[0]", "u_shadow_blend_start[1]", "u_shadow_blend_start[2]", "u_shadow_blend_start[3]"];

/// A sun shadow map: the depth atlas, its depth program and the current cascades.
pub struct ShadowMap {
    ctx: Context,
    settings: ShadowSettings,
    layout: AtlasLayout,
    atlas: Framebuffer,
    depth: Shader,
    cascades: Vec<Cascade>,
    to_light: Vec3,
    active: bool,
    passes: u64,
    cached: Option<CacheKey>,
}

impl ShadowMap {
    /// Creates the atlas (`settings.map_size` wide, see [`AtlasLayout`]) and the depth program.
    /// Out-of-range settings are an [`EffectError::Setting`](crate::EffectError::Setting).
    pub fn new(ctx: &Context, settings: ShadowSettings) -> Result<ShadowMap> {
        let _state = ctx.guard();
        settings.validate()?;
        let depth = crate::shader(ctx, "shadow/shadow_depth.glsl", &[])?;
        let layout = AtlasLayout::new(settings.map_size, settings.cascades);
        let atlas = create_atlas(ctx, layout)?;
        Ok(ShadowMap {
            ctx: ctx.clone(),
            settings,
            layout,
            atlas,
            depth,
            cascades: Vec::new(),
            to_light: Vec3::Y,
            active: false,
            passes: 0,
            cached: None,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &ShadowSettings {
        &self.settings
    }

    /// Changes the settings (reallocating the atlas when its size or cascade count changes).
    /// The map is inactive until the next [`render`](Self::render); the lit program must be
    /// rebuilt when [`defines`](Self::defines) changes.
    pub fn set_settings(&mut self, settings: ShadowSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        let layout = AtlasLayout::new(settings.map_size, settings.cascades);
        if layout != self.layout {
            self.atlas = create_atlas(&self.ctx, layout)?;
            self.layout = layout;
        }
        self.settings = settings;
        self.cascades.clear();
        self.active = false;
        self.cached = None;
        Ok(())
    }

    /// Renders the shadow pass for `sun` and returns whether shadows are active. A sun on or
    /// below the horizon (`direction.y >= 0`) issues no pass and returns false. `camera` places
    /// the cascades (unused with one cascade).
    pub fn render(&mut self, caster: &dyn ShadowCaster, sun: &Sun, camera: &Camera) -> bool {
        let _state = self.ctx.guard();
        let dir = sun.direction;
        // NaN compares false: a NaN direction is no sun either.
        self.active = dir.is_finite() && dir.y < 0.0;
        if !self.active {
            return false;
        }
        let dir = dir.normalize();
        self.to_light = -dir;
        self.cascades = fit_cascades(&self.settings, self.layout.tile, dir, &caster.bounds(), camera);
        let key = caster.revision().filter(|_| self.settings.cache).map(|r| CacheKey::of(r, -dir, &self.cascades));
        if key.is_some() && key == self.cached {
            return true;
        }
        self.cached = key;
        let _group = DebugGroup::new("shadow-pass");
        self.atlas.bind();
        unsafe {
            gl::Disable(gl::SCISSOR_TEST);
            gl::DepthMask(gl::TRUE);
            gl::ClearDepth(1.0);
            gl::Clear(gl::DEPTH_BUFFER_BIT);
        }
        let _state = PassState::enter(&self.settings);
        let program = self.depth.bind();
        for (i, c) in self.cascades.iter().enumerate() {
            let [x, y, w, h] = self.layout.viewport(i as u32);
            unsafe { gl::Viewport(x as i32, y as i32, w as i32, h as i32) };
            program.set_mat4("u_light_view_projection", &c.matrices.view_projection);
            caster.draw_depth(DepthCulling::of(&self.settings), &c.matrices.view_projection);
        }
        self.passes += 1;
        true
    }

    /// Whether the last [`render`](Self::render) drew a pass (the sun was up).
    pub fn is_active(&self) -> bool {
        self.active
    }

    /// How many shadow passes have been drawn since creation (a render that kept the cached map
    /// draws none).
    pub fn pass_count(&self) -> u64 {
        self.passes
    }

    /// The cascades of the last pass (empty before the first).
    pub fn cascades(&self) -> &[Cascade] {
        &self.cascades
    }

    /// World → clip matrix of `cascade` (identity before the first pass or out of range).
    pub fn light_view_projection(&self, cascade: usize) -> Mat4 {
        self.cascades.get(cascade).map_or(Mat4::IDENTITY, |c| c.matrices.view_projection)
    }

    /// World size of one texel of `cascade` (the larger side; 0 when out of range).
    pub fn texel_world_size(&self, cascade: usize) -> f32 {
        self.cascades.get(cascade).map_or(0.0, |c| c.matrices.texel_world_size.max_element())
    }

    /// The atlas layout.
    pub fn layout(&self) -> AtlasLayout {
        self.layout
    }

    /// The depth atlas, for a debug view. Its compare mode is on; a view reading raw depth
    /// through `sampler2D` should call `set_depth_compare(false)` first
    /// ([`bind_uniforms`](Self::bind_uniforms) turns it back on).
    pub fn depth_texture(&self) -> &Texture2D {
        self.atlas.depth().expect("the atlas has a depth texture")
    }

    /// The `#define`s `shadow/shadow_sample.glsl` needs: `HAS_SHADOWS`, `SHADOW_CASCADES N`,
    /// `SHADOW_CASCADE_BLEND` when [`ShadowSettings::blends_cascades`] (and
    /// `SHADOW_CASCADE_DITHER` with [`ShadowSettings::dither_cascade_blend`]), the kernel's
    /// `SHADOW_PCF_*` (and the Poisson taps).
    pub fn defines(&self) -> Vec<(&'static str, String)> {
        let mut d = vec![
            ("HAS_SHADOWS", String::new()),
            ("SHADOW_CASCADES", self.settings.cascades.to_string()),
            (self.settings.pcf.define(), String::new()),
        ];
        if self.settings.blends_cascades() {
            d.push(("SHADOW_CASCADE_BLEND", String::new()));
            if self.settings.dither_cascade_blend {
                d.push(("SHADOW_CASCADE_DITHER", String::new()));
            }
        }
        if self.settings.pcf == PcfKernel::Poisson16 {
            d.push(("SHADOW_POISSON_TAPS", poisson::glsl_list(&poisson::kernel16())));
            d.push(("SHADOW_POISSON_RADIUS", format!("{POISSON_RADIUS_TEXELS:.1}")));
        }
        d
    }

    /// Binds the atlas to `texture_unit` and sets the `u_shadow_*` uniforms on `program`, which
    /// must be bound. When the map is inactive the visibility is 0 (no sun light).
    pub fn bind_uniforms(&self, program: &Program, texture_unit: u32) {
        let tex = self.depth_texture();
        // Bound first: set_depth_compare binds to the active unit, which is then this one.
        tex.bind(texture_unit);
        tex.set_depth_compare(true);
        program.set_i32("u_shadow_map", texture_unit as i32);
        let (w, h) = self.layout.size();
        program.set_vec2("u_shadow_texel", glam::Vec2::new(1.0 / w as f32, 1.0 / h as f32));
        program.set_vec3("u_shadow_to_light", self.to_light);
        program.set_f32("u_shadow_active", if self.active { 1.0 } else { 0.0 });
        for i in 0..self.settings.cascades as usize {
            let c = self.cascades.get(i);
            let vp = c.map_or(Mat4::IDENTITY, |c| c.matrices.view_projection);
            let rect = self.layout.uv_rect(i as u32);
            program.set_mat4(MATRIX[i], &atlas_matrix(vp, rect));
            program.set_vec4(TILE[i], rect);
            program.set_vec4(CLAMP[i], self.layout.clamp_rect(i as u32));
            let texel = c.map_or(glam::Vec2::ZERO, |c| c.matrices.texel_world_size);
            let offset = normal_offset_world(texel, self.settings.normal_offset_texels, self.settings.pcf);
            program.set_f32(OFFSET[i], offset);
            program.set_f32(SPLIT[i], c.map_or(0.0, |c| c.split_far));
            program.set_f32(BLEND[i], c.map_or(0.0, |c| c.blend_start));
        }
    }
}

impl ShadowSource for ShadowMap {
    fn is_active(&self) -> bool {
        ShadowMap::is_active(self)
    }
    fn defines(&self) -> Vec<(&'static str, String)> {
        ShadowMap::defines(self)
    }
    fn bind_uniforms(&self, program: &Program, unit: u32) {
        ShadowMap::bind_uniforms(self, program, unit)
    }
}

pub(crate) fn create_atlas(ctx: &Context, layout: AtlasLayout) -> Result<Framebuffer> {
    let (w, h) = layout.size();
    let desc = TextureDesc {
        filter: Filter::Linear,
        wrap: Wrap::Clamp,
        ..TextureDesc::target(w, h, TextureFormat::Depth32f, "shadow-atlas-depth")
    };
    let tex = Texture2D::new(ctx, &desc)?;
    tex.set_depth_compare(true);
    let fb = Framebuffer::new(ctx, Vec::new(), Some(tex), "shadow-atlas")?;
    // Never sampled uncleared: an inactive map reads as "no sun" anyway, but keep it defined.
    fb.clear([0.0; 4]);
    unsafe { gl::BindFramebuffer(gl::FRAMEBUFFER, 0) };
    Ok(fb)
}

/// The depth pass's GL state, restored to the defaults the other passes assume on drop.
struct PassState {
    culled: bool,
}

impl PassState {
    fn enter(s: &ShadowSettings) -> PassState {
        unsafe {
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LESS);
            gl::Disable(gl::BLEND);
            gl::Enable(gl::DEPTH_CLAMP);
            gl::Enable(gl::POLYGON_OFFSET_FILL);
            gl::PolygonOffset(s.depth_bias_slope, s.depth_bias_constant);
            if s.cull_front_faces {
                gl::Enable(gl::CULL_FACE);
                gl::CullFace(gl::FRONT);
            }
        }
        PassState { culled: s.cull_front_faces }
    }
}

impl Drop for PassState {
    fn drop(&mut self) {
        unsafe {
            gl::Disable(gl::DEPTH_CLAMP);
            gl::Disable(gl::POLYGON_OFFSET_FILL);
            gl::PolygonOffset(0.0, 0.0);
            if self.culled {
                gl::CullFace(gl::BACK);
                gl::Disable(gl::CULL_FACE);
            }
            gl::BindFramebuffer(gl::FRAMEBUFFER, 0);
        }
    }
}
