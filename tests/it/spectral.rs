//! The spectral (Doppler) path against docs/physics.md's analytic cases: a blackbody sky seen at D
//! is a blackbody at D·T (T5) in every pixel with D from the pixel's angle (T14); the D = 1
//! ring keeps its colour; 32 wavelengths match a fine reference (T12); the headlight's energy
//! over the whole sky is γ²(1 + β²/3) (T4/T13); D⁵ stays finite at rapidity 30.
//!
//! The tests that hold each pixel's single sample to ΔE2000 < 0.5 ask for the 32-wavelength
//! reference packet (`wavelengths = 32`): one packet of the default 16 is good to about 1.6
//! (docs/physics.md §3.6), and it is the average over a pixel's samples that reaches the
//! reference.

use crate::common;

use glam::{DVec3, Vec3};
use terrell::relativity::Boost;
use terrell::spectrum::blackbody::{Blackbody, xyz_of};
use terrell::spectrum::{Sampled, Wavelengths, xyz, xyz_to_linear_srgb};

/// CIE L*a*b* of `xyz` relative to a D65 white of luminance `white_y`.
fn lab(xyz: DVec3, white_y: f64) -> [f32; 3] {
    terrell::color::xyz_to_lab(xyz, DVec3::new(0.950_47, 1.0, 1.088_83) * white_y)
}

fn delta_e(a: DVec3, b: DVec3, white_y: f64) -> f32 {
    empfindung::cie00::diff(lab(a, white_y), lab(b, white_y))
}

/// linear sRGB → XYZ (IEC 61966-2-1).
fn rgb_to_xyz(c: Vec3) -> DVec3 {
    terrell::color::linear_srgb_to_xyz(c.as_dvec3())
}

fn percentile(mut v: Vec<f32>, p: f64) -> f32 {
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f64 * p) as usize]
}

/// Planck's law written out here with the SI constants, per nm (independent of the
/// renderer's own `planck`).
fn planck_si(lambda_nm: f64, t: f64) -> f64 {
    let (h, c, k) = (6.626_070_15e-34, 299_792_458.0, 1.380_649e-23);
    let l = lambda_nm * 1e-9;
    2.0 * h * c * c / l.powi(5) / ((h * c / (l * k * t)).exp() - 1.0) * 1e-9
}

/// CIE XYZ of `spectrum` integrated at 0.1 nm over 360–830 nm (the colour-matching functions
/// interpolated from their 1 nm table), normalised by ∫ȳ at the same step.
fn xyz_fine(spectrum: impl Fn(f64) -> f64) -> DVec3 {
    let (mut sum, mut y) = (DVec3::ZERO, 0.0);
    for k in 0..=4700 {
        let l = 360.0 + 0.1 * k as f64;
        let cmf = terrell::spectrum::cmf(l as f32).as_dvec3();
        sum += cmf * spectrum(l);
        y += cmf.y;
    }
    sum / y
}

#[test]
fn blackbody_sky_is_a_hotter_blackbody_in_every_pixel() {
    // T5 through the whole pipeline and T14: pixel colour = blackbody at D·T, with D the exact
    // Doppler factor of the pixel's one camera sample, D = 1/(γ(1 − β cos θ′)), and the
    // expected colour integrated here at 0.1 nm from Planck's law.
    let t = 5772.0;
    let s = common::scene(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nfov_deg = 120.0\nwidth = 48\nheight = 32\n\
         [observer]\nbeta = 0.6\ndirection = [0.3, 0.0, -1.0]\n\
         [effects]\ndoppler = true\nheadlight = true\n\
         [render]\nspp = 1\nwavelengths = 32\n[sky.blackbody]\ntemperature = 5772.0\nluminance = 1.0\n",
    );
    let film = common::render(&s);
    // Luminance 1 at rest: the scale that makes ∫ scale·B(λ, T) ȳ / ∫ȳ = 1.
    let scale = 1.0 / xyz_fine(|l| planck_si(l, t)).y;
    let mut errors = Vec::new();
    for y in 0..film.height {
        for x in 0..film.width {
            let i = film.index(x, y);
            // The pixel's one sample, where the renderer's sampler puts it (box filter).
            let sampler = terrell::render::sampler::PixelSampler::new(
                s.shot.settings().seed,
                y as u64 * film.width as u64 + x as u64,
            );
            let (jx, jy) = sampler.pixel(0);
            let dir = s.shot.camera().direction(x as f64 + jx, y as f64 + jy);
            let d = s.shot.observer().doppler_observer(dir);
            // The D layer is that sample's D, to f32 rounding.
            let rel = (film.doppler[i] as f64 / d - 1.0).abs();
            assert!(
                rel < 1e-6,
                "pixel ({x}, {y}): D layer {} vs {d}",
                film.doppler[i]
            );
            let expected = xyz_fine(|l| scale * planck_si(l, d * t));
            let got = rgb_to_xyz(film.color[i]);
            errors.push(delta_e(got, expected, expected.y));
        }
    }
    let (p95, max) = (percentile(errors.clone(), 0.95), percentile(errors, 1.0));
    assert!(p95 < 0.5 && max < 1.0, "ΔE2000 p95 {p95}, max {max}");
}

