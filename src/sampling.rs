//! Sampling vocabulary shared by direct lighting and path tracing: warps from the unit square
//! to directions with their densities, piecewise-constant distributions (for importance-
//! sampled environment maps), and the balance heuristic of multiple importance sampling.
//! Densities are per unit solid angle unless a name says otherwise.

use glam::{Vec2, Vec3A};
use std::f32::consts::{FRAC_1_PI, TAU};

/// 1/φ for the golden ratio φ: the step of the one-dimensional Kronecker sequence
/// frac(u + k/φ), whose first n points leave gaps of at most φ²/n (the three-gap theorem).
pub const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// Two unit tangents completing `n` to an orthonormal basis (Duff et al. 2017, "Building an
/// Orthonormal Basis, Revisited", JCGT 6(1)).
pub fn orthonormal_basis(n: Vec3A) -> (Vec3A, Vec3A) {
    let sign = 1f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3A::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3A::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// A cosine-weighted direction about +Z (Malley's method): pdf = cos θ / π.
#[inline]
pub fn cosine_hemisphere(u: Vec2) -> Vec3A {
    let r = u.x.sqrt();
    let phi = TAU * u.y;
    Vec3A::new(r * phi.cos(), r * phi.sin(), (1.0 - u.x).max(0.0).sqrt())
}

/// The density of [`cosine_hemisphere`] at a direction with cosine `cos` to the axis.
#[inline]
pub fn cosine_pdf(cos: f32) -> f32 {
    cos.max(0.0) * FRAC_1_PI
}

/// Splits a uniform number into a choice (< `p` or not, returned as a number below or above
/// `p`) and a fresh uniform number in [0, 1) — so one stratified coordinate serves both.
#[inline]
pub fn split_unit(u: f32, p: f32) -> (f32, f32) {
    if u < p {
        (u, (u / p).min(1.0 - f32::EPSILON))
    } else {
        (u, ((u - p) / (1.0 - p)).min(1.0 - f32::EPSILON))
    }
}

/// The balance heuristic weight of a sample from strategy `a` when strategy `b` could have
/// drawn it too (Veach 1997, eq. 9.12), with one sample from each.
#[inline]
pub fn balance(pdf_a: f32, pdf_b: f32) -> f32 {
    if pdf_a <= 0.0 {
        0.0
    } else {
        pdf_a / (pdf_a + pdf_b)
    }
}

/// A piecewise-constant density on [0, 1) with `n` equal cells, sampled by inverting its CDF.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    /// Cell weights (non-negative) and their running sums, cdf[0] = 0, cdf[n] = total.
    weights: Vec<f32>,
    cdf: Vec<f64>,
}

impl Distribution1D {
    /// A distribution proportional to `weights`; all-zero weights give the uniform one.
    pub fn new(weights: Vec<f32>) -> Self {
        let mut weights: Vec<f32> = weights
            .into_iter()
            .map(|w| if w.is_finite() { w.max(0.0) } else { 0.0 })
            .collect();
        if weights.iter().all(|&w| w == 0.0) {
            weights.iter_mut().for_each(|w| *w = 1.0);
        }
        let mut cdf = Vec::with_capacity(weights.len() + 1);
        cdf.push(0.0);
        for &w in &weights {
            cdf.push(cdf.last().unwrap() + w as f64);
        }
        Distribution1D { weights, cdf }
    }

    /// The sum of the weights.
    pub fn total(&self) -> f64 {
        *self.cdf.last().unwrap()
    }

    /// A point x in [0, 1) with density [`Self::density`], and its cell.
    pub fn sample(&self, u: f32) -> (f32, usize) {
        let n = self.weights.len();
        let target = u as f64 * self.total();
        // The last cell whose start is ≤ target, skipping empty cells.
        let i = self.cdf.partition_point(|&c| c <= target).clamp(1, n) - 1;
        let start = self.cdf[i];
        let w = self.weights[i] as f64;
        let within = if w > 0.0 {
            ((target - start) / w).clamp(0.0, 1.0 - f64::EPSILON)
        } else {
            0.5
        };
        (((i as f64 + within) / n as f64) as f32, i)
    }

    /// The density (per unit length of [0, 1)) in cell `i`.
    pub fn density(&self, i: usize) -> f32 {
        (self.weights[i] as f64 * self.weights.len() as f64 / self.total()) as f32
    }

    /// The cell holding x ∈ [0, 1).
    pub fn cell(&self, x: f32) -> usize {
        ((x * self.weights.len() as f32) as usize).min(self.weights.len() - 1)
    }
}

/// A piecewise-constant density on the unit square over a `width × height` grid (row 0 at
/// v = 0): a marginal over rows, a conditional over each row's columns (pbrt-v4
/// `PiecewiseConstant2D`).
#[derive(Clone, Debug)]
pub struct Distribution2D {
    rows: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// From row-major non-negative `weights`.
    pub fn new(weights: &[f32], width: usize, height: usize) -> Self {
        assert_eq!(weights.len(), width * height);
        let rows: Vec<Distribution1D> = weights
            .chunks_exact(width)
            .map(|r| Distribution1D::new(r.to_vec()))
            .collect();
        let marginal = Distribution1D::new(
            weights
                .chunks_exact(width)
                .map(|r| r.iter().map(|&w| w.max(0.0) as f64).sum::<f64>() as f32)
                .collect(),
        );
        Distribution2D { rows, marginal }
    }

