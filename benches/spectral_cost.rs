//! What spectral colour costs at equal error (issue 20, item 3): the time the spectral Doppler
//! path takes to reach ΔE2000 p95 < 1 against its own converged reference (64 wavelengths),
//! over the time the RGB path (Doppler off) takes to reach the same against its own, for
//! several wavelengths per camera sample. Both with the headlight, at β = 0.6 (the thesis
//! world's own speed), on the thesis's world (the default scene) and, with `TERRELL_SHARED`,
//! the textured DamagedHelmet.
//!
//! For each path it doubles the samples per pixel until the error is below the target, then
//! bisects between the last two counts (a pixel's samples are a prefix of the same sequence, so
//! the error falls with the count), and times the count found (median of 9 renders, both
//! threads). Prints one line per path and the ratios.
//!
//! `cargo bench --bench spectral_cost` (a few minutes).

use std::time::Instant;
use terrell::drivers::metrics;
use terrell::output::to_srgb8;
use terrell::{Film, Loaded, Overrides, Speed};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;
/// The references' samples per pixel: four times the most a measured path may take, so their
/// own noise is half of that at the largest count.
const REFERENCE_SPP: u32 = 1024;
const MAX_SPP: u32 = 256;
/// ΔE2000, 95th percentile over the pixels, on the images as displayed with one exposure.
const TARGET: f64 = 1.0;
/// Wavelengths per camera sample of the reference, and of the measured spectral paths.
const REFERENCE_WAVELENGTHS: u32 = 64;
const WAVELENGTHS: [u32; 3] = [8, 16, 32];
/// The observer's speed: where the Doppler path and the RGB path differ.
const BETA: f64 = 0.6;
/// Renders timed at the count found; the median is reported.
const RUNS: usize = 9;

fn main() {
    let mut scenes = vec!["default".to_string()];
    if std::env::var_os("TERRELL_SHARED").is_some() {
        scenes.push(format!("{}/scenes/helmet.toml", env!("CARGO_MANIFEST_DIR")));
    } else {
        eprintln!("(set TERRELL_SHARED for the textured glTF scene too)");
    }
    for name in &scenes {
        let label = std::path::Path::new(name)
            .file_stem()
            .unwrap()
            .to_string_lossy();
        let rgb = equal_error(name, false, 32);
        println!(
            "{label} rgb: {} spp, {:.4} s, ΔE2000 p95 {:.3}",
            rgb.spp, rgb.seconds, rgb.p95
        );
        for n in WAVELENGTHS {
            let s = equal_error(name, true, n);
            println!(
                "{label} spectral {n}: {} spp, {:.4} s, ΔE2000 p95 {:.3}, {:.2}× the rgb path",
                s.spp,
                s.seconds,
                s.p95,
                s.seconds / rgb.seconds
            );
        }
    }
}

/// Where a path reaches the target.
struct Reached {
    spp: u32,
    seconds: f64,
    p95: f64,
}

/// The scene `name` at the benchmark's size with the headlight, the Doppler shift on or off,
/// `wavelengths` per sample (used on the spectral path only) and `spp`.
fn open(name: &str, doppler: bool, wavelengths: u32, spp: u32) -> Loaded {
    let overrides = Overrides {
        width: Some(WIDTH),
        height: Some(HEIGHT),
        spp: Some(spp),
        headlight: Some(true),
        doppler: Some(doppler),
        speed: Some(Speed::Beta(BETA)),
        ..Overrides::default()
    };
    let mut s = Loaded::open_with(name, &overrides).unwrap();
    let settings = terrell::shot::RenderSettings {
        wavelengths,
        ..*s.shot.settings()
    };
    s.shot.set_settings(settings).unwrap();
    s
}

fn render(s: &Loaded) -> Film {
    terrell::render(&s.world, &s.shot, &|_, _| {}).unwrap()
}

/// The fewest samples per pixel at which the path's image is within [`TARGET`] of its
/// reference, and the time a render at that count takes.
fn equal_error(name: &str, doppler: bool, wavelengths: u32) -> Reached {
    let reference_wavelengths = if doppler {
        REFERENCE_WAVELENGTHS
    } else {
        wavelengths
    };
    let reference = render(&open(name, doppler, reference_wavelengths, REFERENCE_SPP));
    let display = open(name, doppler, wavelengths, 1)
        .shot
        .settings()
        .display
        .fixed_for(&reference.color);
    let reference_srgb = to_srgb8(&reference, &display);
    let error = |spp: u32| {
        let film = render(&open(name, doppler, wavelengths, spp));
        let test = to_srgb8(&film, &display);
        metrics::compare(&reference, &reference_srgb, &film, &test)
            .0
            .de2000_p95
    };
    // Doubling, then bisection between the last miss and the first hit.
    let (mut lo, mut hi) = (0u32, 1u32);
    let mut at_hi = error(hi);
    while at_hi >= TARGET && hi < MAX_SPP {
        lo = hi;
        hi *= 2;
        at_hi = error(hi);
    }
    while at_hi < TARGET && hi - lo > (hi / 8).max(1) {
        let mid = (lo + hi) / 2;
        let e = error(mid);
        if e < TARGET {
            (hi, at_hi) = (mid, e);
        } else {
            lo = mid;
        }
    }
    let s = open(name, doppler, wavelengths, hi);
    let mut times: Vec<f64> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(render(&s));
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    Reached {
        spp: hi,
        seconds: times[RUNS / 2],
        p95: at_hi,
    }
}
