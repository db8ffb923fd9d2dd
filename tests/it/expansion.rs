//! What a file *expands into* is counted before it is expanded: node hierarchies whose nodes
//! are listed under several parents (placed once per path), hierarchies 10⁵ levels deep,
//! ten million instances, and images whose headers claim more pixels than the budget allows,
//! wherever they are stored (a file beside the model, a GLB's binary chunk, a data URI). Run
//! through the binary under `ulimit -v 1048576`, like `sizes.rs`: one line, exit code 1, no
//! output, within 10 s. A legitimate large scene (10,000 small objects) still renders.

use crate::common::glb::{f32_bytes, glb, png_claiming};
use crate::sizes::{CAMERA, refused, render_limited};
use std::time::{Duration, Instant};

/// A GLB of one unit triangle (mesh 0) under the node list `nodes`, with the scene's roots
/// `[0]`.
fn hierarchy_glb(nodes: &str) -> Vec<u8> {
    let json = format!(
        r#"{{ "asset": {{ "version": "2.0" }}, "scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "nodes": {nodes},
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0 }} }} ] }} ],
  "accessors": [ {{ "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0] }} ],
  "bufferViews": [ {{ "buffer": 0, "byteOffset": 0, "byteLength": 36 }} ],
  "buffers": [ {{ "byteLength": 36 }} ] }}"#
    );
    glb(
        &json,
        &f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
    )
}

/// Nodes 0..levels, node i listing node i + 1 `fan` times, the last one holding mesh 0.
fn fanned_nodes(levels: usize, fan: usize) -> String {
    let nodes: Vec<String> = (0..levels)
        .map(|i| {
            if i + 1 == levels {
                r#"{ "mesh": 0 }"#.to_owned()
            } else {
                let children = vec![(i + 1).to_string(); fan].join(", ");
                format!(r#"{{ "children": [{children}] }}"#)
            }
        })
        .collect();
    format!("[{}]", nodes.join(",\n"))
}

/// `refused` for `[[gltf]] path = name`, timed.
fn refused_quickly(dir: &std::path::Path, name: &str, expected: &[&str]) {
    let start = Instant::now();
    refused(
        dir,
        &format!("{CAMERA}[[gltf]]\npath = {name:?}\n"),
        expected,
    );
    assert!(
        start.elapsed() < Duration::from_secs(10),
        "took {:?}",
        start.elapsed()
    );
}

/// 40 nodes, each listing the next twice: 2⁴⁰ − 1 instances from a file of 2 KB. Placing
/// them would never end; counting them (each node once) is immediate.
#[test]
fn a_node_listed_twice_under_its_parent_at_every_level() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let bytes = hierarchy_glb(&fanned_nodes(40, 2));
    assert!(bytes.len() < 4096);
    std::fs::write(dir.path().join("dag.glb"), bytes).unwrap();
    // Level k holds 2^k instances of its node: the sum over k < 40 is 2^40 − 1.
    let instances = (1u64 << 40) - 1;
    // Its 2^39 leaves hold a triangle each: the triangle budget speaks first.
    let triangles = 1u64 << 39;
    refused_quickly(
        dir.path(),
        "dag.glb",
        &[
            "dag.glb: placing every node instance: the scene would hold",
            &format!("{triangles} triangles"),
        ],
    );
    // Without triangles, the instances themselves are refused.
    let empty = fanned_nodes(40, 2).replace(r#"{ "mesh": 0 }"#, "{ }");
    std::fs::write(dir.path().join("empty.glb"), hierarchy_glb(&empty)).unwrap();
    refused_quickly(
        dir.path(),
        "empty.glb",
        &[&format!(
            "empty.glb: the node hierarchy expands into {instances} node instances, more than \
             the 10000000 terrell places"
        )],
    );
}

/// A chain of 10⁵ nodes, each the only child of the one before.
#[test]
fn a_hierarchy_100000_levels_deep() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    std::fs::write(
        dir.path().join("deep.glb"),
        hierarchy_glb(&fanned_nodes(100_000, 1)),
    )
    .unwrap();
    refused_quickly(
        dir.path(),
        "deep.glb",
        &["deep.glb: the node hierarchy is deeper than 256 levels"],
    );
}

/// Ten million placed triangles (a 10-ary hierarchy seven levels deep over one triangle) get
/// the budget message: 10⁷ triangles at 400 bytes each once built is 3.7 GiB, beyond the
/// 0.5 GiB budget a 1 GiB address space leaves.
#[test]
fn ten_million_objects_get_the_budget_message() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    std::fs::write(
        dir.path().join("many.glb"),
        hierarchy_glb(&fanned_nodes(8, 10)),
    )
    .unwrap();
    refused_quickly(
        dir.path(),
        "many.glb",
        &[
            "many.glb: placing every node instance: the scene would hold 10000000 triangles, \
             about 3.7 GiB once built",
            "TERRELL_MEMORY_BUDGET",
        ],
    );
}

