//! Radiance `.hdr` (RGBE) environment images: decoded on the CPU through the `image` crate's
//! decoder with the texture limits, every value made finite and within fp16 (NaN and negative
//! values become 0, values above 65,504 become 65,504), so that an environment never carries a
//! NaN or an Inf into the lighting it is filtered into.

use std::io::Cursor;
use std::path::Path;

use crate::brdf::FP16_MAX;
use crate::error::CoreError;
use crate::texture_file::{MAX_DECODE_BYTES, MAX_TEXTURE_FILE_BYTES, MAX_TEXTURE_SIZE};

/// A linear RGB float image, `rgb` is `width * height * 3` values, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct HdrImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The pixels.
    pub rgb: Vec<f32>,
    /// Values the decoder gave that were replaced: NaN or negative (set to 0), or above the fp16
    /// maximum (set to it).
    pub replaced: usize,
}

/// Decodes a Radiance `.hdr` file's bytes. The message says why not.
pub fn decode_hdr(bytes: &[u8]) -> Result<HdrImage, String> {
    if !bytes.starts_with(b"#?") {
        return Err("not a Radiance .hdr file (it does not start with \"#?\")".into());
    }
    let decoder =
        image::codecs::hdr::HdrDecoder::new(Cursor::new(bytes)).map_err(|e| format!("bad .hdr header: {e}"))?;
    let meta = decoder.metadata();
    let (w, h) = (meta.width, meta.height);
    if w == 0 || h == 0 || w > MAX_TEXTURE_SIZE || h > MAX_TEXTURE_SIZE {
        return Err(format!("the image claims {w}x{h} pixels; the limit is 1..={MAX_TEXTURE_SIZE} per side"));
    }
    if w as u64 * h as u64 * 12 > MAX_DECODE_BYTES {
        return Err(format!("the image claims {w}x{h} pixels, more than {MAX_DECODE_BYTES} bytes as RGB floats"));
    }
    let img = image::DynamicImage::from_decoder(decoder).map_err(|e| format!("cannot decode the image: {e}"))?;
    let mut rgb = img.into_rgb32f().into_raw();
    let mut replaced = 0;
    for v in &mut rgb {
        let c = if v.is_nan() || *v < 0.0 { 0.0 } else { v.min(FP16_MAX) };
        replaced += usize::from(c != *v);
        *v = c;
    }
    Ok(HdrImage { width: w, height: h, rgb, replaced })
}

/// Reads and decodes a `.hdr` file (at most [`MAX_TEXTURE_FILE_BYTES`]); the error names the
/// file and the cause.
pub fn load_hdr(path: &Path) -> Result<HdrImage, CoreError> {
    let bytes = crate::obj::read_bytes(path, MAX_TEXTURE_FILE_BYTES, "environment image")
        .map_err(|m| CoreError::Image { path: path.to_path_buf(), message: m })?;
    decode_hdr(&bytes).map_err(|m| CoreError::Image { path: path.to_path_buf(), message: m })
}

/// Encodes `rgb` (`width * height * 3` values, top row first) as a Radiance `.hdr` file (RLE).
pub fn encode_hdr(width: u32, height: u32, rgb: &[f32]) -> Result<Vec<u8>, String> {
    if rgb.len() != (width * height * 3) as usize {
        return Err(format!("{} values for a {width}x{height} RGB image", rgb.len()));
    }
    let pixels: Vec<image::Rgb<f32>> = rgb.chunks_exact(3).map(|c| image::Rgb([c[0], c[1], c[2]])).collect();
    let mut out = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut out)
        .encode(&pixels, width as usize, height as usize)
        .map_err(|e| e.to_string())?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_values_within_rgbe_precision() {
        let rgb: Vec<f32> = (0..4 * 2 * 3).map(|i| 0.01 + i as f32 * 0.37).collect();
        let img = decode_hdr(&encode_hdr(4, 2, &rgb).unwrap()).unwrap();
        assert_eq!((img.width, img.height, img.replaced), (4, 2, 0));
        for (a, b) in img.rgb.iter().zip(&rgb) {
            assert!((a - b).abs() <= b * 0.01 + 0.02, "{a} vs {b}");
        }
    }

    #[test]
    fn huge_values_are_clamped_to_fp16() {
        let img = decode_hdr(&encode_hdr(1, 1, &[1e30, 1.0, 0.0]).unwrap()).unwrap();
        assert_eq!(img.rgb[0], FP16_MAX);
        assert_eq!(img.replaced, 1);
    }

    #[test]
    fn bad_bytes_are_errors() {
        assert!(decode_hdr(b"").unwrap_err().contains("not a Radiance"));
        assert!(decode_hdr(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 99999999 +X 2\n").is_err());
        let mut good = encode_hdr(8, 8, &[0.5; 8 * 8 * 3]).unwrap();
        good.truncate(good.len() - 20);
        assert!(decode_hdr(&good).is_err(), "a truncated file");
    }
}
