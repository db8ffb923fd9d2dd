//! The binary on bad input: one clear line on stderr that says where and what was expected, a
//! non-zero exit code, no panic, and no output file left behind.

use std::path::Path;
use std::process::Command;

const GOOD: &str = r#"
[camera]
position = [0.0, 2.0, 10.0]
look_at = [0.0, 1.0, 0.0]
width = 32
height = 18
[observer]
beta = 0.5
[render]
spp = 1
[[sphere]]
radius = 1.0
"#;

/// Runs `terrell render` on `scene_text` (written to a temporary scene file) with `args`, in a
/// temporary folder; returns (exit success, stderr, files left in the output folder).
fn run(scene_text: &str, args: &[&str]) -> (bool, String, Vec<String>) {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, scene_text).unwrap();
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .arg("render")
        .arg(&scene)
        .arg("-o")
        .arg(out_dir.join("image"))
        .arg("--quiet")
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    (out.status.success(), stderr, files_in(&out_dir))
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Asserts a clean failure whose one-line message contains every one of `expected`.
fn fails(scene_text: &str, args: &[&str], expected: &[&str]) {
    let (ok, stderr, files) = run(scene_text, args);
    assert!(!ok, "should have failed: {scene_text}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(stderr.starts_with("error: "), "{stderr}");
    for e in expected {
        assert!(stderr.contains(e), "expected {e:?} in: {stderr}");
    }
    assert!(files.is_empty(), "left files behind: {files:?}");
}

#[test]
fn a_good_scene_writes_png_and_exr() {
    let (ok, stderr, files) = run(GOOD, &[]);
    assert!(ok, "{stderr}");
    assert_eq!(files, ["image.exr", "image.png"]);
}

#[test]
fn malformed_toml() {
    fails("[camera\nposition = [0, 0, 0]\n", &[], &["scene.toml:1:"]);
}

#[test]
fn unknown_key() {
    fails(
        &GOOD.replace("spp = 1", "spp = 1\nsamples = 4"),
        &[],
        &["scene.toml:11:1", "samples"],
    );
}

#[test]
fn two_speeds_at_once() {
    fails(
        &GOOD.replace("beta = 0.5", "beta = 0.5\ngamma = 2.0"),
        &[],
        &["scene.toml:9:", "beta and gamma"],
    );
}

#[test]
fn speed_of_light_or_faster_or_negative() {
    fails(
        &GOOD.replace("beta = 0.5", "beta = 1.0"),
        &[],
        &["scene.toml:8:8", "beta < 1"],
    );
    fails(
        &GOOD.replace("beta = 0.5", "beta = 1.5"),
        &[],
        &["beta < 1"],
    );
    fails(
        &GOOD.replace("beta = 0.5", "beta = -0.2"),
        &[],
        &["0 <= beta"],
    );
    fails(
        &GOOD.replace("beta = 0.5", "gamma = 0.9"),
        &[],
        &["gamma must be >= 1"],
    );
    fails(
        &GOOD.replace("beta = 0.5", "one_minus_beta = 0.0"),
        &[],
        &["one_minus_beta"],
    );
    let slow_light = GOOD.replace("[camera]", "speed_of_light = 30.0\n[camera]");
    fails(
        &slow_light.replace("beta = 0.5", "speed = 40.0"),
        &[],
        &["speed < speed_of_light"],
    );
    fails(GOOD, &["--beta", "1"], &["--beta", "beta < 1"]);
}

#[test]
fn nan_and_infinite_numbers() {
    fails(
        &GOOD.replace("beta = 0.5", "beta = nan"),
        &[],
        &["scene.toml:8:8", "finite"],
    );
    fails(
        &GOOD.replace("radius = 1.0", "radius = inf"),
        &[],
        &["scene.toml:12:10", "finite"],
    );
    fails(
        &GOOD.replace("[0.0, 2.0, 10.0]", "[0.0, -inf, 10.0]"),
        &[],
        &["scene.toml:3:", "finite"],
    );
}

#[test]
fn missing_gltf_file() {
    let text = format!("{GOOD}\n[[gltf]]\npath = \"no/such/model.glb\"\n");
    fails(&text, &[], &["scene.toml:15:8", "model.glb", "cannot read"]);
}

#[test]
fn truncated_or_corrupt_gltf() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let shared = std::env::var("TERRELL_SHARED").ok();
    // A real GLB cut in half when the shared assets are at hand, else a made-up header.
    let bytes = match shared.map(|s| std::fs::read(Path::new(&s).join("assets/gltf/Box/Box.glb"))) {
        Some(Ok(b)) => b[..b.len() / 2].to_vec(),
        _ => b"glTF\x02\x00\x00\x00\xff\xff\x00\x00garbage".to_vec(),
    };
    let truncated = dir.path().join("truncated.glb");
    std::fs::write(&truncated, bytes).unwrap();
    let corrupt = dir.path().join("corrupt.gltf");
    std::fs::write(
        &corrupt,
        "{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ { ] }",
    )
    .unwrap();
    for path in [truncated, corrupt] {
        let text = format!(
            "{GOOD}\n[[gltf]]\npath = {:?}\n",
            path.display().to_string()
        );
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        fails(
            &text,
            &[],
            &[
                "scene.toml:15:8",
                &format!("{name}: not a valid glTF 2.0 file:"),
            ],
        );
    }
}

