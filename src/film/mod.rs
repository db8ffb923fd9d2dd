//! The film: per-pixel linear radiance and the science layers, filled in parallel row bands.

mod layers;

use glam::Vec3;
pub use layers::{LAYERS, Layer};

/// A rendered image with its layers, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    /// Mean linear RGB radiance over the pixel's samples (box filter).
    pub color: Vec<Vec3>,
    /// Mean world-frame distance to the visible surface over the samples that hit one;
    /// [`NO_SURFACE`] where every sample saw the sky.
    pub depth: Vec<f32>,
    /// Mean Doppler factor D = ν_observed/ν_emitted over the pixel's samples.
    pub doppler: Vec<f32>,
    /// Normalised mean world-frame viewing direction (camera toward scene) of the samples.
    pub direction: Vec<Vec3>,
    /// The object the pixel's first sample hit ([`NO_OBJECT`] for sky): static objects are
    /// numbered first, then the moving ones.
    pub object: Vec<u32>,
    /// Mean base colour (linear RGB) of the surfaces the samples hit (0 for sky).
    pub albedo: Vec<Vec3>,
    /// Normalised mean shading normal of the surfaces hit, in each surface's own rest frame
    /// (the world frame for static geometry; 0 for sky).
    pub normal: Vec<Vec3>,
    /// The variance of `color` as an estimate: the samples' variance over their number
    /// (0 for a single sample).
    pub variance: Vec<Vec3>,
    /// Samples taken in each pixel (all equal unless sampling was adaptive).
    pub samples: Vec<u32>,
}

/// The object id of a pixel that saw only sky.
pub const NO_OBJECT: u32 = u32::MAX;

/// The depth of a pixel that saw only sky: the largest f32 rather than +∞, so that layers stay
/// finite and any threshold test (`depth < far`) still works.
pub const NO_SURFACE: f32 = f32::MAX;

/// Bytes of memory a film (and its 8-bit copy) needs per pixel, for up-front limits: four
/// bytes a channel of every layer, and four of the 8-bit picture.
pub const BYTES_PER_PIXEL: u64 = layers::channel_count() * 4 + 4;

/// Everything one pixel accumulates over its samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSum {
    pub color: Vec3,
    /// Sum of the squared sample colours (for the variance).
    pub color2: Vec3,
    pub depth: f64,
    pub hits: u32,
    pub doppler: f64,
    pub direction: Vec3,
    /// The first sample's object (`None` until a sample has been taken, then `NO_OBJECT` for
    /// sky).
    pub object: Option<u32>,
    pub albedo: Vec3,
    pub normal: Vec3,
}

impl Film {
    /// A black film.
    pub fn new(width: u32, height: u32) -> Film {
        let n = width as usize * height as usize;
        Film {
            width,
            height,
            color: filled(n, Vec3::ZERO),
            depth: filled(n, NO_SURFACE),
            doppler: filled(n, 1.0),
            direction: filled(n, Vec3::ZERO),
            object: filled(n, NO_OBJECT),
            albedo: filled(n, Vec3::ZERO),
            normal: filled(n, Vec3::ZERO),
            variance: filled(n, Vec3::ZERO),
            samples: filled(n, 0),
        }
    }

    /// Index of pixel (x, y).
    #[inline]
    pub fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }
}

/// `n` copies of `v`, written by rayon's threads: a 1920 × 1080 film is 160 MB, whose filling
/// (and first touch of its pages) on one thread was a tenth of a 16-thread render's time.
fn filled<T: Copy + Send + Sync>(n: usize, v: T) -> Vec<T> {
    use rayon::iter::{IndexedParallelIterator, repeat_n};
    let mut out = Vec::with_capacity(n);
    repeat_n(v, n).collect_into_vec(&mut out);
    out
}

/// Which of a film's layers a render fills.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layers {
    /// Every layer: a still, whose EXR holds depth, direction, object, albedo, normal and
    /// variance beside the colour.
    All,
    /// What a picture on screen shows: colour, D (the HUD's range) and the sample count. The
    /// other layers keep the values they had. The viewer's moving frames, where writing the
    /// rest was a twentieth of a frame's instructions.
    Shown,
}

