//! XYZ of a sampled spectrum: the colour-matching functions summed over a packet's
//! camera-frame wavelengths (docs/physics.md §3.6), once per spectral camera sample.
//!
//! The sum runs in eight lanes, wavelength j into lane j mod 8, and the lanes are added
//! pairwise at the end: that order is the definition, so that the AVX2 loop (eight
//! wavelengths a step, the table read by gathers) and the portable one give the same bits and
//! images do not depend on the processor. One wavelength at a time, the table lookups and the
//! sum were a tenth of a 32-wavelength sample's instructions.

use super::cie::{CIE_1931_XYZ, CIE_LAMBDA_MIN};
use super::{CIE_Y_INTEGRAL, Sampled, Wavelengths, cmf};
use glam::{DVec3, Vec3};

/// Lanes of the sum.
const LANES: usize = 8;

/// Partial sums of X, Y and Z, one per lane.
type Partial = [[f32; LANES]; 3];

/// XYZ of spectral radiance `values` (per nm) known at the packet's camera-frame wavelengths,
/// scaled by `factor` (D⁵ or 1): X = factor·Σ_j w_j L_j x̄(λ′_j) / ∫ȳ, with the packet's weights
/// ([`Wavelengths::weight`]): the stratified estimate of docs/physics.md §3.6, whose error the
/// random offset turns into zero-mean noise. The sum runs in f32 (a packet's terms are of one
/// scale), in the lanes of the module's order; `factor`, which can be huge (D⁵ up to e^700),
/// is applied in f64.
#[inline]
pub fn xyz<const N: usize>(values: &Sampled<N>, camera: &Wavelengths<N>, factor: f64) -> DVec3 {
    let (lambdas, weights) = (camera.as_slice(), camera.weights());
    let mut partial: Partial = [[0.0; LANES]; 3];
    let mut done = 0;
    #[cfg(target_arch = "x86_64")]
    if N % LANES == 0 && std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2 (checked above).
        done = unsafe { chunks_avx2(values.slots(), lambdas, weights, &mut partial) };
    }
    for j in done..lambdas.len() {
        add(
            &mut partial,
            j,
            cmf(lambdas[j]) * (values.get(j) * weights[j]),
        );
    }
    let lane_sum =
        |p: &[f32; LANES]| ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
    let sum = Vec3::new(
        lane_sum(&partial[0]),
        lane_sum(&partial[1]),
        lane_sum(&partial[2]),
    );
    sum.as_dvec3() * (factor / CIE_Y_INTEGRAL)
}

/// Adds wavelength `j`'s term to its lane.
#[inline]
fn add(partial: &mut Partial, j: usize, term: Vec3) {
    for (c, p) in partial.iter_mut().enumerate() {
        p[j % LANES] += term[c];
    }
}

/// The whole chunks of eight wavelengths of [`xyz`]'s sum, added into `partial` (which holds
/// zeros); returns how many wavelengths it took. Lane for lane the operations of [`cmf`]
/// (glam's `lerp`, a·(1 − f) + b·f) and of the term cmf · (L·w), without fused multiply-adds.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn chunks_avx2(values: &[f32], lambdas: &[f32], weights: &[f32], partial: &mut Partial) -> usize {
    use std::arch::x86_64::*;
    let n = lambdas.len().min(weights.len()).min(values.len()) / LANES * LANES;
    let table = CIE_1931_XYZ.as_ptr() as *const f32;
    let (lo, hi) = (_mm256_setzero_ps(), _mm256_set1_ps(470.0));
    let (first, last) = (_mm256_setzero_si256(), _mm256_set1_epi32(469));
    let one = _mm256_set1_ps(1.0);
    let mut sums = [_mm256_setzero_ps(); 3];
    for j in (0..n).step_by(LANES) {
        // SAFETY: j + 8 ≤ n ≤ every slice's length; the gathers read rows i and i + 1 with i
        // clamped to 0..=469, inside the table's 471 rows of three floats.
        unsafe {
            let l = _mm256_loadu_ps(lambdas.as_ptr().add(j));
            let s = _mm256_mul_ps(
                _mm256_loadu_ps(values.as_ptr().add(j)),
                _mm256_loadu_ps(weights.as_ptr().add(j)),
            );
            let x = _mm256_sub_ps(l, _mm256_set1_ps(CIE_LAMBDA_MIN));
            // `cmf`'s range 0 ≤ x ≤ 470 (ordered: NaN is outside), zero elsewhere.
            let inside = _mm256_and_ps(
                _mm256_cmp_ps::<_CMP_GE_OQ>(x, lo),
                _mm256_cmp_ps::<_CMP_LE_OQ>(x, hi),
            );
            let i = _mm256_min_epi32(_mm256_max_epi32(_mm256_cvttps_epi32(x), first), last);
            let f = _mm256_sub_ps(x, _mm256_cvtepi32_ps(i));
            let g = _mm256_sub_ps(one, f);
            let row = _mm256_mullo_epi32(i, _mm256_set1_epi32(3));
            for (c, sum) in sums.iter_mut().enumerate() {
                let at = _mm256_add_epi32(row, _mm256_set1_epi32(c as i32));
                let a = _mm256_i32gather_ps::<4>(table, at);
                let b = _mm256_i32gather_ps::<4>(table, _mm256_add_epi32(at, _mm256_set1_epi32(3)));
                let bar = _mm256_and_ps(
                    _mm256_add_ps(_mm256_mul_ps(a, g), _mm256_mul_ps(b, f)),
                    inside,
                );
                *sum = _mm256_add_ps(*sum, _mm256_mul_ps(bar, s));
            }
        }
    }
    for (p, sum) in partial.iter_mut().zip(sums) {
        // SAFETY: a lane row is eight floats.
        unsafe { _mm256_storeu_ps(p.as_mut_ptr(), sum) };
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// The eight-lane sum (AVX2 where the processor has it) equals its definition bit for bit,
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
