//! The fair comparison (`terrell compare`): combinations of a technique's parts, each part's
//! error zero where it must be, the noise floor falling as 1/√spp, specifications refused
//! before anything renders.

use crate::common;
use terrell::techniques::{BrightnessLaw, ColourModel, Combination, Technique, morphed_movers};

/// A lit scene at `beta`: a checkered ground, a tower, a gradient sky, no sky-light noise.
fn lit(beta: f64, effects: &str) -> terrell::Loaded {
    common::scene(&format!(
        "[camera]\nposition = [0, 3, 12]\nlook_at = [0, 2, 0]\nwidth = 64\nheight = 36\n\
         [observer]\nbeta = {beta}\n[effects]\n{effects}\n\
         [render]\nspp = 2\nsky_samples = 0\n\
         [sky.gradient]\nzenith = [0.2, 0.3, 0.8]\nhorizon = [0.8, 0.8, 0.9]\nground = [0.3, 0.3, 0.3]\n\
         [[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [2, 2, 2]\n\
         [[ground]]\nsize = 400\nmaterial = {{ albedo = [0.8, 0.8, 0.8], pattern = {{ checker = {{ size = 2, albedo = [0.1, 0.1, 0.1] }} }} }}\n\
         [[lattice_tower]]\nheight = 8\ntransform = {{ position = [-3, 0, -4] }}\n"
    ))
}

fn with(technique: Technique, colour: ColourModel, brightness: BrightnessLaw) -> Combination {
    Combination {
        technique,
        colour: Some(colour),
        brightness: Some(brightness),
    }
}

const COLOURS: [ColourModel; 3] = [
    ColourModel::Spectral,
    ColourModel::ThreeLine,
    ColourModel::NoDoppler,
];
const LAWS: [BrightnessLaw; 3] = [
    BrightnessLaw::RadianceLaw,
    BrightnessLaw::Eq26,
    BrightnessLaw::NoHeadlight,
];

/// At rest D = 1 everywhere: every colour model and brightness law leaves the image the
/// classical one, bit for bit.
#[test]
fn at_rest_every_colour_model_and_brightness_law_is_the_classical_image() {
    let s = lit(0.0, "doppler = false\nheadlight = false");
    let classical = Combination::GROUND_TRUTH.render(&s.world, &s.shot).unwrap();
    for c in COLOURS {
        for b in LAWS {
            let film = with(Technique::GROUND_TRUTH, c, b)
                .render(&s.world, &s.shot)
                .unwrap();
            assert!(film.color == classical.color, "{c:?} {b:?}");
        }
    }
}

/// Under a constant sky the cube map holds the exact radiance in every texel: with the exact
/// colour model (the looked-up colour upsampled and shifted, as the ground truth shifts an
/// RGB sky) and the radiance law it is the ground truth, to float rounding.
#[test]
fn a_constant_sky_makes_the_cube_map_exact_in_colour_and_brightness() {
    let s = common::scene(
        "[camera]\nposition = [0, 0, 0]\nwidth = 48\nheight = 27\n\
         [observer]\nbeta = 0.6\n[effects]\ndoppler = true\nheadlight = true\n\
         [render]\nspp = 2\n[sky.uniform]\nradiance = [0.6, 0.4, 0.2]\n",
    );
    let exact = Combination::GROUND_TRUTH.render(&s.world, &s.shot).unwrap();
    let cube = Combination::parse("cubemap:16:nearest+spectral+radiance-law")
        .unwrap()
        .render(&s.world, &s.shot)
        .unwrap();
    for (a, b) in cube.color.iter().zip(&exact.color) {
        let scale = b.length().max(1e-30);
        assert!((*a - *b).length() / scale < 1e-5, "{a} vs {b}");
    }
    // On exact geometry the cube's colour model (the upsampled RGB, shifted) is the ground
    // truth for an RGB-described sky too.
    let of_rgb = Combination::parse("ground-truth+spectral-of-rgb")
        .unwrap()
        .render(&s.world, &s.shot)
        .unwrap();
    for (a, b) in of_rgb.color.iter().zip(&exact.color) {
        assert!(
            (*a - *b).length() / b.length().max(1e-30) < 1e-5,
            "{a} vs {b}"
        );
    }
    // And the shortcut is not: the three-line colour differs from the spectral one.
    let shortcut = Combination::parse("cubemap:16:nearest+three-line")
        .unwrap()
        .render(&s.world, &s.shot)
        .unwrap();
    let (e, _) = terrell::drivers::metrics::linear_error(&exact, &shortcut);
    assert!(e > 0.05, "three-line vs spectral: {e}");
}

