//! Every file path that the hand-written docs name exists (no GL: plain file checks).
//!
//! The rule, applied to `README.md`, `docs/ARCHITECTURE.md` and `docs/ADDING_AN_EFFECT.md`:
//! a token is a run of `[A-Za-z0-9_.\-/]` (backticks, spaces, brackets and quotes end it; a
//! leading `./` or `../` is dropped). It names a path when it ends in `.rs`, `.glsl`, `.md`,
//! `.toml` or `.sh`, or when it starts with one of the top folders ([`TOP`]) and a `/`.
//! - A path under a top folder (`demo/src/renderer.rs`, `effects/src/bloom/`) must exist from
//!   the repository root; a trailing `/` must be a folder.
//! - Any other path (`bloom/mod.rs`) must exist under the root or one of [`SOURCE_ROOTS`]; a bare
//!   file name (`renderer.rs`) must be the name of some file under the top folders.
//! - In a bullet or paragraph that opens with a crate's bold name (`- **demo** (...)`), those
//!   relative paths and bare names must be in that crate's sources ([`CRATE_ROOTS`]).
//! - A Markdown link's target (`[x](effects/aa.md)`) must exist relative to the page's folder.
//! - URLs are skipped, and so are the names a page uses for an example that does not exist
//!   ([`EXAMPLES`]: the `tint` stage and `mask` feature that `docs/ADDING_AN_EFFECT.md` walks through).
//!
//! A failure lists every missing path of the page with its line.

use std::path::{Path, PathBuf};

/// The repository's top folders: a path starting with one of them is relative to the root.
const TOP: &[&str] =
    &["gfx-core", "gfx-gl", "effects", "demo", "tests", "docs", "scripts", "examples", "assets", "fuzz", "peers"];

/// The extensions that make a token a path.
const EXTENSIONS: &[&str] = &["rs", "glsl", "md", "toml", "sh"];

/// Where a path relative to a crate's sources (`bloom/mod.rs`) may lie.
const SOURCE_ROOTS: &[&str] = &["effects/src", "demo/src", "gfx-core/src", "gfx-gl/src", "tests/src", "tests/tests"];

/// A bullet or paragraph opening with `**name**` is about that crate: its relative paths must
/// be in these folders.
const CRATE_ROOTS: &[(&str, &[&str])] = &[
    ("gfx-core", &["gfx-core/src"]),
    ("gfx-gl", &["gfx-gl/src"]),
    ("effects", &["effects/src"]),
    ("demo", &["demo/src"]),
    ("tests", &["tests/tests", "tests/src"]),
];

/// Per page, the names of examples that do not exist: a path with one of them as a folder or as
/// the file's stem is not checked.
const EXAMPLES: &[(&str, &[&str])] = &[
    // The stage and the scene feature the page writes step by step.
    ("docs/ADDING_AN_EFFECT.md", &["tint", "mask"]),
    // `#include "relative.glsl"`, the preprocessor's syntax.
    ("docs/ARCHITECTURE.md", &["relative"]),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every file under the top folders, as a `/`-separated path from the root (build outputs and
/// hidden folders left out).
fn repository_files() -> Vec<String> {
    fn walk(dir: &Path, rel: &str, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else { return };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') || name == "target" {
                continue;
            }
            let path = format!("{rel}/{name}");
            match e.file_type() {
                Ok(t) if t.is_dir() => walk(&e.path(), &path, out),
                Ok(_) => out.push(path),
                Err(_) => {}
            }
        }
    }
    let mut out = Vec::new();
    for top in TOP {
        walk(&root().join(top), top, &mut out);
    }
    out
}

fn is_path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-' | '/' | ':')
}

/// The crate a line opens a block about (`- **demo** (...)`), if any.
fn block_crate(line: &str) -> Option<&'static [&'static str]> {
    let t = line.trim_start();
    let name = t.strip_prefix("- ").unwrap_or(t).strip_prefix("**")?.split("**").next()?;
    CRATE_ROOTS.iter().find(|(n, _)| *n == name).map(|(_, roots)| *roots)
}

/// Whether `line` starts a new block (a list item, heading, table row or fence), which ends
/// the previous block's crate.
fn starts_block(line: &str) -> bool {
    let t = line.trim_start();
    let numbered = t.split_once(". ").is_some_and(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()));
    t.is_empty() || ["- ", "* ", "#", "|", "```"].iter().any(|p| t.starts_with(p)) || numbered
}

/// The Markdown link targets of `line` (`[text](target)`), and the line without them.
fn split_links(line: &str) -> (Vec<String>, String) {
    let (mut links, mut rest, mut s) = (Vec::new(), String::new(), line);
    while let Some(i) = s.find("](") {
        rest.push_str(&s[..i + 1]);
        let after = &s[i + 2..];
        let end = after.find(')').unwrap_or(after.len());
        links.push(after[..end].to_string());
        s = &after[end..];
    }
    rest.push_str(s);
    (links, rest)
}

fn is_example(token: &str, examples: &[&str]) -> bool {
    token.split('/').any(|seg| {
        let stem = seg.split('.').next().unwrap_or(seg);
        examples.contains(&seg) || examples.contains(&stem)
    })
}

