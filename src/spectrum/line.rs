//! Emission lines: Gaussian profiles of a given centre, full width at half maximum and
//! integrated radiance (docs/physics.md §3.7). A line narrower than the spacing of a packet's
//! wavelengths would be missed or hit by chance if it were only evaluated at them; so the
//! packet gives every line of the scene a wavelength of its own, drawn from the line's profile
//! ([`Line::sample`]), and weights every wavelength by the balance heuristic over the grid and
//! the lines ([`super::Wavelengths::with_lines`]).

use super::CIE_Y_INTEGRAL;
use super::cie::{CIE_1931_XYZ, CIE_LAMBDA_MIN};
use glam::DVec3;

/// FWHM = 2√(2 ln 2) σ for a Gaussian.
const FWHM_PER_SIGMA: f64 = 2.354_820_045_030_949_3;

/// One Gaussian line: L(λ) = power · g(λ), g the unit-area Gaussian of FWHM `fwhm_nm` about
/// `center_nm`. `power` is the line's integrated radiance (∫ L dλ, e.g. W·m⁻²·sr⁻¹).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    pub center_nm: f64,
    pub fwhm_nm: f64,
    pub power: f64,
}

impl Line {
    /// The profile's standard deviation, nm.
    #[inline]
    pub fn sigma(&self) -> f64 {
        self.fwhm_nm / FWHM_PER_SIGMA
    }

    /// The unit-area profile g(λ), per nm: the density [`Line::sample`] draws from.
    #[inline]
    pub fn pdf(&self, lambda_nm: f64) -> f64 {
        let s = self.sigma();
        let z = (lambda_nm - self.center_nm) / s;
        if z.abs() > 38.0 {
            return 0.0; // below 1e-300
        }
        (-0.5 * z * z).exp() / (s * (2.0 * std::f64::consts::PI).sqrt())
    }

    /// Spectral radiance at `lambda_nm`: power · g(λ).
    #[inline]
    pub fn eval(&self, lambda_nm: f64) -> f64 {
        self.power * self.pdf(lambda_nm)
    }

    /// A wavelength drawn from g by inverting its cumulative distribution at `u` ∈ (0, 1).
    #[inline]
    pub fn sample(&self, u: f64) -> f64 {
        self.center_nm + self.sigma() * inverse_normal_cdf(u)
    }

    /// CIE XYZ of the line, normalised by ∫ȳ like [`super::blackbody::xyz_of`]: the profile
    /// integrated against the 1 nm colour-matching table (linearly interpolated) by the
    /// midpoint rule on a grid fine against both σ and the table, over ±8σ.
    pub fn xyz(&self) -> DVec3 {
        let s = self.sigma();
        let step = (s / 8.0).min(0.25);
        let n = ((16.0 * s) / step).ceil() as usize;
        let lo = self.center_nm - 8.0 * s;
        let mut sum = DVec3::ZERO;
        for i in 0..n {
            let l = lo + (i as f64 + 0.5) * step;
            sum += cmf_f64(l) * (self.eval(l) * step);
        }
        sum / CIE_Y_INTEGRAL
    }
}

/// The colour-matching functions at `lambda` nm in f64, linearly interpolated, zero outside
/// the table.
pub fn cmf_f64(lambda: f64) -> DVec3 {
    let x = lambda - CIE_LAMBDA_MIN as f64;
    let last = (CIE_1931_XYZ.len() - 1) as f64;
    if !(0.0..=last).contains(&x) {
        return DVec3::ZERO;
    }
    let i = (x as usize).min(CIE_1931_XYZ.len() - 2);
    let f = x - i as f64;
    let at = |k: usize| {
        let c = CIE_1931_XYZ[k];
        DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)
    };
    at(i).lerp(at(i + 1), f)
}

/// Φ⁻¹(u), the standard normal quantile (Acklam's rational approximation: relative error
/// below 1.2e-9, far below what the sampled profile's weights can tell).
pub fn inverse_normal_cdf(u: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let u = u.clamp(1e-300, 1.0 - f64::EPSILON);
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if u < 0.024_25 {
        tail((-2.0 * u.ln()).sqrt())
    } else if u > 1.0 - 0.024_25 {
        -tail((-2.0 * (1.0 - u).ln()).sqrt())
    } else {
        let q = u - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ by numerical integration of the density (Simpson), independent of the approximation.
    fn normal_cdf(x: f64) -> f64 {
        let n = 20_000;
        let (a, h) = (-40.0, (x + 40.0) / n as f64);
        let f = |t: f64| (-0.5 * t * t).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let mut s = f(a) + f(x);
        for i in 1..n {
            s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    #[test]
    fn the_quantile_inverts_the_normal_distribution() {
        for u in [
            1e-12,
            1e-6,
            0.01,
            0.024,
            0.2,
            0.5,
            0.77,
            0.976,
            0.999,
            1.0 - 1e-9,
        ] {
            let x = inverse_normal_cdf(u);
            let back = normal_cdf(x);
            assert!(
                ((back - u) / u.min(1.0 - u)).abs() < 1e-6,
                "u {u}: Φ({x}) = {back}"
            );
        }
    }

    #[test]
    fn a_line_has_unit_area_and_its_width() {
        let l = Line {
            center_nm: 589.0,
            fwhm_nm: 2.0,
            power: 3.0,
        };
        // Half maximum at ±FWHM/2.
        assert!((l.eval(590.0) / l.eval(589.0) - 0.5).abs() < 1e-12);
        let area: f64 = (0..40_000)
            .map(|i| l.eval(569.0 + (i as f64 + 0.5) * 1e-3) * 1e-3)
            .sum();
        assert!((area - 3.0).abs() < 1e-9, "{area}");
    }

    #[test]
    fn a_narrow_lines_colour_is_the_colour_matching_functions_at_its_centre() {
        let l = Line {
            center_nm: 555.0,
            fwhm_nm: 0.01,
            power: CIE_Y_INTEGRAL,
        };
        let xyz = l.xyz();
        let cmf = cmf_f64(555.0);
        assert!((xyz - cmf).abs().max_element() < 1e-6, "{xyz} vs {cmf}");
    }
}
