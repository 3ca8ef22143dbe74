//! The crate's module graph has no cycle, read from the sources (no GL).
//!
//! Every `.rs` file under `src/` is read with its comments, strings and character literals
//! blanked out, and every path that starts with `crate::` or `super::` (use lists in braces
//! included) is resolved to a module path. Two kinds of graph come out of it:
//!
//! - **Folders**: the top-level modules of `src/` (each folder, and each file but `lib.rs`).
//!   A file under folder `a` naming `crate::b::…` is an edge `a → b`. `lib.rs` declares them all
//!   and is left out; `error.rs` is a node like the others, so it must stay a leaf.
//! - **Files**, inside every folder: its files but `mod.rs` (and its subfolders, as one node
//!   each). A file naming `super::x` or `crate::<folder>::x` for a sibling `x` is an edge to
//!   `x`. `mod.rs` may use all of them; a name re-exported by `mod.rs` (`super::Name`) is not
//!   followed, so siblings import from each other by file.
//!
//! Both must be acyclic. `inline mod tests { use super::*; }` refers to its own file, not
//! the folder, and is no edge.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One source file.
struct File {
    /// Relative to `src/`, with `/`.
    rel: String,
    /// The folders under `src/` it lies in.
    dir: Vec<String>,
    /// Its module path (`[]` for `lib.rs`).
    module: Vec<String>,
    /// `mod.rs` or `lib.rs`.
    is_root: bool,
    code: String,
}

/// One edge's first witness: the file, line and path.
type Witness = (String, usize, String);

/// A graph over the children of one folder: edges with the first reference that made them.
#[derive(Default)]
struct Graph {
    nodes: BTreeSet<String>,
    edges: BTreeMap<String, BTreeMap<String, Witness>>,
}

impl Graph {
    fn edge_count(&self) -> usize {
        self.edges.values().map(BTreeMap::len).sum()
    }

    /// A shortest cycle as its nodes (the first repeated at the end), if there is one.
    fn cycle(&self) -> Option<Vec<String>> {
        let mut best: Option<Vec<String>> = None;
        for start in &self.nodes {
            // Breadth first from `start` back to it: the shortest cycle through it.
            let mut parent: BTreeMap<&str, &str> = BTreeMap::new();
            let mut queue = std::collections::VecDeque::from([start.as_str()]);
            'search: while let Some(n) = queue.pop_front() {
                for m in self.edges.get(n).into_iter().flat_map(BTreeMap::keys) {
                    if m == start {
                        let mut cycle = vec![start.clone()];
                        let mut at = n;
                        while at != start {
                            cycle.push(at.to_owned());
                            at = parent[at];
                        }
                        cycle.push(start.clone());
                        cycle.reverse();
                        if best.as_ref().is_none_or(|b| cycle.len() < b.len()) {
                            best = Some(cycle);
                        }
                        break 'search;
                    }
                    if !parent.contains_key(m.as_str()) {
                        parent.insert(m, n);
                        queue.push_back(m);
                    }
                }
            }
        }
        best
    }

    /// The cycle with the reference behind each of its edges.
    fn describe(&self, name: &str, cycle: &[String]) -> String {
        let mut s = format!("cycle in the {name} graph: {}\n", cycle.join(" -> "));
        for pair in cycle.windows(2) {
            let (file, line, path) = &self.edges[&pair[0]][&pair[1]];
            let _ = writeln!(s, "  {} -> {}: src/{file}:{line}: {path}", pair[0], pair[1]);
        }
        s
    }
}

/// Every `.rs` file under `dir`, depth first, sorted.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(dir).expect("src/ is readable").map(|e| e.expect("a directory entry").path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The children of folder `dir` as module names: its `.rs` files but `mod.rs`/`lib.rs`, and its
/// subfolders.
fn children(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .expect("a folder of src/")
        .filter_map(|e| {
            let p = e.expect("a directory entry").path();
            let name = p.file_name()?.to_str()?.to_owned();
            if p.is_dir() {
                Some(name)
            } else {
                let stem = name.strip_suffix(".rs")?;
                (stem != "mod" && stem != "lib").then(|| stem.to_owned())
            }
        })
        .collect()
}

