//! The hostile-input families that are not about sizes alone, each case run through the
//! binary under `ulimit -v 1048576` and refused with its own message, exit code 1 and no
//! output: TOML nesting and size bombs; OpenEXR skies truncated inside a tile, without colour
//! channels, or with NaN and infinite texels; checkpoints of another scene, another layout
//! version, truncated or corrupted; GeoJSON catalogues with NaN, infinities, wrong types and
//! huge strings; GLBs with NaN or infinite normals, texture coordinates, tangents and node
//! matrices, and corrupt embedded textures.

use crate::common::glb::{f32_bytes, glb};
use crate::sizes::{CAMERA, refused, refused_with};
use std::path::Path;

/// A scene whose sky is the file `sky`.
fn sky_scene(sky: &str) -> String {
    format!("{CAMERA}[sky.map]\npath = {sky:?}\n[[sphere]]\nradius = 1.0\n")
}

#[test]
fn toml_nesting_bombs() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let n = 100_000;
    let arrays = format!("{CAMERA}x = {}{}\n", "[".repeat(n), "]".repeat(n));
    refused(
        dir.path(),
        &arrays,
        &[
            "scene.toml:5:",
            "cannot recurse further; max recursion depth met",
        ],
    );
    let tables = format!("{CAMERA}x = {}1{}\n", "{ a = ".repeat(n), " }".repeat(n));
    refused(
        dir.path(),
        &tables,
        &[
            "scene.toml:5:",
            "cannot recurse further; max recursion depth met",
        ],
    );
}

#[test]
fn a_toml_size_bomb() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    // 48 MB of one array of small numbers: a few hundred bytes each once parsed.
    let numbers = "0,".repeat(24_000_000);
    let scene = format!("{CAMERA}[render]\nx = [{numbers}]\n");
    // 78 bytes a byte of text, measured (src/loader/mod.rs): 48 MB need 3.6 GiB.
    refused(
        dir.path(),
        &scene,
        &[&format!(
            "scene.toml: parsing this scene file of {} bytes needs 3.6 GiB, more than \
             terrell's memory budget of 0.5 GiB",
            scene.len()
        )],
    );
}

/// A tiled 64 × 32 RGBA sky written by the exr crate.
fn tiled_exr(path: &Path, value: impl Fn(usize, usize) -> f32 + Sync) {
    use exr::prelude::*;
    let channels = SpecificChannels::rgba(|p: Vec2<usize>| {
        let v = value(p.x(), p.y());
        (v, v, v, 1.0f32)
    });
    let mut encoding = Encoding::SMALL_LOSSLESS;
    encoding.blocks = Blocks::Tiles(Vec2(16, 16));
    let layer = Layer::new((64, 32), LayerAttributes::named("sky"), encoding, channels);
    Image::from_layer(layer).write().to_file(path).unwrap();
}

#[test]
fn exr_skies_truncated_inside_a_tile() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("sky.exr");
    tiled_exr(&path, |x, y| (x + y) as f32 * 0.01);
    let bytes = std::fs::read(&path).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() * 2 / 3]).unwrap();
    refused(
        dir.path(),
        &sky_scene("sky.exr"),
        &["sky map sky.exr: cannot read OpenEXR image: invalid: reference to missing bytes"],
    );
}

#[test]
fn exr_skies_with_nan_or_infinite_texels() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    for (name, bad, shown) in [
        ("nan.exr", f32::NAN, "[NaN, NaN, NaN]"),
        ("inf.exr", f32::INFINITY, "[inf, inf, inf]"),
    ] {
        tiled_exr(&dir.path().join(name), |x, y| {
            if (x, y) == (5, 7) { bad } else { 0.5 }
        });
        refused(
            dir.path(),
            &sky_scene(name),
            &[&format!(
                "sky map {name}: texel (5, 7) (column, row from the top) is {shown}; a sky map \
                 must hold finite radiance"
            )],
        );
    }
}

