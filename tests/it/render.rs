//! End-to-end rendering: the aberrated image puts things where the formula says, the observer
//! at rest reproduces the classical image bit for bit, images do not depend on the thread
//! count, every built-in scene renders, and the EXR carries its layers and parameters.

use crate::common;

use common::{render, render_with_threads, scene};
use terrell::loader::builtin;

/// A black sky, no lights, one small emissive sphere at world angle `theta` (radians) from the
/// direction of motion (−Z, where the camera looks) and azimuth `phi`, at distance 100.
fn beacon_scene(beta: f64, theta: f64, phi: f64, radius: f64, aberration: bool) -> String {
    let (s, c) = theta.sin_cos();
    let pos = [100.0 * s * phi.cos(), 100.0 * s * phi.sin(), -100.0 * c];
    format!(
        r#"
        [camera]
        position = [0.0, 0.0, 0.0]
        euler_deg = [0.0, 0.0, 0.0]
        fov_deg = 60.0
        width = 320
        height = 240
        [observer]
        direction = [0.0, 0.0, -1.0]
        beta = {beta}
        [effects]
        aberration = {aberration}
        [render]
        spp = 16
        sky_samples = 0
        [[sphere]]
        radius = {radius}
        segments = 32
        transform = {{ position = [{}, {}, {}] }}
        material = {{ albedo = [0.0, 0.0, 0.0], emission = [1.0, 1.0, 1.0] }}
        "#,
        pos[0], pos[1], pos[2]
    )
}

/// Brightness-weighted centroid of the image, in pixels from the top-left corner.
fn centroid(film: &terrell::Film) -> (f64, f64) {
    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
    for y in 0..film.height {
        for x in 0..film.width {
            let w = film.color[film.index(x, y)].x as f64;
            sx += w * (x as f64 + 0.5);
            sy += w * (y as f64 + 0.5);
            sw += w;
        }
    }
    assert!(sw > 0.0, "the beacon is not in the image");
    (sx / sw, sy / sw)
}

/// Where a pinhole camera at the origin looking along −Z (Y up, vertical fov 60°, 320×240)
/// images the observer-frame direction at angle `theta_obs` from −Z with azimuth `phi`.
fn pinhole_pixel(theta_obs: f64, phi: f64) -> (f64, f64) {
    let f = 120.0 / 30f64.to_radians().tan();
    let t = theta_obs.tan();
    (160.0 + f * t * phi.cos(), 120.0 - f * t * phi.sin())
}

#[test]
fn beacon_appears_where_the_aberration_formula_puts_it() {
    let phi = 0.6;
    // The on-screen angle we aim for, and the world angle that the inverse formula
    // tan(θ/2) = e^{η} tan(θ'/2) gives for it (docs/physics.md §1.2).
    let theta_obs = 15f64.to_radians();
    // The tolerances README.md states (the centroid of a sphere's image is not quite the
    // aberrated centre: the outline of a sphere is a circle about another point, T6).
    for &(beta, tolerance) in &[(0.5, 0.04), (0.9, 0.10), (0.99, 0.27)] {
        let eta = f64::atanh(beta);
        let theta_world = 2.0 * (eta.exp() * (theta_obs / 2.0).tan()).atan();
        // Size the sphere so that its image is about 4 pixels in radius: images shrink by 1/D.
        let d = 1.0 / (eta.cosh() * (1.0 - beta * theta_obs.cos()));
        let radius = 100.0 * (d * 4.0 / (120.0 / 30f64.to_radians().tan())).sin();
        let film = render(&scene(&beacon_scene(beta, theta_world, phi, radius, true)));
        let (cx, cy) = centroid(&film);
        let (px, py) = pinhole_pixel(theta_obs, phi);
        let err = ((cx - px).powi(2) + (cy - py).powi(2)).sqrt();
        eprintln!("β={beta}: beacon centroid off the prediction by {err:.3} px");
        assert!(
            err < tolerance,
            "β={beta}: centroid ({cx:.3}, {cy:.3}), predicted ({px:.3}, {py:.3}), {err:.3} px off"
        );
        // Control: without aberration a beacon at world angle 20° sits at 20° on screen, and with
        // it the same beacon moves toward the direction of motion by many pixels.
        let control = 20f64.to_radians();
        let (ex, ey) = pinhole_pixel(control, phi);
        let classical = centroid(&render(&scene(&beacon_scene(
            beta, control, phi, 4.0, false,
        ))));
        assert!(
            ((classical.0 - ex).powi(2) + (classical.1 - ey).powi(2)).sqrt() < 0.5,
            "β={beta}"
        );
        let moved = centroid(&render(&scene(&beacon_scene(
            beta, control, phi, 4.0, true,
        ))));
        assert!(
            ((moved.0 - ex).powi(2) + (moved.1 - ey).powi(2)).sqrt() > 10.0,
            "β={beta}"
        );
    }
}

