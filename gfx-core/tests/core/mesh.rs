use glfx_core::glam::{Mat4, Vec2, Vec3, Vec4};
use glfx_core::primitives::{cube, cylinder, plane, uv_sphere};
use glfx_core::{MeshData, Vertex};

/// Bound on [`tbn_error`] for every mesh the tests build: a few f32 ulps (1.19e-7) of
/// normalisation and Gram-Schmidt rounding. Measured max 2.4e-7 (the UV sphere's recomputed
/// tangents), see `generated_meshes_have_orthonormal_tbn_and_agree_with_compute_tangents` and
/// `obj::the_committed_models_have_orthonormal_tbn`.
pub const MAX_TBN_ERROR: f32 = 1e-6;

/// Largest TBN error of a mesh: | |N|-1 |, | |T|-1 |, |N·T|, | |B|-1 |, and w must be exactly ±1.
pub fn tbn_error(m: &MeshData) -> f32 {
    assert_eq!(m.normals.len(), m.positions.len());
    assert_eq!(m.tangents.len(), m.positions.len());
    let mut worst = 0f32;
    for (n, t) in m.normals.iter().zip(&m.tangents) {
        assert!(n.is_finite() && t.is_finite(), "non-finite N {n} T {t}");
        assert!(t.w == 1.0 || t.w == -1.0, "w = {}", t.w);
        let tt = t.truncate();
        let b = t.w * n.cross(tt);
        for e in [n.length() - 1.0, tt.length() - 1.0, n.dot(tt), b.length() - 1.0] {
            worst = worst.max(e.abs());
        }
    }
    worst
}

/// Every triangle with area faces the way of its vertex normals (CCW outward).
fn assert_ccw(m: &MeshData) {
    for [a, b, c] in m.triangles() {
        let p = &m.positions;
        let face = (p[b] - p[a]).cross(p[c] - p[a]);
        if face.length() > 1e-9 {
            let n = m.normals[a] + m.normals[b] + m.normals[c];
            assert!(face.dot(n) > 0.0, "triangle {a} {b} {c} winds inward");
        }
    }
}

/// Min dot between the analytic and recomputed tangent directions; w must match.
fn tangent_agreement(m: &MeshData) -> f32 {
    let mut r = m.clone();
    r.compute_tangents();
    let mut min_dot = 1f32;
    for (i, (a, b)) in m.tangents.iter().zip(&r.tangents).enumerate() {
        assert_eq!(a.w, b.w, "vertex {i}: handedness {a} vs {b}");
        min_dot = min_dot.min(a.truncate().dot(b.truncate()));
    }
    min_dot
}

fn generated() -> Vec<(&'static str, MeshData)> {
    vec![
        ("plane", plane(4.0, 2.0, 8, 3.0)),
        ("plane1", plane(1.0, 1.0, 0, 1.0)),
        ("cube", cube(2.0)),
        ("sphere", uv_sphere(1.5, 32, 16)),
        ("sphere_min", uv_sphere(1.0, 3, 2)),
        ("cylinder", cylinder(0.5, 2.0, 24)),
    ]
}

#[test]
fn generated_meshes_have_orthonormal_tbn_and_agree_with_compute_tangents() {
    for (name, m) in generated() {
        m.validate().unwrap();
        assert_ccw(&m);
        let err = tbn_error(&m);
        assert!(err < MAX_TBN_ERROR, "{name}: TBN error {err}");
        let agree = tangent_agreement(&m);
        let mut r = m.clone();
        r.compute_tangents();
        let err2 = tbn_error(&r);
        assert!(err2 < MAX_TBN_ERROR, "{name}: recomputed TBN error {err2}");
        println!(
            "{name}: {} verts, {} tris, TBN err {err:.2e} (recomputed {err2:.2e}), min tangent dot {agree:.6}",
            m.vertex_count(),
            m.triangle_count()
        );
        assert!(agree > 0.98, "{name}: analytic vs computed tangent dot {agree}");
    }
}

#[test]
fn primitive_shapes() {
    let c = cube(2.0);
    assert_eq!((c.vertex_count(), c.triangle_count()), (24, 12));
    assert_eq!(c.aabb().min, Vec3::splat(-1.0));
    let s = uv_sphere(2.0, 16, 8);
    assert!(s.positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-5));
    assert!(s.normals.iter().zip(&s.positions).all(|(n, p)| (*n - *p / 2.0).length() < 1e-5));
    let cy = cylinder(1.0, 4.0, 12);
    assert_eq!(cy.aabb().max.y, 2.0);
    let p = plane(4.0, 2.0, 2, 1.0);
    assert_eq!((p.vertex_count(), p.triangle_count()), (9, 8));
    assert_eq!(p.aabb().max, Vec3::new(2.0, 0.0, 1.0));
    // Smooth normals of the generators' own geometry agree with the analytic ones.
    let mut sm = s.clone();
    sm.compute_smooth_normals();
    // (Poles and the seam have split vertices, so compare interior vertices only.)
    let interior = |i: &usize| s.normals[*i].y.abs() < 0.999 && s.uvs[*i].x > 0.0 && s.uvs[*i].x < 1.0;
    let min = (0..s.vertex_count()).filter(interior).map(|i| sm.normals[i].dot(s.normals[i])).fold(1f32, f32::min);
    assert!(min > 0.995, "sphere smooth normals dot {min}");
}

