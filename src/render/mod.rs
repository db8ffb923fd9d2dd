//! Rendering: row bands of the film in parallel (rayon), a deterministic stratified sampler
//! per pixel, and the [`Integrator`] per sample.

mod bsdf;
pub mod integrator;
pub mod progressive;
mod radiometry;
pub mod sampler;
mod stars;

use crate::error::{Error, Result};
use crate::film::{BYTES_PER_PIXEL, Layers, PixelSum};
pub use crate::film::{Film, NO_OBJECT, NO_SURFACE, SpectralBands, SpectralFilm};
use crate::shot::{Shading, Shot};
use crate::world::World;
pub use integrator::{CameraMap, Integrator, TechniqueGeometry};
use rayon::prelude::*;
use sampler::PixelSampler;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Rows per parallel work item. One: on 16 threads the last bands of a frame decide when it
/// ends, and a 960 × 540 moving frame of the viewer took 8–13 % less time with bands of one
/// row than of four (a 1920 × 1080 render 5–11 % less; docs/benchmarks-log.md, on the lent 16-core
/// machine), with no loss on two cores: coherence between rows did not pay for the wait.
pub(crate) const BAND_ROWS: u32 = 1;

/// Renders `shot` of `world` on rayon's current thread pool. `progress(done, total)` is called
/// from worker threads as bands finish. The result depends only on the world and the shot (and
/// its seed), not on the number of threads.
pub fn render(
    world: &World,
    shot: &Shot,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Film> {
    let cam = shot.camera();
    check_memory(cam.width, cam.height)?;
    let mut film = Film::new(cam.width, cam.height);
    render_with(&Integrator::new(world, shot), &mut film, progress);
    Ok(film)
}

/// Renders `shot` of `world` into `film`, which must have the camera's size (every pixel is
/// overwritten), so that a sequence of frames can reuse one allocation; a film of another size
/// is refused.
pub fn render_into(
    world: &World,
    shot: &Shot,
    film: &mut Film,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<()> {
    render_layers_into(world, shot, film, Layers::All, progress)
}

/// [`render_into`] filling only the layers a picture shows ([`Layers::Shown`]): the viewer's
/// moving frames, with the same colour and D bit for bit.
pub fn render_shown_into(world: &World, shot: &Shot, film: &mut Film) -> Result<()> {
    render_layers_into(world, shot, film, Layers::Shown, &|_, _| {})
}

/// The two above: `layers` of `film` (checked to be the camera's size) from one render.
fn render_layers_into(
    world: &World,
    shot: &Shot,
    film: &mut Film,
    layers: Layers,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<()> {
    check_size(shot, film)?;
    render_at(
        &Integrator::new(world, shot),
        film,
        (0, 0),
        layers,
        progress,
    );
    Ok(())
}

/// Refuses a film of another size than the shot's camera.
fn check_size(shot: &Shot, film: &Film) -> Result<()> {
    let cam = shot.camera();
    if film.width != cam.width || film.height != cam.height {
        return Err(Error::Option {
            option: "image size",
            message: format!(
                "a {}×{} film for a {}×{} camera",
                film.width, film.height, cam.width, cam.height
            ),
        });
    }
    Ok(())
}

/// Renders with a prepared integrator (e.g. one that sees an emulated technique's geometry)
/// into a film of its shot's camera size.
pub fn render_with(
    integrator: &Integrator,
    film: &mut Film,
    progress: &(dyn Fn(usize, usize) + Sync),
) {
    render_at(integrator, film, (0, 0), Layers::All, progress);
}

/// The pixels `bounds` of the image of `shot` of `world` (a tile): a film of the window's
/// size whose every value is the whole image's at that pixel, bit for bit (a pixel's samples
/// depend only on the scene, the seed and the pixel).
pub fn render_window(
    world: &World,
    shot: &Shot,
    bounds: PixelBounds,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Film> {
    let cam = shot.camera();
    bounds.check_within(cam.width, cam.height)?;
    let (w, h) = (bounds.x1 - bounds.x0, bounds.y1 - bounds.y0);
    check_memory(w, h)?;
    let mut film = Film::new(w, h);
    render_at(
        &Integrator::new(world, shot),
        &mut film,
        (bounds.x0, bounds.y0),
        Layers::All,
        progress,
    );
    Ok(film)
}

/// A window of the image's pixels, half-open: columns x0..x1, rows y0..y1 (pbrt-v4's
/// `--pixelbounds`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelBounds {
    pub x0: u32,
    pub x1: u32,
    pub y0: u32,
    pub y1: u32,
}

impl PixelBounds {
    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// Refuses a window that is empty or leaves a `width` × `height` image.
    pub fn check_within(&self, width: u32, height: u32) -> Result<()> {
        if self.x1 > width || self.y1 > height || self.is_empty() {
            return Err(Error::Option {
                option: "--pixel-bounds",
                message: format!(
                    "{self} is not a non-empty window of the {width} × {height} image"
                ),
            });
        }
        Ok(())
    }
}

impl std::fmt::Display for PixelBounds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{},{},{}", self.x0, self.x1, self.y0, self.y1)
    }
}

/// Renders the image's pixels from `origin` on into `film` (the whole image from (0, 0)),
/// filling its layers `layers`.
fn render_at(
    integrator: &Integrator,
    film: &mut Film,
    origin: (u32, u32),
    layers: Layers,
    progress: &(dyn Fn(usize, usize) + Sync),
) {
    let shot = integrator.shot();
    let cam = shot.camera();
    let rays = cam.rays();
    let spp = shot.settings().spp;
    let inv_spp = 1.0 / spp as f64;
    let width = film.width;
    let mut bands = film.bands(BAND_ROWS);
    let total = bands.len();
    let done = AtomicUsize::new(0);
    bands.par_iter_mut().for_each(|band| {
        let rows = (band.color.len() / width as usize) as u32;
        for dy in 0..rows {
            let y = band.first_row + dy;
            for x in 0..width {
                let mut sum = PixelSum::default();
                let pixel = (origin.0 + x, origin.1 + y);
                sample_pixel(integrator, &rays, pixel, 0..spp, &mut sum);
                band.store_layers(layers, (dy * width + x) as usize, &sum, spp, inv_spp);
            }
        }
        progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
    });
    drop(bands);
    finish_window(integrator, film, origin);
}

/// Renders `shot` of `world` spectrally (whatever its effects call for) with the observed
/// spectral radiance of every pixel in `bands` beside the film: each band the mean over its
/// wavelengths, per nm, of the same samples that make the colour (docs/physics.md §3.7). The
/// stars, splatted after tracing, are in the colour only.
pub fn render_spectral(
    world: &World,
    shot: &Shot,
    bands: SpectralBands,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(Film, SpectralFilm)> {
    let cam = shot.camera();
    check_memory(cam.width, cam.height)?;
    let pixels = cam.width as u64 * cam.height as u64;
    crate::memory::check(
        &format!(
            "{} spectral bands of a {} × {} image",
            bands.count, cam.width, cam.height
        ),
        pixels * bands.count as u64 * 4,
    )
    .map_err(|message| Error::Option {
        option: "--spectral-bins",
        message: format!("{message}; ask for fewer bands or a smaller image"),
    })?;
    let mut shot = shot.clone();
    let settings = crate::shot::RenderSettings {
        spectral: true,
        ..*shot.settings()
    };
    shot.set_settings(settings)
        .map_err(|message| Error::Option {
            option: "--spectral-bins",
            message,
        })?;
    let integrator = Integrator::new(world, &shot);
    let mut film = Film::new(cam.width, cam.height);
    let count = bands.count as usize;
    let mut values = vec![0f32; pixels as usize * count];
    let spp = shot.settings().spp;
    let inv_spp = 1.0 / spp as f64;
    let inv = inv_spp / bands.width();
    let rays = cam.rays();
    let width = film.width;
    let mut film_bands = film.bands(BAND_ROWS);
    let total = film_bands.len();
    let done = AtomicUsize::new(0);
    let chunk = (BAND_ROWS * width) as usize * count;
    film_bands
        .par_iter_mut()
        .zip(values.par_chunks_mut(chunk))
        .for_each(|(band, out)| {
            let rows = (band.color.len() / width as usize) as u32;
            let mut scratch = vec![0f64; count];
            for dy in 0..rows {
                let y = band.first_row + dy;
                for x in 0..width {
                    let mut sum = PixelSum::default();
                    scratch.iter_mut().for_each(|v| *v = 0.0);
                    let mut sink = integrator::BandSum {
                        bands,
                        sum: &mut scratch,
                    };
                    sample_pixel_into(
                        &integrator,
                        &rays,
                        (x, y),
                        0..spp,
                        &mut sum,
                        Some(&mut sink),
                    );
                    let i = (dy * width + x) as usize;
                    band.store(i, &sum, spp, inv_spp);
                    for (o, v) in out[i * count..(i + 1) * count].iter_mut().zip(&scratch) {
                        *o = ((v * inv) as f32).min(f32::MAX);
                    }
                }
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
        });
    drop(film_bands);
    finish_window(&integrator, &mut film, (0, 0));
    Ok((film, SpectralFilm { bands, values }))
}

/// What is added to a film after its pixels are sampled: the stars, point sources splatted
/// with their exact flux.
pub fn finish(integrator: &Integrator, film: &mut Film) {
    finish_window(integrator, film, (0, 0));
}

/// [`finish`] of a film holding the image's pixels from `origin` on (a tile).
pub fn finish_window(integrator: &Integrator, film: &mut Film, origin: (u32, u32)) {
    let (world, shot) = (integrator.world(), integrator.shot());
    if !world.stars.is_empty() && shot.visible().stars && shot.settings().shading != Shading::None {
        stars::splat(world, shot, integrator, film, origin);
    }
}

/// Adds samples `samples` (in order) of pixel `(x, y)` to `sum`: each a sub-pixel position
/// drawn through the scene's pixel filter, a camera ray and its integrator sample. A sample's
/// value depends only on the seed, the pixel and its index, so any split of the samples into
/// passes sums to the same bits.
#[inline]
pub(crate) fn sample_pixel(
    integrator: &Integrator,
    rays: &crate::camera::PinholeRays,
    pixel: (u32, u32),
    samples: std::ops::Range<u32>,
    sum: &mut PixelSum,
) {
    sample_pixel_into(integrator, rays, pixel, samples, sum, None);
}

/// [`sample_pixel`], adding the samples' spectra to `bands` too, if given.
#[inline]
fn sample_pixel_into(
    integrator: &Integrator,
    rays: &crate::camera::PinholeRays,
    (x, y): (u32, u32),
    samples: std::ops::Range<u32>,
    sum: &mut PixelSum,
    mut bands: Option<&mut integrator::BandSum>,
) {
    let settings = integrator.shot().settings();
    let width = integrator.shot().camera().width;
    let sampler = PixelSampler::new(settings.seed, y as u64 * width as u64 + x as u64);
    let filter = settings.filter;
    for s in samples {
        let (jx, jy) = sampler.pixel(s);
        let (jx, jy) = (filter.position(jx), filter.position(jy));
        let dir = rays.direction(x as f64 + jx, y as f64 + jy);
        integrator.sample_into(dir, &sampler, s, sum, bands.as_deref_mut());
    }
}

/// Refuses images whose film would not fit in the memory budget, before allocating anything.
pub(crate) fn check_memory(width: u32, height: u32) -> Result<()> {
    let need = width as u64 * height as u64 * BYTES_PER_PIXEL;
    crate::memory::check(&format!("a {width} × {height} film"), need).map_err(|message| {
        Error::Option {
            option: "image size",
            message: format!("{message}; render a smaller image"),
        }
    })
}
