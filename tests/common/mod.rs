//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod glb;

use std::path::{Path, PathBuf};
use terrell::{Film, Scene};

/// Parses and validates scene text (relative paths resolve against the project root).
pub fn scene(toml: &str) -> Scene {
    Scene::from_toml(
        toml,
        "test.toml",
        "test",
        Path::new(env!("CARGO_MANIFEST_DIR")),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Renders on a pool of `threads` threads.
pub fn render_with_threads(scene: &Scene, threads: usize) -> Film {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| terrell::render(scene, &|_, _| {}).unwrap())
}

/// Renders on the global pool.
pub fn render(scene: &Scene) -> Film {
    terrell::render(scene, &|_, _| {}).unwrap()
}

/// The shared assets folder, from TERRELL_SHARED (tests that need it are #[ignore]d).
pub fn shared() -> PathBuf {
    let dir = std::env::var_os("TERRELL_SHARED")
        .expect("set TERRELL_SHARED to the shared assets folder (e.g. ../shared)");
    PathBuf::from(dir)
}

/// The project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}
