//! A reverse-Z host (depth cleared to 0, `GL_GREATER`, `glClipControl(.., GL_ZERO_TO_ONE)`) gets
//! the same frame from the chain as a host with GL's default depth: light scattering's sky test
//! and the lens flare's occlusion query look for the sky at 0 when the depth says
//! [`SceneDepth::reversed`]. Without that, the sky reads as near: the sun counts as occluded,
//! and there are no rays and no flare (asserted below, so the test can fail).
//!
//! The two depth textures hold the same scene: a bar at the sun's edge at half depth and sky
//! elsewhere, at the far plane of each convention. The host keeps its reverse-Z clip control set
//! while the chain runs, as a real one would.

use glam::Vec3;
use glfx_core::{Camera, Sun};
use glfx_effects::post::{PostChain, PostInput, PostSettings, SceneDepth};
use glfx_effects::scattering::ScatteringSettings;
use glfx_gl::{gl, Context, Framebuffer, Texture2D, TextureDesc, TextureFormat};
use glfx_tests::with_gl;

const W: u32 = 96;
const H: u32 = 64;

/// A depth texture: `far` everywhere but a vertical bar (columns 44..52) at 0.5.
fn depth(ctx: &Context, far: f32, label: &str) -> Texture2D {
    let texels: Vec<f32> = (0..W * H).map(|i| if (44..52).contains(&(i % W)) { 0.5 } else { far }).collect();
    depth_from(ctx, &texels, label)
}

/// Runs the chain for a few frames (the flare's query result lands frames later) with the sun
/// just beside the bar, and returns the last output.
fn frames(ctx: &Context, color: &Texture2D, depth: SceneDepth, out: &Framebuffer) -> Vec<u8> {
    let camera =
        Camera::looking_at(Vec3::new(0.0, 1.0, 5.0), Vec3::new(0.0, 1.2, 0.0), 1.0, W as f32 / H as f32, 0.1, 100.0);
    let sun = Sun::new(Vec3::new(0.1, -0.05, 1.0).normalize(), Vec3::ONE, 20.0);
    // A wide, bright sun disk, so that the rays show in 8 bits (as in examples/host-sdl).
    let scattering = ScatteringSettings { sun_radius: 0.03, sun_intensity: 0.6, ..ScatteringSettings::HIGH };
    let settings = PostSettings::default().with(scattering);
    let mut post = PostChain::new(ctx, (W, H), settings).unwrap();
    let input = PostInput {
        color,
        depth: Some(depth),
        view_projection: camera.view_projection(),
        jitter: glam::Vec2::ZERO,
        motion: None,
        eye: camera.position,
        sun: Some(sun),
    };
    for _ in 0..4 {
        post.apply(&input, out).unwrap();
        unsafe { gl::Finish() };
    }
    ctx.assert_no_gl_errors();
    out.read_rgba8(0)
}

/// The host's depth setup: reverse-Z (`GL_ZERO_TO_ONE` where the context has clip control,
/// `GL_GREATER`, cleared to 0) or GL's defaults.
fn host_reverse_z(ctx: &Context, on: bool) {
    let (mode, func, clear) =
        if on { (gl::ZERO_TO_ONE, gl::GREATER, 0.0) } else { (gl::NEGATIVE_ONE_TO_ONE, gl::LESS, 1.0) }; // GL 4.5 where present (GlInfo::clip_control)
    unsafe {
        if ctx.info().clip_control {
            gl::ClipControl(gl::LOWER_LEFT, mode); // GL 4.5 where present (GlInfo::clip_control)
        }
        gl::DepthFunc(func);
        gl::ClearDepth(clear);
    }
}

#[test]
fn reversed_depth_gives_the_standard_frame() {
    with_gl(|ctx| {
        let color = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba16f, "hdr")).unwrap();
        let sky = Framebuffer::new(ctx, vec![color], None, "hdr-fb").unwrap();
        sky.clear([0.05, 0.08, 0.12, 1.0]);
        let out = Framebuffer::color_target(ctx, W, H, TextureFormat::Rgba8, "out").unwrap();
        let standard_depth = depth(ctx, 1.0, "standard-depth");
        let reversed_depth = depth(ctx, 0.0, "reversed-depth");
        let standard = frames(ctx, sky.color(0), SceneDepth::standard(&standard_depth), &out);

        // The host's reverse-Z setup stays current around the chain's calls.
        host_reverse_z(ctx, true);
        let reversed = frames(ctx, sky.color(0), SceneDepth::reversed(&reversed_depth), &out);
        let misread = frames(ctx, sky.color(0), SceneDepth::standard(&reversed_depth), &out);
        host_reverse_z(ctx, false);

        let differ = |a: &[u8], b: &[u8]| a.iter().zip(b).filter(|(x, y)| x != y).count();
        let sum = |a: &[u8]| a.iter().map(|&v| v as u64).sum::<u64>();
        assert_eq!(differ(&standard, &reversed), 0, "the reversed depth's frame differs from the standard one");
        // The sky, the rays and the flare make the frame brighter than the bare sky; reading
        // reverse-Z as standard loses them.
        let lost = differ(&standard, &misread);
        assert!(lost > (W * H) as usize / 20, "reverse-Z read as standard changed only {lost} values");
        assert!(sum(&misread) < sum(&standard), "misread frame is not darker: no rays or flare were lost");
        println!("reverse-Z: 0 values differ; read as standard, {lost} of {} differ", standard.len());
    });
}

