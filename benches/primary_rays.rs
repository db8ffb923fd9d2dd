//! Primary-ray throughput (rays per second, 1 and 2 threads) on the Stanford bunny (69,451
//! triangles; needs TERRELL_SHARED) and on a procedural scene of over a million triangles:
//!
//! - `obvhs_raw`: obvhs' CWBVH closest-hit traversal alone, on precomputed camera rays;
//! - `render_classical`: the whole renderer with shading off (ray generation, trace, film write);
//! - `render_relativistic`: the same with the observer at β = 0.9 (f64 inverse aberration and D
//!   per ray).
//!
//! Run with `cargo bench`; compare the three within one run (the machine is shared and noisy).

use divan::{Bencher, counter::ItemsCount};
use obvhs::ray::{Ray, RayHit};
use rayon::prelude::*;
use std::path::Path;
use std::sync::LazyLock;
use terrell::Scene;
use terrell::relativity::Boost;
use terrell::scene::Shading;

const WIDTH: u32 = 512;
const HEIGHT: u32 = 288;

fn main() {
    divan::main();
}

const MILLION: &str = r#"
    name = "million"
    [camera]
    position = [0.0, 30.0, 90.0]
    look_at = [0.0, 25.0, 0.0]
    fov_deg = 50.0
    [[ground]]
    [[sphere]]
    radius = 25.0
    segments = 512
    transform = { position = [0.0, 25.0, 0.0] }
    [[lattice_tower]]
    height = 120.0
    transform = { position = [-60.0, 0.0, -60.0] }
    [[twisted_tower]]
    height = 90.0
    transform = { position = [60.0, 0.0, -60.0] }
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
    rest: Scene,
    moving: Scene,
}

fn prepare(toml: &str) -> Option<Pair> {
    let load = |beta: Option<f64>| -> Option<Scene> {
        let mut s = Scene::from_toml(toml, "bench", "bench", Path::new("."))
            .map_err(|e| eprintln!("skipping a benchmark scene: {e}"))
            .ok()?;
        s.camera.width = WIDTH;
        s.camera.height = HEIGHT;
        s.settings.spp = 1;
        s.settings.shading = Shading::None;
        if let Some(beta) = beta {
            let forward = -s.camera.observer_from_camera.z_axis;
            s.observer = Boost::from_beta(forward, beta).ok()?;
        }
        Some(s)
    };
    let pair = Pair {
        rest: load(None)?,
        moving: load(Some(0.9))?,
    };
    eprintln!("{}: {} triangles", pair.rest.name, pair.rest.world.accel.len());
    Some(pair)
}

static BUNNY_SCENE: LazyLock<Option<Pair>> = LazyLock::new(|| prepare(BUNNY));
static MILLION_SCENE: LazyLock<Option<Pair>> = LazyLock::new(|| prepare(MILLION));

fn scene(name: &str) -> Option<&'static Pair> {
    match name {
        "bunny" => BUNNY_SCENE.as_ref(),
        _ => MILLION_SCENE.as_ref(),
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap()
}

/// Pixel-centre camera rays of the classical camera, precomputed.
fn camera_rays(s: &Scene) -> Vec<Ray> {
    let cam = &s.camera;
    let origin = cam.position.as_vec3a();
    (0..cam.height)
        .flat_map(|y| (0..cam.width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let d = cam.direction(x as f64 + 0.5, y as f64 + 0.5).get().as_vec3a();
            Ray::new(origin, d, 0.0, f32::INFINITY)
        })
        .collect()
}

const RAYS: usize = (WIDTH * HEIGHT) as usize;
const SCENE_NAMES: [&str; 2] = ["bunny", "million"];

/// obvhs alone: CWBVH closest hit with its Möller–Trumbore triangles, same rays, same bands.
#[divan::bench(consts = [1, 2], args = SCENE_NAMES, sample_count = 10, sample_size = 1)]
fn obvhs_raw<const THREADS: usize>(bencher: Bencher, name: &str) {
    let Some(pair) = scene(name) else { return };
    let rays_in = camera_rays(&pair.rest);
    let (bvh, tris) = pair.rest.world.accel.raw_parts();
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

/// The renderer, observer at rest: ray generation, trace, film write (no shading).
#[divan::bench(consts = [1, 2], args = SCENE_NAMES, sample_count = 10, sample_size = 1)]
fn render_classical<const THREADS: usize>(bencher: Bencher, name: &str) {
    let Some(pair) = scene(name) else { return };
    let pool = pool(THREADS);
    bencher
        .counter(ItemsCount::new(RAYS))
        .bench_local(|| pool.install(|| terrell::render(&pair.rest, &|_, _| {}).unwrap()));
}

/// The renderer with the observer at β = 0.9: adds the f64 inverse aberration and D per ray.
#[divan::bench(consts = [1, 2], args = SCENE_NAMES, sample_count = 10, sample_size = 1)]
fn render_relativistic<const THREADS: usize>(bencher: Bencher, name: &str) {
    let Some(pair) = scene(name) else { return };
    let pool = pool(THREADS);
    bencher
        .counter(ItemsCount::new(RAYS))
        .bench_local(|| pool.install(|| terrell::render(&pair.moving, &|_, _| {}).unwrap()));
}
