//! Shadows of spot and point lights: a perspective map per spot, six cube faces per point light
//! (and per spot wider than 75°), in one depth atlas (a row of six tiles per caster), sampled
//! with PCF in the lit pass.
//!
//! - **Which lights.** A light casts when its `shadows` flag is set and the budget
//!   ([`LightShadowSettings::budget`]) gives it a row: casting lights are ranked by their
//!   contribution to the view ([`budget::contribution`]); the rest shade unshadowed.
//! - **No seams.** A cube face's map covers its 90° plus a guard band as wide as the filter
//!   ([`faces::guard`]), and the lit pass picks the face by the major axis, so a filter footprint
//!   never leaves its face.
//! - **No hand-tuned bias.** The lookup moves along the normal by `normal_offset · sin θ` texels
//!   and toward the light by `depth_offset` texels, a texel being the map's world size at the
//!   shaded point's distance from the light (Holbrook's normal-offset shadows).
//! - **Cached.** A row is redrawn only when its light, its slot or the scene's geometry changed
//!   (bevy#18945: a light that left the view and came back gets its row redrawn, never a stale
//!   one).
//!
//! References: L. Williams, "Casting Curved Shadows on Curved Surfaces", 1978; D. Holbrook,
//! "Normal Offset Shadows", 2011; Bevy's and Filament's point-light cube shadows; three-d's
//! spot shadow maps.

pub mod budget;
mod feature;
pub mod faces;
mod settings;

use glam::{Vec2, Vec4};
use glfx_core::punctual::Punctual;
use glfx_core::{Camera, Scene};
use glfx_gl::{gl, Buffer, BufferTarget, BufferUsage, Context, DebugGroup, Framebuffer, Program, Shader, Texture2D};

pub use settings::LightShadowSettings;

use crate::scene::{DepthCulling, GpuScene};
use crate::shadow::{atlas_matrix, AtlasLayout};
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] =
    &[("light_shadows/light_shadows.glsl", include_str!("light_shadows.glsl"))];

/// The storage-buffer binding of the per-light and per-face table.
pub const TABLE_BINDING: u32 = 3;

/// What a row was drawn for.
#[derive(Clone, Debug, PartialEq)]
struct RowKey {
    light: usize,
    packed: Vec<u32>,
    revision: u64,
}

/// The light shadows: the atlas, the rows' keys and the table the lit pass reads.
pub struct LightShadows {
    ctx: Context,
    settings: LightShadowSettings,
    atlas: Framebuffer,
    depth: Shader,
    rows: Vec<Option<RowKey>>,
    table: Buffer,
    lights: usize,
    casters: Vec<usize>,
    faces_drawn: u64,
}

impl LightShadows {
    /// Validates `settings` and makes the atlas: six tiles by `budget` rows.
    pub fn new(ctx: &Context, settings: LightShadowSettings) -> Result<LightShadows> {
        settings.validate()?;
        let _state = ctx.guard();
        crate::register_shaders(ctx);
        let atlas = crate::shadow::create_atlas(ctx, layout(&settings))?;
        let depth = crate::shader(ctx, "shadow/shadow_depth.glsl", &[])?;
        let table = Buffer::with_data::<f32>(ctx, BufferTarget::Storage, &[0.0; 4], BufferUsage::Dynamic, "light-shadows");
        let rows = vec![None; settings.budget];
        Ok(LightShadows { ctx: ctx.clone(), settings, atlas, depth, rows, table, lights: 0, casters: Vec::new(), faces_drawn: 0 })
    }

    /// The settings.
    pub fn settings(&self) -> &LightShadowSettings {
        &self.settings
    }

    /// Changes the settings (a new map size or budget remakes the atlas).
    pub fn set_settings(&mut self, settings: LightShadowSettings) -> Result<()> {
        settings.validate()?;
        if layout(&settings) != layout(&self.settings) {
            let _state = self.ctx.guard();
            self.atlas = crate::shadow::create_atlas(&self.ctx, layout(&settings))?;
        }
        self.rows = vec![None; settings.budget];
        self.settings = settings;
        Ok(())
    }

    /// Chooses this frame's casters among `scene`'s lights for `camera`, redraws the rows whose
    /// light, slot or geometry changed, and uploads the table. Returns whether any light casts.
    /// With no caster it makes no GL call at all.
    pub fn render(&mut self, gpu: &GpuScene, scene: &Scene, camera: &Camera) -> bool {
        let lights: Vec<Punctual> = scene.punctual_lights().collect();
        self.lights = lights.len();
        self.casters = budget::choose(&lights, camera, self.settings.budget);
        if self.casters.is_empty() {
            return false;
        }
        let _state = self.ctx.guard();
        let rows = self.assign_rows(&lights, gpu.revision());
        let layout = layout(&self.settings);
        let mut table = vec![Vec4::new(-1.0, 0.0, 0.0, 0.0); lights.len()];
        let mut faces_table = Vec::new();
        let _g = DebugGroup::new("light-shadows");
        for (light, row) in self.casters.clone().into_iter().zip(rows) {
            let (faces, texel) = faces::faces(&lights[light], self.settings.tile, self.settings.kernel());
            let first = (row * 6) as u32;
            table[light] = Vec4::new(first as f32, faces.len() as f32, texel, 0.0);
            for (k, f) in faces.iter().enumerate() {
                let slot = first + k as u32;
                let m = atlas_matrix(f.view_projection, layout.uv_rect(slot));
                faces_table.extend([m.x_axis, m.y_axis, m.z_axis, m.w_axis, layout.clamp_rect(slot)]);
            }
            let key = RowKey { light, packed: pack_key(&lights[light]), revision: gpu.revision() };
            if !self.settings.cache || self.rows[row].as_ref() != Some(&key) {
                self.draw_row(gpu, &faces, first, &layout);
                self.rows[row] = Some(key);
            }
        }
        // Faces are indexed from the table's start: the lit pass adds the light count.
        table.extend(faces_table);
        self.table.set_data(&table, BufferUsage::Dynamic);
        true
    }

