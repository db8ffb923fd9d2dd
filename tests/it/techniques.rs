//! The emulated real-time techniques against the ground truth: equal at rest (up to
//! resampling), converging as their parameter grows, exact for a constant environment; the
//! thesis's eq. 2.3/2.4 as printed agree with the stable forms in their valid range.

use crate::common;

use terrell::drivers::metrics;
use terrell::output::tonemap::Display;
use terrell::techniques::{CubeMovers, EdgeLimit, Filter, MoverMorph, Technique};
use terrell::techniques::{cubemap, vertex_morph};

/// A small, converged version of the thesis's world (no sky-light noise).
fn world(beta: f64) -> terrell::Loaded {
    common::scene(&format!(
        "[camera]\nposition = [0, 3, 12]\nlook_at = [0, 2, 0]\nwidth = 160\nheight = 90\n\
         [observer]\nbeta = {beta}\n\
         [render]\nspp = 2\nsky_samples = 0\n\
         [sky.gradient]\nzenith = [0.2, 0.3, 0.8]\nhorizon = [0.8, 0.8, 0.9]\nground = [0.3, 0.3, 0.3]\n\
         [[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [2, 2, 2]\n\
         [[ground]]\nsize = 400\nmaterial = {{ albedo = [0.8, 0.8, 0.8], pattern = {{ checker = {{ size = 2, albedo = [0.1, 0.1, 0.1] }} }} }}\n\
         [[lattice_tower]]\nheight = 8\ntransform = {{ position = [-3, 0, -4] }}\n\
         [[hollow_cube]]\nsize = 4\ntransform = {{ position = [3, 0, 0] }}\n"
    ))
}

fn measure(scene: &terrell::Loaded, t: Technique) -> metrics::Metrics {
    let reference = Technique::GROUND_TRUTH
        .render(&scene.world, &scene.shot)
        .unwrap();
    let test = t.render(&scene.world, &scene.shot).unwrap();
    let d = Display::default();
    let (a, b) = (
        terrell::output::to_srgb8(&reference, &d),
        terrell::output::to_srgb8(&test, &d),
    );
    metrics::compare(&reference, &a, &test, &b).0
}

fn cube(size: u32, filter: Filter) -> Technique {
    Technique::Cubemap(cubemap::Params {
        size,
        filter,
        spp: None,
        movers: CubeMovers::default(),
    })
}

#[test]
fn at_rest_the_vertex_morph_is_the_ground_truth() {
    let s = world(0.0);
    let m = measure(
        &s,
        Technique::VertexMorph(vertex_morph::Params {
            max_edge: None,
            movers: MoverMorph::LightCone,
        }),
    );
    assert!(m.object_mismatch < 1e-3, "{m:?}");
    assert!(m.psnr_db > 45.0 && m.flip < 2e-3, "{m:?}");
}

#[test]
fn at_rest_the_cubemap_differs_only_by_resampling() {
    let s = world(0.0);
    let coarse = measure(&s, cube(128, Filter::Bilinear));
    let fine = measure(&s, cube(1024, Filter::Bilinear));
    assert!(fine.flip < coarse.flip, "{coarse:?} vs {fine:?}");
    // Without mipmaps the 1024² faces are minified (11 texels per degree into 1.5 pixels per
    // degree) and alias on the checker: what is left is that resampling error.
    assert!(
        fine.psnr_db > 25.0 && fine.object_mismatch < 0.01,
        "{fine:?}"
    );
}

#[test]
fn the_cubemap_error_falls_as_its_faces_grow() {
    let s = world(0.9);
    let errors: Vec<f64> = [64, 256, 1024]
        .into_iter()
        .map(|n| measure(&s, cube(n, Filter::Bilinear)).flip)
        .collect();
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    // Mipmapped (trilinear) sampling converges too.
    let tri = [64, 1024].map(|n| measure(&s, cube(n, Filter::Trilinear)).flip);
    assert!(tri[1] < tri[0], "{tri:?}");
    // Nearest sampling converges too. (FLIP does not prefer bilinear: at 64² it scores the
    // blur of magnified texels above nearest's blockiness, 0.054 vs 0.049.)
    let nearest = [64, 1024].map(|n| measure(&s, cube(n, Filter::Nearest)).flip);
    assert!(nearest[1] < nearest[0], "{nearest:?}");
}