/// A scene file with 10,000 small objects renders within the same limits.
#[test]
fn ten_thousand_small_objects_render() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let mut scene =
        format!("{CAMERA}[[sun]]\ndirection = [0.3, 1.0, 0.5]\nirradiance = [3.0, 3.0, 3.0]\n");
    for i in 0..10_000 {
        let (x, z) = ((i % 100) as f64 * 0.05 - 2.5, (i / 100) as f64 * -0.05);
        scene.push_str(&format!(
            "[[cuboid]]\nsize = [0.02, 0.02, 0.02]\ntransform = {{ position = [{x}, 0.0, {z}] }}\n"
        ));
    }
    let (code, stderr, files) = render_limited(dir.path(), &scene);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(files.iter().any(|f| f.ends_with(".png")), "{files:?}");
}

/// Standard base64, for data URIs.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A textured triangle whose base colour uses `images` (the JSON list) through one texture
/// per image; `bin_extra` is appended to the BIN chunk after the 36 bytes of positions.
fn textured_glb(images: &str, views: &str, bin_extra: &[u8]) -> Vec<u8> {
    let count = images.matches('{').count();
    let textures: Vec<String> = (0..count)
        .map(|i| format!(r#"{{ "source": {i} }}"#))
        .collect();
    let json = format!(
        r#"{{ "asset": {{ "version": "2.0" }}, "scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "nodes": [ {{ "mesh": 0 }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0 }}, "material": 0 }} ] }} ],
  "materials": [ {{ "pbrMetallicRoughness": {{ "baseColorTexture": {{ "index": 0 }} }} }} ],
  "textures": [{}], "images": {images},
  "accessors": [ {{ "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0] }} ],
  "bufferViews": [ {{ "buffer": 0, "byteOffset": 0, "byteLength": 36 }}{views} ],
  "buffers": [ {{ "byteLength": {} }} ] }}"#,
        textures.join(", "),
        36 + bin_extra.len()
    );
    let mut bin = f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    bin.extend_from_slice(bin_extra);
    glb(&json, &bin)
}

/// Image headers claiming more pixels than the budget, read before the glTF importer decodes
/// anything: a PNG file beside the model, one in the GLB's binary chunk, one in a data URI,
/// and four images each small enough alone but too large together (4 × 3000², 576 MB at the
/// 16 bytes a pixel costs decoded, as texels and as mips, beyond the 512 MiB budget).
#[test]
fn images_are_measured_from_their_headers_wherever_they_are() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let huge = png_claiming(65535, 65535);
    std::fs::write(dir.path().join("huge.png"), &huge).unwrap();
    std::fs::write(
        dir.path().join("file.glb"),
        textured_glb(r#"[ { "uri": "huge.png" } ]"#, "", &[]),
    )
    .unwrap();
    let view = format!(
        r#", {{ "buffer": 0, "byteOffset": 36, "byteLength": {} }}"#,
        huge.len()
    );
    std::fs::write(
        dir.path().join("view.glb"),
        textured_glb(
            r#"[ { "bufferView": 1, "mimeType": "image/png" } ]"#,
            &view,
            &huge,
        ),
    )
    .unwrap();
    let uri = format!(
        r#"[ {{ "uri": "data:image/png;base64,{}" }} ]"#,
        base64(&huge)
    );
    std::fs::write(dir.path().join("data.glb"), textured_glb(&uri, "", &[])).unwrap();
    // 65535² pixels at 16 bytes each: 64.0 GiB.
    let pixels = 65535u64 * 65535;
    for name in ["file.glb", "view.glb", "data.glb"] {
        refused_quickly(
            dir.path(),
            name,
            &[&format!(
                "{name}: decoding the file's 1 images ({pixels} pixels; the largest, image 0, \
                 is 65535 × 65535) needs 64.0 GiB, more than terrell's memory budget"
            )],
        );
    }
    let small = png_claiming(3000, 3000);
    std::fs::write(dir.path().join("small.png"), &small).unwrap();
    let four = [r#"{ "uri": "small.png" }"#; 4].join(", ");
    std::fs::write(
        dir.path().join("four.glb"),
        textured_glb(&format!("[{four}]"), "", &[]),
    )
    .unwrap();
    refused_quickly(
        dir.path(),
        "four.glb",
        &[
            "four.glb: decoding the file's 4 images (36000000 pixels; the largest, image 0, is \
           3000 × 3000) needs 0.5 GiB",
        ],
    );
}
