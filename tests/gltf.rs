//! glTF import without the shared assets: a small file written here, with a node hierarchy
//! (translation, rotation and scale composed parent → child), a non-indexed and an indexed
//! primitive, and an embedded (data-URI) buffer.

mod common;

use glam::Vec3;

/// Little-endian f32/u16 bytes of a buffer holding one non-indexed triangle (positions) and
/// one indexed triangle (positions + u16 indices).
fn buffer() -> Vec<u8> {
    let mut b = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
    }
    for v in [[0.0f32, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]] {
        v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0] {
        b.extend_from_slice(&i.to_le_bytes()); // 4th entry pads to 4 bytes
    }
    b
}

fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn gltf_json() -> String {
    let buf = buffer();
    format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0] }} ],
  "nodes": [
    {{ "translation": [0, 0, -5], "children": [1] }},
    {{ "scale": [2, 2, 2], "rotation": [0, 0.7071067811865476, 0, 0.7071067811865476], "mesh": 0 }}
  ],
  "meshes": [ {{ "primitives": [
    {{ "attributes": {{ "POSITION": 0 }} }},
    {{ "attributes": {{ "POSITION": 1 }}, "indices": 2 }}
  ] }} ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,0,1] }},
    {{ "bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR" }}
  ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 36 }},
    {{ "buffer": 0, "byteOffset": 36, "byteLength": 36 }},
    {{ "buffer": 0, "byteOffset": 72, "byteLength": 6 }}
  ],
  "buffers": [ {{ "byteLength": {}, "uri": "data:application/octet-stream;base64,{}" }} ]
}}"#,
        buf.len(),
        base64(&buf)
    )
}

#[test]
fn node_hierarchy_and_both_primitive_kinds_are_placed_in_the_world() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("two.gltf");
    std::fs::write(&path, gltf_json()).unwrap();
    let scene = common::scene(&format!(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nwidth = 8\nheight = 8\n[[gltf]]\npath = {:?}\ntransform = {{ position = [10.0, 0.0, 0.0] }}\n",
        path.display().to_string()
    ));
    let (_, tris) = scene.world.accel.raw_parts();
    assert_eq!(tris.len(), 2);
    // world = T(10,0,0) · T(0,0,−5) · R_y(90°) · S(2): x ↦ −z, z ↦ x.
    let place = |p: Vec3| Vec3::new(10.0, 0.0, -5.0) + Vec3::new(2.0 * p.z, 2.0 * p.y, -2.0 * p.x);
    let mut expected: Vec<[Vec3; 3]> = vec![
        [Vec3::ZERO, Vec3::X, Vec3::Y].map(place),
        [Vec3::ZERO, Vec3::Z, Vec3::X].map(place),
    ];
    let mut got: Vec<[Vec3; 3]> = tris
        .iter()
        .map(|t| [t.v0, t.v0 - t.e1, t.v0 + t.e2].map(Vec3::from)) // e1 = v0 − v1, e2 = v2 − v0
        .collect();
    let key = |t: &[Vec3; 3]| (t[1].x * 100.0 + t[1].z) as i64;
    expected.sort_by_key(key);
    got.sort_by_key(key);
    for (g, e) in got.iter().zip(&expected) {
        for k in 0..3 {
            assert!((g[k] - e[k]).length() < 1e-5, "{g:?} vs {e:?}");
        }
    }
}
