//! Sizes read from files are checked before anything is allocated: the two files under 1 KB
//! that once aborted terrell (a sparse glTF accessor claiming 2³¹ elements, an OpenEXR sky
//! claiming a 60000 × 30000 data window) and their relatives are refused with one line and
//! exit code 1, run through the binary under `ulimit -v 1048576` (1 GiB of address space),
//! leaving no output file.

use crate::common::glb::{ONE_NODE, f32_bytes, glb, good_bin, triangle_json};
use std::path::Path;
use std::process::Command;

/// Runs `terrell render scene.toml` in `dir` under a 1 GiB address-space limit; returns (exit
/// code, stderr, files in `dir/out`).
pub(crate) fn render_limited(dir: &Path, scene: &str) -> (Option<i32>, String, Vec<String>) {
    render_limited_with(dir, scene, "")
}

/// `render_limited` with more arguments (`args`, as shell words).
pub(crate) fn render_limited_with(
    dir: &Path,
    scene: &str,
    args: &str,
) -> (Option<i32>, String, Vec<String>) {
    std::fs::write(dir.join("scene.toml"), scene).unwrap();
    std::fs::create_dir_all(dir.join("out")).unwrap();
    let bin = env!("CARGO_BIN_EXE_terrell");
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 1048576 && exec {bin} render scene.toml -o out/image --quiet {args}"
        ))
        .current_dir(dir)
        .env_remove("TERRELL_MEMORY_BUDGET")
        .output()
        .unwrap();
    let files = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        files,
    )
}

/// `render_limited` must refuse with exactly one line containing every one of `expected`.
pub(crate) fn refused(dir: &Path, scene: &str, expected: &[&str]) {
    refused_with(dir, scene, "", expected)
}

/// `refused` with more arguments.
pub(crate) fn refused_with(dir: &Path, scene: &str, args: &str, expected: &[&str]) {
    let (code, stderr, files) = render_limited_with(dir, scene, args);
    assert_eq!(code, Some(1), "exit code {code:?}; stderr: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "not one line: {stderr}");
    for x in expected {
        assert!(stderr.contains(x), "expected {x:?} in: {stderr}");
    }
    assert!(files.is_empty(), "left behind: {files:?}");
}

pub(crate) const CAMERA: &str = "[camera]\nposition = [0.0, 0.5, 3.0]\nwidth = 16\nheight = 16\n";

/// The first abort: POSITION is a sparse accessor without a buffer view claiming 2³¹
/// elements (25.8 GB once expanded), in a GLB under 1 KB.
#[test]
fn a_sparse_accessor_claiming_two_to_the_31_elements() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let json = r#"{ "asset": { "version": "2.0" }, "scene": 0, "scenes": [ { "nodes": [0] } ],
  "nodes": [ { "mesh": 0 } ],
  "meshes": [ { "primitives": [ { "attributes": { "POSITION": 0 } } ] } ],
  "accessors": [ { "componentType": 5126, "count": 2147483648, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0],
                   "sparse": { "count": 1,
                     "indices": { "bufferView": 0, "componentType": 5125 },
                     "values": { "bufferView": 1 } } } ],
  "bufferViews": [ { "buffer": 0, "byteOffset": 0, "byteLength": 4 },
                   { "buffer": 0, "byteOffset": 4, "byteLength": 12 } ],
  "buffers": [ { "byteLength": 16 } ] }"#;
    let mut bin = 0u32.to_le_bytes().to_vec();
    bin.extend(f32_bytes(&[0.0, 1.0, 0.0]));
    let bytes = glb(json, &bin);
    assert!(bytes.len() < 1024);
    std::fs::write(dir.path().join("sparse.glb"), &bytes).unwrap();
    refused(
        dir.path(),
        &format!("{CAMERA}[[gltf]]\npath = \"sparse.glb\"\n"),
        &[
            "scene.toml:",
            "reading the file's accessors needs",
            "GiB",
            "TERRELL_MEMORY_BUDGET",
        ],
    );
}

