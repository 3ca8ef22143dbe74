//! The shader preprocessor: splits one `.glsl` file into stages, resolves `#include`s, injects
//! `#version 430 core` and defines, and maps driver log lines back to `file.glsl:LINE`.
//!
//! A file holds a common prelude (the lines before the first marker) and then sections introduced
//! by marker lines `#VERTEX`, `#GEOMETRY` (optional) and `#FRAGMENT`, or `#COMPUTE` alone. Each
//! stage's source is: `#version 430 core`, `#define STAGE_<NAME>`, the defines, the prelude, the
//! section body. `#include "path.glsl"` is resolved relative to the including file, recursively;
//! a file containing `#pragma once` is included at most once per stage.
//!
//! GLSL's `#line N S` only takes an integer source string `S`, so every stage keeps a table of
//! file names ([`StageSource::files`], index 0 being the injected header `<defines>`) and a
//! `#line` directive is emitted after every injected chunk and include boundary. A `#line N`
//! makes the *next* line line `N` (GLSL 3.30+ and Mesa semantics).
//!
//! The preprocessor is a pure function of its [`SourceLoader`]: no file system access here.

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

mod include;
mod log;
#[cfg(test)]
mod tests;

use include::{is_marker_like, normalize, Ctx, Emit};

/// Name of the pseudo-file (source string 0) holding the injected `#version` and `#define` lines.
pub const HEADER_FILE: &str = "<defines>";

/// Reads shader files by logical, `/`-separated name such as `"pbr/pbr.glsl"`.
pub trait SourceLoader {
    /// The text of `path`, or `None` if there is no such file.
    fn load(&self, path: &str) -> Option<String>;
}

impl SourceLoader for HashMap<String, String> {
    fn load(&self, path: &str) -> Option<String> {
        self.get(path).cloned()
    }
}

impl<F: Fn(&str) -> Option<String>> SourceLoader for F {
    fn load(&self, path: &str) -> Option<String> {
        self(path)
    }
}

/// A shader stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Vertex shader, section `#VERTEX`.
    Vertex,
    /// Geometry shader, section `#GEOMETRY`.
    Geometry,
    /// Fragment shader, section `#FRAGMENT`.
    Fragment,
    /// Compute shader, section `#COMPUTE`.
    Compute,
}

impl Stage {
    /// All stages, in pipeline order (the order of [`Preprocessed::stages`]).
    pub const ALL: [Stage; 4] = [Stage::Vertex, Stage::Geometry, Stage::Fragment, Stage::Compute];

    /// The upper-case name: `"VERTEX"`, `"GEOMETRY"`, `"FRAGMENT"`, `"COMPUTE"`.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Vertex => "VERTEX",
            Stage::Geometry => "GEOMETRY",
            Stage::Fragment => "FRAGMENT",
            Stage::Compute => "COMPUTE",
        }
    }

    /// The stage whose marker line is `trimmed` (`"#VERTEX"` etc.).
    pub fn from_marker(trimmed: &str) -> Option<Stage> {
        let name = trimmed.strip_prefix('#')?;
        Stage::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// The preprocessed source of one stage.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StageSource {
    /// Which stage this is.
    pub stage: Stage,
    /// The complete GLSL source, starting with `#version 430 core`.
    pub source: String,
    /// Source-string table of the `#line` directives: `files[i]` is the file of source string
    /// `i`. `files[0]` is [`HEADER_FILE`], `files[1]` the top-level file.
    pub files: Vec<String>,
}

/// The largest expanded source of one stage (1 MiB; all of glfx's shaders together are 40 KB). Past it,
/// preprocessing fails instead of exhausting memory on an include graph that fans out.
pub const MAX_STAGE_BYTES: usize = 1 << 20;

/// The deepest `#include` nesting accepted.
pub const MAX_INCLUDE_DEPTH: usize = 32;

/// Every `#line` encodes its file in the line number too: file `k`, line `n` is emitted as
/// `#line k*LINE_STRIDE+n k`. Mesa reports the wrong source-string number for many errors
/// (always 0), but keeps line numbers right, so the mapping reads the file from the line.
pub const LINE_STRIDE: u32 = 100_000;

/// The `#line` directive that makes the next line `line` of file `index`.
pub(crate) fn line_directive(index: usize, line: u32) -> String {
    format!("#line {} {index}", index as u32 * LINE_STRIDE + line)
}

