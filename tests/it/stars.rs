//! The star sky: a star appears where the aberration formula puts it, with the flux of a
//! point source (D² bolometric, D³ F_λ(Dλ′) spectrally, docs/physics.md §2), and a moving
//! observer's sky has no "starbow" ring (McKinley & Doherty 1979).

use crate::common;

use glam::DVec3;
use terrell::relativity::{Boost, WorldDir};
use terrell::spectrum::blackbody::{planck, xyz_of};
use terrell::world::stars::{direction, temperature_from_bv};

/// A black sky, one star of V = 2 at (ra, dec), camera at the origin looking along −Z
/// (fov 40°, 201 × 201), observer moving along −Z.
fn one_star(ra: f64, dec: f64, beta: f64, effects: &str) -> terrell::Loaded {
    looking(ra, dec, beta, effects, DVec3::new(0.0, 0.0, -1.0))
}

/// The same, with the camera looking along `look`.
fn looking(ra: f64, dec: f64, beta: f64, effects: &str, look: DVec3) -> terrell::Loaded {
    common::scene(&format!(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [{}, {}, {}]\nfov_deg = 40.0\nwidth = 201\nheight = 201\n\
         [observer]\nbeta = {beta}\ndirection = [0.0, 0.0, -1.0]\n[effects]\n{effects}\n\
         [render]\nspp = 1\n[sky.uniform]\nradiance = [0.0, 0.0, 0.0]\n\
         [stars]\ncatalogue = \"builtin\"\nmagnitude_limit = -10.0\n\
         [[star]]\nra_deg = {ra}\ndec_deg = {dec}\nmagnitude = 2.0\nbv = 0.3\n",
        look.x, look.y, look.z
    ))
}

/// (centroid x, centroid y, total irradiance Y) of the splat, with the pixel solid angle at
/// the image centre's scale: Σ L·Ω.
fn measure(s: &terrell::Loaded) -> (f64, f64, f64) {
    let film = common::render(s);
    let pixel = 2.0 * s.shot.camera().tan_half_fov / 201.0;
    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
    let mut cos3 = 0.0;
    for y in 0..201u32 {
        for x in 0..201u32 {
            let c = film.color[film.index(x, y)];
            // Luminance Y of linear sRGB.
            let l = (0.212_6 * c.x + 0.715_2 * c.y + 0.072_2 * c.z) as f64;
            if l > 0.0 {
                sx += l * (x as f64 + 0.5);
                sy += l * (y as f64 + 0.5);
                sw += l;
                // Cosine to the optical axis, in camera coordinates.
                let d = s
                    .shot
                    .camera()
                    .direction(x as f64 + 0.5, y as f64 + 0.5)
                    .get();
                cos3 = (-(s.shot.camera().observer_from_camera.transpose() * d).z).powi(3);
            }
        }
    }
    assert!(sw > 0.0, "the star is not in the image");
    (sx / sw, sy / sw, sw * pixel * pixel * cos3)
}

#[test]
fn a_star_appears_at_its_aberrated_position_with_the_point_source_flux() {
    // A star 30° from the motion (world frame), azimuth 0.4.
    let (theta, phi) = (30f64.to_radians(), 0.4f64);
    let world = DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        -theta.cos(),
    );
    let dec = world.y.asin().to_degrees();
    let ra = world.x.atan2(-world.z).to_degrees();
    assert!((direction(ra, dec) - world).length() < 1e-12);
    for &beta in &[0.5, 0.9] {
        let eta = f64::atanh(beta);
        let theta_obs = 2.0 * ((-eta).exp() * (theta / 2.0).tan()).atan();
        let f = 100.5 / 20f64.to_radians().tan();
        let expected = (
            100.5 + f * theta_obs.tan() * phi.cos(),
            100.5 - f * theta_obs.tan() * phi.sin(),
        );
        // At rest the camera looks at the star (at 30° it is outside the 40° field).
        let rest = measure(&looking(ra, dec, 0.0, "headlight = true", world));
        let moving = measure(&one_star(ra, dec, beta, "headlight = true"));
        let err = ((moving.0 - expected.0).powi(2) + (moving.1 - expected.1).powi(2)).sqrt();
        assert!(
            err < 0.5,
            "β={beta}: star at ({:.2}, {:.2}), expected {expected:?}",
            moving.0,
            moving.1
        );
        // Bolometric point-source flux: F′ = D² F (docs/physics.md §2, T7).
        let d = Boost::from_beta(DVec3::new(0.0, 0.0, -1.0), beta)
            .unwrap()
            .doppler_world(WorldDir::new(world).unwrap());
        let ratio = moving.2 / rest.2;
        assert!(
            (ratio / (d * d) - 1.0).abs() < 0.02,
            "β={beta}: flux ratio {ratio}, D² = {}",
            d * d
        );
    }
}

