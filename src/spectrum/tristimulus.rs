//! XYZ of a sampled spectrum: the colour-matching functions summed over a packet's
//! camera-frame wavelengths (docs/physics.md §3.6), once per spectral camera sample.
//!
//! The sum runs in eight lanes, wavelength j into lane j mod 8, and the lanes are added
//! pairwise at the end: that order is the definition, the same on every processor. Each
//! wavelength's x̄, ȳ and z̄ are interpolated together, in one four-wide register, from a copy
//! of the table whose rows are padded to four floats: the earlier loop read the table by AVX2
//! gathers, eight wavelengths at a time, and the gathers made it a tenth of a 32-wavelength
//! render's time on an AMD Zen 3 host.

use super::cie::{CIE_1931_XYZ, CIE_LAMBDA_MIN};
use super::{CIE_Y_INTEGRAL, Sampled, Wavelengths};
use glam::{DVec3, Vec4};

/// Lanes of the sum.
const LANES: usize = 8;

/// Rows of the CIE table.
const ROWS: usize = CIE_1931_XYZ.len();

/// The CIE table, each row (x̄, ȳ, z̄, 0) in four floats: one aligned load per row.
static PADDED: [Vec4; ROWS] = {
    let mut rows = [Vec4::ZERO; ROWS];
    let mut i = 0;
    while i < ROWS {
        let [x, y, z] = CIE_1931_XYZ[i];
        rows[i] = Vec4::new(x, y, z, 0.0);
        i += 1;
    }
    rows
};

/// XYZ of spectral radiance `values` (per nm) known at the packet's camera-frame wavelengths,
/// scaled by `factor` (D⁵ or 1): X = factor·Σ_j w_j L_j x̄(λ′_j) / ∫ȳ, with the packet's weights
/// ([`Wavelengths::weight`]): the stratified estimate of docs/physics.md §3.6, whose error the
/// random offset turns into zero-mean noise. The sum runs in f32 (a packet's terms are of one
/// scale), in the lanes of the module's order; `factor`, which can be huge (D⁵ up to e^700),
/// is applied in f64.
#[inline]
pub fn xyz<const N: usize>(values: &Sampled<N>, camera: &Wavelengths<N>, factor: f64) -> DVec3 {
    let (lambdas, weights) = (camera.as_slice(), camera.weights());
    let values = &values.slots()[..lambdas.len()];
    let mut partial = [Vec4::ZERO; LANES];
    // Eight wavelengths at a time, wavelength 8c + k into lane k, so that every lane's index
    // is a constant of the unrolled loop and the lanes stay in registers (indexed by j mod 8
    // they were kept on the stack); then the rest, into lanes 0, 1, ...: the same order.
    let (l8, w8, v8) = (
        lambdas.chunks_exact(LANES),
        weights.chunks_exact(LANES),
        values.chunks_exact(LANES),
    );
    let rest = (l8.remainder(), w8.remainder(), v8.remainder());
    for ((l, w), v) in l8.zip(w8).zip(v8) {
        for k in 0..LANES {
            partial[k] += cmf4(l[k]) * (v[k] * w[k]);
        }
    }
    for (k, ((&lambda, &weight), &value)) in rest.0.iter().zip(rest.1).zip(rest.2).enumerate() {
        partial[k] += cmf4(lambda) * (value * weight);
    }
    let p = &partial;
    let sum = ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
    sum.truncate().as_dvec3() * (factor / CIE_Y_INTEGRAL)
}

/// [`super::cmf`] at `lambda` nm in the first three lanes, with its operations (glam's `lerp`,
/// a·(1 − f) + b·f), so its bits; zero outside 360–830 nm.
#[inline(always)]
fn cmf4(lambda: f32) -> Vec4 {
    let x = lambda - CIE_LAMBDA_MIN;
    if !(0.0..=470.0).contains(&x) {
        return Vec4::ZERO;
    }
    // Clamped into the table (the range is checked), so that no bounds check remains.
    let i = (x as i32).clamp(0, 469) as usize;
    let f = x - i as f32;
    PADDED[i] * (1.0 - f) + PADDED[i + 1] * f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::cmf;

    /// The sum's definition, one wavelength at a time: lane j mod 8, lanes added pairwise.
    fn by_definition<const N: usize>(values: &Sampled<N>, w: &Wavelengths<N>) -> [f32; 3] {
        let mut p = [[0.0f32; 8]; 3];
        for j in 0..w.len() {
            let term = cmf(w.get(j)) * (values.get(j) * w.weight(j));
            for c in 0..3 {
                p[c][j % 8] += term[c];
            }
        }
        p.map(|q| ((q[0] + q[1]) + (q[2] + q[3])) + ((q[4] + q[5]) + (q[6] + q[7])))
    }

    fn check<const N: usize>(next: &mut impl FnMut() -> f32) {
        // Every packet length a grid can have (`Wavelengths::visible` takes 1..=N).
        for n in 1..=N {
            // Scaled packets reach past both ends of the table (zero there) and land on them.
            for factor in [1.0, 0.62, 1.55, 360.0 / 380.0] {
                let w = Wavelengths::<N>::visible(n, next()).stretched(factor);
                let values = Sampled::from_fn(w.lambdas(), |_| match (next() * 10.0) as u32 {
                    0 => 0.0,
                    1 => -0.0,
                    2 => 3e30 * next(),
                    _ => next() * 5.0,
                });
                let got = xyz(&values, &w, 1.0) * CIE_Y_INTEGRAL;
                let want = by_definition(&values, &w);
                for c in 0..3 {
                    assert_eq!(
                        (got[c] as f32).to_bits(),
                        want[c].to_bits(),
                        "N {N}, n {n}, factor {factor}, channel {c}"
                    );
                }
            }
        }
    }

    /// The eight-lane sum (with [`cmf4`]'s padded rows) equals its definition bit for bit,
    /// for every packet size and length, wavelengths inside, outside and on the table's ends,
    /// zeros of both signs and values near the f32 range.
    #[test]
    fn the_sum_is_its_definition_bit_for_bit() {
        let mut next = crate::spectrum::uniforms(0x9e37_79b9_7f4a_7c15);
        check::<8>(&mut next);
        check::<16>(&mut next);
        check::<32>(&mut next);
        check::<64>(&mut next);
    }

    /// The lanes' order changes only the rounding: against the sum in f64, one wavelength at
    /// a time, the f32 lanes agree to 1e-6 relative on a smooth spectrum.
    #[test]
    fn the_lanes_sum_what_the_wavelengths_sum() {
        let w = Wavelengths::<32>::visible(32, 0.37);
        let values = Sampled::from_fn(w.lambdas(), |l| 1.0 + (l / 50.0).sin() * 0.5);
        let got = xyz(&values, &w, 1.0);
        let mut want = DVec3::ZERO;
        for j in 0..w.len() {
            want += cmf(w.get(j)).as_dvec3() * (values.get(j) as f64 * w.weight(j) as f64);
        }
        want /= CIE_Y_INTEGRAL;
        assert!(
            ((got - want) / want).abs().max_element() < 1e-6,
            "{got} {want}"
        );
    }
}
