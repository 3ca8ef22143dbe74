//! # SMAA 1x: enhanced subpixel morphological anti-aliasing
//!
//! A post-chain display stage over the tone-mapped, display-encoded image, in three passes:
//! 1. **edges** (RG8): a luma step over [`SmaaSettings::threshold`] between a pixel and its
//!    −x or −y neighbour, kept unless a neighbouring step is [`SmaaSettings::local_contrast`]
//!    times stronger;
//! 2. **weights** (RGBA8): along each edge, a search both ways finds the line's ends (two
//!    pixels a bilinear fetch, corrected by the search texture), the crossing edges there name
//!    the pattern (L, Z or U), and the area texture gives how much of the pixel the
//!    revectorized silhouette covers;
//! 3. **blend**: each pixel mixes with its neighbour across its strongest edge by that area,
//!    in linear display light.
//!
//! Both lookup textures are generated at start-up from their definitions ([`tables`], with
//! CPU tests against brute force). This is the paper's orthogonal-pattern core: the diagonal
//! patterns and the corner rounding of its higher presets are not implemented. No depth, no
//! history. The error against 4×4 supersampling and the cost, per preset, are in
//! `docs/effects/aa.md` and asserted by `demo/tests/aa.rs`.
//!
//! References: J. Jimenez, J. I. Echevarria, T. Sousa, D. Gutierrez, "SMAA: Enhanced Subpixel
//! Morphological Antialiasing" (Eurographics 2012); J. Jimenez et al., "Practical
//! Morphological Antialiasing" (GPU Pro 2, 2011: the area and search textures);
//! A. Reshetov, "Morphological Antialiasing" (HPG 2009: the L, Z and U patterns).

mod settings;
mod stage;
pub mod tables;

pub use settings::SmaaSettings;

use glfx_gl::gl;
use glfx_gl::{Context, DebugGroup, Filter, Framebuffer, Shader, Texture2D, TextureDesc, TextureFormat, Wrap};

use crate::common::FullscreenTriangle;
use crate::Result;

/// GLSL files of this module, by logical name.
pub(crate) const SHADERS: &[(&str, &str)] = &[
    ("smaa/edges.glsl", include_str!("edges.glsl")),
    ("smaa/weights.glsl", include_str!("weights.glsl")),
    ("smaa/blend.glsl", include_str!("blend.glsl")),
];

/// The three SMAA passes, their two targets and the lookup textures.
pub struct Smaa {
    ctx: Context,
    size: (u32, u32),
    settings: SmaaSettings,
    edges: Shader,
    /// The weights pass, without and with corner detection (made when first needed).
    weights: [Option<Shader>; 2],
    /// The blend pass, by whether the display encode is a gamma power.
    blend: [Shader; 2],
    area: Texture2D,
    search: Texture2D,
    /// The edge and weight targets, made on the first `apply` of a size.
    targets: Option<Targets>,
    tri: FullscreenTriangle,
}

fn lookup(ctx: &Context, (w, h): (usize, usize), format: TextureFormat, filter: Filter, bytes: &[u8], label: &str) -> Result<Texture2D> {
    let desc = TextureDesc { mip_levels: 1, filter, wrap: Wrap::Clamp, ..TextureDesc::target(w as u32, h as u32, format, label) };
    let t = Texture2D::new(ctx, &desc)?;
    t.upload_bytes(0, bytes);
    Ok(t)
}

/// The edge and weight targets share one depth texture: the edges pass writes 0 into it at
/// edge pixels (and discards the others), and the weights pass runs only there, by the depth
/// test (the paper's stencil mask; a pass's masked-off pixels cost nothing, where a branch in
/// the shader would still cost them on a SIMD rasterizer such as llvmpipe).
struct Targets {
    /// Dropped first: it attaches the depth that `edges` owns.
    weights: Framebuffer,
    edges: Framebuffer,
}

fn targets(ctx: &Context, (w, h): (u32, u32)) -> Result<Targets> {
    let color = |format, label| Texture2D::new(ctx, &TextureDesc::target(w, h, format, label));
    let depth = Texture2D::new(ctx, &TextureDesc { filter: Filter::Nearest, ..TextureDesc::target(w, h, TextureFormat::Depth24, "smaa-mask") })?;
    let shared = Texture2D::borrowed(ctx, depth.id(), w, h, TextureFormat::Depth24)?;
    let edges = Framebuffer::new(ctx, vec![color(TextureFormat::Rg8, "smaa-edges")?], Some(depth), "smaa-edges")?;
    let weights = Framebuffer::new(ctx, vec![color(TextureFormat::Rgba8, "smaa-weights")?], Some(shared), "smaa-weights")?;
    Ok(Targets { weights, edges })
}

