//! Integration tests of gfx-core (one binary, one module per area).

mod aabb_light;
mod bad_input;
mod brdf;
mod camera;
mod mesh;
mod obj;
mod scene;
mod util;