const SMALL_WORLD: &str = r#"
    [camera]
    position = [0.0, 12.0, 60.0]
    look_at = [0.0, 40.0, -200.0]
    width = 64
    height = 36
    [render]
    spp = 2
    [sky.gradient]
    zenith = [0.2, 0.3, 0.8]
    horizon = [0.8, 0.8, 0.9]
    ground = [0.2, 0.2, 0.2]
    [[sun]]
    direction = [0.4, 0.7, 0.3]
    irradiance = [2.0, 2.0, 2.0]
    [[ground]]
    material = { pattern = { checker = { size = 10.0, albedo = [0.1, 0.1, 0.1] } } }
    [[lattice_tower]]
    transform = { position = [-90.0, 0.0, -320.0] }
    [[hollow_cube]]
    transform = { position = [0.0, 0.0, -60.0] }
"#;

#[test]
fn observer_at_rest_equals_the_classical_render_bit_for_bit() {
    let classical = render(&scene(SMALL_WORLD));
    let at_rest = render(&scene(&format!("{SMALL_WORLD}\n[observer]\nbeta = 0.0\n")));
    let no_aberration = render(&scene(&format!(
        "{SMALL_WORLD}\n[observer]\nbeta = 0.9\n[effects]\naberration = false\n"
    )));
    assert_eq!(classical, at_rest);
    assert_eq!(classical.color, no_aberration.color);
    assert_eq!(classical.depth, no_aberration.depth);
    assert!(classical.doppler.iter().all(|&d| d == 1.0));
    // And the moving observer really does see something else.
    let moving = render(&scene(&format!("{SMALL_WORLD}\n[observer]\nbeta = 0.9\n")));
    assert_ne!(classical.color, moving.color);
}

#[test]
fn image_does_not_depend_on_the_thread_count() {
    let s = scene(&format!("{SMALL_WORLD}\n[observer]\nbeta = 0.7\n"));
    let one = render_with_threads(&s, 1);
    let three = render_with_threads(&s, 3);
    assert_eq!(one, three);
}

#[test]
fn doppler_layer_matches_the_formula_at_the_image_centre() {
    let s = scene(&format!(
        "{SMALL_WORLD}\n[observer]\nbeta = 0.9\ndirection = [0.0, 0.0, -1.0]\n"
    ));
    let film = render(&s);
    // The corner pixels look away from the motion: D < 1 at wide angles, D > 1 near the axis.
    let centre_dir = s.shot.camera().direction(32.0, 18.0).get();
    let cos = centre_dir.dot(glam::DVec3::new(0.0, 0.0, -1.0));
    let expected = 1.0 / (s.shot.observer().gamma() * (1.0 - 0.9 * cos));
    let got = (film.doppler[film.index(31, 17)] + film.doppler[film.index(32, 18)]) as f64 / 2.0;
    assert!(
        (got / expected - 1.0).abs() < 0.02,
        "D = {got}, expected ≈ {expected}"
    );
    assert!(film.doppler.iter().all(|d| d.is_finite() && *d > 0.0));
}

#[test]
fn every_built_in_scene_renders() {
    for name in builtin::SCENES.iter().map(|s| s.name) {
        let mut s = terrell::Loaded::open(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        s.shot.set_size(48, 27).unwrap().set_spp(1).unwrap();
        let film = render(&s);
        assert!(film.color.iter().all(|c| c.is_finite()), "{name}");
        let max = film.color.iter().map(|c| c.y).fold(0.0, f32::max);
        assert!(max > 0.01, "{name} renders black");
    }
}

#[test]
fn files_in_scenes_folder_are_the_built_in_ones_or_need_shared_assets() {
    for entry in std::fs::read_dir(common::root().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            let stem = path.file_stem().unwrap().to_str().unwrap();
            match builtin::source(stem) {
                Some(embedded) => {
                    assert_eq!(embedded, text, "{stem} differs from its built-in copy")
                }
                None => assert!(
                    text.contains("$TERRELL_SHARED"),
                    "{stem} should be built in"
                ),
            }
        }
    }
}