/// One band of rows of a film, borrowed mutably so that bands can be filled in parallel.
pub struct Band<'a> {
    pub first_row: u32,
    pub color: &'a mut [Vec3],
    pub depth: &'a mut [f32],
    pub doppler: &'a mut [f32],
    pub direction: &'a mut [Vec3],
    pub object: &'a mut [u32],
    pub albedo: &'a mut [Vec3],
    pub normal: &'a mut [Vec3],
    pub variance: &'a mut [Vec3],
    pub samples: &'a mut [u32],
}

impl Band<'_> {
    /// Stores the mean of `sum` over `samples` at offset `i` of the band (`inv_samples` is
    /// 1/samples, hoisted out of the pixel loop). Values are saturated to the f32 range so that
    /// no valid input produces ±∞ radiance or D.
    #[inline]
    pub fn store(&mut self, i: usize, sum: &PixelSum, samples: u32, inv_samples: f64) {
        self.store_shown(i, sum, samples, inv_samples);
        self.depth[i] = match sum.hits {
            0 => NO_SURFACE,
            h if h == samples => (sum.depth * inv_samples) as f32,
            h => (sum.depth / h as f64) as f32,
        };
        // One sample's direction is already unit length.
        self.direction[i] = if samples == 1 {
            sum.direction
        } else {
            sum.direction.normalize_or_zero()
        };
        self.object[i] = sum.object.unwrap_or(NO_OBJECT);
        self.albedo[i] = sum.albedo * inv_samples as f32;
        self.normal[i] = sum.normal.normalize_or_zero();
        self.variance[i] = variance_of_mean(sum.color, sum.color2, samples);
    }

    /// The layers of [`Layers::Shown`]: colour, D and the sample count.
    #[inline]
    fn store_shown(&mut self, i: usize, sum: &PixelSum, samples: u32, inv_samples: f64) {
        self.color[i] = (sum.color * inv_samples as f32).min(Vec3::splat(f32::MAX));
        self.doppler[i] = ((sum.doppler * inv_samples) as f32).min(f32::MAX);
        self.samples[i] = samples;
    }

    /// [`Band::store`] of the layers `layers` names: all of them, or the shown ones only, with
    /// the same values.
    #[inline]
    pub fn store_layers(
        &mut self,
        layers: Layers,
        i: usize,
        sum: &PixelSum,
        samples: u32,
        inv_samples: f64,
    ) {
        match layers {
            Layers::All => self.store(i, sum, samples, inv_samples),
            Layers::Shown => self.store_shown(i, sum, samples, inv_samples),
        }
    }
}

impl Film {
    /// Splits the film into bands of `rows` rows each (the last may be shorter).
    pub fn bands(&mut self, rows: u32) -> Vec<Band<'_>> {
        let stride = rows as usize * self.width as usize;
        let mut color = self.color.chunks_mut(stride);
        let mut depth = self.depth.chunks_mut(stride);
        let mut doppler = self.doppler.chunks_mut(stride);
        let mut direction = self.direction.chunks_mut(stride);
        let mut object = self.object.chunks_mut(stride);
        let mut albedo = self.albedo.chunks_mut(stride);
        let mut normal = self.normal.chunks_mut(stride);
        let mut variance = self.variance.chunks_mut(stride);
        let mut samples = self.samples.chunks_mut(stride);
        let mut bands = Vec::new();
        // Every layer has one entry per pixel, so the chunks run out together.
        for (k, c) in color.by_ref().enumerate() {
            let (Some(d), Some(dp), Some(dir), Some(o), Some(a), Some(n), Some(v), Some(sm)) = (
                depth.next(),
                doppler.next(),
                direction.next(),
                object.next(),
                albedo.next(),
                normal.next(),
                variance.next(),
                samples.next(),
            ) else {
                break;
            };
            bands.push(Band {
                first_row: k as u32 * rows,
                color: c,
                depth: d,
                doppler: dp,
                direction: dir,
                object: o,
                albedo: a,
                normal: n,
                variance: v,
                samples: sm,
            });
        }
        bands
    }
}