#[test]
fn exr_skies_without_colour_channels_or_of_integer_type() {
    use exr::prelude::*;
    let dir = crate::common::tempdir::tempdir().unwrap();
    let depth = AnyChannel::new("Z", FlatSamples::F32(vec![1.0; 8 * 4]));
    let layer = Layer::new(
        (8, 4),
        LayerAttributes::named("depth"),
        Encoding::UNCOMPRESSED,
        AnyChannels::sort(vec![depth].into()),
    );
    Image::from_layer(layer)
        .write()
        .to_file(dir.path().join("z.exr"))
        .unwrap();
    refused(
        dir.path(),
        &sky_scene("z.exr"),
        &[
            "sky map z.exr: the OpenEXR image has no R, G and B channels (its first layer has \"Z\")",
        ],
    );
    let rgb: Vec<AnyChannel<FlatSamples>> = ["B", "G", "R"]
        .iter()
        .map(|c| AnyChannel::new(*c, FlatSamples::U32(vec![7; 8 * 4])))
        .collect();
    let layer = Layer::new(
        (8, 4),
        LayerAttributes::named("ints"),
        Encoding::UNCOMPRESSED,
        AnyChannels::sort(rgb.into()),
    );
    Image::from_layer(layer)
        .write()
        .to_file(dir.path().join("u32.exr"))
        .unwrap();
    refused(
        dir.path(),
        &sky_scene("u32.exr"),
        &["sky map u32.exr: the OpenEXR image's channel \"B\" holds unsigned integers"],
    );
}

const CHECKPOINTED: &str = "[camera]\nposition = [0.0, 0.5, 3.0]\nwidth = 16\nheight = 8\n[render]\nspp = 4\n[[sphere]]\nradius = 1.0\n";

/// A checkpoint of `CHECKPOINTED` at `dir/c.exr`, made by a render stopped after 2 samples.
fn checkpoint(dir: &Path) -> Vec<u8> {
    let (code, stderr, _) =
        crate::sizes::render_limited_with(dir, CHECKPOINTED, "--checkpoint c.exr --spp 2");
    assert_eq!(code, Some(0), "{stderr}");
    std::fs::remove_dir_all(dir.join("out")).unwrap();
    std::fs::read(dir.join("c.exr")).unwrap()
}

#[test]
fn checkpoints_of_another_scene_or_version_truncated_or_corrupted() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let good = checkpoint(dir.path());
    let resume = "--checkpoint c.exr";
    // Another scene.
    refused_with(
        dir.path(),
        &CHECKPOINTED.replace("radius = 1.0", "radius = 1.5"),
        resume,
        &["c.exr: this checkpoint was made by a different scene or settings"],
    );
    // Another layout version.
    let key = b"terrell.checkpoint.version\0string\0\x01\0\0\0";
    let at = good.windows(key.len()).position(|w| w == key).unwrap() + key.len();
    let mut other = good.clone();
    other[at] = b'2';
    std::fs::write(dir.path().join("c.exr"), &other).unwrap();
    refused_with(
        dir.path(),
        CHECKPOINTED,
        resume,
        &["c.exr: the checkpoint's layout is version 2, this terrell reads version 1"],
    );
    // Truncated.
    std::fs::write(dir.path().join("c.exr"), &good[..good.len() * 3 / 4]).unwrap();
    refused_with(
        dir.path(),
        CHECKPOINTED,
        resume,
        &["c.exr: cannot read the checkpoint's sums (invalid: reference to missing bytes)"],
    );
    // Corrupted: each of a spread of bytes after the header flipped in turn.
    let header_end = at + 64;
    for k in 1..8 {
        let mut bad = good.clone();
        let i = header_end + (good.len() - header_end) * k / 8;
        bad[i] ^= 0x10;
        std::fs::write(dir.path().join("c.exr"), &bad).unwrap();
        // A flipped bit inside compressed data may fail to decompress, or decompress into
        // other sums, which the checksum catches: either way, one of two messages.
        let (code, stderr, files) =
            crate::sizes::render_limited_with(dir.path(), CHECKPOINTED, resume);
        assert_eq!(code, Some(1), "byte {i}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(files.is_empty(), "{files:?}");
        let caught = [
            "c.exr: cannot read the checkpoint's sums",
            "c.exr: the checkpoint is corrupted (its sums do not match the checksum in its header)",
        ];
        assert!(
            caught.iter().any(|c| stderr.contains(c)),
            "byte {i}: {stderr}"
        );
    }
}

