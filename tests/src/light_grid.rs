//! Which punctual lights can reach a point, for the path tracer's next-event estimation: a
//! uniform grid of the lights' bounding spheres ([`Punctual::bounding_sphere`]).
//!
//! A light in no cell of a point is one whose falloff (or cone) is exactly 0 there, so the
//! grid changes no sum: it only spares the tracer from evaluating 256 windowed lights at every
//! path vertex of `--scene lights`. Lights larger than [`WIDE`] cells (and unbounded ones) are
//! evaluated everywhere.

use std::collections::HashMap;

use glam::{IVec3, Vec3};
use glfx_core::punctual::Punctual;

/// Cell edge, in world units.
const CELL: f32 = 1.0;
/// A light whose sphere spans more cells than this per axis is kept in the everywhere list.
const WIDE: f32 = 8.0;

/// The grid.
pub struct LightGrid {
    everywhere: Vec<u32>,
    cells: HashMap<IVec3, Vec<u32>>,
}

impl LightGrid {
    /// The grid of `lights` (indices into that slice).
    pub fn new(lights: &[Punctual]) -> LightGrid {
        let mut grid = LightGrid { everywhere: Vec::new(), cells: HashMap::new() };
        for (i, light) in lights.iter().enumerate() {
            let (centre, radius) = light.bounding_sphere();
            if !(radius.is_finite() && centre.is_finite()) || 2.0 * radius > WIDE * CELL {
                grid.everywhere.push(i as u32);
                continue;
            }
            let (lo, hi) = (cell_of(centre - radius), cell_of(centre + radius));
            for z in lo.z..=hi.z {
                for y in lo.y..=hi.y {
                    for x in lo.x..=hi.x {
                        grid.cells.entry(IVec3::new(x, y, z)).or_default().push(i as u32);
                    }
                }
            }
        }
        grid
    }

    /// The lights that may reach `p`: every one whose sphere overlaps `p`'s cell.
    pub fn near(&self, p: Vec3) -> impl Iterator<Item = u32> + '_ {
        let local = self.cells.get(&cell_of(p)).map_or(&[][..], Vec::as_slice);
        self.everywhere.iter().chain(local).copied()
    }
}

fn cell_of(p: Vec3) -> IVec3 {
    (p / CELL).floor().as_ivec3()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glfx_core::{Falloff, PointLight};

    #[test]
    fn a_light_is_found_wherever_it_reaches_and_nowhere_else_matters() {
        let mut lights: Vec<Punctual> = (0..50)
            .map(|i| {
                let p = Vec3::new(i as f32 * 0.37 - 9.0, (i % 5) as f32 * 0.3, (i % 7) as f32 * -0.6);
                PointLight { falloff: Falloff::InverseSquare, ..PointLight::smooth(p, Vec3::ONE, 1.0, 0.8) }.punctual()
            })
            .collect();
        lights.push(PointLight::smooth(Vec3::ZERO, Vec3::ONE, 1.0, 30.0).punctual());
        let grid = LightGrid::new(&lights);
        let mut rng = crate::ao_reference::Rng::new(5);
        for _ in 0..20_000 {
            let p = Vec3::new(rng.next_f32() * 24.0 - 12.0, rng.next_f32() * 3.0 - 1.0, rng.next_f32() * 6.0 - 5.0);
            let near: Vec<u32> = grid.near(p).collect();
            for (i, l) in lights.iter().enumerate() {
                if l.attenuation(p) > 0.0 {
                    assert!(near.contains(&(i as u32)), "light {i} reaches {p} but is not listed");
                }
            }
        }
        assert_eq!(grid.everywhere, vec![50]);
    }
}