impl StageSource {
    /// Maps a driver-reported `(source string, line)` to `(file name, line)`.
    pub fn map_location(&self, file_index: u32, line: u32) -> (String, u32) {
        // Line numbers carry the file index (see [`LINE_STRIDE`]); the driver's source-string
        // number is only a fallback for lines below the stride.
        let (file_index, line) =
            if line >= LINE_STRIDE { (line / LINE_STRIDE, line % LINE_STRIDE) } else { (file_index, line) };
        let file = match self.files.get(file_index as usize) {
            Some(f) => f.clone(),
            None => format!("<source {file_index}>"),
        };
        (file, line)
    }

    /// Rewrites each driver log line that carries a location (Mesa `0:12(5): error: x`, NVIDIA
    /// `0(12) : error C0000: x`, AMD/Intel `ERROR: 0:12: x`) to `file.glsl:12: message`.
    /// Other lines pass through unchanged.
    pub fn map_log(&self, log: &str) -> String {
        let mut out = String::with_capacity(log.len() + 64);
        for (i, line) in log.lines().enumerate() {
            if i > 0 {
                out.push('\n');
            }
            match log::parse_location(line) {
                Some((severity, src, ln, rest)) => {
                    let (file, ln) = self.map_location(src, ln);
                    match severity {
                        Some(sev) => write!(out, "{file}:{ln}: {sev}: {rest}"),
                        None => write!(out, "{file}:{ln}: {rest}"),
                    }
                    .unwrap();
                }
                None => out.push_str(line),
            }
        }
        if log.ends_with('\n') {
            out.push('\n');
        }
        out
    }
}

/// A preprocessed shader file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Preprocessed {
    /// The (normalised) name of the top-level file.
    pub name: String,
    /// The stages, in pipeline order: vertex, optional geometry, fragment; or compute alone.
    pub stages: Vec<StageSource>,
    /// Every file read, the top-level one first, then in order of first inclusion, without
    /// duplicates: the files hot reload must watch.
    pub files_read: Vec<String>,
}

impl Preprocessed {
    /// The source of stage `s`, if the file has it.
    pub fn stage(&self, s: Stage) -> Option<&StageSource> {
        self.stages.iter().find(|st| st.stage == s)
    }

    /// Same as [`Preprocessed::files_read`].
    pub fn dependencies(&self) -> &[String] {
        &self.files_read
    }
}

/// Why preprocessing failed. Every message names the file and, where there is one, the line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PreprocessError {
    /// A file could not be loaded.
    #[error("{}", not_found_message(.file, .included_from))]
    NotFound {
        /// The file that was not found.
        file: String,
        /// The file and line of the `#include`, `None` for the top-level file.
        included_from: Option<(String, u32)>,
    },
    /// An `#include` would include a file that is already being included.
    #[error("{file}:{line}: include cycle: {}", .chain.join(" -> "))]
    IncludeCycle {
        /// The include chain, from the top-level file to the repeated file.
        chain: Vec<String>,
        /// The file holding the `#include` that closes the cycle.
        file: String,
        /// The line of that `#include`.
        line: u32,
    },
    /// Malformed input: bad markers or sections, a `#version` line, a bad `#include`.
    #[error("{file}:{line}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// The 1-based line.
        line: u32,
        /// What is wrong.
        message: String,
    },
    /// A define's name is not an identifier or its value spans lines.
    #[error("{HEADER_FILE}: invalid define {name:?}: {message}")]
    InvalidDefine {
        /// The define's name.
        name: String,
        /// What is wrong.
        message: String,
    },
}

fn not_found_message(file: &str, from: &Option<(String, u32)>) -> String {
    match from {
        Some((f, l)) => format!("{f}:{l}: included file \"{file}\" not found"),
        None => format!("{file}: shader file not found"),
    }
}

const NO_SECTIONS: &str = "no stage sections: expected #VERTEX and #FRAGMENT, or #COMPUTE";
const MARKERS: &str = "expected #VERTEX, #GEOMETRY, #FRAGMENT or #COMPUTE";

fn syntax(file: &str, line: u32, message: impl Into<String>) -> PreprocessError {
    let (file, message) = (file.to_string(), message.into());
    PreprocessError::Syntax { file, line, message }
}