/// A catalogue of one star whose feature is `feature`.
fn catalogue_scene(dir: &Path, name: &str, feature: &str) -> String {
    std::fs::write(
        dir.join(name),
        format!(r#"{{ "type": "FeatureCollection", "features": [ {feature} ] }}"#),
    )
    .unwrap();
    format!("{CAMERA}[stars]\ncatalogue = {name:?}\n")
}

#[test]
fn geojson_with_nan_infinities_wrong_types_and_huge_strings() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let star = |mag: &str, ra: &str| {
        format!(
            r#"{{ "type": "Feature", "properties": {{ "mag": {mag} }},
                 "geometry": {{ "type": "Point", "coordinates": [{ra}, 10.0] }} }}"#
        )
    };
    for (name, feature, expected) in [
        (
            "nan.json",
            star("NaN", "20.0"),
            "star catalogue nan.json: not valid JSON: expected value at line 1 column",
        ),
        (
            "inf.json",
            star("1e999", "20.0"),
            "star catalogue inf.json: not valid JSON: number out of range at line 1 column",
        ),
        (
            "type.json",
            star("\"bright\"", "20.0"),
            "star catalogue type.json: feature 0: expected properties.mag and geometry.coordinates",
        ),
        (
            "ra.json",
            star("3.0", "[1, 2]"),
            "star catalogue ra.json: feature 0: expected properties.mag and geometry.coordinates",
        ),
    ] {
        let scene = catalogue_scene(dir.path(), name, &feature);
        refused(dir.path(), &scene, &[expected]);
    }
    // A name of 80 MB: the parsed catalogue would take several times the text.
    let long = format!(
        r#"{{ "type": "Feature", "properties": {{ "mag": 3.0, "name": "{}" }},
             "geometry": {{ "type": "Point", "coordinates": [20.0, 10.0] }} }}"#,
        "a".repeat(80_000_000)
    );
    let scene = catalogue_scene(dir.path(), "long.json", &long);
    refused(
        dir.path(),
        &scene,
        &[
            "the star catalogue long.json (",
            "needs 0.6 GiB, more than terrell's memory budget",
        ],
    );
}

