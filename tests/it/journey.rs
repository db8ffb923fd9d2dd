//! Journeys: a frame rendered alone equals the same frame of a full run, bit for bit; a run
//! resumes by skipping finished frames; the frames follow hyperbolic motion.

use crate::common;

use terrell::drivers::animate::FrameOutcome;
use terrell::journey::Journey;
use terrell::journey::views::View;
use terrell::{Film, Loaded, Overrides};

fn small(name: &str) -> Loaded {
    let overrides = Overrides {
        width: Some(48),
        height: Some(27),
        spp: Some(2),
        ..Overrides::default()
    };
    Loaded::open_with(name, &overrides).unwrap()
}

/// `terrell animate` of the loaded scene's journey.
fn animate(
    s: &Loaded,
    range: std::ops::Range<u32>,
    dir: &std::path::Path,
    exr: bool,
    force: bool,
    done: &dyn Fn(u32, &FrameOutcome),
) -> terrell::Result<Vec<FrameOutcome>> {
    terrell::drivers::animate::animate(
        &s.world,
        &s.shot,
        s.journey.as_ref(),
        range,
        &terrell::drivers::animate::FrameFiles { dir, exr, force },
        done,
    )
}

/// View `view` of frame `k` of `j` from the loaded scene's shot with base seed `seed`, with
/// or without the moving objects.
fn render_view(s: &Loaded, j: &Journey, k: u32, view: &View, seed: u64, movers: bool) -> Film {
    let mut base = s.shot.clone();
    base.set_seed(seed);
    let mut shot = j.view_shot(&base, k, view).unwrap();
    let visible = terrell::shot::Visible {
        movers,
        ..shot.visible()
    };
    shot.set_visible(visible);
    terrell::render(&s.world, &shot, &|_, _| {}).unwrap()
}

#[test]
fn a_frame_alone_equals_the_frame_of_a_full_run_and_runs_resume() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (full, part) = (dir.path().join("full"), dir.path().join("part"));
    let s = small("journey-towers");
    let out = animate(&s, 0..6, &full, true, false, &|_, _| {}).unwrap();
    assert!(out.iter().all(|o| matches!(o, FrameOutcome::Rendered(_))));
    // Frames 3..5 alone, on a freshly loaded scene (as another machine would).
    let t = small("journey-towers");
    animate(&t, 3..5, &part, true, false, &|_, _| {}).unwrap();
    for k in 3..5 {
        let png = format!("frame_{k:04}.png");
        let same =
            std::fs::read(full.join(&png)).unwrap() == std::fs::read(part.join(&png)).unwrap();
        assert!(same, "{png} differs");
        // EXR headers keep attributes in a hash map, so compare what the file holds.
        let exr = format!("frame_{k:04}.exr");
        let (a, b) = (
            terrell::output::read_layers(&full.join(&exr)).unwrap(),
            terrell::output::read_layers(&part.join(&exr)).unwrap(),
        );
        assert!(
            a.channels == b.channels && a.attributes == b.attributes,
            "{exr} differs"
        );
    }
    // Running again skips what exists and renders what is missing.
    std::fs::remove_file(full.join("frame_0002.png")).unwrap();
    let again = animate(&s, 0..6, &full, true, false, &|_, _| {}).unwrap();
    let rendered: Vec<usize> = again
        .iter()
        .enumerate()
        .filter(|(_, o)| matches!(o, FrameOutcome::Rendered(_)))
        .map(|(k, _)| k)
        .collect();
    assert_eq!(rendered, vec![2]);
    // The frames differ from each other: the traveller moves and speeds up.
    let differ = std::fs::read(full.join("frame_0000.png")).unwrap()
        != std::fs::read(full.join("frame_0005.png")).unwrap();
    assert!(differ, "the journey does not move");
}