#[test]
fn zero_or_absurd_image_sizes_and_sample_counts() {
    fails(
        &GOOD.replace("width = 32", "width = 0"),
        &[],
        &["scene.toml:5:9", "width"],
    );
    fails(
        &GOOD.replace("width = 32", "width = 40000"),
        &[],
        &["width must be between 1 and 32768"],
    );
    fails(&GOOD.replace("spp = 1", "spp = 0"), &[], &["render.spp"]);
    fails(
        &GOOD.replace("spp = 1", "spp = 99999999999"),
        &[],
        &["render.spp"],
    );
    fails(
        &GOOD.replace("height = 18", "height = -3"),
        &[],
        &["scene.toml:6:"],
    );
    fails(GOOD, &["--width", "32768", "--height", "32768"], &["GiB"]);
    fails(GOOD, &["--spp", "0"], &["--spp"]);
}

#[test]
fn missing_scene_file() {
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args(["render", "/no/such/scene.toml", "--quiet"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("/no/such/scene.toml") && stderr.contains("cannot read"),
        "{stderr}"
    );
}

#[test]
fn help_speaks_physics() {
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args(["render", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    for word in [
        "--beta",
        "--gamma",
        "--rapidity",
        "--one-minus-beta",
        "aberration",
        "Doppler",
    ] {
        assert!(help.contains(word), "--help lacks {word}");
    }
}

#[test]
fn negative_light_and_bad_vectors() {
    let with_sun =
        format!("{GOOD}[[sun]]\ndirection = [0.0, 1.0, 0.0]\nirradiance = [1.0, -1.0, 1.0]\n");
    fails(
        &with_sun,
        &[],
        &["scene.toml:15:14", "must not be negative"],
    );
    let zero_sun =
        format!("{GOOD}[[sun]]\ndirection = [0.0, 0.0, 0.0]\nirradiance = [1.0, 1.0, 1.0]\n");
    fails(&zero_sun, &[], &["scene.toml:14:13", "non-zero"]);
    fails(
        &GOOD.replace("beta = 0.5", "beta = 0.5\ndirection = [0.0, 0.0, 0.0]"),
        &[],
        &["direction"],
    );
    // Command-line syntax errors come from clap: the error line first, then a usage hint.
    let (ok, stderr, files) = run(GOOD, &["--direction", "1,2"]);
    assert!(!ok && files.is_empty());
    let first = stderr.lines().next().unwrap_or_default();
    assert!(
        first.starts_with("error: ") && first.contains("three comma-separated numbers"),
        "{stderr}"
    );
}

/// `terrell animate` encodes the frames into a video when ffmpeg is installed (CI installs it),
/// and says so when it is not.
#[test]
fn animate_encodes_a_video_with_ffmpeg() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args([
            "animate",
            "journey-towers",
            "--width",
            "32",
            "--height",
            "18",
        ])
        .args(["--spp", "1", "--quiet", "-o"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    let video = dir.path().join("journey-towers.mp4");
    let ffmpeg = Command::new("ffmpeg").arg("-version").output();
    if ffmpeg.is_ok_and(|o| o.status.success()) {
        let size = std::fs::metadata(&video).map(|m| m.len()).unwrap_or(0);
        assert!(size > 1000, "no video ({size} bytes): {stderr}");
    } else {
        assert!(stderr.contains("ffmpeg is not installed"), "{stderr}");
        assert!(!video.exists());
    }
}

/// Near c the summary line gives γ and 1 − β (β would print as 1.000000, which terrell refuses
/// as a speed), and it names the effects in force.
#[test]
fn the_summary_line_stays_meaningful_near_c_and_names_the_effects() {
    let (ok, stderr, _) = run(GOOD, &["--one-minus-beta", "1e-9", "--headlight"]);
    assert!(ok, "{stderr}");
    assert!(stderr.contains("γ = 2.2361e4, 1−β = 1.000e-9"), "{stderr}");
    assert!(!stderr.contains("β = 1.000000"), "{stderr}");
    assert!(stderr.contains("(aberration, headlight)"), "{stderr}");
    let (ok, stderr, _) = run(GOOD, &["--beta", "0.9", "--doppler", "--no-aberration"]);
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains("β = 0.900000 (Doppler (spectral))"),
        "{stderr}"
    );
}

/// Negative speeds reach terrell's own range check (not clap's "unexpected argument").
#[test]
fn negative_speeds_get_the_range_message() {
    let (ok, stderr, files) = run(GOOD, &["--beta", "-0.1"]);
    assert!(!ok && files.is_empty());
    assert!(
        stderr.contains("--beta") && stderr.contains("0 <= beta < 1"),
        "{stderr}"
    );
    let (ok, stderr, _) = run(GOOD, &["--rapidity", "-1"]);
    assert!(!ok);
    assert!(
        stderr.contains("--rapidity") && stderr.contains("0 <= rapidity"),
        "{stderr}"
    );
}

/// A scene name that is neither a file nor built in says which names are built in.
#[test]
fn an_unknown_scene_name_lists_the_built_in_ones() {
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args(["render", "towerz", "--quiet"])
        .current_dir(crate::common::tempdir::tempdir().unwrap().path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr.contains("towerz: no such scene file, and no built-in scene of that name")
            && stderr.contains("towers")
            && stderr.contains("`terrell scenes`"),
        "{stderr}"
    );
}

/// The EXR header tells the truth after a time limit and after a resume: `spp` is what every
/// pixel reached, `samples_taken` counts every sample in the image; the standard
/// `chromaticities` attribute says the primaries are sRGB's with the D65 white.
#[test]
fn exr_headers_are_true_after_time_limits_and_resumes() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), GOOD).unwrap();
    let render = |extra: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
            .args([
                "render",
                "scene.toml",
                "--quiet",
                "--spp",
                "64",
                "-o",
                "image",
            ])
            .args(extra)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let meta =
            exr::meta::MetaData::read_from_file(dir.path().join("image.exr"), false).unwrap();
        let header = &meta.headers[0];
        let text = |key: &str| {
            header
                .own_attributes
                .other
                .iter()
                .find(|(k, _)| k.to_string() == format!("terrell.{key}"))
                .map(|(_, v)| match v {
                    exr::meta::attribute::AttributeValue::Text(t) => t.to_string(),
                    other => format!("{other:?}"),
                })
        };
        let c = header
            .shared_attributes
            .chromaticities
            .expect("chromaticities");
        assert!((c.red.0 - 0.64).abs() < 1e-6 && (c.white.1 - 0.329).abs() < 1e-6);
        (text("spp"), text("spp_requested"), text("samples_taken"))
    };
    let pixels = 32 * 18;
    // A time limit of zero stops after the first pass of 4 samples.
    let (spp, requested, taken) = render(&["--time-limit", "0", "--checkpoint", "c.exr"]);
    assert_eq!(spp.as_deref(), Some("4"));
    assert_eq!(requested.as_deref(), Some("64"));
    assert_eq!(taken, Some((pixels * 4).to_string()));
    // Resumed to the end: every sample of the image is counted, the checkpoint's too.
    let (spp, requested, taken) = render(&["--checkpoint", "c.exr"]);
    assert_eq!(spp.as_deref(), Some("64"));
    assert_eq!(requested, None);
    assert_eq!(taken, Some((pixels * 64).to_string()));
}

