//! Primary-ray throughput (rays per second, 1 and 2 threads) on the Stanford bunny (69,451
//! triangles; needs TERRELL_SHARED) and on a procedural scene of over a million triangles:
//!
//! - `obvhs_raw`: obvhs' CWBVH closest-hit traversal alone, on precomputed camera rays;
//! - `render_classical`: the whole renderer with shading off (ray generation, trace, film write),
//!   rendering into a reused film as an animation would;
//! - `render_relativistic`: the same with the observer at β = 0.9 (f64 inverse aberration and D
//!   per ray).
//!
//! A fourth, `camera_only`, generates and aberrates the rays without tracing them.
//!
//! Run with `cargo bench`; compare the numbers within one run (the machine is shared and noisy).

#[path = "scenes.rs"]
mod scenes;
use divan::{Bencher, counter::ItemsCount};
use obvhs::ray::{Ray, RayHit};
use rayon::prelude::*;
use std::path::Path;
use std::sync::LazyLock;
use terrell::Loaded;
use terrell::relativity::Boost;
use terrell::render::sampler::PixelSampler;
use terrell::shot::Shading;

const WIDTH: u32 = 512;
const HEIGHT: u32 = 288;

fn main() {
    divan::main();
}

use scenes::MILLION;

/// The camera inside a million-triangle sphere: every ray hits it whatever its direction, so
/// aberration changes *which* triangles are hit but not the traversal work, and the
/// relativistic/classical ratio isolates the cost of the relativistic camera.
const ENCLOSED: &str = r#"
    name = "enclosed"
    [camera]
    position = [0.0, 0.0, 0.0]
    fov_deg = 60.0
    [[sphere]]
    radius = 100.0
    segments = 512
"#;

const BUNNY: &str = r#"
    name = "bunny"
    [camera]
    position = [-0.02, 0.1, 0.22]
    look_at = [-0.02, 0.1, 0.0]
    fov_deg = 50.0
    [[gltf]]
    path = "$TERRELL_SHARED/assets/meshes/stanford-bunny.glb"
"#;

/// The scene at rest and at β = 0.9 along the view, shading off, one sample per pixel.
struct Pair {
    rest: Loaded,
    moving: Loaded,
}

fn prepare(toml: &str) -> Option<Pair> {
    let load = |beta: Option<f64>| -> Option<Loaded> {
        let mut s = Loaded::from_toml(toml, "bench", "bench", Path::new("."))
            .map_err(|e| eprintln!("skipping a benchmark scene: {e}"))
            .ok()?;
        let settings = terrell::shot::RenderSettings {
            spp: 1,
            shading: Shading::None,
            ..*s.shot.settings()
        };
        s.shot
            .set_size(WIDTH, HEIGHT)
            .ok()?
            .set_settings(settings)
            .ok()?;
        if let Some(beta) = beta {
            let forward = -s.shot.camera().observer_from_camera.z_axis;
            s.shot.set_observer(Boost::from_beta(forward, beta).ok()?);
        }
        Some(s)
    };
    let pair = Pair {
        rest: load(None)?,
        moving: load(Some(0.9))?,
    };
    eprintln!(
        "{}: {} triangles",
        pair.rest.world.name,
        pair.rest.world.geometry.accel.len()
    );
    Some(pair)
}

static BUNNY_SCENE: LazyLock<Option<Pair>> = LazyLock::new(|| prepare(BUNNY));
static MILLION_SCENE: LazyLock<Option<Pair>> = LazyLock::new(|| prepare(MILLION));
static ENCLOSED_SCENE: LazyLock<Option<Pair>> = LazyLock::new(|| prepare(ENCLOSED));

