//! Procedural, tileable PBR texture sets (albedo, roughness, metallic,
//! normal, height) for the demo scenes, generated on the CPU.
//!
//! # Approach
//!
//! Each [`TextureSet`] is a small function of the texel centre
//! `(u, v) ∈ [0, 1)²`: a geometric pattern (brick bond, tile rows, paving
//! grid, cell grid) with an integer number of repeats per tile, plus
//! **value noise** and **fBm** (fractal Brownian motion: octaves of value
//! noise, each with twice the lattice frequency and a fraction of the
//! amplitude) on lattices that wrap at the tile edge. Per-element variation
//! (the colour of one brick, the tilt of one stone) comes from hashing the
//! element's integer grid cell. The design yields a colour, a roughness, a
//! metalness and a height in `[0, 1]`.
//!
//! The normal map is derived from the height field, not designed separately:
//! [`height_to_normal`] takes Sobel-weighted central differences (the 3 × 3
//! Sobel kernel divided by 8, i.e. a per-texel slope smoothed across the
//! derivative direction) with wrap-around addressing, so it tiles like the
//! height does. Each set has a relief depth that turns height into slope
//! independently of the resolution.
//!
//! # Determinism
//!
//! There is no RNG state: every random value is an integer hash
//! (`lowbias32`) of a lattice point and a seed, converted exactly to a float.
//! Beyond that only `+ - * /`, `f32::floor`, `f32::sqrt`, `min`/`max` and
//! `as` casts are used (all exactly specified by IEEE 754 / Rust, and Rust
//! never contracts `a * b + c` into an FMA on its own), so the same set and
//! size give identical bytes on every platform. (Only the test fixture
//! [`bump_normal_map`] uses `sin`/`cos`.)
//!
//! # Conventions
//!
//! - Images are RGBA8, row-major, **row 0 is the top row**; alpha is 255.
//! - Albedo is **sRGB-encoded** (upload as `SRGB8_ALPHA8`); roughness,
//!   metallic and height are linear, stored in R = G = B.
//! - Normals are tangent space, **OpenGL convention (+Y / green up)**,
//!   encoded `n * 0.5 + 0.5`. "Up" is towards row 0, i.e. towards +v when
//!   the image is uploaded with its top row at `v = 1` (the usual flip for
//!   GL): the tangent is +u (+x, to the right), the bitangent +v.
//! - The normalised uv of a texel centre is `((x + 0.5) / w, 1 - (y + 0.5) / h)`
//!   in that GL convention.

#![warn(missing_docs)]

mod noise;
mod sets;
#[cfg(test)]
mod tests;

use glam::{Vec2, Vec3};

/// One of the built-in procedural materials.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TextureSet {
    /// Running-bond red bricks (4 per row, 12 rows per tile) with recessed
    /// light-grey mortar and per-brick colour variation. Roughness 0.7–0.9,
    /// metallic 0.
    Bricks,
    /// Rows of overlapping, barrel-curved terracotta roof tiles (8 × 8 per
    /// tile, alternate rows offset by half a tile). Roughness 0.55–0.75,
    /// metallic 0.
    RoofTiles,
    /// Grey square paving stones (4 × 4 per tile) with dark sandy joints.
    /// Roughness 0.6–0.95, metallic 0.
    Pavement,
    /// Brushed steel, streaks along u. Roughness 0.25–0.4, metallic 1.
    Steel,
    /// A solar module: aluminium frame (metallic 1, roughness 0.35–0.45),
    /// 4 × 4 dark-blue cells (metallic 0, roughness ≈ 0.2) with silver
    /// busbars and fingers (metallic), on a white backsheet (roughness 0.6).
    SolarPanel,
}

impl TextureSet {
    /// Every set, in declaration order.
    pub const ALL: [TextureSet; 5] =
        [TextureSet::Bricks, TextureSet::RoofTiles, TextureSet::Pavement, TextureSet::Steel, TextureSet::SolarPanel];

    /// A lower-case identifier, e.g. `"roof_tiles"` (usable in file names).
    pub fn name(self) -> &'static str {
        match self {
            TextureSet::Bricks => "bricks",
            TextureSet::RoofTiles => "roof_tiles",
            TextureSet::Pavement => "pavement",
            TextureSet::Steel => "steel",
            TextureSet::SolarPanel => "solar_panel",
        }
    }

    /// The relief depth the normal map was built with: how far a height-map
    /// step from 0 to 1 rises, in units of the texture's width (a texture
    /// spanning 2 m with depth 0.01 has 2 cm of relief). Use it as the
    /// height scale for parallax mapping so it matches the normal map.
    pub fn relief_depth(self) -> f32 {
        sets::depth(self)
    }
}

/// An 8-bit RGBA image, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image8 {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes: R, G, B, A per pixel.
    pub pixels: Vec<u8>,
}