#[test]
fn frames_follow_hyperbolic_motion() {
    let s = small("journey-stars");
    let j = s.journey.as_ref().unwrap();
    let terrell::journey::kinematics::Kinematics::Accelerate(p) = &j.profile else {
        panic!("journey-stars accelerates");
    };
    let (a, c) = (p.acceleration, p.speed_of_light);
    let mut last_eta = -1.0;
    for k in 0..j.frames {
        let st = j.state(k);
        // Proper-time spacing: frame k at τ = k·duration/(frames − 1).
        let tau = j.duration * k as f64 / (j.frames - 1) as f64;
        assert!((st.instant.proper_time - tau).abs() <= 1e-9 * tau.max(1.0));
        // Rapidity grows linearly with proper time until γ = 100, then stays.
        let expected = (a * tau / c).min(100f64.acosh());
        assert!((st.instant.rapidity - expected).abs() < 1e-9, "frame {k}");
        assert!(st.instant.rapidity >= last_eta);
        last_eta = st.instant.rapidity;
    }
    // The last frames coast at γ = 100, 1e19 m out, still looking exactly along the motion
    // (a view built as `position + direction` would have lost the direction to rounding).
    let scene = small("journey-stars");
    let shot = j.shot(&scene.shot, j.frames - 1).unwrap();
    assert!((shot.observer().gamma() / 100.0 - 1.0).abs() < 1e-9);
    let st = j.state(j.frames - 1);
    assert!(st.position.length() > 1e18);
    assert!((-shot.camera().observer_from_camera.z_axis - st.direction).length() < 1e-12);
}

#[test]
fn scenes_without_a_journey_and_bad_ranges_are_refused() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let s = small("default");
    let e = animate(&s, 0..2, dir.path(), false, false, &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("no [journey]"), "{e}");
    let j = small("journey-towers");
    let e = animate(&j, 40..60, dir.path(), false, false, &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("--frames"), "{e}");
    let bad = "[camera]\nposition = [0.0, 0.0, 0.0]\n[journey]\npath = [[0.0, 0.0, 0.0]]\nacceleration = 1.0\nduration = 1.0\n";
    let e = Loaded::from_toml(bad, "j.toml", "j", ".".as_ref())
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("j.toml:4:8") && e.contains("two key positions"),
        "{e}"
    );
}

/// The side-by-side layout is its views rendered separately, pixel for pixel; the traveller's
/// own views leave its model out, while the observer's view sees it.
#[test]
fn the_layout_is_its_views_and_the_traveller_does_not_see_its_model() {
    use terrell::journey::views::Layout;
    let dir = crate::common::tempdir::tempdir().unwrap();
    let s = small("journey-views");
    let frame = 10;
    animate(&s, frame..frame + 1, dir.path(), false, false, &|_, _| {}).unwrap();
    let wide = image::open(dir.path().join(format!("frame_{frame:04}.png")))
        .unwrap()
        .to_rgb8();
    let mut t = small("journey-views");
    let j = t.journey.clone().unwrap();
    assert_eq!(j.layout, Layout::SideBySide);
    let sep = dir.path().join("separate");
    let mut js = j.clone();
    js.layout = Layout::Separate;
    t.journey = Some(js);
    animate(&t, frame..frame + 1, &sep, false, false, &|_, _| {}).unwrap();
    // Side by side, each view sits under its caption band, GAP pixels from the next.
    use terrell::output::annotate::{GAP, caption_height};
    let mut x0 = 0;
    for name in ["traveller", "rear", "observer"] {
        let part = image::open(sep.join(format!("frame_{frame:04}_{name}.png")))
            .unwrap()
            .to_rgb8();
        let y0 = caption_height(part.width());
        assert_eq!(wide.height(), y0 + part.height());
        for y in 0..part.height() {
            for x in 0..part.width() {
                assert_eq!(
                    part.get_pixel(x, y),
                    wide.get_pixel(x0 + x, y0 + y),
                    "{name} ({x}, {y})"
                );
            }
        }
        x0 += part.width() + GAP;
    }
    assert_eq!(x0 - GAP, wide.width());
    // The model is one mover; the traveller's view is the same with or without it.
    assert_eq!(t.world.movers.len(), 1);
    let seed = t.shot.settings().seed;
    let with = render_view(&t, &j, frame, &View::Traveller, seed, true);
    let without = render_view(&t, &j, frame, &View::Traveller, seed, false);
    assert_eq!(with.color, without.color);
    // The observer sees it: its image changes when the model is left out.
    let observer = j.views[2].clone();
    let bare = render_view(&t, &j, frame, &observer, seed, false);
    let seen = render_view(&t, &j, frame, &observer, seed, true);
    assert_ne!(bare.object, seen.object);
}

