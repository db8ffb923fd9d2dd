//! The same scene and seed give the same files, whatever the thread count: every mode of the
//! command line, run with 1, 2 and 7 threads (the BVH built on that many too), writes
//! byte-identical PNGs and EXRs (the EXR header is written in a fixed order, so whole files
//! can be compared).

use std::path::Path;
use std::process::Command;

const THREADS: [usize; 3] = [1, 2, 7];

/// Runs `terrell ARGS` in `dir` with `threads` threads (`--threads` where the command takes
/// it, the rayon pool's size for every command) and returns every output file's bytes, by
/// name, from `dir/out`.
fn outputs(dir: &Path, args: &[&str], threads: usize, flag: bool) -> Vec<(String, Vec<u8>)> {
    let out_dir = dir.join(format!("out{threads}"));
    let _ = std::fs::remove_dir_all(&out_dir);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_terrell"));
    cmd.args(
        args.iter()
            .map(|a| a.replace("OUT", &out_dir.display().to_string())),
    )
    .env("RAYON_NUM_THREADS", threads.to_string())
    .current_dir(dir);
    if flag {
        cmd.args(["--threads", &threads.to_string()]);
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{args:?} on {threads} threads: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut files: Vec<(String, Vec<u8>)> = walk(&out_dir)
        .into_iter()
        .filter(|p| {
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            // Images only: metrics files carry wall-clock times.
            (ext == "png" || ext == "exr") && !p.to_string_lossy().contains("checkpoint")
        })
        .map(|p| {
            let name = p.strip_prefix(&out_dir).unwrap().display().to_string();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{args:?} wrote no image");
    files
}

fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.is_dir() {
            found.extend(walk(&p));
        } else {
            found.push(p);
        }
    }
    found
}

/// `args` gives the same files on 1, 2 and 7 threads.
fn same_on_every_thread_count(args: &[&str], flag: bool) {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let reference = outputs(dir.path(), args, THREADS[0], flag);
    for &t in &THREADS[1..] {
        let other = outputs(dir.path(), args, t, flag);
        assert_eq!(
            reference.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            other.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            "{args:?}: other files on {t} threads"
        );
        for ((name, a), (_, b)) in reference.iter().zip(&other) {
            assert!(a == b, "{args:?}: {name} differs between 1 and {t} threads");
        }
    }
}

const SMALL: [&str; 6] = ["--width", "40", "--height", "24", "-o", "OUT/image"];

fn render(scene: &str, extra: &[&str]) {
    let mut args = vec!["render", scene, "--quiet"];
    args.extend(SMALL);
    args.extend(extra);
    same_on_every_thread_count(&args, true);
}

#[test]
fn direct_shading_with_effects() {
    render(
        "default",
        &["--spp", "3", "--beta", "0.9", "--headlight", "--doppler"],
    );
}

#[test]
fn path_tracing() {
    render("default", &["--spp", "3", "--shading", "path"]);
}

#[test]
fn progressive_passes_with_a_checkpoint() {
    render(
        "towers",
        &[
            "--spp",
            "8",
            "--pass-spp",
            "3",
            "--checkpoint",
            "OUT/c.exr",
            "--checkpoint-every",
            "0",
        ],
    );
}

#[test]
fn adaptive_sampling() {
    render("default", &["--spp", "24", "--adaptive", "0.05"]);
}

#[test]
fn moving_objects() {
    render(
        "passing",
        &["--spp", "2", "--time", "2", "--headlight", "--doppler"],
    );
}

#[test]
fn stars() {
    render("stars", &["--spp", "1", "--beta", "0.99"]);
}

#[test]
fn both_techniques() {
    same_on_every_thread_count(
        &[
            "compare",
            "default",
            "--width",
            "40",
            "--height",
            "24",
            "--spp",
            "2",
            "--technique",
            "vertex-morph:4deg,cubemap:32",
            "-o",
            "OUT",
        ],
        false,
    );
}

#[test]
fn journeys() {
    same_on_every_thread_count(
        &[
            "animate",
            "journey-views",
            "--frames",
            "3..5",
            "--width",
            "32",
            "--height",
            "18",
            "--spp",
            "1",
            "--exr",
            "--quiet",
            "-o",
            "OUT",
        ],
        false,
    );
}
