//! Planck's law, the spectrum of thermal emitters (docs/physics.md §3.3: blackbodies are analytic at
//! every wavelength, and a blackbody at T seen with Doppler factor D is exactly one at D·T).

use super::CIE_Y_INTEGRAL;
use super::cie::{CIE_1931_XYZ, CIE_LAMBDA_MIN};
use glam::DVec3;

/// First radiation constant 2hc², W·m²·sr⁻¹ (CODATA 2018, exact h and c).
const C1: f64 = 1.191_042_972_397_188_4e-16;
/// Second radiation constant hc/k, m·K.
const C2: f64 = 1.438_776_877_503_933_8e-2;

/// Spectral radiance of a blackbody, B_λ(λ, T) = 2hc²/λ⁵ / (exp(hc/(λkT)) − 1), in
/// W·m⁻²·sr⁻¹·nm⁻¹ for λ in nm. `expm1` keeps the Rayleigh–Jeans tail accurate; where the
/// exponent exceeds 700 the radiance is below 1e-300 and returned as 0.
pub fn planck(lambda_nm: f64, temperature: f64) -> f64 {
    if !(lambda_nm > 0.0 && temperature > 0.0 && lambda_nm.is_finite()) {
        return 0.0;
    }
    let lambda = lambda_nm * 1e-9;
    let x = C2 / (lambda * temperature);
    if x > 700.0 {
        return 0.0;
    }
    C1 / lambda.powi(5) / x.exp_m1() * 1e-9
}

/// CIE XYZ of `spectrum` (per nm) by the 1 nm table, normalised by ∫ȳ.
pub fn xyz_of(spectrum: impl Fn(f64) -> f64) -> DVec3 {
    let mut sum = DVec3::ZERO;
    for (i, cmf) in CIE_1931_XYZ.iter().enumerate() {
        let l = CIE_LAMBDA_MIN as f64 + i as f64;
        // Trapezoid weights: the end points count half.
        let w = if i == 0 || i == CIE_1931_XYZ.len() - 1 {
            0.5
        } else {
            1.0
        };
        sum += DVec3::new(cmf[0] as f64, cmf[1] as f64, cmf[2] as f64) * (w * spectrum(l));
    }
    sum / CIE_Y_INTEGRAL
}

/// A blackbody scaled to a given luminance at rest: `luminance · B(λ, T) / Y(B(·, T))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blackbody {
    pub temperature: f64,
    /// Factor from physical units to scene units.
    pub scale: f64,
}

impl Blackbody {
    /// A blackbody at `temperature` whose luminance Y (at rest) is `luminance`.
    pub fn with_luminance(temperature: f64, luminance: f64) -> Self {
        let y = xyz_of(|l| planck(l, temperature)).y;
        Blackbody {
            temperature,
            scale: if y > 0.0 { luminance / y } else { 0.0 },
        }
    }

    /// Spectral radiance at `lambda_nm`, scene units per nm.
    #[inline]
    pub fn eval(&self, lambda_nm: f64) -> f64 {
        self.scale * planck(lambda_nm, self.temperature)
    }

    /// Its CIE XYZ at rest.
    pub fn xyz(&self) -> DVec3 {
        xyz_of(|l| self.eval(l))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wien_peak_and_stefan_boltzmann() {
        // Wien: λ_max = b/T with b = 2.897771955e-3 m·K.
        let t = 5772.0;
        let peak = (200..2000)
            .map(|l| l as f64)
            .max_by(|a, b| planck(*a, t).total_cmp(&planck(*b, t)))
            .unwrap();
        assert!(
            (peak - 2.897_771_955e-3 / t * 1e9).abs() <= 1.0,
            "peak at {peak} nm"
        );
        // ∫B dλ = σT⁴/π.
        let integral: f64 = (1..200_000).map(|l| planck(l as f64 * 0.5, t) * 0.5).sum();
        let sigma = 5.670_374_419e-8;
        assert!((integral / (sigma * t.powi(4) / std::f64::consts::PI) - 1.0).abs() < 1e-3);
    }

    /// docs/physics.md T5: D⁵ B(Dλ, T) = B(λ, DT), exactly (to rounding).
    #[test]
    fn doppler_shifted_blackbody_is_a_blackbody() {
        for &(d, t) in &[(0.3f64, 5772.0), (2.0, 3000.0), (17.0, 2.725)] {
            for l in [380.0, 550.0, 700.0, 2000.0] {
                let shifted = d.powi(5) * planck(d * l, t);
                let hotter = planck(l, d * t);
                if hotter == 0.0 {
                    // Both beyond the Wien cut-off (exponent > 700).
                    assert_eq!(shifted, 0.0);
                } else {
                    assert!((shifted / hotter - 1.0).abs() < 1e-12, "D={d} T={t} λ={l}");
                }
            }
        }
    }

    #[test]
    fn normalised_luminance() {
        let b = Blackbody::with_luminance(6504.0, 2.0);
        assert!((b.xyz().y - 2.0).abs() < 1e-9);
        assert_eq!(planck(550.0, 0.0), 0.0);
        assert_eq!(
            planck(1e-3, 300.0),
            0.0,
            "deep Wien tail underflows to zero, not NaN"
        );
    }
}