/// The variance of the mean of `n` samples with sum `sum` and sum of squares `sum2`:
/// (Σx² − (Σx)²/n) / (n (n − 1)), in f64 (the difference cancels), 0 for n ≤ 1.
pub fn variance_of_mean(sum: Vec3, sum2: Vec3, n: u32) -> Vec3 {
    if n <= 1 {
        return Vec3::ZERO;
    }
    let n = n as f64;
    let (s, s2) = (sum.as_dvec3(), sum2.as_dvec3());
    ((s2 - s * s / n) / (n * (n - 1.0)))
        .max(glam::DVec3::ZERO)
        .as_vec3()
        .min(Vec3::splat(f32::MAX))
}

/// The per-pixel state of a progressive render.
#[derive(Clone, Debug, PartialEq)]
pub struct Accumulation {
    pub width: u32,
    pub height: u32,
    pub sums: Vec<PixelSum>,
    /// Samples taken so far in each pixel.
    pub samples: Vec<u32>,
}

impl Accumulation {
    /// No samples yet.
    pub fn new(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize;
        Accumulation {
            width,
            height,
            sums: vec![PixelSum::default(); n],
            samples: vec![0; n],
        }
    }

    /// The image so far: per-pixel means and layers, as `render::render` makes them.
    pub fn film(&self) -> Film {
        let mut film = Film::new(self.width, self.height);
        let width = self.width as usize;
        // One band of every row: the values do not depend on how the film is split.
        for (k, band) in film.bands(self.height.max(1)).iter_mut().enumerate() {
            let first = k * self.height as usize * width;
            for i in 0..band.color.len() {
                let n = self.samples[first + i];
                if n > 0 {
                    band.store(i, &self.sums[first + i], n, 1.0 / n as f64);
                }
            }
        }
        film
    }

    /// The fewest samples any pixel has.
    pub fn min_samples(&self) -> u32 {
        self.samples.iter().copied().min().unwrap_or(0)
    }

    /// All samples taken.
    pub fn total_samples(&self) -> u64 {
        self.samples.iter().map(|&n| n as u64).sum()
    }
}

/// Bands of camera-frame wavelength for spectral images: `count` equal bands over
/// [`lo_nm`, `hi_nm`), within the visible range the packets sample (360–830 nm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectralBands {
    pub lo_nm: f64,
    pub hi_nm: f64,
    pub count: u32,
}

impl SpectralBands {
    /// Bands within 360–830 nm, at least one and at most 470 (1 nm each).
    pub fn new(lo_nm: f64, hi_nm: f64, count: u32) -> Result<SpectralBands, String> {
        let (min, max) = (
            crate::spectrum::LAMBDA_MIN as f64,
            crate::spectrum::LAMBDA_MAX as f64,
        );
        if !(lo_nm >= min && hi_nm <= max && lo_nm < hi_nm) {
            return Err(format!(
                "the bands' range {lo_nm}–{hi_nm} nm must be an interval within {min}–{max} nm"
            ));
        }
        if count == 0 || count > 470 {
            return Err(format!("{count} bands: give 1 to 470"));
        }
        Ok(SpectralBands {
            lo_nm,
            hi_nm,
            count,
        })
    }

    /// Each band's width, nm.
    pub fn width(&self) -> f64 {
        (self.hi_nm - self.lo_nm) / self.count as f64
    }

    /// The centre of band `b`, nm.
    pub fn center(&self, b: u32) -> f64 {
        self.lo_nm + (b as f64 + 0.5) * self.width()
    }

    /// The band holding `lambda_nm`, if any.
    #[inline]
    pub fn index(&self, lambda_nm: f64) -> Option<usize> {
        let x = (lambda_nm - self.lo_nm) / self.width();
        (x >= 0.0 && x < self.count as f64).then_some(x as usize)
    }
}

/// The observed spectral radiance of every pixel in bands: band `b` of pixel `i` at
/// `values[i · count + b]`, the mean over the band (per nm) and over the pixel's samples.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralFilm {
    pub bands: SpectralBands,
    pub values: Vec<f32>,
}
