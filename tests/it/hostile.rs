//! A corpus of hostile inputs, each with the error it must produce (or, for degenerate
//! geometry, the correct render it must still give): none may panic, allocate without bound,
//! or leave a file behind. The files are generated here, byte by byte, so each case is readable.

use crate::common;

use common::glb::{ONE_NODE, f32_bytes, glb, good_bin, triangle_json};

use std::path::{Path, PathBuf};
use terrell::Loaded;

/// Writes `bytes` as `name` in a temporary folder and loads a scene that places it.
fn load_model(name: &str, bytes: &[u8]) -> Result<Loaded, String> {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    load_scene_with(
        &format!("[[gltf]]\npath = {:?}\n", path.display().to_string()),
        dir.path(),
    )
}

fn load_scene_with(objects: &str, dir: &Path) -> Result<Loaded, String> {
    let text = format!(
        "[camera]\nposition = [0.0, 0.5, 3.0]\nlook_at = [0.3, 0.3, 0.0]\nwidth = 16\nheight = 16\n{objects}"
    );
    Loaded::from_toml(&text, "hostile.toml", "hostile", dir).map_err(|e| e.to_string())
}

fn expect_error(result: Result<Loaded, String>, expected: &[&str]) {
    match result {
        Ok(_) => panic!("accepted; expected an error containing {expected:?}"),
        Err(e) => {
            eprintln!("refused as expected: {e}");
            assert!(!e.contains('\n'), "not one line: {e}");
            for x in expected {
                assert!(e.contains(x), "expected {x:?} in: {e}");
            }
        }
    }
}

#[test]
fn a_good_generated_glb_loads() {
    let bytes = glb(&triangle_json(3, Some(3), ONE_NODE, 44), &good_bin());
    let s = load_model("good.glb", &bytes).unwrap();
    assert_eq!(s.world.geometry.accel.len(), 1);
}

#[test]
fn glb_with_bad_magic() {
    let mut bytes = glb(&triangle_json(3, None, ONE_NODE, 44), &good_bin());
    bytes[..4].copy_from_slice(b"glTX");
    expect_error(
        load_model("magic.glb", &bytes),
        &[
            "hostile.toml:7:8: glTF",
            "magic.glb: not a valid glTF 2.0 file: expected value at line 1 column 1",
        ],
    );
}

#[test]
fn glb_with_bad_chunk_lengths() {
    let good = glb(&triangle_json(3, None, ONE_NODE, 44), &good_bin());
    // The JSON chunk claims a billion bytes.
    let mut bytes = good.clone();
    bytes[12..16].copy_from_slice(&1_000_000_000u32.to_le_bytes());
    expect_error(
        load_model("json-chunk.glb", &bytes),
        &["json-chunk.glb: not a valid glTF 2.0 file: JSON chunk length exceeds that of slice"],
    );
    // The total length in the header exceeds the file.
    let mut bytes = good.clone();
    bytes[8..12].copy_from_slice(&u32::MAX.to_le_bytes());
    expect_error(
        load_model("total.glb", &bytes),
        &["total.glb: not a valid glTF 2.0 file: could not completely read the object"],
    );
    // The BIN chunk is shorter than the buffer the JSON declares.
    let bytes = glb(&triangle_json(3, None, ONE_NODE, 4000), &good_bin());
    expect_error(
        load_model("short-bin.glb", &bytes),
        &[
            "short-bin.glb: not a valid glTF 2.0 file: buffer 0: expected 4000 bytes but received 44 bytes",
        ],
    );
    // Cut in the middle of the BIN chunk.
    expect_error(
        load_model("cut.glb", &good[..good.len() - 10]),
        &["cut.glb: not a valid glTF 2.0 file: could not completely read the object"],
    );
}

#[test]
fn accessor_claiming_two_to_the_31_elements() {
    let bytes = glb(&triangle_json(1 << 31, None, ONE_NODE, 44), &good_bin());
    expect_error(
        load_model("huge-accessor.glb", &bytes),
        &["accessor 0 claims 2147483648 elements"],
    );
}

