//! The shader library: embedded sources, optional disk roots, and hot reload.
//!
//! Shaders are embedded with `include_str!` and registered under logical names such as
//! `"bloom/bloom.glsl"`. When a disk root is added (the crate's source folder when it exists at
//! run time, or `--shader-dir`), the same names are read from disk instead and the files are
//! watched: [`ShaderLibrary::poll`] (once per frame) recompiles every program whose files
//! changed. A failed reload keeps the last good program and logs the error with `file:line`.
//! The library is stored per context ([`Context::shaders`]); the context itself knows nothing of
//! it, so the modules depend one way: `shader_lib` → `program` → `context`.
//!
//! With `GLFX_SHADER_DUMP=DIR` in the environment every program built writes each stage's final
//! source (the one handed to the driver) to `DIR`, so that a second compiler can check exactly
//! the variants a run built (`scripts/glsl_validate.sh` runs the Khronos reference front end).

use std::cell::{Cell, Ref, RefCell};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::{Rc, Weak};
use std::time::SystemTime;

use crate::context::Context;
use crate::error::Result;
use crate::preprocess::{preprocess, SourceLoader};
use crate::program::Program;

type Stamp = Option<(SystemTime, u64)>;

struct Slot {
    name: String,
    defines: Vec<(String, String)>,
    program: RefCell<Program>,
    files: RefCell<Vec<(PathBuf, Stamp)>>,
    generation: Cell<u32>,
    last_error: RefCell<Option<String>>,
}

/// A program built from a named `.glsl` file and a set of defines. Clones share it; after a
/// successful hot reload every clone sees the new program.
#[derive(Clone)]
pub struct Shader(Rc<Slot>);

impl Shader {
    /// Builds `name` with `defines` through the context's library (see [`ShaderLibrary::load`]).
    pub fn load(ctx: &Context, name: &str, defines: &[(String, String)]) -> Result<Shader> {
        let lib = ctx.shaders();
        let mut lib = lib.borrow_mut();
        lib.load(ctx, name, defines)
    }

    /// Binds the current program and returns it for setting uniforms.
    pub fn bind(&self) -> Ref<'_, Program> {
        let p = self.0.program.borrow();
        p.bind();
        p
    }

    /// The current program.
    pub fn program(&self) -> Ref<'_, Program> {
        self.0.program.borrow()
    }

    /// Increases by one on every successful reload.
    pub fn generation(&self) -> u32 {
        self.0.generation.get()
    }

    /// The error of the last failed reload, cleared by a successful one.
    pub fn last_error(&self) -> Option<String> {
        self.0.last_error.borrow().clone()
    }

    /// The logical file name.
    pub fn name(&self) -> &str {
        &self.0.name
    }

    /// The defines it was built with (name-value pairs).
    pub fn defines(&self) -> &[(String, String)] {
        &self.0.defines
    }
}

/// What a [`ShaderLibrary::poll`] did for one program.
#[derive(Debug)]
pub struct ReloadEvent {
    /// The logical file name.
    pub name: String,
    /// `Ok` when the new program is in use; `Err` with the mapped log when the old one was kept.
    pub result: std::result::Result<(), String>,
}

/// Embedded sources, disk roots, and the programs built from them.
#[derive(Default)]
pub struct ShaderLibrary {
    embedded: HashMap<String, &'static str>,
    roots: Vec<PathBuf>,
    slots: Vec<Weak<Slot>>,
}

struct Loader<'a> {
    lib: &'a ShaderLibrary,
    read: RefCell<Vec<(PathBuf, Stamp)>>,
}

impl SourceLoader for Loader<'_> {
    fn load(&self, path: &str) -> Option<String> {
        for root in &self.lib.roots {
            let p = root.join(path);
            if let Ok(text) = std::fs::read_to_string(&p) {
                self.read.borrow_mut().push((p.clone(), stamp(&p)));
                return Some(text);
            }
        }
        self.lib.embedded.get(path).map(|s| s.to_string())
    }
}

fn stamp(p: &Path) -> Stamp {
    let m = std::fs::metadata(p).ok()?;
    Some((m.modified().ok()?, m.len()))
}

