//! Fuzzing on the stable toolchain, with proptest as the engine: mutated scene files and
//! mutated glTF/GLB files must give `Ok` or a clean error — never a panic, never a hang.
//!
//! Bounded by the case count: proptest's default (256 per target) in `cargo test`, more in CI
//! (`.ci/run` sets `PROPTEST_CASES`). Failures are minimised and recorded by proptest in
//! `tests/it/fuzz.proptest-regressions` (named in [`config`]: proptest's default would put it
//! elsewhere for a module of a test binary), which is committed: the corpus of crashers found and
//! fixed, replayed first on every run.

use crate::common;

use common::glb::{ONE_NODE, glb, good_bin, triangle_json};
use proptest::prelude::*;
use std::path::Path;
use terrell::Loaded;
use terrell::loader::builtin;

/// The case count from `PROPTEST_CASES` (proptest's default), with the committed corpus of
/// past failures read from and written to this module's own file.
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::Direct(
                "tests/it/fuzz.proptest-regressions",
            ),
        )),
        ..ProptestConfig::default()
    }
}

/// One edit of a text or byte string.
#[derive(Clone, Debug)]
enum Edit {
    /// Remove `len` bytes at `at` (positions are taken modulo the length).
    Delete { at: usize, len: usize },
    /// Insert these bytes at `at`.
    Insert { at: usize, bytes: Vec<u8> },
    /// Overwrite one byte.
    Set { at: usize, byte: u8 },
    /// Replace the number that starts at or after `at` with `value`.
    Number { at: usize, value: String },
    /// Keep only the first `len` bytes.
    Truncate { len: usize },
}

fn edit() -> impl Strategy<Value = Edit> {
    let numbers = prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("1e308".to_string()),
        Just("-1e-320".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("9223372036854775807".to_string()),
        Just("1e39".to_string()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
    ];
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (
            any::<usize>(),
            proptest::collection::vec(any::<u8>(), 1..12)
        )
            .prop_map(|(at, bytes)| Edit::Insert { at, bytes }),
        (
            any::<usize>(),
            prop_oneof![
                Just(b'['),
                Just(b']'),
                Just(b'"'),
                Just(b'='),
                Just(b'\n'),
                any::<u8>()
            ]
        )
            .prop_map(|(at, byte)| Edit::Set { at, byte }),
        (any::<usize>(), numbers).prop_map(|(at, value)| Edit::Number { at, value }),
        any::<usize>().prop_map(|len| Edit::Truncate { len }),
    ]
}

fn apply(mut data: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = data.len().max(1);
        match e {
            Edit::Delete { at, len } => {
                let at = at % n;
                let end = (at + len).min(data.len());
                data.drain(at.min(end)..end);
            }
            Edit::Insert { at, bytes } => {
                let at = at % (data.len() + 1);
                data.splice(at..at, bytes.iter().copied());
            }
            Edit::Set { at, byte } => {
                if !data.is_empty() {
                    let i = at % data.len();
                    data[i] = *byte;
                }
            }
            Edit::Number { at, value } => {
                let start = (at % n..data.len()).find(|&i| data[i].is_ascii_digit());
                if let Some(s) = start {
                    let end = (s..data.len())
                        .find(|&i| !(data[i].is_ascii_digit() || b".eE-+".contains(&data[i])))
                        .unwrap_or(data.len());
                    data.splice(s..end, value.bytes());
                }
            }
            Edit::Truncate { len } => data.truncate(len % n),
        }
    }
    keep_case(&data);
    data
}

/// Writes the input about to be tried to the file `FUZZ_LAST_CASE` names, if set: a crash that
/// no test harness survives (a stack overflow, an abort) leaves its culprit there.
fn keep_case(data: &[u8]) {
    if let Some(path) = std::env::var_os("FUZZ_LAST_CASE") {
        let _ = std::fs::write(path, data);
    }
}

proptest! {
    #![proptest_config(config())]

    /// Every built-in scene, mutated: parse and validate (which builds the BVH) without a panic.
    #[test]
    fn mutated_scene_files(scene in 0..builtin::SCENES.len(), edits in proptest::collection::vec(edit(), 1..6)) {
        let text = apply(builtin::SCENES[scene].source.as_bytes().to_vec(), &edits);
        let text = String::from_utf8_lossy(&text);
        let result = Loaded::from_toml(&text, "fuzz.toml", "fuzz", Path::new("."));
        if let Err(e) = result {
            let message = e.to_string();
            prop_assert!(!message.is_empty() && !message.contains('\n'), "{message:?}");
        }
    }

    /// Arbitrary text is refused (or, rarely, accepted) cleanly.
    #[test]
    fn arbitrary_scene_text(text in "(\\PC|\n|\\[|\\]|=|\"){0,200}") {
        let _ = Loaded::from_toml(&text, "fuzz.toml", "fuzz", Path::new("."));
    }

    /// A valid GLB, mutated: load it or refuse it, without a panic.
    #[test]
    fn mutated_glb_files(edits in proptest::collection::vec(edit(), 1..5)) {
        let good = glb(&triangle_json(3, Some(3), ONE_NODE, 44), &good_bin());
        load_mutated("fuzz.glb", &apply(good, &edits))?;
    }

    /// A real model when the shared assets are at hand (Box.glb, 1.6 kB), mutated.
    #[test]
    fn mutated_khronos_box(edits in proptest::collection::vec(edit(), 1..5)) {
        if let Some(shared) = std::env::var_os("TERRELL_SHARED") {
            let good = std::fs::read(Path::new(&shared).join("assets/gltf/Box/Box.glb")).unwrap();
            load_mutated("box.glb", &apply(good, &edits))?;
        }
    }
}

