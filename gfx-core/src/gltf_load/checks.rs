//! The glTF input checks that come before any read: file sizes, URIs, and every accessor's
//! byte range against its view and buffer (the `gltf` crate's readers slice without checking).

use std::path::Path;

use crate::obj::MAX_FILE_BYTES;

/// Reads a regular file of at most [`MAX_FILE_BYTES`].
pub(super) fn read_file(path: &Path) -> Result<Vec<u8>, String> {
    crate::obj::read_bytes(path, MAX_FILE_BYTES, "the file")
}

/// A GLB's header declares at least its own 12 bytes (the `gltf` crate subtracts them
/// unchecked: found by the gltf_scene fuzz target). JSON input passes.
pub(super) fn glb_header(bytes: &[u8]) -> Result<(), String> {
    if !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    let Some(length) = bytes.get(8..12) else {
        return Err(format!("a GLB header of {} bytes (12 expected): truncated", bytes.len()));
    };
    let declared = u32::from_le_bytes([length[0], length[1], length[2], length[3]]);
    if declared < 12 {
        return Err(format!("the GLB header declares {declared} bytes, less than the header itself"));
    }
    Ok(())
}

/// The bytes a buffer or image URI names: a base64 `data:` URI, or a file relative to `dir`.
pub(super) fn read_uri(uri: &str, dir: &Path) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, data) = rest.split_once(";base64,").ok_or("a data: URI that is not base64")?;
        return base64(data).ok_or_else(|| "a data: URI with invalid base64".to_string());
    }
    let name = percent_decode(uri);
    let path = dir.join(&name);
    read_file(&path).map_err(|e| format!("{}: {e}", path.display()))
}

fn percent_decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if b[i] == b'%' && i + 2 < b.len() {
            if let (Some(h), Some(l)) = (hex(b[i + 1]), hex(b[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Standard base64 (padding optional); `None` on any other character.
pub(super) fn base64(s: &str) -> Option<Vec<u8>> {
    let value = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        } as u32)
    };
    let s = s.trim_end_matches('=').as_bytes();
    let mut out = Vec::with_capacity(s.len() * 3 / 4);
    for chunk in s.chunks(4) {
        if chunk.len() == 1 {
            return None;
        }
        let mut n = 0u32;
        for (k, &c) in chunk.iter().enumerate() {
            n |= value(c)? << (18 - 6 * k);
        }
        let bytes = n.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Some(out)
}

/// Every accessor's data lies inside its view, and every view inside its buffer; sparse
/// accessors and accessors without a view are refused (glfx does not read them).
pub(super) fn accessors(doc: &gltf::Document, buffers: &[Vec<u8>]) -> Result<(), String> {
    for v in doc.views() {
        let len = buffers.get(v.buffer().index()).map_or(0, Vec::len);
        if v.offset().checked_add(v.length()).is_none_or(|end| end > len) {
            return Err(format!(
                "buffer view {} ({} bytes at {}) runs past its buffer of {len}",
                v.index(),
                v.length(),
                v.offset()
            ));
        }
    }
    for a in doc.accessors() {
        if a.sparse().is_some() {
            return Err(format!("accessor {} is sparse, which glfx does not read", a.index()));
        }
        let Some(view) = a.view() else {
            return Err(format!("accessor {} has no buffer view", a.index()));
        };
        let (size, count) = (a.size(), a.count());
        if count == 0 {
            return Err(format!("accessor {} has count 0 (glTF requires at least 1)", a.index()));
        }
        let stride = view.stride().unwrap_or(size);
        let end = if count == 0 { Some(0) } else { (count - 1).checked_mul(stride).and_then(|x| x.checked_add(size)) };
        let end = end.and_then(|e| e.checked_add(a.offset()));
        if end.is_none_or(|e| e > view.length()) || stride < size {
            return Err(format!(
                "accessor {} ({count} x {size} bytes, stride {stride}, at {}) runs past its view of {} bytes",
                a.index(),
                a.offset(),
                view.length()
            ));
        }
    }
    Ok(())
}

/// The accessors a triangle primitive reads have the types glTF requires of them (the `gltf`
/// crate's readers assume it): POSITION and NORMAL float VEC3, TANGENT float VEC4, TEXCOORD_0
/// VEC2 of float or normalized u8/u16, indices SCALAR u8/u16/u32.
pub(super) fn primitive_types(p: &gltf::Primitive) -> Result<(), String> {
    use gltf::accessor::{DataType as T, Dimensions as D};
    use gltf::Semantic as S;
    let rules: [(S, D, &[T]); 4] = [
        (S::Positions, D::Vec3, &[T::F32]),
        (S::Normals, D::Vec3, &[T::F32]),
        (S::Tangents, D::Vec4, &[T::F32]),
        (S::TexCoords(0), D::Vec2, &[T::F32, T::U8, T::U16]),
    ];
    for (semantic, dims, types) in rules {
        if let Some(a) = p.get(&semantic) {
            if a.dimensions() != dims || !types.contains(&a.data_type()) {
                return Err(format!(
                    "{semantic:?} accessor {} is {:?} of {:?}; glTF requires {dims:?} of {types:?}",
                    a.index(),
                    a.dimensions(),
                    a.data_type()
                ));
            }
        }
    }
    if let Some(a) = p.indices() {
        if a.dimensions() != D::Scalar || ![T::U8, T::U16, T::U32].contains(&a.data_type()) {
            return Err(format!(
                "index accessor {} is {:?} of {:?}; glTF requires unsigned scalars",
                a.index(),
                a.dimensions(),
                a.data_type()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_decodes_and_refuses_garbage() {
        assert_eq!(base64("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(base64("aGVsbG8").unwrap(), b"hello");
        assert_eq!(base64("").unwrap(), b"");
        assert_eq!(base64("AAEC").unwrap(), [0, 1, 2]);
        assert!(base64("a").is_none());
        assert!(base64("a*bc").is_none());
    }

    #[test]
    fn percent_escapes_are_decoded() {
        assert_eq!(percent_decode("my%20file.bin"), "my file.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }
}
