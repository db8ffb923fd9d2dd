//! The viewer's logic without a display (flight physics, input, frames, the scene file it
//! writes), and its window end to end under a virtual X server (`#[ignore]`d: `.ci/run`
//! installs Xvfb, xdotool and ffmpeg and runs it).

use crate::common::scene;
use glam::DVec3;
use std::path::Path;
use std::process::Command;
use terrell::drivers::view::{self, Flight, Input, Key, Request, Viewer, flight::SPEEDS};
use terrell::relativity::Boost;

const BEACON: &str = r#"
[camera]
position = [1.0, 2.0, 3.0]
euler_deg = [20.0, -10.0, 0.0]
fov_deg = 90.0
width = 64
height = 48
[observer]
beta = 0.5
direction = [1.0, 0.0, -1.0]
[render]
spp = 8
[sky.uniform]
radiance = [0.1, 0.1, 0.1]
[[sphere]]
radius = 0.5
segments = 16
transform = { position = [0.0, 0.0, -6.0] }
material = { albedo = [0.5, 0.5, 0.5], emission = [5.0, 5.0, 5.0] }
"#;

/// The flight starts where the scene's shot is, moving as it moves: its shot has the scene's
/// camera and observer (up to the speed ladder's nearest step).
#[test]
fn the_flight_starts_at_the_scenes_camera_and_observer() {
    let s = scene(BEACON);
    let flight = Flight::from_shot(&s.shot, s.world.speed_of_light);
    let shot = flight.shot(&s.shot).unwrap();
    let (a, b) = (s.shot.camera(), shot.camera());
    assert!((a.position - b.position).length() < 1e-12);
    let forward = |m: glam::DMat3| -m.z_axis;
    let angle = forward(a.observer_from_camera).angle_between(forward(b.observer_from_camera));
    assert!(angle < 1e-9, "the view turned by {angle} rad");
    let axis = DVec3::new(1.0, 0.0, -1.0).normalize();
    assert!(shot.observer().axis().angle_between(axis) < 1e-9);
    assert_eq!(flight.one_minus_beta(), 0.5);
}

/// Flight is physics: at β along the heading, world time advances by the rate, the observer by
/// β times it, and its proper time by it over γ.
#[test]
fn the_clocks_and_the_position_advance_as_special_relativity_says() {
    let s = scene(BEACON);
    let mut flight = Flight::from_shot(&s.shot, 30.0);
    assert_eq!(flight.rate, 30.0, "a slowed c is the flight's pace");
    flight.speed = SPEEDS.iter().position(|&x| x == 1e-2).unwrap();
    flight.running = true;
    let start = flight.position;
    flight.advance(2.0);
    let (beta, gamma) = (0.99f64, 1.0 / (1.0f64 - 0.99 * 0.99).sqrt());
    assert!((flight.world_time - s.shot.camera_time() - 60.0).abs() < 1e-9);
    assert!(((flight.position - start).length() - beta * 60.0).abs() < 1e-9);
    assert!((flight.proper_time - 60.0 / gamma).abs() < 1e-9);
    // A stopped clock moves nothing.
    flight.running = false;
    let here = flight.clone();
    flight.advance(1.0);
    assert_eq!(flight, here);
}

/// The wheel and +/− climb the ladder 0, 0.1, …, 0.9, 0.99, 0.999, …: exact 1 − β near c.
#[test]
fn the_speed_steps_make_sense_near_c() {
    let s = scene(BEACON);
    let mut v = Viewer::new(&s.world, &s.shot, None, (32, 24)).unwrap();
    v.flight.speed = 0;
    assert!(v.flight.observer().is_identity());
    for _ in 0..9 {
        v.input(Input::Press(Key::Plus));
    }
    assert!((v.flight.observer().beta() - 0.9).abs() < 1e-12);
    v.input(Input::Wheel(3.0));
    let o = v.flight.observer();
    assert_eq!(
        o.one_minus_beta(),
        Boost::from_one_minus_beta(DVec3::Z, 1e-4)
            .unwrap()
            .one_minus_beta()
    );
    for _ in 0..40 {
        v.input(Input::Press(Key::Plus));
    }
    assert_eq!(v.flight.one_minus_beta(), *SPEEDS.last().unwrap());
    v.input(Input::Press(Key::Minus));
    assert_eq!(v.flight.one_minus_beta(), SPEEDS[SPEEDS.len() - 2]);
    assert!(v.flight.observer().gamma().is_finite());
}

