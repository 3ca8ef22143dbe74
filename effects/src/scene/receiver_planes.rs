//! Receiver planes: flat casters that can shadow nothing.
//!
//! A flat mesh ([`MeshData::plane`](glfx_core::MeshData::plane)) occludes only what lies behind
//! its plane as the light sees it. When every other object's bounds lie on one side of the
//! plane and the light is on that side too, the plane shadows nothing, and its own surface,
//! which faces the light, compares lit whether the map holds its depth or the cleared far
//! depth. The depth pass then skips it: on the spheres scene that is the ground, whose two
//! triangles filled every texel of the 2048² map.

use glam::{Mat3, Mat4, Vec3};
use glfx_core::{Aabb, Scene};

/// A mesh's plane `(n, d)` in object space, if it is flat.
pub(crate) type MeshPlane = Option<(Vec3, f32)>;

/// The plane of each mesh of `scene` that is flat and has no levels of detail.
pub(crate) fn mesh_planes(scene: &Scene) -> Vec<MeshPlane> {
    (0..scene.meshes.len())
        .map(|i| {
            let has_levels = scene.lods.iter().any(|l| l.mesh.0 as usize == i);
            if has_levels {
                None
            } else {
                scene.meshes[i].plane()
            }
        })
        .collect()
}

/// Per object (in draw order; `bounds` by object), the unit world normal of its plane pointing
/// to the side every other object lies on, or `None` (not flat, mixed sides, or alone).
/// `planes` are [`mesh_planes`].
pub(crate) fn receiver_planes(
    scene: &Scene,
    order: &[usize],
    bounds: &[Aabb],
    planes: &[MeshPlane],
) -> Vec<Option<Vec3>> {
    // The union of every box but object i's: prefix and suffix unions.
    let mut before = vec![Aabb::empty(); bounds.len() + 1];
    let mut after = vec![Aabb::empty(); bounds.len() + 1];
    for i in 0..bounds.len() {
        before[i + 1] = before[i].union(&bounds[i]);
        let j = bounds.len() - 1 - i;
        after[j] = after[j + 1].union(&bounds[j]);
    }
    let tol = before[bounds.len()].extent().max_element() * 1e-5;
    order
        .iter()
        .enumerate()
        .map(|(object, &item)| {
            let item = &scene.items[item];
            let (n, d) = planes[item.mesh.0 as usize]?;
            let others = before[object].union(&after[object + 1]);
            facing_side(world_plane(&item.transform, n, d)?, &others, tol)
        })
        .collect()
}

/// The plane `n·p = d` moved by `m`: a unit normal and a point on it.
fn world_plane(m: &Mat4, n: Vec3, d: f32) -> Option<(Vec3, Vec3)> {
    let linear = Mat3::from_mat4(*m);
    if linear.determinant() == 0.0 {
        return None;
    }
    let normal = (linear.inverse().transpose() * n).try_normalize()?;
    Some((normal, m.transform_point3(n * d)))
}

/// The plane's normal turned toward `others` when all of them lie on one side (to `tol`).
fn facing_side((n, p): (Vec3, Vec3), others: &Aabb, tol: f32) -> Option<Vec3> {
    if others.is_empty() {
        return None;
    }
    let dist = others.corners().map(|c| n.dot(c - p));
    if dist.iter().all(|&s| s >= -tol) {
        Some(n)
    } else if dist.iter().all(|&s| s <= tol) {
        Some(-n)
    } else {
        None
    }
}

/// Whether a light toward `to_light` sees the plane from the side the other objects are on.
pub(crate) fn skippable(plane: Option<Vec3>, to_light: Vec3) -> bool {
    plane.is_some_and(|n| n.dot(to_light) > 1e-6)
}

/// The unit direction toward the light of an orthographic light's `clip_from_world` (its
/// depth grows away from the light).
pub(crate) fn to_light(clip_from_world: &Mat4) -> Vec3 {
    -clip_from_world.row(2).truncate().normalize_or_zero()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glfx_core::{primitives, Camera, Material, Sun};

    fn scene(sphere_y: f32) -> Scene {
        let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 4.0, 9.0), Vec3::ZERO, 1.0, 1.0, 0.1, 60.0));
        let sphere = s.add_mesh(primitives::uv_sphere(0.4, 16, 8));
        let ground = s.add_mesh(primitives::plane(20.0, 20.0, 1, 1.0));
        let m = s.add_material(Material::default());
        s.add_draw(sphere, m, Mat4::from_translation(Vec3::new(0.0, sphere_y, 0.0)));
        s.add_draw(sphere, m, Mat4::from_translation(Vec3::new(2.0, 0.4, 0.0)));
        s.add_draw(ground, m, Mat4::IDENTITY);
        s
    }

    fn planes(s: &Scene) -> Vec<Option<Vec3>> {
        let order: Vec<usize> = (0..s.items.len()).collect();
        let bounds: Vec<Aabb> =
            s.items.iter().map(|it| s.meshes[it.mesh.0 as usize].aabb().transformed(&it.transform)).collect();
        receiver_planes(s, &order, &bounds, &mesh_planes(s))
    }

    #[test]
    fn a_ground_under_everything_is_a_receiver_plane_for_suns_above_it() {
        let p = planes(&scene(0.4));
        assert_eq!(p[..2], [None, None], "spheres are not flat");
        let n = p[2].expect("everything rests on the ground");
        assert!((n - Vec3::Y).length() < 1e-6);
        let sun = Sun::new(Vec3::new(-0.5, -1.0, -0.3), Vec3::ONE, 3.0);
        assert!(skippable(p[2], -sun.direction.normalize()));
        assert!(!skippable(p[2], Vec3::new(0.0, -1.0, 0.0)), "lit from below it hides everything");
        assert!(!skippable(p[2], Vec3::X), "edge-on");
        // A sphere sunk 1 mm below the ground: the plane may shadow it.
        assert_eq!(planes(&scene(0.399))[2], None);
    }

    #[test]
    fn the_light_direction_comes_from_the_light_matrix() {
        let to = Vec3::new(0.5, 1.0, 0.3).normalize();
        let bounds = Aabb::new(Vec3::splat(-3.0), Vec3::splat(3.0));
        let m = glfx_core::light::fit_directional(-to, &bounds, 2048, true);
        let got = to_light(&m.view_projection);
        assert!((got - to).length() < 1e-5, "{got}");
    }
}
