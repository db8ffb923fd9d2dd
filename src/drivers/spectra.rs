//! Spectral images out: the observed spectrum of chosen pixels, from a still's bands, as CSV
//! and as a plot, beside the closed form L′(λ′) = D⁵ L(Dλ′) (docs/physics.md §3.7) where the
//! pixel sees only a given spectrum: a spectral sky, or a surface that only emits (black, with
//! no specular layer).

use crate::error::Result;
use crate::film::{Film, NO_OBJECT, SpectralFilm};
use crate::shot::Shot;
use crate::world::World;
use crate::world::light::Emitter;
use crate::world::material::Albedo;
use crate::world::sky::Sky;
use std::path::Path;

/// One pixel's observed spectrum, band by band (W·m⁻²·sr⁻¹·nm⁻¹ for given spectra).
pub struct PixelSpectrum {
    pub pixel: (u32, u32),
    /// The pixel's mean Doppler factor.
    pub doppler: f64,
    pub values: Vec<f64>,
    /// The closed form at the pixel's D, averaged over each band, where there is one.
    pub closed_form: Option<Vec<f64>>,
}

/// The spectra of `pixels` (each within the image).
pub fn pixel_spectra(
    world: &World,
    shot: &Shot,
    film: &Film,
    spectral: &SpectralFilm,
    pixels: &[(u32, u32)],
) -> Result<Vec<PixelSpectrum>> {
    let count = spectral.bands.count as usize;
    pixels
        .iter()
        .map(|&(x, y)| {
            if x >= film.width || y >= film.height {
                return Err(crate::error::Error::Option {
                    option: "--spectrum-at",
                    message: format!(
                        "pixel {x},{y} is outside the {} × {} image",
                        film.width, film.height
                    ),
                });
            }
            let i = film.index(x, y);
            let doppler = film.doppler[i] as f64;
            let closed_form = seen_spectrum(world, film.object[i]).map(|id| {
                let s = &world.spectra[id.0 as usize];
                let transfer = |lambda: f64| closed_form(shot, s, doppler, lambda);
                (0..spectral.bands.count)
                    .map(|b| band_mean(&spectral.bands, b, &transfer))
                    .collect()
            });
            Ok(PixelSpectrum {
                pixel: (x, y),
                doppler,
                values: spectral.values[i * count..(i + 1) * count]
                    .iter()
                    .map(|&v| v as f64)
                    .collect(),
                closed_form,
            })
        })
        .collect()
}

/// L′(λ′) of a given spectrum seen with Doppler factor `d`, by the shot's effects.
fn closed_form(shot: &Shot, s: &crate::spectrum::Spectrum, d: f64, lambda: f64) -> f64 {
    let e = shot.effects();
    let moving = !shot.observer().is_identity();
    let shift = e.doppler && moving;
    let source = if shift { d * lambda } else { lambda };
    let power = match (e.headlight && moving, shift) {
        (true, true) => 5,
        (true, false) => 4,
        (false, _) => 0,
    };
    d.powi(power) * s.eval(source)
}

/// The mean of `f` over band `b`, by the midpoint rule on 64 points.
fn band_mean(bands: &crate::film::SpectralBands, b: u32, f: &dyn Fn(f64) -> f64) -> f64 {
    let lo = bands.lo_nm + b as f64 * bands.width();
    (0..64)
        .map(|k| f(lo + (k as f64 + 0.5) * bands.width() / 64.0))
        .sum::<f64>()
        / 64.0
}

/// The given spectrum a pixel sees alone: the sky's, or a static emitting-only surface's.
fn seen_spectrum(world: &World, object: u32) -> Option<crate::spectrum::SpectrumId> {
    if object == NO_OBJECT {
        return match world.sky {
            Sky::Spectral(Emitter::Spectrum { id, .. }) => Some(id),
            _ => None,
        };
    }
    let g = &world.geometry;
    let attr = g.attributes.iter().find(|a| a.object == object)?;
    let m = g.materials.get(attr.material as usize)?;
    let black = matches!(m.albedo, Albedo::Constant(c) if c == glam::Vec3::ZERO);
    (black && m.spectra.albedo.is_none() && m.specular.f0 == 0.0)
        .then_some(m.spectra.emission)
        .flatten()
}

/// Writes `path`: a header, then one row per band: its centre (nm) and each pixel's value
/// (and closed form, where there is one).
pub fn write_csv(path: &Path, spectral: &SpectralFilm, spectra: &[PixelSpectrum]) -> Result<()> {
    let mut text = String::from("wavelength_nm");
    for s in spectra {
        let (x, y) = s.pixel;
        text.push_str(&format!(",pixel_{x}_{y}"));
        if s.closed_form.is_some() {
            text.push_str(&format!(",closed_form_{x}_{y}"));
        }
    }
    text.push('\n');
    for b in 0..spectral.bands.count as usize {
        text.push_str(&format!("{}", spectral.bands.center(b as u32)));
        for s in spectra {
            text.push_str(&format!(",{:e}", s.values[b]));
            if let Some(c) = &s.closed_form {
                text.push_str(&format!(",{:e}", c[b]));
            }
        }
        text.push('\n');
    }
    crate::output::write_text(path, &text)
}

/// Plots the spectra (and closed forms) as `stem.png` and `stem.svg`.
#[cfg(feature = "lab")]
pub fn plot(stem: &Path, spectral: &SpectralFilm, spectra: &[PixelSpectrum]) -> Result<()> {
    use super::plot::{Series, plot};
    let centres: Vec<f64> = (0..spectral.bands.count)
        .map(|b| spectral.bands.center(b))
        .collect();
    let mut series = Vec::new();
    for s in spectra {
        let (x, y) = s.pixel;
        let points = |v: &[f64]| centres.iter().copied().zip(v.iter().copied()).collect();
        series.push(Series {
            name: format!("pixel {x},{y} rendered (D = {:.3})", s.doppler),
            points: points(&s.values),
        });
        if let Some(c) = &s.closed_form {
            series.push(Series {
                name: format!("pixel {x},{y} closed form D⁵ L(Dλ′)"),
                points: points(c),
            });
        }
    }
    plot(
        stem,
        "Observed spectral radiance",
        ("camera-frame wavelength λ′ (nm)", "L′ (W·m⁻²·sr⁻¹·nm⁻¹)"),
        &series,
        &[],
        None,
        false,
    )
}

/// Writes the spectra of `pixels` of a spectral still as `STEM.csv` and, with the lab, its
/// plot `STEM.png` and `STEM.svg`; returns the CSV's path.
pub fn write(
    world: &World,
    shot: &Shot,
    still: &super::still::Still,
    spectral: &SpectralFilm,
    pixels: &[(u32, u32)],
    stem: &Path,
) -> Result<std::path::PathBuf> {
    let spectra = pixel_spectra(world, shot, &still.film, spectral, pixels)?;
    let with = |ext: &str| {
        let mut name = stem.as_os_str().to_owned();
        name.push(ext);
        std::path::PathBuf::from(name)
    };
    let csv = with(".csv");
    write_csv(&csv, spectral, &spectra)?;
    #[cfg(feature = "lab")]
    // The plot replaces its stem's extension: `.plot` makes that `STEM.png`.
    plot(&with(".plot"), spectral, &spectra)?;
    Ok(csv)
}
