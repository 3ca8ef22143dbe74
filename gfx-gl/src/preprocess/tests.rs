use super::*;

fn fs(files: &[(&str, &str)]) -> HashMap<String, String> {
    files.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
}

fn run(files: &[(&str, &str)], root: &str) -> Result<Preprocessed, PreprocessError> {
    preprocess(root, &fs(files), &[])
}

fn stages(p: &Preprocessed) -> Vec<Stage> {
    p.stages.iter().map(|s| s.stage).collect()
}

fn syntax_at(err: PreprocessError) -> (String, u32) {
    match err {
        PreprocessError::Syntax { file, line, .. } => (file, line),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

/// Numbers the output lines the way a GLSL 4.30 driver (Mesa) does: `#line N S` makes the
/// next line line `N` of source string `S`. Returns `(source string, line, text)`.
fn driver_lines(source: &str) -> Vec<(u32, u32, &str)> {
    let (mut src, mut line) = (0, 1);
    let mut out = Vec::new();
    for text in source.lines() {
        if let Some(rest) = text.strip_prefix("#line ") {
            let mut it = rest.split(' ').map(|n| n.parse::<u32>().unwrap());
            line = it.next().unwrap();
            src = it.next().unwrap();
            continue;
        }
        out.push((src, line, text));
        line += 1;
    }
    out
}

/// Where the driver would report the first output line equal to `needle`.
fn driver_location(stage: &StageSource, needle: &str) -> (u32, u32) {
    let (src, line, _) = *driver_lines(&stage.source)
        .iter()
        .find(|(_, _, t)| *t == needle)
        .unwrap_or_else(|| panic!("{needle:?} not in\n{}", stage.source));
    // Decode the file index carried by the line number.
    if line >= LINE_STRIDE {
        (line / LINE_STRIDE, line % LINE_STRIDE)
    } else {
        (src, line)
    }
}

#[test]
fn file_is_read_from_the_line_number_when_the_driver_says_source_0() {
    // Mesa reports "0:LINE" for most errors whatever `#line N S` said.
    let p = run(&[("a.glsl", BASIC)], "a.glsl").unwrap();
    let fs = p.stage(Stage::Fragment).unwrap();
    assert_eq!(fs.map_location(0, 100_005), ("a.glsl".to_string(), 5));
    assert_eq!(fs.map_log("0:100005(18): error: `nope' undeclared"), "a.glsl:5: error: `nope' undeclared");
}

/// Every output line maps back to the identical line of the file it came from.
fn assert_mapping_exact(p: &Preprocessed, files: &HashMap<String, String>) {
    for stage in &p.stages {
        let header: Vec<&str> = stage.source.lines().take_while(|l| !l.starts_with("#line")).collect();
        for (src, line, text) in driver_lines(&stage.source) {
            let (file, line) = stage.map_location(src, line);
            let original = if file == HEADER_FILE {
                header[line as usize - 1]
            } else {
                files[&file].lines().nth(line as usize - 1).unwrap()
            };
            let dropped = text.is_empty()
                && (original.split_whitespace().collect::<String>() == "#pragmaonce"
                    || original.trim().starts_with("#include"));
            assert!(original == text || dropped, "{file}:{line}: {original:?} became {text:?}");
        }
    }
}

const BASIC: &str = "// prelude\nuniform float u;\n#VERTEX\nvoid main() { v(); }\n#FRAGMENT\nvoid main() { f(); }\n";

#[test]
fn sections_split_correctly() {
    let p = run(&[("a.glsl", BASIC)], "a.glsl").unwrap();
    assert_eq!(p.name, "a.glsl");
    assert_eq!(stages(&p), [Stage::Vertex, Stage::Fragment]);
    let vs = p.stage(Stage::Vertex).unwrap();
    assert_eq!(
        vs.source,
        "#version 430 core\n#define STAGE_VERTEX\n#line 100001 1\n// prelude\nuniform float u;\n#line 100004 1\nvoid main() { v(); }\n"
    );
    assert_eq!(vs.files, [HEADER_FILE, "a.glsl"]);
    let fs_src = &p.stage(Stage::Fragment).unwrap().source;
    assert!(fs_src.starts_with("#version 430 core\n#define STAGE_FRAGMENT\n#line 100001 1\n"));
    assert!(fs_src.ends_with("#line 100006 1\nvoid main() { f(); }\n"));
    assert!(!fs_src.contains("v()") && !vs.source.contains("f()"));
    assert!(p.stage(Stage::Geometry).is_none() && p.stage(Stage::Compute).is_none());
}

#[test]
fn prelude_shared_by_all_stages() {
    let src = "uniform float u;\n#VERTEX\nv\n#GEOMETRY\ng\n#FRAGMENT\nf\n";
    let p = run(&[("a.glsl", src)], "a.glsl").unwrap();
    for stage in &p.stages {
        assert_eq!(stage.source.matches("#line 100001 1\nuniform float u;\n").count(), 1, "{stage:?}");
        assert_eq!(driver_location(stage, "uniform float u;"), (1, 1));
    }
}

#[test]
fn empty_prelude_emits_no_chunk() {
    let p = run(&[("a.glsl", "#COMPUTE\nvoid main() {}\n")], "a.glsl").unwrap();
    let cs = &p.stages[0].source;
    assert_eq!(cs, "#version 430 core\n#define STAGE_COMPUTE\n#line 100002 1\nvoid main() {}\n");
}

#[test]
fn geometry_is_optional_and_ordered() {
    let src = "#FRAGMENT\nfrag();\n#GEOMETRY\ngeom();\n#VERTEX\nvert();\n";
    let p = run(&[("a.glsl", src)], "a.glsl").unwrap();
    assert_eq!(stages(&p), [Stage::Vertex, Stage::Geometry, Stage::Fragment]);
    let gs = p.stage(Stage::Geometry).unwrap();
    assert!(gs.source.contains("#define STAGE_GEOMETRY\n"));
    assert_eq!(driver_location(gs, "geom();"), (1, 4));
    assert_eq!(driver_location(p.stage(Stage::Vertex).unwrap(), "vert();"), (1, 6));
}

#[test]
fn compute_alone() {
    let p = run(&[("c.glsl", "layout(local_size_x = 64) in;\n#COMPUTE\nvoid main() {}\n")], "c.glsl").unwrap();
    assert_eq!(stages(&p), [Stage::Compute]);
    assert!(p.stages[0].source.contains("#define STAGE_COMPUTE\n"));
}

#[test]
fn compute_with_graphics_stage_is_error() {
    let err = run(&[("c.glsl", "#COMPUTE\nx\n#VERTEX\ny\n#FRAGMENT\nz\n")], "c.glsl").unwrap_err();
    assert!(err.to_string().starts_with("c.glsl:3: #COMPUTE cannot be combined"), "{err}");
}

#[test]
fn missing_fragment_is_error_with_file_and_line() {
    let err = run(&[("dir/a.glsl", "// x\n\n#VERTEX\nvoid main() {}\n")], "dir/a.glsl").unwrap_err();
    assert_eq!(err.to_string(), "dir/a.glsl:3: #VERTEX section has no #FRAGMENT section");
    assert_eq!(syntax_at(err), ("dir/a.glsl".into(), 3));
}

#[test]
fn missing_vertex_and_bad_markers_are_errors() {
    let cases = [
        ("x\n#FRAGMENT\nf\n", 2, "#FRAGMENT section has no #VERTEX section"),
        ("#GEOMETRY\ng\n", 1, "#GEOMETRY section needs #VERTEX and #FRAGMENT"),
        ("void main() {}\n", 1, "no stage sections: expected #VERTEX and #FRAGMENT, or #COMPUTE"),
        ("#VERTEX\nv\n#FRAGMENT\nf\n#VERTEX\n", 5, "duplicate #VERTEX section (first at line 1)"),
        ("#VERTEX\nv\n#TESS_CONTROL\n", 3, "unknown section marker #TESS_CONTROL"),
    ];
    for (src, line, msg) in cases {
        let err = run(&[("a.glsl", src)], "a.glsl").unwrap_err();
        assert!(err.to_string().starts_with(&format!("a.glsl:{line}: {msg}")), "{err}");
    }
}

#[test]
fn include_works_and_nests() {
    let files = fs(&[
        ("pbr/pbr.glsl", "// pbr\n#include \"../common/brdf.glsl\"\nuniform float u;\n#VERTEX\nv\n#FRAGMENT\n#include \"./lights.glsl\"\nf\n"),
        ("common/brdf.glsl", "// brdf\n#include \"consts.glsl\"\nfloat brdf() { return PI; }\n"),
        ("common/consts.glsl", "const float PI = 3.14159;\n"),
        ("pbr/lights.glsl", "vec3 light();\n"),
    ]);
    let p = preprocess("pbr/pbr.glsl", &files, &[]).unwrap();
    let fs_stage = p.stage(Stage::Fragment).unwrap();
    assert_eq!(
        fs_stage.source,
        "#version 430 core\n#define STAGE_FRAGMENT\n\
         #line 100001 1\n// pbr\n\
         #line 200001 2\n// brdf\n\
         #line 300001 3\nconst float PI = 3.14159;\n\
         #line 200003 2\nfloat brdf() { return PI; }\n\
         #line 100003 1\nuniform float u;\n\
         #line 100007 1\n\
         #line 400001 4\nvec3 light();\n\
         #line 100008 1\nf\n"
    );
    assert_eq!(
        fs_stage.files,
        [HEADER_FILE, "pbr/pbr.glsl", "common/brdf.glsl", "common/consts.glsl", "pbr/lights.glsl"]
    );
    assert_eq!(p.stage(Stage::Vertex).unwrap().files.len(), 4);
    assert_eq!(p.files_read, ["pbr/pbr.glsl", "common/brdf.glsl", "common/consts.glsl", "pbr/lights.glsl"]);
    assert_eq!(p.dependencies(), &p.files_read[..]);
    assert_mapping_exact(&p, &files);
}

#[test]
fn include_cycle_is_detected() {
    let files =
        [("a.glsl", "#include \"b.glsl\"\n#VERTEX\nv\n#FRAGMENT\nf\n"), ("b.glsl", "// b\n#include \"a.glsl\"\n")];
    let err = run(&files, "a.glsl").unwrap_err();
    assert_eq!(
        err,
        PreprocessError::IncludeCycle {
            chain: vec!["a.glsl".into(), "b.glsl".into(), "a.glsl".into()],
            file: "b.glsl".into(),
            line: 2
        }
    );
    assert_eq!(err.to_string(), "b.glsl:2: include cycle: a.glsl -> b.glsl -> a.glsl");
    let self_include = run(&[("s.glsl", "#COMPUTE\n#include \"s.glsl\"\n")], "s.glsl").unwrap_err();
    assert_eq!(self_include.to_string(), "s.glsl:2: include cycle: s.glsl -> s.glsl");
}

#[test]
fn include_not_found_names_including_file_and_line() {
    let err = run(&[("x/a.glsl", "#VERTEX\nv\n#FRAGMENT\n#include \"missing.glsl\"\n")], "x/a.glsl").unwrap_err();
    assert_eq!(
        err,
        PreprocessError::NotFound { file: "x/missing.glsl".into(), included_from: Some(("x/a.glsl".into(), 4)) }
    );
    assert_eq!(err.to_string(), "x/a.glsl:4: included file \"x/missing.glsl\" not found");
    let root = run(&[], "nope.glsl").unwrap_err();
    assert_eq!(root.to_string(), "nope.glsl: shader file not found");
}

#[test]
fn malformed_and_escaping_includes_are_errors() {
    let cases = [
        ("#include <a.glsl>\n#COMPUTE\n", "a.glsl:1: malformed #include, expected #include \"path\""),
        ("#include\n#COMPUTE\n", "a.glsl:1: malformed #include, expected #include \"path\""),
        ("\n#include \"../../up.glsl\"\n#COMPUTE\n", "a.glsl:2: include path \"../../up.glsl\" leaves the shader root"),
    ];
    for (src, msg) in cases {
        assert_eq!(run(&[("a.glsl", src)], "a.glsl").unwrap_err().to_string(), msg);
    }
    let marker = run(&[("a.glsl", "#include \"b.glsl\"\n#COMPUTE\n"), ("b.glsl", "x\n#VERTEX\n")], "a.glsl");
    assert_eq!(marker.unwrap_err().to_string(), "b.glsl:2: section marker #VERTEX in an included file");
}

#[test]
fn include_with_trailing_comment_and_normalised_paths() {
    let files = fs(&[("a/b/main.glsl", "#include \"./../c/../x.glsl\" // x\n#COMPUTE\nmain\n"), ("a/x.glsl", "X\n")]);
    let p = preprocess("./a/b/../b/main.glsl", &files, &[]).unwrap();
    assert_eq!(p.name, "a/b/main.glsl");
    assert_eq!(p.files_read, ["a/b/main.glsl", "a/x.glsl"]);
}

#[test]
fn pragma_once_includes_a_file_once_per_stage() {
    let files = fs(&[
        ("m.glsl", "#include \"a.glsl\"\n#include \"b.glsl\"\n#VERTEX\n#include \"a.glsl\"\nv\n#FRAGMENT\nf\n"),
        ("a.glsl", "#pragma once\n#include \"c.glsl\"\nA\n"),
        ("b.glsl", "#include \"c.glsl\"\nB\n"),
        ("c.glsl", "  # pragma   once \nC\n"),
    ]);
    let p = preprocess("m.glsl", &files, &[]).unwrap();
    for stage in &p.stages {
        let body: Vec<&str> = stage.source.lines().filter(|l| l.len() == 1).collect();
        assert_eq!(body, if stage.stage == Stage::Vertex { ["C", "A", "B", "v"] } else { ["C", "A", "B", "f"] });
    }
    assert_mapping_exact(&p, &files);
    assert_eq!(driver_location(&p.stages[0], "v"), (1, 5));
}

#[test]
fn defines_injected_after_version() {
    let defines = [("QUALITY".to_string(), "2".to_string()), ("USE_SHADOWS".to_string(), String::new())];
    let p = preprocess("a.glsl", &fs(&[("a.glsl", BASIC)]), &defines).unwrap();
    for (stage, name) in p.stages.iter().zip(["VERTEX", "FRAGMENT"]) {
        let expected = format!(
            "#version 430 core\n#define STAGE_{name}\n#define QUALITY 2\n#define USE_SHADOWS\n#line 100001 1\n"
        );
        assert!(stage.source.starts_with(&expected), "{}", stage.source);
        assert_eq!(stage.map_location(0, 3), (HEADER_FILE.to_string(), 3));
    }
    assert_mapping_exact(&p, &fs(&[("a.glsl", BASIC)]));
    for bad in [("1X", ""), ("A B", ""), ("", "1"), ("OK", "1\n2")] {
        let defines = [(bad.0.to_string(), bad.1.to_string())];
        let err = preprocess("a.glsl", &fs(&[("a.glsl", BASIC)]), &defines).unwrap_err();
        assert!(matches!(&err, PreprocessError::InvalidDefine { name, .. } if name == bad.0), "{err}");
    }
}

#[test]
fn version_appears_exactly_once_and_first() {
    let files = fs(&[("a.glsl", "#include \"b.glsl\"\n#VERTEX\nv\n#FRAGMENT\nf\n"), ("b.glsl", "b\n")]);
    let p = preprocess("a.glsl", &files, &[("X".into(), "1".into())]).unwrap();
    for stage in &p.stages {
        assert!(stage.source.starts_with("#version 430 core\n"));
        assert_eq!(stage.source.matches("#version").count(), 1);
    }
}

#[test]
fn version_in_source_is_error() {
    let err = run(&[("a.glsl", "\n#version 430 core\n#COMPUTE\n")], "a.glsl").unwrap_err();
    assert_eq!(err.to_string(), "a.glsl:2: remove #version, the preprocessor prepends it");
    let files = [("a.glsl", "#COMPUTE\n#include \"b.glsl\"\n"), ("b.glsl", "x\ny\n  #  version 430\n")];
    assert_eq!(syntax_at(run(&files, "a.glsl").unwrap_err()), ("b.glsl".into(), 3));
}

#[test]
fn map_location_maps_into_included_file() {
    let files = fs(&[
        ("pbr/pbr.glsl", "// pbr\n#VERTEX\nv\n#FRAGMENT\nx\n#include \"../common/brdf.glsl\"\nafter();\n"),
        ("common/brdf.glsl", "// brdf\n\nfloat brdf() { return 1.0; }\n"),
    ]);
    let p = preprocess("pbr/pbr.glsl", &files, &[("Q".into(), "1".into())]).unwrap();
    let fs_stage = p.stage(Stage::Fragment).unwrap();
    let (src, line) = driver_location(fs_stage, "float brdf() { return 1.0; }");
    assert_eq!(fs_stage.map_location(src, line), ("common/brdf.glsl".to_string(), 3));
    let (src, line) = driver_location(fs_stage, "after();");
    assert_eq!(fs_stage.map_location(src, line), ("pbr/pbr.glsl".to_string(), 7));
    assert_eq!(fs_stage.map_location(0, 1), (HEADER_FILE.to_string(), 1));
    assert_eq!(fs_stage.map_location(9, 4), ("<source 9>".to_string(), 4));
    assert_mapping_exact(&p, &files);
}

fn log_stage() -> StageSource {
    let files = [HEADER_FILE, "pbr/pbr.glsl", "common/brdf.glsl"].map(String::from).to_vec();
    StageSource { stage: Stage::Fragment, source: String::new(), files }
}

#[test]
fn map_log_rewrites_mesa_format() {
    let s = log_stage();
    assert_eq!(s.map_log("2:12(5): error: `x' undeclared"), "common/brdf.glsl:12: error: `x' undeclared");
    assert_eq!(s.map_log("0:2(1): warning: w"), "<defines>:2: warning: w");
}

#[test]
fn map_log_rewrites_nvidia_format() {
    let s = log_stage();
    assert_eq!(s.map_log("1(7) : error C0000: syntax error"), "pbr/pbr.glsl:7: error C0000: syntax error");
    assert_eq!(s.map_log("2(30) : warning C7022: w"), "common/brdf.glsl:30: warning C7022: w");
}

#[test]
fn map_log_rewrites_amd_intel_format() {
    let s = log_stage();
    assert_eq!(
        s.map_log("ERROR: 2:3: 'x' : undeclared identifier"),
        "common/brdf.glsl:3: ERROR: 'x' : undeclared identifier"
    );
    assert_eq!(s.map_log("WARNING: 1:9: w"), "pbr/pbr.glsl:9: WARNING: w");
}

#[test]
fn map_log_passes_unknown_lines_unchanged() {
    let s = log_stage();
    for line in
        ["error: linking failed", "ERROR: 1 compilation errors.  No code generated.", "", "12 apples: x", "0:abc: x"]
    {
        assert_eq!(s.map_log(line), line);
    }
    let log = "Fragment info\n-------------\n1:4(2): error: bad\nERROR: 2:1: worse\n";
    assert_eq!(
        s.map_log(log),
        "Fragment info\n-------------\npbr/pbr.glsl:4: error: bad\ncommon/brdf.glsl:1: ERROR: worse\n"
    );
}

#[test]
fn closure_loader_works() {
    let loader = |path: &str| (path == "c.glsl").then(|| "#COMPUTE\nvoid main() {}\n".to_string());
    let p = preprocess("c.glsl", &loader, &[]).unwrap();
    assert_eq!(stages(&p), [Stage::Compute]);
}

/// Files `f0.glsl` .. `f{n}.glsl` where each includes the next `fan` times (no `#pragma once`).
fn fan_out(depth: usize, fan: usize) -> HashMap<String, String> {
    let mut files = HashMap::new();
    let include = |i: usize| format!("#include \"f{i}.glsl\"\n").repeat(fan);
    files.insert("f0.glsl".to_string(), format!("#VERTEX\n{}#FRAGMENT\nvoid main(){{}}\n", include(1)));
    for i in 1..depth {
        files.insert(format!("f{i}.glsl"), include(i + 1));
    }
    files.insert(format!("f{depth}.glsl"), "float x = 1.0; // some text to copy\n".to_string());
    files
}

#[test]
fn include_fan_out_is_refused_not_expanded() {
    // Found while fuzzing the preprocessor: 20^7 copies of f7 (a 2.7 KB input) ran it
    // out of time and memory.
    let t = std::time::Instant::now();
    let err = preprocess("f0.glsl", &fan_out(7, 20), &[]).unwrap_err().to_string();
    assert!(err.contains(&format!("the expanded stage exceeds {MAX_STAGE_BYTES} bytes")), "{err}");
    assert!(t.elapsed().as_secs() < 5, "took {:?}", t.elapsed());
    // A modest fan-out is fine.
    assert!(preprocess("f0.glsl", &fan_out(3, 4), &[]).is_ok());
}

#[test]
fn include_depth_is_limited() {
    let deep = fan_out(MAX_INCLUDE_DEPTH + 5, 1);
    let err = preprocess("f0.glsl", &deep, &[]).unwrap_err().to_string();
    assert!(err.ends_with(&format!("includes nested deeper than {MAX_INCLUDE_DEPTH} files")), "{err}");
    assert!(preprocess("f0.glsl", &fan_out(MAX_INCLUDE_DEPTH - 2, 1), &[]).is_ok());
}
