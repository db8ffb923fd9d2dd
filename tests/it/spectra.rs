//! Spectra as a physicist gives them (docs/physics.md §3.7): a Gaussian line seen at D peaks at
//! λ₀/D with width w/D and D⁴ times its radiance; a sodium line crosses the visible with β; a
//! tabulated spectrum renders as its analytic form; the ColorChecker under CIE A matches
//! colorimetry computed here; spectral EXRs carry their bands in the spectral OpenEXR layout.

use crate::common;
use glam::DVec3;
use terrell::render::{SpectralBands, SpectralFilm, render_spectral};

/// A 4 × 4 view along −Z of a uniform sky of spectrum `sky`, the observer moving along the
/// view at `beta` with the headlight and the Doppler shift (the centre sees D = √((1+β)/(1−β))).
/// A negative `beta` moves away from the view.
fn sky_scene(sky: &str, beta: f64, spp: u32) -> terrell::Loaded {
    let (speed, away) = (beta.abs(), if beta < 0.0 { 1 } else { -1 });
    common::scene(&format!(
        "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nfov_deg = 0.5\nwidth = 4\nheight = 4\n\
         [observer]\nbeta = {speed}\ndirection = [0, 0, {away}]\n[effects]\nheadlight = true\ndoppler = true\n\
         [render]\nspp = {spp}\nexposure = 0\n[sky.spectrum]\n{sky}\n"
    ))
}

/// The film's linear sRGB back to XYZ through the exact inverse of IEC 61966-2-1's XYZ → sRGB
/// rows (as docs/physics.md §3.5 prints them): a line lies far outside the gamut, where a
/// rounded inverse would be off by a per cent.
fn film_xyz(c: glam::Vec3) -> DVec3 {
    let to_rgb = glam::DMat3::from_cols(
        DVec3::new(3.240_6, -0.968_9, 0.055_7),
        DVec3::new(-1.537_2, 1.875_8, -0.204_0),
        DVec3::new(-0.498_6, 0.041_5, 1.057_0),
    );
    to_rgb.inverse() * c.as_dvec3()
}

fn doppler_ahead(beta: f64) -> f64 {
    ((1.0 + beta) / (1.0 - beta)).sqrt()
}

fn spectral(scene: &terrell::Loaded, bands: SpectralBands) -> (terrell::Film, SpectralFilm) {
    render_spectral(&scene.world, &scene.shot, bands, &|_, _| {}).unwrap()
}

/// The bands averaged over the image.
fn mean_bands(s: &SpectralFilm) -> Vec<f64> {
    let n = s.bands.count as usize;
    let pixels = s.values.len() / n;
    (0..n)
        .map(|b| {
            s.values
                .iter()
                .skip(b)
                .step_by(n)
                .map(|&v| v as f64)
                .sum::<f64>()
                / pixels as f64
        })
        .collect()
}

#[test]
fn a_gaussian_line_seen_at_d_peaks_at_lambda_over_d_with_width_w_over_d_and_d4_power() {
    let (center, fwhm, power, beta) = (600.0, 2.0, 3.0, 0.2);
    let d = doppler_ahead(beta);
    let scene = sky_scene(
        &format!("lines = [{{ line_nm = {center}, width_nm = {fwhm}, radiance = {power} }}]"),
        beta,
        256,
    );
    let bands = SpectralBands::new(470.0, 510.0, 160).unwrap();
    let (_, s) = spectral(&scene, bands);
    let l = mean_bands(&s);
    let w = bands.width();
    let lambda = |b: usize| bands.center(b as u32);
    let total: f64 = l.iter().sum::<f64>() * w;
    let mean = l
        .iter()
        .enumerate()
        .map(|(b, v)| v * lambda(b))
        .sum::<f64>()
        * w
        / total;
    let var = l
        .iter()
        .enumerate()
        .map(|(b, v)| v * (lambda(b) - mean).powi(2))
        .sum::<f64>()
        * w
        / total;
    // FWHM = 2√(2 ln 2) σ; the 0.25 nm bands add w²/12 to the variance.
    let sigma = (var - w * w / 12.0).sqrt();
    let fwhm_seen = sigma * 2.0 * (2.0 * 2f64.ln()).sqrt();
    assert!(
        (mean - center / d).abs() < 0.02,
        "peak {mean} nm, expected {}",
        center / d
    );
    assert!(
        (fwhm_seen / (fwhm / d) - 1.0).abs() < 0.02,
        "FWHM {fwhm_seen}, expected {}",
        fwhm / d
    );
    assert!(
        (total / (power * d.powi(4)) - 1.0).abs() < 2e-3,
        "∫L′ = {total}, D⁴·A = {}",
        power * d.powi(4)
    );
}

