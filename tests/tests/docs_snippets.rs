//! The code in `docs/HOST.md` is the examples' code: every line of its `rust` blocks (other than
//! comments and `// …` elisions) must appear in `examples/host-sdl` or `examples/host-egui`, so
//! the guide cannot drift from programs that CI builds and runs.

use std::path::Path;

fn read(rel: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::read_to_string(root.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

#[test]
fn host_md_snippets_are_the_examples_code() {
    let guide = read("docs/HOST.md");
    let sources: String =
        ["examples/host-sdl/src/main.rs", "examples/host-egui/src/main.rs", "examples/host-egui/src/glfx_view.rs"]
            .iter()
            .map(|f| read(f))
            .collect();
    let normalise = |l: &str| l.split_whitespace().collect::<Vec<_>>().join(" ");
    let source_lines: Vec<String> = sources.lines().map(normalise).collect();
    let mut in_rust = false;
    let mut checked = 0;
    for line in guide.lines() {
        if line.starts_with("```") {
            in_rust = line == "```rust";
            continue;
        }
        let l = normalise(line);
        if !in_rust || l.is_empty() || l.starts_with("//") {
            continue;
        }
        assert!(source_lines.iter().any(|s| s == &l), "docs/HOST.md line not in the examples:\n{line}");
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} snippet lines found");
}
