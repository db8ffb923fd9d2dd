//! Progressive renders: passes sum to the one-shot render bit for bit, checkpoints store the
//! sums exactly, a killed render resumes to the same bits, adaptive sampling spends samples
//! where the error is, and the pixel filters and the firefly clamp do what they say.

use crate::common;

use common::{render, scene};
use std::time::Duration;
use terrell::output::checkpoint;
use terrell::render::Integrator;
use terrell::render::progressive::{self, Accumulation, Ended, Schedule};

fn lit(spp: u32, extra: &str) -> terrell::Loaded {
    common::lit_scene(40, 30, spp, extra, "")
}

fn schedule(spp: u32) -> Schedule<'static> {
    Schedule {
        spp,
        pass: 4,
        time_limit: None,
        target_error: None,
        min_spp: 16,
        stop: None,
    }
}

fn run(s: &terrell::Loaded, acc: &mut Accumulation, sch: &Schedule) -> Ended {
    let integrator = Integrator::new(&s.world, &s.shot);
    progressive::render(&integrator, acc, sch, &mut |_| Ok(()), &|_, _| {}).unwrap()
}

#[test]
fn passes_sum_to_the_one_shot_render_bit_for_bit() {
    let s = lit(12, "");
    let mut acc = Accumulation::new(40, 30);
    assert_eq!(run(&s, &mut acc, &schedule(12)), Ended::Complete);
    let (a, b) = (acc.film(), render(&s));
    assert!(a.color == b.color && a.depth == b.depth && a.variance == b.variance);
    assert!(a.samples.iter().all(|&n| n == 12));
}

/// A stop (a signal) may land anywhere in a pass: the pixels it reaches keep whole passes, the
/// accumulation stays exact, and resuming gives the uninterrupted bits whenever it landed.
#[test]
fn a_stop_anywhere_leaves_an_accumulation_that_resumes_exactly() {
    let s = lit(24, "");
    let whole = render(&s);
    for delay_ms in [0, 2, 8, 30] {
        let stop = std::sync::atomic::AtomicBool::new(false);
        let mut acc = Accumulation::new(40, 30);
        let one_pass = Schedule {
            pass: 24,
            stop: Some(&stop),
            ..schedule(24)
        };
        let ended = std::thread::scope(|scope| {
            scope.spawn(|| {
                std::thread::sleep(Duration::from_millis(delay_ms));
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
            });
            run(&s, &mut acc, &one_pass)
        });
        assert!(matches!(ended, Ended::Stopped | Ended::Complete));
        assert!(acc.samples.iter().all(|&n| n == 0 || n == 24));
        assert_eq!(run(&s, &mut acc, &schedule(24)), Ended::Complete);
        let film = acc.film();
        assert!(film.color == whole.color && film.variance == whole.variance);
    }
}

/// A window of the image (a tile), rendered progressively, holds the whole image's pixels.
#[test]
fn a_progressive_window_holds_the_whole_images_pixels() {
    let s = lit(8, "");
    let whole = render(&s);
    let (x0, y0, w, h) = (13, 7, 11, 9);
    let mut acc = Accumulation::new(w, h);
    let integrator = Integrator::new(&s.world, &s.shot);
    let ended = progressive::render_window(
        &integrator,
        &mut acc,
        (x0, y0),
        &schedule(8),
        &mut |_| Ok(()),
        &|_, _| {},
    );
    assert_eq!(ended.unwrap(), Ended::Complete);
    let tile = acc.film();
    for y in 0..h {
        for x in 0..w {
            let (i, j) = (whole.index(x0 + x, y0 + y), tile.index(x, y));
            assert_eq!(
                tile.color[j], whole.color[i],
                "pixel ({x}, {y}) of the tile"
            );
        }
    }
    // A window that leaves the image is refused.
    let mut wide = Accumulation::new(41, 2);
    let e = progressive::render(
        &integrator,
        &mut wide,
        &schedule(8),
        &mut |_| Ok(()),
        &|_, _| {},
    );
    let e = e.err().unwrap().to_string();
    assert!(e.contains("41 × 2 at (0, 0) in a 40 × 30 image"), "{e}");
}

#[test]
fn a_checkpoint_resumes_to_the_uninterrupted_bits() {
    let s = lit(12, "");
    let fingerprint = "test scene";
    // One pass, then "killed": the time limit of zero stops after the first pass.
    let mut acc = Accumulation::new(40, 30);
    let stopped = Schedule {
        time_limit: Some(Duration::ZERO),
        ..schedule(12)
    };
    assert_eq!(run(&s, &mut acc, &stopped), Ended::TimeLimit);
    assert_eq!(acc.min_samples(), 4);
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("c.exr");
    checkpoint::write(&acc, fingerprint, &path).unwrap();
    let mut resumed = checkpoint::read(&path, fingerprint, (40, 30)).unwrap();
    // The sums survive the file exactly.
    for (x, y) in resumed.sums.iter().zip(&acc.sums) {
        assert!(
            x.color == y.color && x.color2 == y.color2 && x.depth.to_bits() == y.depth.to_bits()
        );
        assert!(x.doppler.to_bits() == y.doppler.to_bits() && x.object == y.object);
    }
    run(&s, &mut resumed, &schedule(12));
    let mut whole = Accumulation::new(40, 30);
    run(&s, &mut whole, &schedule(12));
    assert!(resumed.film().color == whole.film().color);
    // Another scene's checkpoint is refused with what to do.
    let err = checkpoint::read(&path, "another scene", (40, 30))
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("different scene"), "{err}");
}

