//! Proof that nothing in the workspace uses OpenGL 4.4 or later: no GL 4.4+ function or enum
//! through the `gl` crate, and no GLSL `#version` other than 430 nor GLSL 4.4+ layout
//! qualifiers and built-ins, in any `.rs` or shader file of the workspace crates.
//!
//! The function and enum lists are every name the Khronos `gl.xml` introduces in its 4.4, 4.5
//! and 4.6 features. GLSL checks run on Rust files too, for shader sources embedded in strings.
//! `//` comments are not scanned.
//!
//! One exception, and only on a line that says so with [`OPTIONAL_MARK`]: `glClipControl` and
//! its enums, which the state guard records and resets where the context has them
//! (`GlInfo::clip_control`, GL 4.5 or `ARB_clip_control`), because a host may have changed
//! them; and the tests that play such a host. glfx never needs them on a 4.3 context.

use std::fs;
use std::path::{Path, PathBuf};

/// The workspace folders to scan, relative to the workspace root.
const ROOTS: &[&str] = &["gfx-core", "gfx-gl", "effects", "demo", "tests", "assets"];
/// Shader file extensions (besides `.rs`).
const SHADER_EXTENSIONS: &[&str] = &["glsl", "vert", "frag", "geom", "comp"];

/// Every command first required by the GL 4.4, 4.5 and 4.6 features of the Khronos `gl.xml`, as
/// the `gl` crate names them (without the `gl` prefix).
#[rustfmt::skip]
const FUNCTIONS: &[(&str, &[&str])] = &[
    ("4.4", &[
        "BufferStorage", "ClearTexImage", "ClearTexSubImage", "BindBuffersBase", "BindBuffersRange",
        "BindTextures", "BindSamplers", "BindImageTextures", "BindVertexBuffers",
    ]),
    ("4.5", &[
        "ClipControl", "CreateTransformFeedbacks", "TransformFeedbackBufferBase",
        "TransformFeedbackBufferRange", "GetTransformFeedbackiv", "GetTransformFeedbacki_v",
        "GetTransformFeedbacki64_v", "CreateBuffers", "NamedBufferStorage", "NamedBufferData",
        "NamedBufferSubData", "CopyNamedBufferSubData", "ClearNamedBufferData",
        "ClearNamedBufferSubData", "MapNamedBuffer", "MapNamedBufferRange", "UnmapNamedBuffer",
        "FlushMappedNamedBufferRange", "GetNamedBufferParameteriv", "GetNamedBufferParameteri64v",
        "GetNamedBufferPointerv", "GetNamedBufferSubData", "CreateFramebuffers",
        "NamedFramebufferRenderbuffer", "NamedFramebufferParameteri", "NamedFramebufferTexture",
        "NamedFramebufferTextureLayer", "NamedFramebufferDrawBuffer", "NamedFramebufferDrawBuffers",
        "NamedFramebufferReadBuffer", "InvalidateNamedFramebufferData",
        "InvalidateNamedFramebufferSubData", "ClearNamedFramebufferiv", "ClearNamedFramebufferuiv",
        "ClearNamedFramebufferfv", "ClearNamedFramebufferfi", "BlitNamedFramebuffer",
        "CheckNamedFramebufferStatus", "GetNamedFramebufferParameteriv",
        "GetNamedFramebufferAttachmentParameteriv", "CreateRenderbuffers",
        "NamedRenderbufferStorage", "NamedRenderbufferStorageMultisample",
        "GetNamedRenderbufferParameteriv", "CreateTextures", "TextureBuffer", "TextureBufferRange",
        "TextureStorage1D", "TextureStorage2D", "TextureStorage3D", "TextureStorage2DMultisample",
        "TextureStorage3DMultisample", "TextureSubImage1D", "TextureSubImage2D",
        "TextureSubImage3D", "CompressedTextureSubImage1D", "CompressedTextureSubImage2D",
        "CompressedTextureSubImage3D", "CopyTextureSubImage1D", "CopyTextureSubImage2D",
        "CopyTextureSubImage3D", "TextureParameterf", "TextureParameterfv", "TextureParameteri",
        "TextureParameterIiv", "TextureParameterIuiv", "TextureParameteriv",
        "GenerateTextureMipmap", "BindTextureUnit", "GetTextureImage", "GetCompressedTextureImage",
        "GetTextureLevelParameterfv", "GetTextureLevelParameteriv", "GetTextureParameterfv",
        "GetTextureParameterIiv", "GetTextureParameterIuiv", "GetTextureParameteriv",
        "CreateVertexArrays", "DisableVertexArrayAttrib", "EnableVertexArrayAttrib",
        "VertexArrayElementBuffer", "VertexArrayVertexBuffer", "VertexArrayVertexBuffers",
        "VertexArrayAttribBinding", "VertexArrayAttribFormat", "VertexArrayAttribIFormat",
        "VertexArrayAttribLFormat", "VertexArrayBindingDivisor", "GetVertexArrayiv",
        "GetVertexArrayIndexediv", "GetVertexArrayIndexed64iv", "CreateSamplers",
        "CreateProgramPipelines", "CreateQueries", "GetQueryBufferObjecti64v",
        "GetQueryBufferObjectiv", "GetQueryBufferObjectui64v", "GetQueryBufferObjectuiv",
        "MemoryBarrierByRegion", "GetTextureSubImage", "GetCompressedTextureSubImage",
        "GetGraphicsResetStatus", "GetnCompressedTexImage", "GetnTexImage", "GetnUniformdv",
        "GetnUniformfv", "GetnUniformiv", "GetnUniformuiv", "ReadnPixels", "GetnMapdv", "GetnMapfv",
        "GetnMapiv", "GetnPixelMapfv", "GetnPixelMapuiv", "GetnPixelMapusv", "GetnPolygonStipple",
        "GetnColorTable", "GetnConvolutionFilter", "GetnSeparableFilter", "GetnHistogram",
        "GetnMinmax", "TextureBarrier",
    ]),
    ("4.6", &[
        "SpecializeShader", "MultiDrawArraysIndirectCount", "MultiDrawElementsIndirectCount",
        "PolygonOffsetClamp",
    ]),
];

