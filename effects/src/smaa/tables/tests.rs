use super::*;

/// The area by brute force: points on a 400×400 grid over the pixel's column, each side of
/// the edge, counted where they lie between the silhouette and the edge.
fn area_by_sampling(e1: usize, e2: usize, d_neg: f64, d_pos: f64) -> (f64, f64) {
    let n = d_neg + d_pos + 1.0;
    let (h1, h2) = (end_height(e1), end_height(e2));
    let k = 400;
    let (mut current, mut other) = (0usize, 0usize);
    for i in 0..k {
        let x = d_neg + (i as f64 + 0.5) / k as f64;
        let s = silhouette(x, n, h1, h2);
        for j in 0..k {
            let y = -1.0 + 2.0 * (j as f64 + 0.5) / k as f64;
            current += usize::from(s < y && y < 0.0);
            other += usize::from(0.0 < y && y < s);
        }
    }
    let cell = 2.0 / (k * k) as f64;
    (current as f64 * cell, other as f64 * cell)
}

const CROSSINGS: [usize; 4] = [0, 1, 3, 4];

#[test]
fn areas_match_brute_force_sampling() {
    let mut worst: f64 = 0.0;
    for e1 in CROSSINGS {
        for e2 in CROSSINGS {
            for (dn, dp) in [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (2.0, 3.0), (4.0, 4.0), (0.0, 9.0), (25.0, 1.0)] {
                let (c, o) = area(e1, e2, dn, dp);
                let (sc, so) = area_by_sampling(e1, e2, dn, dp);
                worst = worst.max((c - sc).abs()).max((o - so).abs());
            }
        }
    }
    assert!(worst < 2e-3, "analytic areas differ from sampling by {worst}");
}

#[test]
fn known_shapes() {
    // An L of one pixel: the silhouette falls from -1/2 to 0 over half a pixel.
    assert_eq!(area(3, 0, 0.0, 0.0), (0.125, 0.0));
    assert_eq!(area(1, 0, 0.0, 0.0), (0.0, 0.125));
    // A Z over two pixels: one straight line from -1/2 to +1/2; each pixel gets a quarter.
    assert_eq!(area(3, 1, 0.0, 1.0), (0.25, 0.0));
    assert_eq!(area(3, 1, 1.0, 0.0), (0.0, 0.25));
    // No crossing edge, or both at each end: a straight edge, nothing to blend.
    for (e1, e2) in [(0, 0), (4, 4), (0, 4)] {
        assert_eq!(area(e1, e2, 2.0, 5.0), (0.0, 0.0));
    }
}

#[test]
fn areas_are_symmetric_and_conserved() {
    let flip = |e: usize| match e {
        1 => 3,
        3 => 1,
        e => e,
    };
    for e1 in CROSSINGS {
        for e2 in CROSSINGS {
            for n in 1..12 {
                let mut signed = 0.0;
                for dn in 0..n {
                    let dp = (n - 1 - dn) as f64;
                    let (c, o) = area(e1, e2, dn as f64, dp);
                    assert!(c >= 0.0 && o >= 0.0 && c <= 0.5 && o <= 0.5);
                    let close = |(a, b): (f64, f64), (x, y): (f64, f64)| (a - x).abs() + (b - y).abs() < 1e-12;
                    assert!(close(area(e2, e1, dp, dn as f64), (c, o)), "mirror");
                    assert!(close(area(flip(e1), flip(e2), dn as f64, dp), (o, c)), "other side");
                    signed += o - c;
                }
                // The whole run's area is the silhouette's integral, (h1 + h2) n / 4.
                let want = (end_height(e1) + end_height(e2)) * n as f64 / 4.0;
                assert!((signed - want).abs() < 1e-12, "{e1} {e2} n={n}: {signed} vs {want}");
            }
        }
    }
}

#[test]
fn the_area_texture_holds_the_areas_at_squared_distances() {
    let t = area_texture();
    assert_eq!(t.len(), AREA_SIZE * AREA_SIZE * 2);
    let at = |x: usize, y: usize| (t[2 * (y * AREA_SIZE + x)], t[2 * (y * AREA_SIZE + x) + 1]);
    assert_eq!(at(3 * AREA_TILE, 0), (32, 0), "one-pixel L: 0.125");
    // Tile (3, 1), texel (1, 1): distances 1 and 1, a Z over 3 pixels, the middle one.
    let (c, o) = area(3, 1, 1.0, 1.0);
    assert_eq!(at(3 * AREA_TILE + 1, AREA_TILE + 1), ((c * 255.0).round() as u8, (o * 255.0).round() as u8));
    // Texel (3, 2) of tile (1, 0): d_neg = 9, d_pos = 4.
    let (c, o) = area(1, 0, 9.0, 4.0);
    assert_eq!(at(AREA_TILE + 3, 2), ((c * 255.0).round() as u8, (o * 255.0).round() as u8));
    assert!(t.iter().any(|&v| v > 100), "some texel holds a large area");
}