/// A journey may give its speed as [t, β] keys instead of an acceleration: frames follow the
/// keyed rapidity, linear in world time.
#[test]
fn keyed_speeds_drive_a_journey() {
    let text = std::fs::read_to_string(common::root().join("scenes/journey-towers.toml"))
        .unwrap()
        .replace(
            "acceleration = 22.0\nmax_beta = 0.99",
            "speeds = [[0.0, 0.0], [4.0, 0.9], [10.0, 0.5]]",
        );
    assert!(text.contains("speeds"));
    let s = common::scene(&text);
    let j = s.journey.as_ref().unwrap();
    let mut last = 0.0;
    for k in 0..j.frames {
        let st = j.state(k);
        let t = st.instant.world_time;
        let eta = if t < 4.0 {
            0.9f64.atanh() * t / 4.0
        } else if t < 10.0 {
            0.9f64.atanh() + (0.5f64.atanh() - 0.9f64.atanh()) * (t - 4.0) / 6.0
        } else {
            0.5f64.atanh()
        };
        assert!(
            (st.instant.rapidity - eta).abs() < 1e-9,
            "frame {k} at t = {t}"
        );
        assert!(st.instant.distance >= last);
        last = st.instant.distance;
    }
    let bad = text.replace(
        "[[0.0, 0.0], [4.0, 0.9], [10.0, 0.5]]",
        "[[0.0, 0.0], [4.0, 1.0]]",
    );
    let e = terrell::Loaded::from_toml(&bad, "j.toml", "j", std::path::Path::new("."))
        .err()
        .unwrap();
    assert!(e.to_string().contains("journey.speeds"), "{e}");
}

/// Keyed orientations: the camera looks at the interpolated target of the frame's time.
#[test]
fn keyed_look_at_targets_orient_the_camera() {
    let text = std::fs::read_to_string(common::root().join("scenes/journey-towers.toml"))
        .unwrap()
        .replace(
            "spacing = \"world-time\"",
            "spacing = \"world-time\"\nlook_at_keys = [[0.0, 0.0, 20.0, -60.0], [14.0, 100.0, 0.0, -200.0]]",
        );
    let s = common::scene(&text);
    let j = s.journey.clone().unwrap();
    for k in [0, 10, 47] {
        let shot = j.shot(&s.shot, k).unwrap();
        let st = j.state(k);
        let f = (st.instant.world_time / 14.0).clamp(0.0, 1.0);
        let target =
            glam::DVec3::new(0.0, 20.0, -60.0).lerp(glam::DVec3::new(100.0, 0.0, -200.0), f);
        let want = (target - st.position).normalize();
        let got = -shot.camera().observer_from_camera.z_axis;
        assert!((got - want).length() < 1e-9, "frame {k}: {got} vs {want}");
    }
}

/// The thesis's slowed light: keyed speeds in scene units per second and a keyed speed of
/// light; each frame's observer moves at β = v/c of that moment.
#[test]
fn slowed_light_along_a_journey() {
    let text = std::fs::read_to_string(common::root().join("scenes/journey-towers.toml"))
        .unwrap()
        .replace(
            "acceleration = 22.0\nmax_beta = 0.99",
            "velocities = [[0.0, 0.0], [14.0, 20.0]]\nspeed_of_light_keys = [[0.0, 300.0], [14.0, 21.0]]",
        );
    let s = common::scene(&text);
    let j = s.journey.clone().unwrap();
    for k in [0, 20, 47] {
        let shot = j.shot(&s.shot, k).unwrap();
        let t = j.state(k).instant.world_time;
        let (v, c) = (20.0 * t / 14.0, 300.0 + (21.0 - 300.0) * t / 14.0);
        assert!((j.speed_of_light_at(k) - c).abs() < 1e-9, "frame {k}");
        assert!(
            (shot.observer().beta() - v / c).abs() < 1e-9,
            "frame {k}: {}",
            shot.observer().beta()
        );
    }
    // Faster than the slowed light is refused.
    let bad = text.replace("[14.0, 21.0]", "[14.0, 19.0]");
    let e = terrell::Loaded::from_toml(&bad, "j.toml", "j", std::path::Path::new("."))
        .err()
        .unwrap();
    assert!(e.to_string().contains("below the speed of light"), "{e}");
}