/// `code` with comments, string and character literals replaced by spaces (newlines kept, so
/// line numbers stay).
fn strip(code: &str) -> String {
    let c: Vec<char> = code.chars().collect();
    let mut out = String::with_capacity(code.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    blank(&mut out, ' ');
                    i += 1;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    blank(&mut out, ' ');
                    i += 1;
                    if depth == 0 {
                        blank(&mut out, ' ');
                        i += 1;
                        break;
                    }
                }
                blank(&mut out, c[i]);
                i += 1;
            }
        } else if c[i] == 'r' && (i == 0 || !ident(c[i - 1])) && matches!(next, Some('"') | Some('#')) && {
            let hashes = c[i + 1..].iter().take_while(|&&h| h == '#').count();
            c.get(i + 1 + hashes) == Some(&'"')
        } {
            // A raw string: r"…", r#"…"#, …
            let hashes = c[i + 1..].iter().take_while(|&&h| h == '#').count();
            let close: Vec<char> = std::iter::once('"').chain(std::iter::repeat_n('#', hashes)).collect();
            i += 2 + hashes;
            out.push_str("r\"");
            while i < c.len() && !c[i..].starts_with(&close) {
                blank(&mut out, c[i]);
                i += 1;
            }
            out.push('"');
            i += close.len();
        } else if c[i] == '"' {
            out.push('"');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    blank(&mut out, c[i]);
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
            out.push('"');
            i += 1;
        } else if c[i] == '\'' && (next == Some('\\') || c.get(i + 2) == Some(&'\'')) {
            // A character literal ('x', '\n', '\'', '\u{..}'); otherwise a lifetime.
            out.push('\'');
            i += 1;
            if c.get(i) == Some(&'\\') {
                blank(&mut out, ' ');
                i += 1;
            }
            while i < c.len() && c[i] != '\'' {
                blank(&mut out, c[i]);
                i += 1;
            }
            out.push('\'');
            i += 1;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Ident(String),
    Path,
    Open,
    Close,
    Comma,
    Other(char),
}

/// The tokens of stripped code that matter for paths, with their lines.
fn tokens(code: &str) -> Vec<(Token, usize)> {
    let c: Vec<char> = code.chars().collect();
    let (mut out, mut line, mut i) = (Vec::new(), 1, 0);
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
        }
        if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push((Token::Ident(c[start..i].iter().collect()), line));
            continue;
        }
        let t = match ch {
            ':' if c.get(i + 1) == Some(&':') => {
                i += 1;
                Some(Token::Path)
            }
            '{' => Some(Token::Open),
            '}' => Some(Token::Close),
            ',' => Some(Token::Comma),
            c if c.is_whitespace() => None,
            c => Some(Token::Other(c)),
        };
        out.extend(t.map(|t| (t, line)));
        i += 1;
    }
    out
}

/// The paths of a path tree starting at `tokens[*at]` (after its first `::`-joined segments
/// were read into `prefix`): `a::b`, `a::{b, c::d}`, `a::*`. Advances `at` past it.
fn path_tree(tokens: &[(Token, usize)], at: &mut usize, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut path = prefix;
    loop {
        match tokens.get(*at).map(|t| &t.0) {
            Some(Token::Path) => *at += 1,
            _ => {
                out.push(path);
                return;
            }
        }
        match tokens.get(*at).map(|t| &t.0) {
            Some(Token::Ident(s)) => {
                path.push(s.clone());
                *at += 1;
            }
            Some(Token::Open) => {
                *at += 1;
                loop {
                    match tokens.get(*at).map(|t| &t.0) {
                        Some(Token::Close) => {
                            *at += 1;
                            return;
                        }
                        Some(Token::Comma) => *at += 1,
                        // `x as y`: the name after `as` is no path.
                        Some(Token::Ident(s)) if s == "as" => *at += 2,
                        Some(Token::Ident(s)) => {
                            let first = vec![s.clone()];
                            *at += 1;
                            let mut sub = Vec::new();
                            path_tree(tokens, at, first, &mut sub);
                            out.extend(sub.into_iter().map(|s| path.iter().cloned().chain(s).collect()));
                        }
                        None => return,
                        Some(_) => *at += 1,
                    }
                }
            }
            _ => {
                out.push(path);
                return;
            }
        }
    }
}

/// Every module path the file names through `crate::` or `super::`, absolute, with its line
/// and how it was written. Paths into the file's own inline modules are left out.
fn references(file: &File) -> Vec<(Vec<String>, usize, String)> {
    let tokens = tokens(&file.code);
    let mut out = Vec::new();
    // Inline modules (`mod tests { … }`) open around the current token, as brace depths.
    let (mut inline, mut depth): (Vec<usize>, usize) = (Vec::new(), 0);
    let mut i = 0;
    while i < tokens.len() {
        let (t, line) = (&tokens[i].0, tokens[i].1);
        match t {
            Token::Open => depth += 1,
            Token::Close => {
                depth = depth.saturating_sub(1);
                if inline.last() == Some(&depth) {
                    inline.pop();
                }
            }
            Token::Ident(m) if m == "mod" => {
                if let (Some((Token::Ident(_), _)), Some((Token::Open, _))) = (tokens.get(i + 1), tokens.get(i + 2)) {
                    inline.push(depth);
                }
            }
            _ => {}
        }
        let starts = matches!(t, Token::Ident(s) if s == "crate" || s == "super")
            && !matches!(i.checked_sub(1).map(|p| &tokens[p].0), Some(Token::Path))
            && matches!(tokens.get(i + 1).map(|t| &t.0), Some(Token::Path));
        if !starts {
            i += 1;
            continue;
        }
        let Token::Ident(head) = t else { unreachable!() };
        let mut at = i + 1;
        let mut paths = Vec::new();
        path_tree(&tokens, &mut at, vec![head.clone()], &mut paths);
        for mut p in paths {
            let written = p.join("::");
            if p.len() > 1 && p.last().is_some_and(|s| s == "self") {
                p.pop();
            }
            let supers = p.iter().take_while(|s| *s == "super").count();
            let base: Vec<String> = if p[0] == "crate" {
                Vec::new()
            } else if supers <= inline.len() {
                continue; // Into this file's own module.
            } else {
                let up = supers - inline.len();
                if up > file.module.len() {
                    panic!("src/{}:{line}: `{written}` goes above the crate", file.rel);
                }
                file.module[..file.module.len() - up].to_vec()
            };
            let skip = if p[0] == "crate" { 1 } else { supers };
            let abs: Vec<String> = base.into_iter().chain(p[skip..].iter().cloned()).collect();
            out.push((abs, line, written));
        }
        i = at.max(i + 1);
    }
    out
}