#[test]
fn spectral_star_flux_is_d_cubed_at_the_shifted_wavelength() {
    // F′_λ(λ′) = D³ F_λ(Dλ′): for a blackbody star of flux s·B(λ, T), that is s·D⁻²·B(λ′, DT).
    let world = DVec3::new(0.0, 0.3, -1.0).normalize();
    let (ra, dec) = (
        world.x.atan2(-world.z).to_degrees(),
        world.y.asin().to_degrees(),
    );
    let beta = 0.8;
    let s = one_star(ra, dec, beta, "headlight = true\ndoppler = true");
    let (_, _, y) = measure(&s);
    let t = temperature_from_bv(0.3);
    let scale = 10f64.powf(-0.8) / planck(550.0, t);
    let d = s
        .shot
        .observer()
        .doppler_world(WorldDir::new(world).unwrap());
    let expected = xyz_of(|l| scale * d.powi(-2) * planck(l, d * t)).y;
    assert!(
        (y / expected - 1.0).abs() < 0.02,
        "Y {y} vs {expected} (D = {d})"
    );
}

#[test]
fn no_starbow_at_any_speed() {
    // McKinley & Doherty: the brightness of a uniform star field per observer steradian is
    // (density D²) × (flux D²) = D⁴ of the rest value — monotone in the angle from the motion,
    // so no ring. A uniform synthetic field of equal stars, binned in observer angle.
    let n = 200_000;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let field: Vec<DVec3> = (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            DVec3::new(
                r * (golden * i as f64).cos(),
                r * (golden * i as f64).sin(),
                z,
            )
        })
        .collect();
    for &beta in &[0.5, 0.9, 0.99] {
        let b = Boost::from_beta(DVec3::Z, beta).unwrap();
        let bins = 18;
        let mut flux = vec![0.0; bins];
        for &d in &field {
            let (obs, dop) = b.world_to_observer(WorldDir::new_unchecked(d));
            let th = obs.get().z.clamp(-1.0, 1.0).acos();
            flux[((th / std::f64::consts::PI * bins as f64) as usize).min(bins - 1)] += dop * dop;
        }
        // Per steradian: divide by each annulus's solid angle.
        let per_sr: Vec<f64> = (0..bins)
            .map(|k| {
                let (a, c) = (
                    k as f64 * std::f64::consts::PI / bins as f64,
                    (k + 1) as f64 * std::f64::consts::PI / bins as f64,
                );
                flux[k] / (2.0 * std::f64::consts::PI * (a.cos() - c.cos()))
            })
            .collect();
        // Monotone, to the sampling noise of the sparse backward bins (2 %).
        assert!(
            per_sr.windows(2).all(|w| w[0] >= 0.98 * w[1]),
            "β={beta}: a ring: {per_sr:?}"
        );
        // And it is D⁴ at the bin centres (to the binning and sampling accuracy).
        for (k, &v) in per_sr.iter().enumerate() {
            let th = (k as f64 + 0.5) * std::f64::consts::PI / bins as f64;
            let rest = n as f64 / (4.0 * std::f64::consts::PI);
            // Bins are 10° wide: compare with D⁴ averaged over the annulus, not at its centre.
            let (a, c) = (
                k as f64 * std::f64::consts::PI / bins as f64,
                (k + 1) as f64 * std::f64::consts::PI / bins as f64,
            );
            let mean_d4 = (0..100)
                .map(|j| {
                    let t = a + (j as f64 + 0.5) / 100.0 * (c - a);
                    let d = 1.0 / (b.gamma() * (1.0 - beta * t.cos()));
                    d.powi(4) * t.sin()
                })
                .sum::<f64>()
                / (0..100)
                    .map(|j| (a + (j as f64 + 0.5) / 100.0 * (c - a)).sin())
                    .sum::<f64>();
            assert!(
                (v / (rest * mean_d4) - 1.0).abs() < 0.1,
                "β={beta}, θ′={th}: {v} vs {}",
                rest * mean_d4
            );
        }
    }
}

#[test]
fn the_built_in_catalogue_renders_and_hidden_stars_stay_hidden() {
    let mut s = terrell::Loaded::open("stars").unwrap();
    s.shot.set_size(96, 54).unwrap();
    let film = common::render(&s);
    let lit = film.color.iter().filter(|c| c.max_element() > 0.0).count();
    assert!(lit > 20, "only {lit} pixels show stars");
    // A wall in front of the camera hides them all.
    let walled = common::scene(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.994, -0.017, -0.108]\nwidth = 32\nheight = 18\n\
         [render]\nspp = 1\nsky_samples = 0\n[sky.uniform]\nradiance = [0.0, 0.0, 0.0]\n[stars]\n\
         [[cuboid]]\nsize = [1.0, 100.0, 100.0]\ntransform = { position = [5.0, 0.0, 0.0] }\n\
         material = { albedo = [0.0, 0.0, 0.0] }\n",
    );
    assert!(
        common::render(&walled)
            .color
            .iter()
            .all(|c| c.max_element() == 0.0)
    );
}
