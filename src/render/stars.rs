//! Stars are point sources: no ray finds them, so after the image is traced each visible star
//! is projected through the relativistic camera and splatted onto the film, its flux spread
//! bilinearly over the four nearest pixel centres (flux-conserving, so a star drifting across
//! pixels does not twinkle; docs/physics.md T3/T7: flux per star D², star density per observer
//! steradian D², so no "starbow" ring can appear).

use super::integrator::{CameraMap, Integrator, Transfer};
use crate::film::Film;
use crate::relativity::{ObserverDir, WorldDir};
use crate::shot::Shot;
use crate::spectrum::blackbody::xyz_of;
use crate::spectrum::xyz_to_linear_srgb;
use crate::world::World;
use crate::world::light::Emitter;
use crate::world::stars::Star;
use glam::Vec3;

/// Adds every visible star of the scene to `film.color`, the film holding the image's pixels
/// from `origin` on (a tile: the stars' splats that fall on its pixels, each pixel's in the
/// same order as in the whole image, so that tiles assemble to it bit for bit).
pub fn splat(
    world: &World,
    shot: &Shot,
    integrator: &Integrator,
    film: &mut Film,
    origin: (u32, u32),
) {
    let cam = shot.camera();
    // Side of a pixel on the image plane at unit distance.
    let pixel = 2.0 * cam.tan_half_fov / cam.height as f64;
    let (w, h) = (cam.width as f64, cam.height as f64);
    for star in &world.stars {
        let world = WorldDir::new_unchecked(star.direction);
        // World → observer: where the star is seen, and the Doppler factor of its light.
        let (seen, doppler) = match integrator.map() {
            CameraMap::Aberrated(b) | CameraMap::AberratedF32(b) => b.world_to_observer(world),
            CameraMap::Classical => (
                ObserverDir::new_unchecked(star.direction),
                integrator.moving().map_or(1.0, |b| b.doppler_world(world)),
            ),
        };
        let Some((px, py)) = cam.project(seen) else {
            continue;
        };
        if !(px > -1.0 && py > -1.0 && px < w + 1.0 && py < h + 1.0) {
            continue;
        }
        // Hidden behind the scene, static or moving? (The star is at infinity along the world
        // direction.)
        if integrator.trace(star.direction).is_some() {
            continue;
        }
        let irradiance = irradiance(
            star,
            integrator.transfer(),
            doppler,
            shot.observer().gamma(),
        );
        // Solid angle of a pixel seen at angle α from the optical axis: pixel²·cos³α.
        let cos = -(cam.observer_from_camera.transpose() * seen.get()).z;
        let omega = pixel * pixel * cos * cos * cos;
        let radiance = irradiance * (1.0 / omega) as f32;
        add_bilinear(film, origin, px - 0.5, py - 0.5, radiance);
    }
}

/// The star's flux at the observer in linear sRGB, by the render's radiance transfer:
/// unchanged, × D² (bolometric point-source flux), × D²/γ (the thesis), or spectrally
/// F′_λ(λ′) = D³ F_λ(D λ′) (with the headlight) or F_λ(D λ′) (the shift alone), integrated
/// at 1 nm so that stars carry no wavelength-sampling noise.
fn irradiance(star: &Star, transfer: Transfer, d: f64, gamma: f64) -> Vec3 {
    let rgb = star.flux.rgb();
    match transfer {
        Transfer::Unchanged => rgb,
        Transfer::Bolometric => rgb * (d * d) as f32,
        Transfer::ThesisEq26 => rgb * (d * d / gamma) as f32,
        Transfer::ThreeLine { headlight } => {
            let k = if headlight { d * d } else { 1.0 };
            super::integrator::three_line_rgb(rgb, d) * k as f32
        }
        // The unshifted spectral path: the point source's bolometric D² with the headlight.
        Transfer::Spectral {
            headlight,
            shift: false,
            ..
        } => rgb * if headlight { (d * d) as f32 } else { 1.0 },
        Transfer::Spectral { headlight, .. } => match star.flux {
            Emitter::Blackbody { spectrum, .. } => {
                let k = if headlight {
                    (3.0 * d.ln()).min(700.0).exp()
                } else {
                    1.0
                };
                let xyz = xyz_of(|l| k * spectrum.eval(d * l));
                xyz_to_linear_srgb(xyz)
                    .as_vec3()
                    .clamp(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX))
            }
            other => other.rgb(),
        },
        // The shifted spectrum's hue at the unshifted flux (× D², the point-source headlight).
        Transfer::ColourOnly { headlight, .. } => {
            let k = if headlight { d * d } else { 1.0 };
            let rest = crate::color::luminance(rgb) * k as f32;
            match star.flux {
                Emitter::Blackbody { spectrum, .. } => {
                    let hue = xyz_to_linear_srgb(xyz_of(|l| spectrum.eval(d * l))).as_vec3();
                    crate::color::at_luminance(hue, rest)
                }
                other => crate::color::at_luminance(other.rgb(), rest),
            }
        }
        // The star's RGB flux upsampled and shifted (the cube map's model), × D³ with the
        // headlight: per wavelength D³ F(Dλ′), whose integral is D³ times the shifted one's.
        Transfer::SpectralOfRgb {
            headlight,
            wavelengths,
        } => {
            let k = if headlight {
                (3.0 * d.ln()).min(700.0).exp()
            } else {
                1.0
            };
            let shifted = super::integrator::spectral_shift_of_rgb(rgb, d, false, wavelengths, 0.5);
            (shifted * k as f32).clamp(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX))
        }
    }
}

/// Adds `value` at image position (x, y) in pixel-centre coordinates, bilinearly, to the
/// pixels of `film`, which holds the image's pixels from `origin` on.
fn add_bilinear(film: &mut Film, origin: (u32, u32), x: f64, y: f64, value: Vec3) {
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
    for (dx, dy, wgt) in [
        (0, 0, (1.0 - fx) * (1.0 - fy)),
        (1, 0, fx * (1.0 - fy)),
        (0, 1, (1.0 - fx) * fy),
        (1, 1, fx * fy),
    ] {
        let (xi, yi) = (
            x0 as i64 + dx - origin.0 as i64,
            y0 as i64 + dy - origin.1 as i64,
        );
        if xi >= 0 && yi >= 0 && (xi as u32) < film.width && (yi as u32) < film.height {
            let i = film.index(xi as u32, yi as u32);
            film.color[i] = (film.color[i] + value * wgt).min(Vec3::splat(f32::MAX));
        }
    }
}