#[test]
fn a_constant_environment_is_exact_in_the_cubemap() {
    let s = common::scene(
        "[camera]\nposition = [0, 0, 0]\nwidth = 64\nheight = 48\n\
         [observer]\nbeta = 0.9\n[render]\nspp = 1\n\
         [sky.uniform]\nradiance = [0.3, 0.5, 0.7]\n",
    );
    for filter in [Filter::Nearest, Filter::Bilinear, Filter::Trilinear] {
        let truth = Technique::GROUND_TRUTH.render(&s.world, &s.shot).unwrap();
        let cube = cube(16, filter).render(&s.world, &s.shot).unwrap();
        for (a, b) in truth.color.iter().zip(&cube.color) {
            assert!((*a - *b).abs().max_element() < 1e-6, "{a} vs {b}");
        }
    }
}

#[test]
fn the_vertex_morph_error_falls_as_tessellation_grows() {
    let s = world(0.9);
    let errors: Vec<f64> = [None, Some(16.0), Some(4.0), Some(1.0)]
        .into_iter()
        .map(|deg| {
            measure(
                &s,
                Technique::VertexMorph(vertex_morph::Params {
                    max_edge: deg.map(EdgeLimit::Degrees),
                    movers: MoverMorph::LightCone,
                }),
            )
            .flip
        })
        .collect();
    for w in errors.windows(2) {
        assert!(w[1] < w[0], "{errors:?}");
    }
    // World-unit tessellation converges too.
    let coarse = measure(
        &s,
        Technique::VertexMorph(vertex_morph::Params {
            max_edge: Some(EdgeLimit::World(20.0)),
            movers: MoverMorph::LightCone,
        }),
    );
    let fine = measure(
        &s,
        Technique::VertexMorph(vertex_morph::Params {
            max_edge: Some(EdgeLimit::World(2.0)),
            movers: MoverMorph::LightCone,
        }),
    );
    assert!(fine.flip < coarse.flip, "{coarse:?} vs {fine:?}");
}

#[test]
fn techniques_parse_and_refuse_nonsense() {
    assert_eq!(
        Technique::parse("ground-truth"),
        Ok(Technique::GROUND_TRUTH)
    );
    assert_eq!(
        Technique::parse("vertex-morph:2deg"),
        Ok(Technique::VertexMorph(vertex_morph::Params {
            max_edge: Some(EdgeLimit::Degrees(2.0)),
            movers: MoverMorph::LightCone,
        }))
    );
    assert_eq!(
        Technique::parse("cubemap:512:nearest"),
        Ok(cube(512, Filter::Nearest))
    );
    assert_eq!(
        Technique::parse("cubemap:64:trilinear"),
        Ok(cube(64, Filter::Trilinear))
    );
    for bad in [
        "cubemap:0",
        "cubemap:64:anisotropic",
        "vertex-morph:-1",
        "raster",
        "cubemap:1:2:3",
    ] {
        assert!(Technique::parse(bad).is_err(), "{bad}");
    }
}

