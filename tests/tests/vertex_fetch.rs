//! No scene pass reads per-object data from a buffer at a per-vertex index.
//!
//! A vertex shader that indexes an SSBO, a uniform block or a uniform array with a per-vertex
//! value (such as an object index from an attribute) makes llvmpipe emit a gather for every
//! lane, because it cannot see that the value is the same across the draw; on AMD Zen that
//! doubled the lit pass (docs/PERFORMANCE.md). The object's matrices are per-instance vertex
//! attributes instead (`common/object.glsl`). This test builds every geometry pass (the lit
//! pass with and without shadows, cascades, normal maps and point lights; the shadow depth
//! pass; the debug views), takes every live program of the context that reads a vertex
//! attribute, and checks it through the program interface (GL 4.3): it may have no shader
//! storage block and no uniform block, and its vertex stage may reference no array uniform and
//! no sampler. Uniforms the vertex stage does reference are plain values, one for every lane.
//! Exact: it reads what the linker reports, not the source text.

use glam::{Mat4, Vec3};
use glfx_core::{primitives, Camera, Material, PointLight, Scene, Sun, TextureDesc as SceneTexture, TextureSource};
use glfx_effects::debug::{TbnLines, VertexAttribute, VertexView};
use glfx_effects::hdr::{HdrFormat, HdrTarget};
use glfx_effects::pbr::{Frame, Pbr, PbrSettings};
use glfx_effects::scene::GpuScene;
use glfx_effects::shadow::{ShadowMap, ShadowSettings, ShadowSource};
use glfx_gl::{gl, Shader};
use glfx_tests::with_gl;

fn scene() -> Scene {
    let cam = Camera::looking_at(Vec3::new(2.4, 2.0, 3.2), Vec3::new(0.0, 0.3, 0.0), 1.0, 1.0, 0.1, 50.0);
    let mut s = Scene::new(cam);
    let cube = s.add_mesh(primitives::cube(1.0));
    let ground = s.add_mesh(primitives::plane(8.0, 8.0, 1, 1.0));
    let bumps = s.add_texture(SceneTexture {
        source: TextureSource::Rgba8 { width: 2, height: 2, pixels: [128, 128, 255, 255].repeat(4) },
        srgb: false,
        label: "flat-normals".into(),
    });
    let plain = s.add_material(Material::default());
    let mapped = s.add_material(Material { normal_map: Some(bumps), ..Material::default() });
    s.add_draw(cube, plain, Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)));
    s.add_draw(cube, mapped, Mat4::from_translation(Vec3::new(-1.3, 0.25, 0.8)) * Mat4::from_scale(Vec3::splat(0.5)));
    s.add_draw(ground, plain, Mat4::IDENTITY);
    s.sun = Some(Sun::new(Vec3::new(-0.4, -1.0, -0.6).normalize(), Vec3::ONE, 3.0));
    s.point_lights.push(PointLight {
        position: Vec3::new(1.2, 0.8, 1.2),
        color: Vec3::ONE,
        intensity: 3.0,
        range: 5.0,
        falloff: glfx_core::Falloff::Smooth,
        shadows: false,
    });
    s
}

/// What `program` (its vertex stage, for uniforms) reads from buffer-backed or per-lane-indexable
/// storage.
fn vertex_stage_buffer_reads(program: u32) -> Vec<String> {
    let mut found = Vec::new();
    let resources = |interface: u32| {
        let mut n = 0;
        unsafe { gl::GetProgramInterfaceiv(program, interface, gl::ACTIVE_RESOURCES, &mut n) };
        0..n as u32
    };
    let props = |interface: u32, i: u32, which: &[u32]| -> Vec<i32> {
        let mut out = vec![0; which.len()];
        unsafe {
            gl::GetProgramResourceiv(
                program,
                interface,
                i,
                which.len() as i32,
                which.as_ptr(),
                out.len() as i32,
                std::ptr::null_mut(),
                out.as_mut_ptr(),
            )
        };
        out
    };
    let name = |interface: u32, i: u32| {
        let mut buf = [0u8; 128];
        let mut len = 0;
        unsafe { gl::GetProgramResourceName(program, interface, i, 128, &mut len, buf.as_mut_ptr().cast()) };
        String::from_utf8_lossy(&buf[..len as usize]).into_owned()
    };
    // Blocks anywhere in the program: Mesa 22.3 reports REFERENCED_BY_VERTEX_SHADER = 0 for a
    // storage block that the vertex stage indexes, so the stage flag cannot be trusted here,
    // and no geometry pass needs a block in any stage.
    for (interface, what) in [(gl::SHADER_STORAGE_BLOCK, "storage block"), (gl::UNIFORM_BLOCK, "uniform block")] {
        for i in resources(interface) {
            found.push(format!("{what} {}", name(interface, i)));
        }
    }
    for i in resources(gl::UNIFORM) {
        let p = props(gl::UNIFORM, i, &[gl::REFERENCED_BY_VERTEX_SHADER, gl::ARRAY_SIZE, gl::TYPE, gl::BLOCK_INDEX]);
        let sampler = matches!(
            p[2] as u32,
            gl::SAMPLER_2D
                | gl::SAMPLER_2D_SHADOW
                | gl::SAMPLER_BUFFER
                | gl::INT_SAMPLER_BUFFER
                | gl::UNSIGNED_INT_SAMPLER_BUFFER
        );
        if p[0] != 0 && p[3] == -1 && (p[1] > 1 || sampler) {
            found.push(format!("uniform {} (array size {}, type {:#x})", name(gl::UNIFORM, i), p[1], p[2]));
        }
    }
    found
}