/// A depth texture of `W`×`H` from `texels` (one float a texel).
fn depth_from(ctx: &Context, texels: &[f32], label: &str) -> Texture2D {
    let t = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Depth32f, label)).unwrap();
    t.bind(0);
    unsafe {
        gl::PixelStorei(gl::UNPACK_ALIGNMENT, 4);
        gl::TexSubImage2D(
            gl::TEXTURE_2D,
            0,
            0,
            0,
            W as i32,
            H as i32,
            gl::DEPTH_COMPONENT,
            gl::FLOAT,
            texels.as_ptr().cast(),
        );
        gl::BindTexture(gl::TEXTURE_2D, 0);
    }
    t
}

/// Six frames of TAA alone with the camera sliding right: each reprojects the previous one
/// through the depth, so a misread depth moves the history to the wrong place.
fn taa_frames(ctx: &Context, color: &Texture2D, depth: &Texture2D, reversed: bool, read_as_reversed: bool) -> Vec<u8> {
    use glfx_effects::post::PostFeatures;
    use glfx_effects::taa::Taa;
    let out = Framebuffer::color_target(ctx, W, H, TextureFormat::Rgba8, "taa-out").unwrap();
    let settings = PostSettings { features: PostFeatures::NONE.with::<Taa>(), ..PostSettings::default() };
    let mut post = PostChain::new(ctx, (W, H), settings).unwrap();
    // Reverse-Z with a finite far plane: z' = (1 - z) / 2 of GL's NDC z (near 1, far 0).
    let flip = glam::Mat4::from_cols(
        glam::Vec4::X,
        glam::Vec4::Y,
        glam::Vec4::new(0.0, 0.0, -0.5, 0.0),
        glam::Vec4::new(0.0, 0.0, 0.5, 1.0),
    );
    for k in 0..6 {
        let camera = Camera::looking_at(
            Vec3::new(0.05 * k as f32, 1.0, 5.0),
            Vec3::new(0.05 * k as f32, 1.0, 0.0),
            1.0,
            W as f32 / H as f32,
            0.1,
            100.0,
        );
        let vp = if reversed { flip * camera.view_projection() } else { camera.view_projection() };
        let texture = depth;
        let depth = if read_as_reversed { SceneDepth::reversed(texture) } else { SceneDepth::standard(texture) };
        let input =
            PostInput { depth: Some(depth), jitter: post.jitter(k), ..PostInput::new(color, vp, camera.position) };
        post.apply(&input, &out).unwrap();
    }
    ctx.assert_no_gl_errors();
    out.read_rgba8(0)
}

#[test]
fn taa_reprojects_reversed_depth_as_the_standard_one() {
    with_gl(|ctx| {
        // Stripes, so a history moved to the wrong place shows.
        let px: Vec<f32> = (0..W * H)
            .flat_map(|i| if (i % W / 3).is_multiple_of(2) { [0.9, 0.8, 0.7, 1.0] } else { [0.05, 0.1, 0.2, 1.0] })
            .collect();
        let color = Texture2D::new(ctx, &TextureDesc::target(W, H, TextureFormat::Rgba32f, "stripes")).unwrap();
        color.upload_f32(0, &px);
        // Standard depth of a wall 1.5 m away on the left half and 20 m on the right; the reversed
        // texture holds the same points under the flipped projection: 1 - d.
        let standard: Vec<f32> = (0..W * H)
            .map(|i| {
                let z = if i % W < W / 2 { 1.5f32 } else { 20.0 };
                let (n, f) = (0.1f32, 100.0f32);
                let ndc = ((f + n) * -z + 2.0 * f * n) / ((n - f) * z); // (A z + B) / -z for z = -dist
                0.5 * ndc + 0.5
            })
            .collect();
        let reversed: Vec<f32> = standard.iter().map(|d| 1.0 - d).collect();
        let (sd, rd) = (depth_from(ctx, &standard, "taa-std"), depth_from(ctx, &reversed, "taa-rev"));
        let a = taa_frames(ctx, &color, &sd, false, false);
        host_reverse_z(ctx, true);
        let b = taa_frames(ctx, &color, &rd, true, true);
        let misread = taa_frames(ctx, &color, &rd, true, false);
        host_reverse_z(ctx, false);
        let differ = |x: &[u8], y: &[u8], tol: u8| x.iter().zip(y).filter(|(p, q)| p.abs_diff(**q) > tol).count();
        assert_eq!(differ(&a, &b, 1), 0, "TAA from reversed depth differs from the standard frame");
        let lost = differ(&a, &misread, 2);
        assert!(lost > (W * H) as usize / 50, "reversed depth read as standard changed only {lost} values");
        println!(
            "TAA reverse-Z: {} values differ by one code; read as standard, {lost} differ by > 2",
            differ(&a, &b, 0)
        );
    });
}
