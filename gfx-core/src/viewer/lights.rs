//! `--scene lights`: the house at dusk, with a street lamp (a spot), a lantern (a point light)
//! inside the house shining out of its door, and a field of 256 small point lights on the
//! ground, under a low sun.

use glam::{Mat4, Quat, Vec3};

use super::{textured_material, TEXTURE_SIZE};
use crate::texgen::TextureSet;
use crate::{primitives, Camera, Falloff, Material, MaterialId, PointLight, Scene, SpotLight, Sun};

/// The house's centre on the ground, and its outer size.
const HOUSE: Vec3 = Vec3::new(-3.0, 0.0, -2.0);
const HOUSE_SIZE: Vec3 = Vec3::new(4.0, 2.5, 3.0);
/// Wall thickness, door width and height.
const WALL: f32 = 0.2;
const DOOR: (f32, f32) = (1.0, 2.0);
/// Lights in the field: a square of this many per side.
const FIELD_SIDE: usize = 16;

/// The scene.
pub fn lights(aspect: f32) -> Scene {
    lights_with(aspect, FIELD_SIDE * FIELD_SIDE + 2)
}

/// The scene with `n` lights in all: the street lamp, then the lantern, then a field of `n - 2`
/// (spaced as the default's, so the field grows with `n`). For the benchmark's light sweep.
pub fn lights_with(aspect: f32, n: usize) -> Scene {
    let eye = Vec3::new(4.0, 2.4, 6.5);
    let mut s = Scene::new(Camera::looking_at(eye, Vec3::new(-1.5, 0.9, -1.2), 60f32.to_radians(), aspect, 0.1, 100.0));
    let pave = textured_material(&mut s, TextureSet::Pavement, TEXTURE_SIZE);
    let ground = s.add_mesh(primitives::plane(40.0, 40.0, 1, 10.0));
    s.add_draw(ground, pave, Mat4::IDENTITY);
    add_street_lamp(&mut s, Vec3::new(0.6, 0.0, 1.4));
    add_house(&mut s, n >= 2);
    add_field(&mut s, n.saturating_sub(2));
    s.sun = Some(Sun::from_angles(3f32.to_radians(), 323f32.to_radians(), Vec3::new(1.0, 0.55, 0.3), 1.2));
    s.ambient = Vec3::new(0.02, 0.025, 0.045);
    s
}

/// Hollow brick walls with a door in the front (+Z) wall, the showcase's gabled roof, and a
/// lantern inside (when `lantern`).
fn add_house(s: &mut Scene, lantern: bool) {
    let bricks = textured_material(s, TextureSet::Bricks, TEXTURE_SIZE);
    let roof = textured_material(s, TextureSet::RoofTiles, TEXTURE_SIZE);
    let cube = s.add_mesh(primitives::cube(1.0));
    let h = HOUSE_SIZE;
    let wall = |s: &mut Scene, centre: Vec3, size: Vec3| {
        s.add_draw(cube, bricks, trs(HOUSE + centre, Quat::IDENTITY, size));
    };
    let (hx, hz) = (h.x / 2.0, h.z / 2.0);
    wall(s, Vec3::new(0.0, h.y / 2.0, -hz + WALL / 2.0), Vec3::new(h.x, h.y, WALL));
    for side in [-1.0f32, 1.0] {
        wall(s, Vec3::new(side * (hx - WALL / 2.0), h.y / 2.0, 0.0), Vec3::new(WALL, h.y, h.z));
        // The front wall either side of the door.
        let width = hx - DOOR.0 / 2.0;
        wall(
            s,
            Vec3::new(side * (DOOR.0 / 2.0 + width / 2.0), h.y / 2.0, hz - WALL / 2.0),
            Vec3::new(width, h.y, WALL),
        );
    }
    wall(s, Vec3::new(0.0, (DOOR.1 + h.y) / 2.0, hz - WALL / 2.0), Vec3::new(DOOR.0, h.y - DOOR.1, WALL));
    for side in [-1.0f32, 1.0] {
        let rot = Quat::from_rotation_x(side * 0.62);
        let centre = HOUSE + Vec3::new(0.0, h.y + 0.55, side * 0.8);
        s.add_draw(cube, roof, trs(centre, rot, Vec3::new(h.x + 0.4, 0.12, 2.1)));
    }
    if !lantern {
        return;
    }
    let lantern = emissive(s, "lantern", Vec3::new(4.0, 2.6, 1.2));
    let glass = s.add_mesh(primitives::uv_sphere(0.08, 16, 8));
    let at = HOUSE + Vec3::new(0.3, 1.1, -0.4);
    s.add_draw(glass, lantern, Mat4::from_translation(at));
    s.point_lights.push(PointLight {
        falloff: Falloff::InverseSquare,
        shadows: true,
        ..PointLight::smooth(at, Vec3::new(1.0, 0.68, 0.35), 4.0, 8.0)
    });
}