/// The noise floor (the ground truth at the techniques' samples against the reference) falls
/// as 1/√spp or faster: 4× the samples, at most half the error.
#[test]
fn the_noise_floor_falls_as_one_over_root_spp() {
    let s = common::scene(
        "[camera]\nposition = [0, 3, 12]\nlook_at = [0, 2, 0]\nwidth = 64\nheight = 36\n\
         [render]\nspp = 2\nsky_samples = 4\n\
         [sky.gradient]\nzenith = [0.2, 0.3, 0.8]\nhorizon = [0.8, 0.8, 0.9]\nground = [0.3, 0.3, 0.3]\n\
         [[ground]]\nsize = 400\nmaterial = { albedo = [0.8, 0.8, 0.8], pattern = { checker = { size = 2, albedo = [0.1, 0.1, 0.1] } } }\n\
         [[lattice_tower]]\nheight = 8\ntransform = { position = [-3, 0, -4] }\n",
    );
    let dir = crate::common::tempdir::tempdir().unwrap();
    let floor = |spp: u32| {
        let mut shot = s.shot.clone();
        shot.set_spp(spp).unwrap();
        let r = terrell::drivers::compare::compare(&s.world, &shot, &[], 1024, dir.path(), &|_| {})
            .unwrap();
        assert!(
            r.reference_converged,
            "reference noise {}",
            r.reference_noise
        );
        // The reference is timed once; the floor's runs repeat until their median settles,
        // and the CSV states the spread.
        use terrell::drivers::timing::{MAX_RUNS, MIN_RUNS};
        assert_eq!(r.entries[0].timing.runs, 1);
        let t = r.entries[1].timing;
        assert!((MIN_RUNS..=MAX_RUNS).contains(&(t.runs as usize)), "{t:?}");
        assert!(
            t.seconds_min <= t.seconds && t.seconds <= t.seconds_max,
            "{t:?}"
        );
        let csv = std::fs::read_to_string(dir.path().join("metrics.csv")).unwrap();
        assert!(
            csv.starts_with("label,spp,seconds,seconds_min,seconds_max,runs,"),
            "{csv}"
        );
        let m = r.entries[1].metrics.unwrap();
        (m.linear_rel_mae, m.linear_rel_rms)
    };
    let (f4, f16) = (floor(4), floor(16));
    // Independent samples would halve it (up to scatter); terrell's low-discrepancy sampler
    // may do better on smooth parts of the image, but never better than 1/spp.
    for (a, b) in [(f4.0, f16.0), (f4.1, f16.1)] {
        let ratio = a / b;
        assert!(
            (1.7..4.0).contains(&ratio),
            "floor at 4 spp {a}, at 16 spp {b}: ratio {ratio}"
        );
    }
}

#[test]
fn combinations_parse_label_and_refuse_nonsense() {
    let s = lit(0.5, "doppler = true\nheadlight = false");
    let c = Combination::parse("cubemap:512:nearest+three-line+eq2.6").unwrap();
    assert_eq!(c.label(&s.shot), "cubemap-512-nearest+three-line+eq2.6");
    // Omitted parts follow the shot: the same for every technique.
    let v = Combination::parse("vertex-morph").unwrap();
    assert_eq!(v.label(&s.shot), "vertex-morph-1deg+spectral+no-headlight");
    let gt = Combination::parse("ground-truth").unwrap();
    assert_eq!(gt.label(&s.shot), "ground-truth+spectral+no-headlight");
    for (bad, expected) in [
        ("cubemap+three-line+spectral", "names two colour models"),
        ("cubemap+eq2.6+no-headlight", "names two brightness laws"),
        ("cubemap+sepia", "\"sepia\" is neither a colour model"),
        ("cubemap:64:nearest:bilinear", "names its filter twice"),
        ("vertex-morph:1deg:2deg", "names its tessellation twice"),
        (
            "raster",
            "expected ground-truth, ground-truth:morphed-movers[",
        ),
        (
            "ground-truth:morphed-movers:2deg:3deg",
            "ground-truth:morphed-movers:2deg:3deg\" names its tessellation twice",
        ),
    ] {
        let e = Combination::parse(bad).unwrap_err();
        assert!(e.contains(expected), "{bad}: {e}");
    }
}

/// A specification that cannot be built is refused before anything renders: one line, exit
/// code 1, nothing written.
#[test]
fn specifications_are_checked_before_anything_renders() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_terrell"))
        .args([
            "compare",
            "default",
            "--width",
            "32",
            "--height",
            "18",
            "--spp",
            "1",
            "--technique",
            "cubemap:16,vertex-morph:0.01",
            "-o",
        ])
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(
            "vertex-morph-edge-0.01: tessellating to edges of at most 0.01 world units would \
             make more than 20000000 triangles"
        ),
        "{stderr}"
    );
    assert!(!dir.path().join("out").exists());
}