fn reads_vertex_attributes(program: u32) -> bool {
    let mut n = 0;
    unsafe { gl::GetProgramInterfaceiv(program, gl::PROGRAM_INPUT, gl::ACTIVE_RESOURCES, &mut n) };
    n > 0
}

/// Builds every geometry pass once and returns the context's live shaders (taken while the
/// passes that own them are alive; the clones keep the programs).
fn build_geometry_passes(ctx: &glfx_gl::Context) -> Vec<Shader> {
    let s = scene();
    let gpu = GpuScene::new(ctx, &s).unwrap();
    let hdr = HdrTarget::new(ctx, (64, 64), HdrFormat::Rgba16f).unwrap();
    let mut shadows = Vec::new();
    let mut lit = Vec::new();
    for settings in [ShadowSettings::LOW, ShadowSettings::MEDIUM, ShadowSettings::HIGH, ShadowSettings::ULTRA] {
        let mut shadow = ShadowMap::new(ctx, settings).unwrap();
        assert!(shadow.render(&gpu, &s.sun.unwrap(), &s.camera));
        let frame = Frame::new(&s, &s.camera, Some(&shadow as &dyn ShadowSource));
        let mut pbr = Pbr::new(ctx, PbrSettings::HIGH).unwrap();
        pbr.render(&gpu, &frame, hdr.framebuffer()).unwrap();
        lit.push(pbr);
        shadows.push(shadow);
    }
    let frame = Frame::new(&s, &s.camera, None);
    let mut unlit = Pbr::new(ctx, PbrSettings::UNLIT).unwrap();
    unlit.render(&gpu, &frame, hdr.framebuffer()).unwrap();
    let vp = s.camera.view_projection();
    let view = VertexView::new(ctx).unwrap();
    view.draw(&gpu, &vp, VertexAttribute::Normal);
    let lines = TbnLines::new(ctx).unwrap();
    lines.draw(&gpu, &vp, 0.3);
    let live = ctx.shaders().borrow().live();
    live
}

#[test]
fn no_geometry_pass_reads_a_buffer_per_vertex() {
    with_gl(|ctx| {
        let shaders = build_geometry_passes(ctx);
        let geometry: Vec<&Shader> = shaders.iter().filter(|s| reads_vertex_attributes(s.program().id())).collect();
        let names: Vec<&str> = geometry.iter().map(|s| s.name()).collect();
        for pass in ["pbr/pbr.glsl", "shadow/shadow_depth.glsl", "debug/vertex_view.glsl", "debug/tbn_lines.glsl"] {
            assert!(names.contains(&pass), "{pass} was not built (built: {names:?})");
        }
        let lit_variants = names.iter().filter(|n| **n == "pbr/pbr.glsl").count();
        assert!(lit_variants >= 4, "only {lit_variants} lit-pass variants built");
        let mut bad = Vec::new();
        for s in geometry {
            for read in vertex_stage_buffer_reads(s.program().id()) {
                bad.push(format!("{} {:?}: vertex stage reads {read}", s.name(), s.defines()));
            }
        }
        assert!(bad.is_empty(), "per-vertex buffer reads in geometry passes:\n{}", bad.join("\n"));
        println!("{} geometry programs checked ({lit_variants} lit variants)", names.len());
    });
}
