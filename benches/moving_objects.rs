//! What moving objects cost: camera rays per second (1 thread) on a field of N spheres
//! (1, 10, 100, 400; 2 048 triangles each) in front of a ground plane, either all static
//! (`static_field`) or each in its own motion, a different velocity per sphere up to 0.95c
//! (`moving_field`). Shading off isolates visibility (spacetime trace: top-level structure over
//! the retarded images, rest-frame transform, rest-frame BVH); `moving_field_shaded` adds sun
//! shadow rays, which are null rays through every moving occluder.
//!
//! Run with `cargo bench --bench moving_objects`; compare the numbers within one run.

#[path = "scenes.rs"]
mod scenes;

use divan::Bencher;
use terrell::Loaded;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

fn main() {
    divan::main();
}

/// N spheres on a grid in front of the camera, each moving (if `moving`) in its own direction
/// at its own speed, timed to be seen near their grid positions.
fn field(n: usize, moving: bool, shading: &str) -> Loaded {
    let mut toml = format!(
        "speed_of_light = 1.0\n[camera]\nposition = [0, 5, 30]\nlook_at = [0, 5, 0]\n\
         width = {WIDTH}\nheight = {HEIGHT}\nfov_deg = 70\n\
         [render]\nspp = 1\nsky_samples = 0\nshading = \"{shading}\"\n\
         [[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [2, 2, 2]\n[[ground]]\n"
    );
    let side = (n as f64).sqrt().ceil() as usize;
    for k in 0..n {
        let (i, j) = (k % side, k / side);
        let x = -20.0 + 40.0 * (i as f64 + 0.5) / side as f64;
        let y = 1.0 + 12.0 * (j as f64 + 0.5) / side as f64;
        let r = 12.0 / side as f64 * 0.4;
        toml += &format!(
            "[[sphere]]\nradius = {r}\nsegments = 32\ntransform = {{ position = [{x}, {y}, 0] }}\n"
        );
        if moving {
            let a = k as f64 * 2.399963; // golden angle: a different direction each
            let beta = 0.1 + 0.85 * (k as f64 * 0.618034).fract();
            let dist = ((x * x) + (y - 5.0) * (y - 5.0) + 900.0f64).sqrt();
            toml += &format!(
                "motion = {{ beta = {beta}, direction = [{}, {}, {}], start = {} }}\n",
                a.cos(),
                0.3 * (a * 0.7).sin(),
                a.sin(),
                -dist
            );
        }
    }
    Loaded::from_toml(&toml, "bench.toml", "field", std::path::Path::new(".")).unwrap()
}

fn bench(bencher: Bencher, scene: &Loaded) {
    scenes::bench_render(bencher, scene);
}

const COUNTS: [usize; 4] = [1, 10, 100, 400];

#[divan::bench(args = COUNTS, sample_count = 10, sample_size = 1)]
fn static_field(bencher: Bencher, n: usize) {
    bench(bencher, &field(n, false, "none"));
}

#[divan::bench(args = COUNTS, sample_count = 10, sample_size = 1)]
fn moving_field(bencher: Bencher, n: usize) {
    bench(bencher, &field(n, true, "none"));
}

#[divan::bench(args = COUNTS, sample_count = 10, sample_size = 1)]
fn static_field_shaded(bencher: Bencher, n: usize) {
    bench(bencher, &field(n, false, "direct"));
}

#[divan::bench(args = COUNTS, sample_count = 10, sample_size = 1)]
fn moving_field_shaded(bencher: Bencher, n: usize) {
    bench(bencher, &field(n, true, "direct"));
}