/// Looking is separate from flying: dragging or looking back turns the view, not the motion.
#[test]
fn the_view_turns_apart_from_the_direction_of_motion() {
    let s = scene(BEACON);
    let mut v = Viewer::new(&s.world, &s.shot, None, (32, 24)).unwrap();
    let heading = v.flight.heading_dir();
    v.input(Input::Press(Key::Back));
    let shot = v.still_shot().unwrap();
    let forward = -shot.camera().observer_from_camera.z_axis;
    assert!((forward + heading).length() < 1e-9, "looks back");
    assert!(
        shot.observer().axis().angle_between(heading) < 1e-9,
        "still flies ahead"
    );
    v.input(Input::Press(Key::Ahead));
    v.input(Input::Drag(100.0, 0.0));
    assert!((v.flight.heading_dir() - heading).length() < 1e-12);
    // Holding A steers the heading left at the stated rate.
    v.input(Input::Hold(Key::A, 1.0));
    let turned = v.flight.heading_dir().angle_between(heading);
    assert!((turned - view::flight::TURN_RATE).abs() < 1e-9);
}

/// Frames: moving ones at a reduced size and 1 spp; once the view stands still, passes refine
/// it to the scene's samples, and then the viewer renders nothing more.
#[test]
fn a_still_view_refines_to_the_scenes_samples_and_then_idles() {
    let s = scene(BEACON);
    let mut v = Viewer::new(&s.world, &s.shot, None, (64, 48)).unwrap();
    v.adapt = false;
    v.set_scale(0.5);
    let first = v.frame().unwrap().unwrap().dimensions();
    assert_eq!(first, (64, 48), "shown at the window's size");
    assert_eq!((v.stats.size, v.stats.spp), ((32, 24), 1));
    let mut frames = 0;
    while v.frame().unwrap().is_some() {
        frames += 1;
        assert!(frames < 100, "never converged");
    }
    assert_eq!((v.stats.size, v.stats.spp), ((64, 48), 8));
    // Any change starts again, moving.
    v.input(Input::Press(Key::Doppler));
    assert!(v.frame().unwrap().is_some());
    assert_eq!(v.stats.spp, 1);
    // The keys that the window layer acts on.
    assert_eq!(v.input(Input::Press(Key::Still)), Some(Request::Still));
    assert_eq!(v.input(Input::Press(Key::Escape)), Some(Request::Quit));
}

/// T cycles the techniques and Tab splits the screen: ground truth | technique | error map,
/// each a third of the window, with the mean FLIP; refined once the view stands still.
#[test]
fn the_split_screen_shows_three_panels_and_the_flip() {
    let s = scene(BEACON);
    let mut v = Viewer::new(&s.world, &s.shot, None, (96, 48)).unwrap();
    v.input(Input::Press(Key::Technique));
    assert_eq!(v.technique_label(), "vertex-morph-1deg");
    v.input(Input::Press(Key::Split));
    let picture = v.frame().unwrap().unwrap().clone();
    assert_eq!(picture.dimensions(), (96, 48));
    let flip = v.flip().unwrap();
    assert!((0.0..=1.0).contains(&flip), "{flip}");
    // Standing still: one full-quality frame (the scene's 8 spp at 32 × 48), then nothing.
    let mut frames = 0;
    while v.frame().unwrap().is_some() {
        frames += 1;
        assert!(frames < 4);
    }
    assert_eq!((v.stats.size, v.stats.spp), ((32, 48), 8));
    v.input(Input::Press(Key::Split));
    assert_eq!(v.flip(), None);
    for _ in 0..4 {
        v.input(Input::Press(Key::Technique));
    }
    assert_eq!(v.technique_label(), "ground truth");
    // Shift+T goes back: from the ground truth to the last of the cycle, and forward again.
    v.input(Input::Press(Key::TechniqueBack));
    let last = terrell::techniques::viewer_cycle().last().unwrap();
    let last = terrell::techniques::Technique::parse(last).unwrap().label();
    assert_eq!(v.technique_label(), last);
    v.input(Input::Press(Key::Technique));
    assert_eq!(v.technique_label(), "ground truth");
}

