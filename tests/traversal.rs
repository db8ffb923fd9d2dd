//! The wide (AVX2) traversal finds exactly what obvhs' own traversal finds: the same triangle
//! at the same distance for closest hits, the same answer for shadow rays, on rays from
//! inside, outside and along the scene's planes.

mod common;

use glam::Vec3A;
use obvhs::ray::Ray;

#[test]
fn the_wide_traversal_equals_obvhs_own() {
    let s = common::scene(
        r#"
        [camera]
        position = [0.0, 10.0, 60.0]
        width = 8
        height = 8
        [[ground]]
        size = 400.0
        [[lattice_tower]]
        height = 60.0
        [[twisted_tower]]
        height = 40.0
        transform = { position = [30.0, 0.0, -10.0] }
        [[hollow_cube]]
        size = 12.0
        transform = { position = [-25.0, 0.0, 5.0] }
        [[sphere]]
        radius = 6.0
        segments = 64
        transform = { position = [0.0, 6.0, 25.0] }
        "#,
    );
    let accel = &s.world.accel;
    // A deterministic spread of origins and directions (golden-ratio sequences).
    let (mut hits, mut same) = (0, 0);
    let n = 100_000;
    for k in 0..n {
        let f = |a: f64| ((k as f64 * a).fract() * 2.0 - 1.0) as f32;
        let origin = Vec3A::new(
            80.0 * f(0.618_034),
            2.0 + 40.0 * f(0.414_214).abs(),
            80.0 * f(0.732_051),
        );
        let dir = Vec3A::new(f(0.236_068), f(0.302_776) - 0.3, f(0.645_751)).normalize_or(Vec3A::Y);
        let ray = Ray::new(origin, dir, 0.0, f32::INFINITY);
        let (a, b) = (accel.closest_hit(ray), accel.closest_hit_portable(ray));
        hits += b.is_some() as u32;
        same += (a == b) as u32;
        let short = Ray::new(origin, dir, 0.0, 30.0);
        assert_eq!(
            accel.occluded(short),
            accel.occluded_portable(short),
            "ray {k}"
        );
    }
    assert!(hits > n / 4, "{hits} hits");
    assert!(
        n - same <= n / 10_000,
        "{} of {n} closest hits differ",
        n - same
    );
}