#[test]
fn indices_out_of_range() {
    let mut bin = good_bin();
    bin[36..38].copy_from_slice(&7u16.to_le_bytes());
    let bytes = glb(&triangle_json(3, Some(3), ONE_NODE, 44), &bin);
    expect_error(
        load_model("indices.glb", &bytes),
        &["indexes past the 3 vertices"],
    );
}

#[test]
fn nan_and_inf_vertex_positions() {
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let mut bin = f32_bytes(&[0.0, 0.0, 0.0, bad, 0.0, 0.0, 0.0, 1.0, 0.0]);
        bin.extend([0u8, 0, 1, 0, 2, 0, 0, 0]);
        let bytes = glb(&triangle_json(3, Some(3), ONE_NODE, 44), &bin);
        expect_error(
            load_model("nan.glb", &bytes),
            &["non-finite vertex position"],
        );
    }
}

#[test]
fn node_cycles() {
    let cycle = r#"[ { "mesh": 0, "children": [1] }, { "children": [0] } ]"#;
    let bytes = glb(&triangle_json(3, None, cycle, 44), &good_bin());
    expect_error(
        load_model("cycle.glb", &bytes),
        &["cycle.glb: node 0 is its own ancestor: the node hierarchy has a cycle"],
    );
    let self_loop = r#"[ { "mesh": 0, "children": [0] } ]"#;
    let bytes = glb(&triangle_json(3, None, self_loop, 44), &good_bin());
    expect_error(
        load_model("self.glb", &bytes),
        &["self.glb: node 0 is its own ancestor: the node hierarchy has a cycle"],
    );
}

