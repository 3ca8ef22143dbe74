//! The crate docs' "One shape" list is honest, read from the sources (no GL).
//!
//! Every `impl` block under `src/` whose `pub fn new` takes the context first is a type that
//! hosts build. It has the one shape when its block has, with whitespace collapsed and
//! parameter names ignored:
//! - `pub fn new(ctx: &Context, size: (u32, u32), settings: S) -> Result<T>` for some `S`;
//! - `pub fn resize(&mut self, size: (u32, u32)) -> Result<()>`;
//! - `pub fn set_settings(&mut self, settings: S) -> Result<()>` with the same `S`;
//! - `pub fn apply(&mut self, input: &I, output: &Framebuffer) -> Result<()>` for some `I`.
//!
//! A type without the shape must be named in the list after "Where a type whose `new` takes
//! the context departs from the shape" in `src/lib.rs` (as `` `module::Type` `` or a method of
//! it), and a type built from a context that is named there must lack the shape (the list also
//! names other types, settings and inputs, which are not checked).

use std::collections::BTreeSet;
use std::path::Path;

/// One `impl Type` block: the type, where it is, and its text with whitespace collapsed.
struct Block {
    ty: String,
    file: String,
    text: String,
}

fn collapse(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ").replace("( ", "(").replace(" )", ")").replace(",)", ")")
}

/// The `impl` blocks of a file: from a line starting `impl` to the next line that is `}`.
fn blocks(file: &str, src: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut lines = src.lines();
    while let Some(line) = lines.next() {
        let Some(rest) = line.strip_prefix("impl") else { continue };
        if rest.contains(" for ") || !(rest.starts_with(' ') || rest.starts_with('<')) {
            continue;
        }
        // `impl<'a> Name<'a> {` or `impl Name {`: the first identifier after the generics.
        let rest = if rest.starts_with('<') { &rest[rest.find('>').map_or(0, |i| i + 1)..] } else { rest };
        let ty: String = rest.trim_start().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        let body: Vec<&str> = lines.by_ref().take_while(|l| *l != "}").collect();
        out.push(Block { ty, file: file.to_owned(), text: collapse(&body.join("\n")) });
    }
    out
}

fn sources(dir: &Path, out: &mut Vec<(String, String)>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push((p.display().to_string(), std::fs::read_to_string(&p).unwrap()));
        }
    }
}

/// The parameter types and return type of `pub fn name(...)` in `text` (collapsed), names
/// dropped: `(["&mut self", "(u32, u32)"], "Result<()>")`.
fn signature(text: &str, name: &str) -> Option<(Vec<String>, String)> {
    let head = format!("pub fn {name}(");
    let at = text.find(&head)? + head.len();
    let (mut depth, mut end) = (1, None);
    for (i, c) in text[at..].char_indices() {
        depth += match c {
            '(' | '<' | '[' => 1,
            ')' | '>' | ']' if !text[at..at + i].ends_with('-') => -1,
            _ => 0,
        };
        if depth == 0 {
            end = Some(at + i);
            break;
        }
    }
    let end = end?;
    let (mut params, mut depth, mut cur) = (Vec::new(), 0, String::new());
    let mut prev = ' ';
    for c in text[at..end].chars() {
        let arrow = c == '>' && prev == '-';
        prev = c;
        match c {
            '(' | '<' | '[' => depth += 1,
            ')' | '>' | ']' if !arrow => depth -= 1,
            ',' if depth == 0 => {
                params.push(std::mem::take(&mut cur));
                continue;
            }
            _ => {}
        }
        cur.push(c);
    }
    params.push(cur);
    let types = params
        .iter()
        .map(|p| p.trim())
        .filter(|p| !p.is_empty())
        .map(|p| p.split_once(": ").map_or(p, |(_, t)| t).trim().to_owned())
        .collect();
    let rest = text[end + 1..].trim_start();
    let ret = rest
        .strip_prefix("-> ")
        .map_or("", |r| r[..r.find(" {").or_else(|| r.find(" where")).unwrap_or(r.len())].trim());
    Some((types, ret.to_owned()))
}

fn has_shape(b: &Block) -> bool {
    let Some((new, ret)) = signature(&b.text, "new") else { return false };
    let [ctx, size, settings] = new.as_slice() else { return false };
    let resize = signature(&b.text, "resize");
    let set = signature(&b.text, "set_settings");
    let apply = signature(&b.text, "apply");
    let unit = || "Result<()>".to_owned();
    (ctx, size, ret.as_str())
        == (&"&Context".to_owned(), &"(u32, u32)".to_owned(), format!("Result<{}>", b.ty).as_str())
        && resize == Some((vec!["&mut self".into(), "(u32, u32)".into()], unit()))
        && set == Some((vec!["&mut self".into(), settings.clone()], unit()))
        && apply.is_some_and(|(p, r)| {
            p.len() == 3 && p[0] == "&mut self" && p[1].starts_with('&') && p[2] == "&Framebuffer" && r == unit()
        })
}

