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

/// A PNG whose header claims `width × height` 8-bit RGB pixels (with a valid CRC), followed
/// by a tiny IDAT and IEND: only its size can be read from it.
pub fn png_claiming(width: u32, height: u32) -> Vec<u8> {
    fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut crc_input = kind.to_vec();
        crc_input.extend_from_slice(data);
        out.extend_from_slice(&crc_input);
        out.extend_from_slice(&crc32(&crc_input).to_be_bytes());
    }
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ 0xedb8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&width.to_be_bytes());
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]); // 8-bit RGB
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(
        &mut out,
        b"IDAT",
        &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01],
    );
    chunk(&mut out, b"IEND", &[]);
    out
}
