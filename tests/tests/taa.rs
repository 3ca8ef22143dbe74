//! TAA reprojects each pixel from the nearest depth of its 3×3 neighbourhood (Karis 2014), so
//! that an edge's history follows the foreground. The resolve reads the nine depths with four
//! `textureGather`s; this test checks that every one of the nine lands where it should.
//!
//! The scene: far depth everywhere but one near texel `X`. The previous frame's camera is set
//! so that the far depth does not move and the near depth moves off the screen. Frame 1 draws
//! a checkerboard and frame 2 its inverse. A pixel that reprojects through the far depth blends
//! in the history (the old checkerboard, inside the neighbourhood's box, which spans 0..1). A
//! pixel whose 3×3 holds `X` reprojects off the screen, so it has no history and shows frame
//! 2's value. Exactly the 3×3 block around `X` must show frame 2's checkerboard; a gather read
//! as the wrong texel loses a corner or adds a pixel outside the block.

use glam::{Mat4, Vec2, Vec4};
use glfx_effects::post::SceneDepth;
use glfx_effects::taa::{Taa, TaaFrame, TaaSettings};
use glfx_gl::{Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

const N: u32 = 16;
/// The near texel, away from the border.
const X: (u32, u32) = (7, 9);

fn checker(ctx: &Context, inverted: bool) -> Texture2D {
    let bytes: Vec<u8> = (0..N * N)
        .flat_map(|i| {
            let on = (i % N + i / N).is_multiple_of(2) != inverted;
            let v = if on { 255 } else { 0 };
            [v, v, v, 255]
        })
        .collect();
    let t = Texture2D::new(ctx, &TextureDesc::target(N, N, TextureFormat::Rgba8, "taa-checker")).unwrap();
    t.upload_bytes(0, &bytes);
    t
}

#[test]
fn the_nearest_depth_of_each_3x3_steers_the_reprojection() {
    with_gl(|ctx| {
        let texels: Vec<f32> = (0..N * N).map(|i| if (i % N, i / N) == X { 0.1 } else { 0.9 }).collect();
        let depth = Texture2D::new(ctx, &TextureDesc::target(N, N, TextureFormat::Depth32f, "taa-depth")).unwrap();
        depth.upload_f32(0, &texels);
        // This frame's view-projection is the identity (NDC = world). The previous one shifts
        // x by 2(0.8 - z): nothing at the far depth's NDC z = 0.8, 3.2 (off the screen) at the
        // near one's z = -0.8.
        let previous = Mat4::from_cols(Vec4::X, Vec4::Y, Vec4::new(-2.0, 0.0, 1.0, 0.0), Vec4::new(1.6, 0.0, 0.0, 1.0));
        let settings = TaaSettings { catmull_rom: false, ..TaaSettings::HIGH };
        let mut taa = Taa::new(ctx, (N, N), settings).unwrap();
        let out = Framebuffer::color_target(ctx, N, N, TextureFormat::Rgba8, "taa-out").unwrap();
        let frame = |view_projection| TaaFrame {
            depth: SceneDepth::standard(&depth),
            motion: None,
            view_projection,
            jitter: Vec2::ZERO,
            gamma: None,
        };
        taa.apply(&checker(ctx, true), &frame(previous), &out).unwrap();
        let current = checker(ctx, false);
        taa.apply(&current, &frame(Mat4::IDENTITY), &out).unwrap();
        ctx.assert_no_gl_errors();
        let got = out.read_rgba8(0);
        let mut wrong = Vec::new();
        for y in 0..N {
            for x in 0..N {
                let in_block = x.abs_diff(X.0) <= 1 && y.abs_diff(X.1) <= 1;
                let now = if (x + y).is_multiple_of(2) { 255u8 } else { 0 };
                let v = got[((y * N + x) * 4) as usize];
                // Without history the pixel is frame 2's exactly; with it, far from it (the
                // history's weight is 0.9 or more at high, the box clips it by under 0.1).
                let shows_now = v.abs_diff(now) <= 1;
                let shows_history = v.abs_diff(now) > 64;
                if (in_block && !shows_now) || (!in_block && !shows_history) {
                    wrong.push((x, y, v));
                }
            }
        }
        assert!(wrong.is_empty(), "pixels (x, y, value) reprojected through the wrong depth: {wrong:?}");
    });
}
