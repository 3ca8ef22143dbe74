//! Texture decoding (PNG, JPEG) with the decoder limits, and the upload check of the result
//! (`Scene::validate`'s `width * height * 4` bytes), without GL.
#![no_main]

use glfx_core::texture_file::{decode_image, MAX_TEXTURE_SIZE};
use glfx_core::{Camera, Scene, TextureDesc, TextureSource};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(img) = decode_image(data) else {
        return;
    };
    assert!((1..=MAX_TEXTURE_SIZE).contains(&img.width) && (1..=MAX_TEXTURE_SIZE).contains(&img.height));
    assert_eq!(img.pixels.len() as u64, img.width as u64 * img.height as u64 * 4);
    let mut s = Scene::new(Camera::default());
    let source = TextureSource::Rgba8 { width: img.width, height: img.height, pixels: img.pixels };
    s.add_texture(TextureDesc { source, srgb: true, label: "fuzz".into() });
    s.validate().expect("a decoded image passes the upload check");
});