/// Every enum first required by the GL 4.4, 4.5 and 4.6 features of `gl.xml` (without `GL_`).
#[rustfmt::skip]
const CONSTANTS: &[(&str, &[&str])] = &[
    ("4.4", &[
        "MAX_VERTEX_ATTRIB_STRIDE", "PRIMITIVE_RESTART_FOR_PATCHES_SUPPORTED",
        "TEXTURE_BUFFER_BINDING", "MAP_PERSISTENT_BIT", "MAP_COHERENT_BIT", "DYNAMIC_STORAGE_BIT",
        "CLIENT_STORAGE_BIT", "CLIENT_MAPPED_BUFFER_BARRIER_BIT", "BUFFER_IMMUTABLE_STORAGE",
        "BUFFER_STORAGE_FLAGS", "CLEAR_TEXTURE", "LOCATION_COMPONENT",
        "TRANSFORM_FEEDBACK_BUFFER_INDEX", "TRANSFORM_FEEDBACK_BUFFER_STRIDE", "QUERY_BUFFER",
        "QUERY_BUFFER_BARRIER_BIT", "QUERY_BUFFER_BINDING", "QUERY_RESULT_NO_WAIT",
        "MIRROR_CLAMP_TO_EDGE",
    ]),
    ("4.5", &[
        "CONTEXT_LOST", "NEGATIVE_ONE_TO_ONE", "ZERO_TO_ONE", "CLIP_ORIGIN", "CLIP_DEPTH_MODE",
        "QUERY_WAIT_INVERTED", "QUERY_NO_WAIT_INVERTED", "QUERY_BY_REGION_WAIT_INVERTED",
        "QUERY_BY_REGION_NO_WAIT_INVERTED", "MAX_CULL_DISTANCES",
        "MAX_COMBINED_CLIP_AND_CULL_DISTANCES", "TEXTURE_TARGET", "QUERY_TARGET",
        "GUILTY_CONTEXT_RESET", "INNOCENT_CONTEXT_RESET", "UNKNOWN_CONTEXT_RESET",
        "RESET_NOTIFICATION_STRATEGY", "LOSE_CONTEXT_ON_RESET", "NO_RESET_NOTIFICATION",
        "CONTEXT_FLAG_ROBUST_ACCESS_BIT", "CONTEXT_RELEASE_BEHAVIOR",
        "CONTEXT_RELEASE_BEHAVIOR_FLUSH",
    ]),
    ("4.6", &[
        "SHADER_BINARY_FORMAT_SPIR_V", "SPIR_V_BINARY", "PARAMETER_BUFFER",
        "PARAMETER_BUFFER_BINDING", "CONTEXT_FLAG_NO_ERROR_BIT", "VERTICES_SUBMITTED",
        "PRIMITIVES_SUBMITTED", "VERTEX_SHADER_INVOCATIONS", "TESS_CONTROL_SHADER_PATCHES",
        "TESS_EVALUATION_SHADER_INVOCATIONS", "GEOMETRY_SHADER_PRIMITIVES_EMITTED",
        "FRAGMENT_SHADER_INVOCATIONS", "COMPUTE_SHADER_INVOCATIONS", "CLIPPING_INPUT_PRIMITIVES",
        "CLIPPING_OUTPUT_PRIMITIVES", "POLYGON_OFFSET_CLAMP", "SPIR_V_EXTENSIONS",
        "NUM_SPIR_V_EXTENSIONS", "TEXTURE_MAX_ANISOTROPY", "MAX_TEXTURE_MAX_ANISOTROPY",
        "TRANSFORM_FEEDBACK_OVERFLOW", "TRANSFORM_FEEDBACK_STREAM_OVERFLOW",
    ]),
];

