//! From linear radiance to display values, for images that span many decades (a headlight
//! at β = 0.99 multiplies brightness by up to 4e6): exposure (fixed, for comparisons, or
//! automatic from the log-average luminance), a tone curve, and gamut mapping. The EXR never
//! goes through this: it keeps the linear values.

use crate::color::luminance;
use glam::Vec3;
use rayon::prelude::*;

/// Pixels per chunk of a sum over the image: fixed, so that the sum's rounding, and with it
/// the automatic exposure, is the same whatever the thread count.
const SUM_CHUNK: usize = 4096;

/// How bright the image is made before the tone curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Exposure {
    /// × 2^stops: physical, the same for every image, for comparisons.
    Stops(f32),
    /// The log-average luminance of the image maps to 0.18 (Reinhard et al. 2002, "Photographic
    /// Tone Reproduction for Digital Images", key value), then × 2^stops.
    Auto(f32),
}

/// The tone curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ToneMap {
    /// Linear, clipped at 1.
    #[default]
    Clip,
    /// L/(1 + L) on luminance, with the RGB scaled by the same factor so that hue and
    /// saturation are kept (Reinhard's global operator, hue-preserving).
    Reinhard,
    /// log₁₀ luminance in false colour (viridis), from the 1st to the 99th percentile.
    FalseColour,
}

/// Exposure and tone curve together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Display {
    pub exposure: Exposure,
    pub tone_map: ToneMap,
}

impl Default for Display {
    fn default() -> Self {
        Display {
            exposure: Exposure::Stops(0.0),
            tone_map: ToneMap::Clip,
        }
    }
}

impl Display {
    /// The same display with an automatic exposure fixed to what it would be for `colors`, so
    /// that several images (a reference and its approximations) are shown alike.
    pub fn fixed_for(&self, colors: &[Vec3]) -> Display {
        match self.exposure {
            Exposure::Auto(ev) => Display {
                exposure: Exposure::Stops(auto_scale(colors).log2() + ev),
                ..*self
            },
            Exposure::Stops(_) => *self,
        }
    }
}

/// Display-referred linear sRGB in [0, 1] for every pixel (then sRGB-encoded by the caller),
/// and, for false colour, the log₁₀ luminance range shown.
pub fn display(colors: &[Vec3], d: &Display) -> (Vec<Vec3>, Option<(f32, f32)>) {
    let mut out = Vec::new();
    let range = display_into(colors, d, &mut out);
    (out, range)
}

/// [`display`] into `out`, whose memory is reused (the viewer shows every frame through this,
/// and a fresh buffer per frame was a page fault per 4 KiB on the workers).
pub fn display_into(colors: &[Vec3], d: &Display, out: &mut Vec<Vec3>) -> Option<(f32, f32)> {
    if d.tone_map == ToneMap::FalseColour {
        let (shown, range) = false_colour(colors);
        *out = shown;
        return range;
    }
    let scale = match d.exposure {
        Exposure::Stops(ev) => ev.exp2(),
        Exposure::Auto(ev) => auto_scale(colors) * ev.exp2(),
    };
    // Per pixel and in parallel.
    colors
        .par_iter()
        .map(|&c| {
            // In f64, so that exposing the brightest f32 values cannot overflow.
            let c = sanitize(c).as_dvec3() * scale as f64;
            let c = match d.tone_map {
                ToneMap::Reinhard => {
                    let y = (0.212_6 * c.x + 0.715_2 * c.y + 0.072_2 * c.z).max(0.0);
                    c / (1.0 + y)
                }
                _ => c,
            };
            gamut_map(
                c.clamp(glam::DVec3::splat(-1e30), glam::DVec3::splat(1e30))
                    .as_vec3(),
            )
        })
        .collect_into_vec(out);
    None
}

/// Non-finite values (which the renderer never produces, but a file might) become black.
fn sanitize(c: Vec3) -> Vec3 {
    if c.is_finite() { c } else { Vec3::ZERO }
}

/// The automatic exposure's scale. Most images: the log-average luminance to middle grey
/// (0.18). A sparse image, under half of its pixels lit (stars on a black sky, each splatted
/// over up to four pixels): the log-average is the black's and would clip every star into a
/// white square, so the 99th percentile of the lit pixels goes to 1 instead, and stars stay
/// points with their brightness order.
fn auto_scale(colors: &[Vec3]) -> f32 {
    let lit_y = |c: &Vec3| Some(luminance(sanitize(*c))).filter(|&y| y > 0.0);
    let lit_count = colors.par_iter().filter_map(lit_y).count();
    if lit_count == 0 || lit_count * 2 >= colors.len() {
        return 0.18 / log_average(colors);
    }
    let mut lit: Vec<f32> = colors.par_iter().filter_map(lit_y).collect();
    lit.sort_by(f32::total_cmp);
    let p99 = lit[((lit.len() - 1) as f64 * 0.99) as usize];
    (1.0 / p99).min(f32::MAX)
}

/// exp(mean ln(δ + Y)) over the image, δ = 1e-6 so that black pixels do not dominate.
fn log_average(colors: &[Vec3]) -> f32 {
    let n = colors.len().max(1) as f64;
    let ln_y = |c: &Vec3| (1e-6 + luminance(sanitize(*c)).max(0.0) as f64).ln();
    let chunk_sums: Vec<f64> = colors
        .par_chunks(SUM_CHUNK)
        .map(|chunk| chunk.iter().map(ln_y).sum::<f64>())
        .collect();
    let sum: f64 = chunk_sums.iter().sum();
    ((sum / n).exp() as f32).max(1e-30)
}

