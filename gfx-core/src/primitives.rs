//! Procedural meshes with outward normals, UVs and analytic tangents.
//!
//! Every generator returns CCW front faces, unit normals, and tangents along
//! the direction of increasing u with `w = +1` (`B = cross(N, T)` points
//! toward increasing v), so textures are never mirrored. Non-finite or
//! negative sizes are taken as their absolute value (NaN as 1).

use crate::mesh::MeshData;
use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

fn size(x: f32) -> f32 {
    if x.is_finite() {
        x.abs()
    } else {
        1.0
    }
}

/// Appends one vertex.
fn push(m: &mut MeshData, p: Vec3, n: Vec3, uv: Vec2, t: Vec3) {
    m.positions.push(p);
    m.normals.push(n);
    m.uvs.push(uv);
    m.tangents.push(t.extend(1.0));
}

/// A flat grid in the XZ plane at y = 0, centred at the origin, facing +Y.
///
/// `subdivisions` is the number of quads along each side (raised to 1).
/// u runs 0..`uv_scale` along +X and v 0..`uv_scale` along -Z; T = +X.
pub fn plane(size_x: f32, size_z: f32, subdivisions: u32, uv_scale: f32) -> MeshData {
    let (sx, sz) = (size(size_x), size(size_z));
    let uv_scale = if uv_scale.is_finite() { uv_scale } else { 1.0 };
    let cells = subdivisions.clamp(1, 4096);
    let mut m = MeshData::default();
    for r in 0..=cells {
        for c in 0..=cells {
            let (fu, fz) = (c as f32 / cells as f32, r as f32 / cells as f32);
            let p = Vec3::new((fu - 0.5) * sx, 0.0, (fz - 0.5) * sz);
            let uv = Vec2::new(fu, 1.0 - fz) * uv_scale;
            push(&mut m, p, Vec3::Y, uv, Vec3::X);
        }
    }
    let row = cells + 1;
    for r in 0..cells {
        for c in 0..cells {
            let p00 = r * row + c;
            let (p10, p01, p11) = (p00 + 1, p00 + row, p00 + row + 1);
            m.indices.extend_from_slice(&[p00, p01, p11, p00, p11, p10]);
        }
    }
    m
}

/// An axis-aligned cube of edge `size` centred at the origin: 24 vertices,
/// each face with its own normal and UVs 0..1.
pub fn cube(size_: f32) -> MeshData {
    let h = size(size_) * 0.5;
    // (normal, tangent = +u, bitangent = +v), with T × B = N.
    let faces = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    let mut m = MeshData::default();
    for (n, t, b) in faces {
        let base = m.positions.len() as u32;
        for (su, sv) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let p = (n + t * (2.0 * su - 1.0) + b * (2.0 * sv - 1.0)) * h;
            push(&mut m, p, n, Vec2::new(su, sv), t);
        }
        m.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    m
}

/// Unit direction at azimuth `theta` (0 = +Z, increasing toward +X) and
/// polar angle `phi` from +Y.
fn sphere_dir(theta: f32, phi: f32) -> Vec3 {
    Vec3::new(phi.sin() * theta.sin(), phi.cos(), phi.sin() * theta.cos())
}

/// The horizontal tangent of increasing azimuth.
fn azimuth_tangent(theta: f32) -> Vec3 {
    Vec3::new(theta.cos(), 0.0, -theta.sin())
}

/// A UV sphere: u = azimuth / 2π (seam at +Z duplicated), v = 1 at the north
/// pole and 0 at the south pole. `segments` is raised to 3 and `rings` (the
/// number of latitude bands) to 2.
///
/// Each pole has one vertex per segment, at the segment's mid azimuth, so
/// its tangent is the limit of the neighbouring ring tangents (finite, unit).
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> MeshData {
    let r = size(radius);
    let (segs, rings) = (segments.clamp(3, 65536), rings.clamp(2, 65536));
    let mut m = MeshData::default();
    for (phi, v) in [(0.0, 1.0), (PI, 0.0)] {
        for j in 0..segs {
            let u = (j as f32 + 0.5) / segs as f32;
            let n = sphere_dir(u * TAU, phi);
            push(&mut m, n * r, n, Vec2::new(u, v), azimuth_tangent(u * TAU));
        }
    }
    let ring_start = m.positions.len() as u32;
    for i in 1..rings {
        let fv = i as f32 / rings as f32;
        for j in 0..=segs {
            let u = j as f32 / segs as f32;
            let n = sphere_dir(u * TAU, fv * PI);
            push(&mut m, n * r, n, Vec2::new(u, 1.0 - fv), azimuth_tangent(u * TAU));
        }
    }
    let ring = |i: u32, j: u32| ring_start + (i - 1) * (segs + 1) + j;
    for j in 0..segs {
        m.indices.extend_from_slice(&[j, ring(1, j), ring(1, j + 1)]);
        m.indices.extend_from_slice(&[ring(rings - 1, j), segs + j, ring(rings - 1, j + 1)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segs {
            let (a, b, c, d) = (ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1));
            m.indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
    }
    m
}

/// A closed cylinder along Y centred at the origin: a side (u = azimuth / 2π
/// with a duplicated seam at +Z, v = 0 at the bottom to 1 at the top) and two
/// caps with planar UVs (`u = 0.5 + x / 2r`; v toward -Z on top, +Z below, so
/// T = +X and w = +1 on both). `segments` is raised to 3.
pub fn cylinder(radius: f32, height: f32, segments: u32) -> MeshData {
    let (r, hh) = (size(radius), size(height) * 0.5);
    let segs = segments.clamp(3, 65536);
    let mut m = MeshData::default();
    for j in 0..=segs {
        let u = j as f32 / segs as f32;
        let n = sphere_dir(u * TAU, PI * 0.5);
        let t = azimuth_tangent(u * TAU);
        push(&mut m, n * r - Vec3::Y * hh, n, Vec2::new(u, 0.0), t);
        push(&mut m, n * r + Vec3::Y * hh, n, Vec2::new(u, 1.0), t);
    }
    for j in 0..segs {
        let (b0, t0, b1, t1) = (2 * j, 2 * j + 1, 2 * j + 2, 2 * j + 3);
        m.indices.extend_from_slice(&[b0, b1, t1, b0, t1, t0]);
    }
    for top in [true, false] {
        let (y, n, vs) = if top { (hh, Vec3::Y, -1.0) } else { (-hh, Vec3::NEG_Y, 1.0) };
        let centre = m.positions.len() as u32;
        push(&mut m, Vec3::new(0.0, y, 0.0), n, Vec2::splat(0.5), Vec3::X);
        for j in 0..segs {
            let d = sphere_dir(j as f32 / segs as f32 * TAU, PI * 0.5);
            let uv = Vec2::new(0.5 + d.x * 0.5, 0.5 + vs * d.z * 0.5);
            push(&mut m, Vec3::new(d.x * r, y, d.z * r), n, uv, Vec3::X);
        }
        for j in 0..segs {
            let (a, b) = (centre + 1 + j, centre + 1 + (j + 1) % segs);
            let tri = if top { [centre, a, b] } else { [centre, b, a] };
            m.indices.extend_from_slice(&tri);
        }
    }
    m
}
