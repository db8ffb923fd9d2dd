//! Binary glTF (GLB) files made byte by byte, for the hostile-input and fuzz tests.
#![allow(dead_code)]

/// Little-endian bytes of f32 values.
pub fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A binary glTF (GLB) container: 12-byte header, a JSON chunk and an optional BIN chunk.
pub fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut json = json.as_bytes().to_vec();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    out
}

/// glTF JSON for one triangle primitive over the GLB's BIN chunk: positions (3 × VEC3 f32 at
/// offset 0) and optional u16 indices at offset 36. `count` and `nodes` can be made hostile.
pub fn triangle_json(
    position_count: u64,
    indices: Option<u64>,
    nodes: &str,
    bin_len: usize,
) -> String {
    let (index_accessor, index_view, prim_indices) = match indices {
        Some(n) => (
            format!(
                r#",{{ "bufferView": 1, "componentType": 5123, "count": {n}, "type": "SCALAR" }}"#
            ),
            r#",{ "buffer": 0, "byteOffset": 36, "byteLength": 6 }"#.to_string(),
            r#", "indices": 1"#.to_string(),
        ),
        None => (String::new(), String::new(), String::new()),
    };
    format!(
        r#"{{ "asset": {{ "version": "2.0" }}, "scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "nodes": {nodes},
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0 }}{prim_indices} }} ] }} ],
  "accessors": [ {{ "bufferView": 0, "componentType": 5126, "count": {position_count}, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0] }}{index_accessor} ],
  "bufferViews": [ {{ "buffer": 0, "byteOffset": 0, "byteLength": 36 }}{index_view} ],
  "buffers": [ {{ "byteLength": {bin_len} }} ] }}"#
    )
}

pub const ONE_NODE: &str = r#"[ { "mesh": 0 } ]"#;

pub fn good_bin() -> Vec<u8> {
    let mut b = f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    b.extend([0u8, 0, 1, 0, 2, 0, 0, 0]);
    b
}