fn scene(name: &str) -> Option<&'static Pair> {
    match name {
        "bunny" => BUNNY_SCENE.as_ref(),
        "million" => MILLION_SCENE.as_ref(),
        _ => ENCLOSED_SCENE.as_ref(),
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// The classical camera's rays of the first sample of each pixel (the renderer's own rays),
/// precomputed in the renderer's order: bands of 4 rows, blocks of 16 columns.
fn camera_rays(s: &Loaded) -> Vec<Ray> {
    let cam = &s.shot.camera();
    let origin = cam.position.as_vec3a();
    let mut rays = Vec::with_capacity(RAYS);
    for y0 in (0..HEIGHT).step_by(4) {
        for x0 in (0..WIDTH).step_by(16) {
            for y in y0..(y0 + 4).min(HEIGHT) {
                for x in x0..(x0 + 16).min(WIDTH) {
                    let sampler = PixelSampler::new(s.shot.settings().seed, (y * WIDTH + x) as u64);
                    let (jx, jy) = sampler.pixel(0);
                    let d = cam.direction(x as f64 + jx, y as f64 + jy).get().as_vec3a();
                    rays.push(Ray::new(origin, d, 0.0, f32::INFINITY));
                }
            }
        }
    }
    rays
}

const RAYS: usize = (WIDTH * HEIGHT) as usize;
const SCENE_NAMES: [&str; 3] = ["bunny", "million", "enclosed"];

/// obvhs alone: CWBVH closest hit with its Möller–Trumbore triangles, same rays, same bands.
#[divan::bench(consts = [1, 2], args = SCENE_NAMES, sample_count = 25, sample_size = 1)]
fn obvhs_raw<const THREADS: usize>(bencher: Bencher, name: &str) {
    let Some(pair) = scene(name) else { return };
    let rays_in = camera_rays(&pair.rest);
    let (bvh, tris) = pair.rest.world.geometry.accel.raw_parts();
    let mut t = vec![0f32; RAYS];
    let pool = pool(THREADS);
    bencher.counter(ItemsCount::new(RAYS)).bench_local(|| {
        pool.install(|| {
            t.par_chunks_mut(4 * WIDTH as usize)
                .zip(rays_in.par_chunks(4 * WIDTH as usize))
                .for_each(|(out, rs)| {
                    for (o, r) in out.iter_mut().zip(rs) {
                        let mut hit = RayHit::none();
                        bvh.ray_traverse(*r, &mut hit, |ray, id| tris[id].intersect(ray));
                        *o = hit.t;
                    }
                })
        })
    });
}

/// Renders `scene` repeatedly into one reused film, as an animation would.
fn bench_render(bencher: Bencher, threads: usize, scene: &Loaded) {
    let pool = pool(threads);
    let mut film = terrell::Film::new(WIDTH, HEIGHT);
    bencher.counter(ItemsCount::new(RAYS)).bench_local(|| {
        pool.install(|| terrell::render_into(&scene.world, &scene.shot, &mut film, &|_, _| {}))
    });
}

/// The renderer, observer at rest: ray generation, trace, film write (no shading).
#[divan::bench(consts = [1, 2], args = SCENE_NAMES, sample_count = 25, sample_size = 1)]
fn render_classical<const THREADS: usize>(bencher: Bencher, name: &str) {
    if let Some(pair) = scene(name) {
        bench_render(bencher, THREADS, &pair.rest);
    }
}

/// The renderer with the observer at β = 0.9: adds the f64 inverse aberration and D per ray.
#[divan::bench(consts = [1, 2], args = SCENE_NAMES, sample_count = 25, sample_size = 1)]
fn render_relativistic<const THREADS: usize>(bencher: Bencher, name: &str) {
    if let Some(pair) = scene(name) {
        bench_render(bencher, THREADS, &pair.moving);
    }
}

/// Ray generation alone (pixel sample, observer-frame direction, and for β > 0 the inverse
/// aberration with D), summed so that nothing is optimised away: the camera's own cost per ray.
#[divan::bench(args = ["classical", "relativistic"], sample_count = 25, sample_size = 1)]
fn camera_only(bencher: Bencher, which: &str) {
    let Some(pair) = scene("enclosed") else {
        return;
    };
    let s = if which == "classical" {
        &pair.rest
    } else {
        &pair.moving
    };
    let integrator_boost = (!s.shot.observer().is_identity()).then_some(s.shot.observer());
    bencher.counter(ItemsCount::new(RAYS)).bench_local(|| {
        let mut acc = 0.0f64;
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let sampler = PixelSampler::new(0, (y * WIDTH + x) as u64);
                let (jx, jy) = sampler.pixel(0);
                let d = s.shot.camera().direction(x as f64 + jx, y as f64 + jy);
                acc += match integrator_boost {
                    None => d.get().x,
                    Some(b) => {
                        let (w, doppler) = b.observer_to_world(d);
                        w.get().x + doppler
                    }
                };
            }
        }
        divan::black_box(acc)
    });
}

/// What each colour path costs per camera sample, shaded (sun shadow ray and one sky ray), on
/// the default scene at β = 0.6: RGB (aberration only), RGB with the D⁴ headlight, and the
/// spectral Doppler path with 32 wavelengths (D⁵ and the shift).
#[divan::bench(args = ["rgb", "headlight", "doppler-32"], sample_count = 25, sample_size = 1)]
fn colour_paths(bencher: Bencher, which: &str) {
    let mut s = Loaded::open("default").unwrap();
    let effects = terrell::shot::Effects {
        headlight: which != "rgb",
        doppler: which == "doppler-32",
        ..s.shot.effects()
    };
    s.shot
        .set_size(256, 144)
        .unwrap()
        .set_spp(1)
        .unwrap()
        .set_effects(effects);
    // The reference packet of 32, as in this bench's history (the default is 16).
    let settings = terrell::shot::RenderSettings {
        wavelengths: 32,
        ..*s.shot.settings()
    };
    s.shot.set_settings(settings).unwrap();
    let pool = pool(1);
    let mut film = terrell::Film::new(256, 144);
    bencher
        .counter(ItemsCount::new(256usize * 144))
        .bench_local(|| {
            pool.install(|| terrell::render_into(&s.world, &s.shot, &mut film, &|_, _| {}))
        });
}