/// A GLB of one triangle with `attributes` (extra JSON attribute entries, accessors 1..) whose
/// data follows the positions in the BIN chunk, and node `node`.
fn triangle_with(node: &str, attributes: &[(&str, &str, &[f32])]) -> Vec<u8> {
    let mut bin = f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let (mut attrs, mut accessors, mut views) = (String::new(), String::new(), String::new());
    for (i, (semantic, kind, values)) in attributes.iter().enumerate() {
        let k = i + 1;
        attrs.push_str(&format!(r#", "{semantic}": {k}"#));
        accessors.push_str(&format!(
            r#", {{ "bufferView": {k}, "componentType": 5126, "count": 3, "type": "{kind}" }}"#
        ));
        views.push_str(&format!(
            r#", {{ "buffer": 0, "byteOffset": {}, "byteLength": {} }}"#,
            bin.len(),
            values.len() * 4
        ));
        bin.extend(f32_bytes(values));
    }
    let json = format!(
        r#"{{ "asset": {{ "version": "2.0" }}, "scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "nodes": [ {node} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0{attrs} }} }} ] }} ],
  "accessors": [ {{ "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0] }}{accessors} ],
  "bufferViews": [ {{ "buffer": 0, "byteOffset": 0, "byteLength": 36 }}{views} ],
  "buffers": [ {{ "byteLength": {} }} ] }}"#,
        bin.len()
    );
    glb(&json, &bin)
}

#[test]
fn nan_and_infinities_in_normals_uvs_tangents_and_node_matrices() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (nan, inf) = (f32::NAN, f32::INFINITY);
    let node = r#"{ "mesh": 0 }"#;
    let normals: &[f32] = &[0.0, 0.0, 1.0, 0.0, nan, 1.0, 0.0, 0.0, 1.0];
    let uvs: &[f32] = &[0.0, 0.0, inf, 0.0, 0.0, 1.0];
    let tangents: &[f32] = &[1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, nan, 1.0, 0.0, 0.0, 1.0];
    let cases: [(&str, Vec<u8>, &str); 4] = [
        (
            "normals.glb",
            triangle_with(node, &[("NORMAL", "VEC3", normals)]),
            "glTF normals.glb: mesh 0: vertex 1 has a non-finite normal [0, NaN, 1]",
        ),
        (
            "uvs.glb",
            triangle_with(node, &[("TEXCOORD_0", "VEC2", uvs)]),
            "glTF uvs.glb: mesh 0: vertex 1 has a non-finite texture coordinate [inf, 0]",
        ),
        (
            "tangents.glb",
            triangle_with(node, &[("TANGENT", "VEC4", tangents)]),
            "glTF tangents.glb: mesh 0: vertex 1 has a non-finite tangent [1, 0, 0, NaN]",
        ),
        (
            "matrix.glb",
            triangle_with(
                r#"{ "mesh": 0, "matrix": [1e39, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] }"#,
                &[],
            ),
            "glTF matrix.glb: node 0 has a non-finite transform",
        ),
    ];
    for (name, bytes, expected) in cases {
        std::fs::write(dir.path().join(name), bytes).unwrap();
        refused(
            dir.path(),
            &format!("{CAMERA}[[gltf]]\npath = {name:?}\n"),
            &[expected],
        );
    }
}

#[test]
fn corrupt_textures_inside_a_glb() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    // A PNG signature and header chunk start, then garbage.
    let mut png = b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR".to_vec();
    png.extend((0..200u32).map(|i| (i * 37 % 251) as u8));
    let mut bin = f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    bin.extend(f32_bytes(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0]));
    let png_at = bin.len();
    bin.extend(&png);
    let json = format!(
        r#"{{ "asset": {{ "version": "2.0" }}, "scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "nodes": [ {{ "mesh": 0 }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "TEXCOORD_0": 1 }},
                                  "material": 0 }} ] }} ],
  "materials": [ {{ "pbrMetallicRoughness": {{ "baseColorTexture": {{ "index": 0 }} }} }} ],
  "textures": [ {{ "source": 0 }} ],
  "images": [ {{ "bufferView": 2, "mimeType": "image/png" }} ],
  "accessors": [ {{ "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0] }},
                 {{ "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2" }} ],
  "bufferViews": [ {{ "buffer": 0, "byteOffset": 0, "byteLength": 36 }},
                   {{ "buffer": 0, "byteOffset": 36, "byteLength": 24 }},
                   {{ "buffer": 0, "byteOffset": {png_at}, "byteLength": {} }} ],
  "buffers": [ {{ "byteLength": {} }} ] }}"#,
        png.len(),
        bin.len()
    );
    std::fs::write(dir.path().join("tex.glb"), glb(&json, &bin)).unwrap();
    refused(
        dir.path(),
        &format!("{CAMERA}[[gltf]]\npath = \"tex.glb\"\n"),
        &["glTF tex.glb: not a valid glTF 2.0 file: Format error decoding Png: CRC error"],
    );
}