    /// A point (u, v) of the unit square and its density per unit area.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, row) = self.marginal.sample(u.y);
        let (x, col) = self.rows[row].sample(u.x);
        let pdf = self.marginal.density(row) * self.rows[row].density(col);
        (Vec2::new(x, v), pdf)
    }

    /// The density per unit area at (u, v).
    pub fn density(&self, p: Vec2) -> f32 {
        let row = self.marginal.cell(p.y);
        let r = &self.rows[row];
        self.marginal.density(row) * r.density(r.cell(p.x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_orthonormal() {
        for n in [Vec3A::Z, -Vec3A::Z, Vec3A::new(0.3, -0.5, 0.81).normalize()] {
            let (t, b) = orthonormal_basis(n);
            assert!(t.dot(n).abs() < 1e-6 && b.dot(n).abs() < 1e-6 && t.dot(b).abs() < 1e-6);
            assert!((t.cross(b) - n).length() < 1e-5);
        }
    }

    #[test]
    fn distribution_samples_follow_the_weights() {
        let d = Distribution1D::new(vec![1.0, 0.0, 3.0]);
        // u below 1/4 lands in cell 0, the rest in cell 2; the empty cell is never chosen.
        assert_eq!(d.sample(0.2).1, 0);
        assert_eq!(d.sample(0.26).1, 2);
        assert_eq!(d.sample(0.999).1, 2);
        assert!((d.density(2) - 2.25).abs() < 1e-6); // 3/4 of the mass on 1/3 of the line
        // Sampled points are in their cell, and the inversion is monotonic.
        let (x, i) = d.sample(0.625);
        assert_eq!(d.cell(x), i);
        assert!((x - 0.8333).abs() < 1e-3, "{x}");
    }

    #[test]
    fn two_dimensional_density_integrates_to_one_and_matches_samples() {
        let w = [0.0, 1.0, 2.0, 3.0, 4.0, 0.0];
        let d = Distribution2D::new(&w, 3, 2);
        // Mean density over the six cells (each of area 1/6) is 1.
        let total: f32 = (0..6)
            .map(|i| {
                d.density(Vec2::new(
                    (i % 3) as f32 / 3.0 + 0.1,
                    (i / 3) as f32 / 2.0 + 0.1,
                ))
            })
            .sum::<f32>()
            / 6.0;
        assert!((total - 1.0).abs() < 1e-5);
        for k in 0..50 {
            let u = Vec2::new(
                (k as f32 * 0.618).fract(),
                (k as f32 * 0.377 + 0.01).fract(),
            );
            let (p, pdf) = d.sample(u);
            assert!((pdf - d.density(p)).abs() < 1e-4, "{p} {pdf}");
            assert!(pdf > 0.0);
        }
    }
}

/// The pixel reconstruction filter, applied by filter importance sampling (pbrt-v4 §8.8):
/// sample positions are drawn with the filter's density about the pixel centre and weigh one
/// each, so every sample still belongs to one pixel (bands stay independent and the result
/// does not depend on the thread count) and the pixel value is the filter-weighted mean.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PixelFilter {
    /// Uniform over the pixel's square (the classical render).
    #[default]
    Box,
    /// exp(−x²/2σ²) with σ = 0.5 pixel, truncated at 1.5 pixels.
    Gaussian,
    /// The 4-term Blackman–Harris window over 3 pixels (Harris 1978): sharper than the
    /// Gaussian with lower side lobes than any shorter window.
    BlackmanHarris,
}

/// Cells of the tabulated inverse CDF of the filters.
const FILTER_CELLS: usize = 512;
/// Half-width of the non-box filters, in pixels.
pub(crate) const FILTER_RADIUS: f64 = 1.5;

impl PixelFilter {
    /// The filter's (unnormalised) weight at offset `x` pixels from the centre.
    pub fn weight(self, x: f64) -> f64 {
        match self {
            PixelFilter::Box => (x.abs() <= 0.5) as u8 as f64,
            PixelFilter::Gaussian => (-x * x / (2.0 * 0.25)).exp(),
            PixelFilter::BlackmanHarris => {
                // w(t) for t ∈ [0, 1] across the window.
                let t = (x / (2.0 * FILTER_RADIUS) + 0.5).clamp(0.0, 1.0);
                let a = std::f64::consts::TAU * t;
                0.35875 - 0.48829 * a.cos() + 0.14128 * (2.0 * a).cos() - 0.01168 * (3.0 * a).cos()
            }
        }
    }

    /// The position within (or around) the pixel, in pixel units from its left or top edge,
    /// of a sample whose uniform coordinate is `u`.
    #[inline]
    pub fn position(self, u: f64) -> f64 {
        match self {
            PixelFilter::Box => u,
            other => 0.5 + other.inverse_cdf(u),
        }
    }

    /// The offset from the pixel centre below which a fraction `u` of the filter's weight lies
    /// (tabulated, linear within a cell).
    fn inverse_cdf(self, u: f64) -> f64 {
        use std::sync::LazyLock;
        static TABLES: LazyLock<[Vec<f64>; 2]> = LazyLock::new(|| {
            [PixelFilter::Gaussian, PixelFilter::BlackmanHarris].map(|f| {
                let dx = 2.0 * FILTER_RADIUS / FILTER_CELLS as f64;
                let mut cdf = vec![0.0];
                for i in 0..FILTER_CELLS {
                    let x = -FILTER_RADIUS + (i as f64 + 0.5) * dx;
                    cdf.push(cdf[i] + f.weight(x) * dx);
                }
                let total = cdf[FILTER_CELLS];
                cdf.iter().map(|c| c / total).collect()
            })
        });
        let cdf = &TABLES[(self == PixelFilter::BlackmanHarris) as usize];
        let i = cdf.partition_point(|&c| c <= u).clamp(1, FILTER_CELLS) - 1;
        let within = (u - cdf[i]) / (cdf[i + 1] - cdf[i]).max(1e-300);
        let dx = 2.0 * FILTER_RADIUS / FILTER_CELLS as f64;
        -FILTER_RADIUS + (i as f64 + within.clamp(0.0, 1.0)) * dx
    }
}