fn quad(uvs: [Vec2; 4]) -> MeshData {
    MeshData {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
        normals: vec![Vec3::Z; 4],
        uvs: uvs.to_vec(),
        tangents: vec![],
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

#[test]
fn mirrored_uvs_give_negative_handedness() {
    let mut normal = quad([Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)]);
    normal.compute_tangents();
    for t in &normal.tangents {
        assert_eq!(*t, Vec4::new(1.0, 0.0, 0.0, 1.0));
    }
    let mut mirrored = quad([Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0)]);
    mirrored.compute_tangents();
    for (n, t) in mirrored.normals.iter().zip(&mirrored.tangents) {
        assert_eq!(t.w, -1.0);
        assert!((t.truncate() - Vec3::NEG_X).length() < 1e-6, "T along increasing u: {t}");
        let b = t.w * n.cross(t.truncate());
        assert!((b - Vec3::Y).length() < 1e-6, "B along increasing v: {b}");
    }
}

fn assert_finite_unit_frames(m: &MeshData, what: &str) {
    let err = tbn_error(m);
    println!("{what}: TBN error {err:.2e}");
    assert!(err < MAX_TBN_ERROR, "{what}: TBN error {err}");
}

#[test]
fn degenerate_inputs_give_finite_unit_frames() {
    let mut same = quad([Vec2::splat(0.5); 4]);
    same.compute_tangents();
    assert_finite_unit_frames(&same, "all UVs equal");

    let mut no_uv = quad([Vec2::ZERO; 4]);
    no_uv.uvs.clear();
    no_uv.compute_tangents();
    assert_finite_unit_frames(&no_uv, "no UVs");

    let mut collinear = MeshData {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
        uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y],
        indices: vec![0, 1, 2],
        ..Default::default()
    };
    collinear.compute_smooth_normals();
    assert!(collinear.normals.iter().all(|n| *n == Vec3::Y));
    collinear.compute_tangents();
    assert_finite_unit_frames(&collinear, "zero-area triangle");

    let mut zero_n = quad([Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]);
    zero_n.normals = vec![Vec3::ZERO, Vec3::NAN, Vec3::Z, Vec3::ZERO];
    zero_n.compute_tangents();
    assert!(zero_n.tangents.iter().all(|t| t.is_finite() && (t.truncate().length() - 1.0).abs() < MAX_TBN_ERROR));

    let mut dup = quad([Vec2::ZERO, Vec2::ZERO, Vec2::ONE, Vec2::Y]);
    dup.compute_tangents();
    assert_finite_unit_frames(&dup, "duplicate UVs");

    // Normal parallel to the UV tangent.
    let mut par = quad([Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]);
    par.normals = vec![Vec3::X; 4];
    par.compute_tangents();
    assert_finite_unit_frames(&par, "normal along dP/du");
}

#[test]
fn validate_reports_problems() {
    let mut m = cube(1.0);
    assert!(m.validate().is_ok());
    m.indices.push(99);
    let e = m.validate().unwrap_err().to_string();
    assert!(e.contains("triangles"), "{e}");
    m.indices.extend([0, 0]);
    assert!(m.validate().unwrap_err().to_string().contains("99"));
    let mut m = cube(1.0);
    m.uvs.pop();
    assert!(m.validate().unwrap_err().to_string().contains("uvs"));
}

#[test]
fn interleaved_layout() {
    assert_eq!(Vertex::STRIDE, 48);
    assert_eq!(
        (Vertex::OFFSET_POSITION, Vertex::OFFSET_NORMAL, Vertex::OFFSET_UV, Vertex::OFFSET_TANGENT),
        (0, 12, 24, 32)
    );
    let m = cube(2.0);
    let v = m.interleaved();
    assert_eq!(v.len(), 24);
    assert_eq!(v[3].position, m.positions[3].to_array());
    assert_eq!(v[3].tangent, m.tangents[3].to_array());
    let bare = MeshData { positions: vec![Vec3::ONE], ..Default::default() }.interleaved();
    assert_eq!(bare[0].normal, [0.0, 1.0, 0.0]);
}

#[test]
fn transform_keeps_frames_and_winding() {
    let transforms = [
        Mat4::from_scale_rotation_translation(
            Vec3::new(2.0, 0.5, 1.0),
            glfx_core::glam::Quat::from_rotation_y(0.7),
            Vec3::ONE,
        ),
        Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)),
        Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)),
    ];
    for (k, m) in transforms.iter().enumerate() {
        let mut s = uv_sphere(1.0, 16, 8);
        s.transform(m);
        assert_finite_unit_frames(&s, "transformed");
        if k < 2 {
            assert_ccw(&s);
            let agree = tangent_agreement(&s);
            assert!(agree > 0.95, "transform {k}: tangent dot {agree}");
        }
    }
}