/// `#version 430 core` and one `#define NAME VALUE` per define (an empty value gives
/// `#define NAME`); names must be identifiers and values single lines.
fn define_header(defines: &[(String, String)]) -> Result<String, PreprocessError> {
    let mut header = String::from("#version 430 core\n");
    for (k, v) in defines {
        let mut chars = k.chars();
        let ident = chars.next().is_some_and(|c| c == '_' || c.is_ascii_alphabetic())
            && chars.all(|c| c == '_' || c.is_ascii_alphanumeric());
        let problem = if !ident {
            "the name must be an identifier"
        } else if v.contains(['\n', '\r']) {
            "the value must be a single line"
        } else {
            let sep = if v.is_empty() { "" } else { " " };
            writeln!(header, "#define {k}{sep}{v}").unwrap();
            continue;
        };
        let (name, message) = (k.clone(), problem.to_string());
        return Err(PreprocessError::InvalidDefine { name, message });
    }
    Ok(header)
}

/// A section: (stage, marker line, body start index, body end index).
type Section = (Stage, u32, usize, usize);

/// Splits `lines` into the prelude's end index and the sections, in file order.
fn split_sections(root: &str, lines: &[&str]) -> Result<(usize, Vec<Section>), PreprocessError> {
    let mut sections: Vec<Section> = Vec::new();
    let mut prelude_end = lines.len();
    for (i, line) in lines.iter().enumerate() {
        let (trimmed, n) = (line.trim(), i as u32 + 1);
        let Some(stage) = Stage::from_marker(trimmed) else {
            if is_marker_like(trimmed) {
                let msg = format!("unknown section marker {trimmed}, {MARKERS}");
                return Err(syntax(root, n, msg));
            }
            continue;
        };
        if let Some(&(_, first, _, _)) = sections.iter().find(|s| s.0 == stage) {
            let msg = format!("duplicate #{} section (first at line {first})", stage.name());
            return Err(syntax(root, n, msg));
        }
        match sections.last_mut() {
            Some(last) => last.3 = i,
            None => prelude_end = i,
        }
        sections.push((stage, n, i + 1, lines.len()));
    }
    Ok((prelude_end, sections))
}

/// Either compute alone, or vertex + fragment with an optional geometry stage.
fn check_stages(root: &str, sections: &[Section]) -> Result<(), PreprocessError> {
    let line_of = |s: Stage| sections.iter().find(|x| x.0 == s).map(|x| x.1);
    let problem = match (line_of(Stage::Vertex), line_of(Stage::Fragment)) {
        _ if sections.is_empty() => Some((1, NO_SECTIONS)),
        _ if line_of(Stage::Compute).is_some() => {
            (sections.len() > 1).then(|| (sections[1].1, "#COMPUTE cannot be combined with other stages"))
        }
        (Some(_), Some(_)) => None,
        (Some(l), None) => Some((l, "#VERTEX section has no #FRAGMENT section")),
        (None, Some(l)) => Some((l, "#FRAGMENT section has no #VERTEX section")),
        (None, None) => Some((sections[0].1, "#GEOMETRY section needs #VERTEX and #FRAGMENT")),
    };
    match problem {
        Some((line, message)) => Err(syntax(root, line, message)),
        None => Ok(()),
    }
}

/// Preprocesses the file `name` (read through `loader`) into its stages, injecting
/// `#define NAME VALUE` for each of `defines` (an empty value gives `#define NAME`).
pub fn preprocess(
    name: &str,
    loader: &dyn SourceLoader,
    defines: &[(String, String)],
) -> Result<Preprocessed, PreprocessError> {
    let header = define_header(defines)?;
    let Some(root) = normalize(name) else {
        let file = name.to_string();
        return Err(PreprocessError::NotFound { file, included_from: None });
    };
    let mut ctx = Ctx { loader, cache: HashMap::new(), files_read: Vec::new() };
    let text = ctx.load(&root, None)?;
    let lines: Vec<&str> = text.lines().collect();
    let (prelude_end, mut sections) = split_sections(&root, &lines)?;
    check_stages(&root, &sections)?;
    sections.sort_by_key(|s| Stage::ALL.iter().position(|&x| x == s.0));

    let mut stages = Vec::with_capacity(sections.len());
    for &(stage, marker, start, end) in &sections {
        let stage_define = format!("\n#define STAGE_{}\n", stage.name());
        let mut out = Emit {
            source: header.replacen('\n', &stage_define, 1),
            files: vec![HEADER_FILE.to_string()],
            once: HashSet::new(),
        };
        let mut stack = vec![root.clone()];
        ctx.expand(&mut out, &mut stack, &root, 1, &lines[..prelude_end])?;
        ctx.expand(&mut out, &mut stack, &root, marker + 1, &lines[start..end])?;
        let (source, files) = (out.source, out.files);
        stages.push(StageSource { stage, source, files });
    }
    let files_read = ctx.files_read;
    Ok(Preprocessed { name: root, stages, files_read })
}