/// A gallery's speeds are all checked before anything is written, and the error names
/// `--betas`.
#[test]
fn gallery_speeds_are_checked_before_any_image_is_written() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args([
            "gallery", "--betas", "0,1", "--scenes", "towers", "--width", "16", "--height", "9",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--betas") && stderr.contains("0 <= beta < 1"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "files were written"
    );
}

/// Type errors in the scene file are said in the file's words.
#[test]
fn a_quoted_number_is_named_for_what_it_should_be() {
    let text = GOOD.replace("width = 32", "width = \"32\"");
    let (ok, stderr, _) = run(&text, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("scene.toml:5:9")
            && stderr.contains("expected a whole number (without quotes)"),
        "{stderr}"
    );
}

/// A moving object with a speed but no direction is told that the direction is required.
#[test]
fn a_motion_without_a_direction_is_told_to_give_one() {
    let text = format!("{GOOD}motion = {{ beta = 0.5 }}\n");
    let (ok, stderr, _) = run(&text, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("a motion with a speed (beta) needs its direction"),
        "{stderr}"
    );
}

/// A contact sheet of part of a journey picks its frames from the range rendered (it once
/// picked from the whole journey and failed on a frame it had not rendered).
#[test]
fn a_contact_sheet_of_a_frame_range_uses_the_frames_rendered() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args([
            "animate",
            "journey-stars",
            "--frames",
            "2..7",
            "--sheet",
            "3",
            "--width",
            "32",
            "--height",
            "18",
            "--spp",
            "1",
            "-o",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // Three evenly spaced frames of 2..7: 2, 4 and 6, two to a row (32 × 18 each), each
    // under its caption band, with gaps between.
    use terrell::output::annotate::{GAP, caption_height};
    let sheet = image::open(dir.path().join("sheet.png")).unwrap().to_rgb8();
    let cell = caption_height(32) + 18;
    assert_eq!(sheet.dimensions(), (2 * 32 + GAP, 2 * cell + GAP));
    assert!(stderr.contains("frame    4  β = "), "{stderr}");
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("frame_"))
        .collect();
    assert_eq!(names.len(), 5, "{names:?}");
}

