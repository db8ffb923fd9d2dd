//! The drivers as library calls: a progressive render stopped and resumed from its checkpoint
//! equals the render made in one go, bit for bit; video encoding says what it did.

use crate::common;
use terrell::drivers::{animate, still};

#[test]
fn a_progressive_render_resumed_from_its_checkpoint_equals_one_render() {
    let s = common::builder::SceneText::default()
        .camera("position", "[0, 1, 6]")
        .camera("width", 24)
        .camera("height", 16)
        .set("render", "spp", 12)
        .sphere(1.0, 24, [0.0, 1.0, 0.0], None)
        .load();
    let whole = still::render(&s.world, &s.shot, &|_, _| {}).unwrap();
    let dir = crate::common::tempdir::tempdir().unwrap();
    let checkpoint = dir.path().join("c.exr");
    let first = still::Progressive {
        pass_spp: 5,
        time_limit: Some(0.0),
        checkpoint: Some(checkpoint.clone()),
        checkpoint_every: 0.0,
        adaptive: None,
        window: None,
        stop: None,
    };
    let notices = std::sync::Mutex::new(Vec::new());
    let notice = |n: &str| notices.lock().unwrap().push(n.to_owned());
    let stopped =
        still::render_progressive(&s.world, &s.shot, &first, &notice, &|_, _| {}).unwrap();
    assert_eq!(stopped.spp_reached, Some(5));
    let rest = still::Progressive {
        time_limit: None,
        ..first.clone()
    };
    let resumed = still::render_progressive(&s.world, &s.shot, &rest, &notice, &|_, _| {}).unwrap();
    assert!(notices.lock().unwrap()[0].starts_with("resuming from"));
    assert_eq!(resumed.samples, 24 * 16 * 12);
    assert_eq!(resumed.samples_this_run, 24 * 16 * 7);
    assert!(resumed.film.color == whole.film.color && resumed.film.depth == whole.film.depth);
    // Options that mean nothing are refused by name.
    let bad = still::Progressive {
        pass_spp: 0,
        ..still::Progressive::default()
    };
    let e = still::render_progressive(&s.world, &s.shot, &bad, &notice, &|_, _| {})
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("--pass-spp"), "{e}");
}

#[test]
fn video_encoding_says_what_it_did() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    for k in 0..2 {
        image::RgbImage::from_pixel(16, 8, image::Rgb([k * 100, 50, 200]))
            .save(dir.path().join(format!("frame_{k:04}.png")))
            .unwrap();
    }
    let line = animate::encode_video(dir.path(), "clip", 3, "");
    assert!(line.starts_with("not all 3 frames exist yet"), "{line}");
    let line = animate::encode_video(dir.path(), "clip", 2, "");
    let has_ffmpeg = std::process::Command::new("ffmpeg")
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success());
    if has_ffmpeg {
        let video = dir.path().join("clip.mp4");
        assert_eq!(line, video.display().to_string());
        assert!(std::fs::metadata(&video).unwrap().len() > 0);
    } else {
        assert!(line.starts_with("ffmpeg is not installed"), "{line}");
    }
}
