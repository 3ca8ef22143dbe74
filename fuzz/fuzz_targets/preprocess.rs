//! The shader preprocessor over an `#include` graph built from the input: the bytes are split
//! at NUL into up to 16 files. A file whose first line is `//name: PATH` is stored under PATH,
//! else as `f<i>.glsl`; file 0 is the top-level one. A last part starting with `//defines`
//! gives `NAME=VALUE` defines, one a line.
#![no_main]

use std::collections::HashMap;

use glfx_gl::preprocess::{preprocess, Stage};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut files: HashMap<String, String> = HashMap::new();
    let mut defines = Vec::new();
    let mut root = String::from("f0.glsl");
    for (i, part) in text.split('\0').take(16).enumerate() {
        if let Some(list) = part.strip_prefix("//defines") {
            for line in list.lines() {
                let (k, v) = line.split_once('=').unwrap_or((line, ""));
                defines.push((k.to_string(), v.to_string()));
            }
            continue;
        }
        let name = match part.lines().next().and_then(|l| l.strip_prefix("//name: ")) {
            Some(n) => n.trim().to_string(),
            None => format!("f{i}.glsl"),
        };
        if i == 0 {
            root = name.clone();
        }
        files.insert(name, part.to_string());
    }
    let Ok(pre) = preprocess(&root, &files, &defines) else {
        return;
    };
    assert!(!pre.stages.is_empty());
    for st in &pre.stages {
        assert!(st.source.starts_with("#version 430 core\n"), "{:?}", st.stage);
        assert_eq!(st.files[0], glfx_gl::preprocess::HEADER_FILE);
        // Map a driver log of every shape back; must not panic for any numbers.
        let log = "0:1(1): error: x\n0(4294967295) : error C0000: y\nERROR: 7:100001: z\n";
        let _ = st.map_log(log);
        let _ = st.map_location(u32::MAX, u32::MAX);
    }
    assert!(pre.stage(Stage::Vertex).is_some() || pre.stage(Stage::Compute).is_some());
});