/// The colour-only teaching mode (docs/physics.md §3.8): every pixel of a blackbody sky of
/// luminance 1 keeps luminance 1 (ahead at β = 0.9 the shift alone would make it 40× darker)
/// and takes the colour of the blackbody at D·T, computed here from Planck's law.
#[test]
fn colour_only_doppler_keeps_the_rest_luminance_and_shows_the_shifted_colour() {
    let t = 5772.0;
    let s = common::scene(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nfov_deg = 120.0\nwidth = 48\nheight = 32\n\
         [observer]\nbeta = 0.9\ndirection = [0.3, 0.0, -1.0]\n\
         [effects]\ndoppler = true\ndoppler_model = \"colour-only\"\n\
         [render]\nspp = 1\nwavelengths = 32\n[sky.blackbody]\ntemperature = 5772.0\nluminance = 1.0\n",
    );
    let film = common::render(&s);
    let mut errors = Vec::new();
    let mut d_max: f64 = 0.0;
    for y in 0..film.height {
        for x in 0..film.width {
            let i = film.index(x, y);
            let d = film.doppler[i] as f64;
            d_max = d_max.max(d);
            let got = rgb_to_xyz(film.color[i]);
            assert!(
                (got.y - 1.0).abs() < 1e-4,
                "pixel ({x}, {y}), D = {d}: Y = {}",
                got.y
            );
            let shifted = xyz_fine(|l| planck_si(l, d * t));
            errors.push(delta_e(got, shifted / shifted.y, 1.0));
        }
    }
    assert!(d_max > 3.0, "the view reaches D = {d_max}");
    let (p95, max) = (percentile(errors.clone(), 0.95), percentile(errors, 1.0));
    assert!(p95 < 0.5 && max < 1.0, "ΔE2000 p95 {p95}, max {max}");
}

#[test]
fn the_d_equals_one_ring_keeps_its_colour() {
    // Look along the ring θ′₁ = 2 atan(e^{−η/2}) of the motion: D = 1 there, so the shifted
    // colour of an RGB-described sky (upsampled) equals its colour at rest on the same
    // spectral path (β = 1e-9), to the wavelength sampling's noise.
    let beta: f64 = 0.5;
    let eta = beta.atanh();
    let theta1 = 2.0 * (-0.5 * eta).exp().atan();
    let look = DVec3::new(theta1.sin(), 0.0, -theta1.cos());
    let scene = |beta: f64| {
        common::scene(&format!(
            "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [{}, {}, {}]\nfov_deg = 0.01\nwidth = 4\nheight = 4\n\
             [observer]\nbeta = {beta}\ndirection = [0.0, 0.0, -1.0]\n\
             [effects]\ndoppler = true\nheadlight = true\n\
             [render]\nspp = 16\n[sky.uniform]\nradiance = [0.3, 0.5, 0.7]\n",
            look.x, look.y, look.z
        ))
    };
    let (ring, rest) = (common::render(&scene(beta)), common::render(&scene(1e-9)));
    assert!(
        (ring.doppler[5] - 1.0).abs() < 1e-4,
        "D = {}",
        ring.doppler[5]
    );
    let (a, b) = (rgb_to_xyz(ring.color[5]), rgb_to_xyz(rest.color[5]));
    let e = delta_e(a, b, b.y);
    assert!(e < 0.5, "ΔE2000 {e} between the ring and the rest colour");
    // Away from the ring the colour does change: the test can fail.
    let ahead = common::scene(&format!(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nfov_deg = 0.01\nwidth = 4\nheight = 4\n\
         [observer]\nbeta = {beta}\n[effects]\ndoppler = true\nheadlight = true\n\
         [render]\nspp = 16\n[sky.uniform]\nradiance = [0.3, 0.5, 0.7]\n"
    ));
    let shifted = rgb_to_xyz(common::render(&ahead).color[5]);
    assert!(delta_e(shifted, b, b.y) > 5.0);
}