    /// Each caster's row: the one it had if still valid, else a free one.
    fn assign_rows(&mut self, lights: &[Punctual], revision: u64) -> Vec<usize> {
        let mut taken = vec![false; self.rows.len()];
        let mut rows = vec![usize::MAX; self.casters.len()];
        for (c, &light) in self.casters.iter().enumerate() {
            let key = RowKey { light, packed: pack_key(&lights[light]), revision };
            if let Some(r) = self.rows.iter().position(|k| k.as_ref() == Some(&key)) {
                rows[c] = r;
                taken[r] = true;
            }
        }
        for r in rows.iter_mut().filter(|r| **r == usize::MAX) {
            let free = taken.iter().position(|t| !t).expect("no more casters than rows");
            taken[free] = true;
            self.rows[free] = None;
            *r = free;
        }
        rows
    }

    fn draw_row(&mut self, gpu: &GpuScene, faces: &[faces::Face], first: u32, layout: &AtlasLayout) {
        self.atlas.bind();
        let program = self.depth.bind();
        gpu.bind();
        unsafe {
            gl::Enable(gl::DEPTH_TEST);
            gl::DepthFunc(gl::LESS);
            gl::DepthMask(gl::TRUE);
            gl::Disable(gl::CULL_FACE);
            gl::Disable(gl::BLEND);
            gl::Enable(gl::SCISSOR_TEST);
        }
        let cull = DepthCulling { closed_back_faces: false, outside_box: false, receiver_planes: false };
        for (k, f) in faces.iter().enumerate() {
            let [x, y, w, h] = layout.viewport(first + k as u32);
            unsafe {
                gl::Viewport(x as i32, y as i32, w as i32, h as i32);
                gl::Scissor(x as i32, y as i32, w as i32, h as i32);
                gl::ClearDepth(1.0);
                gl::Clear(gl::DEPTH_BUFFER_BIT);
            }
            program.set_mat4("u_light_view_projection", &f.view_projection);
            gpu.draw_depth(cull, &f.view_projection);
            self.faces_drawn += 1;
        }
        unsafe { gl::Disable(gl::SCISSOR_TEST) };
    }

    /// The lights that cast this frame (indices into `Scene::punctual_lights`).
    pub fn casters(&self) -> &[usize] {
        &self.casters
    }

    /// Faces drawn since creation (a cached row draws none).
    pub fn faces_drawn(&self) -> u64 {
        self.faces_drawn
    }

    /// The depth atlas (`Depth32f`, comparison on), for a host's own lighting: row `r`'s tiles
    /// hold its caster's faces, addressed by the table.
    pub fn atlas(&self) -> &Texture2D {
        self.atlas.depth().expect("the atlas has depth")
    }

    /// The lit pass's defines.
    pub fn defines(&self) -> Vec<(&'static str, String)> {
        vec![("LIGHT_SHADOWS", String::new()), ("LIGHT_SHADOW_PCF", self.settings.pcf.to_string())]
    }

    /// Binds the atlas to `unit` and the table to [`TABLE_BINDING`], and sets the uniforms
    /// `light_shadows.glsl` reads.
    pub fn bind_uniforms(&self, p: &Program, unit: u32) {
        let tex = self.atlas();
        // Bound first: set_depth_compare binds to the active unit, which is then this one.
        tex.bind(unit);
        tex.set_depth_compare(true);
        self.table.bind_base(TABLE_BINDING);
        p.set_i32("u_light_shadow_atlas", unit as i32);
        p.set_i32("u_light_shadow_base", self.lights as i32);
        let (w, h) = layout(&self.settings).size();
        p.set_vec2("u_light_shadow_texel", Vec2::new(1.0 / w as f32, 1.0 / h as f32));
        p.set_vec2("u_light_shadow_bias", Vec2::new(self.settings.normal_offset, self.settings.depth_offset));
    }
}

/// Six tiles by `budget` rows.
fn layout(s: &LightShadowSettings) -> AtlasLayout {
    AtlasLayout { cols: 6, rows: s.budget as u32, tile: s.tile }
}

/// The light's parameters as bits, for the rows' keys.
fn pack_key(l: &Punctual) -> Vec<u32> {
    crate::lights::pack(std::slice::from_ref(l)).iter().flat_map(|v| v.to_array()).map(f32::to_bits).collect()
}
