//! What spectral colour costs at equal error (issue 20, item 3): the time the spectral Doppler
//! path takes to reach ΔE2000 p95 < 1 against its own converged reference (64 wavelengths),
//! over the time the RGB path (Doppler off) takes to reach the same against its own, for
//! several wavelengths per camera sample. Both with the headlight, at β = 0.6 (the thesis
//! world's own speed), on the thesis's world (the default scene) and, with `TERRELL_SHARED`,
//! the textured DamagedHelmet.
//!
//! For each path it doubles the samples per pixel until the error is below the target, then
//! bisects between the last two counts to within 1/32 of the count (2 samples per pixel at 64;
//! an eighth, 8 at 64, made paths a sample or two apart differ by 12 % here). A pixel's samples
//! are a prefix of the same sequence, so the error falls with the count. Then it times every
//! path at its count in rounds, one render of each path a round, both threads, and reports
//! per path the median over the rounds of its seconds and of its time over the RGB path's in
//! the same round: timed minutes apart, the ratios of these sub-second renders moved by half
//! between runs on a shared machine. Prints one line per path and the ratios.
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
/// Rounds of timed renders at the counts found; medians are reported.
const ROUNDS: usize = 15;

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
        // The RGB path first, then the spectral paths.
        let paths: Vec<(bool, u32)> = std::iter::once((false, 32))
            .chain(WAVELENGTHS.map(|n| (true, n)))
            .collect();
        let reached: Vec<Reached> = paths
            .iter()
            .map(|&(doppler, n)| equal_error(name, doppler, n))
            .collect();
        let scenes: Vec<Loaded> = paths
            .iter()
            .zip(&reached)
            .map(|(&(doppler, n), r)| open(name, doppler, n, r.spp))
            .collect();
        let mut seconds = vec![Vec::new(); paths.len()];
        let mut ratios = vec![Vec::new(); paths.len()];
        for _ in 0..ROUNDS {
            let round: Vec<f64> = scenes.iter().map(time).collect();
            for (k, t) in round.iter().enumerate() {
                seconds[k].push(*t);
                ratios[k].push(t / round[0]);
            }
        }
        let rgb = &reached[0];
        println!(
            "{label} rgb: {} spp, {:.4} s, ΔE2000 p95 {:.3}",
            rgb.spp,
            median(&mut seconds[0]),
            rgb.p95
        );
        for (k, &(_, n)) in paths.iter().enumerate().skip(1) {
            let s = &reached[k];
            println!(
                "{label} spectral {n}: {} spp, {:.4} s, ΔE2000 p95 {:.3}, {:.2}× the rgb path",
                s.spp,
                median(&mut seconds[k]),
                s.p95,
                median(&mut ratios[k])
            );
        }
    }
}

/// Where a path reaches the target.
struct Reached {
    spp: u32,
    p95: f64,
}

/// One render's seconds.
fn time(s: &Loaded) -> f64 {
    let start = Instant::now();
    std::hint::black_box(render(s));
    start.elapsed().as_secs_f64()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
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
/// reference.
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
    while at_hi < TARGET && hi - lo > (hi / 32).max(1) {
        let mid = (lo + hi) / 2;
        let e = error(mid);
        if e < TARGET {
            (hi, at_hi) = (mid, e);
        } else {
            lo = mid;
        }
    }
    Reached {
        spp: hi,
        p95: at_hi,
    }
}