/// Sparse entries that do not fit their views, or outnumber the accessor.
#[test]
fn sparse_accessors_that_do_not_fit_their_views() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let sparse = |count: u64, sparse_count: u64, values_len: u64| {
        format!(
            r#"{{ "asset": {{ "version": "2.0" }}, "scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "nodes": [ {{ "mesh": 0 }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0 }} }} ] }} ],
  "accessors": [ {{ "bufferView": 2, "componentType": 5126, "count": {count}, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0],
                   "sparse": {{ "count": {sparse_count},
                     "indices": {{ "bufferView": 0, "componentType": 5125 }},
                     "values": {{ "bufferView": 1 }} }} }} ],
  "bufferViews": [ {{ "buffer": 0, "byteOffset": 0, "byteLength": 4 }},
                   {{ "buffer": 0, "byteOffset": 4, "byteLength": {values_len} }},
                   {{ "buffer": 0, "byteOffset": 16, "byteLength": 36 }} ],
  "buffers": [ {{ "byteLength": 52 }} ] }}"#
        )
    };
    let mut bin = 0u32.to_le_bytes().to_vec();
    bin.extend(f32_bytes(&[0.0, 1.0, 0.0]));
    bin.extend(f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]));
    for (name, json, expected) in [
        (
            "more.glb",
            sparse(3, 5, 12),
            "accessor 0 has 5 sparse entries but only 3 elements",
        ),
        (
            "short.glb",
            sparse(3, 2, 12),
            "accessor 0's 2 sparse indices do not fit buffer view 0",
        ),
        (
            "values.glb",
            sparse(3, 1, 8),
            "accessor 0's 1 sparse values do not fit buffer view 1",
        ),
    ] {
        std::fs::write(dir.path().join(name), glb(&json, &bin)).unwrap();
        refused(
            dir.path(),
            &format!("{CAMERA}[[gltf]]\npath = {name:?}\n"),
            &["scene.toml:", expected],
        );
    }
}

/// A buffer view reaching past its buffer, and an accessor past its view.
#[test]
fn views_past_their_buffers_and_accessors_past_their_views() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let past_buffer = triangle_json(3, None, ONE_NODE, 44).replace(
        r#""byteOffset": 0, "byteLength": 36"#,
        r#""byteOffset": 40, "byteLength": 36"#,
    );
    std::fs::write(dir.path().join("view.glb"), glb(&past_buffer, &good_bin())).unwrap();
    refused(
        dir.path(),
        &format!("{CAMERA}[[gltf]]\npath = \"view.glb\"\n"),
        &["buffer view 0 (bytes 40..76) reaches past the end of buffer 0 (44 bytes)"],
    );
    let past_view = triangle_json(4, None, ONE_NODE, 44);
    std::fs::write(dir.path().join("acc.glb"), glb(&past_view, &good_bin())).unwrap();
    refused(
        dir.path(),
        &format!("{CAMERA}[[gltf]]\npath = \"acc.glb\"\n"),
        &["accessor 0 claims 4 elements of 12 bytes, more than its buffer view 0 holds (36 bytes)"],
    );
}

/// A tiny valid OpenEXR sky, written by the exr crate: 4 × 2 RGBA f32.
fn small_exr(path: &Path) {
    use exr::prelude::*;
    write_rgba_file(path, 4, 2, |_, _| (0.5f32, 0.5f32, 0.5f32, 1.0f32)).unwrap();
}

/// Rewrites the `dataWindow` attribute (box2i: x_min, y_min, x_max, y_max) of an OpenEXR file.
fn set_data_window(bytes: &mut [u8], window: [i32; 4]) {
    let key = b"dataWindow\0box2i\0";
    let at = bytes
        .windows(key.len())
        .position(|w| w == key)
        .expect("a dataWindow attribute")
        + key.len()
        + 4; // the attribute's size
    for (i, v) in window.iter().enumerate() {
        bytes[at + 4 * i..at + 4 * i + 4].copy_from_slice(&v.to_le_bytes());
    }
}

