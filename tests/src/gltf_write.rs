//! A small glTF 2.0 writer for the test models glfx's own code makes (`assets/models/generated`):
//! one `.gltf` JSON file with its buffer and PNG images as base64 `data:` URIs, triangle meshes
//! with positions, normals, optional UVs and `u32` indices, one node each at a translation, and
//! `pbrMetallicRoughness` materials with every texture slot glfx reads, alpha modes and
//! `KHR_texture_transform`. Deterministic: the same input writes the same bytes.

use std::fmt::Write as _;

use glam::{Vec2, Vec3};

/// A texture slot: PNG bytes and, for the base colour, metallic-roughness and emissive slots,
/// an optional `KHR_texture_transform` (offset, rotation, scale).
#[derive(Clone, Debug, Default)]
pub struct Slot {
    /// The image, PNG-encoded.
    pub png: Vec<u8>,
    /// `KHR_texture_transform`.
    pub transform: Option<([f32; 2], f32, [f32; 2])>,
}

/// A material to write.
#[derive(Clone, Debug)]
pub struct WMaterial {
    /// Its name.
    pub name: String,
    /// `baseColorFactor`.
    pub base_color: [f32; 4],
    /// `metallicFactor`.
    pub metallic: f32,
    /// `roughnessFactor`.
    pub roughness: f32,
    /// `emissiveFactor`.
    pub emissive: [f32; 3],
    /// `"OPAQUE"`, `"MASK"` or `"BLEND"`.
    pub alpha_mode: &'static str,
    /// `alphaCutoff` (written with `"MASK"`).
    pub alpha_cutoff: f32,
    /// Base colour texture.
    pub base_color_texture: Option<Slot>,
    /// Metallic (B) and roughness (G) texture.
    pub metallic_roughness_texture: Option<Slot>,
    /// Normal texture.
    pub normal_texture: Option<Slot>,
    /// Occlusion texture (R) and its strength.
    pub occlusion_texture: Option<(Slot, f32)>,
    /// Emissive texture.
    pub emissive_texture: Option<Slot>,
}

impl Default for WMaterial {
    fn default() -> Self {
        WMaterial {
            name: "material".into(),
            base_color: [1.0; 4],
            metallic: 1.0,
            roughness: 1.0,
            emissive: [0.0; 3],
            alpha_mode: "OPAQUE",
            alpha_cutoff: 0.5,
            base_color_texture: None,
            metallic_roughness_texture: None,
            normal_texture: None,
            occlusion_texture: None,
            emissive_texture: None,
        }
    }
}

/// A mesh's accessors, for drawing it again with another material.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    position: usize,
    normal: usize,
    uv: Option<usize>,
    indices: usize,
}

/// A model being written.
#[derive(Default)]
pub struct GltfWriter {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
    meshes: Vec<String>,
    nodes: Vec<String>,
    materials: Vec<String>,
    textures: Vec<String>,
    transform_used: bool,
    lights: Vec<String>,
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// An `n`-decimal JSON number (fixed, so the output is byte-stable).
fn num(x: f32) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn nums(v: &[f32]) -> String {
    v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(",")
}

impl GltfWriter {
    /// Appends `bytes` (4-byte aligned) as a buffer view; returns its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let t = target.map_or(String::new(), |t| format!(",\"target\":{t}"));
        self.views.push(format!(
            "{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{}{t}}}",
            self.bin.len(),
            bytes.len()
        ));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    fn float_accessor(&mut self, data: &[f32], width: usize, kind: &str, bounds: bool) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(34962));
        let count = data.len() / width;
        let minmax = if bounds {
            let (mut lo, mut hi) = (vec![f32::MAX; width], vec![f32::MIN; width]);
            for v in data.chunks(width) {
                for k in 0..width {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            format!(",\"min\":[{}],\"max\":[{}]", nums(&lo), nums(&hi))
        } else {
            String::new()
        };
        self.accessors.push(format!(
            "{{\"bufferView\":{view},\"componentType\":5126,\"count\":{count},\"type\":\"{kind}\"{minmax}}}"
        ));
        self.accessors.len() - 1
    }

    /// Adds a mesh drawn by one node at `translation` with material `material` (an index from
    /// [`GltfWriter::material`]); returns its geometry for [`GltfWriter::instance`].
    pub fn mesh(
        &mut self,
        positions: &[Vec3],
        normals: &[Vec3],
        uvs: Option<&[Vec2]>,
        indices: &[u32],
        material: usize,
        translation: Vec3,
    ) -> Geometry {
        let flat = |v: &[Vec3]| v.iter().flat_map(|p| p.to_array()).collect::<Vec<f32>>();
        let position = self.float_accessor(&flat(positions), 3, "VEC3", true);
        let normal = self.float_accessor(&flat(normals), 3, "VEC3", false);
        let uv = uvs.map(|u| {
            let data: Vec<f32> = u.iter().flat_map(|p| p.to_array()).collect();
            self.float_accessor(&data, 2, "VEC2", false)
        });
        let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(34963));
        self.accessors.push(format!(
            "{{\"bufferView\":{view},\"componentType\":5125,\"count\":{},\"type\":\"SCALAR\"}}",
            indices.len()
        ));
        let g = Geometry { position, normal, uv, indices: self.accessors.len() - 1 };
        self.instance(g, material, translation);
        g
    }

    /// Another mesh on the same accessors as `g`, with its own material and node.
    pub fn instance(&mut self, g: Geometry, material: usize, translation: Vec3) {
        let uv = g.uv.map_or(String::new(), |a| format!(",\"TEXCOORD_0\":{a}"));
        self.meshes.push(format!(
            "{{\"primitives\":[{{\"attributes\":{{\"POSITION\":{},\"NORMAL\":{}{uv}}},\"indices\":{},\"material\":{material}}}]}}",
            g.position, g.normal, g.indices
        ));
        let t = translation.to_array();
        self.nodes.push(format!("{{\"mesh\":{},\"translation\":[{}]}}", self.meshes.len() - 1, nums(&t)));
    }

