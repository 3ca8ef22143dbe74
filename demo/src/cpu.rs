//! The CPU a benchmark ran on: llvmpipe's costs differ between CPUs (AVX2 gathers are slow on
//! AMD Zen, for one), so every figure `glfx bench` prints names it.

use serde::Serialize;

/// Model, core count and vector ISA of this machine.
#[derive(Clone, Debug, Serialize)]
pub struct CpuInfo {
    /// The model name (`/proc/cpuinfo`'s `model name`, `PROCESSOR_IDENTIFIER` on Windows), or
    /// `"unknown"`.
    pub model: String,
    /// Logical CPUs this process may run on.
    pub cores: usize,
    /// The vector extensions llvmpipe can use, widest last (e.g. `["SSE4.2", "AVX", "AVX2",
    /// "FMA"]`); `AVX-512F` when present.
    pub isa: Vec<&'static str>,
}

impl CpuInfo {
    /// Reads this machine's.
    pub fn detect() -> CpuInfo {
        CpuInfo {
            model: model_name().unwrap_or_else(|| "unknown".into()),
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            isa: isa(),
        }
    }

    /// `AMD EPYC, 2 cores, SSE4.2 AVX AVX2 FMA, no AVX-512`.
    pub fn summary(&self) -> String {
        let avx512 = if self.isa.contains(&"AVX-512F") { "" } else { ", no AVX-512" };
        format!("{}, {} cores, {}{avx512}", self.model, self.cores, self.isa.join(" "))
    }
}

fn model_name() -> Option<String> {
    if let Ok(text) = std::fs::read_to_string("/proc/cpuinfo") {
        return model_from_cpuinfo(&text);
    }
    std::env::var("PROCESSOR_IDENTIFIER").ok().map(|s| s.trim().to_owned()).filter(|s| !s.is_empty())
}

/// The first `model name` line of a `/proc/cpuinfo` text.
fn model_from_cpuinfo(text: &str) -> Option<String> {
    text.lines()
        .filter_map(|l| l.split_once(':'))
        .find(|(k, _)| k.trim() == "model name")
        .map(|(_, v)| v.split_whitespace().collect::<Vec<_>>().join(" "))
        .filter(|v| !v.is_empty())
}

#[cfg(target_arch = "x86_64")]
fn isa() -> Vec<&'static str> {
    let mut v = Vec::new();
    for (name, present) in [
        ("SSE4.2", std::arch::is_x86_feature_detected!("sse4.2")),
        ("AVX", std::arch::is_x86_feature_detected!("avx")),
        ("AVX2", std::arch::is_x86_feature_detected!("avx2")),
        ("FMA", std::arch::is_x86_feature_detected!("fma")),
        ("AVX-512F", std::arch::is_x86_feature_detected!("avx512f")),
    ] {
        if present {
            v.push(name);
        }
    }
    v
}

#[cfg(not(target_arch = "x86_64"))]
fn isa() -> Vec<&'static str> {
    Vec::new()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_name_comes_from_the_first_model_line() {
        let text = "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel\t\t: 1\nmodel name\t: AMD EPYC  7B13\n\nprocessor\t: 1\nmodel name\t: other\n";
        assert_eq!(model_from_cpuinfo(text).as_deref(), Some("AMD EPYC 7B13"));
        assert_eq!(model_from_cpuinfo("processor : 0\n"), None);
    }

    #[test]
    fn summary_says_when_avx512_is_missing() {
        let c = CpuInfo { model: "AMD EPYC".into(), cores: 2, isa: vec!["AVX", "AVX2"] };
        assert_eq!(c.summary(), "AMD EPYC, 2 cores, AVX AVX2, no AVX-512");
        let c = CpuInfo { isa: vec!["AVX2", "AVX-512F"], ..c };
        assert_eq!(c.summary(), "AMD EPYC, 2 cores, AVX2 AVX-512F");
    }

    #[test]
    fn this_machine_has_a_core_and_a_name() {
        let c = CpuInfo::detect();
        assert!(c.cores >= 1 && !c.model.is_empty());
    }
}
