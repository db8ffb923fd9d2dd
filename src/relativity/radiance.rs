//! How radiance changes between frames (docs/physics.md §2).
//!
//! The invariant is I_ν/ν³ (photon phase-space density). With D = ν_obs/ν_src:
//! - spectral radiance per wavelength: L'_λ(λ') = D⁵ L_λ(D λ') — the exact law, used once the
//!   spectral path exists;
//! - bolometric radiance: L' = D⁴ L — the "headlight" (searchlight) factor on an *unshifted*
//!   spectrum, i.e. the brightness integrated over all wavelengths.
//!
//! The thesis's eq. 2.6 is identically D²/γ and is wrong for radiance (docs/physics.md §1.5); it is
//! not used by the ground truth.

/// Bolometric radiance factor L'/L = D⁴ (docs/physics.md §2, "bolometric radiance").
#[inline]
pub fn bolometric_factor(doppler: f64) -> f64 {
    let d2 = doppler * doppler;
    d2 * d2
}

/// Spectral radiance factor per unit wavelength, D⁵, to be applied to L_λ evaluated at the
/// source wavelength λ = D λ' (docs/physics.md §2, §3.1).
#[inline]
pub fn spectral_factor(doppler: f64) -> f64 {
    bolometric_factor(doppler) * doppler
}

#[cfg(test)]
mod tests {
    use super::*;

    /// T4 (docs/physics.md §6): for isotropic radiation the observer-sky average of D⁴ is
    /// γ²(1 + β²/3). Quadrature over the observer sphere with the exact D(θ').
    #[test]
    fn isotropic_energy_density_moment() {
        for &beta in &[0.3_f64, 0.9, 0.99] {
            let eta = beta.atanh();
            let n = 200_000;
            let mut sum = 0.0;
            for i in 0..n {
                // midpoint rule in μ' = cos θ'; dΩ'/(4π) = dμ'/2
                let mu = -1.0 + (i as f64 + 0.5) * 2.0 / n as f64;
                let d = 1.0 / (eta.cosh() * (1.0 - beta * mu));
                sum += bolometric_factor(d) * 0.5 * (2.0 / n as f64);
            }
            let gamma2 = 1.0 / (1.0 - beta * beta);
            let expected = gamma2 * (1.0 + beta * beta / 3.0);
            assert!(
                (sum / expected - 1.0).abs() < 1e-6,
                "β={beta}: {sum} vs {expected}"
            );
        }
    }

    #[test]
    fn spectral_is_one_power_above_bolometric() {
        for &d in &[0.2, 1.0, 4.36] {
            assert!((spectral_factor(d) / bolometric_factor(d) - d).abs() < 1e-12 * d);
        }
    }
}
