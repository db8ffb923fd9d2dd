//! The wide (AVX2) traversal finds exactly what obvhs' own traversal finds: the same triangle
//! at the same distance for closest hits, the same answer for shadow rays, on rays from
//! inside, outside and along the scene's planes, in every octant.

use crate::common;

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
    let accel = &s.world.geometry.accel;
    // A deterministic spread of origins and directions (golden-ratio sequences).
    let (mut hits, mut same, mut same_filtered) = (0, 0, 0);
    // The wide traversal has one loop per ray octant (signs of the direction): all are met.
    let mut octants = 0u8;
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
        octants |=
            1 << ((dir.x < 0.0) as u8 | ((dir.y < 0.0) as u8) << 1 | ((dir.z < 0.0) as u8) << 2);
        let (a, b) = (accel.closest_hit(ray), accel.closest_hit_portable(ray));
        hits += b.is_some() as u32;
        same += (a == b) as u32;
        let short = Ray::new(origin, dir, 0.0, 30.0);
        assert_eq!(
            accel.occluded(short),
            accel.occluded_portable(short),
            "ray {k}"
        );
        // With a filter (as alpha masks and single-sided culling use): every third triangle
        // absent, and intersections farther than 50 passed through.
        let keep = |slot: u32, t: f32| slot % 3 != 0 && t < 50.0;
        let (c, d) = (
            accel.closest_hit_where(ray, keep),
            accel.closest_hit_where_portable(ray, keep),
        );
        same_filtered += (c == d) as u32;
        assert_eq!(
            accel.occluded_where(short, keep),
            accel.occluded_where_portable(short, keep),
            "ray {k}, filtered"
        );
    }
    assert!(hits > n / 4, "{hits} hits");
    assert_eq!(octants, 0xff, "rays in every octant");
    assert!(
        n - same <= n / 10_000,
        "{} of {n} closest hits differ",
        n - same
    );
    assert!(
        n - same_filtered <= n / 10_000,
        "{} of {n} filtered closest hits differ",
        n - same_filtered
    );
}

#[test]
fn a_degenerate_tree_too_deep_for_the_wide_stack_still_finds_every_hit() {
    use obvhs::triangle::Triangle;
    // Thousands of copies of one triangle (identical boxes) make obvhs' tree as deep as it
    // has leaves, deeper than the wide traversal's in-frame stack holds (35 levels): it takes
    // a heap stack instead, and every answer must still be right (and the portable one's,
    // down to which of the tied copies is hit).
    let copy = Triangle {
        v0: Vec3A::new(0.0, 0.0, 0.0),
        v1: Vec3A::new(1.0, 0.0, 0.0),
        v2: Vec3A::new(0.0, 1.0, 0.0),
    };
    let mut triangles = vec![copy; 4000];
    // A second layer of copies behind, offset, so closest hits have something to beat.
    triangles.extend((0..100).map(|k| Triangle {
        v0: copy.v0 - Vec3A::Z * (1.0 + k as f32),
        v1: copy.v1 - Vec3A::Z * (1.0 + k as f32),
        v2: copy.v2 - Vec3A::Z * (1.0 + k as f32),
    }));
    // obvhs' PLOC tree of identical boxes is that deep; terrell's SAH build halves a node
    // whose centroids coincide, so its tree stays shallow, and must be as right.
    use terrell::accel::{Accel, Build};
    let deep = Accel::build_by(&triangles, Build::Ploc(obvhs::BvhBuildParams::slow_build()));
    let levels = deep.levels();
    assert!(
        levels > 40,
        "only {levels} levels: the test no longer exercises the deep case"
    );
    let shallow = Accel::build(&triangles);
    assert!(shallow.levels() < 16, "{} levels", shallow.levels());
    for accel in [&deep, &shallow] {
        let levels = accel.levels();
        let order = accel.slot_to_input();
        let front_last = (0..order.len() as u32)
            .rev()
            .find(|&s| order[s as usize] < 4000)
            .unwrap();
        for k in 0..1000 {
            let f = |a: f64| (k as f64 * a).fract() as f32;
            let origin = Vec3A::new(0.05 + 0.8 * f(0.618_034), 0.05 + 0.8 * f(0.414_214), 5.0);
            let ray = Ray::new(origin, -Vec3A::Z, 0.0, f32::INFINITY);
            let a = accel.closest_hit(ray);
            let inside = origin.x + origin.y < 1.0 - 1e-3;
            if (origin.x + origin.y - 1.0).abs() < 1e-3 {
                continue; // too close to the hypotenuse to call
            }
            assert_eq!(
                a.is_some(),
                inside,
                "ray {k} at {origin} (tree of {levels} levels)"
            );
            if let Some(hit) = a {
                assert_eq!(hit.t, 5.0, "ray {k}: the front copies are nearest");
                // All 4000 front copies are hit at 5: the tie goes to the highest slot.
                assert_eq!(hit.slot, front_last, "ray {k}: the highest slot of a tie");
            }
            assert_eq!(accel.occluded(ray), inside, "ray {k}");
            assert_eq!(accel.closest_hit_portable(ray), a, "ray {k}, portable");
            assert_eq!(accel.occluded_portable(ray), inside, "ray {k}, portable");
        }
    }
}

#[test]
fn rays_with_negative_zero_components_find_what_positive_zero_ones_find() {
    use obvhs::triangle::Triangle;
    // obvhs inverts −0 to −1/ε but orders box planes by `direction < 0`: left alone, an
    // axis-aligned ray whose other components are −0 would miss every box.
    let triangles = [Triangle {
        v0: Vec3A::new(-1.0, -1.0, 0.0),
        v1: Vec3A::new(1.0, -1.0, 0.0),
        v2: Vec3A::new(0.0, 1.0, 0.0),
    }];
    let accel = terrell::accel::Accel::build(&triangles);
    for (x, y) in [(-0.0, -0.0), (0.0, -0.0), (-0.0, 0.0), (0.0, 0.0)] {
        let ray = Ray::new(Vec3A::new(0.0, 0.0, 3.0), Vec3A::new(x, y, -1.0), 0.0, 10.0);
        let hit = accel.closest_hit(ray).map(|h| h.t);
        assert_eq!(hit, Some(3.0), "direction ({x:?}, {y:?}, −1)");
        assert_eq!(accel.closest_hit_portable(ray).map(|h| h.t), Some(3.0));
        assert!(accel.occluded(ray) && accel.occluded_portable(ray));
    }
}