#[test]
fn a_sodium_line_crosses_the_visible_with_beta() {
    // Chromaticity of a line at λ′: that of the colour-matching functions there.
    let cmf = |l: f64| {
        let x = l - 360.0;
        let i = x as usize;
        let f = x - i as f64;
        let t = &terrell::spectrum::cie::CIE_1931_XYZ;
        let at = |k: usize| DVec3::new(t[k][0] as f64, t[k][1] as f64, t[k][2] as f64);
        at(i) * (1.0 - f) + at(i + 1) * f
    };
    let mut hues = Vec::new();
    for beta in [-0.3, -0.1, 0.0, 0.1, 0.2, 0.3] {
        let d = doppler_ahead(beta);
        let scene = sky_scene("lines = [{ line_nm = 589.0, width_nm = 0.05 }]", beta, 64);
        let film = common::render(&scene);
        let xyz = film_xyz(film.color[5]);
        let expected = cmf(589.0 / d);
        let xy = |v: DVec3| (v.x / (v.x + v.y + v.z), v.y / (v.x + v.y + v.z));
        let (got, want) = (xy(xyz), xy(expected));
        assert!(
            (got.0 - want.0).abs() < 2e-3 && (got.1 - want.1).abs() < 2e-3,
            "β {beta}: xy {got:?}, expected {want:?} (λ′ = {} nm)",
            589.0 / d
        );
        // Y = D⁴ ȳ(λ′)/∫ȳ for a line of unit radiance.
        let y = d.powi(4) * expected.y / terrell::spectrum::CIE_Y_INTEGRAL;
        let tolerance = if 589.0 / d < 700.0 { 2e-3 } else { 5e-3 };
        assert!(
            (xyz.y / y - 1.0).abs() < tolerance,
            "β {beta}: Y {} vs {y}",
            xyz.y
        );
        hues.push(want.0);
    }
    // Deep red receding at 0.3c, violet approaching at 0.3c.
    assert!(hues[0] > 0.7 && hues[5] < 0.2, "{hues:?}");
}

#[test]
fn a_tabulated_spectrum_renders_as_its_analytic_form() {
    // Planck at 5000 K (SI constants written here) every 5 nm over 100–3000 nm, against the
    // renderer's blackbody sky, seen at D = 1.36 and D = 0.73.
    let planck = |l: f64| {
        let (h, c, k) = (6.626_070_15e-34, 299_792_458.0, 1.380_649e-23);
        let m = l * 1e-9;
        2.0 * h * c * c / m.powi(5) / ((h * c / (m * k * 5000.0)).exp() - 1.0) * 1e-9
    };
    let samples: Vec<String> = (20..=600)
        .map(|i| format!("[{}, {:e}]", 5 * i, planck(5.0 * i as f64)))
        .collect();
    for beta in [0.3, -0.3] {
        let table = common::render(&sky_scene(
            &format!("samples = [{}]", samples.join(", ")),
            beta,
            4,
        ));
        let analytic = common::render(&common::scene(&format!(
            "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nfov_deg = 0.5\nwidth = 4\nheight = 4\n\
             [observer]\nbeta = {}\ndirection = [0, 0, {}]\n[effects]\nheadlight = true\ndoppler = true\n\
             [render]\nspp = 4\nexposure = 0\n[sky.blackbody]\ntemperature = 5000\nscale = 1\n",
            beta.abs(),
            if beta < 0.0 { 1 } else { -1 }
        )));
        for (a, b) in table.color.iter().zip(&analytic.color) {
            let rel = ((*a - *b).abs() / b.abs().max_element()).max_element();
            assert!(rel < 1e-3, "β {beta}: table {a} vs Planck {b}");
        }
    }
}

