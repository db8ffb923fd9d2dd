//! Path tracing (`shading = "path"`): the furnace tests, energy conservation, convergence,
//! the classical limit, the whole-sphere headlight energy (docs/physics.md T4/T13) through the
//! path tracer, and paths that bounce off moving objects.

use crate::common;

use common::{render, scene};

/// A scene around the origin: `objects` in a uniform sky of radiance `sky`, path traced.
fn furnace(objects: &str, sky: f32, spp: u32) -> String {
    format!(
        r#"
        [camera]
        position = [0.0, 1.0, 6.0]
        look_at = [0.0, 1.0, 0.0]
        width = 64
        height = 48
        [render]
        spp = {spp}
        shading = "path"
        max_bounces = 64
        [sky.uniform]
        radiance = [{sky}, {sky}, {sky}]
        {objects}
        "#
    )
}

const WHITE_SPHERE: &str = r#"
    [[sphere]]
    radius = 1.0
    transform = { position = [0.0, 1.0, 0.0] }
    material = { albedo = [1.0, 1.0, 1.0], specular = 0.0 }
"#;

/// A white Lambertian object in a uniform white environment is invisible: every path's
/// throughput f cos / pdf is exactly one, so each pixel is the environment's radiance.
#[test]
fn white_furnace_convex() {
    assert_invisible_in_furnace(WHITE_SPHERE, 100, 1e-4);
}

/// Renders `objects` in the white furnace (environment 0.8, 4 spp) and checks that more than
/// `min_hits` pixels see them and every pixel is the environment's radiance within `tolerance`.
fn assert_invisible_in_furnace(objects: &str, min_hits: usize, tolerance: f32) {
    let film = render(&scene(&furnace(objects, 0.8, 4)));
    let hits = film.depth.iter().filter(|&&d| d < 100.0).count();
    assert!(hits > min_hits, "{hits} pixels see the objects");
    for c in &film.color {
        assert!(
            (*c - glam::Vec3::splat(0.8)).abs().max_element() < tolerance,
            "{c}"
        );
    }
}

/// Concave white geometry (the hollow cube's bars see each other) in the furnace: with many
/// bounces the radiance is still the environment's (within the noise of Russian roulette and
/// the rare path longer than 64 vertices).
#[test]
fn white_furnace_concave() {
    let objects = r#"
        [[hollow_cube]]
        size = 2.0
        bar = 0.4
        material = { albedo = [1.0, 1.0, 1.0], specular = 0.0 }
        [[ground]]
        size = 20.0
        material = { albedo = [1.0, 1.0, 1.0], specular = 0.0 }
    "#;
    let film = render(&scene(&furnace(objects, 1.0, 16)));
    let mean = film.color.iter().map(|c| c.y as f64).sum::<f64>() / film.color.len() as f64;
    assert!((mean - 1.0).abs() < 0.01, "mean {mean}");
    // Per pixel: every one is the environment's radiance within five standard errors of its
    // own estimate (the film's variance layer; Russian roulette is the only noise), and
    // pixels without that noise are exact to f32 rounding.
    let mut worst: f32 = 0.0;
    for (i, c) in film.color.iter().enumerate() {
        let se = film.variance[i].max_element().max(0.0).sqrt();
        let off = (*c - glam::Vec3::ONE).abs().max_element();
        assert!(
            off <= 5.0 * se + 1e-4,
            "pixel {i}: {c}, standard error {se}"
        );
        worst = worst.max(off / (5.0 * se + 1e-4));
    }
    eprintln!("concave furnace: worst pixel at {worst:.2} of its tolerance");
}

/// Energy is never created: with albedo 0.8 every surface is darker than the environment
/// that lights it (beyond the noise), and interreflection makes the concave parts darker.
#[test]
fn albedo_below_one_never_exceeds_the_environment() {
    let objects = r#"
        [[hollow_cube]]
        size = 2.0
        bar = 0.4
        material = { albedo = [0.8, 0.8, 0.8] }
        [[ground]]
        size = 20.0
        material = { albedo = [0.8, 0.8, 0.8] }
    "#;
    let film = render(&scene(&furnace(objects, 1.0, 16)));
    let surface: Vec<f32> = (0..film.color.len())
        .filter(|&i| film.depth[i] < 100.0)
        .map(|i| film.color[i].y)
        .collect();
    let mean = surface.iter().map(|&c| c as f64).sum::<f64>() / surface.len() as f64;
    assert!(mean < 0.95 && mean > 0.5, "mean {mean}");
    let above = surface.iter().filter(|&&c| c > 1.02).count();
    assert!(
        above < surface.len() / 100,
        "{above} of {} pixels above 1",
        surface.len()
    );
}