impl Image8 {
    /// A `width × height` image filled with `rgba`.
    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Image8 {
        let n = width as usize * height as usize;
        let mut pixels = Vec::with_capacity(n * 4);
        for _ in 0..n {
            pixels.extend_from_slice(&rgba);
        }
        Image8 { width, height, pixels }
    }

    /// The RGBA value at column `x`, row `y` (row 0 = top).
    ///
    /// # Panics
    /// If `x >= width` or `y >= height`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        assert!(x < self.width && y < self.height, "pixel ({x}, {y}) out of bounds");
        let i = (y as usize * self.width as usize + x as usize) * 4;
        [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2], self.pixels[i + 3]]
    }
}

/// The five maps of one material, all the same size.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PbrTextures {
    /// Base colour, sRGB-encoded, alpha 255.
    pub albedo: Image8,
    /// Linear roughness in R = G = B.
    pub roughness: Image8,
    /// Linear metalness in R = G = B.
    pub metallic: Image8,
    /// Tangent-space normal, OpenGL convention (+Y up), encoded `n * 0.5 + 0.5`.
    pub normal: Image8,
    /// Height (1 = highest) in R = G = B; the source of `normal`.
    pub height: Image8,
}

/// Generates `set` as `size × size` tileable textures. Deterministic: the
/// same arguments give the same bytes on every platform. `size` 0 gives
/// empty images; any size works, powers of two are the usual choice.
pub fn generate(set: TextureSet, size: u32) -> PbrTextures {
    let n = size as usize * size as usize;
    let mut albedo = Vec::with_capacity(n * 4);
    let mut roughness = Vec::with_capacity(n * 4);
    let mut metallic = Vec::with_capacity(n * 4);
    let mut height = Vec::with_capacity(n * 4);
    let mut heights = Vec::with_capacity(n);
    let inv = if size == 0 { 0.0 } else { 1.0 / size as f32 };
    for y in 0..size {
        let v = (y as f32 + 0.5) * inv;
        for x in 0..size {
            let u = (x as f32 + 0.5) * inv;
            let t = sets::sample(set, u, v, inv);
            let a = t.albedo;
            albedo.extend_from_slice(&[noise::to_u8(a[0]), noise::to_u8(a[1]), noise::to_u8(a[2]), 255]);
            let r = noise::to_u8(t.roughness);
            roughness.extend_from_slice(&[r, r, r, 255]);
            let m = noise::to_u8(t.metallic);
            metallic.extend_from_slice(&[m, m, m, 255]);
            let h = t.height.clamp(0.0, 1.0);
            let hb = noise::to_u8(h);
            height.extend_from_slice(&[hb, hb, hb, 255]);
            heights.push(h);
        }
    }
    let strength = set.relief_depth() * size as f32;
    let mut normal = Vec::with_capacity(n * 4);
    for nrm in height_to_normal(&heights, size, size, strength) {
        normal.extend_from_slice(&encode_normal(nrm));
    }
    let img = |pixels| Image8 { width: size, height: size, pixels };
    PbrTextures {
        albedo: img(albedo),
        roughness: img(roughness),
        metallic: img(metallic),
        normal: img(normal),
        height: img(height),
    }
}

/// Normalises `(x, y, z)` with plain arithmetic and `sqrt`; `(0, 0, 1)` if
/// that is not finite or the vector is zero.
fn unit_or_up(x: f32, y: f32, z: f32) -> Vec3 {
    // Pre-scale by the largest component so squaring cannot overflow.
    let m = x.abs().max(y.abs()).max(z.abs());
    if !(m.is_finite() && m > 0.0) {
        return Vec3::Z;
    }
    let (x, y, z) = (x / m, y / m, z / m);
    let len = (x * x + y * y + z * z).sqrt();
    let n = Vec3::new(x / len, y / len, z / len);
    if n.is_finite() {
        n
    } else {
        Vec3::Z
    }
}

/// Converts a row-major height field (row 0 = top) into unit tangent-space
/// normals, OpenGL convention (+Y towards row 0).
///
/// The slope is the Sobel 3 × 3 kernel divided by 8 — a central difference
/// `(h[x+1] - h[x-1]) / 2` averaged over the neighbouring rows with weights
/// 1, 2, 1 — in height units per texel; addressing wraps at the edges, so a
/// tileable height gives a tileable normal map. With `sx`, `sy` the slopes
/// towards +x (right) and +y (up, i.e. towards row 0), the normal is
/// `normalize(-strength * sx, -strength * sy, 1)`. For heights measured in
/// units of the texture's width, `strength = width` gives the true surface
/// normal.
///
/// Always returns finite unit vectors (`(0, 0, 1)` where the input or
/// `strength` makes the slope non-finite); `z > 0` whenever the slope is finite.
///
/// # Panics
/// If `height.len() != width * height_px`.
pub fn height_to_normal(height: &[f32], width: u32, height_px: u32, strength: f32) -> Vec<Vec3> {
    let (w, h) = (width as usize, height_px as usize);
    assert_eq!(height.len(), w * h, "height field is not {width} × {height_px}");
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        let ym = (y + h - 1) % h; // row above
        let yp = (y + 1) % h; // row below
        for x in 0..w {
            let xm = (x + w - 1) % w;
            let xp = (x + 1) % w;
            let at = |xx: usize, yy: usize| height[yy * w + xx];
            let gx = (at(xp, ym) + 2.0 * at(xp, y) + at(xp, yp)) - (at(xm, ym) + 2.0 * at(xm, y) + at(xm, yp));
            // Difference downward (towards higher rows).
            let gy_down = (at(xm, yp) + 2.0 * at(x, yp) + at(xp, yp)) - (at(xm, ym) + 2.0 * at(x, ym) + at(xp, ym));
            let sx = gx * 0.125;
            let sy_up = -gy_down * 0.125;
            out.push(unit_or_up(-strength * sx, -strength * sy_up, 1.0));
        }
    }
    out
}

