//! Allocator tuning for software GL (Mesa's llvmpipe) on glibc.
//!
//! glibc hands memory back to the OS whenever more than `M_TRIM_THRESHOLD` (128 KiB) at the top
//! of the heap is free. llvmpipe frees the bins of a rendered scene when a pass finishes and
//! allocates them again for the next one, so with the default threshold every frame of the
//! 194k-triangle bench scene faulted about 7,000 pages (28 MiB) back in: 450k page faults in a
//! 60-frame bench run. With the threshold at 256 MiB the same run takes 26k
//! (`perf stat -e page-faults glfx bench --scene spheres --only-selected --preset medium
//! --lod 0 --effects shadows --dynamic-shadows --frames 40`; docs/PERFORMANCE.md has the frame
//! times). This is the application's choice, not the library's: `glfx-effects` never touches the
//! process allocator, and docs/HOST.md tells hosts on llvmpipe how to do the same.
//!
//! A `MALLOC_TRIM_THRESHOLD_` in the environment wins (glibc reads it at start-up), and
//! `GLFX_MALLOC_DEFAULTS=1` leaves glibc's defaults alone, to measure them. (Setting any
//! `MALLOC_*_` variable is no way to measure the default: it also turns off glibc's dynamic
//! mmap threshold, which is half of what makes the default fault: 36k faults, not 450k.)

/// The trim threshold the demo sets: larger than llvmpipe's per-pass scene data at 4K.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const TRIM_THRESHOLD: i32 = 256 << 20;

/// Keeps freed heap memory in the process (see the module doc). No-op off glibc.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        if std::env::var_os("MALLOC_TRIM_THRESHOLD_").is_some() || std::env::var_os("GLFX_MALLOC_DEFAULTS").is_some() {
            return;
        }
        // glibc's mallopt(M_TRIM_THRESHOLD = -1, bytes); it returns 1 on success.
        extern "C" {
            fn mallopt(param: i32, value: i32) -> i32;
        }
        const M_TRIM_THRESHOLD: i32 = -1;
        // SAFETY: mallopt only sets an allocator parameter; called before any other thread
        // exists.
        if unsafe { mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD) } != 1 {
            eprintln!("warning: mallopt(M_TRIM_THRESHOLD) failed; llvmpipe frames may page-fault");
        }
    }
}
