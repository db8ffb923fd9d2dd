//! XYZ of a sampled spectrum: the colour-matching functions summed over a packet's
//! camera-frame wavelengths (docs/physics.md §3.6), once per spectral camera sample.
//!
//! The sum runs in eight lanes, wavelength j into lane j mod 8, and the lanes are added
//! pairwise at the end: that order is the definition, the same on every processor. Each
//! wavelength adds its two table rows, weighted, in one four-wide register, from a copy of the
//! table whose rows are padded to four floats: the earlier loop read the table by AVX2
//! gathers, eight wavelengths at a time, and the gathers made it a tenth of a 32-wavelength
//! render's time on an AMD Zen 3 host.

use super::cie::{CIE_1931_XYZ, CIE_LAMBDA_MIN};
use super::{CIE_Y_INTEGRAL, Sampled, Wavelengths};
use glam::{DVec3, Vec4};

/// Lanes of the sum.
const LANES: usize = 8;

/// Rows of the CIE table.
const ROWS: usize = CIE_1931_XYZ.len();
/// Rows of its padded copy: a power of two, so that a mask keeps indices inside.
const PADDED_ROWS: usize = 512;

/// The CIE table, each row (x̄, ȳ, z̄, 0) in four floats: one aligned load per row; zero rows
/// after it.
static PADDED: [Vec4; PADDED_ROWS] = {
    let mut rows = [Vec4::ZERO; PADDED_ROWS];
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
    let (lambdas, weights) = (camera.lambdas().slots(), camera.weight_slots());
    let values = values.slots();
    // First each wavelength's table row i and the weights of rows i and i + 1, w_j L_j (1 − f)
    // and w_j L_j f with λ′_j − 360 = i + f, over all N slots at once (this loop vectorises;
    // slots past the packet's length hold λ′ = 0, outside the table, so their weights are 0).
    // Then the rows, one four-wide multiply-add each. Interpolating x̄, ȳ, z̄ first and scaling
    // them by w_j L_j after, one wavelength at a time, was 207 instructions a sample at 8
    // wavelengths where this is 92 (callgrind, the default scene).
    let (mut row, mut lo, mut hi) = ([0i32; N], [0.0f32; N], [0.0f32; N]);
    for j in 0..N {
        let x = lambdas[j] - CIE_LAMBDA_MIN;
        let inside = (0.0..=470.0).contains(&x);
        let (x, scale) = if inside {
            (x, values[j] * weights[j])
        } else {
            (0.0, 0.0)
        };
        // SAFETY: x is in [0, 470], where the conversion is exact truncation (the floor).
        let i = unsafe { x.to_int_unchecked::<i32>() };
        let f = x - i as f32;
        (row[j], lo[j], hi[j]) = (i, scale * (1.0 - f), scale * f);
    }
    let mut partial = [Vec4::ZERO; LANES];
    // Eight wavelengths at a time, wavelength 8c + k into lane k, so that every lane's index
    // is a constant of the unrolled loop and the lanes stay in registers (indexed by j mod 8
    // they were kept on the stack). The slots up to the next multiple of eight add exact
    // zeros, which leave every lane as it was (a lane starts at +0, so it is never −0).
    let used = camera.len().div_ceil(LANES) * LANES;
    let (r8, lo8, hi8) = (
        row[..used].chunks_exact(LANES),
        lo[..used].chunks_exact(LANES),
        hi[..used].chunks_exact(LANES),
    );
    for ((r, a), b) in r8.zip(lo8).zip(hi8) {
        for k in 0..LANES {
            // Rows i ≤ 470 and i + 1 ≤ 471: the table is padded with zero rows to 512.
            let i = r[k] as usize & (PADDED_ROWS - 1);
            partial[k] += PADDED[i] * a[k] + PADDED[(i + 1) & (PADDED_ROWS - 1)] * b[k];
        }
    }
    let p = &partial;
    let sum = ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
    sum.truncate().as_dvec3() * (factor / CIE_Y_INTEGRAL)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::cie::CIE_1931_XYZ;
    use crate::spectrum::cmf;

    /// The sum's definition, one wavelength and one channel at a time, from the CIE table:
    /// w_j L_j (1 − f) times row i plus w_j L_j f times row i + 1 (λ_j − 360 = i + f, zero
    /// outside the table), into lane j mod 8; the lanes added pairwise.
    fn by_definition<const N: usize>(values: &Sampled<N>, w: &Wavelengths<N>) -> [f32; 3] {
        let mut p = [[0.0f32; 8]; 3];
        for j in 0..w.len() {
            let x = w.get(j) - 360.0;
            if !(0.0..=470.0).contains(&x) {
                continue;
            }
            let i = (x.floor() as usize).min(469);
            let f = x - i as f32;
            let scale = values.get(j) * w.weight(j);
            for c in 0..3 {
                let term =
                    CIE_1931_XYZ[i][c] * (scale * (1.0 - f)) + CIE_1931_XYZ[i + 1][c] * (scale * f);
                p[c][j % 8] += term;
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

    /// The eight-lane sum (with its padded rows) equals its definition bit for bit,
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
