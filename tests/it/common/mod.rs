//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod builder;
pub mod glb;
pub mod tempdir;

use std::path::{Path, PathBuf};
use terrell::{Film, Loaded};

/// Parses and validates scene text (relative paths resolve against the project root).
pub fn scene(toml: &str) -> Loaded {
    Loaded::from_toml(
        toml,
        "test.toml",
        "test",
        Path::new(env!("CARGO_MANIFEST_DIR")),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Renders on a pool of `threads` threads.
pub fn render_with_threads(scene: &Loaded, threads: usize) -> Film {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| render(scene))
}

/// Renders on the global pool.
pub fn render(scene: &Loaded) -> Film {
    terrell::render(&scene.world, &scene.shot, &|_, _| {}).unwrap()
}

/// The shared assets folder, from TERRELL_SHARED (tests that need it are #[ignore]d).
pub fn shared() -> PathBuf {
    let dir = std::env::var_os("TERRELL_SHARED")
        .expect("set TERRELL_SHARED to the shared assets folder (e.g. ../shared)");
    PathBuf::from(dir)
}

/// The project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A small lit scene for path-tracing tests: a glossy orange sphere on a checker ground, a sun
/// and a gradient sky, `width × height`, `spp` samples, path traced; `extra` goes into
/// `[render]`, `tables` (e.g. `[observer]`, `[effects]`) at the end.
pub fn lit_scene(width: u32, height: u32, spp: u32, extra: &str, tables: &str) -> Loaded {
    scene(&format!(
        r#"
        [camera]
        position = [0.0, 1.5, 5.0]
        look_at = [0.0, 0.8, 0.0]
        width = {width}
        height = {height}
        [render]
        spp = {spp}
        shading = "path"
        {extra}
        [sky.gradient]
        zenith = [0.2, 0.3, 0.8]
        horizon = [0.8, 0.8, 0.9]
        ground = [0.2, 0.2, 0.2]
        [[sun]]
        direction = [0.4, 0.8, 0.3]
        irradiance = [3.0, 3.0, 3.0]
        [[ground]]
        size = 40.0
        material = {{ albedo = [0.7, 0.7, 0.7], pattern = {{ checker = {{ size = 1.0, albedo = [0.2, 0.3, 0.6] }} }} }}
        [[sphere]]
        radius = 0.8
        transform = {{ position = [0.0, 0.8, 0.0] }}
        material = {{ albedo = [0.9, 0.4, 0.2], roughness = 0.3 }}
        {tables}
        "#
    ))
}

/// T4/T13: an observer at β = 0.7 with the headlight, under a uniform sky of radiance 0.5,
/// collects ∫ D⁴ L dΩ′ = 4πL γ²(1 + β²/3) over its sphere of directions; `render` is added to
/// the `[render]` table and `objects` after the sky (the integral holds wherever nothing
/// absorbs light).
#[allow(dead_code)] // not every test file uses it
pub fn assert_headlight_energy(render: &str, objects: &str) {
    let beta = 0.7;
    let n = 96u32;
    let total = sphere_integral(n, |yaw, pitch| {
        scene(&format!(
            "[camera]\nposition = [0.0, 0.0, 0.0]\neuler_deg = [{yaw}, {pitch}, 0.0]\nfov_deg = 90.0\nwidth = {n}\nheight = {n}\n\
             [observer]\nbeta = {beta}\ndirection = [0.3, 0.5, -0.8]\n[effects]\nheadlight = true\n\
             [render]\nspp = 4\n{render}\n[sky.uniform]\nradiance = [0.5, 0.5, 0.5]\n{objects}"
        ))
    });
    let g2 = 1.0 / (1.0 - beta * beta);
    let expected = 4.0 * std::f64::consts::PI * 0.5 * g2 * (1.0 + beta * beta / 3.0);
    assert!(
        (total / expected - 1.0).abs() < 2e-3,
        "{total} vs {expected}"
    );
}

/// ∫ L dΩ′ over the observer's whole sphere of directions: six 90° square cube faces, the
/// scene for each made by `face(yaw_deg, pitch_deg)` (its camera `n × n`, 90°), each pixel's
/// luminance weighed by its solid angle.
pub fn sphere_integral(n: u32, face: impl Fn(f64, f64) -> Loaded) -> f64 {
    let mut total = 0.0;
    for (yaw, pitch) in [
        (0.0, 0.0),
        (90.0, 0.0),
        (180.0, 0.0),
        (270.0, 0.0),
        (0.0, 90.0),
        (0.0, -90.0),
    ] {
        let film = render(&face(yaw, pitch));
        for y in 0..n {
            for x in 0..n {
                let (u, v) = (
                    (x as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                    (y as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                );
                let d_omega = (2.0 / n as f64).powi(2) / (1.0 + u * u + v * v).powf(1.5);
                total += film.color[film.index(x, y)].y as f64 * d_omega;
            }
        }
    }
    total
}