/// Source spectra for the packet tests: blackbodies from 800 K to 1e5 K, and RGB emitters
/// upsampled as the renderer upsamples them (saturated primaries, greys, a sky blue, a skin
/// tone).
fn test_spectra() -> Vec<Box<dyn Fn(f64) -> f64>> {
    let mut spectra: Vec<Box<dyn Fn(f64) -> f64>> = Vec::new();
    for t in [800.0, 1500.0, 3000.0, 5772.0, 10_000.0, 30_000.0, 100_000.0] {
        let b = Blackbody::with_luminance(t, 1.0);
        spectra.push(Box::new(move |l| b.eval(l)));
    }
    for rgb in [
        [0.9, 0.1, 0.1],
        [0.1, 0.8, 0.1],
        [0.1, 0.1, 0.9],
        [0.5, 0.5, 0.5],
        [0.18, 0.32, 0.75],
        [0.8, 0.55, 0.4],
    ] {
        let e = terrell::spectrum::upsample::Illuminant::from_rgb(Vec3::from(rgb));
        spectra.push(Box::new(move |l| e.eval(l as f32) as f64));
    }
    spectra
}

/// p95 ΔE2000 of one packet of `n` wavelengths from `grid` (n, u) against the 1 nm trapezoid
/// rule, over [`test_spectra`] seen at D = 0.5, 0.8, 1, 1.25, 2 (50 offsets each, a
/// golden-ratio sequence).
fn packet_error(n: usize, grid: fn(usize, f32) -> Wavelengths) -> f32 {
    let mut errors = Vec::new();
    let mut u = 0.123_f32;
    for f in test_spectra() {
        for &d in &[0.5f64, 0.8, 1.0, 1.25, 2.0] {
            let reference = xyz_of(|l| d.powi(5) * f(d * l));
            for _ in 0..50 {
                u = (u + 0.618_034) % 1.0;
                let camera = grid(n, u);
                let source = camera.scaled(d as f32);
                let values = Sampled::from_fn(&source, |l| f(l as f64) as f32);
                let estimate = xyz(&values, &camera, d.powi(5));
                errors.push(delta_e(estimate, reference, reference.y));
            }
        }
    }
    percentile(errors, 0.95)
}

#[test]
fn thirty_two_wavelengths_match_a_fine_reference() {
    // docs/physics.md §3.6 / T12: one packet of 32 with a random offset, on the even grid and on
    // the renderer's visible grid, against the 1 nm trapezoid rule.
    for (name, grid) in [
        (
            "even",
            Wavelengths::uniform as fn(usize, f32) -> Wavelengths,
        ),
        ("visible", Wavelengths::visible),
    ] {
        let p95 = packet_error(32, grid);
        assert!(p95 < 0.5, "{name} grid: p95 ΔE2000 = {p95}");
    }
}

#[test]
fn the_visible_grid_needs_fewer_wavelengths_than_the_even_one() {
    // docs/physics.md §3.6: at each packet size the renderer's grid, denser where the
    // colour-matching functions are large, has the smaller error.
    for n in [8, 12, 16, 24, 32] {
        let even = packet_error(n, Wavelengths::uniform);
        let visible = packet_error(n, Wavelengths::visible);
        assert!(
            visible < even,
            "{n} wavelengths: visible {visible} ≥ even {even}"
        );
    }
}

#[test]
fn headlight_energy_over_the_sky_is_gamma_squared_one_plus_beta_squared_over_three() {
    // T4/T13: a uniform grey sky of radiance L seen at β: ∫ D⁴ L dΩ′ = 4πL γ²(1 + β²/3).
    // Six 90° cube faces cover the observer's sky; each pixel weighs its solid angle.
    common::assert_headlight_energy("", "");
}