impl Smaa {
    /// Validates `settings`, builds the programs and uploads the area and search textures; the
    /// edge and weight targets of `size` are made on the first `apply`.
    pub fn new(ctx: &Context, size: (u32, u32), settings: SmaaSettings) -> Result<Smaa> {
        let _state = ctx.guard();
        settings.validate()?;
        let gamma = [("ENCODE_GAMMA", "1".to_string())];
        let area_size = (tables::AREA_SIZE, tables::AREA_SIZE);
        Smaa {
            ctx: ctx.clone(),
            size,
            settings,
            edges: crate::shader(ctx, "smaa/edges.glsl", &[])?,
            weights: [None, None],
            blend: [crate::shader(ctx, "smaa/blend.glsl", &[])?, crate::shader(ctx, "smaa/blend.glsl", &gamma)?],
            area: lookup(ctx, area_size, TextureFormat::Rg8, Filter::Linear, &tables::area_texture(), "smaa-area")?,
            search: lookup(ctx, tables::SEARCH_SIZE, TextureFormat::R8, Filter::Nearest, &tables::search_texture(), "smaa-search")?,
            targets: None,
            tri: FullscreenTriangle::new(ctx),
        }
        .with_weights_program()
    }

    /// Builds the weights program the settings need, if it is not built yet.
    fn with_weights_program(mut self) -> Result<Smaa> {
        self.weights_program()?;
        Ok(self)
    }

    fn weights_program(&mut self) -> Result<&Shader> {
        let corners = self.settings.detects_corners();
        let slot = &mut self.weights[usize::from(corners)];
        if slot.is_none() {
            let defines = if corners { vec![("CORNERS", "1".to_string())] } else { Vec::new() };
            *slot = Some(crate::shader(&self.ctx, "smaa/weights.glsl", &defines)?);
        }
        Ok(slot.as_ref().expect("built above"))
    }

    /// Drops the targets; the next `apply` makes them at `size`.
    pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {
        self.size = size;
        self.targets = None;
        Ok(())
    }

    /// The settings in use.
    pub fn settings(&self) -> &SmaaSettings {
        &self.settings
    }

    /// Validates and applies new settings (on error nothing changes).
    pub fn set_settings(&mut self, settings: SmaaSettings) -> Result<()> {
        let _state = self.ctx.guard();
        settings.validate()?;
        let old = std::mem::replace(&mut self.settings, settings);
        if let Err(e) = self.weights_program() {
            self.settings = old;
            return Err(e);
        }
        Ok(())
    }

    /// The edge and weight textures of the last `apply`, for inspection.
    pub fn intermediates(&self) -> Option<(&Texture2D, &Texture2D)> {
        self.targets.as_ref().map(|t| (t.edges.color(0), t.weights.color(0)))
    }

    /// Anti-aliases `input` (display-encoded LDR, the size given to `new`) into `output` (its
    /// viewport, of the same size). `gamma` is the input's display encode: `pow(x, 1/g)` with
    /// this `g`, or `None` for exact sRGB; the blend runs in the linear light it decodes to.
    pub fn apply(&mut self, input: &Texture2D, gamma: Option<f32>, output: &Framebuffer) -> Result<()> {
        let _state = self.ctx.guard();
        let (w, h) = self.size;
        if w == 0 || h == 0 || output.size().0 == 0 || output.size().1 == 0 {
            return Ok(());
        }
        if self.targets.is_none() {
            self.targets = Some(targets(&self.ctx, (w, h))?);
        }
        self.weights_program()?;
        let Some(Targets { edges, weights }) = &self.targets else { return Ok(()) };
        let _group = DebugGroup::new("smaa");
        let s = &self.settings;
        {
            let p = self.edges.bind();
            input.bind(0);
            p.set_i32("u_input", 0);
            p.set_f32("u_threshold", s.threshold);
            p.set_f32("u_local_contrast", s.local_contrast);
            edges.clear([0.0; 4]);
            self.tri.draw_to_depth_tested(edges, gl::ALWAYS, true);
        }
        {
            let p = self.weights[usize::from(s.detects_corners())].as_ref().expect("built").bind();
            edges.color(0).bind(0);
            p.set_i32("u_edges", 0);
            self.area.bind(1);
            p.set_i32("u_area", 1);
            self.search.bind(2);
            p.set_i32("u_search", 2);
            p.set_i32("u_max_steps", s.max_search_steps as i32);
            p.set_f32("u_corner_rounding", s.corner_rounding);
            weights.bind();
            unsafe {
                gl::ClearColor(0.0, 0.0, 0.0, 0.0);
                gl::Clear(gl::COLOR_BUFFER_BIT);
            }
            // Only where the edges pass marked the depth (0 against the triangle's 0.5).
            self.tri.draw_to_depth_tested(weights, gl::GREATER, false);
        }
        let p = self.blend[usize::from(gamma.is_some())].bind();
        input.bind(0);
        p.set_i32("u_input", 0);
        weights.color(0).bind(1);
        p.set_i32("u_weights", 1);
        if let Some(g) = gamma {
            p.set_f32("u_inv_gamma", 1.0 / g);
        }
        self.tri.draw_to(output);
        Ok(())
    }
}
