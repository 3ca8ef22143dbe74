//! Where each cascade lives in the depth atlas, and the world → atlas matrix.
//!
//! Cascades are tiles of one `Depth32f` texture (no sampler arrays, one texture unit):
//! 1 cascade uses the whole texture, 2 sit side by side, 3–4 fill a 2×2 grid. Tile `i` is at
//! column `i % cols`, row `i / cols` (row 0 at the bottom, as GL counts).

use glam::{Mat4, Vec4};

/// The grid of cascade tiles in the atlas.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AtlasLayout {
    /// Tiles per row.
    pub cols: u32,
    /// Rows of tiles.
    pub rows: u32,
    /// Side of one square tile in texels.
    pub tile: u32,
}

impl AtlasLayout {
    /// The layout for `cascades` (clamped to 1..=4) in an atlas `map_size` texels wide.
    pub fn new(map_size: u32, cascades: u32) -> AtlasLayout {
        let (cols, rows) = match cascades.clamp(1, 4) {
            1 => (1, 1),
            2 => (2, 1),
            _ => (2, 2),
        };
        AtlasLayout { cols, rows, tile: (map_size / cols).max(1) }
    }

    /// Width and height of the atlas texture.
    pub fn size(&self) -> (u32, u32) {
        (self.cols * self.tile, self.rows * self.tile)
    }

    /// Tile `i`'s viewport `[x, y, width, height]` in texels.
    pub fn viewport(&self, i: u32) -> [u32; 4] {
        let (c, r) = (i % self.cols, (i / self.cols).min(self.rows - 1));
        [c * self.tile, r * self.tile, self.tile, self.tile]
    }

    /// Tile `i` in atlas texture coordinates: `(min u, min v, max u, max v)`.
    pub fn uv_rect(&self, i: u32) -> Vec4 {
        let [x, y, s, _] = self.viewport(i);
        let (w, h) = self.size();
        let (w, h) = (w as f32, h as f32);
        Vec4::new(x as f32 / w, y as f32 / h, (x + s) as f32 / w, (y + s) as f32 / h)
    }

    /// [`uv_rect`](Self::uv_rect) shrunk by half a texel on every side: the hardware 2×2
    /// filter centred anywhere inside it reads only this tile's texels.
    pub fn clamp_rect(&self, i: u32) -> Vec4 {
        let (w, h) = self.size();
        let half = Vec4::new(0.5 / w as f32, 0.5 / h as f32, -0.5 / w as f32, -0.5 / h as f32);
        self.uv_rect(i) + half
    }
}

/// World → `(u, v, depth)` of the atlas: `view_projection`'s clip x/y in [-1, 1] land in
/// `rect` (see [`AtlasLayout::uv_rect`]) and clip z in [-1, 1] becomes depth in [0, 1], the
/// value the depth pass stores (orthographic, so w stays 1).
pub fn atlas_matrix(view_projection: Mat4, rect: Vec4) -> Mat4 {
    let sx = (rect.z - rect.x) * 0.5;
    let sy = (rect.w - rect.y) * 0.5;
    let to_tile = Mat4::from_cols(
        Vec4::new(sx, 0.0, 0.0, 0.0),
        Vec4::new(0.0, sy, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 0.5, 0.0),
        Vec4::new(rect.x + sx, rect.y + sy, 0.5, 1.0),
    );
    to_tile * view_projection
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn layouts_tile_the_atlas_without_overlap() {
        let l1 = AtlasLayout::new(2048, 1);
        assert_eq!((l1.size(), l1.viewport(0)), ((2048, 2048), [0, 0, 2048, 2048]));
        let l2 = AtlasLayout::new(4096, 2);
        assert_eq!(l2.size(), (4096, 2048));
        assert_eq!(l2.viewport(1), [2048, 0, 2048, 2048]);
        let l4 = AtlasLayout::new(4096, 4);
        assert_eq!(l4.size(), (4096, 4096));
        let vps: Vec<[u32; 4]> = (0..4).map(|i| l4.viewport(i)).collect();
        assert_eq!(
            vps,
            vec![[0, 0, 2048, 2048], [2048, 0, 2048, 2048], [0, 2048, 2048, 2048], [2048, 2048, 2048, 2048]]
        );
        assert_eq!(l4.uv_rect(3), Vec4::new(0.5, 0.5, 1.0, 1.0));
        let l3 = AtlasLayout::new(1000, 3);
        assert_eq!((l3.tile, l3.size()), (500, (1000, 1000)));
    }

    #[test]
    fn clamp_rect_is_half_a_texel_inside() {
        let l = AtlasLayout::new(64, 2); // 64x32, tiles of 32
        let r = l.clamp_rect(1);
        let expected = Vec4::new(0.5 + 0.5 / 64.0, 0.5 / 32.0, 1.0 - 0.5 / 64.0, 1.0 - 0.5 / 32.0);
        assert!((r - expected).abs().max_element() < 1e-7, "{r}");
    }

    #[test]
    fn atlas_matrix_maps_clip_corners_to_the_tile() {
        let rect = Vec4::new(0.5, 0.0, 1.0, 0.5);
        let m = atlas_matrix(Mat4::IDENTITY, rect);
        let lo = m.transform_point3(Vec3::new(-1.0, -1.0, -1.0));
        let hi = m.transform_point3(Vec3::new(1.0, 1.0, 1.0));
        let mid = m.transform_point3(Vec3::ZERO);
        assert!((lo - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-6, "{lo}");
        assert!((hi - Vec3::new(1.0, 0.5, 1.0)).length() < 1e-6, "{hi}");
        assert!((mid - Vec3::new(0.75, 0.25, 0.5)).length() < 1e-6, "{mid}");
    }
}
