//! Image metrics: how far an approximation is from the ground truth, perceptually, in colour,
//! and in geometry. Colour metrics compare the two images as displayed (8-bit sRGB with one
//! shared exposure); geometric ones use the object-id layers.
//!
//! - the relative mean absolute error of the linear radiance, Σ|a − b| / Σ|b| over pixels and
//!   channels, and the relative RMS error √(Σ(a − b)² / Σb²): on the HDR data, before any
//!   exposure or clipping. The absolute error is the error budget's metric: a few fireflies of
//!   a bright sky in a metal dominate the squared one;
//! - HDR-FLIP on the linear images ([`hdr_flip`]: FLIP over the exposures the reference
//!   spans), mean over the image: the perceptual metric that no display exposure can hide an
//!   error from;
//! - FLIP (NVIDIA's perceptual difference, LDR, through `nv-flip`) on the display images,
//!   mean over the image;
//! - PSNR in dB on display values in [0, 1];
//! - SSIM (8 × 8 windows, the minimum over channels, through `image-compare`);
//! - CIEDE2000 mean and 95th percentile (`empfindung`), from sRGB through CIELAB (D65);
//! - the fraction of pixels whose visible object differs, and the mean distance in pixels
//!   from each object edge of one image to the nearest edge of the other (symmetric).

pub mod hdr_flip;

use crate::render::Film;
use glam::{DVec3, Vec3};

/// The numbers of one comparison.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Relative mean absolute error of the linear radiance (no tone mapping, no clipping).
    pub linear_rel_mae: f64,
    /// Relative RMS error of the linear radiance.
    pub linear_rel_rms: f64,
    /// HDR-FLIP of the linear images, mean.
    pub hdr_flip: f64,
    /// LDR FLIP of the display images, mean.
    pub flip: f64,
    pub psnr_db: f64,
    pub ssim: f64,
    pub de2000_mean: f64,
    pub de2000_p95: f64,
    /// Fraction of pixels whose visible object differs from the reference's.
    pub object_mismatch: f64,
    /// Mean edge displacement in pixels (symmetric chamfer distance between object edges).
    pub edge_displacement_px: f64,
}

impl Metrics {
    /// No comparison made (a timing-only measurement): every field NaN.
    pub fn unmeasured() -> Self {
        Metrics {
            linear_rel_mae: f64::NAN,
            linear_rel_rms: f64::NAN,
            hdr_flip: f64::NAN,
            flip: f64::NAN,
            psnr_db: f64::NAN,
            ssim: f64::NAN,
            de2000_mean: f64::NAN,
            de2000_p95: f64::NAN,
            object_mismatch: f64::NAN,
            edge_displacement_px: f64::NAN,
        }
    }
}

/// One column of the metrics tables: its name in CSV files, its heading in the printed table,
/// and how it is written. Every table of metrics (`compare`'s CSV and printout, the study's
/// CSV) is made from [`COLUMNS`].
pub struct Column {
    pub csv: &'static str,
    pub heading: &'static str,
    pub get: fn(&Metrics) -> f64,
    /// Decimals in CSV files.
    pub csv_decimals: usize,
    /// Width and decimals in the printed table.
    pub width: usize,
    pub decimals: usize,
}

/// The metric columns, in order.
pub const COLUMNS: [Column; 10] = [
    column("linear_rel_mae", "lin rMAE", |m| m.linear_rel_mae, 5, 9, 4),
    column("linear_rel_rms", "lin rRMS", |m| m.linear_rel_rms, 5, 9, 4),
    column("hdr_flip", "HDR-FLIP", |m| m.hdr_flip, 5, 8, 4),
    column("flip", "FLIP", |m| m.flip, 5, 7, 4),
    column("psnr_db", "PSNR dB", |m| m.psnr_db, 3, 8, 2),
    column("ssim", "SSIM", |m| m.ssim, 5, 6, 3),
    column("de2000_mean", "ΔE mean", |m| m.de2000_mean, 4, 8, 3),
    column("de2000_p95", "ΔE p95", |m| m.de2000_p95, 4, 8, 3),
    column(
        "object_mismatch",
        "mismatch",
        |m| m.object_mismatch,
        5,
        9,
        4,
    ),
    column(
        "edge_displacement_px",
        "edge px",
        |m| m.edge_displacement_px,
        4,
        8,
        3,
    ),
];

