//! `#include` expansion and the line-level helpers of the preprocessor.

use super::{syntax, PreprocessError, SourceLoader, MAX_INCLUDE_DEPTH, MAX_STAGE_BYTES};
use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;
use std::rc::Rc;

/// State shared by all stages of one `preprocess` call: the loader and the files read so far.
pub(super) struct Ctx<'a> {
    pub(super) loader: &'a dyn SourceLoader,
    pub(super) cache: HashMap<String, Rc<str>>,
    pub(super) files_read: Vec<String>,
}

/// The output of one stage: its source, its source-string table and its `#pragma once` files.
pub(super) struct Emit {
    pub(super) source: String,
    pub(super) files: Vec<String>,
    pub(super) once: HashSet<String>,
}

impl Ctx<'_> {
    /// Loads `path` once per `preprocess` call; `from` is the `#include`'s file and line.
    pub(super) fn load(&mut self, path: &str, from: Option<(&str, u32)>) -> Result<Rc<str>, PreprocessError> {
        if let Some(text) = self.cache.get(path) {
            return Ok(text.clone());
        }
        let Some(text) = self.loader.load(path) else {
            let included_from = from.map(|(f, l)| (f.to_string(), l));
            return Err(PreprocessError::NotFound { file: path.to_string(), included_from });
        };
        let text: Rc<str> = text.into();
        self.files_read.push(path.to_string());
        self.cache.insert(path.to_string(), text.clone());
        Ok(text)
    }

    /// Emits `lines` of `file` (the first being line `first`), expanding includes. `stack` is
    /// the include chain down to `file`, inclusive.
    pub(super) fn expand(
        &mut self,
        out: &mut Emit,
        stack: &mut Vec<String>,
        file: &str,
        first: u32,
        lines: &[&str],
    ) -> Result<(), PreprocessError> {
        if lines.is_empty() {
            return Ok(());
        }
        let index = out.files.iter().position(|f| f == file).unwrap_or_else(|| {
            out.files.push(file.to_string());
            out.files.len() - 1
        });
        writeln!(out.source, "{}", super::line_directive(index, first)).unwrap();
        // Once an include has been expanded here, every `#else`, `#elif` and `#endif` is
        // followed by a `#line`: the driver skips the directives inside a branch it drops, the
        // include's own `#line`s and the one back to this file with them, so without it the
        // lines after the conditional would be numbered from before the include.
        let mut included = false;
        for (i, line) in lines.iter().enumerate() {
            let n = first + i as u32;
            if out.source.len() > MAX_STAGE_BYTES {
                // A file included many times over (a diamond without `#pragma once`) grows
                // exponentially with the depth.
                let msg = format!("the expanded stage exceeds {MAX_STAGE_BYTES} bytes: is a file included many times without #pragma once?");
                return Err(syntax(file, n, msg));
            }
            let d = directive(line);
            if directive_is(d, "version") {
                let msg = "remove #version, the preprocessor prepends it";
                return Err(syntax(file, n, msg));
            }
            if stack.len() > 1 && is_marker_like(line.trim()) {
                let msg = format!("section marker {} in an included file", line.trim());
                return Err(syntax(file, n, msg));
            }
            if is_pragma_once(line) {
                out.source.push('\n');
                continue;
            }
            if !directive_is(d, "include") {
                out.source.push_str(line);
                out.source.push('\n');
                if included && ["else", "elif", "endif"].iter().any(|w| directive_is(d, w)) {
                    writeln!(out.source, "{}", super::line_directive(index, n + 1)).unwrap();
                }
                continue;
            }
            let arg = d["include".len()..].trim();
            let arg = arg.split_once("//").map_or(arg, |(a, _)| a).trim_end();
            let Some(rel) =
                arg.strip_prefix('"').and_then(|a| a.strip_suffix('"')).filter(|p| !p.is_empty() && !p.contains('"'))
            else {
                return Err(syntax(file, n, "malformed #include, expected #include \"path\""));
            };
            let dir = file.rsplit_once('/').map_or("", |(d, _)| d);
            let Some(target) = normalize(&format!("{dir}/{rel}")) else {
                let msg = format!("include path \"{rel}\" leaves the shader root");
                return Err(syntax(file, n, msg));
            };
            if stack.contains(&target) {
                let mut chain = stack.clone();
                chain.push(target);
                let (file, line) = (file.to_string(), n);
                return Err(PreprocessError::IncludeCycle { chain, file, line });
            }
            if stack.len() >= MAX_INCLUDE_DEPTH {
                return Err(syntax(file, n, format!("includes nested deeper than {MAX_INCLUDE_DEPTH} files")));
            }
            let text = self.load(&target, Some((file, n)))?;
            if out.once.contains(&target) {
                out.source.push('\n'); // keeps the following lines' numbers
                continue;
            }
            let lines_of_target: Vec<&str> = text.lines().collect();
            if lines_of_target.iter().any(|l| is_pragma_once(l)) {
                out.once.insert(target.clone());
            }
            stack.push(target.clone());
            self.expand(out, stack, &target, 1, &lines_of_target)?;
            stack.pop();
            included = true;
            writeln!(out.source, "{}", super::line_directive(index, n + 1)).unwrap();
        }
        Ok(())
    }
}

/// The text after the `#` of a directive line (`""` for other lines).
fn directive(line: &str) -> &str {
    line.trim().strip_prefix('#').map_or("", str::trim_start)
}

/// Whether `directive` (the text after `#`) is the directive `word`.
fn directive_is(directive: &str, word: &str) -> bool {
    directive
        .strip_prefix(word)
        .is_some_and(|rest| rest.is_empty() || rest.starts_with(|c: char| c.is_whitespace() || c == '"' || c == '<'))
}

fn is_pragma_once(line: &str) -> bool {
    let d = directive(line);
    directive_is(d, "pragma") && d["pragma".len()..].trim() == "once"
}

/// `#WORD` in upper case: a section marker (GLSL directives are lower case).
pub(super) fn is_marker_like(trimmed: &str) -> bool {
    trimmed.strip_prefix('#').is_some_and(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_uppercase() || c == '_'))
}

/// Normalises `./a/b/../c` to `a/c`; `None` if `..` leaves the root or nothing is left.
pub(super) fn normalize(path: &str) -> Option<String> {
    let mut parts: Vec<&str> = Vec::new();
    for part in path.split('/') {
        match part {
            "" | "." => {}
            ".." => {
                parts.pop()?;
            }
            p => parts.push(p),
        }
    }
    (!parts.is_empty()).then(|| parts.join("/"))
}