/// The second abort: an OpenEXR sky whose header claims a 60000 × 30000 data window.
#[test]
fn an_exr_sky_claiming_a_60000_by_30000_data_window() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("sky.exr");
    small_exr(&path);
    let mut bytes = std::fs::read(&path).unwrap();
    set_data_window(&mut bytes, [0, 0, 59_999, 29_999]);
    assert!(bytes.len() < 1024);
    std::fs::write(&path, &bytes).unwrap();
    refused(
        dir.path(),
        &format!("{CAMERA}[sky.map]\npath = \"sky.exr\"\n"),
        &[
            "scene.toml:",
            "the 60000 × 30000 sky map needs",
            "GiB",
            "TERRELL_MEMORY_BUDGET",
        ],
    );
}

/// Inverted and negative data windows are refused by the header reader, not allocated.
#[test]
fn exr_skies_with_inverted_or_negative_windows() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("sky.exr");
    for window in [
        [0, 0, -5, 1],
        [10, 10, 3, 3],
        [-2_000_000_000, 0, 2_000_000_000, 1],
    ] {
        small_exr(&path);
        let mut bytes = std::fs::read(&path).unwrap();
        set_data_window(&mut bytes, window);
        std::fs::write(&path, &bytes).unwrap();
        refused(
            dir.path(),
            &format!("{CAMERA}[sky.map]\npath = \"sky.exr\"\n"),
            &["scene.toml:", "sky"],
        );
    }
}

/// A Radiance HDR sky whose header claims 60000 × 30000 texels.
#[test]
fn an_hdr_sky_claiming_a_60000_by_30000_image() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let header = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 30000 +X 60000\n";
    let mut bytes = header.to_vec();
    bytes.extend([128u8, 128, 128, 128].repeat(8));
    std::fs::write(dir.path().join("sky.hdr"), &bytes).unwrap();
    refused(
        dir.path(),
        &format!("{CAMERA}[sky.map]\npath = \"sky.hdr\"\n"),
        &["scene.toml:", "the 60000 × 30000 sky map needs", "GiB"],
    );
}

/// A checkpoint whose data window is not the image's is refused before it is read.
#[test]
fn a_checkpoint_of_another_size_is_refused() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let scene = "[camera]\nposition = [0.0, 0.5, 3.0]\nwidth = 16\nheight = 8\n[render]\nspp = 2\n[[sphere]]\nradius = 1.0\n";
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let bin = env!("CARGO_BIN_EXE_terrell");
    let run = |extra: &[&str]| {
        Command::new(bin)
            .args([
                "render",
                "scene.toml",
                "--quiet",
                "--checkpoint",
                "c.exr",
                "-o",
                "out/image",
            ])
            .args(extra)
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    assert!(run(&[]).status.success());
    // Another size: its fingerprint differs, so the message says to start afresh.
    let out = run(&["--width", "32"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("c.exr") && stderr.contains("start afresh"),
        "{stderr}"
    );
    // The same fingerprint over a forged data window: refused by its size, not asserted on.
    let mut bytes = std::fs::read(dir.path().join("c.exr")).unwrap();
    set_data_window(&mut bytes, [0, 0, 59_999, 29_999]);
    std::fs::write(dir.path().join("c.exr"), &bytes).unwrap();
    let out = run(&[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("the checkpoint holds 60000 × 30000 pixels, the image is 16 × 8"),
        "{stderr}"
    );
}

/// The budget variable must be a size.
#[test]
fn an_unreadable_memory_budget_is_refused() {
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args(["render", "--quiet", "--width", "8", "--height", "8", "-o"])
        .arg(crate::common::tempdir::tempdir().unwrap().path().join("x"))
        .env("TERRELL_MEMORY_BUDGET", "lots")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("TERRELL_MEMORY_BUDGET must be a positive number of bytes"),
        "{stderr}"
    );
}
