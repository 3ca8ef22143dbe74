//! The demo's debug views: Ctrl+D vertex parameters, Ctrl+N TBN vectors, Ctrl+B intermediate
//! buffers, Alt+D the text overlay. Each view's GL objects are created on first use, so a
//! session that never opens one pays nothing.

use anyhow::Result;
use glam::Mat4;
use glfx_gl::{Context, Framebuffer, Texture2D};

use glfx_effects::debug::{BufferOverlay, OverlayMode, TbnLines, TextOverlay, VertexAttribute, VertexView};
use glfx_effects::scene::GpuScene;

/// Which debug views are on, and their lazily built passes.
#[derive(Default)]
pub struct DebugViews {
    /// The vertex-parameter view (replaces the lit pass).
    pub vertex: Option<VertexAttribute>,
    /// Draw N/T/B lines.
    pub tbn: bool,
    /// The text overlay (FPS, passes, camera, scene).
    pub hud: bool,
    /// The intermediate-buffer overlay.
    pub buffers: bool,
    /// The scene feature whose debug view covers the frame, linearly (code = 255 × value;
    /// `--debug NAME`, for a feature that declares one).
    pub feature_view: Option<&'static str>,
    vertex_view: Option<VertexView>,
    tbn_lines: Option<TbnLines>,
    text: Option<TextOverlay>,
    overlay: Option<BufferOverlay>,
}

/// One texture for the buffer overlay.
pub struct Shown<'a> {
    /// Caption.
    pub name: &'a str,
    /// The texture.
    pub texture: &'a Texture2D,
    /// How to map it to colour.
    pub mode: OverlayMode,
}

impl DebugViews {
    /// Ctrl+D: off → normals → tangents → bitangents → UVs → off.
    pub fn cycle_vertex(&mut self) {
        let all = VertexAttribute::ALL;
        self.vertex = match self.vertex {
            None => Some(all[0]),
            Some(a) => all.iter().position(|x| *x == a).and_then(|i| all.get(i + 1).copied()),
        };
    }

    /// Draws the vertex view (if on) and the TBN lines (if on) into `target`, depth-tested
    /// against what is there. Returns whether the vertex view replaced the lit image.
    pub fn draw_scene_views(&mut self, ctx: &Context, gpu: &GpuScene, vp: &Mat4, target: &Framebuffer) -> Result<bool> {
        target.bind();
        let mut replaced = false;
        if let Some(attr) = self.vertex {
            if self.vertex_view.is_none() {
                self.vertex_view = Some(VertexView::new(ctx)?);
            }
            target.clear([0.0, 0.0, 0.0, 1.0]);
            self.vertex_view.as_ref().expect("created above").draw(gpu, vp, attr);
            replaced = true;
        }
        if self.tbn {
            if self.tbn_lines.is_none() {
                self.tbn_lines = Some(TbnLines::new(ctx)?);
            }
            let length = (gpu.bounds().extent().length() * 0.0015).clamp(0.01, 0.5);
            self.tbn_lines.as_ref().expect("created above").draw(gpu, vp, length);
        }
        Ok(replaced)
    }

    /// Draws `texture`'s red channel over all of `target`, linearly: the frame's pixels are its
    /// codes.
    pub fn draw_full_screen(&mut self, ctx: &Context, target: &Framebuffer, texture: &Texture2D) -> Result<()> {
        if self.overlay.is_none() {
            self.overlay = Some(BufferOverlay::new(ctx)?);
        }
        let (w, h) = target.size();
        target.bind();
        self.overlay.as_ref().expect("created above").draw(texture, [0, 0, w, h], OverlayMode::Depth { power: 1.0 });
        target.bind();
        Ok(())
    }

    /// Draws the buffer thumbnails (bottom row) and the text overlay into `target`.
    pub fn draw_overlays(
        &mut self,
        ctx: &Context,
        target: &Framebuffer,
        shown: &[Shown],
        lines: &[String],
    ) -> Result<()> {
        let (w, h) = target.size();
        target.bind();
        let mut captions = Vec::new();
        if self.buffers && !shown.is_empty() {
            if self.overlay.is_none() {
                self.overlay = Some(BufferOverlay::new(ctx)?);
            }
            let overlay = self.overlay.as_ref().expect("created above");
            let tw = (w / 4).max(1);
            let th = (h / 4).max(1);
            for (i, s) in shown.iter().enumerate().take(4) {
                overlay.draw(s.texture, [i as u32 * tw, 0, tw, th], s.mode);
                captions.push((i as u32 * tw, s.name));
            }
        }
        if self.hud || !captions.is_empty() {
            if self.text.is_none() {
                self.text = Some(TextOverlay::new(ctx)?);
            }
            let text = self.text.as_mut().expect("created above");
            if self.hud {
                text.draw(lines, 8.0, 8.0, (w, h));
            }
            for (x, name) in captions {
                text.draw(&[name.to_string()], x as f32 + 4.0, (h - h / 4) as f32 - 18.0, (w, h));
            }
        }
        target.bind();
        Ok(())
    }
}
