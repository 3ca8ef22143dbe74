//! Lens flare: ghosts, a halo and a starburst, as additive textured quads placed on the line from
//! the sun's screen position through the screen centre (Kilgard's textured-quad flare), with the
//! sun's visibility measured by occlusion queries.
//!
//! - **Sprites** (`textures.rs`): a ring, a hexagon (aperture ghost), a halo and a starburst are
//!   generated on the CPU by pure functions and uploaded once as one 128² RGBA8 atlas (one shape
//!   per channel, with mips).
//! - **Placement** (`layout.rs`): sprite `k` is centred at `L + t_k·(O − L)` in NDC (`L` the
//!   light, `O` the centre; `t > 1` passes the centre), its half height
//!   `size_k · scale · (0.5 + 0.5·min(d, 2))` with `d` the aspect-corrected distance `|L − O|`
//!   in half screen heights, so spacing and size both follow the distance to the centre.
//! - **Visibility** (`visibility.rs`): [`Flare::query_visibility`] draws a `query_size`² pixel
//!   square at the sun, at NDC depth 0.999999, into the scene framebuffer with colour and depth
//!   writes off, inside a `GL_SAMPLES_PASSED` query with the depth test (`LEQUAL`, so only sky at
//!   depth 1.0 lets it through; with a reverse-Z scene depth, [`DepthConvention::Reversed`],
//!   the square is at NDC depth −0.999999 and the test `GEQUAL`, so only sky at 0.0 does) and a
//!   second one with the depth test off. `passed / total` is
//!   the visibility; results are polled (`GL_QUERY_RESULT_AVAILABLE`) over a ring of 4 query
//!   pairs and so arrive a frame or more late, never stalling. [`Flare::finish_queries`]
//!   (`glFinish` + poll) reads them at once, for tests.
//! - **Composite**: the sprites are drawn in one instanced call with `ONE, ONE` blending over
//!   black into the flare's own "lens" target ([`Flare::render_lens`]), which is added texel for
//!   texel to the input: inside the post chain's tone mapping, or, alone ([`Flare::apply`]), by
//!   the chain's fold with the lens as its one layer ([`crate::tonemap::LayerFold`]: NaN → 0,
//!   clamped to `[0, 65504]` before and after). Sprite colours are `sun_color · intensity · visibility · fade · tint`, their brightest
//!   channels summing to at most [`layout::FLARE_MAX`], so the sum stays finite.
//!
//! A sun behind the camera or off the screen (`fade == 0`) issues no query and draws nothing;
//! its visibility is 0 (queries still in flight are dropped when they land).
//!
//! References: Mark Kilgard, "Fast OpenGL-rendering of lens flares" (1999-2000); Filament's
//! screen-space flare (ghost spacing, halo); the project's `REFERENCES.md`, "Lens flare".

pub mod layout;
mod settings;
mod stage;
pub mod textures;
pub mod visibility;

pub use settings::FlareSettings;

use glfx_core::glam::{Vec2, Vec3};
use glfx_gl::{
    gl, Context, DebugGroup, Filter, Framebuffer, Shader, Texture2D, TextureDesc, TextureFormat, VertexArray, Wrap,
};

use crate::common::sun::SunScreen;
use crate::common::DepthConvention;
use crate::error::Result;
use crate::tonemap::{Layer, LayerFold, LayerOp, Layers};
use layout::{Sprite, MAX_SPRITES};
use visibility::VisibilityRing;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("flare/occlusion.glsl", include_str!("occlusion.glsl")),
    ("flare/ghosts.glsl", include_str!("ghosts.glsl")),
];

/// NDC depth of the query square: in front of the far plane, behind everything drawn (negated
/// for a reverse-Z scene depth, whose far plane is at window depth 0).
pub const QUERY_DEPTH: f32 = 0.999_999;

/// The lens flare: owns its sprite atlas, query ring and programs.
pub struct Flare {
    settings: FlareSettings,
    size: (u32, u32),
    atlas: Texture2D,
    ring: VisibilityRing,
    /// Where the sky is in the scene depth the query tests against.
    depth_convention: DepthConvention,
    occlusion: Shader,
    ghosts: Shader,
    /// The standalone composite: the chain's fold with the lens as its one layer.
    fold: LayerFold,
    vao: VertexArray,
    lens: Option<Framebuffer>,
}

