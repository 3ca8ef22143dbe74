//! Decoding texture files (PNG, JPEG) into RGBA8 on the CPU, with decoder limits, so that a
//! file whose header claims a huge image is an error and not an exhausted memory.
//!
//! [`Scene::decode_texture_files`] turns every [`TextureSource::File`] into
//! [`TextureSource::Rgba8`] before a backend sees it; a file that is missing or not an image
//! becomes a 1-pixel default with a warning, as the GL backend does.

use std::io::Cursor;
use std::path::Path;

use crate::scene::{Scene, TextureId, TextureSource};

/// The largest texture width or height decoded (GL 4.3's guaranteed minimum of
/// `GL_MAX_TEXTURE_SIZE` is 1024; every current driver has at least 16384).
pub const MAX_TEXTURE_SIZE: u32 = 16384;

/// The most memory the decoder may allocate (256 MiB): a 16384 x 4096 RGBA8 image.
pub const MAX_DECODE_BYTES: u64 = 256 << 20;

/// The largest texture file read (64 MiB).
pub const MAX_TEXTURE_FILE_BYTES: u64 = 64 << 20;

/// An RGBA8 image: `pixels` is `width * height * 4` bytes, top row first.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DecodedImage {
    /// Width in pixels (1..=[`MAX_TEXTURE_SIZE`]).
    pub width: u32,
    /// Height in pixels (1..=[`MAX_TEXTURE_SIZE`]).
    pub height: u32,
    /// The pixel bytes.
    pub pixels: Vec<u8>,
}

fn limits() -> image::Limits {
    let mut l = image::Limits::default();
    l.max_image_width = Some(MAX_TEXTURE_SIZE);
    l.max_image_height = Some(MAX_TEXTURE_SIZE);
    l.max_alloc = Some(MAX_DECODE_BYTES);
    l
}

/// Decodes PNG or JPEG `bytes` to RGBA8 within the limits above. The message says why not.
pub fn decode_image(bytes: &[u8]) -> Result<DecodedImage, String> {
    let reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot read the image: {e}"))?;
    if reader.format().is_none() {
        return Err("not a PNG or JPEG image".into());
    }
    // The header alone, without limits, so that the message can say what it claims.
    let (w, h) = reader.into_dimensions().map_err(|e| format!("bad image header: {e}"))?;
    if w == 0 || h == 0 || w > MAX_TEXTURE_SIZE || h > MAX_TEXTURE_SIZE {
        return Err(format!("the image claims {w}x{h} pixels; the limit is 1..={MAX_TEXTURE_SIZE} per side"));
    }
    if w as u64 * h as u64 * 4 > MAX_DECODE_BYTES {
        return Err(format!("the image claims {w}x{h} pixels, more than {MAX_DECODE_BYTES} bytes as RGBA8"));
    }
    let mut reader = image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| e.to_string())?;
    reader.limits(limits());
    let img = reader.decode().map_err(|e| format!("cannot decode the image: {e}"))?;
    let rgba = img.into_rgba8();
    let (width, height) = rgba.dimensions();
    Ok(DecodedImage { width, height, pixels: rgba.into_raw() })
}

/// Reads and decodes a texture file (at most [`MAX_TEXTURE_FILE_BYTES`]).
pub fn load_image(path: &Path) -> Result<DecodedImage, String> {
    let bytes = crate::obj::read_bytes(path, MAX_TEXTURE_FILE_BYTES, "texture")?;
    decode_image(&bytes)
}

impl Scene {
    /// Decodes every [`TextureSource::File`] into RGBA8. A file that cannot be used becomes a
    /// 1x1 default (white, or a flat normal for normal maps); the returned warnings (one line
    /// each) name the file and the cause.
    pub fn decode_texture_files(&mut self) -> Vec<String> {
        let mut warnings = Vec::new();
        for i in 0..self.textures.len() {
            let TextureSource::File(path) = &self.textures[i].source else {
                continue;
            };
            let img = load_image(path).unwrap_or_else(|e| {
                let pixel = self.fallback_pixel(TextureId(i as u32));
                warnings.push(format!("{}: {e}; using a 1-pixel default {pixel:?}", path.display()));
                DecodedImage { width: 1, height: 1, pixels: pixel.to_vec() }
            });
            let DecodedImage { width, height, pixels } = img;
            self.textures[i].source = TextureSource::Rgba8 { width, height, pixels };
        }
        warnings
    }

    /// The default pixel of texture `id`: a flat normal when a material uses it as a normal map.
    fn fallback_pixel(&self, id: TextureId) -> [u8; 4] {
        if self.materials.iter().any(|m| m.normal_map == Some(id)) {
            [128, 128, 255, 255]
        } else {
            [255, 255, 255, 255]
        }
    }
}