/// A pole with a lamp head, lit by a spot shining down.
fn add_street_lamp(s: &mut Scene, foot: Vec3) {
    let steel = s.add_material(Material {
        name: "lamp-pole".into(),
        albedo: Vec3::splat(0.25),
        roughness: 0.45,
        metallic: 1.0,
        ..Material::default()
    });
    let pole = s.add_mesh(primitives::cylinder(0.05, 3.2, 16));
    s.add_draw(pole, steel, Mat4::from_translation(foot + Vec3::Y * 1.6));
    let head = s.add_mesh(primitives::cube(1.0));
    let bulb = emissive(s, "lamp-bulb", Vec3::new(6.0, 4.6, 3.0));
    // An arm carries the head clear of the pole, so the pole does not shadow its own lamp.
    let arm = Vec3::new(0.5, 0.0, 0.0);
    s.add_draw(head, steel, trs(foot + arm * 0.5 + Vec3::Y * 3.2, Quat::IDENTITY, Vec3::new(0.55, 0.05, 0.05)));
    s.add_draw(head, steel, trs(foot + arm + Vec3::Y * 3.25, Quat::IDENTITY, Vec3::new(0.35, 0.08, 0.35)));
    s.add_draw(head, bulb, trs(foot + arm + Vec3::Y * 3.19, Quat::IDENTITY, Vec3::new(0.22, 0.04, 0.22)));
    s.spot_lights.push(SpotLight {
        position: foot + Vec3::new(0.5, 3.13, 0.0),
        direction: Vec3::NEG_Y,
        color: Vec3::new(1.0, 0.8, 0.55),
        intensity: 25.0,
        range: 10.0,
        inner_cone: 0.35,
        outer_cone: 0.7,
        shadows: true,
    });
}

/// `n` small coloured lights a few centimetres above the ground, each with a glowing bead, in
/// a square (the default's 16 × 16 for 256).
fn add_field(s: &mut Scene, n: usize) {
    let colours =
        [Vec3::new(1.0, 0.3, 0.2), Vec3::new(0.3, 1.0, 0.4), Vec3::new(0.3, 0.5, 1.0), Vec3::new(1.0, 0.8, 0.3)];
    let beads: Vec<MaterialId> =
        colours.iter().enumerate().map(|(i, &c)| emissive(s, &format!("field-{i}"), c * 3.0)).collect();
    let bead = s.add_mesh(primitives::uv_sphere(0.03, 8, 4));
    let side = (n as f32).sqrt().ceil().max(1.0) as usize;
    for i in 0..n {
        let (row, col) = (i / side, i % side);
        let p = Vec3::new(1.6 + col as f32 * 0.38, 0.06, -5.6 + row as f32 * 0.38);
        let c = (row + col) % colours.len();
        s.add_draw(bead, beads[c], Mat4::from_translation(p));
        s.point_lights.push(PointLight {
            falloff: Falloff::InverseSquare,
            ..PointLight::smooth(p + Vec3::Y * 0.04, colours[c], 0.12, 0.8)
        });
    }
}

fn emissive(s: &mut Scene, name: &str, emissive: Vec3) -> MaterialId {
    s.add_material(Material {
        name: name.to_string(),
        albedo: Vec3::splat(0.05),
        roughness: 0.5,
        emissive,
        ..Material::default()
    })
}

fn trs(t: Vec3, r: Quat, s: Vec3) -> Mat4 {
    Mat4::from_scale_rotation_translation(s, r, t)
}