#[test]
fn spectral_bands_integrate_to_the_images_colour_and_luminance() {
    // A smooth sky (a blackbody table) over a grey ground lit by a tabulated sun.
    let scene = common::scene(
        "[camera]\nposition = [0, 1, 0]\nlook_at = [0, 0.6, -3]\nwidth = 24\nheight = 16\n\
         [observer]\nbeta = 0.4\n[effects]\ndoppler = true\n[render]\nspp = 32\n\
         [sky.spectrum]\nsamples = [[300, 0.2], [500, 1.0], [700, 0.6], [1200, 0.1]]\nscale = 0.01\n\
         [[sun]]\ndirection = [0.3, 1, 0.4]\nspectrum = { samples = [[350, 1.0], [600, 2.0], [900, 0.5]] }\n\
         [[ground]]\nsize = 100\nmaterial = { albedo = [0.5, 0.5, 0.5] }\n",
    );
    let bands = SpectralBands::new(360.0, 830.0, 94).unwrap();
    let (film, s) = spectral(&scene, bands);
    // XYZ from the bands: each band's mean radiance times ∫ over the band of the CMFs.
    let t = &terrell::spectrum::cie::CIE_1931_XYZ;
    let cmf_integral = |b: u32| {
        let lo = bands.lo_nm + b as f64 * bands.width();
        (0..50)
            .map(|k| {
                let l = lo + (k as f64 + 0.5) * bands.width() / 50.0 - 360.0;
                let (i, f) = (l as usize, l - (l as usize) as f64);
                let at = |k: usize| DVec3::new(t[k][0] as f64, t[k][1] as f64, t[k][2] as f64);
                (at(i) * (1.0 - f) + at((i + 1).min(470)) * f) * (bands.width() / 50.0)
            })
            .sum::<DVec3>()
    };
    let weights: Vec<DVec3> = (0..bands.count).map(cmf_integral).collect();
    let l = mean_bands(&s);
    let from_bands = l.iter().zip(&weights).map(|(v, w)| *w * *v).sum::<DVec3>()
        / terrell::spectrum::CIE_Y_INTEGRAL;
    let image = film.color.iter().map(|c| c.as_dvec3()).sum::<DVec3>() / film.color.len() as f64;
    let image = terrell::color::linear_srgb_to_xyz(image);
    let rel = ((from_bands - image) / image.y).abs().max_element();
    assert!(rel < 1e-3, "bands {from_bands} vs image {image}: {rel}");
}