#[test]
fn extreme_speed_renders_finite_images() {
    // 1 − β = 1e-15, and a ray exactly along the motion through the image centre.
    let s = scene(&format!(
        "{SMALL_WORLD}\n[observer]\none_minus_beta = 1e-15\n[effects]\nheadlight = true\n"
    ));
    let film = render(&s);
    assert!(film.color.iter().all(|c| c.is_finite()));
    assert!(film.doppler.iter().all(|d| d.is_finite() && *d > 0.0));
    assert!(film.direction.iter().all(|d| d.is_finite()));
}

#[test]
fn exr_carries_layers_and_parameters() {
    let s = scene(&format!("{SMALL_WORLD}\n[observer]\nbeta = 0.5\n"));
    let film = render(&s);
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("out.exr");
    terrell::output::write_exr(&film, &terrell::drivers::metadata(&s.world, &s.shot), &path)
        .unwrap();
    let exr = terrell::output::read_layers(&path).unwrap();
    for name in ["R", "G", "B", "Z", "D", "dir.X", "dir.Y", "dir.Z"] {
        assert_eq!(exr.channel(name).map(<[f32]>::len), Some(64 * 36), "{name}");
    }
    assert_eq!(exr.channel("D").unwrap(), &film.doppler[..]);
    assert_eq!(exr.channel("Z").unwrap(), &film.depth[..]);
    let beta = exr
        .attributes
        .iter()
        .find(|(k, _)| k == "terrell.observer.beta")
        .unwrap();
    assert!((beta.1.parse::<f64>().unwrap() - 0.5).abs() < 1e-15);
    // Only the final files remain: no temporary left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("out.exr")]);
}

/// One world, many shots: shots made from one loaded world (other speeds, directions,
/// effects, sizes, views) render exactly what loading the scene with those values does, and
/// the world is never rebuilt for them.
#[test]
fn many_shots_of_one_world_equal_their_scene_files() {
    use terrell::relativity::Boost;
    use terrell::{Loaded, Overrides, Speed};
    let small = Overrides {
        width: Some(40),
        height: Some(24),
        spp: Some(2),
        ..Overrides::default()
    };
    for name in ["default", "passing", "stars"] {
        let once = Loaded::open_with(name, &small).unwrap();
        let forward = -once.shot.camera().observer_from_camera.z_axis;
        type Change = Box<dyn Fn(&mut terrell::Shot)>;
        let cases: Vec<(Overrides, Change)> = vec![
            (
                Overrides {
                    speed: Some(Speed::Beta(0.9)),
                    direction: Some(glam::DVec3::X),
                    ..small.clone()
                },
                Box::new(|s| {
                    s.set_observer(Boost::from_beta(glam::DVec3::X, 0.9).unwrap());
                }),
            ),
            (
                Overrides {
                    speed: Some(Speed::OneMinusBeta(1e-6)),
                    headlight: Some(true),
                    doppler: Some(true),
                    ..small.clone()
                },
                Box::new(move |s| {
                    let axis = if s.observer().is_identity() {
                        forward
                    } else {
                        s.observer().axis()
                    };
                    s.set_observer(Boost::from_one_minus_beta(axis, 1e-6).unwrap());
                    let mut e = s.effects();
                    e.headlight = true;
                    e.doppler = true;
                    s.set_effects(e);
                    // The loader's default for a file with the headlight and no exposure (the
                    // shot itself keeps the display it is given).
                    let mut settings = *s.settings();
                    settings.display.exposure = terrell::output::tonemap::Exposure::Auto(0.0);
                    s.set_settings(settings).unwrap();
                }),
            ),
            (
                Overrides {
                    fov_deg: Some(30.0),
                    width: Some(32),
                    seed: Some(7),
                    time: Some(2e-7),
                    ..small.clone()
                },
                Box::new(|s| {
                    s.set_fov_deg(30.0)
                        .unwrap()
                        .set_size(32, 24)
                        .unwrap()
                        .set_seed(7);
                    let c = s.camera_time();
                    s.set_camera_time(c + 2e-7 * 299_792_458.0).unwrap();
                }),
            ),
        ];
        for (k, (overrides, change)) in cases.iter().enumerate() {
            let file = Loaded::open_with(name, overrides).unwrap();
            if overrides.time.is_some() && file.world.speed_of_light != 299_792_458.0 {
                continue; // the shot's time change above assumes metres
            }
            let mut shot = once.shot.clone();
            change(&mut shot);
            assert_eq!(shot, file.shot, "{name}, case {k}: the shots differ");
            let a = terrell::render(&once.world, &shot, &|_, _| {}).unwrap();
            let b = common::render(&file);
            assert!(
                a.color == b.color && a.depth == b.depth && a.doppler == b.doppler,
                "{name}, case {k}: the images differ"
            );
        }
    }
}