impl ShaderLibrary {
    /// An empty library.
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers embedded sources under logical names. Re-registering a name replaces it.
    pub fn add_embedded(&mut self, files: &[(&str, &'static str)]) {
        for (name, src) in files {
            self.embedded.insert((*name).to_owned(), src);
        }
    }

    /// Adds a disk root searched before the embedded sources; files found there are watched.
    /// Returns false (and adds nothing) when the folder does not exist.
    pub fn add_root(&mut self, dir: &Path) -> bool {
        if !dir.is_dir() {
            return false;
        }
        if !self.roots.iter().any(|r| r == dir) {
            self.roots.push(dir.to_path_buf());
        }
        true
    }

    /// Puts `dir` first among the roots (`--shader-dir`).
    pub fn set_override_root(&mut self, dir: &Path) {
        self.roots.retain(|r| r != dir);
        self.roots.insert(0, dir.to_path_buf());
    }

    /// The disk roots, in search order.
    pub fn roots(&self) -> &[PathBuf] {
        &self.roots
    }

    fn build(
        &self,
        ctx: &Context,
        name: &str,
        defines: &[(String, String)],
    ) -> Result<(Program, Vec<(PathBuf, Stamp)>)> {
        let loader = Loader { lib: self, read: RefCell::new(Vec::new()) };
        let pre = preprocess(name, &loader, defines);
        let files = loader.read.into_inner();
        match pre {
            Ok(pre) => {
                if let Some(dir) = std::env::var_os("GLFX_SHADER_DUMP") {
                    dump(Path::new(&dir), &pre);
                }
                Program::new(ctx, &pre).map(|p| (p, files))
            }
            Err(e) => Err(e.into()),
        }
    }

    /// Every shader built through this library that is still alive, in the order built
    /// (diagnostics and tests: e.g. checking every program's interface).
    pub fn live(&self) -> Vec<Shader> {
        self.slots.iter().filter_map(Weak::upgrade).map(Shader).collect()
    }

    /// Preprocesses, compiles and links `name` with `defines`, and remembers it for hot reload.
    pub fn load(&mut self, ctx: &Context, name: &str, defines: &[(String, String)]) -> Result<Shader> {
        let (program, files) = self.build(ctx, name, defines)?;
        let slot = Rc::new(Slot {
            name: name.to_owned(),
            defines: defines.to_vec(),
            program: RefCell::new(program),
            files: RefCell::new(files),
            generation: Cell::new(0),
            last_error: RefCell::new(None),
        });
        self.slots.retain(|w| w.strong_count() > 0);
        self.slots.push(Rc::downgrade(&slot));
        Ok(Shader(slot))
    }

    /// Recompiles every live program whose disk files changed since they were read. A failure
    /// keeps the old program, logs the error, and is reported in the returned events.
    pub fn poll(&mut self, ctx: &Context) -> Vec<ReloadEvent> {
        if self.roots.is_empty() {
            return Vec::new();
        }
        self.slots.retain(|w| w.strong_count() > 0);
        let mut events = Vec::new();
        // Programs share files (common/*.glsl): stat each file once per poll.
        let mut stamps: HashMap<PathBuf, Stamp> = HashMap::new();
        let mut current = |p: &Path| *stamps.entry(p.to_path_buf()).or_insert_with(|| stamp(p));
        for slot in self.slots.iter().filter_map(Weak::upgrade) {
            let changed = slot.files.borrow().iter().any(|(p, s)| current(p) != *s);
            if !changed {
                continue;
            }
            let result = match self.build(ctx, &slot.name, &slot.defines) {
                Ok((program, files)) => {
                    *slot.program.borrow_mut() = program;
                    *slot.files.borrow_mut() = files;
                    slot.generation.set(slot.generation.get() + 1);
                    *slot.last_error.borrow_mut() = None;
                    eprintln!("shader reloaded: {}", slot.name);
                    Ok(())
                }
                Err(e) => {
                    let msg = e.to_string();
                    eprintln!("shader reload failed, keeping the last good program:\n{msg}");
                    // Re-stamp so a broken file is reported once, not every frame.
                    for (p, s) in slot.files.borrow_mut().iter_mut() {
                        *s = stamp(p);
                    }
                    *slot.last_error.borrow_mut() = Some(msg.clone());
                    Err(msg)
                }
            };
            events.push(ReloadEvent { name: slot.name.clone(), result });
        }
        events
    }
}

impl Context {
    /// The context's shader library (embedded sources, disk roots, hot reload).
    pub fn shaders(&self) -> Rc<RefCell<ShaderLibrary>> {
        self.extension::<ShaderLibrary>()
    }

    /// Polls the shader library for changed files (call once per frame). Does nothing when the
    /// context was adopted without [`crate::AdoptOptions::hot_reload`].
    pub fn poll_shaders(&self) -> Vec<ReloadEvent> {
        if !self.hot_reload() {
            return Vec::new();
        }
        let lib = self.shaders();
        let mut lib = lib.borrow_mut();
        lib.poll(self)
    }
}

/// Writes each stage of `pre` to `dir` as `NAME-HASH.vert` (`.geom`, `.frag`, `.comp`), the hash
/// of the stage's source telling variants apart. Failures are warnings: the dump is a
/// diagnostic, never a reason for a program not to build.
fn dump(dir: &Path, pre: &crate::preprocess::Preprocessed) {
    use crate::preprocess::Stage;
    use std::hash::{Hash, Hasher};
    let stem: String = pre.name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    for st in &pre.stages {
        let ext = match st.stage {
            Stage::Vertex => "vert",
            Stage::Geometry => "geom",
            Stage::Fragment => "frag",
            Stage::Compute => "comp",
        };
        let mut h = std::collections::hash_map::DefaultHasher::new();
        st.source.hash(&mut h);
        let path = dir.join(format!("{stem}-{:016x}.{ext}", h.finish()));
        if let Err(e) = std::fs::create_dir_all(dir).and_then(|_| std::fs::write(&path, &st.source)) {
            eprintln!("warning: GLFX_SHADER_DUMP: cannot write {}: {e}", path.display());
        }
    }
}