/// The command line, killed mid-render (SIGKILL, no chance to clean up), then run again with the
/// same arguments: it resumes from its last checkpoint and writes the same image as a run that
/// was never interrupted.
#[test]
fn a_killed_render_resumes_bit_identically() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let exe = env!("CARGO_BIN_EXE_terrell");
    let args = |out: &std::path::Path| {
        let mut c = std::process::Command::new(exe);
        c.args([
            "render",
            "towers",
            "--shading",
            "path",
            "--width",
            "160",
            "--height",
            "90",
        ])
        .args([
            "--spp",
            "64",
            "--threads",
            "1",
            "--quiet",
            "--checkpoint-every",
            "0",
        ])
        .arg("--checkpoint")
        .arg("-o")
        .arg(out);
        c
    };
    let killed = dir.path().join("killed");
    let ckpt = dir.path().join("killed.checkpoint.exr");
    let mut child = args(&killed).spawn().unwrap();
    let start = std::time::Instant::now();
    while !ckpt.exists() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(ckpt.exists(), "no checkpoint appeared");
    assert!(
        !dir.path().join("killed.exr").exists(),
        "finished before it was killed"
    );
    let status = args(&killed).status().unwrap();
    assert!(status.success());
    let whole = dir.path().join("whole");
    assert!(args(&whole).status().unwrap().success());
    let read =
        |p: &std::path::Path| terrell::output::read_layers(&p.with_extension("exr")).unwrap();
    let (a, b) = (read(&killed), read(&whole));
    for c in ["R", "G", "B", "Z", "variance.G"] {
        assert!(
            a.channel(c).unwrap() == b.channel(c).unwrap(),
            "channel {c} differs"
        );
    }
}

/// Adaptive sampling stops pixels whose estimate is good enough: the smooth sky stops at the
/// minimum (but for the steep gradient just above the horizon), the noisy surfaces go on, and
/// every stopped pixel meets the error target by its own estimate.
#[test]
fn adaptive_sampling_spends_samples_where_the_error_is() {
    let s = lit(256, "");
    let mut acc = Accumulation::new(40, 30);
    let sch = Schedule {
        target_error: Some(0.03),
        ..schedule(256)
    };
    run(&s, &mut acc, &sch);
    let film = acc.film();
    let (lo, hi) = (acc.min_samples(), *acc.samples.iter().max().unwrap());
    assert_eq!(lo, 16);
    assert!(hi > 64, "the noisiest pixel took {hi}");
    let mean = acc.total_samples() as f64 / acc.samples.len() as f64;
    assert!(mean < 0.8 * 256.0, "mean {mean}");
    let (mut sky, mut sky_at_minimum) = (0, 0);
    for i in 0..film.color.len() {
        if film.samples[i] < 256 {
            let sd = film.variance[i].max_element().sqrt();
            assert!(sd <= 0.03 * film.color[i].max_element().max(1e-3) * 1.01 + 1e-6);
        }
        if film.depth[i] == terrell::render::NO_SURFACE {
            sky += 1;
            sky_at_minimum += (film.samples[i] == 16) as u32;
        }
    }
    assert!(
        sky > 100 && sky_at_minimum as f64 > 0.8 * sky as f64,
        "{sky_at_minimum} of {sky}"
    );
}

/// Pixel filters: a sharp black/white edge on a pixel boundary stays sharp with the box
/// filter and spreads into the neighbouring pixels with the Gaussian and Blackman–Harris.
#[test]
fn pixel_filters_spread_an_edge_as_wide_as_they_are() {
    let edge = |filter: &str| {
        let s = scene(&format!(
            r#"
            [camera]
            position = [0.0, 0.0, 1.0]
            look_at = [0.0, 0.0, 0.0]
            fov_deg = 90.0
            width = 8
            height = 8
            [render]
            spp = 256
            sky_samples = 0
            filter = "{filter}"
            [sky.uniform]
            radiance = [1.0, 1.0, 1.0]
            [[cuboid]]
            size = [2.0, 4.0, 0.01]
            transform = {{ position = [-1.0, 0.0, 0.0] }}
            material = {{ albedo = [0.0, 0.0, 0.0], specular = 0.0 }}
            "#
        ));
        let f = render(&s);
        // Row 4, the pixels just left and right of the edge (between columns 3 and 4).
        (f.color[f.index(3, 4)].y, f.color[f.index(4, 4)].y)
    };
    let (l, r) = edge("box");
    assert!(l < 1e-6 && (r - 1.0).abs() < 1e-6, "box {l} {r}");
    for filter in ["gaussian", "blackman-harris"] {
        let (l, r) = edge(filter);
        assert!(l > 0.05 && r < 0.95, "{filter}: {l} {r}");
        assert!((l + r - 1.0).abs() < 0.05, "{filter}: symmetric, {l} + {r}");
    }
}

/// The firefly clamp bounds every sample (so every pixel), and is off unless asked for.
#[test]
fn the_clamp_bounds_every_sample() {
    let unclamped = render(&lit(4, ""));
    assert!(unclamped.color.iter().any(|c| c.max_element() > 0.6));
    let clamped = render(&lit(4, "clamp = 0.5"));
    assert!(clamped.color.iter().all(|c| c.max_element() <= 0.5 + 1e-6));
}
