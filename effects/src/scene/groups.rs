//! How the GPU scene groups and orders its objects: items sorted into draw groups by material
//! features and material, the world bounds of objects and groups, and the groups' front-to-back
//! order for a camera.

use glfx_core::{Aabb, Scene};

use super::draw::DrawGroup;
use super::material::MaterialFeatures;

/// Items by features, material and mesh (one program and one multi-draw per run), and within
/// those in Morton order of their centres, so the objects a view keeps lie in few runs of
/// consecutive commands (`scene/culling.rs`).
/// `item_bounds` are the items' world bounds, by item index.
pub(crate) fn sorted_items(scene: &Scene, item_bounds: &[Aabb]) -> Vec<usize> {
    let bounds = union(item_bounds);
    let mut order: Vec<usize> = (0..scene.items.len()).collect();
    order.sort_by_cached_key(|&i| {
        let it = &scene.items[i];
        let f = MaterialFeatures::of(&scene.materials[it.material.0 as usize]);
        (f.bits(), it.material, it.mesh, glfx_core::aabb::morton_code(&bounds, item_bounds[i].center()))
    });
    order
}

/// The items of `order` as draw groups: runs of consecutive objects sharing a material.
pub(crate) fn group_commands(scene: &Scene, order: &[usize]) -> Vec<DrawGroup> {
    let mut groups: Vec<DrawGroup> = Vec::new();
    for (i, &item) in order.iter().enumerate() {
        let material = scene.items[item].material;
        match groups.last_mut() {
            Some(g) if g.material == material => g.count += 1,
            _ => groups.push(DrawGroup {
                material,
                features: MaterialFeatures::of(&scene.materials[material.0 as usize]),
                first: i,
                count: 1,
            }),
        }
    }
    groups
}

/// The world bounds of each object of `order` (object → scene item), from `meshes`' object-space
/// bounds.
pub(crate) fn object_bounds(scene: &Scene, order: &[usize], meshes: &[Aabb]) -> Vec<Aabb> {
    order
        .iter()
        .map(|&i| {
            let it = &scene.items[i];
            meshes[it.mesh.0 as usize].transformed(&it.transform)
        })
        .collect()
}

/// The box holding every box of `bounds` (empty for none).
pub(crate) fn union(bounds: &[Aabb]) -> Aabb {
    bounds.iter().fold(Aabb::empty(), |acc, b| acc.union(b))
}

/// Each group's bounds: the union of its objects'.
pub(crate) fn group_bounds(groups: &[DrawGroup], objects: &[Aabb]) -> Vec<Aabb> {
    groups.iter().map(|g| union(&objects[g.first..g.first + g.count])).collect()
}

/// Group indices sorted by features, then by the distance from `eye` to the far side of each
/// group's bounding sphere (centre distance + radius): small near objects first, and a large
/// ground, whose nearest point is close but which most objects cover, after them.
pub fn front_to_back(groups: &[DrawGroup], bounds: &[Aabb], eye: glam::Vec3) -> Vec<usize> {
    let key = |i: usize| {
        let b = &bounds[i];
        let far = if b.is_empty() { f32::MAX } else { b.center().distance(eye) + b.half_extent().length() };
        (groups[i].features.bits(), if far.is_finite() { far } else { f32::MAX })
    };
    let mut order: Vec<usize> = (0..groups.len()).collect();
    order.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use glfx_core::{MaterialId, TextureId};

    fn group(features: MaterialFeatures) -> DrawGroup {
        DrawGroup { material: MaterialId(0), features, first: 0, count: 1 }
    }

    #[test]
    fn groups_go_by_features_then_front_to_back_with_the_ground_last() {
        let plain = MaterialFeatures::default();
        let textured = MaterialFeatures::of(&glfx_core::Material {
            albedo_map: Some(TextureId(0)),
            ..glfx_core::Material::default()
        });
        let ball = |z: f32| Aabb::new(Vec3::new(-0.4, 0.0, z - 0.4), Vec3::new(0.4, 0.8, z + 0.4));
        let ground = Aabb::new(Vec3::new(-10.0, 0.0, -10.0), Vec3::new(10.0, 0.0, 10.0));
        let groups = [group(plain), group(plain), group(plain), group(textured), group(plain)];
        let bounds = [ground, ball(-3.0), ball(3.0), ball(4.0), Aabb::empty()];
        let order = front_to_back(&groups, &bounds, Vec3::new(0.0, 4.0, 9.0));
        let plain_first = plain.bits() < textured.bits();
        let expected = if plain_first { vec![2, 1, 0, 4, 3] } else { vec![3, 2, 1, 0, 4] };
        assert_eq!(order, expected, "near ball, far ball, ground, then empty; one run per feature set");
    }
}
