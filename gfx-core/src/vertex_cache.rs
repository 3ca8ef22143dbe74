//! Triangle and vertex order for the post-transform vertex cache.
//!
//! A GPU (and Mesa's llvmpipe) shades an indexed vertex once per cache residency, so the order
//! of a mesh's triangles decides how often each vertex is shaded. Scanned meshes come in
//! whatever order the scanner's tools left: the Stanford dragon's 48k triangles shade 1.79
//! vertices each under llvmpipe's cache. [`optimize`] reorders the triangles with Tom Forsyth's
//! linear-speed algorithm ("Linear-Speed Vertex Cache Optimisation", 2006: greedily emit the
//! triangle whose vertices score highest, a vertex scoring by its position in a modelled LRU
//! cache and by how few triangles still need it), then renumbers the vertices in first-use
//! order so that fetches walk memory forwards. The triangles, their winding and every vertex
//! are unchanged; only the order is.
//!
//! [`llvmpipe_shaded`] models llvmpipe's draw module (Mesa `draw_pt_vsplit.c`): the index
//! list is cut into segments of 1,023 indices, each starting with an empty 256-entry cache
//! indexed by `index % 256`. [`lru_shaded`] is the textbook LRU cache. Both count vertex-shader
//! runs; divided by the triangle count they are the ACMR (average cache miss ratio).

/// Forsyth's LRU cache size for the scores.
const CACHE_SIZE: usize = 32;

/// The score of a vertex at `position` in the LRU cache (`None`: not in it) with `remaining`
/// triangles still to emit (Forsyth's constants: the last triangle's 3 vertices 0.75, then
/// decaying with power 1.5; a valence boost of 2 / sqrt(remaining)).
fn vertex_score(position: Option<usize>, remaining: u32) -> f32 {
    if remaining == 0 {
        return -1.0;
    }
    let cache = match position {
        Some(p) if p < 3 => 0.75,
        Some(p) => (1.0 - (p - 3) as f32 / (CACHE_SIZE - 3) as f32).powf(1.5),
        None => 0.0,
    };
    cache + 2.0 / (remaining as f32).sqrt()
}

/// Per-vertex adjacency: the triangles using each vertex (compressed rows).
struct Adjacency {
    start: Vec<usize>,
    triangles: Vec<u32>,
    remaining: Vec<u32>,
}

fn adjacency(indices: &[u32], vertex_count: usize) -> Adjacency {
    let mut count = vec![0u32; vertex_count];
    for &v in indices {
        count[v as usize] += 1;
    }
    let mut start = vec![0usize; vertex_count + 1];
    for v in 0..vertex_count {
        start[v + 1] = start[v] + count[v] as usize;
    }
    let mut fill = start.clone();
    let mut triangles = vec![0u32; indices.len()];
    for (t, tri) in indices.chunks_exact(3).enumerate() {
        for &v in tri {
            triangles[fill[v as usize]] = t as u32;
            fill[v as usize] += 1;
        }
    }
    Adjacency { start, triangles, remaining: count }
}

/// The triangles of `indices` (a triangle list over `vertex_count` vertices) in Forsyth's
/// order: the same triangles, each with its own vertex order (so its winding) kept.
pub fn optimize_triangles(indices: &[u32], vertex_count: usize) -> Vec<u32> {
    let tri_count = indices.len() / 3;
    let mut adj = adjacency(&indices[..tri_count * 3], vertex_count);
    let mut position: Vec<Option<usize>> = vec![None; vertex_count];
    let mut score: Vec<f32> = (0..vertex_count).map(|v| vertex_score(None, adj.remaining[v])).collect();
    let tri_score = |s: &[f32], t: usize| indices[3 * t..3 * t + 3].iter().map(|&v| s[v as usize]).sum::<f32>();
    let mut emitted = vec![false; tri_count];
    let mut out = Vec::with_capacity(tri_count * 3);
    let mut cache: Vec<u32> = Vec::with_capacity(CACHE_SIZE + 3);
    let mut cursor = 0; // the first triangle not known to be emitted (the fallback's scan)
    let mut next = None;
    for _ in 0..tri_count {
        let t = match next {
            Some(t) => t,
            None => {
                while emitted[cursor] {
                    cursor += 1;
                }
                cursor
            }
        };
        emitted[t] = true;
        let tri = &indices[3 * t..3 * t + 3];
        out.extend_from_slice(tri);
        for &v in tri.iter().rev() {
            let v = v as usize;
            let (s, e) = (adj.start[v], adj.start[v] + adj.remaining[v] as usize);
            if let Some(k) = adj.triangles[s..e].iter().position(|&x| x as usize == t) {
                adj.triangles.swap(s + k, e - 1);
            }
            adj.remaining[v] -= 1;
            cache.retain(|&c| c as usize != v);
            cache.insert(0, v as u32);
        }
        for &dropped in cache.iter().skip(CACHE_SIZE) {
            position[dropped as usize] = None;
            score[dropped as usize] = vertex_score(None, adj.remaining[dropped as usize]);
        }
        cache.truncate(CACHE_SIZE);
        for (p, &v) in cache.iter().enumerate() {
            position[v as usize] = Some(p);
            score[v as usize] = vertex_score(Some(p), adj.remaining[v as usize]);
        }
        // The best triangle still to emit among those the cached vertices use.
        next = None;
        let mut best = f32::NEG_INFINITY;
        for &v in &cache {
            let s = adj.start[v as usize];
            for &c in &adj.triangles[s..s + adj.remaining[v as usize] as usize] {
                let sc = tri_score(&score, c as usize);
                if sc > best {
                    (best, next) = (sc, Some(c as usize));
                }
            }
        }
    }
    out
}

