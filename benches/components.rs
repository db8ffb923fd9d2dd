//! The renderer's parts, one at a time (1 thread unless said): the exact aberration (ns per
//! ray), spectral evaluation (ns per wavelength), CWBVH closest-hit and any-hit throughput
//! on coherent (camera) and incoherent (random) rays, the cube-map lookup (ns per pixel), and
//! BVH build time per million triangles.
//!
//! `cargo bench --bench components` (the bunny needs TERRELL_SHARED); compare numbers within
//! one run.

#[path = "scenes.rs"]
mod scenes;
use divan::{Bencher, black_box, counter::ItemsCount};
use glam::{DVec3, Vec3, Vec3A};
use obvhs::ray::Ray;
use std::sync::LazyLock;
use terrell::Loaded;
use terrell::relativity::{Boost, ObserverDir};
use terrell::techniques::{Cubemap, Filter};

fn main() {
    divan::main();
}

/// Deterministic unit vectors.
fn directions(n: usize) -> Vec<DVec3> {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            loop {
                let v = DVec3::new(next(), next(), next()) * 2.0 - 1.0;
                if (1e-3..1.0).contains(&v.length_squared()) {
                    break v.normalize();
                }
            }
        })
        .collect()
}

const N: usize = 1 << 16;

#[divan::bench]
fn aberration_per_ray(bencher: Bencher) {
    let dirs: Vec<ObserverDir> = directions(N)
        .into_iter()
        .map(ObserverDir::new_unchecked)
        .collect();
    let b = Boost::from_beta(DVec3::new(0.3, 0.4, -0.866).normalize(), 0.9).unwrap();
    bencher.counter(ItemsCount::new(N)).bench_local(|| {
        let mut sum = 0.0;
        for &d in &dirs {
            let (w, dop) = b.observer_to_world(d);
            sum += w.get().x + dop;
        }
        black_box(sum)
    });
}

#[divan::bench]
fn spectral_reflectance_per_wavelength(bencher: Bencher) {
    use terrell::spectrum::upsample::Reflectance;
    let r = Reflectance::from_rgb(Vec3::new(0.8, 0.3, 0.1));
    let lambdas: Vec<f32> = (0..N)
        .map(|i| 360.0 + 470.0 * (i as f32 / N as f32))
        .collect();
    bencher.counter(ItemsCount::new(N)).bench_local(|| {
        let mut sum = 0.0;
        for &l in &lambdas {
            sum += r.eval(l);
        }
        black_box(sum)
    });
}

use scenes::MILLION;

static MILLION_SCENE: LazyLock<Loaded> = LazyLock::new(|| {
    Loaded::from_toml(MILLION, "million", "million", std::path::Path::new(".")).unwrap()
});

/// Camera rays (coherent) and rays from random points inside the million-triangle sphere
/// toward random directions (incoherent; every one hits the sphere).
fn rays(s: &Loaded, coherent: bool) -> Vec<Ray> {
    let cam = &s.shot.camera();
    let origin = cam.position.as_vec3a();
    if coherent {
        let (w, h) = (256u32, 256u32);
        let mut c = (*cam).clone();
        c.width = w;
        c.height = h;
        let r = c.rays();
        (0..w * h)
            .map(|i| {
                let d = r
                    .direction((i % w) as f64 + 0.5, (i / w) as f64 + 0.5)
                    .get();
                Ray::new(origin, d.as_vec3a(), 0.0, f32::INFINITY)
            })
            .collect()
    } else {
        let dirs = directions(N);
        dirs.iter()
            .zip(directions(N).iter().rev())
            .map(|(d, o)| {
                let from = Vec3A::new(0.0, 25.0, 0.0) + o.as_vec3a() * 20.0;
                Ray::new(from, d.as_vec3a(), 0.0, f32::INFINITY)
            })
            .collect()
    }
}

/// The four ray sets: coherent or not, terrell's traversal or obvhs' own on the same BVH.
const RAY_SETS: [&str; 4] = [
    "coherent",
    "incoherent",
    "coherent, obvhs",
    "incoherent, obvhs",
];

#[divan::bench(args = RAY_SETS)]
fn closest_hit_million(bencher: Bencher, kind: &str) {
    let s = &*MILLION_SCENE;
    let accel = &s.world.geometry.accel;
    let rs = rays(s, kind.starts_with("coherent"));
    let obvhs = kind.ends_with("obvhs");
    bencher.counter(ItemsCount::new(rs.len())).bench_local(|| {
        let mut hits = 0u32;
        for r in &rs {
            let hit = if obvhs {
                accel.closest_hit_portable(*r)
            } else {
                accel.closest_hit(*r)
            };
            hits += hit.is_some() as u32;
        }
        black_box(hits)
    });
}

#[divan::bench(args = RAY_SETS)]
fn any_hit_million(bencher: Bencher, kind: &str) {
    let s = &*MILLION_SCENE;
    let accel = &s.world.geometry.accel;
    let rs = rays(s, kind.starts_with("coherent"));
    let obvhs = kind.ends_with("obvhs");
    bencher.counter(ItemsCount::new(rs.len())).bench_local(|| {
        let mut hits = 0u32;
        for r in &rs {
            hits += if obvhs {
                accel.occluded_portable(*r)
            } else {
                accel.occluded(*r)
            } as u32;
        }
        black_box(hits)
    });
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn bvh_build_per_million_triangles(bencher: Bencher) {
    let s = &*MILLION_SCENE;
    let input = s.world.geometry.accel.triangles();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    bencher
        .counter(ItemsCount::new(input.len()))
        .bench_local(|| pool.install(|| black_box(terrell::accel::Accel::build(&input).len())));
}

#[divan::bench(args = ["nearest", "bilinear"], sample_count = 10, sample_size = 1)]
fn cubemap_lookup_per_pixel(bencher: Bencher, filter: &str) {
    let mut s = Loaded::open("default").unwrap();
    s.shot.set_size(512, 288).unwrap().set_spp(1).unwrap();
    let cube = Cubemap::render(&s.world, &s.shot, 256, 1, false).unwrap();
    let f = if filter == "nearest" {
        Filter::Nearest
    } else {
        Filter::Bilinear
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    bencher
        .counter(ItemsCount::new(512usize * 288))
        .bench_local(|| {
            pool.install(|| black_box(cube.image(&s.world, &s.shot, f, None).color.len()))
        });
}