/// Out-of-gamut colours (Doppler-shifted spectra leave sRGB quickly, docs/physics.md §3.5) are
/// desaturated toward the grey of equal luminance until no channel is negative, then clipped
/// to [0, 1].
fn gamut_map(c: Vec3) -> Vec3 {
    let y = luminance(c);
    let c = if c.min_element() < 0.0 {
        if y <= 0.0 {
            return Vec3::ZERO;
        }
        // c' = y + t(c − y) with t making the smallest channel zero.
        let t = y / (y - c.min_element());
        Vec3::splat(y) + (c - Vec3::splat(y)) * t
    } else {
        c
    };
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// The false-colour map (viridis) at `t` in 0..1 (clamped), as sRGB8.
pub fn false_colour_map(t: f32) -> [u8; 3] {
    let c = colorous::VIRIDIS.eval_continuous(t.clamp(0.0, 1.0) as f64);
    [c.r, c.g, c.b]
}

fn false_colour(colors: &[Vec3]) -> (Vec<Vec3>, Option<(f32, f32)>) {
    let logs: Vec<f32> = colors
        .iter()
        .map(|&c| luminance(sanitize(c)).max(1e-30).log10())
        .collect();
    let mut sorted = logs.clone();
    sorted.sort_by(f32::total_cmp);
    let at = |p: f64| {
        sorted
            .get(((sorted.len().max(1) - 1) as f64 * p) as usize)
            .copied()
            .unwrap_or(0.0)
    };
    let (lo, hi) = (at(0.01), at(0.99));
    let span = (hi - lo).max(1e-6);
    let out = logs
        .iter()
        .map(|&l| {
            let [r, g, b] = false_colour_map((l - lo) / span);
            Vec3::new(r as f32, g as f32, b as f32) / 255.0
        })
        .map(|c| c.map(crate::color::srgb_to_linear))
        .collect();
    (out, Some((lo, hi)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_exposure_maps_the_log_average_to_middle_grey() {
        let colors = vec![Vec3::splat(1000.0); 16];
        let (out, _) = display(
            &colors,
            &Display {
                exposure: Exposure::Auto(0.0),
                tone_map: ToneMap::Clip,
            },
        );
        assert!(
            (out[0] - Vec3::splat(0.18)).abs().max_element() < 1e-3,
            "{}",
            out[0]
        );
    }

    #[test]
    fn auto_exposure_keeps_a_sparse_star_field_from_clipping() {
        // 1 % of pixels lit, over two decades of brightness (stars of 5 magnitudes).
        let mut colors = vec![Vec3::ZERO; 10_000];
        for i in 0..100 {
            colors[i * 100] = Vec3::splat(1e-3 * 10f32.powf(i as f32 / 50.0));
        }
        let d = Display {
            exposure: Exposure::Auto(0.0),
            tone_map: ToneMap::Clip,
        };
        let (out, _) = display(&colors, &d);
        let lit: Vec<f32> = (0..100).map(|i| out[i * 100].x).collect();
        // Only the brightest percent clips; the faintest star is 100× below the clip, not 0.
        assert!(lit.iter().filter(|&&v| v >= 1.0).count() <= 2, "{lit:?}");
        assert!(
            (lit[0] / lit[98] - 0.01).abs() < 0.002,
            "{} {}",
            lit[0],
            lit[98]
        );
        // The fixed form of the same exposure agrees.
        let fixed = d.fixed_for(&colors);
        let (again, _) = display(&colors, &fixed);
        assert!((again[0].x - out[0].x).abs() < 1e-6 * out[0].x.max(1e-6));
    }

    #[test]
    fn reinhard_keeps_hue_and_compresses_decades() {
        let d = Display {
            exposure: Exposure::Stops(0.0),
            tone_map: ToneMap::Reinhard,
        };
        let c = Vec3::new(4e6, 2e6, 1e6);
        let (out, _) = display(&[c], &d);
        // Ratios between channels are kept (until the clip at 1).
        assert!(out[0].max_element() <= 1.0);
        let small = Vec3::new(0.04, 0.02, 0.01);
        let (o, _) = display(&[small], &d);
        assert!((o[0].x / o[0].y - 2.0).abs() < 1e-4 && (o[0].y / o[0].z - 2.0).abs() < 1e-4);
    }

    #[test]
    fn gamut_mapping_keeps_luminance_and_removes_negatives() {
        let c = Vec3::new(0.6, 0.3, -0.1);
        let m = gamut_map(c);
        assert!(m.min_element() >= 0.0);
        assert!((luminance(m) - luminance(c)).abs() < 1e-6);
        assert_eq!(gamut_map(Vec3::new(-1.0, -1.0, -1.0)), Vec3::ZERO);
    }

    #[test]
    fn false_colour_spans_the_percentile_range() {
        // 30 decades, 1e-15 to 1e14.
        let colors: Vec<Vec3> = (0..30).map(|i| Vec3::splat(10f32.powi(i - 15))).collect();
        let (out, range) = display(
            &colors,
            &Display {
                exposure: Exposure::Stops(0.0),
                tone_map: ToneMap::FalseColour,
            },
        );
        let (lo, hi) = range.unwrap();
        assert!(
            (lo + 15.0).abs() < 0.01 && (hi - 13.0).abs() < 0.01,
            "{lo} {hi}"
        );
        assert_ne!(out[0], out[29]);
        assert!(out.iter().all(|c| c.is_finite() && c.min_element() >= 0.0));
    }
}