/// Name prefixes of the 4.5 direct-state-access families: `gl::<prefix><Upper>...`.
const DSA_PREFIXES: &[&str] = &[
    "Named",
    "Texture",
    "VertexArray",
    "GetNamed",
    "GetTexture",
    "GetVertexArray",
    "CopyTexture",
    "CompressedTexture",
    "GetCompressedTexture",
    "Getn",
];
/// GL 4.3 core functions that match a [`DSA_PREFIXES`] rule.
const ALLOWED: &[&str] = &["TextureView"];
/// The comment that allows [`OPTIONAL`] names on its line.
const OPTIONAL_MARK: &str = "// GL 4.5 where present (GlInfo::clip_control)";
/// GL 4.5 names used only where the context has them.
const OPTIONAL: &[&str] = &["ClipControl", "CLIP_ORIGIN", "CLIP_DEPTH_MODE", "NEGATIVE_ONE_TO_ONE", "ZERO_TO_ONE"];

/// GLSL built-in functions and variables newer than GLSL 4.30.
#[rustfmt::skip]
const GLSL_BUILTINS: &[(&str, &[&str])] = &[
    ("4.4", &["gl_MaxTransformFeedbackBuffers", "gl_MaxTransformFeedbackInterleavedComponents"]),
    ("4.5", &[
        "gl_CullDistance", "gl_MaxCullDistances", "gl_MaxCombinedClipAndCullDistances",
        "gl_MaxSamples", "gl_HelperInvocation", "textureSamples", "imageSamples", "dFdxFine",
        "dFdyFine", "dFdxCoarse", "dFdyCoarse", "fwidthFine", "fwidthCoarse",
    ]),
    ("4.6", &[
        "gl_BaseVertex", "gl_BaseInstance", "gl_DrawID", "anyInvocation", "allInvocations",
        "allInvocationsEqual",
    ]),
];
/// GLSL 4.4 enhanced-layouts qualifiers (`offset` is 4.2 on `atomic_uint`, 4.4 elsewhere).
const LAYOUT_QUALIFIERS: &[&str] = &["xfb_buffer", "xfb_offset", "xfb_stride", "align", "component"];
/// GLSL `#version` numbers and the GL version that introduced them.
#[rustfmt::skip]
const GLSL_VERSIONS: &[(&str, &str)] = &[
    ("110", "2.0"), ("120", "2.1"), ("130", "3.0"), ("140", "3.1"), ("150", "3.2"), ("330", "3.3"),
    ("400", "4.0"), ("410", "4.1"), ("420", "4.2"), ("440", "4.4"), ("450", "4.5"), ("460", "4.6"),
];