/// `terrell animate` of the built-in `scene` at 32 × 18, 1 spp.
fn animate_command(scene: &str) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_terrell"));
    c.args([
        "animate", scene, "--width", "32", "--height", "18", "--spp", "1",
    ]);
    c
}

/// `terrell animate` of the built-in `scene` at 32 × 18, 1 spp, into `dir` with `args`:
/// (exit success, stderr).
fn animate(scene: &str, dir: &Path, args: &[&str]) -> (bool, String) {
    let out = animate_command(scene)
        .args(args)
        .arg("-o")
        .arg(dir)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Frames of other settings are never mixed with a run's own: resuming into their folder is
/// refused in one line that names what changed, and `--force` clears them and starts again.
#[test]
fn animate_refuses_to_resume_frames_of_other_settings() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (ok, stderr) = animate("journey-stars", dir.path(), &["--frames", "0..2"]);
    assert!(ok, "{stderr}");
    // Each frame's line gives its speed.
    assert!(stderr.contains("frame    1  β = 0.334701"), "{stderr}");
    let (ok, stderr) = animate(
        "journey-stars",
        dir.path(),
        &["--frames", "0..3", "--no-headlight"],
    );
    assert!(!ok);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("holds 2 files (frames, sheet, video) of a run with other settings (effects.headlight true → false)")
            && stderr.contains("pass --force"),
        "{stderr}"
    );
    assert!(!dir.path().join("frame_0002.png").exists());
    // The same settings resume.
    let (ok, stderr) = animate("journey-stars", dir.path(), &["--frames", "0..3"]);
    assert!(
        ok && stderr.contains("1 frames rendered, 2 already there"),
        "{stderr}"
    );
    // --force clears the old frames (outside the range too) and renders the range.
    let (ok, stderr) = animate(
        "journey-stars",
        dir.path(),
        &["--frames", "1..2", "--no-headlight", "--force"],
    );
    assert!(ok, "{stderr}");
    let frames: Vec<String> = files_in(dir.path())
        .into_iter()
        .filter(|n| n.starts_with("frame_"))
        .collect();
    assert_eq!(frames, ["frame_0001.png"], "{stderr}");
}

/// A sheet count of 0 or beyond the range is refused before anything is rendered.
#[test]
fn animate_validates_the_sheet_count_first() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    for n in ["0", "6"] {
        let (ok, stderr) = animate(
            "journey-stars",
            dir.path(),
            &["--frames", "0..5", "--sheet", n],
        );
        assert!(!ok);
        assert_eq!(
            stderr.trim(),
            format!(
                "error: --sheet: must be between 1 and the 5 frames rendered (0..5), found {n}"
            )
        );
    }
    assert!(files_in(dir.path()).is_empty());
}

/// The video is encoded again only when a frame changed (where ffmpeg is installed).
#[test]
fn animate_encodes_the_video_again_only_when_frames_changed() {
    if !Command::new("ffmpeg")
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success())
    {
        return;
    }
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (ok, stderr) = animate("journey-towers", dir.path(), &["--quiet"]);
    assert!(ok, "{stderr}");
    let video = dir.path().join("journey-towers.mp4");
    let written = std::fs::metadata(&video).unwrap().modified().unwrap();
    let (ok, stderr) = animate("journey-towers", dir.path(), &["--quiet"]);
    assert!(
        ok && stderr.contains("(up to date: no frame changed)"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::metadata(&video).unwrap().modified().unwrap(),
        written
    );
    let (ok, stderr) = animate(
        "journey-towers",
        dir.path(),
        &["--quiet", "--frames", "3..4", "--force"],
    );
    assert!(ok && !stderr.contains("up to date"), "{stderr}");
    assert!(std::fs::metadata(&video).unwrap().modified().unwrap() > written);
}