/// Encodes a unit normal as RGBA8 `n * 0.5 + 0.5` (rounded, clamped), A = 255.
pub fn encode_normal(n: Vec3) -> [u8; 4] {
    let e = |c: f32| noise::to_u8(c * 0.5 + 0.5);
    [e(n.x), e(n.y), e(n.z), 255]
}

/// Decodes an [`encode_normal`] texel back to a (not re-normalised) vector
/// in `[-1, 1]³`, as a shader would: `rgb / 255 * 2 - 1`.
pub fn decode_normal(rgba: [u8; 4]) -> Vec3 {
    let d = |b: u8| b as f32 / 255.0 * 2.0 - 1.0;
    Vec3::new(d(rgba[0]), d(rgba[1]), d(rgba[2]))
}

/// The analytic bump behind [`bump_normal_map`]: the height field
/// `h(u, v) = amplitude · sin(2π·frequency·u) · sin(2π·frequency·v)` over
/// GL texture coordinates (`v = 0` at the image's bottom row), with `h`
/// measured in units of the texture's width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalyticBump {
    /// Peak height, in texture-width units.
    pub amplitude: f32,
    /// Bumps per tile along each axis (an integer, so the map tiles).
    pub frequency: u32,
}

impl AnalyticBump {
    /// The height at `uv` (GL convention).
    pub fn height(&self, uv: Vec2) -> f32 {
        let w = std::f32::consts::TAU * self.frequency as f32;
        self.amplitude * (w * uv.x).sin() * (w * uv.y).sin()
    }

    /// The exact unit tangent-space normal at `uv` (GL convention, tangent
    /// +u, bitangent +v): `normalize(-∂h/∂u, -∂h/∂v, 1)`.
    pub fn normal(&self, uv: Vec2) -> Vec3 {
        let w = std::f32::consts::TAU * self.frequency as f32;
        let (su, cu) = (w * uv.x).sin_cos();
        let (sv, cv) = (w * uv.y).sin_cos();
        let dhdu = self.amplitude * w * cu * sv;
        let dhdv = self.amplitude * w * su * cv;
        unit_or_up(-dhdu, -dhdv, 1.0)
    }
}

/// A `size × size` normal map of a known analytic bump, for checking
/// normal-mapped shading on the GPU against the CPU.
///
/// Texel `(x, y)` (row 0 = top) holds [`encode_normal`] of the exact
/// [`AnalyticBump::normal`] at its centre, uv =
/// `((x + 0.5) / size, 1 - (y + 0.5) / size)`; so, uploaded with the top row
/// at `v = 1` and sampled at a texel centre, the decoded normal differs
/// from `bump.normal(uv)` only by 8-bit rounding (≤ 1/255 per component).
/// Between centres, bilinear filtering adds an error that shrinks with
/// `size / frequency`. Suggested: `amplitude` 0.01–0.05 with `frequency`
/// 1–4 (the steepest tilt is `atan(amplitude · 2π · frequency)`).
pub fn bump_normal_map(size: u32, amplitude: f32, frequency: u32) -> (Image8, AnalyticBump) {
    let bump = AnalyticBump { amplitude, frequency };
    let mut pixels = Vec::with_capacity(size as usize * size as usize * 4);
    for y in 0..size {
        for x in 0..size {
            let uv = texel_uv(x, y, size, size);
            pixels.extend_from_slice(&encode_normal(bump.normal(uv)));
        }
    }
    (Image8 { width: size, height: size, pixels }, bump)
}

/// GL-convention uv of the centre of texel `(x, y)` (row 0 = top) in a
/// `width × height` image: `((x + 0.5) / width, 1 - (y + 0.5) / height)`.
pub fn texel_uv(x: u32, y: u32, width: u32, height: u32) -> Vec2 {
    Vec2::new((x as f32 + 0.5) / width as f32, 1.0 - (y as f32 + 0.5) / height as f32)
}