/// One use of something newer than GL 4.3.
#[derive(Debug, PartialEq, Eq)]
struct Violation {
    line: usize,
    name: String,
    version: String,
}

fn violation(line: usize, name: impl Into<String>, version: &str) -> Violation {
    let version = version.to_string();
    Violation { line, name: name.into(), version }
}

fn lookup<'a>(table: &[(&'a str, &[&str])], name: &str) -> Option<&'a str> {
    table.iter().find(|(_, names)| names.contains(&name)).map(|(v, _)| *v)
}

fn is_ident(c: char) -> bool {
    c == '_' || c.is_ascii_alphanumeric()
}

/// The identifiers of `line` with their byte offsets.
fn identifiers(line: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut start = None;
    line.char_indices().chain([(line.len(), ' ')]).filter_map(move |(i, c)| match (start, is_ident(c)) {
        (None, true) => {
            start = Some(i);
            None
        }
        (Some(s), false) => {
            start = None;
            Some((s, &line[s..i]))
        }
        _ => None,
    })
}

/// Uses of `gl::<Name>` that are GL 4.4+; `optional` allows the [`OPTIONAL`] names.
fn scan_rust_line(n: usize, line: &str, optional: bool, out: &mut Vec<Violation>) {
    for (at, name) in identifiers(line) {
        let Some(before) = line[..at].strip_suffix("gl::") else {
            continue;
        };
        if before.ends_with(is_ident) || ALLOWED.contains(&name) || (optional && OPTIONAL.contains(&name)) {
            continue;
        }
        let dsa = DSA_PREFIXES
            .iter()
            .any(|p| name.strip_prefix(p).is_some_and(|rest| rest.starts_with(|c: char| c.is_ascii_uppercase())));
        let version = lookup(FUNCTIONS, name).or_else(|| lookup(CONSTANTS, name));
        if let Some(version) = version.or(dsa.then_some("4.5")) {
            out.push(violation(n, format!("gl::{name}"), version));
        }
    }
}

/// `#version` other than 430, GLSL 4.4+ layout qualifiers and built-ins.
fn scan_glsl_line(n: usize, line: &str, out: &mut Vec<Violation>) {
    for (at, _) in line.match_indices('#') {
        let Some(rest) = line[at + 1..].trim_start().strip_prefix("version") else {
            continue;
        };
        let number: String = rest.trim_start().chars().take_while(char::is_ascii_digit).collect();
        if rest.starts_with(char::is_whitespace) && !number.is_empty() && number != "430" {
            let known = GLSL_VERSIONS.iter().find(|(v, _)| *v == number);
            out.push(violation(n, format!("#version {number}"), known.map_or("?", |(_, gl)| gl)));
        }
    }
    let idents: Vec<(usize, &str)> = identifiers(line).collect();
    for &(at, name) in &idents {
        if let Some(version) = lookup(GLSL_BUILTINS, name) {
            out.push(violation(n, name, version));
        }
        if name != "layout" {
            continue;
        }
        let Some(args) = line[at + name.len()..].trim_start().strip_prefix('(') else {
            continue;
        };
        let args = args.split(')').next().unwrap_or(args);
        for key in args.split(',').map(|q| q.split('=').next().unwrap_or(q).trim()) {
            let offset = key == "offset" && !line.contains("atomic_uint");
            if LAYOUT_QUALIFIERS.contains(&key) || offset {
                out.push(violation(n, format!("layout({key})"), "4.4"));
            }
        }
    }
}