/// The shared lit scene, 48 × 36, with `tables` (an observer, effects) added.
fn lit(spp: u32, tables: &str) -> terrell::Loaded {
    common::lit_scene(48, 36, spp, "", tables)
}

/// The error against a 1024-sample reference falls at least as fast as 1/√spp (the sampler is
/// stratified, so it may fall faster).
#[test]
fn error_falls_as_one_over_root_spp() {
    let reference = render(&lit(1024, ""));
    let rmse = |spp| {
        let f = render(&lit(spp, ""));
        let sum: f64 = (0..f.color.len())
            .map(|i| (f.color[i] - reference.color[i]).length_squared() as f64)
            .sum();
        (sum / f.color.len() as f64).sqrt()
    };
    let errors: Vec<f64> = [4, 16, 64].into_iter().map(rmse).collect();
    for pair in errors.windows(2) {
        // Four times the samples: the error at least halves (within a tolerance for noise).
        assert!(pair[0] / pair[1] > 1.7, "errors {errors:?}");
    }
}

/// At rest, the relativistic path tracer is the classical one, bit for bit (with every effect
/// asked for and β = 0).
#[test]
fn at_rest_the_path_tracer_is_classical() {
    let classical = render(&lit(4, ""));
    let at_rest = render(&lit(
        4,
        "[observer]\nbeta = 0.0\ndirection = [1.0, 0.0, 0.0]\n[effects]\nheadlight = true\ndoppler = true",
    ));
    assert!(classical.color == at_rest.color);
}

/// T4/T13 through the whole path tracer: an observer at β = 0.7 in a white furnace (uniform
/// sky, a white Lambertian sphere beside it) sees ∫ D⁴ L dΩ′ = 4πL γ²(1 + β²/3) over the
/// sphere of directions (six 90° faces, each pixel weighed by its solid angle).
#[test]
fn headlight_energy_in_the_white_furnace() {
    common::assert_headlight_energy(
        "shading = \"path\"",
        "[[sphere]]\nradius = 1.0\ntransform = { position = [0.0, 0.0, -3.0] }\n\
         material = { albedo = [1.0, 1.0, 1.0], specular = 0.0 }\n",
    );
}

/// The spectral path carries the camera's wavelength packet through the bounces: a white
/// Lambertian sphere in a uniform 5772 K blackbody sky, seen Doppler-shifted with the
/// headlight at β = 0.5, has exactly the colour of the sky beside it in the same direction
/// (it reflects the same blackbody), although every pixel's spectrum is shifted.
#[test]
fn spectral_paths_keep_the_shifted_packet() {
    let text = |objects: &str| {
        format!(
            "[camera]\nposition = [0.0, 1.0, 6.0]\nlook_at = [0.0, 1.0, 0.0]\nwidth = 48\nheight = 36\n\
             [observer]\nbeta = 0.5\ndirection = [1.0, 0.0, 0.0]\n[effects]\nheadlight = true\ndoppler = true\n\
             [render]\nspp = 2\nshading = \"path\"\n[sky.blackbody]\ntemperature = 5772.0\nluminance = 1.0\n{objects}"
        )
    };
    let with = render(&scene(&text(WHITE_SPHERE)));
    let sky = render(&scene(&text("")));
    let mut seen = 0;
    for i in 0..with.color.len() {
        if with.depth[i] < 100.0 {
            seen += 1;
            let (a, b) = (with.color[i], sky.color[i]);
            assert!(
                (a - b).abs().max_element() < 1e-3 * b.max_element(),
                "{a} vs {b}"
            );
        }
    }
    assert!(seen > 100);
    // The shift is real: the image is not the sky at rest.
    let rest = sky.color[0];
    assert!((sky.color[0] - sky.color[sky.color.len() - 1]).length() > 1e-3 * rest.length());
}

/// Paths bounce off moving objects in their rest frames: a white Lambertian sphere moving at
/// 0.8 c through the white furnace (RGB, no headlight: the frame changes alter directions, not
/// brightness) is still invisible — every vertex's frame change keeps the throughput exact.
#[test]
fn moving_objects_in_the_furnace() {
    let objects = r#"
        [[sphere]]
        radius = 1.0
        transform = { position = [0.0, 1.0, 0.0] }
        material = { albedo = [1.0, 1.0, 1.0], specular = 0.0 }
        motion = { beta = 0.8, direction = [1.0, 0.0, 0.0], start = 0.0 }
        [[cuboid]]
        size = [1.0, 1.0, 1.0]
        transform = { position = [2.0, 0.5, 0.0] }
        material = { albedo = [1.0, 1.0, 1.0], specular = 0.0 }
    "#;
    assert_invisible_in_furnace(objects, 60, 1e-3);
}