#[test]
fn gltf_uris_may_not_leave_the_model_folder() {
    let outer = crate::common::tempdir::tempdir().unwrap();
    let model_dir = outer.path().join("model");
    std::fs::create_dir(&model_dir).unwrap();
    std::fs::write(outer.path().join("secret.bin"), vec![0u8; 36]).unwrap();
    let json = triangle_json(3, None, ONE_NODE, 36).replace(
        r#""byteLength": 36 } ] }"#,
        r#""byteLength": 36, "uri": "../secret.bin" } ] }"#,
    );
    let path = model_dir.join("escape.gltf");
    std::fs::write(&path, json).unwrap();
    let result = load_scene_with(
        &format!("[[gltf]]\npath = {:?}\n", path.display().to_string()),
        outer.path(),
    );
    expect_error(result, &["../secret.bin", "outside the model's folder"]);
    for uri in ["/etc/passwd", "file:///etc/passwd"] {
        let json = triangle_json(3, None, ONE_NODE, 36).replace(
            r#""byteLength": 36 } ] }"#,
            &format!(r#""byteLength": 36, "uri": "{uri}" }} ] }}"#),
        );
        std::fs::write(&path, json).unwrap();
        let result = load_scene_with(
            &format!("[[gltf]]\npath = {:?}\n", path.display().to_string()),
            outer.path(),
        );
        expect_error(result, &["outside the model's folder"]);
    }
}

#[test]
fn degenerate_and_zero_area_triangles_render_correctly() {
    // Triangle 0 is a good one facing the camera; 1 has a repeated vertex; 2 is collinear.
    let positions = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, // good
        0.2, 0.2, 0.1, 0.2, 0.2, 0.1, 0.5, 0.5, 0.1, // repeated vertex
        0.0, 0.0, 0.2, 0.5, 0.5, 0.2, 1.0, 1.0, 0.2, // collinear
    ];
    let json = triangle_json(9, None, ONE_NODE, 108)
        .replace(r#""byteLength": 36 }"#, r#""byteLength": 108 }"#);
    let bytes = glb(&json, &f32_bytes(&positions));
    let s = load_model("degenerate.glb", &bytes).unwrap();
    // The two zero-area triangles can never be hit and are left out of the BVH.
    assert_eq!(s.world.geometry.accel.len(), 1);
    let film = common::render(&s);
    assert!(film.color.iter().all(|c| c.is_finite()));
    assert!(
        film.depth.iter().any(|&d| d < 10.0),
        "the good triangle must be visible"
    );
}

#[test]
fn absurd_sample_counts_and_image_sizes() {
    let dir = Path::new(".");
    let bad = |camera: &str, render: &str| {
        let text = format!("[camera]\nposition = [0.0, 0.0, 0.0]\n{camera}\n[render]\n{render}\n");
        Loaded::from_toml(&text, "hostile.toml", "hostile", dir)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    let e = bad("", "spp = 1000000000").unwrap_err();
    assert!(e.contains("render.spp must be between 1 and 65536"), "{e}");
    let e = bad("width = 1000000\nheight = 1000000", "").unwrap_err();
    assert!(e.contains("width must be between 1 and 32768"), "{e}");
    // The largest accepted size is still refused before allocating if memory cannot hold it.
    let mut s = common::scene("[camera]\nposition = [0.0, 0.0, 0.0]\n");
    s.shot.set_size(32768, 32768).unwrap();
    let e = terrell::render(&s.world, &s.shot, &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("GiB"), "{e}");
}

#[test]
fn empty_scenes() {
    // No objects: a correct render of the sky alone.
    let s = common::scene(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nwidth = 8\nheight = 8\n[sky.uniform]\nradiance = [0.5, 0.5, 0.5]\n",
    );
    let film = common::render(&s);
    assert!(film.color.iter().all(|c| (c.x - 0.5).abs() < 1e-6));
    // An empty file: the camera is required.
    let e = Loaded::from_toml("", "empty.toml", "empty", Path::new("."))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("empty.toml:1:1") && e.contains("camera"), "{e}");
}

#[test]
fn values_beyond_the_f32_geometry_range() {
    let e = load_scene_with("[[sphere]]\nradius = 1e39\n", Path::new("."))
        .err()
        .unwrap();
    assert!(
        e.contains("hostile.toml:7:10") && e.contains("radius"),
        "{e}"
    );
    let e = load_scene_with(
        "[[sphere]]\nradius = 1e30\ntransform = { scale = 1e30 }\n",
        Path::new("."),
    )
    .err()
    .unwrap();
    assert!(
        e.contains("hostile.toml:6:1") && e.contains("beyond ±1e15 scene units"),
        "{e}"
    );
    // Found by the fuzzer: a sphere of radius 1e27 (finite in f32) made the BVH builder's
    // surface areas infinite; its build overflowed the stack, then indexed out of bounds.
    let e = load_scene_with(
        "[[cuboid]]\nsize = [2.0, 2.0, 2.0]\n[[sphere]]\nradius = 1.0506893771261986e27\n",
        Path::new("."),
    )
    .err()
    .unwrap();
    assert!(
        e.contains("sphere[0]: a vertex is placed at") && e.contains("beyond ±1e15 scene units"),
        "{e}"
    );
    // Far but within the bound: a sphere 10¹⁴ units across loads.
    assert!(load_scene_with("[[sphere]]\nradius = 1e14\n", Path::new(".")).is_ok());
    let e = load_scene_with(
        "[[sphere]]\nradius = 1.0\ntransform = { position = [1e39, 0.0, 0.0] }\n",
        Path::new("."),
    )
    .err()
    .unwrap();
    assert!(e.contains("position"), "{e}");
}

/// The scene file's own paths may use `..` (scenes commonly point at shared assets), and a
/// missing target is reported with the resolved path.
#[test]
fn scene_paths_with_dot_dot_resolve_against_the_scene_folder() {
    let e = load_scene_with(
        "[[gltf]]\npath = \"../nowhere/model.glb\"\n",
        Path::new("/tmp/a"),
    )
    .err()
    .unwrap();
    assert!(
        e.contains(
            &PathBuf::from("/tmp/a/../nowhere/model.glb")
                .display()
                .to_string()
        ),
        "{e}"
    );
}

/// Found by `tests/fuzz.rs`: gltf-json 1.4.1's validation indexes `accessors` with a
/// primitive's POSITION index before checking it, and panicked.
#[test]
fn regression_attribute_refers_past_the_accessors() {
    let json = triangle_json(3, None, ONE_NODE, 44).replace(r#""POSITION": 0"#, r#""POSITION": 5"#);
    let bytes = glb(&json, &good_bin());
    expect_error(
        load_model("past.glb", &bytes),
        &["refers to accessor 5, but the file has 1"],
    );
}

/// Found by `tests/fuzz.rs`: float index accessors reach an `unreachable!()` in gltf 1.4.1's
/// index reader.
#[test]
fn regression_float_indices() {
    // One float "index" fits the 6-byte view, so only the type is wrong.
    let json = triangle_json(3, Some(1), ONE_NODE, 44)
        .replace(r#""componentType": 5123"#, r#""componentType": 5126"#);
    let bytes = glb(&json, &good_bin());
    expect_error(
        load_model("float-indices.glb", &bytes),
        &["indices have elements of type F32"],
    );
}

/// A glTF whose one material uses the image `image_uri` (written as `image_bytes` beside it).
fn textured_model(dir: &Path, image_bytes: &[u8]) -> PathBuf {
    std::fs::write(dir.join("tex.png"), image_bytes).unwrap();
    let json = r#"{ "asset": { "version": "2.0" }, "scene": 0, "scenes": [ { "nodes": [0] } ],
      "nodes": [ { "mesh": 0 } ],
      "meshes": [ { "primitives": [ { "attributes": { "POSITION": 0 }, "material": 0 } ] } ],
      "materials": [ { "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } } ],
      "textures": [ { "source": 0 } ], "images": [ { "uri": "tex.png" } ],
      "accessors": [ { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0] } ],
      "bufferViews": [ { "buffer": 0, "byteOffset": 0, "byteLength": 36 } ],
      "buffers": [ { "byteLength": 36, "uri": "tri.bin" } ] }"#;
    std::fs::write(
        dir.join("tri.bin"),
        f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
    )
    .unwrap();
    let path = dir.join("textured.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

#[test]
fn texture_that_fails_to_decode() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    // A PNG signature followed by garbage.
    let mut bytes = b"\x89PNG\r\n\x1a\n".to_vec();
    bytes.extend((0..200u32).map(|i| (i * 37 % 251) as u8));
    let path = textured_model(dir.path(), &bytes);
    let result = load_scene_with(
        &format!("[[gltf]]\npath = {:?}\n", path.display().to_string()),
        dir.path(),
    );
    expect_error(
        result,
        &["textured.gltf: not a valid glTF 2.0 file: Format error decoding Png"],
    );
}

#[test]
fn required_extensions_terrell_lacks_are_named_and_optional_ones_warned_about() {
    let json = triangle_json(3, None, ONE_NODE, 44);
    let with = |used: &str, required: &str| {
        json.replacen(
            r#"{ "asset""#,
            &format!(
                r#"{{ "extensionsUsed": [{used}], "extensionsRequired": [{required}], "asset""#
            ),
            1,
        )
    };
    let draco = with(
        r#""KHR_draco_mesh_compression""#,
        r#""KHR_draco_mesh_compression""#,
    );
    expect_error(
        load_model("draco.glb", &glb(&draco, &good_bin())),
        &["KHR_draco_mesh_compression", "does not implement"],
    );
    // Optional: loads, with a warning naming it.
    let sheen = with(r#""KHR_materials_sheen""#, "");
    let s = load_model("sheen.glb", &glb(&sheen, &good_bin())).unwrap();
    assert!(
        s.warnings.iter().any(|w| w.contains("KHR_materials_sheen")),
        "{:?}",
        s.warnings
    );
    // A supported extension, even required, loads silently.
    let tt = with(r#""KHR_texture_transform""#, r#""KHR_texture_transform""#);
    let s = load_model("tt.glb", &glb(&tt, &good_bin())).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}