#[test]
fn a_spectral_exr_has_the_spectral_layout_and_luminance() {
    let mut scene = sky_scene("lines = [{ line_nm = 550.0, width_nm = 1.0 }]", 0.0, 64);
    // The band's 1e-4 below is what 64 samples of the 32-wavelength reference packet reach
    // (at the default 16 the estimate is within 2.5 %).
    let settings = terrell::shot::RenderSettings {
        wavelengths: 32,
        ..*scene.shot.settings()
    };
    scene.shot.set_settings(settings).unwrap();
    let bands = SpectralBands::new(400.0, 700.0, 3).unwrap();
    let still =
        terrell::drivers::still::render_spectral(&scene.world, &scene.shot, bands, &|_, _| {})
            .unwrap();
    let dir = crate::common::tempdir::tempdir().unwrap();
    let (png, exr) = (dir.path().join("s.png"), dir.path().join("s.exr"));
    terrell::drivers::still::write(&scene.world, &scene.shot, &still, &png, &exr).unwrap();
    let image = exr::prelude::read_all_flat_layers_from_file(&exr).unwrap();
    let layer = &image.layer_data[0];
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    for want in [
        "S0.450,000000nm",
        "S0.550,000000nm",
        "S0.650,000000nm",
        "luminance",
        "R",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
    let text = |key: &str| match layer
        .attributes
        .other
        .get(&exr::meta::attribute::Text::from(key))
    {
        Some(exr::meta::attribute::AttributeValue::Text(t)) => t.to_string(),
        other => panic!("{key}: {other:?}"),
    };
    assert_eq!(text("spectralLayoutVersion"), "1.0");
    assert_eq!(text("emissiveUnits"), "W.m^-2.sr^-1");
    let channel = |name: &str| {
        let c = layer
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .unwrap();
        // The mean of the 16 pixels: the line's far wings are found by the grid's
        // wavelengths (docs/physics.md §3.7), a few samples of one pixel's 64.
        let n = c.sample_data.len();
        (0..n)
            .map(|i| c.sample_data.value_by_flat_index(i).to_f32() as f64)
            .sum::<f64>()
            / n as f64
    };
    // A unit line at 550 nm of FWHM 1 nm, all in the middle band of 100 nm: mean 1/100 per nm.
    assert!(
        (channel("S0.550,000000nm") - 0.01).abs() < 1e-4,
        "{}",
        channel("S0.550,000000nm")
    );
    assert!(channel("S0.450,000000nm").abs() < 1e-6);
    // Its luminance: 683.002 lm/W × ȳ(550 nm) = 0.994950 (the CIE table) × 1 W·m⁻²·sr⁻¹.
    let cd = channel("luminance");
    assert!((cd / (683.002 * 0.994_95) - 1.0).abs() < 5e-3, "{cd} cd/m²");
}

#[test]
#[ignore = "needs TERRELL_SHARED (the ColorChecker and CIE A tables)"]
fn the_colorchecker_under_cie_a_at_rest_matches_colorimetry() {
    // Each patch as a Lambertian floor (no specular layer) under a sun of CIE A's spectral
    // irradiance, seen at rest: L = R·E·cos θ/π. The expected colour is integrated here from
    // the same 5 nm tables (trapezoids, linear interpolation of the CMFs' 1 nm table), and
    // compared in CIE Lab relative to a perfect white under the same sun.
    let shared = common::shared().join("data/spectra");
    let read = |file: &str| std::fs::read_to_string(shared.join(file)).unwrap();
    let table = |text: &str, col: usize| -> Vec<(f64, f64)> {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| {
                let f: Vec<f64> = l.split(',').map(|t| t.trim().parse().unwrap()).collect();
                (f[0], f[col])
            })
            .collect()
    };
    let lerp = |t: &[(f64, f64)], l: f64| {
        let i = t.iter().position(|p| p.0 > l).unwrap_or(t.len() - 1).max(1);
        let (a, b) = (t[i - 1], t[i]);
        if l < t[0].0 || l > t[t.len() - 1].0 {
            return 0.0;
        }
        a.1 + (b.1 - a.1) * (l - a.0) / (b.0 - a.0)
    };
    let cie = &terrell::spectrum::cie::CIE_1931_XYZ;
    let xyz_of = |f: &dyn Fn(f64) -> f64| {
        (0..cie.len())
            .map(|i| {
                let w = if i == 0 || i == cie.len() - 1 {
                    0.5
                } else {
                    1.0
                };
                let c = cie[i];
                DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64) * (w * f(360.0 + i as f64))
            })
            .sum::<DVec3>()
            / terrell::spectrum::CIE_Y_INTEGRAL
    };
    let a = table(&read("cie_a.csv"), 1);
    let checker = read("colorchecker_n_ohta.csv");
    let names: Vec<String> = checker
        .lines()
        .find(|l| !l.starts_with('#'))
        .unwrap()
        .split(',')
        .skip(1)
        .map(str::to_owned)
        .collect();
    let cos = (1.0f64 / 2f64.sqrt()).min(1.0);
    let white = xyz_of(&|l| lerp(&a, l) * cos / std::f64::consts::PI);
    let mut worst = 0f32;
    for (k, name) in names.iter().enumerate() {
        let r = table(&checker, k + 1);
        let expected = xyz_of(&|l| lerp(&r, l) * lerp(&a, l) * cos / std::f64::consts::PI);
        let scene = common::scene(&format!(
            "[camera]\nposition = [0, 1, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\nfov_deg = 10\nwidth = 8\nheight = 8\n\
             [render]\nspp = 16\nsky_samples = 0\n\
             [[sun]]\ndirection = [1, 1, 0]\nspectrum = {{ table = \"{dir}/cie_a.csv\" }}\n\
             [[ground]]\nsize = 10\nmaterial = {{ specular = 0.0, albedo_spectrum = {{ table = \"{dir}/colorchecker_n_ohta.csv\", column = \"{name}\" }} }}\n",
            dir = shared.display()
        ));
        let film = common::render(&scene);
        let mean = film.color.iter().map(|c| c.as_dvec3()).sum::<DVec3>() / film.color.len() as f64;
        let got = terrell::color::linear_srgb_to_xyz(mean);
        let lab = |v: DVec3| terrell::color::xyz_to_lab(v, white);
        let de = empfindung::cie00::diff(lab(got), lab(expected));
        assert!(
            de < 1.0,
            "{name}: ΔE2000 {de} (got {got}, expected {expected})"
        );
        worst = worst.max(de);
    }
    eprintln!("ColorChecker under CIE A: worst ΔE2000 {worst}");
}