const fn column(
    csv: &'static str,
    heading: &'static str,
    get: fn(&Metrics) -> f64,
    csv_decimals: usize,
    width: usize,
    decimals: usize,
) -> Column {
    Column {
        csv,
        heading,
        get,
        csv_decimals,
        width,
        decimals,
    }
}

impl Metrics {
    /// The CSV header of the metric columns: `flip,psnr_db,…`.
    pub fn csv_header() -> String {
        COLUMNS.map(|c| c.csv).join(",")
    }

    /// This comparison's values as CSV fields; `None` (nothing compared) as empty fields.
    pub fn csv_fields(metrics: Option<&Metrics>) -> String {
        COLUMNS
            .iter()
            .map(|c| match metrics {
                Some(m) => format!("{:.*}", c.csv_decimals, (c.get)(m)),
                None => String::new(),
            })
            .collect::<Vec<_>>()
            .join(",")
    }

    /// The headings of the printed table, right-aligned to their widths.
    pub fn table_header() -> String {
        COLUMNS
            .iter()
            .map(|c| format!("{:>w$}", c.heading, w = c.width))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// This comparison's row of the printed table.
    pub fn table_row(&self) -> String {
        COLUMNS
            .iter()
            .map(|c| format!("{:>w$.d$}", (c.get)(self), w = c.width, d = c.decimals))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// Per-pixel error images of one comparison.
pub struct ErrorMaps {
    pub hdr_flip: Vec<f32>,
    pub flip: Vec<f32>,
    pub de2000: Vec<f32>,
    /// Per pixel, the linear colour error over the reference's mean colour length.
    pub linear: Vec<f32>,
}

/// Pixels per degree for FLIP: NVIDIA's default (a 0.7 m distant 68 cm monitor at 3840 px).
pub const FLIP_PPD: f32 = 67.0;

/// Compares `test` with `reference`, given both as 8-bit sRGB (row-major RGB) and their films
/// (for the object ids).
pub fn compare(
    reference: &Film,
    reference_srgb: &[u8],
    test: &Film,
    test_srgb: &[u8],
) -> (Metrics, ErrorMaps) {
    let (w, h) = (reference.width, reference.height);
    assert_eq!(
        (w, h),
        (test.width, test.height),
        "images of different sizes"
    );
    let flip_map = flip(reference_srgb, test_srgb, w, h);
    let flip = mean(&flip_map);
    let hdr_flip_map = hdr_flip::hdr_flip(&reference.color, &test.color, w, h);
    let de: Vec<f32> = reference_srgb
        .chunks_exact(3)
        .zip(test_srgb.chunks_exact(3))
        .map(|(a, b)| empfindung::cie00::diff(srgb8_to_lab(a), srgb8_to_lab(b)))
        .collect();
    let (linear_rel_rms, linear) = linear_error(reference, test);
    let metrics = Metrics {
        linear_rel_mae: linear_absolute_error(reference, test),
        linear_rel_rms,
        hdr_flip: mean(&hdr_flip_map),
        flip,
        psnr_db: psnr(reference_srgb, test_srgb),
        ssim: ssim(reference_srgb, test_srgb, w, h),
        de2000_mean: mean(&de),
        de2000_p95: percentile(&de, 0.95),
        object_mismatch: object_mismatch(&reference.object, &test.object),
        edge_displacement_px: edge_displacement(&reference.object, &test.object, w, h),
    };
    (
        metrics,
        ErrorMaps {
            hdr_flip: hdr_flip_map,
            flip: flip_map,
            de2000: de,
            linear,
        },
    )
}

/// The relative mean absolute error of `test`'s linear colour against `reference`'s:
/// Σ|a − b| / Σ|b| over pixels and channels.
pub fn linear_absolute_error(reference: &Film, test: &Film) -> f64 {
    let (mut err, mut norm) = (0.0f64, 0.0f64);
    for (a, b) in test.color.iter().zip(&reference.color) {
        err += (*a - *b).abs().as_dvec3().element_sum();
        norm += b.abs().as_dvec3().element_sum();
    }
    err / norm.max(f64::MIN_POSITIVE)
}

/// The relative RMS error of `test`'s linear colour against `reference`'s, and per pixel the
/// error's length over the reference's mean colour length (so that the map's values add up to
/// the image's relative error and share one scale).
pub fn linear_error(reference: &Film, test: &Film) -> (f64, Vec<f32>) {
    let (mut err, mut norm) = (0.0f64, 0.0f64);
    for (a, b) in test.color.iter().zip(&reference.color) {
        err += (*a - *b).as_dvec3().length_squared();
        norm += b.as_dvec3().length_squared();
    }
    let n = reference.color.len().max(1) as f64;
    let mean_length = (norm / n).sqrt().max(f64::MIN_POSITIVE);
    let map = test
        .color
        .iter()
        .zip(&reference.color)
        .map(|(a, b)| ((*a - *b).as_dvec3().length() / mean_length) as f32)
        .collect();
    // A black reference leaves the error relative to the smallest positive norm: finite.
    ((err / norm.max(f64::MIN_POSITIVE)).sqrt(), map)
}

fn mean(v: &[f32]) -> f64 {
    v.iter().map(|&x| x as f64).sum::<f64>() / v.len().max(1) as f64
}

/// The `q` quantile (nearest rank) of `v`.
pub fn percentile(v: &[f32], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f32::total_cmp);
    let k = ((q * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1;
    s[k] as f64
}

/// PSNR = 10 log₁₀(1/MSE) on values in [0, 1]; +∞ is reported as 100 dB (identical images).
pub fn psnr(a: &[u8], b: &[u8]) -> f64 {
    let mse = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| ((x as f64 - y as f64) / 255.0).powi(2))
        .sum::<f64>()
        / a.len().max(1) as f64;
    if mse == 0.0 {
        100.0
    } else {
        (10.0 * (1.0 / mse).log10()).min(100.0)
    }
}

/// SSIM of two 8-bit RGB images (`image-compare`'s MSSIM over 8 × 8 windows).
pub fn ssim(a: &[u8], b: &[u8], w: u32, h: u32) -> f64 {
    use image_compare::prelude::RgbImage;
    let (Some(a), Some(b)) = (
        RgbImage::from_raw(w, h, a.to_vec()),
        RgbImage::from_raw(w, h, b.to_vec()),
    ) else {
        return f64::NAN;
    };
    image_compare::rgb_similarity_structure(&image_compare::Algorithm::MSSIMSimple, &a, &b)
        .map_or(f64::NAN, |s| s.score)
}

/// FLIP's per-pixel error map (LDR), in [0, 1].
pub fn flip(a: &[u8], b: &[u8], w: u32, h: u32) -> Vec<f32> {
    let reference = nv_flip::FlipImageRgb8::with_data(w, h, a);
    let test = nv_flip::FlipImageRgb8::with_data(w, h, b);
    nv_flip::flip(reference, test, FLIP_PPD).to_vec()
}

/// CIELAB (D65 white, 2° observer) of an 8-bit sRGB colour.
pub fn srgb8_to_lab(c: &[u8]) -> [f32; 3] {
    let lin = Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) / 255.0;
    let lin = lin.to_array().map(crate::color::srgb_to_linear);
    let xyz = crate::color::linear_srgb_to_xyz(Vec3::from(lin).as_dvec3());
    crate::color::xyz_to_lab(xyz, DVec3::new(0.950_47, 1.0, 1.088_83))
}

/// The fraction of pixels whose object ids differ.
pub fn object_mismatch(a: &[u32], b: &[u32]) -> f64 {
    let n = a.iter().zip(b).filter(|(x, y)| x != y).count();
    n as f64 / a.len().max(1) as f64
}

/// Pixels on an object edge: a 4-neighbour shows another object.
fn edges(id: &[u32], w: u32, h: u32) -> Vec<bool> {
    let (w, h) = (w as usize, h as usize);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            (x + 1 < w && id[i + 1] != id[i])
                || (y + 1 < h && id[i + w] != id[i])
                || (x > 0 && id[i - 1] != id[i])
                || (y > 0 && id[i - w] != id[i])
        })
        .collect()
}