impl Flare {
    /// Builds the programs, the sprite atlas and the query ring.
    pub fn new(ctx: &Context, size: (u32, u32), settings: FlareSettings) -> Result<Flare> {
        let _state = ctx.guard();
        settings.validate()?;
        let n = textures::ATLAS_SIZE;
        let desc = TextureDesc {
            width: n,
            height: n,
            format: TextureFormat::Rgba8,
            mip_levels: 0,
            filter: Filter::Linear,
            wrap: Wrap::Clamp,
            label: "flare-atlas".into(),
        };
        let atlas = Texture2D::new(ctx, &desc)?;
        atlas.upload_bytes(0, &textures::atlas(n));
        atlas.generate_mips();
        Ok(Flare {
            settings,
            size,
            atlas,
            ring: VisibilityRing::new(ctx),
            depth_convention: DepthConvention::Standard,
            occlusion: crate::shader(ctx, "flare/occlusion.glsl", &[])?,
            ghosts: crate::shader(ctx, "flare/ghosts.glsl", &[("MAX_SPRITES", MAX_SPRITES.to_string())])?,
            fold: LayerFold::new(ctx)?,
            vao: VertexArray::new(ctx, "flare-quads"),
            lens: None,
        })
    }

    /// Records the output size and drops the lens target of [`Flare::render_lens`] (made again
    /// at the new size on first use). A zero dimension makes `apply` a plain copy.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.lens = None;
        Ok(())
    }

    /// The current settings.
    pub fn settings(&self) -> &FlareSettings {
        &self.settings
    }

    /// Replaces the settings (validated first).
    pub fn set_settings(&mut self, settings: FlareSettings) -> Result<()> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// The sun's visibility, `[0, 1]`, from the newest query result read.
    pub fn visibility(&self) -> f32 {
        self.ring.visibility()
    }

    /// Occlusion queries issued and not yet read (at most 4).
    pub fn queries_in_flight(&self) -> usize {
        self.ring.in_flight()
    }

    /// The sprite atlas (R ring, G hexagon, B halo, A starburst).
    pub fn atlas(&self) -> &Texture2D {
        &self.atlas
    }

    /// True when `apply` would draw sprites: enabled, a non-zero size, sprites to draw, and
    /// `visibility · fade > 0`. When false the caller may skip the effect (no pass).
    pub fn is_visible(&self, sun: &SunScreen) -> bool {
        let s = &self.settings;
        let any = s.ghost_count > 0 || s.halo || s.starburst;
        s.enabled
            && any
            && s.intensity > 0.0
            && self.size.0 > 0
            && self.size.1 > 0
            && sun.in_front
            && sun.fade * self.visibility() > 0.0
    }

    /// How [`Flare::render_lens`]' texture (the sprites over black, the input's size) combines
    /// with the input, as a tone-mapping layer: added texel for texel.
    pub const LAYER: LayerOp = LayerOp::AddTexels;

    /// Which depth value is the sky in the scene depth that [`Flare::query_visibility`] tests
    /// against (default [`DepthConvention::Standard`]).
    pub fn set_depth_convention(&mut self, convention: DepthConvention) {
        self.depth_convention = convention;
    }

    /// Once per frame, after the scene is drawn into `scene_fb` (which holds the scene depth):
    /// reads the query results that have landed, then issues this frame's pair of queries. A sun
    /// behind the camera or off the screen issues nothing and sets the visibility to 0. Leaves
    /// colour and depth writes on, the depth test off and `glDepthFunc(GL_LESS)`.
    pub fn query_visibility(&mut self, scene_fb: &Framebuffer, sun: &SunScreen) {
        let _state = self.atlas.context().guard();
        self.ring.poll();
        let (w, h) = scene_fb.size();
        if !self.settings.enabled || !sun.in_front || sun.fade <= 0.0 || w == 0 || h == 0 || scene_fb.depth().is_none()
        {
            self.ring.hide();
            return;
        }
        let _group = DebugGroup::new("flare-occlusion-query");
        let q = self.settings.query_size as f32;
        let p = self.occlusion.bind();
        p.set_vec2("u_center", sun.uv * 2.0 - Vec2::ONE);
        p.set_vec2("u_half_size", Vec2::new(q / w as f32, q / h as f32));
        // The glfx baseline maps NDC depth to window depth as (z + 1) / 2, whatever the host's
        // clip control: the square sits just in front of the far plane either way.
        let (depth, func) = match self.depth_convention {
            DepthConvention::Standard => (QUERY_DEPTH, gl::LEQUAL),
            DepthConvention::Reversed => (-QUERY_DEPTH, gl::GEQUAL),
        };
        p.set_f32("u_depth", depth);
        scene_fb.bind();
        self.vao.bind();
        let draw = || unsafe { gl::DrawArrays(gl::TRIANGLE_STRIP, 0, 4) };
        unsafe {
            gl::ColorMask(gl::FALSE, gl::FALSE, gl::FALSE, gl::FALSE);
            gl::DepthMask(gl::FALSE);
            gl::Disable(gl::BLEND);
            gl::Disable(gl::CULL_FACE);
            gl::DepthFunc(func);
        }
        self.ring.issue(
            || unsafe {
                gl::Enable(gl::DEPTH_TEST);
                draw();
            },
            || unsafe {
                gl::Disable(gl::DEPTH_TEST);
                draw();
            },
        );
        unsafe {
            gl::ColorMask(gl::TRUE, gl::TRUE, gl::TRUE, gl::TRUE);
            gl::DepthMask(gl::TRUE);
            gl::DepthFunc(gl::LESS);
            gl::Disable(gl::DEPTH_TEST);
        }
    }

    /// For tests: `glFinish`, then reads every result in flight, so [`Flare::visibility`]
    /// reflects the latest query at once. The real path never calls this (it would stall).
    pub fn finish_queries(&mut self) {
        let _state = self.atlas.context().guard();
        unsafe { gl::Finish() };
        self.ring.poll();
    }

    /// The sprites `apply` would draw for `sun` and `sun_color` (NDC centres and sizes, colours
    /// with visibility and fade applied).
    pub fn sprites(&self, sun: &SunScreen, sun_color: Vec3) -> Vec<Sprite> {
        let s = &self.settings;
        let aspect = self.size.0.max(1) as f32 / self.size.1.max(1) as f32;
        let amount = s.intensity * self.visibility() * sun.fade.clamp(0.0, 1.0);
        layout::layout(
            sun.uv * 2.0 - Vec2::ONE,
            aspect,
            sun_color * amount,
            s.ghost_count,
            s.halo,
            s.starburst,
            s.scale,
        )
    }

    /// Draws the sprites alone, additively over black, into the flare's own full-size RGBA16F
    /// "lens" target and returns it; `None` (and no pass) when [`Flare::is_visible`] is false.
    /// This is what the post chain adds inside its tone-mapping pass: a clear plus the sprites'
    /// own pixels.
    pub fn render_lens(&mut self, sun: &SunScreen, sun_color: Vec3) -> Result<Option<&Texture2D>> {
        let _state = self.atlas.context().guard();
        if !self.is_visible(sun) {
            return Ok(None);
        }
        if self.lens.as_ref().is_none_or(|l| l.size() != self.size) {
            let ctx = self.atlas.context().clone();
            let (w, h) = self.size;
            self.lens = Some(Framebuffer::color_target(&ctx, w, h, TextureFormat::Rgba16f, "flare-lens")?);
        }
        let sprites = self.sprites(sun, sun_color);
        let lens = self.lens.as_ref().expect("made above");
        let _group = DebugGroup::new("flare-lens");
        lens.clear([0.0; 4]);
        self.draw_sprites(&sprites, lens);
        Ok(Some(lens.color(0)))
    }

    /// Writes `input + flare` into `output` (same size as `input`). With nothing to show (see
    /// [`Flare::is_visible`]) this is a sanitised copy.
    pub fn apply(&mut self, input: &Texture2D, sun: &SunScreen, sun_color: Vec3, output: &Framebuffer) -> Result<()> {
        let _state = self.atlas.context().guard();
        let _group = DebugGroup::new("flare");
        if output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        let drawn = self.render_lens(sun, sun_color)?.is_some();
        let lens = self.lens.as_ref().filter(|_| drawn).map(|l| Layer { texture: l.color(0), op: Self::LAYER });
        self.fold.apply(input, &Layers::new(lens)?, output)
    }

    fn draw_sprites(&self, sprites: &[Sprite], output: &Framebuffer) {
        let _pass = DebugGroup::new("flare-sprites");
        let quads: Vec<f32> =
            sprites.iter().flat_map(|s| [s.center.x, s.center.y, s.half_size.x, s.half_size.y]).collect();
        let colors: Vec<f32> =
            sprites.iter().flat_map(|s| [s.color.x, s.color.y, s.color.z, s.shape.channel() as f32]).collect();
        let p = self.ghosts.bind();
        self.atlas.bind(0);
        p.set_i32("u_atlas", 0);
        output.bind();
        self.vao.bind();
        unsafe {
            gl::Uniform4fv(p.location("u_quad"), sprites.len() as i32, quads.as_ptr());
            gl::Uniform4fv(p.location("u_color"), sprites.len() as i32, colors.as_ptr());
            gl::Disable(gl::DEPTH_TEST);
            gl::Disable(gl::CULL_FACE);
            gl::Enable(gl::BLEND);
            gl::BlendEquation(gl::FUNC_ADD);
            gl::BlendFunc(gl::ONE, gl::ONE);
            gl::DrawArraysInstanced(gl::TRIANGLE_STRIP, 0, 4, sprites.len() as i32);
            gl::Disable(gl::BLEND);
        }
    }
}