#[test]
fn bad_spectrum_tables_get_one_line_with_their_place() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let load = |table: &std::path::Path, extra: &str| {
        let toml = format!(
            "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nwidth = 4\nheight = 4\n\
             [sky.spectrum]\ntable = \"{}\"\n{extra}\n",
            table.display()
        );
        terrell::Loaded::from_toml(&toml, "s.toml", "s", dir.path())
            .err()
            .unwrap()
            .to_string()
    };
    let bad = write("bad.csv", "# a lamp\nwavelength_nm,value\n400,1\n405,x1\n");
    assert_eq!(
        load(&bad, ""),
        format!("{}:4:5: expected a number, found \"x1\"", bad.display())
    );
    let wide = write("wide.csv", "nm,a,b\n400,1,2\n410,1,2\n");
    assert!(
        load(&wide, "")
            .ends_with("has 2 value columns: name one with column = \"…\" (\"a\", \"b\")"),
        "{}",
        load(&wide, "")
    );
    assert!(
        load(&wide, "column = \"c\"").contains("no column \"c\"; the columns are \"a\", \"b\"")
    );
    let short = write("short.csv", "400,1\n410\n");
    assert_eq!(
        load(&short, ""),
        format!(
            "{}:2:1: expected 2 comma-separated fields, found 1",
            short.display()
        )
    );
    let down = write("down.csv", "400,1\n390,1\n");
    assert!(
        load(&down, "").contains("entry 1: wavelength 390 nm does not increase"),
        "{}",
        load(&down, "")
    );
    // A reflectance above 1, and a line narrower than allowed.
    let scene = |material: &str| {
        let toml = format!(
            "[camera]\nposition = [0, 1, 0]\nlook_at = [0, 0, -1]\n[[ground]]\nsize = 4\nmaterial = {{ {material} }}\n"
        );
        terrell::Loaded::from_toml(&toml, "s.toml", "s", dir.path())
            .err()
            .unwrap()
            .to_string()
    };
    assert!(
        scene("albedo_spectrum = { samples = [[400, 0.5], [500, 1.5]] }")
            .contains("a reflectance must lie in [0, 1]; this table reaches 1.5")
    );
    assert!(scene("emission_spectrum = { lines = [{ line_nm = 500, width_nm = 0 }] }").contains("width_nm (the full width at half maximum) must lie between 1e-6 nm and line_nm, found 0"));
    assert!(
        scene("albedo = [0.5, 0.5, 0.5], albedo_spectrum = { samples = [[400, 0.5], [500, 0.5]] }")
            .contains("give either albedo or albedo_spectrum, not both")
    );
}

#[test]
fn a_gltf_material_takes_its_spectrum_by_name() {
    use common::glb::{ONE_NODE, glb, good_bin, triangle_json};
    // One triangle in z = 0 facing +Z, its material named "Lamp": black, so that it only emits.
    let json = triangle_json(3, Some(3), ONE_NODE, 44)
        .replace(
            r#""attributes": { "POSITION": 0 }, "indices": 1"#,
            r#""attributes": { "POSITION": 0 }, "indices": 1, "material": 0"#,
        )
        .replace(
            r#""buffers":"#,
            r#""materials": [ { "name": "Lamp", "pbrMetallicRoughness": { "baseColorFactor": [0, 0, 0, 1] } } ], "buffers":"#,
        );
    let dir = crate::common::tempdir::tempdir().unwrap();
    std::fs::write(dir.path().join("lamp.glb"), glb(&json, &good_bin())).unwrap();
    let toml = "[camera]\nposition = [0.25, 0.25, 2]\nlook_at = [0.25, 0.25, 0]\nfov_deg = 2\nwidth = 4\nheight = 4\n\
                [render]\nspp = 1024\nsky_samples = 0\n\
                [[gltf]]\npath = \"lamp.glb\"\n\
                [gltf.spectra.Lamp]\nemission = { lines = [{ line_nm = 550.0, width_nm = 0.05, radiance = 2.0 }] }\n\
                [gltf.spectra.Nope]\nemission = { lines = [{ line_nm = 550.0, width_nm = 0.5 }] }\n";
    let scene = terrell::Loaded::from_toml(toml, "s.toml", "s", dir.path()).unwrap();
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.ends_with("no material is named \"Nope\", so its spectra are not used")),
        "{:?}",
        scene.warnings
    );
    // The unused "Nope" line still takes a wavelength, and overlapping the lamp's it adds noise
    // (docs/physics.md §3.7): 1024 samples keep that below the tolerance.
    let film = common::render(&scene);
    // Y of a narrow line of radiance 2 at 550 nm: 2 ȳ(550)/∫ȳ, ȳ(550) = 0.994950 (CIE 1931).
    let y = 2.0 * 0.994_95 / terrell::spectrum::CIE_Y_INTEGRAL;
    for c in &film.color {
        let got = film_xyz(*c).y;
        assert!((got / y - 1.0).abs() < 2e-3, "Y {got}, expected {y}");
    }
}