/// A false-colour PNG carries its colour bar: a band under the image whose bar runs from the
/// map's darkest colour (viridis: purple) on the left to its brightest (yellow) on the right.
#[test]
fn a_false_colour_png_has_its_colour_bar() {
    use terrell::output::annotate::colour_bar_height;
    let dir = crate::common::tempdir::tempdir().unwrap();
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, GOOD).unwrap();
    let out = dir.path().join("fc");
    let status = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args([
            "render",
            "--quiet",
            "--tone-map",
            "false-colour",
            "--width",
            "300",
        ])
        .arg(&scene)
        .arg("-o")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let png = image::open(out.with_extension("png")).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (300, 18 + colour_bar_height(300)));
    // viridis(0) = #440154, viridis(1) = #fde725 (d3's table).
    let (left, right) = (png.get_pixel(4, 18 + 8), png.get_pixel(300 - 5, 18 + 8));
    assert!(left[2] > left[1] && left[0] > left[1], "{left:?}");
    assert!(
        right[0] > 200 && right[1] > 200 && right[2] < 80,
        "{right:?}"
    );
}

/// Gallery sheets put each image under its speed, with gaps between.
#[test]
fn gallery_sheets_are_captioned_with_the_speed() {
    use terrell::output::annotate::{GAP, caption_height};
    let dir = crate::common::tempdir::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args(["gallery", "--scenes", "towers", "--betas", "0,0.9"])
        .args(["--width", "32", "--height", "18", "--spp", "1", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let sheet = image::open(dir.path().join("towers_sheet.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(sheet.dimensions(), (2 * 32 + GAP, caption_height(32) + 18));
    // Each caption band holds white text.
    for x0 in [0, 32 + GAP] {
        let white = (x0..x0 + 32)
            .flat_map(|x| (0..caption_height(32)).map(move |y| (x, y)))
            .filter(|&(x, y)| sheet.get_pixel(x, y).0 == [255; 3])
            .count();
        assert!(
            white > 20,
            "{white} white pixels in the caption at x = {x0}"
        );
    }
}

/// With the headlight on and no exposure set, the PNG is exposed for the image (at β = 0.9 the
/// fixed default would clip everything ahead to white), and the output says so; an exposure of
/// the user's is kept.
#[test]
fn the_headlight_without_an_exposure_is_exposed_automatically() {
    let ahead = format!(
        "{GOOD}[[sphere]]\nradius = 50.0\ntransform = {{ position = [0.0, 0.0, -200.0] }}\n"
    );
    let (ok, stderr, _) = run(&ahead, &["--beta", "0.9", "--headlight"]);
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains(
            "note: the headlight is on and no exposure is set: the PNG is exposed automatically"
        ),
        "{stderr}"
    );
    let (ok, stderr, _) = run(&ahead, &["--beta", "0.9", "--headlight", "--exposure", "0"]);
    assert!(ok && !stderr.contains("note:"), "{stderr}");
    let (ok, stderr, _) = run(&ahead, &["--beta", "0.9"]);
    assert!(ok && !stderr.contains("note:"), "{stderr}");
}

/// Scene-file errors name the full key path of the value at fault and what was expected.
#[test]
fn scene_errors_name_the_full_key_path() {
    fails(
        "[camera]\nfov_deg = 60.0\n",
        &[],
        &["scene.toml:1:1: camera.position: missing (required)"],
    );
    fails(
        "[camera]\nposition = [0.0, 1.0, 5.0]\nwidth = \"640\"\n",
        &[],
        &["camera.width: invalid type: string \"640\", expected a whole number (without quotes)"],
    );
    fails(
        &format!(
            "{GOOD}[[sphere]]\nradius = 1.0\ntransform = {{ position = [0.0, \"a\", 0.0] }}\n"
        ),
        &[],
        &["sphere[1].transform.position[1]: invalid type: string \"a\", expected a number"],
    );
}

/// A job array's tasks split the frames among themselves: each renders one contiguous share,
/// the shares together are every frame once, bit-identical to one run's; `--status` says
/// what is missing, and `--task env` reads Slurm's array variables.
#[test]
fn animate_tasks_share_the_frames_and_match_one_run() {
    let (whole, tasks) = (
        crate::common::tempdir::tempdir().unwrap(),
        crate::common::tempdir::tempdir().unwrap(),
    );
    let frames = ["--frames", "0..7", "--quiet"];
    let (ok, stderr) = animate("journey-stars", whole.path(), &frames);
    assert!(ok, "{stderr}");
    let (ok, stderr) = animate(
        "journey-stars",
        tasks.path(),
        &[&frames[..], &["--task", "1/3"]].concat(),
    );
    assert!(ok, "{stderr}");
    assert!(stderr.contains("task 1/3: frames 2..4 of 0..7"), "{stderr}");
    assert!(
        !stderr.contains(".mp4"),
        "a task leaves the video alone: {stderr}"
    );
    let status = animate_command("journey-stars")
        .args(["--frames", "0..7", "--status", "-o"])
        .arg(tasks.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&status.stdout);
    assert!(status.status.success());
    assert!(
        stdout.contains("2 of 7 frames (0..7) finished; missing: 0..2, 4..7"),
        "{stdout}"
    );
    // Task 0 as Slurm's `--array=10-30:10` numbers it (id 10), and task 2 given directly.
    let out = animate_command("journey-stars")
        .args(["--frames", "0..7", "--quiet", "--task", "env", "-o"])
        .arg(tasks.path())
        .envs([
            ("SLURM_ARRAY_TASK_ID", "10"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "10"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("task 0/3: frames 0..2 of 0..7"), "{stderr}");
    let (ok, stderr) = animate(
        "journey-stars",
        tasks.path(),
        &[&frames[..], &["--task", "2/3"]].concat(),
    );
    assert!(ok, "{stderr}");
    for k in 0..7 {
        let name = format!("frame_{k:04}.png");
        let a = std::fs::read(whole.path().join(&name)).unwrap();
        let b = std::fs::read(tasks.path().join(&name)).unwrap();
        assert!(a == b, "{name} differs between the tasks and one run");
    }
    // The sheet is the whole journey's: a task cannot make it.
    let (ok, stderr) = animate(
        "journey-stars",
        tasks.path(),
        &["--task", "0/2", "--sheet", "2"],
    );
    assert!(
        !ok && stderr.contains("make the sheet with a run without --task"),
        "{stderr}"
    );
    // A task beyond the count is refused (by the argument parser, before anything runs).
    let (ok, stderr) = animate("journey-stars", tasks.path(), &["--task", "3/3"]);
    assert!(!ok);
    let first = stderr.lines().next().unwrap_or("");
    assert!(
        first.contains("task 3/3: the index must be below the count"),
        "{stderr}"
    );
}

/// `terrell render` of the built-in star sky at 64 × 36, 2 spp, into `out`, with `args`:
/// (exit success, stderr).
fn render_stars(out: &Path, args: &[&str]) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args([
            "render", "stars", "--width", "64", "--height", "36", "--spp", "2", "--quiet",
        ])
        .args(args)
        .arg("-o")
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A still rendered as tiles by separate processes and assembled is the one-process render,
/// bit for bit, PNG and EXR (stars splatted across tile edges included); tiles of another
/// seed, overlapping tiles and missing ones are refused in one line.
#[test]
fn tiles_assemble_to_the_one_process_render_bit_for_bit() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (whole, tiled) = (dir.path().join("whole"), dir.path().join("tiled"));
    let (ok, stderr) = render_stars(&whole, &[]);
    assert!(ok, "{stderr}");
    // Tiles of one row each: every star in view is splatted across a tile's edge (a splat
    // covers two rows unless it is centred on one).
    for k in 0..36 {
        let (ok, stderr) = render_stars(&tiled, &["--tile", &format!("{k}/36")]);
        assert!(ok, "{stderr}");
    }
    assert!(dir.path().join("tiled.tile-0-64-4-5.exr").exists());
    // (The sky is black but for its stars: there are stars in view to split.)
    let layers = terrell::output::read_layers(&whole.with_extension("exr")).unwrap();
    let lit = layers
        .channel("G")
        .unwrap()
        .iter()
        .filter(|&&g| g > 0.0)
        .count();
    assert!(lit > 20, "{lit} pixels with starlight");
    let assemble = || {
        let o = Command::new(env!("CARGO_BIN_EXE_terrell"))
            .args([
                "assemble", "stars", "--width", "64", "--height", "36", "--spp", "2",
            ])
            .arg("-o")
            .arg(&tiled)
            .output()
            .unwrap();
        (
            o.status.success(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (ok, stderr) = assemble();
    assert!(ok, "{stderr}");
    for ext in ["png", "exr"] {
        let a = std::fs::read(whole.with_extension(ext)).unwrap();
        let b = std::fs::read(tiled.with_extension(ext)).unwrap();
        assert!(
            a == b,
            "the assembled {ext} differs from the one-process render"
        );
    }
    // A tile of another seed is refused, in one line.
    let (ok, stderr) = render_stars(&tiled, &["--pixel-bounds", "0,64,0,12", "--seed", "7"]);
    assert!(ok, "{stderr}");
    let (ok, stderr) = assemble();
    assert!(!ok);
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("tile-0-64-0-12.exr: is a tile of another scene, shot"),
        "{stderr}"
    );
    // Overlapping tiles: the same window, same seed, over the first three bands.
    let (ok, _) = render_stars(&tiled, &["--pixel-bounds", "0,64,0,12"]);
    assert!(ok);
    let (ok, stderr) = assemble();
    assert!(
        !ok && stderr.contains("tile-0-64-0-12.exr: overlaps")
            && stderr.contains("at pixel (0, 0)"),
        "{stderr}"
    );
    std::fs::remove_file(dir.path().join("tiled.tile-0-64-0-12.exr")).unwrap();
    // A missing tile.
    std::fs::remove_file(dir.path().join("tiled.tile-0-64-35-36.exr")).unwrap();
    let (ok, stderr) = assemble();
    assert!(!ok);
    assert!(
        stderr.contains(
            "the 35 tiles leave 64 of the 64 × 36 pixels uncovered, the first at (0, 35)"
        ),
        "{stderr}"
    );
    // The assembled film is checked against the memory budget before anything is read.
    let o = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args([
            "assemble", "stars", "--width", "32768", "--height", "32768", "-o",
        ])
        .arg(&tiled)
        .env("TERRELL_MEMORY_BUDGET", "1G")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("a 32768 × 32768 film needs 80.0 GiB"),
        "{stderr}"
    );
    // Tiles stopped by time would hold different sample counts.
    let (ok, stderr) = render_stars(&tiled, &["--tile", "0/3", "--time-limit", "5"]);
    assert!(
        !ok && stderr.contains("--time-limit: tiles stopped by time would hold different"),
        "{stderr}"
    );
}

/// Preemption: SIGTERM (what a scheduler sends before it kills a task) stops a progressive
/// tile, which writes its checkpoint and exits with 128 + 15 and no tile; the same command
/// resumes from the checkpoint, a finished tile is not rendered again, `assemble --status`
/// says what is done, in progress and missing, and the assembly is the one-process render,
/// bit for bit.
#[test]
fn a_terminated_tile_resumes_from_its_checkpoint_to_the_same_bits() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (whole, tiled) = (dir.path().join("whole"), dir.path().join("tiled"));
    // 48 × 28 at 8192 spp in passes of 64: a pass is tens of milliseconds, the tile seconds.
    let size = [
        "towers", "--width", "48", "--height", "28", "--spp", "8192", "--quiet",
    ];
    let terrell = |verb: &str, out: &Path, args: &[&str]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_terrell"));
        c.arg(verb).args(size).args(args).arg("-o").arg(out);
        c
    };
    let progressive = [
        "--checkpoint",
        "--checkpoint-every",
        "0",
        "--pass-spp",
        "64",
    ];
    let tile = |k: &str| {
        let mut args = vec!["--tile", k];
        args.extend(progressive);
        terrell("render", &tiled, &args)
    };
    let status = |extra: &[&str]| {
        let o = terrell("assemble", &tiled, &[&["--status"], extra].concat())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).trim().to_owned()
    };
    assert_eq!(
        status(&["--tiles", "2"]),
        format!(
            "{}: 0 tiles done, 0.0 % of the 48 × 28 pixels; rows missing: 0..28; tasks to \
             run: 0..2",
            tiled.display()
        )
    );
    let checkpoint = dir.path().join("tiled.tile-0-48-0-14.checkpoint.exr");
    let child = tile("0/2")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let begun = std::time::Instant::now();
    while !checkpoint.exists() {
        assert!(begun.elapsed().as_secs() < 60, "no checkpoint was written");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{stderr}");
    assert!(
        stderr.contains("stopped: ")
            && stderr.contains("tiled.tile-0-48-0-14.checkpoint.exr holds at least")
            && stderr.contains("of the 8192 samples per pixel; the same command resumes"),
        "{stderr}"
    );
    assert!(!dir.path().join("tiled.tile-0-48-0-14.exr").exists());
    let line = status(&["--tiles", "2"]);
    assert!(
        line.contains("0 tiles done") && line.contains("in progress: 0,48,0,14 at "),
        "{line}"
    );
    // The same command resumes and finishes; once more, it keeps the finished tile.
    let o = tile("0/2").output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success() && stderr.contains("resuming from"),
        "{stderr}"
    );
    let o = tile("0/2").output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("already rendered, kept"), "{stderr}");
    assert_eq!(
        status(&["--tiles", "2"]),
        format!(
            "{}: 1 tile done, 50.0 % of the 48 × 28 pixels; rows missing: 14..28; tasks \
             to run: 1",
            tiled.display()
        )
    );
    assert!(tile("1/2").status().unwrap().success());
    assert!(status(&[]).ends_with("2 tiles done, 100.0 % of the 48 × 28 pixels; missing: none"));
    // The assembly of progressive tiles is the one-process render in one go.
    assert!(terrell("render", &whole, &[]).status().unwrap().success());
    assert!(terrell("assemble", &tiled, &[]).status().unwrap().success());
    for ext in ["png", "exr"] {
        let a = std::fs::read(whole.with_extension(ext)).unwrap();
        let b = std::fs::read(tiled.with_extension(ext)).unwrap();
        assert!(
            a == b,
            "the assembled {ext} differs from the one-process render"
        );
    }
}

/// Clusters mix processors: tiles traced with the portable traversal (`TERRELL_TRAVERSAL=
/// portable`, as on a machine without AVX2) and with the AVX2 one assemble to the same image as
/// one process, bit for bit, on a scene of triangles.
#[test]
fn tiles_from_both_traversals_assemble_identically() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (whole, tiled) = (dir.path().join("whole"), dir.path().join("tiled"));
    let run = |verb: &str, out: &Path, args: &[&str], portable: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_terrell"));
        c.args([
            verb, "towers", "--width", "96", "--height", "54", "--spp", "2",
        ])
        .args(args)
        .arg("-o")
        .arg(out);
        if portable {
            c.env("TERRELL_TRAVERSAL", "portable");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run("render", &whole, &["--quiet"], false);
    for k in 0..4 {
        run(
            "render",
            &tiled,
            &["--quiet", "--tile", &format!("{k}/4")],
            k % 2 == 1,
        );
    }
    run("assemble", &tiled, &[], false);
    for ext in ["png", "exr"] {
        let a = std::fs::read(whole.with_extension(ext)).unwrap();
        let b = std::fs::read(tiled.with_extension(ext)).unwrap();
        assert!(
            a == b,
            "the {ext} of mixed traversals differs from the one-process render"
        );
    }
}

#[test]
fn spectral_options_out_of_range_are_one_line() {
    fails(
        GOOD,
        &["--spectrum-at", "9999,0"],
        &["--spectrum-at: pixel 9999,0 is outside the"],
    );
    fails(
        GOOD,
        &["--spectral-bins", "0"],
        &["--spectral-bins: 0 bands: give 1 to 470"],
    );
    fails(
        GOOD,
        &["--spectral-bins", "10", "--spectral-range", "300,700"],
        &["the bands' range 300–700 nm must be an interval within 360–830 nm"],
    );
    fails(
        GOOD,
        &["--spectral-bins", "10", "--time-limit", "5"],
        &["spectral images are rendered in one go"],
    );
}

#[test]
fn a_pixels_spectrum_is_written_as_csv_and_a_plot() {
    let (ok, stderr, files) = run(GOOD, &["--spectrum-at", "1,1", "--spectral-bins", "47"]);
    assert!(ok, "{stderr}");
    assert_eq!(
        files,
        [
            "image.exr",
            "image.png",
            "image.spectrum.csv",
            "image.spectrum.png",
            "image.spectrum.svg"
        ]
    );
}

/// `terrell scenes` lists every built-in scene, one a line: its name, then what it shows.
#[test]
fn scenes_lists_each_builtin_with_what_it_shows() {
    let out = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .arg("scenes")
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let scenes = terrell::loader::builtin::SCENES;
    assert_eq!(lines.len(), scenes.len());
    for (line, s) in lines.iter().zip(scenes) {
        let (name, about) = line.split_once("  ").unwrap();
        assert_eq!((name, about.trim_start()), (s.name, s.about));
    }
    assert!(lines[0].starts_with("default "), "the default comes first");
}