/// Thesis eq. 2.3 and 2.4 as printed agree with the stable vector forms (docs/physics.md §1.3) in
/// their valid range, and fail where docs/physics.md §1.5 says they do.
#[test]
fn thesis_equations_agree_with_the_stable_forms_where_valid() {
    use glam::DVec3;
    use terrell::relativity::{Boost, ObserverDir, WorldDir};
    use terrell::techniques::thesis;
    for beta in [0.1, 0.5, 0.9, 0.99, 0.999] {
        let b = Boost::from_beta(DVec3::Z, beta).unwrap();
        for i in 1..180 {
            let theta = (i as f64).to_radians();
            let d = DVec3::new(theta.sin(), 0.0, theta.cos());
            let (obs, _) = b.world_to_observer(WorldDir::new(d).unwrap());
            let stable = obs.get().x.atan2(obs.get().z);
            assert!(
                (thesis::eq_2_3(theta, beta) - stable).abs() < 1e-12,
                "β {beta} θ {theta}"
            );
            let (world, _) = b.observer_to_world(ObserverDir::new(d).unwrap());
            let stable = world.get().x.atan2(world.get().z);
            assert!(
                (thesis::eq_2_4(theta, beta) - stable).abs() < 1e-9,
                "β {beta} θ′ {theta}"
            );
        }
    }
    // Near c, k from β loses accuracy: at β = 1 − 1e-12 the angle of a vertex at 90° is off by
    // far more than the stable form's error.
    let delta = 1e-12;
    let b = Boost::from_one_minus_beta(DVec3::Z, delta).unwrap();
    let (obs, _) = b.world_to_observer(WorldDir::new(DVec3::X).unwrap());
    let stable = obs.get().x.atan2(obs.get().z);
    let printed = thesis::eq_2_3(std::f64::consts::FRAC_PI_2, 1.0 - delta);
    assert!(((printed - stable) / stable).abs() > 1e-6);
    // In f32 at θ = fl32(π) the vertex flips to −π (docs/physics.md §1.5).
    assert!(thesis::eq_2_3_f32(std::f32::consts::PI, 0.9) < 0.0);
}

/// Moving objects under the vertex morph: the per-vertex light-cone solve matches the ground
/// truth; the thesis's relative-velocity morph does too when camera and object move along one
/// line (there it is exact), and misses the Wigner rotation when they do not.
#[test]
fn moving_objects_in_the_vertex_morph() {
    let scene = |observer: &str| {
        common::scene(&format!(
            "speed_of_light = 1.0\n[camera]\nposition = [0, 1.5, 0]\nlook_at = [0, 1.5, -14]\n\
             width = 160\nheight = 120\nfov_deg = 50\n{observer}\
             [render]\nspp = 2\nsky_samples = 0\n\
             [sky.uniform]\nradiance = [0.5, 0.6, 0.8]\n\
             [[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [2, 2, 2]\n\
             [[sphere]]\nradius = 1.5\ntransform = {{ position = [-2, 1.5, -14] }}\n\
             motion = {{ beta = 0.9, direction = [1, 0, 0], start = -14.1 }}\n\
             [[cuboid]]\nsize = [2, 2, 2]\ntransform = {{ position = [2.5, 1.5, -14] }}\n\
             motion = {{ beta = 0.9, direction = [1, 0, 0], start = -14.2 }}\n"
        ))
    };
    let morph = |movers| {
        Technique::VertexMorph(vertex_morph::Params {
            max_edge: Some(EdgeLimit::Degrees(1.0)),
            movers,
        })
    };
    let at_rest = scene("");
    let exact = measure(&at_rest, morph(MoverMorph::LightCone));
    let thesis = measure(&at_rest, morph(MoverMorph::Thesis));
    assert!(
        exact.object_mismatch < 3e-3 && exact.edge_displacement_px < 0.3,
        "{exact:?}"
    );
    assert!(
        (thesis.object_mismatch - exact.object_mismatch).abs() < 1e-3,
        "{thesis:?}"
    );
    let crossing = scene("[observer]\nbeta = 0.6\ndirection = [0, 0, -1]\n");
    let exact = measure(&crossing, morph(MoverMorph::LightCone));
    let thesis = measure(&crossing, morph(MoverMorph::Thesis));
    assert!(exact.object_mismatch < 3e-3, "{exact:?}");
    assert!(
        thesis.object_mismatch > 10.0 * exact.object_mismatch.max(1e-3),
        "thesis {thesis:?} vs exact {exact:?}"
    );
}