    /// Adds a `KHR_lights_punctual` light (its JSON object) on a node at `translation`, turned
    /// by the quaternion `rotation` (x, y, z, w).
    pub fn light(&mut self, light: &str, translation: Vec3, rotation: [f32; 4]) {
        self.lights.push(light.to_string());
        let (t, r) = (translation.to_array(), rotation);
        let i = self.lights.len() - 1;
        self.nodes.push(format!(
            "{{\"translation\":[{}],\"rotation\":[{}],\"extensions\":{{\"KHR_lights_punctual\":{{\"light\":{i}}}}}}}",
            nums(&t),
            nums(&r)
        ));
    }

    /// A texture info object for `slot` (its image embedded), with `extra` fields.
    fn texture(&mut self, slot: &Slot, extra: &str) -> String {
        self.textures.push(format!("data:image/png;base64,{}", base64(&slot.png)));
        let ext = match slot.transform {
            Some((o, r, s)) => {
                self.transform_used = true;
                format!(
                    ",\"extensions\":{{\"KHR_texture_transform\":{{\"offset\":[{}],\"rotation\":{},\"scale\":[{}]}}}}",
                    nums(&o),
                    num(r),
                    nums(&s)
                )
            }
            None => String::new(),
        };
        format!("{{\"index\":{}{extra}{ext}}}", self.textures.len() - 1)
    }

    /// Adds a material; returns its index.
    pub fn material(&mut self, m: &WMaterial) -> usize {
        let mut pbr = format!(
            "\"baseColorFactor\":[{}],\"metallicFactor\":{},\"roughnessFactor\":{}",
            nums(&m.base_color),
            num(m.metallic),
            num(m.roughness)
        );
        if let Some(s) = &m.base_color_texture {
            let _ = write!(pbr, ",\"baseColorTexture\":{}", self.texture(s, ""));
        }
        if let Some(s) = &m.metallic_roughness_texture {
            let _ = write!(pbr, ",\"metallicRoughnessTexture\":{}", self.texture(s, ""));
        }
        let mut out = format!("{{\"name\":\"{}\",\"pbrMetallicRoughness\":{{{pbr}}}", m.name);
        if let Some(s) = &m.normal_texture {
            let _ = write!(out, ",\"normalTexture\":{}", self.texture(&Slot { transform: None, ..s.clone() }, ""));
        }
        if let Some((s, strength)) = &m.occlusion_texture {
            let extra = format!(",\"strength\":{}", num(*strength));
            let _ =
                write!(out, ",\"occlusionTexture\":{}", self.texture(&Slot { transform: None, ..s.clone() }, &extra));
        }
        if let Some(s) = &m.emissive_texture {
            let _ = write!(out, ",\"emissiveTexture\":{}", self.texture(s, ""));
        }
        let _ = write!(out, ",\"emissiveFactor\":[{}],\"alphaMode\":\"{}\"", nums(&m.emissive), m.alpha_mode);
        if m.alpha_mode == "MASK" {
            let _ = write!(out, ",\"alphaCutoff\":{}", num(m.alpha_cutoff));
        }
        out.push('}');
        self.materials.push(out);
        self.materials.len() - 1
    }

    /// The `.gltf` JSON, one object a line.
    pub fn finish(self, generator: &str) -> String {
        let list = |v: &[String]| v.join(",\n  ");
        let images: Vec<String> = self.textures.iter().map(|uri| format!("{{\"uri\":\"{uri}\"}}")).collect();
        let textures: Vec<String> = (0..self.textures.len()).map(|i| format!("{{\"source\":{i}}}")).collect();
        let used: Vec<&str> =
            [(self.transform_used, "\"KHR_texture_transform\""), (!self.lights.is_empty(), "\"KHR_lights_punctual\"")]
                .into_iter()
                .filter_map(|(on, name)| on.then_some(name))
                .collect();
        let mut ext =
            if used.is_empty() { String::new() } else { format!("\"extensionsUsed\":[{}],\n", used.join(",")) };
        if !self.lights.is_empty() {
            ext += &format!("\"extensions\":{{\"KHR_lights_punctual\":{{\"lights\":[{}]}}}},\n", self.lights.join(","));
        }
        format!(
            "{{\n\"asset\":{{\"version\":\"2.0\",\"generator\":\"{generator}\"}},\n{ext}\"scene\":0,\n\"scenes\":[{{\"nodes\":[{}]}}],\n\"nodes\":[\n  {}\n],\n\"meshes\":[\n  {}\n],\n\"materials\":[\n  {}\n],\n\"textures\":[{}],\n\"images\":[\n  {}\n],\n\"accessors\":[\n  {}\n],\n\"bufferViews\":[\n  {}\n],\n\"buffers\":[{{\"byteLength\":{},\"uri\":\"data:application/octet-stream;base64,{}\"}}]\n}}\n",
            (0..self.nodes.len()).map(|i| i.to_string()).collect::<Vec<_>>().join(","),
            list(&self.nodes),
            list(&self.meshes),
            list(&self.materials),
            textures.join(","),
            list(&images),
            list(&self.accessors),
            list(&self.views),
            self.bin.len(),
            base64(&self.bin),
        )
    }
}

/// PNG bytes of an RGBA8 image (`width * height * 4` bytes, top row first).
pub fn png(width: u32, height: u32, rgba: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
        .expect("encode a PNG");
    out
}

use image::ImageEncoder as _;

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_matches_the_rfc_4648_vectors() {
        for (input, want) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), want);
        }
    }
}