/// Identical renders give identical EXR files, byte for byte (the header's attributes are
/// written in sorted order, not in hash-map order), and the files still read back whole.
#[test]
fn identical_renders_give_identical_exr_files() {
    let s = common::scene(
        "[camera]\nposition = [0.0, 1.0, 5.0]\nwidth = 12\nheight = 8\n[render]\nspp = 1\n[[sphere]]\nradius = 1.0\n",
    );
    let film = render(&s);
    let metadata = terrell::drivers::metadata(&s.world, &s.shot);
    let dir = crate::common::tempdir::tempdir().unwrap();
    let files: Vec<Vec<u8>> = (0..3)
        .map(|k| {
            let path = dir.path().join(format!("{k}.exr"));
            terrell::output::write_exr(&film, &metadata, &path).unwrap();
            let back = terrell::output::read_layers(&path).unwrap();
            assert_eq!(back.attributes.len(), metadata.len());
            std::fs::read(&path).unwrap()
        })
        .collect();
    assert!(files[0] == files[1] && files[1] == files[2]);
}

/// Two successive small frames of `shot`, as a viewer renders them: 96 × 54 at 2 spp, then
/// at the next seed and 1 spp.
fn two_frames(shot: &terrell::Shot) -> (terrell::Shot, terrell::Shot) {
    let mut first = shot.clone();
    first.set_size(96, 54).unwrap().set_spp(2).unwrap();
    let mut second = first.clone();
    second
        .set_seed(first.settings().seed + 1)
        .set_spp(1)
        .unwrap();
    (first, second)
}

/// A film reused for the next frame (as the viewer does while moving) holds that frame's
/// render bit for bit: every layer overwritten, the stars splatted once.
#[test]
fn a_reused_film_holds_the_next_render_bit_for_bit() {
    for name in ["default", "stars", "passing"] {
        let s = terrell::Loaded::open(name).unwrap();
        let (first, second) = two_frames(&s.shot);
        let mut film = terrell::render(&s.world, &first, &|_, _| {}).unwrap();
        terrell::render_into(&s.world, &second, &mut film, &|_, _| {}).unwrap();
        let fresh = terrell::render(&s.world, &second, &|_, _| {}).unwrap();
        assert!(
            film == fresh,
            "{name}: the reused film differs from a fresh render"
        );
    }
}

/// The viewer's moving frame fills only the layers a picture shows, with the same values: its
/// colour, D and sample counts equal a full render's bit for bit, whatever the reused film
/// held before (here a render at another seed and sample count), with stars splatted once;
/// the layers it skips keep what they held.
#[test]
fn a_frame_of_the_shown_layers_equals_the_full_render_there() {
    for name in ["default", "stars", "passing"] {
        let s = terrell::Loaded::open(name).unwrap();
        let (before, shot) = two_frames(&s.shot);
        let mut film = terrell::render(&s.world, &before, &|_, _| {}).unwrap();
        let marker = glam::Vec3::splat(7.0);
        film.variance.iter_mut().for_each(|v| *v = marker);
        film.depth.iter_mut().for_each(|d| *d = 7.0);
        terrell::render::render_shown_into(&s.world, &shot, &mut film).unwrap();
        let full = terrell::render(&s.world, &shot, &|_, _| {}).unwrap();
        let same_bits = |a: &[f32], b: &[f32]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
        };
        let flat = |v: &[glam::Vec3]| v.iter().flat_map(|c| c.to_array()).collect::<Vec<_>>();
        assert!(
            same_bits(&flat(&film.color), &flat(&full.color)),
            "{name}: colour"
        );
        assert!(same_bits(&film.doppler, &full.doppler), "{name}: D");
        assert!(film.samples == full.samples, "{name}: samples");
        assert!(
            film.variance.iter().all(|&v| v == marker),
            "{name}: variance written"
        );
        assert!(
            film.depth.iter().all(|&d| d == 7.0),
            "{name}: depth written"
        );
    }
}