/// The scene file a view writes loads back to the view's camera, observer, time and effects,
/// and the rest of the scene unchanged.
#[test]
fn the_written_scene_file_is_the_view() {
    let s = scene(BEACON);
    let mut v = Viewer::new(&s.world, &s.shot, None, (32, 24)).unwrap();
    v.input(Input::Press(Key::Plus));
    v.input(Input::Hold(Key::A, 0.3));
    v.input(Input::Drag(-40.0, 25.0));
    v.input(Input::Press(Key::Headlight));
    v.flight.running = true;
    v.advance(0.5);
    let text = view::scene_file(&v, BEACON, "beacon.toml", Path::new(".")).unwrap();
    let back = terrell::Loaded::from_toml(&text, "view.toml", "view", Path::new(".")).unwrap();
    let want = v.still_shot().unwrap();
    let (a, b) = (want.camera(), back.shot.camera());
    assert!((a.position - b.position).length() < 1e-12);
    let rotation = (a.observer_from_camera - b.observer_from_camera).to_cols_array();
    assert!(rotation.iter().all(|e| e.abs() < 1e-9), "{rotation:?}");
    assert!((a.width, a.height) == (64, 48) && (b.width, b.height) == (64, 48));
    let (oa, ob) = (want.observer(), back.shot.observer());
    assert!((oa.rapidity() - ob.rapidity()).abs() < 1e-12);
    assert!(oa.axis().angle_between(ob.axis()) < 1e-9);
    assert!((want.camera_time() - back.shot.camera_time()).abs() < 1e-9);
    assert_eq!(want.effects(), back.shot.effects());
    assert!(back.shot.effects().headlight);
    assert_eq!(back.world.triangle_count(), s.world.triangle_count());
}

/// With no display, `terrell view` says so in one line and exits with 1.
#[test]
fn without_a_display_the_viewer_says_so_in_one_line() {
    let o = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args(["view", "default"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("terrell view needs a display (X11)"),
        "{stderr}"
    );
}

/// Bad viewer options are refused in one line, before any window opens.
#[test]
fn bad_viewer_options_are_refused_in_one_line() {
    for (args, message) in [
        (
            &["--scale", "nan"][..],
            "--scale: must be a fraction in (0, 1] of the window's side, found NaN",
        ),
        (
            &["--scale", "1.5"][..],
            "--scale: must be a fraction in (0, 1]",
        ),
        (
            &["--width", "0"][..],
            "view: the image width must be between 1 and 32768, found 0",
        ),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_terrell"))
            .args(["view", "default"])
            .args(args)
            .env_remove("DISPLAY")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
    }
}

/// Moving objects move with the world clock: the same view of `passing` at two world times
/// differs where the objects were, and the clock's flight leaves the observer in place at rest.
#[test]
fn moving_objects_move_with_the_viewers_clock() {
    let s = terrell::Loaded::open_with(
        "passing",
        &terrell::Overrides {
            spp: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!s.world.movers.is_empty());
    let mut v = Viewer::new(&s.world, &s.shot, None, (64, 36)).unwrap();
    v.adapt = false;
    v.set_scale(1.0);
    v.flight.speed = 0;
    let before = v.frame().unwrap().unwrap().clone();
    let place = v.flight.position;
    v.flight.running = true;
    v.advance(1.0);
    assert_eq!(v.flight.position, place, "at rest the observer stays");
    assert!(v.flight.world_time > s.shot.camera_time());
    let after = v.frame().unwrap().unwrap().clone();
    let changed = before
        .pixels()
        .zip(after.pixels())
        .skip(64 * 12)
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > 20,
        "only {changed} pixels changed as the objects moved"
    );
}

/// A process killed when this goes out of scope.
struct Killed(std::process::Child);
impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A server stopped with SIGTERM when this goes out of scope, so that it removes its socket
/// and lock.
struct Stopped(std::process::Child);
impl Drop for Stopped {
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .args(["-TERM", &self.0.id().to_string()])
            .status();
        let _ = self.0.wait();
    }
}