/// The graph over the children of folder `dir` (module path `module`) from `files`.
fn graph(src: &Path, dir: &[String], files: &[File]) -> Graph {
    let path: PathBuf = dir.iter().fold(src.to_path_buf(), |p, d| p.join(d));
    let mut g = Graph { nodes: children(&path), ..Graph::default() };
    for f in files {
        if !f.dir.starts_with(dir) || (f.is_root && f.dir == dir) {
            continue;
        }
        // The child of `dir` the file belongs to: itself, or the subfolder it lies in.
        let from = match f.dir.get(dir.len()) {
            Some(sub) => sub.clone(),
            None => f.module.last().expect("a file's module").clone(),
        };
        for (abs, line, written) in references(f) {
            if abs.len() <= dir.len() || !abs.starts_with(dir) {
                continue;
            }
            let to = &abs[dir.len()];
            if *to != from && g.nodes.contains(to) {
                g.edges.entry(from.clone()).or_default().entry(to.clone()).or_insert((f.rel.clone(), line, written));
            }
        }
    }
    g
}

fn load(src: &Path) -> Vec<File> {
    let mut paths = Vec::new();
    rust_files(src, &mut paths);
    paths
        .iter()
        .map(|p| {
            let rel = p.strip_prefix(src).expect("under src/");
            let mut parts: Vec<String> = rel.iter().map(|s| s.to_str().expect("UTF-8 file names").to_owned()).collect();
            let name = parts.pop().expect("a file name");
            let stem = name.strip_suffix(".rs").expect(".rs").to_owned();
            let is_root = stem == "mod" || (stem == "lib" && parts.is_empty());
            let mut module = parts.clone();
            if !is_root {
                module.push(stem);
            }
            let code = std::fs::read_to_string(p).expect("a readable source file");
            File {
                rel: rel.to_str().expect("UTF-8").replace('\\', "/"),
                dir: parts,
                module,
                is_root,
                code: strip(&code),
            }
        })
        .collect()
}

#[test]
fn the_folder_and_file_graphs_are_acyclic() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = load(&src);
    let mut dirs: BTreeSet<Vec<String>> = files.iter().map(|f| f.dir.clone()).collect();
    dirs.insert(Vec::new());
    let mut failures = String::new();
    let (mut folder_edges, mut file_edges) = (0, 0);
    for dir in &dirs {
        let g = graph(&src, dir, &files);
        let name = if dir.is_empty() { "folder".to_owned() } else { format!("file (src/{})", dir.join("/")) };
        println!("{name} graph: {} nodes, {} edges", g.nodes.len(), g.edge_count());
        for (a, to) in &g.edges {
            println!("  {a} -> {}", to.keys().cloned().collect::<Vec<_>>().join(", "));
        }
        if dir.is_empty() {
            folder_edges = g.edge_count();
        } else {
            file_edges += g.edge_count();
        }
        if let Some(cycle) = g.cycle() {
            failures.push_str(&g.describe(&name, &cycle));
        }
    }
    println!("file graphs: {} folders, {file_edges} edges", dirs.len() - 1);
    assert!(failures.is_empty(), "the module graph has cycles:\n{failures}");
    // The reader must find the crate's structure, or an empty graph would pass.
    assert!(folder_edges > 10, "only {folder_edges} edges between folders: is the reader broken?");
    assert!(file_edges > 10, "only {file_edges} edges between files: is the reader broken?");
}

#[test]
fn the_reader_sees_paths_through_comments_strings_braces_and_inline_modules() {
    let code = r#"
use super::a::X; // super::commented
use crate::{b, c::{self, D, e::F as G}};
const S: &str = "crate::quoted::Path";
const C: char = '{';
fn f<'a>(x: &'a str) -> super::g::H { todo!() }
mod tests {
    use super::*;
    use super::super::i::J;
}
"#;
    let file = File {
        rel: "m/n.rs".into(),
        dir: vec!["m".into()],
        module: vec!["m".into(), "n".into()],
        is_root: false,
        code: strip(code),
    };
    let refs: Vec<String> = references(&file).into_iter().map(|(abs, _, _)| abs.join("::")).collect();
    assert_eq!(refs, ["m::a::X", "b", "c", "c::D", "c::e::F", "m::g::H", "m::i::J"]);
}