/// A moving object's handling alone: the exact static scene with the movers drawn the
/// technique's way. Without movers that render is the ground truth, bit for bit; with a
/// sphere crossing in front of a moving observer, the thesis's placement (relative velocity
/// alone, docs/physics.md §5.2) errs more than the light cone's; the cube map's movers in its
/// faces cannot be separated, and say so.
#[test]
fn the_movers_part_is_zero_without_movers_and_names_the_thesis_placement() {
    let s = lit(0.6, "doppler = false\nheadlight = false");
    let alone = Technique::MorphedMovers(morphed_movers::Params {
        max_edge: Some(terrell::techniques::EdgeLimit::Degrees(1.0)),
        movers: terrell::techniques::MoverMorph::Thesis,
    });
    let exact = Technique::GROUND_TRUTH.render(&s.world, &s.shot).unwrap();
    assert!(alone.render(&s.world, &s.shot).unwrap().color == exact.color);
    assert_eq!(
        Technique::parse("vertex-morph")
            .unwrap()
            .movers_alone(&s.world),
        None
    );

    let crossing = common::scene(
        "[camera]\nposition = [0, 3, 12]\nlook_at = [0, 2, 0]\nwidth = 64\nheight = 36\n\
         [observer]\nbeta = 0.6\ndirection = [0, 0, -1]\n\
         [render]\nspp = 8\nsky_samples = 0\n\
         [sky.gradient]\nzenith = [0.2, 0.3, 0.8]\nhorizon = [0.8, 0.8, 0.9]\nground = [0.3, 0.3, 0.3]\n\
         [[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [2, 2, 2]\n\
         [[ground]]\nsize = 400\nmaterial = { albedo = [0.8, 0.8, 0.8], pattern = { checker = { size = 2, albedo = [0.1, 0.1, 0.1] } } }\n\
         [[sphere]]\nradius = 3\ntransform = { position = [0, 3, 2] }\n\
         material = { albedo = [0.9, 0.2, 0.1] }\nmotion = { beta = 0.9, direction = [1, 0, 0] }\n",
    );
    let dir = crate::common::tempdir::tempdir().unwrap();
    let combos: Vec<Combination> = ["vertex-morph", "vertex-morph:thesis", "cubemap:32:in-faces"]
        .iter()
        .map(|c| Combination::parse(c).unwrap())
        .collect();
    let r = terrell::drivers::compare::compare(
        &crossing.world,
        &crossing.shot,
        &combos,
        256,
        dir.path(),
        &|_| {},
    )
    .unwrap();
    let (light_cone, thesis, in_faces) = (&r.budgets[0], &r.budgets[1], &r.budgets[2]);
    let (lc, th) = (light_cone.movers.unwrap(), thesis.movers.unwrap());
    // Above the floor: the thesis's placement by a clear margin, the light cone's by at most
    // a tenth of that (its only error is the tessellation's interpolation).
    let floor = light_cone.noise_floor;
    assert!(th - floor > 0.01, "thesis {th}, floor {floor}");
    assert!(
        (lc - floor).abs() < 0.1 * (th - floor),
        "light cone {lc}, thesis {th}, floor {floor}"
    );
    assert_eq!(
        (in_faces.movers, in_faces.movers_none),
        (None, "in the faces")
    );
    let csv = std::fs::read_to_string(dir.path().join("budget.csv")).unwrap();
    assert!(
        csv.lines().nth(3).unwrap().contains(",in the faces,"),
        "{csv}"
    );
}

/// On lit surfaces the cube map's colour model is not exact (a shifted upsampled product is
/// not the product of shifted spectra): the budget reports that residual as the cube's colour
/// part, measured on exact geometry, above the noise floor; the vertex morph, which shades the
/// original surfaces spectrally, has none.
#[test]
fn the_cube_maps_colour_residual_on_lit_surfaces_is_reported() {
    // Saturated colours: a green ground under a warm sun (grey surfaces under white light
    // would hide the residual: a flat reflectance commutes with the shift).
    let s = common::scene(
        "[camera]\nposition = [0, 3, 12]\nlook_at = [0, 2, 0]\nwidth = 64\nheight = 36\n\
         [observer]\nbeta = 0.5\n[effects]\ndoppler = true\nheadlight = true\n\
         [render]\nspp = 8\nsky_samples = 0\n\
         [sky.gradient]\nzenith = [0.2, 0.3, 0.8]\nhorizon = [0.8, 0.8, 0.9]\nground = [0.3, 0.3, 0.3]\n\
         [[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [3, 2, 0.8]\n\
         [[ground]]\nsize = 400\nmaterial = { albedo = [0.1, 0.7, 0.15] }\n",
    );
    let shot = s.shot.clone();
    let dir = crate::common::tempdir::tempdir().unwrap();
    let combos: Vec<Combination> = ["cubemap:64", "vertex-morph"]
        .iter()
        .map(|c| Combination::parse(c).unwrap())
        .collect();
    let r = terrell::drivers::compare::compare(&s.world, &shot, &combos, 256, dir.path(), &|_| {})
        .unwrap();
    let (cube, morph) = (&r.budgets[0], &r.budgets[1]);
    let residual = cube.colour.expect("the cube's colour part is measured");
    assert!(
        residual > 1.2 * cube.noise_floor,
        "residual {residual}, floor {}",
        cube.noise_floor
    );
    assert_eq!(morph.colour, None);
    assert!(
        r.entries
            .iter()
            .any(|e| e.label == "ground-truth+spectral-of-rgb+radiance-law")
    );
}