/// The types the crate docs list as departing from the shape: the links from the heading
/// sentence to the end of its paragraph of `//!` lines.
fn listed(lib: &str) -> BTreeSet<String> {
    let doc: Vec<&str> = lib.lines().filter_map(|l| l.strip_prefix("//!")).map(str::trim).collect();
    let doc = doc.join("\n");
    let paragraph = doc
        .split("\n\n")
        .map(collapse)
        .find(|p| p.contains("Where a type whose `new` takes the context departs"))
        .expect("the list's heading sentence in src/lib.rs");
    let list = &paragraph[paragraph.find("Where a type").unwrap()..];
    let mut out = BTreeSet::new();
    for item in list.split('`').skip(1).step_by(2) {
        // `shadow::ShadowMap` or `flare::Flare::query_visibility`: the last capitalised segment.
        let ty = item.split("::").skip(1).filter(|p| p.starts_with(|c: char| c.is_ascii_uppercase())).last();
        out.extend(ty.map(str::to_owned));
    }
    out
}

#[test]
fn every_type_has_the_one_shape_or_is_listed_with_its_reason() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let built: Vec<Block> =
        files.iter().flat_map(|(f, s)| blocks(f, s)).filter(|b| b.text.contains("pub fn new(ctx: &Context")).collect();
    assert!(built.len() >= 20, "found only {} types built from a context", built.len());
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let listed = listed(&lib);
    let mut errors = Vec::new();
    for b in &built {
        match (has_shape(b), listed.contains(&b.ty)) {
            (false, false) => {
                errors.push(format!("{} ({}) departs from the one shape and is not listed", b.ty, b.file))
            }
            (true, true) => errors.push(format!("{} ({}) has the one shape but is listed as departing", b.ty, b.file)),
            _ => {}
        }
    }
    assert!(errors.is_empty(), "src/lib.rs's one-shape list:\n  {}", errors.join("\n  "));
}

#[test]
fn the_reader_tells_shapes_apart() {
    let shaped = "impl Fx {\n    pub fn new(ctx: &Context, size: (u32, u32), settings: FxSettings) -> Result<Fx> {\n    }\n    \
        pub fn resize(&mut self, size: (u32, u32)) -> Result<()> {}\n    pub fn set_settings(&mut self, settings: FxSettings) -> Result<()> {}\n    \
        pub fn apply(\n        &mut self,\n        input: &Texture2D,\n        output: &Framebuffer,\n    ) -> Result<()> {}\n}\n";
    let b = &blocks("fx.rs", shaped)[0];
    assert_eq!(b.ty, "Fx");
    assert!(has_shape(b), "{}", b.text);
    let renamed = shaped
        .replace("input: &Texture2D", "depth: &Texture2D")
        .replace("size: (u32, u32), settings", "_size: (u32, u32), settings");
    assert!(has_shape(&blocks("fx.rs", &renamed)[0]), "parameter names do not matter");
    let closure = shaped.replace("input: &Texture2D", "input: &impl Fn(u32) -> u32");
    assert!(has_shape(&blocks("fx.rs", &closure)[0]), "an arrow inside a parameter type");
    let by_value = shaped.replace("input: &Texture2D", "input: Texture2D");
    assert!(!has_shape(&blocks("fx.rs", &by_value)[0]));
    let extra_arg = shaped.replace("input: &Texture2D,", "input: &Texture2D, gamma: f32,");
    assert!(!has_shape(&blocks("fx.rs", &extra_arg)[0]));
    let no_size =
        shaped.replace("size: (u32, u32), settings: FxSettings) -> Result<Fx>", "settings: FxSettings) -> Result<Fx>");
    assert!(!has_shape(&blocks("fx.rs", &no_size)[0]));
    let generic = shaped.replace("impl Fx {", "impl<'a> Fx<'a> {");
    assert_eq!(blocks("fx.rs", &generic)[0].ty, "Fx");
    assert!(blocks("fx.rs", &shaped.replace("impl Fx {", "impl Drop for Fx {")).is_empty());
    let lib = "//! [`z::Zeta`]. Where a type whose `new` takes the\n//! context departs from the shape:\n//! - [`a::Alpha`] and [`b::Beta::go`] ...\n//!\n//! [`c::Gamma`]";
    assert_eq!(listed(lib), BTreeSet::from(["Alpha".to_owned(), "Beta".to_owned()]));
    let nested = "//! Where a type whose `new` takes the context departs:\n//! - [`a::inner::Delta`] and `e`\n//!\n";
    assert_eq!(listed(nested), BTreeSet::from(["Delta".to_owned()]));
}