fn load_mutated(name: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    let text = format!(
        "[camera]\nposition = [0.0, 0.5, 3.0]\nwidth = 8\nheight = 8\n[[gltf]]\npath = {:?}\n",
        path.display().to_string()
    );
    match Loaded::from_toml(&text, "fuzz.toml", "fuzz", dir.path()) {
        Ok(scene) => {
            let film = common::render(&scene);
            prop_assert!(film.color.iter().all(|c| c.is_finite()));
        }
        // A panic inside the gltf crate is caught and named; the fuzzers count it as a failure:
        // every such input needs a check before the crate sees it, with its own message.
        Err(e) => prop_assert!(
            !e.to_string().contains("failed on malformed data"),
            "the gltf crate panicked: {e}"
        ),
    }
    Ok(())
}

/// A small valid OpenEXR image (4 × 2 RGBA f32), as bytes.
fn small_exr() -> Vec<u8> {
    use exr::prelude::*;
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("s.exr");
    write_rgba_file(&path, 4, 2, |x, y| (x as f32, y as f32, 0.5f32, 1.0f32)).unwrap();
    std::fs::read(path).unwrap()
}

/// A small valid Radiance HDR image (3 × 2, flat RGBE), as bytes.
fn small_hdr() -> Vec<u8> {
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n".to_vec();
    bytes.extend([128u8, 64, 32, 129].repeat(6));
    bytes
}

/// A real checkpoint of a 6 × 4 image, and the fingerprint it was written with.
fn small_checkpoint() -> Vec<u8> {
    use terrell::render::progressive::Accumulation;
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("c.exr");
    let mut acc = Accumulation::new(6, 4);
    acc.samples.iter_mut().for_each(|n| *n = 3);
    terrell::output::checkpoint::write(&acc, "fuzz", &path).unwrap();
    std::fs::read(path).unwrap()
}

const CATALOGUE: &str = r#"{"type":"FeatureCollection","features":[
{"type":"Feature","id":1,"properties":{"mag":1.0,"bv":"0.5"},"geometry":{"type":"Point","coordinates":[10.0,20.0]}},
{"type":"Feature","id":2,"properties":{"mag":-1.5,"bv":"-0.2"},"geometry":{"type":"Point","coordinates":[-170.0,-60.0]}}]}"#;

/// Loads a scene whose `table` names `file` (written from `bytes`); a refusal must be one
/// line, and an accepted scene must render finite values.
fn load_with_file(file: &str, bytes: &[u8], table: &str) -> Result<(), TestCaseError> {
    let dir = crate::common::tempdir::tempdir().unwrap();
    std::fs::write(dir.path().join(file), bytes).unwrap();
    let text = format!("[camera]\nposition = [0.0, 0.0, 0.0]\nwidth = 8\nheight = 8\n{table}\n");
    match Loaded::from_toml(&text, "fuzz.toml", "fuzz", dir.path()) {
        Ok(scene) => {
            let film = common::render(&scene);
            prop_assert!(film.color.iter().all(|c| c.is_finite()));
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(!message.contains('\n'), "{message:?}");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// An OpenEXR sky map, mutated.
    #[test]
    fn mutated_exr_skies(edits in proptest::collection::vec(edit(), 1..5)) {
        load_with_file("sky.exr", &apply(small_exr(), &edits), "[sky.map]\npath = \"sky.exr\"")?;
    }

    /// A Radiance HDR sky map, mutated.
    #[test]
    fn mutated_hdr_skies(edits in proptest::collection::vec(edit(), 1..5)) {
        load_with_file("sky.hdr", &apply(small_hdr(), &edits), "[sky.map]\npath = \"sky.hdr\"")?;
    }

    /// A GeoJSON star catalogue, mutated.
    #[test]
    fn mutated_star_catalogues(edits in proptest::collection::vec(edit(), 1..6)) {
        let bytes = apply(CATALOGUE.as_bytes().to_vec(), &edits);
        load_with_file("stars.json", &bytes, "[stars]\ncatalogue = \"stars.json\"")?;
    }

    /// A checkpoint, mutated: read back or refused, never a panic or an oversized allocation.
    #[test]
    fn mutated_checkpoints(edits in proptest::collection::vec(edit(), 1..5)) {
        let dir = crate::common::tempdir::tempdir().unwrap();
        let path = dir.path().join("c.exr");
        std::fs::write(&path, apply(small_checkpoint(), &edits)).unwrap();
        match terrell::output::checkpoint::read(&path, "fuzz", (6, 4)) {
            Ok(acc) => prop_assert!(acc.sums.len() == 24 && acc.samples.len() == 24),
            Err(e) => prop_assert!(!e.to_string().contains('\n')),
        }
    }
}
