//! Free-fly camera input: held keys, mouse look, speed.

use glfx_core::Camera;
use sdl2::keyboard::Scancode;

/// Held movement keys and mouse deltas accumulated between ticks.
#[derive(Default)]
pub struct FlyInput {
    /// Movement speed in units per second.
    pub speed: f32,
    mouse: (f32, f32),
}

/// Mouse-look sensitivity in radians per pixel.
const LOOK_RADIANS_PER_PIXEL: f32 = 0.0025;

impl FlyInput {
    pub fn new() -> Self {
        FlyInput { speed: 3.0, mouse: (0.0, 0.0) }
    }

    /// Accumulates relative mouse motion (applied at the next tick).
    pub fn mouse_moved(&mut self, dx: i32, dy: i32) {
        self.mouse.0 += dx as f32;
        self.mouse.1 += dy as f32;
    }

    /// Multiplies the speed (wheel, +/-), within 0.05..200 units/s.
    pub fn scale_speed(&mut self, factor: f32) {
        self.speed = (self.speed * factor).clamp(0.05, 200.0);
    }

    /// One fixed tick of `dt` seconds: W/A/S/D move, Space up, Left Shift down, mouse looks.
    pub fn tick(&mut self, keys: &sdl2::keyboard::KeyboardState, camera: &mut Camera, dt: f32) {
        let axis = |pos: Scancode, neg: Scancode| {
            keys.is_scancode_pressed(pos) as i32 as f32 - keys.is_scancode_pressed(neg) as i32 as f32
        };
        let forward = axis(Scancode::W, Scancode::S);
        let right = axis(Scancode::D, Scancode::A);
        let up = axis(Scancode::Space, Scancode::LShift);
        let step = self.speed * dt;
        camera.move_local(forward * step, right * step, up * step);
        let (dx, dy) = std::mem::take(&mut self.mouse);
        if dx != 0.0 || dy != 0.0 {
            camera.rotate(dx * LOOK_RADIANS_PER_PIXEL, -dy * LOOK_RADIANS_PER_PIXEL);
        }
    }
}