/// Distance in pixels from every pixel to the nearest `true` of `mask`: the exact Euclidean
/// distance transform of Felzenszwalb & Huttenlocher (2012), one dimension at a time.
pub fn distance_transform(mask: &[bool], w: u32, h: u32) -> Vec<f32> {
    let (w, h) = (w as usize, h as usize);
    const FAR: f64 = 1e20;
    let mut f: Vec<f64> = mask.iter().map(|&m| if m { 0.0 } else { FAR }).collect();
    let mut line = Vec::new();
    for y in 0..h {
        line.clear();
        line.extend_from_slice(&f[y * w..(y + 1) * w]);
        let d = edt_1d(&line);
        f[y * w..(y + 1) * w].copy_from_slice(&d);
    }
    for x in 0..w {
        line.clear();
        line.extend((0..h).map(|y| f[y * w + x]));
        let d = edt_1d(&line);
        for y in 0..h {
            f[y * w + x] = d[y];
        }
    }
    f.iter().map(|&d| d.sqrt() as f32).collect()
}

/// The 1-D squared distance transform of sampled function `f` (lower envelope of parabolas).
fn edt_1d(f: &[f64]) -> Vec<f64> {
    let n = f.len();
    let mut d = vec![0.0; n];
    if n == 0 {
        return d;
    }
    let mut v = vec![0usize; n];
    let mut z = vec![0.0f64; n + 1];
    let mut k = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        loop {
            let p = v[k];
            let s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q - p) as f64);
            if s <= z[k] && k > 0 {
                k -= 1;
                continue;
            }
            if s <= z[k] {
                // k == 0: replace the first parabola.
                v[0] = q;
                z[1] = f64::INFINITY;
                break;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    k = 0;
    for (q, out) in d.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        *out = (q as f64 - p as f64).powi(2) + f[p];
    }
    d
}