fn run(program: &str, args: &[&str], display: &str) -> String {
    let o = Command::new(program)
        .args(args)
        .env("DISPLAY", display)
        .output()
        .unwrap_or_else(|e| panic!("{program}: {e} (install xvfb, xdotool and ffmpeg)"));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The beacon's scene: a black sky and one small bright sphere 50° to the right of where the
/// camera looks (and moves), in a 320 × 240 window with a 90° vertical field of view.
const THETA_DEG: f64 = 50.0;
fn beacon_scene() -> String {
    let t = THETA_DEG.to_radians();
    format!(
        r#"name = "beacon"
[camera]
position = [0.0, 0.0, 0.0]
euler_deg = [0.0, 0.0, 0.0]
fov_deg = 90.0
width = 320
height = 240
[render]
spp = 4
[sky.uniform]
radiance = [0.0, 0.0, 0.0]
[[sphere]]
radius = 0.12
segments = 32
transform = {{ position = [{}, 0.0, {}] }}
material = {{ albedo = [0.0, 0.0, 0.0], emission = [50.0, 50.0, 50.0] }}
"#,
        10.0 * t.sin(),
        -10.0 * t.cos()
    )
}

/// Where the beacon's centre is imaged at speed β toward −Z: the aberration formula
/// cos θ′ = (cos θ + β) / (1 + β cos θ) (docs/physics.md §1.3), through the pinhole
/// x = W/2 + (H/2) tan θ′ / tan(fov/2), y = H/2.
fn predicted(beta: f64) -> (f64, f64) {
    let c = THETA_DEG.to_radians().cos();
    let theta = ((c + beta) / (1.0 + beta * c)).acos();
    (160.0 + 120.0 * theta.tan(), 120.0)
}

/// The centroid of the saturated (beacon) pixels below the HUD, in pixel coordinates.
fn beacon(rgb: &[u8], width: usize) -> (f64, f64) {
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for (i, p) in rgb.chunks(3).enumerate() {
        let (x, y) = (i % width, i / width);
        if y > 100 && p.iter().all(|&c| c >= 250) {
            sx += x as f64 + 0.5;
            sy += y as f64 + 0.5;
            n += 1.0;
        }
    }
    assert!(n > 0.0, "no beacon in the screenshot");
    (sx / n, sy / n)
}

/// The window end to end, under Xvfb with keys from xdotool and screenshots from ffmpeg: the
/// beacon sits where the aberration formula puts it at rest and after raising β to 0.9 (±1 px),
/// the help overlay appears, P writes the still that `terrell render` makes of the written
/// scene file (bit for bit), and Esc closes the window with exit code 0.
#[test]
#[ignore]
fn the_window_shows_the_aberrated_beacon_writes_stills_and_quits() {
    // Xvfb picks a free display itself and says which (-displayfd): a fixed number could meet
    // the lock of a server that another run left behind.
    let mut xvfb = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "800x600x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("Xvfb (apt-get install -y xvfb xdotool ffmpeg)");
    let mut number = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(xvfb.stdout.take().unwrap()),
        &mut number,
    )
    .unwrap();
    let display = format!(":{}", number.trim());
    let _xvfb = Stopped(xvfb);
    let wait = |what: &str, done: &mut dyn FnMut() -> bool| {
        let start = std::time::Instant::now();
        while !done() {
            assert!(
                start.elapsed().as_secs() < 30,
                "timed out waiting for {what}"
            );
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    };
    let dir = crate::common::tempdir::tempdir().unwrap();
    let file = dir.path().join("beacon.toml");
    std::fs::write(&file, beacon_scene()).unwrap();
    let out = dir.path().join("out");
    let mut viewer = Killed(
        Command::new(env!("CARGO_BIN_EXE_terrell"))
            .arg("view")
            .arg(&file)
            .arg("-o")
            .arg(&out)
            .env("DISPLAY", &display)
            .spawn()
            .unwrap(),
    );
    let mut id = String::new();
    wait("the window", &mut || {
        id = run("xdotool", &["search", "--name", "terrell view"], &display);
        !id.trim().is_empty()
    });
    let id = id.lines().next().unwrap().to_string();
    let geometry = run("xdotool", &["getwindowgeometry", "--shell", &id], &display);
    let field = |k: &str| -> i64 {
        geometry
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{k}=")))
            .unwrap()
            .parse()
            .unwrap()
    };
    let (x, y, w, h) = (field("X"), field("Y"), field("WIDTH"), field("HEIGHT"));
    assert_eq!((w, h), (320, 240));
    // The pointer over the window gives it the keyboard (no window manager runs).
    run(
        "xdotool",
        &["mousemove", &(x + 10).to_string(), &(y + 230).to_string()],
        &display,
    );
    let shot = || {
        let o = Command::new("ffmpeg")
            .args(["-loglevel", "error", "-f", "x11grab", "-draw_mouse", "0"])
            .args(["-video_size", &format!("{w}x{h}")])
            .args(["-i", &format!("{display}+{x},{y}")])
            .args(["-frames:v", "1", "-f", "rawvideo", "-pix_fmt", "rgb24", "-"])
            .output()
            .expect("ffmpeg");
        assert_eq!(o.stdout.len(), (w * h * 3) as usize);
        o.stdout
    };
    // Keys are held for a frame or more, as a person's are.
    let key = |name: &str| {
        run("xdotool", &["keydown", name], &display);
        std::thread::sleep(std::time::Duration::from_millis(80));
        run("xdotool", &["keyup", name], &display);
        std::thread::sleep(std::time::Duration::from_millis(80));
    };
    let settle = || std::thread::sleep(std::time::Duration::from_millis(1500));
    settle();
    let check = |beta: f64, rgb: &[u8]| {
        let (bx, by) = beacon(rgb, w as usize);
        let (px, py) = predicted(beta);
        assert!(
            (bx - px).abs() <= 1.0 && (by - py).abs() <= 1.0,
            "at β = {beta} the beacon is at ({bx:.2}, {by:.2}), the formula says ({px:.2}, {py:.2})"
        );
    };
    check(0.0, &shot());
    for _ in 0..9 {
        key("equal");
    }
    settle();
    let fast = shot();
    check(0.9, &fast);
    // The help overlay: many more pixels of the HUD's text colour.
    let text = |rgb: &[u8]| rgb.chunks(3).filter(|p| p == &[235, 235, 235]).count();
    key("h");
    settle();
    let help = shot();
    assert!(text(&help) > text(&fast) + 500, "no help overlay");
    key("h");
    // Split screen: three panels, each labelled (in yellow) in its own third.
    key("Tab");
    settle();
    let split = shot();
    for third in 0..3 {
        let labelled = split
            .chunks(3)
            .enumerate()
            .filter(|(i, p)| (i % w as usize) * 3 / w as usize == third && p == &[255, 255, 160])
            .count();
        assert!(labelled > 20, "panel {third} has no label");
    }
    key("Tab");
    settle();
    // P: the still, through the scene file it writes.
    key("p");
    let stem = out.join("view-beacon-1");
    let exr = stem.with_extension("exr");
    wait("the still", &mut || exr.exists());
    let reference = dir.path().join("reference");
    let o = Command::new(env!("CARGO_BIN_EXE_terrell"))
        .arg("render")
        .arg(stem.with_extension("toml"))
        .arg("-o")
        .arg(&reference)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for ext in ["png", "exr"] {
        let a = std::fs::read(stem.with_extension(ext)).unwrap();
        let b = std::fs::read(reference.with_extension(ext)).unwrap();
        assert!(
            a == b,
            "the viewer's {ext} differs from terrell render of its scene file"
        );
    }
    key("Escape");
    let mut status = None;
    wait("the viewer to exit", &mut || {
        status = viewer.0.try_wait().unwrap();
        status.is_some()
    });
    assert_eq!(status.unwrap().code(), Some(0));
}

/// J plays a journey with several views as the thesis's split screen (traveller ahead, behind,
/// a static observer watching the model fly past), in real time; Space pauses it (and the
/// panels refine), [ and ] scrub.
#[test]
fn a_journeys_views_play_side_by_side_in_real_time() {
    let s = terrell::Loaded::open_with(
        "journey-views",
        &terrell::Overrides {
            spp: Some(2),
            ..Default::default()
        },
    )
    .unwrap();
    let j = s.journey.as_ref().unwrap();
    assert_eq!(j.views.len(), 3);
    let mut v = Viewer::new(&s.world, &s.shot, Some(j), (96, 32)).unwrap();
    v.adapt = false;
    v.set_scale(0.5);
    v.input(Input::Press(Key::Journey));
    assert_eq!(v.journey_time(), Some((0.0, j.duration)));
    v.advance(0.5);
    let picture = v.frame().unwrap().unwrap().clone();
    assert_eq!(picture.dimensions(), (96, 32));
    assert_eq!(
        (v.stats.size, v.stats.spp),
        ((16, 16), 1),
        "a panel, reduced, moving"
    );
    // The three panels show different views.
    let panel = |k: u32| {
        let mut sum = [0u64; 3];
        for y in 0..32 {
            for x in k * 32..(k + 1) * 32 {
                for (total, value) in sum.iter_mut().zip(picture.get_pixel(x, y).0) {
                    *total += value as u64;
                }
            }
        }
        sum
    };
    assert!(panel(0) != panel(1) && panel(1) != panel(2));
    v.input(Input::Press(Key::Space));
    v.advance(1.0);
    assert_eq!(v.journey_time().unwrap().0, 0.5, "paused");
    assert!(v.frame().unwrap().is_some());
    assert_eq!(
        (v.stats.size, v.stats.spp),
        ((32, 32), 2),
        "paused: refined to the scene's samples"
    );
    assert!(v.frame().unwrap().is_none());
    v.input(Input::Press(Key::ScrubForward));
    assert_eq!(v.journey_time().unwrap().0, 1.5);
    v.input(Input::Press(Key::Journey));
    assert_eq!(v.journey_time(), None, "J again leaves the journey");
}
