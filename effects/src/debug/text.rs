//! A bitmap-font text overlay (8x16 glyphs, ASCII 32..126; `font.bin`, made by `gen_font.py`).

use glfx_gl::{
    gl, Buffer, BufferTarget, BufferUsage, Context, Shader, Texture2D, TextureDesc, TextureFormat, VertexArray,
};

use crate::Result;

const FONT: &[u8] = include_bytes!("font.bin");
const GLYPH_W: u32 = 8;
const GLYPH_H: u32 = 16;
const GLYPHS: u32 = 95;

/// Draws lines of text in pixel coordinates over the bound framebuffer.
pub struct TextOverlay {
    shader: Shader,
    font: Texture2D,
    vao: VertexArray,
    vertices: Buffer,
}

/// Expands the 1-bit font rows into an R8 atlas, glyph `i` at x = 8i, top row first.
fn atlas_pixels() -> Vec<u8> {
    let w = (GLYPH_W * GLYPHS) as usize;
    let mut px = vec![0u8; w * GLYPH_H as usize];
    for g in 0..GLYPHS as usize {
        for y in 0..GLYPH_H as usize {
            let row = FONT.get(g * GLYPH_H as usize + y).copied().unwrap_or(0);
            for x in 0..GLYPH_W as usize {
                if row & (0x80 >> x) != 0 {
                    px[y * w + g * GLYPH_W as usize + x] = 255;
                }
            }
        }
    }
    px
}

/// The quads of `lines` starting at pixel `(x, y)` (top-left): `[x, y, u, v]` per vertex.
pub fn layout(lines: &[String], x: f32, y: f32) -> Vec<[f32; 4]> {
    let mut v = Vec::new();
    for (row, line) in lines.iter().enumerate() {
        for (col, ch) in line.chars().enumerate() {
            let code = ch as u32;
            let g = if (32..127).contains(&code) { code - 32 } else { u32::from(b'?') - 32 };
            let (x0, y0) = (x + (col as u32 * GLYPH_W) as f32, y + (row as u32 * GLYPH_H) as f32);
            let (x1, y1) = (x0 + GLYPH_W as f32, y0 + GLYPH_H as f32);
            let (u0, u1) = ((g * GLYPH_W) as f32, ((g + 1) * GLYPH_W) as f32);
            let (v0, v1) = (0.0, GLYPH_H as f32);
            v.extend_from_slice(&[[x0, y0, u0, v0], [x0, y1, u0, v1], [x1, y1, u1, v1]]);
            v.extend_from_slice(&[[x0, y0, u0, v0], [x1, y1, u1, v1], [x1, y0, u1, v0]]);
        }
    }
    v
}

impl TextOverlay {
    /// Uploads the font.
    pub fn new(ctx: &Context) -> Result<TextOverlay> {
        let _state = ctx.guard();
        let desc = TextureDesc {
            filter: glfx_gl::Filter::Nearest,
            ..TextureDesc::target(GLYPH_W * GLYPHS, GLYPH_H, TextureFormat::R8, "debug-font")
        };
        let font = Texture2D::new(ctx, &desc)?;
        font.upload_bytes(0, &atlas_pixels());
        let vao = VertexArray::new(ctx, "debug-text");
        let vertices =
            Buffer::with_data::<[f32; 4]>(ctx, BufferTarget::Vertex, &[], BufferUsage::Dynamic, "debug-text");
        Ok(TextOverlay { shader: crate::shader(ctx, "debug/text.glsl", &[])?, font, vao, vertices })
    }

    /// Draws `lines` at pixel `(x, y)` from the top-left of a `screen`-sized framebuffer.
    pub fn draw(&mut self, lines: &[String], x: f32, y: f32, screen: (u32, u32)) {
        let quads = layout(lines, x, y);
        if quads.is_empty() || screen.0 == 0 || screen.1 == 0 {
            return;
        }
        let _state = self.font.context().guard();
        let _g = glfx_gl::DebugGroup::new("debug-text");
        self.vertices.set_data(&quads, BufferUsage::Dynamic);
        self.vao.attrib_f32(&self.vertices, 0, 2, 16, 0);
        self.vao.attrib_f32(&self.vertices, 1, 2, 16, 8);
        let p = self.shader.bind();
        p.set_vec2("u_screen", glam::Vec2::new(screen.0 as f32, screen.1 as f32));
        self.font.bind(0);
        p.set_i32("u_font", 0);
        unsafe {
            gl::Viewport(0, 0, screen.0 as i32, screen.1 as i32);
            gl::Disable(gl::DEPTH_TEST);
            gl::Enable(gl::BLEND);
            gl::BlendFunc(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
            self.vao.bind();
            gl::DrawArrays(gl::TRIANGLES, 0, quads.len() as i32);
            gl::Disable(gl::BLEND);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn font_has_every_glyph_and_they_differ() {
        assert_eq!(FONT.len(), (GLYPHS * GLYPH_H) as usize);
        let glyph = |c: u8| &FONT[(c as usize - 32) * 16..(c as usize - 31) * 16];
        assert!(glyph(b' ').iter().all(|&r| r == 0), "space is blank");
        for c in [b'A', b'g', b'0', b'#', b'|'] {
            assert!(glyph(c).iter().any(|&r| r != 0), "glyph {} is empty", c as char);
        }
        assert_ne!(glyph(b'O'), glyph(b'0'));
    }

    #[test]
    fn layout_places_glyph_quads() {
        let q = layout(&["AB".into(), "C".into()], 10.0, 20.0);
        assert_eq!(q.len(), 18);
        assert_eq!(q[0], [10.0, 20.0, 33.0 * 8.0, 0.0]); // 'A' = 65 - 32 = 33
        assert_eq!(q[6][0], 18.0); // second glyph 8 px right
        assert_eq!(q[12][1], 36.0); // second line 16 px down
    }
}