#[test]
fn every_fetch_value_names_one_set_of_edges() {
    let mut seen = std::collections::HashSet::new();
    for k in 0..=32 {
        if let Some(b) = decode_fetch(k) {
            assert!(seen.insert(b));
        }
    }
    assert_eq!(seen.len(), 16, "the weights 21, 7, 3, 1 keep all 16 sets apart");
    assert_eq!(decode_fetch(2), None);
}

/// A small deterministic generator (xorshift64*).
struct Rng(u64);
impl Rng {
    fn bit(&mut self, p_percent: u64) -> bool {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % 100 < p_percent
    }
}

/// One row pair of edges: `line[x]` (the line's edge at pixel x), `line_other[x]` (the other
/// row's own edge of that kind), `cross[x]` / `cross_other[x]` (the boundary between x-1 and x,
/// in the current and the other row).
struct Edges {
    line: Vec<bool>,
    line_other: Vec<bool>,
    cross: Vec<bool>,
    cross_other: Vec<bool>,
}

impl Edges {
    fn get(v: &[bool], x: i64) -> bool {
        x >= 0 && (x as usize) < v.len() && v[x as usize]
    }
    /// `round(32 e)` of a fetch with `near` at 3/4 and `far` at 1/4 along the line.
    fn fetch(&self, near: i64, far: i64) -> (u32, u32) {
        let k = |a: &[bool], b: &[bool]| {
            let bits = [Self::get(a, near), Self::get(a, far), Self::get(b, near), Self::get(b, far)];
            bits.iter().zip(FETCH_WEIGHTS).map(|(&on, w)| if on { w } else { 0 }).sum::<u32>()
        };
        (k(&self.cross, &self.cross_other), k(&self.line, &self.line_other))
    }
    fn cut(&self, x: i64) -> bool {
        Self::get(&self.cross, x) || Self::get(&self.cross_other, x)
    }
    /// The line's first and last pixel through `x0`, by walking it pixel by pixel.
    fn ends(&self, x0: i64) -> (i64, i64) {
        let (mut l, mut r) = (x0, x0);
        while Self::get(&self.line, l - 1) && !self.cut(l) {
            l -= 1;
        }
        while Self::get(&self.line, r + 1) && !self.cut(r + 1) {
            r += 1;
        }
        (l, r)
    }
    /// The same ends found as the shader finds them: two pixels a fetch, the search texture's
    /// overshoot at the end.
    fn searched_ends(&self, x0: i64) -> (i64, i64) {
        let stop = |(c, l): (u32, u32)| c != 0 || l * 1000 <= 26_500;
        let (mut q, mut e) = (x0, (0, 32));
        while !stop(e) {
            e = self.fetch(q, q - 1);
            q -= 2;
        }
        let left = q + 2 + 1 - search_overshoot(false, e.0, e.1).unwrap() as i64;
        let (mut a, mut e) = (x0 + 1, (0, 32));
        while !stop(e) {
            e = self.fetch(a, a + 1);
            a += 2;
        }
        let right = a - 2 - 1 + search_overshoot(true, e.0, e.1).unwrap() as i64;
        (left, right)
    }
}

#[test]
fn the_search_texture_finds_the_ends_a_pixel_walk_finds() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut checked = 0;
    for density in [5, 20, 50] {
        for _ in 0..200 {
            let w = 48;
            let mut row = |p| (0..w).map(|_| rng.bit(p)).collect::<Vec<_>>();
            let line = row(85);
            let e = Edges { line, line_other: row(50), cross: row(density), cross_other: row(density) };
            for x0 in 0..w as i64 {
                if e.line[x0 as usize] {
                    assert_eq!(e.searched_ends(x0), e.ends(x0), "pixel {x0}");
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 20_000);
}

#[test]
fn the_search_texture_stores_the_overshoot_by_half() {
    let t = search_texture();
    let (w, h) = SEARCH_SIZE;
    assert_eq!(t.len(), w * h);
    // Toward -x: both line edges, no crossing: the line goes on through the far pixel (2).
    assert_eq!(t[28 * w], 255);
    // Toward +x, a crossing edge before the near pixel: the line ended at the pixel before (0).
    assert_eq!(t[28 * w + 33 + 21], 0);
    // Toward -x, the same: the near pixel is the last (1).
    assert_eq!(t[28 * w + 21], 128);
}