/// All violations in `text`, a `.rs` file if `rust`, else a shader.
fn scan(text: &str, rust: bool) -> Vec<Violation> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let code = line.split("//").next().unwrap_or(line);
        if rust {
            scan_rust_line(i + 1, code, line.contains(OPTIONAL_MARK), &mut out);
        }
        scan_glsl_line(i + 1, code, &mut out);
    }
    out
}

fn report(path: &str, violations: &[Violation]) -> Vec<String> {
    violations.iter().map(|v| format!("{path}:{}: uses {} (GL {})", v.line, v.name, v.version)).collect()
}

fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.is_dir() {
            if name != "target" && !name.starts_with('.') {
                collect(&path, files);
            }
        } else if path.extension().is_some_and(|e| e == "rs" || SHADER_EXTENSIONS.iter().any(|s| e == *s)) {
            files.push(path);
        }
    }
}

#[test]
fn workspace_uses_only_gl43() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root");
    let this_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("gl43_only.rs");
    let this_file = this_file.canonicalize().expect("this test file");
    let mut files = Vec::new();
    for dir in ROOTS {
        collect(&root.join(dir), &mut files);
    }
    files.sort();
    let mut problems = Vec::new();
    let mut scanned = 0;
    for path in &files {
        if path.canonicalize().is_ok_and(|p| p == this_file) {
            continue;
        }
        let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        scanned += 1;
        let rel = path.strip_prefix(root).unwrap_or(path).to_string_lossy().replace('\\', "/");
        problems.extend(report(&rel, &scan(&text, path.extension().is_some_and(|e| e == "rs"))));
    }
    assert!(scanned >= 5, "scanned only {scanned} files under {}: wrong root?", root.display());
    assert!(problems.is_empty(), "GL 4.4+ used (only GL 4.3 core is allowed):\n{}", problems.join("\n"));
}

#[test]
fn scanner_flags_gl44_plus_rust() {
    let src = "let mut b = 0;\n\
               gl::CreateBuffers(1, &mut b);\n\
               gl::NamedBufferData(b, 4, p, gl::STATIC_DRAW); gl::TextureStorage2D(t, 1, f, 4, 4);\n\
               gl::BufferStorage(gl::ARRAY_BUFFER, 4, p, gl::MAP_PERSISTENT_BIT);\n\
               gl::BindTextureUnit(0, t); gl::GetnUniformfv(p, 0, 4, v); gl::ClipControl(gl::LOWER_LEFT, gl::ZERO_TO_ONE);\n\
               if gl::SpecializeShader::is_loaded() { gl::TextureBarrier(); ::gl::VertexArrayAttribBinding(v, 0, 0); }\n\
               let s = \"#version 450 core\";\n";
    let found = report("x.rs", &scan(src, true));
    let expected = [
        "x.rs:2: uses gl::CreateBuffers (GL 4.5)",
        "x.rs:3: uses gl::NamedBufferData (GL 4.5)",
        "x.rs:3: uses gl::TextureStorage2D (GL 4.5)",
        "x.rs:4: uses gl::BufferStorage (GL 4.4)",
        "x.rs:4: uses gl::MAP_PERSISTENT_BIT (GL 4.4)",
        "x.rs:5: uses gl::BindTextureUnit (GL 4.5)",
        "x.rs:5: uses gl::GetnUniformfv (GL 4.5)",
        "x.rs:5: uses gl::ClipControl (GL 4.5)",
        "x.rs:5: uses gl::ZERO_TO_ONE (GL 4.5)",
        "x.rs:6: uses gl::SpecializeShader (GL 4.6)",
        "x.rs:6: uses gl::TextureBarrier (GL 4.5)",
        "x.rs:6: uses gl::VertexArrayAttribBinding (GL 4.5)",
        "x.rs:7: uses #version 450 (GL 4.5)",
    ];
    assert_eq!(found, expected);
}