/// Whether `token` names a path under the rule in the module doc.
fn is_path(token: &str) -> bool {
    let starts_at_top = token.split_once('/').is_some_and(|(first, _)| TOP.contains(&first));
    let has_extension = token.rsplit_once('.').is_some_and(|(stem, ext)| {
        EXTENSIONS.contains(&ext) && stem.chars().last().is_some_and(|c| c != '/' && c != '.')
    });
    starts_at_top || has_extension
}

fn exists(token: &str, roots: Option<&[&str]>, files: &[String]) -> bool {
    let root = root();
    let found = |p: PathBuf| if token.ends_with('/') { p.is_dir() } else { p.exists() };
    if token.split_once('/').is_some_and(|(first, _)| TOP.contains(&first)) {
        return found(root.join(token));
    }
    let bare = !token.trim_end_matches('/').contains('/');
    let named_under = |dir: &str| {
        let (prefix, suffix) = (format!("{dir}/"), format!("/{}", token.trim_end_matches('/')));
        files.iter().any(|f| f.starts_with(&prefix) && f.ends_with(&suffix))
            || (token.ends_with('/')
                && files.iter().any(|f| f.starts_with(&prefix) && f.contains(&format!("{suffix}/"))))
    };
    match roots {
        Some(roots) => roots.iter().any(|r| found(root.join(r).join(token)) || (bare && named_under(r))),
        None => {
            found(root.join(token))
                || SOURCE_ROOTS.iter().any(|r| found(root.join(r).join(token)))
                || (bare && TOP.iter().any(|t| named_under(t)))
        }
    }
}

/// The paths `page` names that do not exist, as `path (line N)`.
fn missing_paths(page: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join(page)).unwrap_or_else(|e| panic!("{page}: {e}"));
    let files = repository_files();
    let examples = EXAMPLES.iter().find(|(p, _)| *p == page).map_or(&[][..], |(_, e)| *e);
    let page_dir = Path::new(page).parent().unwrap_or(Path::new(""));
    let (mut missing, mut roots, mut in_fence) = (Vec::new(), None, false);
    for (n, line) in text.lines().enumerate() {
        let mut report = |what: String| {
            let entry = format!("{what} (line {})", n + 1);
            if !missing.contains(&entry) {
                missing.push(entry);
            }
        };
        if line.trim_start().starts_with("```") {
            in_fence = !in_fence;
        }
        if in_fence || starts_block(line) {
            roots = if in_fence { None } else { block_crate(line) };
        }
        let (links, line) = split_links(line);
        for link in links {
            let target = link.split('#').next().unwrap_or("").trim();
            if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            if !root().join(page_dir).join(target).exists() {
                report(format!("link {target}"));
            }
        }
        for word in line.split(|c: char| !is_path_char(c)) {
            if word.contains("://") {
                continue;
            }
            for token in word.split(':') {
                let mut t = token.trim_end_matches(['.', ',']);
                while let Some(rest) = t.strip_prefix("./").or_else(|| t.strip_prefix("../")) {
                    t = rest;
                }
                if t.is_empty() || !is_path(t) || is_example(t, examples) {
                    continue;
                }
                if !exists(t, roots, &files) {
                    report(t.to_string());
                }
            }
        }
    }
    missing
}

fn assert_paths_exist(page: &str) {
    let missing = missing_paths(page);
    assert!(missing.is_empty(), "{page} names {} paths that do not exist:\n  {}", missing.len(), missing.join("\n  "));
}

#[test]
fn readme_names_only_existing_paths() {
    assert_paths_exist("README.md");
}

#[test]
fn adding_an_effect_names_only_existing_paths() {
    assert_paths_exist("docs/ADDING_AN_EFFECT.md");
}

#[test]
fn architecture_names_only_existing_paths() {
    assert_paths_exist("docs/ARCHITECTURE.md");
}

#[test]
fn the_rule_finds_what_it_should() {
    // Top-folder paths, crate-relative paths and bare names, found and missing.
    let files = repository_files();
    assert!(exists("effects/src/bloom/", None, &files));
    assert!(!exists("effects/src/no_such_effect/", None, &files));
    assert!(exists("bloom/mod.rs", None, &files));
    assert!(exists("renderer.rs", Some(&["demo/src"]), &files));
    assert!(!exists("renderer.rs", Some(&["gfx-core/src"]), &files));
    assert!(!exists("no_such_file.rs", None, &files));
    assert!(is_path("docs/HOST.md") && is_path("scene/gpu_scene.rs") && is_path("tests/tests/ao"));
    assert!(!is_path("0.5") && !is_path(".glsl") && !is_path("glfx_effects") && !is_path("target/x/"));
    assert!(is_example("tint/tint.glsl", &["tint"]) && !is_example("tonemap/mod.rs", &["tint"]));
    assert_eq!(block_crate("- **demo** (`glfx`) — ..."), Some(&["demo/src"][..]));
    assert_eq!(split_links("see [a](docs/HOST.md) and `x`").0, ["docs/HOST.md"]);
}
