//! End-to-end extremes: every built-in scene at γ = 10⁶ and at 1−β = 1e-15 with every effect
//! on gives finite images and EXR layers; the PNG copes with 30 decades; β = 0.999999999999 and
//! one_minus_beta = 1e-12 give the same image; and ray generation is double precision where the
//! conditioning of docs/physics.md §4.1 (item 5) demands it.

use crate::common;

use glam::DVec3;
use terrell::loader::builtin;
use terrell::relativity::Boost;
use terrell::{Loaded, Overrides, Speed, output};

fn small(name: &str, speed: Speed) -> Loaded {
    let overrides = Overrides {
        width: Some(48),
        height: Some(27),
        spp: Some(1),
        speed: Some(speed),
        headlight: Some(true),
        aberration: Some(true),
        ..Overrides::default()
    };
    Loaded::open_with(name, &overrides).unwrap()
}

#[test]
fn every_built_in_scene_at_extreme_speeds_is_finite() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    for name in builtin::SCENES.iter().map(|s| s.name) {
        for speed in [Speed::Gamma(1e6), Speed::OneMinusBeta(1e-15)] {
            let s = small(name, speed);
            let film = common::render(&s);
            let path = dir.path().join(format!("{name}.exr"));
            output::write_exr(&film, &terrell::drivers::metadata(&s.world, &s.shot), &path)
                .unwrap();
            let exr = output::read_layers(&path).unwrap();
            for (channel, values) in &exr.channels {
                assert!(
                    values.iter().all(|v| v.is_finite()),
                    "{name} at {speed:?}: {channel} not finite"
                );
            }
            // At γ = 10⁶ only rays within 1/γ of the motion are blueshifted; every pixel here is
            // dimmed by D⁴ ≥ 1e-25, which the f32 film still holds (not flushed to zero).
            let max = film
                .color
                .iter()
                .map(|c| c.max_element())
                .fold(0.0f32, f32::max);
            // Given spectra may leave the visible altogether (lines, a table that ends): black
            // is then the answer, as the lamps scene's lines all are beyond 360–830 nm here.
            if !s.world.has_given_spectra() {
                assert!(max > 0.0, "{name} at {speed:?}: image flushed to black");
            }
            let png = output::to_srgb8(&film, &s.shot.settings().display);
            assert_eq!(png.len(), 48 * 27 * 3);
        }
    }
}

#[test]
fn png_encoding_copes_with_thirty_decades() {
    let mut film = terrell::Film::new(64, 1);
    for (i, c) in film.color.iter_mut().enumerate() {
        *c = glam::Vec3::splat(10f32.powf(-15.0 + 30.0 * i as f32 / 63.0));
    }
    film.color[0] = glam::Vec3::splat(f32::MAX);
    film.color[1] = glam::Vec3::ZERO;
    use terrell::output::tonemap::{Display, Exposure, ToneMap};
    for exposure in [
        Exposure::Stops(-50.0),
        Exposure::Stops(0.0),
        Exposure::Stops(50.0),
        Exposure::Auto(0.0),
    ] {
        let display = Display {
            exposure,
            tone_map: ToneMap::Reinhard,
        };
        let bytes = output::to_srgb8(&film, &display);
        // Monotone in radiance (after the two special pixels), saturating at both ends.
        let g: Vec<u8> = bytes.chunks(3).map(|p| p[0]).collect();
        assert!(
            g[2..].windows(2).all(|w| w[0] <= w[1]),
            "{exposure:?}: {g:?}"
        );
        assert_eq!(g[1], 0);
        assert_eq!(g[0], 255);
    }
}

#[test]
fn beta_and_one_minus_beta_give_the_same_image() {
    // The decimal β = 0.999999999999 is stored as its nearest double, 1 − 9.99978e-13, so the
    // two speeds differ by 2.2e-5 in 1−β (the reason one_minus_beta exists): the images agree
    // to that order, not bit for bit.
    let a = small("default", Speed::Beta(0.999_999_999_999));
    let b = small("default", Speed::OneMinusBeta(1e-12));
    let ratio = a.shot.observer().one_minus_beta() / b.shot.observer().one_minus_beta();
    let representable = (1.0 - 0.999_999_999_999f64) / 1e-12;
    assert!(
        (ratio / representable - 1.0).abs() < 1e-12,
        "1−β ratio {ratio}"
    );
    assert!(
        (ratio - 1.0).abs() > 1e-5,
        "the two speeds should differ by β's representation error"
    );
    let (fa, fb) = (common::render(&a), common::render(&b));
    let rel = |x: f32, y: f32| ((x - y) / x.abs().max(y.abs()).max(1e-30)).abs();
    let worst_d = fa
        .doppler
        .iter()
        .zip(&fb.doppler)
        .map(|(x, y)| rel(*x, *y))
        .fold(0.0, f32::max);
    assert!(worst_d < 1e-4, "D differs by {worst_d}");
    let same = fa
        .color
        .iter()
        .zip(&fb.color)
        .filter(|(x, y)| rel(x.y, y.y) < 1e-3)
        .count();
    assert!(
        same as f64 >= 0.98 * fa.color.len() as f64,
        "only {same} of {} pixels agree",
        fa.color.len()
    );
}

/// docs/physics.md §4.1 item 5: with the motion along a generic axis and 1−β = 1e-12 (η = 14.5),
/// a pixel 1e-3 rad from the forward axis looks at a world direction 179.9° from it, and the
/// map amplifies the representation error of the camera direction by D ≈ 1.4e6. In f64 the
/// world angle is right to 1e-9 rad; in f32 it would be off by ~0.1 rad. The reference is the
/// angle formula tan(θ/2) = e^η tan(θ'/2) in the aligned basis, with θ' from the pixel geometry.
#[test]
fn ray_generation_is_double_precision_where_conditioning_demands_it() {
    let axis = DVec3::new(1.0, 2.0, -2.0).normalize();
    let mut s = common::scene(&format!(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [{}, {}, {}]\nwidth = 2001\nheight = 2001\nfov_deg = 0.2\n",
        axis.x, axis.y, axis.z
    ));
    s.shot
        .set_observer(Boost::from_one_minus_beta(axis, 1e-12).unwrap());
    let eta = s.shot.observer().rapidity();
    let rays = s.shot.camera().rays();
    let f = 1000.5 / s.shot.camera().tan_half_fov; // pixels per unit of tan θ'
    for (px, py) in [
        (1000.5f64, 1000.5f64),
        (1001.5, 1000.5),
        (1200.0, 900.0),
        (2000.0, 2000.0),
        (0.5, 1500.0),
    ] {
        let (dx, dy) = (px - 1000.5, py - 1000.5);
        let theta_obs = ((dx * dx + dy * dy).sqrt() / f).atan();
        let theta_world = 2.0 * (eta.exp() * (theta_obs / 2.0).tan()).atan();
        let (world, _) = s.shot.observer().observer_to_world(rays.direction(px, py));
        let got = world
            .get()
            .cross(axis)
            .length()
            .atan2(world.get().dot(axis));
        assert!(
            (got - theta_world).abs() < 1e-7,
            "pixel ({px}, {py}): {got} vs {theta_world}"
        );
    }
}
