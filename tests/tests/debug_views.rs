//! The debug views draw what they claim: vertex normals as colours, TBN lines in their colours.

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, Scene};
use glfx_gl::{Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

use glfx_effects::debug::{TbnLines, VertexAttribute, VertexView};
use glfx_effects::scene::GpuScene;

fn setup(ctx: &glfx_gl::Context) -> (Scene, GpuScene, Framebuffer) {
    let mut s = Scene::new(Camera::looking_at(Vec3::new(0.0, 3.0, 0.5), Vec3::ZERO, 1.2, 1.0, 0.1, 10.0));
    let plane = s.add_mesh(primitives::plane(2.0, 2.0, 4, 1.0));
    let m = s.add_material(Material::default());
    s.add_draw(plane, m, Mat4::IDENTITY);
    let gpu = GpuScene::new(ctx, &s).unwrap();
    let c = Texture2D::new(ctx, &TextureDesc::target(64, 64, TextureFormat::Rgba32f, "c")).unwrap();
    let d = Texture2D::new(ctx, &TextureDesc::target(64, 64, TextureFormat::Depth24, "d")).unwrap();
    let fb = Framebuffer::new(ctx, vec![c], Some(d), "dbg").unwrap();
    fb.clear([0.0; 4]);
    (s, gpu, fb)
}

#[test]
fn vertex_view_shows_the_plane_frame() {
    with_gl(|ctx| {
        let (s, gpu, fb) = setup(ctx);
        let view = VertexView::new(ctx).unwrap();
        // Plane: N = +Y, T = +X, B = w·cross(N, T) = -Z.
        for (attr, expected) in [
            (VertexAttribute::Normal, [0.5, 1.0, 0.5]),
            (VertexAttribute::Tangent, [1.0, 0.5, 0.5]),
            (VertexAttribute::Bitangent, [0.5, 0.5, 0.0]),
        ] {
            fb.clear([0.0; 4]);
            view.draw(&gpu, &s.camera.view_projection(), attr);
            let px = fb.read_rgba_f32(0);
            let centre = &px[(32 * 64 + 32) * 4..(32 * 64 + 32) * 4 + 3];
            for c in 0..3 {
                assert!((centre[c] - expected[c]).abs() < 1e-3, "{attr:?}: centre {centre:?}, expected {expected:?}");
            }
        }
    });
}

#[test]
fn tbn_lines_draw_red_green_and_blue() {
    with_gl(|ctx| {
        let (s, gpu, fb) = setup(ctx);
        TbnLines::new(ctx).unwrap().draw(&gpu, &s.camera.view_projection(), 0.3);
        let px = fb.read_rgba_f32(0);
        let count = |rgb: [f32; 3]| px.chunks(4).filter(|p| p[0] == rgb[0] && p[1] == rgb[1] && p[2] == rgb[2]).count();
        let (r, g, b) = (count([1.0, 0.0, 0.0]), count([0.0, 1.0, 0.0]), count([0.0, 0.0, 1.0]));
        assert!(r > 20 && g > 20 && b > 5, "tangent {r}, bitangent {g}, normal {b} line pixels");
    });
}