#[test]
fn scanner_flags_gl44_plus_glsl() {
    let src = "#version 450 core\n\
               layout(std140, binding = 0) uniform U { vec4 a; };\n\
               layout(xfb_buffer = 0, xfb_offset = 16) out vec4 o;\n\
               layout(binding = 0, offset = 4) uniform atomic_uint counter;\n\
               layout(location = 0, component = 1) in float f; layout(std140, align = 16) uniform A { vec4 x; };\n\
               layout(std430, binding = 1) buffer B { layout(offset = 8) vec4 y; };\n\
               void main() { float d = dFdxFine(x) + float(gl_DrawID) + float(textureSamples(s)); }\n\
               #  version   460\n";
    let found = report("a.glsl", &scan(src, false));
    let expected = [
        "a.glsl:1: uses #version 450 (GL 4.5)",
        "a.glsl:3: uses layout(xfb_buffer) (GL 4.4)",
        "a.glsl:3: uses layout(xfb_offset) (GL 4.4)",
        "a.glsl:5: uses layout(component) (GL 4.4)",
        "a.glsl:5: uses layout(align) (GL 4.4)",
        "a.glsl:6: uses layout(offset) (GL 4.4)",
        "a.glsl:7: uses dFdxFine (GL 4.5)",
        "a.glsl:7: uses gl_DrawID (GL 4.6)",
        "a.glsl:7: uses textureSamples (GL 4.5)",
        "a.glsl:8: uses #version 460 (GL 4.6)",
    ];
    assert_eq!(found, expected);
}

#[test]
fn scanner_passes_gl43_code() {
    let rust = "gl::GenBuffers(1, &mut b);\n\
                gl::TextureView(v, gl::TEXTURE_2D, t, gl::RGBA8, 0, 1, 0, 1);\n\
                gl::TexImage2D(gl::TEXTURE_2D, 0, f, 4, 4, 0, gl::RGBA, gl::UNSIGNED_BYTE, p);\n\
                gl::TexParameteri(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, l); gl::TexStorage2D(t, 1, f, 4, 4);\n\
                let s = gl::CreateShader(gl::VERTEX_SHADER); let p = gl::CreateProgram();\n\
                gl::BindVertexArray(vao); gl::VertexAttribBinding(0, 0); gl::BindBufferBase(gl::UNIFORM_BUFFER, 0, b);\n\
                gl::PointParameteri(gl::POINT_SPRITE_COORD_ORIGIN, gl::LOWER_LEFT as i32);\n\
                gl::GetTexImage(gl::TEXTURE_2D, 0, f, t, p); gl::ReadPixels(0, 0, 1, 1, f, t, p);\n\
                // gl::BufferStorage is 4.4, so we use gl::BufferData instead\n\
                mygl::CreateBuffers(); let h = \"#version 430 core\\n\";\n";
    assert_eq!(scan(rust, true), []);
    let glsl = "layout(std430, binding = 1) buffer B { uint x[]; };\n\
                layout(local_size_x = 64, local_size_y = 1) in;\n\
                layout(binding = 2, offset = 4) uniform atomic_uint c;\n\
                layout(location = 0) out vec4 color; // gl_DrawID would need GL 4.6\n\
                int n = textureQueryLevels(s); vec4 t = texelFetchOffset(s, p, 0, ivec2(1)) + dFdx(v);\n\
                float allInvocationsX = gl_ClipDistance[0]; int q = textureSize(s, 0).x;\n";
    assert_eq!(scan(glsl, false), []);
}