/// `vertices` and `indices` with the triangles in Forsyth's order and the vertices renumbered
/// in first-use order (vertices no triangle uses go last, in their old order).
pub fn optimize<V: Clone>(vertices: &[V], indices: &[u32]) -> (Vec<V>, Vec<u32>) {
    let ordered = optimize_triangles(indices, vertices.len());
    let mut remap = vec![u32::MAX; vertices.len()];
    let mut order: Vec<u32> = Vec::with_capacity(vertices.len());
    for &v in &ordered {
        if remap[v as usize] == u32::MAX {
            remap[v as usize] = order.len() as u32;
            order.push(v);
        }
    }
    for v in 0..vertices.len() as u32 {
        if remap[v as usize] == u32::MAX {
            remap[v as usize] = order.len() as u32;
            order.push(v);
        }
    }
    let new_vertices = order.iter().map(|&v| vertices[v as usize].clone()).collect();
    (new_vertices, ordered.iter().map(|&v| remap[v as usize]).collect())
}

/// Vertex-shader runs of `indices` under llvmpipe's draw module: segments of 1,023 indices,
/// each with an empty 256-entry cache indexed by `index % 256`.
pub fn llvmpipe_shaded(indices: &[u32]) -> usize {
    indices
        .chunks(1023)
        .map(|segment| {
            let mut slots = [u32::MAX; 256];
            segment
                .iter()
                .filter(|&&v| {
                    let slot = &mut slots[v as usize % 256];
                    let miss = *slot != v;
                    *slot = v;
                    miss
                })
                .count()
        })
        .sum()
}

/// Vertex-shader runs of `indices` under an LRU cache of `size` vertices.
pub fn lru_shaded(indices: &[u32], size: usize) -> usize {
    let mut cache: Vec<u32> = Vec::with_capacity(size + 1);
    let mut misses = 0;
    for &v in indices {
        match cache.iter().position(|&c| c == v) {
            Some(p) => {
                cache.remove(p);
            }
            None => misses += 1,
        }
        cache.insert(0, v);
        cache.truncate(size);
    }
    misses
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives;

    /// Each triangle as its vertex values, rotated to start at the smallest (winding kept).
    fn canonical(vertices: &[[i64; 3]], indices: &[u32]) -> Vec<[[i64; 3]; 3]> {
        let mut tris: Vec<[[i64; 3]; 3]> = indices
            .chunks_exact(3)
            .map(|t| {
                let v = [vertices[t[0] as usize], vertices[t[1] as usize], vertices[t[2] as usize]];
                let k = (0..3).min_by_key(|&k| v[k]).unwrap();
                [v[k], v[(k + 1) % 3], v[(k + 2) % 3]]
            })
            .collect();
        tris.sort();
        tris
    }

    fn keys(m: &crate::MeshData) -> Vec<[i64; 3]> {
        m.positions.iter().map(|p| p.to_array().map(|c| (c * 1e5).round() as i64)).collect()
    }

    #[test]
    fn the_same_triangles_in_a_new_order() {
        let m = primitives::uv_sphere(0.5, 24, 12);
        let k = keys(&m);
        let (verts, idx) = optimize(&k, &m.indices);
        assert_eq!(verts.len(), k.len());
        assert_eq!(canonical(&verts, &idx), canonical(&k, &m.indices), "triangles or windings changed");
        assert_ne!(idx, m.indices, "nothing was reordered");
    }

    #[test]
    fn fewer_vertex_shader_runs_on_a_scanned_mesh() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/models/dragon_11k.obj");
        let model = crate::load_obj(std::path::Path::new(path)).unwrap();
        let m = &model.meshes[0].data;
        let tris = m.triangle_count() as f64;
        let (_, idx) = optimize(&m.positions, &m.indices);
        let before = (llvmpipe_shaded(&m.indices) as f64 / tris, lru_shaded(&m.indices, 32) as f64 / tris);
        let after = (llvmpipe_shaded(&idx) as f64 / tris, lru_shaded(&idx, 32) as f64 / tris);
        println!(
            "dragon 11k, shaded per triangle: llvmpipe {:.3} -> {:.3}, LRU-32 {:.3} -> {:.3}",
            before.0, after.0, before.1, after.1
        );
        // Measured: llvmpipe 1.503 -> 0.578, LRU-32 2.115 -> 0.585 (docs/PERFORMANCE.md).
        assert!(after.0 <= 0.65 && after.1 <= 0.75, "{after:?}");
        assert!(before.0 > 1.2, "the committed dragon's own order ({before:?}) is the case this is for");
    }
}
