//! Linear values to 8-bit sRGB codes, as the PNG and the viewer show them: the code of `l` is
//! `(linear_to_srgb(l) · 255 + 0.5) as u8`, read from tables in place of a `powf` per channel
//! (which was 6 % of the viewer's instructions per frame).
//!
//! The tables are made from that formula itself, so the codes are the formula's: the code
//! only grows with `l` (the curve rises), so it is fixed by the 255 smallest values at which
//! it steps up (found by bisection over the f32 bit patterns, which are ordered as the values
//! are for non-negative floats). To find the step near `l` without a search, the values are
//! cut into buckets by their top bits (exponent and 7 mantissa bits, a relative width of at
//! most 1/128): the code at a bucket's lower end is stored, and no bucket holds more than one
//! step (the curve's slope, 255 · 1.055/2.4 · l^−0.58, times the width l/128 stays under one
//! code; 255 · 12.92 · l/128 too on the linear piece), which [`Tables::new`] checks.
//! A test compares the codes with the formula's for every f32 in [0, 1].

use crate::color::linear_to_srgb;
use std::sync::LazyLock;

/// The reference: the code of linear value `l` (NaN and negatives as 0, above 1 as 1).
pub fn reference(l: f32) -> u8 {
    (linear_to_srgb(l) * 255.0 + 0.5) as u8
}

/// Bits dropped from an f32 to make its bucket: the 16 low mantissa bits.
const BUCKET_SHIFT: u32 = 16;
/// The bit pattern of 1.0: buckets cover [0, 1].
const ONE: u32 = 0x3F80_0000;

struct Tables {
    /// `step[k]`: the smallest value whose code is at least k (k = 1 ..= 255); `step[0]` = 0
    /// and `step[256]` = ∞, so that a lookup never needs a bounds case.
    step: [f32; 257],
    /// The code at each bucket's lower end.
    bucket: Vec<u8>,
    /// The codes of 0 and of 1 (everything at or below 0, NaN, and at or above 1).
    zero: u8,
    one: u8,
}

impl Tables {
    fn new() -> Self {
        let mut step = [f32::INFINITY; 257];
        step[0] = 0.0;
        for (k, s) in step.iter_mut().enumerate().take(256).skip(1) {
            // The smallest bit pattern in [0, 1] whose code reaches k (none: stays ∞).
            let (mut lo, mut hi) = (0u32, ONE + 1);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if reference(f32::from_bits(mid)) as usize >= k {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            if lo <= ONE {
                *s = f32::from_bits(lo);
            }
        }
        let buckets = (ONE >> BUCKET_SHIFT) as usize + 1;
        let bucket: Vec<u8> = (0..buckets)
            .map(|b| reference(f32::from_bits((b as u32) << BUCKET_SHIFT)))
            .collect();
        // No bucket holds two steps (the module's argument, checked rather than trusted).
        for (b, &code) in bucket.iter().enumerate() {
            let last = (((b as u32 + 1) << BUCKET_SHIFT) - 1).min(ONE);
            assert!(reference(f32::from_bits(last)) as usize <= code as usize + 1);
        }
        Tables {
            step,
            bucket,
            zero: reference(0.0),
            one: reference(1.0),
        }
    }
}

static TABLES: LazyLock<Tables> = LazyLock::new(Tables::new);

/// The 8-bit sRGB code of linear value `l`: [`reference`]'s, from tables.
#[inline]
pub fn encode(l: f32) -> u8 {
    let t = &*TABLES;
    // NaN and everything at or below 0.
    if l.is_nan() || l <= 0.0 {
        return t.zero;
    }
    if l >= 1.0 {
        return t.one;
    }
    let code = t.bucket[(l.to_bits() >> BUCKET_SHIFT) as usize];
    code + (l >= t.step[code as usize + 1]) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every f32 from 0 to a little past 1, all 1.07 billion of them (3 s on two cores).
    #[test]
    fn codes_equal_the_formulas_for_every_value() {
        use rayon::prelude::*;
        let wrong = (0..=ONE + 4096)
            .into_par_iter()
            .map(f32::from_bits)
            .filter(|&l| encode(l) != reference(l))
            .min_by(f32::total_cmp);
        assert_eq!(wrong, None, "the first value coded unlike the formula");
    }

    #[test]
    fn out_of_range_values_clamp() {
        for l in [
            f32::NAN,
            -f32::NAN,
            f32::NEG_INFINITY,
            -1.0,
            -0.0,
            0.0,
            1e-45,
        ] {
            assert_eq!(encode(l), reference(l), "{l}");
        }
        for l in [1.0, 1.000_001, 7.5, f32::MAX, f32::INFINITY] {
            assert_eq!(encode(l), 255, "{l}");
        }
        // Black and white are the codes' ends; mid grey (linear 0.214) is 128 (IEC 61966-2-1).
        assert_eq!(encode(0.0), 0);
        assert_eq!(encode(0.214_05), 128);
    }
}