#[test]
fn d_to_the_fifth_stays_finite_up_to_rapidity_30() {
    let mut s = common::scene(
        // At γ = 5e12 only rays within ~1/γ of the motion are blueshifted: a field of view of
        // 1e-12 degrees (2e-14 rad) keeps the whole image inside that cone.
        "[camera]\nposition = [0.0, 0.0, 0.0]\nwidth = 16\nheight = 16\nfov_deg = 1e-12\n\
         [effects]\ndoppler = true\nheadlight = true\n[render]\nspp = 1\nwavelengths = 32\n\
         [sky.blackbody]\ntemperature = 2.725\nscale = 1.0\n",
    );
    s.shot
        .set_observer(Boost::from_rapidity(DVec3::new(0.0, 0.0, -1.0), 30.0).unwrap());
    let film = common::render(&s);
    assert!(film.color.iter().all(|c| c.is_finite()));
    // Straight ahead D = e^30 = 1.1e13: the 2.7 K background (black at rest) glows like a
    // 2.9e13 K blackbody — whose visible radiance, on the Rayleigh–Jeans tail, grows only ∝ T
    // (docs/physics.md §2): 2.6e15 W·m⁻²·sr⁻¹·nm⁻¹ at 550 nm, although D⁵ = 1.4e65.
    let centre = film.color[film.index(8, 8)];
    let d = film.doppler[film.index(8, 8)] as f64;
    assert!((d / 30f64.exp() - 1.0).abs() < 0.05, "D = {d}");
    let expected = xyz_of(|l| terrell::spectrum::blackbody::planck(l, d * 2.725));
    let got = rgb_to_xyz(centre);
    assert!(
        (got.y / expected.y - 1.0).abs() < 1e-2,
        "{got} vs {expected}"
    );
    assert!(delta_e(got, expected, expected.y) < 0.5);
    // At rest it is black in the visible.
    s.shot.set_observer(Boost::IDENTITY);
    assert!(
        common::render(&s)
            .color
            .iter()
            .all(|c| c.max_element() == 0.0)
    );
}

#[test]
fn spectral_path_at_rest_speed_matches_the_rgb_path() {
    // With D ≈ 1 everywhere (β = 1e-6) the spectral image is close to the RGB image. Not
    // equal: spectra multiply per wavelength where RGB multiplies per channel (albedo × light)
    // — measured p95 ΔE2000 0.38; a wrong scale, channel or white would be several to tens.
    let text = "[camera]\nposition = [0.0, 12.0, 60.0]\nlook_at = [0.0, 40.0, -200.0]\nwidth = 32\nheight = 18\n\
                [observer]\nbeta = 1e-6\n[render]\nspp = 4\n\
                [sky.gradient]\nzenith = [0.2, 0.3, 0.8]\nhorizon = [0.8, 0.8, 0.9]\nground = [0.2, 0.2, 0.2]\n\
                [[sun]]\ndirection = [0.4, 0.7, 0.3]\nirradiance = [2.0, 2.0, 2.0]\n\
                [[ground]]\nmaterial = { albedo = [0.7, 0.5, 0.2] }\n[[hollow_cube]]\ntransform = { position = [0.0, 0.0, -60.0] }\n";
    let rgb = common::render(&common::scene(text));
    let spectral = common::render(&common::scene(
        &text.replace("[render]", "[effects]\ndoppler = true\n[render]"),
    ));
    let errors: Vec<f32> = rgb
        .color
        .iter()
        .zip(&spectral.color)
        .map(|(a, b)| {
            let (a, b) = (rgb_to_xyz(*a), rgb_to_xyz(*b));
            delta_e(b, a, a.y.max(1e-6))
        })
        .collect();
    let p95 = percentile(errors, 0.95);
    assert!(p95 < 1.0, "p95 ΔE2000 {p95}");
    let xyz_rgb = xyz_to_linear_srgb(DVec3::new(0.950_47, 1.0, 1.088_83));
    assert!((xyz_rgb - DVec3::ONE).abs().max_element() < 2e-3);
}

#[test]
fn three_line_rgb_shortcut_is_exact_only_at_rest() {
    use terrell::render::integrator::three_line_rgb;
    for rgb in [
        Vec3::new(0.8, 0.2, 0.1),
        Vec3::splat(0.5),
        Vec3::new(0.1, 0.3, 0.9),
    ] {
        // (to the 4-digit sRGB matrices)
        assert!((three_line_rgb(rgb, 1.0) - rgb).abs().max_element() < 1e-3);
    }
    // A white seen at D = 1.3: the exact spectral answer (D65 white, shifted) against the
    // shortcut, which moves three lines and so tints white — the users' "white turns green or
    // purple" complaint.
    let white = terrell::spectrum::upsample::Illuminant::from_rgb(Vec3::ONE);
    let d = 1.3f64;
    let exact = xyz_of(|l| white.eval((d * l) as f32) as f64);
    let shortcut = rgb_to_xyz(three_line_rgb(Vec3::ONE, d));
    let e = delta_e(shortcut, exact, exact.y);
    assert!(e > 5.0, "three-line white within ΔE {e} of the exact one");
    // A line shifted out of 360–830 nm takes its whole channel with it.
    let blue_gone = three_line_rgb(Vec3::new(0.0, 0.0, 1.0), 0.4);
    assert!(blue_gone.abs().max_element() < 1e-3, "{blue_gone}");
}
