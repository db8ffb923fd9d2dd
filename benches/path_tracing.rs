//! Path tracing throughput: camera samples per second (each a whole path, 1 thread) for the
//! thesis's world (the built-in default scene: plain, towers, hollow cube; sun and gradient
//! sky) and, with TERRELL_SHARED set, a glTF asset scene (the DamagedHelmet under an
//! importance-sampled HDR sky), with direct lighting for comparison and with the spectral
//! (Doppler) path at β = 0.9.
//!
//! Run with `cargo bench --bench path_tracing`; compare the numbers within one run.

#[path = "scenes.rs"]
mod scenes;

use divan::Bencher;
use terrell::{Loaded, Overrides, Speed};

const WIDTH: u32 = 240;
const HEIGHT: u32 = 135;

fn main() {
    divan::main();
}

/// `name` (built in, or a file under `scenes/`) at the benchmark's size, 1 sample per pixel.
fn scene(name: &str, shading: terrell::format::Shading, beta: Option<f64>) -> Option<Loaded> {
    let path = if name == "default" {
        name.to_owned()
    } else {
        std::env::var_os("TERRELL_SHARED")?;
        format!("{}/scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))
    };
    let overrides = Overrides {
        width: Some(WIDTH),
        height: Some(HEIGHT),
        spp: Some(1),
        shading: Some(shading),
        speed: beta.map(Speed::Beta),
        headlight: beta.map(|_| true),
        doppler: beta.map(|_| true),
        ..Overrides::default()
    };
    Some(Loaded::open_with(&path, &overrides).unwrap())
}

fn bench(bencher: Bencher, scene: Option<Loaded>) {
    match scene {
        Some(scene) => scenes::bench_render(bencher, &scene),
        None => eprintln!("skipped: set TERRELL_SHARED for the asset scene"),
    }
}

use terrell::format::Shading::{Direct, Path};

const SCENES: [&str; 2] = ["default", "helmet"];

#[divan::bench(args = SCENES, sample_count = 5, sample_size = 1)]
fn direct(bencher: Bencher, name: &str) {
    bench(bencher, scene(name, Direct, None));
}

#[divan::bench(args = SCENES, sample_count = 5, sample_size = 1)]
fn path(bencher: Bencher, name: &str) {
    bench(bencher, scene(name, Path, None));
}

#[divan::bench(args = SCENES, sample_count = 5, sample_size = 1)]
fn path_spectral_beta_0_9(bencher: Bencher, name: &str) {
    bench(bencher, scene(name, Path, Some(0.9)));
}