/// The symmetric mean distance between the object edges of two id images, in pixels (0 when
/// neither has an edge; the image diagonal when only one has).
pub fn edge_displacement(a: &[u32], b: &[u32], w: u32, h: u32) -> f64 {
    let (ea, eb) = (edges(a, w, h), edges(b, w, h));
    let (na, nb) = (
        ea.iter().filter(|&&e| e).count(),
        eb.iter().filter(|&&e| e).count(),
    );
    match (na, nb) {
        (0, 0) => return 0.0,
        (0, _) | (_, 0) => return ((w * w + h * h) as f64).sqrt(),
        _ => {}
    }
    let (da, db) = (distance_transform(&ea, w, h), distance_transform(&eb, w, h));
    let one_way = |from: &[bool], to: &[f32], n: usize| {
        from.iter()
            .zip(to)
            .filter(|(e, _)| **e)
            .map(|(_, &d)| d as f64)
            .sum::<f64>()
            / n as f64
    };
    0.5 * (one_way(&ea, &db, na) + one_way(&eb, &da, nb))
}

/// The relative RMS error a film's own noise predicts: √(Σ variance / Σ ‖colour‖²), the
/// variance layer being the estimate's (the samples' variance over their number).
pub fn predicted_noise(film: &Film) -> f64 {
    let var: f64 = film
        .variance
        .iter()
        .map(|v| v.as_dvec3().element_sum())
        .sum();
    let norm: f64 = film
        .color
        .iter()
        .map(|c| c.as_dvec3().length_squared())
        .sum();
    (var / norm.max(f64::MIN_POSITIVE)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psnr_of_known_differences() {
        let a = vec![0u8; 300];
        assert_eq!(psnr(&a, &a), 100.0);
        // Every value off by 255: MSE = 1, PSNR = 0 dB; off by 25.5 (0.1): 20 dB.
        assert!((psnr(&a, &[255u8; 300]) - 0.0).abs() < 1e-12);
        let b: Vec<u8> = a.iter().map(|_| 51).collect();
        assert!((psnr(&a, &b) - 20.0 * (255.0f64 / 51.0).log10()).abs() < 1e-9);
    }

    #[test]
    fn percentile_by_nearest_rank() {
        let v: Vec<f32> = (1..=100).map(|x| x as f32).collect();
        assert_eq!(percentile(&v, 0.95), 95.0);
        assert_eq!(percentile(&v, 0.5), 50.0);
        assert_eq!(percentile(&v, 1.0), 100.0);
    }

    #[test]
    fn distance_transform_is_euclidean() {
        let (w, h) = (7, 5);
        let mut mask = vec![false; 35];
        mask[2 * 7 + 3] = true;
        let d = distance_transform(&mask, w, h);
        for y in 0..5 {
            for x in 0..7 {
                let e = ((x as f64 - 3.0).powi(2) + (y as f64 - 2.0).powi(2)).sqrt();
                assert!((d[y * 7 + x] as f64 - e).abs() < 1e-6, "({x},{y})");
            }
        }
    }

    #[test]
    fn edge_displacement_of_a_shifted_square() {
        // A 10×10 square shifted right by 3 pixels: vertical edges move 3, horizontal edges
        // overlap except near the ends; the symmetric mean lies between 1 and 3.
        let (w, h) = (40u32, 30u32);
        let square = |dx: usize| {
            (0..w * h)
                .map(|i| {
                    let (x, y) = ((i % w) as usize, (i / w) as usize);
                    u32::from((10 + dx..20 + dx).contains(&x) && (10..20).contains(&y))
                })
                .collect::<Vec<u32>>()
        };
        let (a, b) = (square(0), square(3));
        assert_eq!(edge_displacement(&a, &a, w, h), 0.0);
        let e = edge_displacement(&a, &b, w, h);
        assert!(e > 1.0 && e < 3.0, "{e}");
        assert!((object_mismatch(&a, &b) - 60.0 / 1200.0).abs() < 1e-12);
    }

    #[test]
    fn identical_images_have_no_error_and_ssim_one() {
        let (w, h) = (16u32, 16u32);
        let img: Vec<u8> = (0..w * h * 3).map(|i| (i * 7 % 256) as u8).collect();
        assert_eq!(
            flip(&img, &img, w, h).iter().copied().fold(0.0, f32::max),
            0.0
        );
        assert!((ssim(&img, &img, w, h) - 1.0).abs() < 1e-9);
        let inverted: Vec<u8> = img.iter().map(|&v| 255 - v).collect();
        assert!(ssim(&img, &inverted, w, h) < 0.5);
        assert!(mean(&flip(&img, &inverted, w, h)) > 0.3);
    }

    #[test]
    fn de2000_of_known_pairs() {
        // White against white: 0; black against white: 100 (L* 0 vs 100, no chroma).
        let white = srgb8_to_lab(&[255, 255, 255]);
        assert!(
            (white[0] - 100.0).abs() < 0.01 && white[1].abs() < 0.02 && white[2].abs() < 0.02,
            "{white:?}"
        );
        let black = srgb8_to_lab(&[0, 0, 0]);
        let de = empfindung::cie00::diff(black, white);
        assert!((de - 100.0).abs() < 0.01, "{de}");
    }
}
