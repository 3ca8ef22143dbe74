//! Radiance `.hdr` bytes through `glfx_core::decode_hdr` (the `image` crate's RGBE decoder
//! behind our header and size checks): a decoded image must have `width * height * 3` values,
//! every one finite and within `[0, 65504]`. A panic inside a dependency counts.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(img) = glfx_core::decode_hdr(data) else {
        return;
    };
    assert_eq!(img.rgb.len(), (img.width * img.height * 3) as usize, "one RGB triple a pixel");
    assert!(img.rgb.iter().all(|v| v.is_finite() && (0.0..=65504.0).contains(v)), "finite fp16 values");
});
