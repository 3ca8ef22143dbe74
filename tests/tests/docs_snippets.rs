//! The code in `docs/HOST.md` is the examples' code: every line of its `rust` blocks (other than
//! comments and `// …` elisions) must appear in `examples/host-sdl` or `examples/host-egui`, so
//! the guide cannot drift from programs that CI builds and runs. The host example in the README
//! and in the effects crate's README is the crate docs' doctest, which `cargo test` compiles.

use std::path::Path;

fn read(rel: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::read_to_string(root.join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The lines of `text`'s fenced blocks that open with `fence`, whitespace-normalised, without
/// comments and blank lines.
fn block_lines(text: &str, fence: &str) -> Vec<String> {
    let mut in_block = false;
    let mut lines = Vec::new();
    for line in text.lines() {
        if line.starts_with("```") {
            in_block = line == fence;
            continue;
        }
        let l = normalise(line);
        if in_block && !l.is_empty() && !l.starts_with("//") {
            lines.push(l);
        }
    }
    lines
}

fn normalise(l: &str) -> String {
    l.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn readme_host_example_is_the_crate_doctest() {
    let lib = read("effects/src/lib.rs");
    let doc: String = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| format!("{}\n", l.strip_prefix(' ').unwrap_or(l)))
        .collect();
    let doctest = block_lines(&doc, "```no_run");
    assert!(doctest.len() >= 5, "no no_run host example in effects/src/lib.rs");
    for readme in ["README.md", "effects/README.md"] {
        let lines = block_lines(&read(readme), "```rust");
        assert!(lines.len() >= 5, "{readme}: no host example");
        for l in &lines {
            assert!(doctest.contains(l), "{readme} line not in the crate doctest:\n{l}");
        }
    }
}

#[test]
fn host_md_snippets_are_the_examples_code() {
    let guide = read("docs/HOST.md");
    let sources: String =
        ["examples/host-sdl/src/main.rs", "examples/host-egui/src/main.rs", "examples/host-egui/src/glfx_view.rs"]
            .iter()
            .map(|f| read(f))
            .collect();
    let source_lines: Vec<String> = sources.lines().map(normalise).collect();
    let lines = block_lines(&guide, "```rust");
    for l in &lines {
        assert!(source_lines.iter().any(|s| s == l), "docs/HOST.md line not in the examples:\n{l}");
    }
    assert!(lines.len() >= 20, "only {} snippet lines found", lines.len());
}
