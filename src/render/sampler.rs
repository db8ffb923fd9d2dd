//! Deterministic, stratified sample positions.
//!
//! Every random number is a pure function of (scene seed, pixel, sample index, dimension), so an
//! image does not depend on the thread count or the order in which bands run.
//!
//! - Sub-pixel positions, needed for every camera ray and so on the hot path, come from the R2
//!   Kronecker sequence (Roberts 2018, "The unreasonable effectiveness of quasirandom
//!   sequences"), x_s = frac(u + s·(1/φ₂, 1/φ₂²)) with a random shift u per pixel
//!   (Cranley–Patterson rotation): low-discrepancy for every sample count, at two multiply-adds
//!   per sample. (An Owen-scrambled Sobol pair measured 40 % of a bunny primary ray.)
//! - The offset of a sample's wavelength grid continues that sequence into a third
//!   dimension, u_s = frac(u + s/φ) with the golden ratio φ and a random shift per pixel: the
//!   points (x_s, u_s) spread over the pixel and the spectrum together, so that where an edge
//!   splits a pixel, the samples on either side each see wavelengths across the spectrum.
//!   Drawn from the Sobol sequence, independent of the positions, the offsets left more colour
//!   noise at edges (docs/benchmarks-log.md, "Spectral colour at equal error"), and cost a Sobol set.
//!   Scenes with emission lines keep the Sobol pair (see `Integrator::spectral_rgb`).
//! - Shading dimensions (sky-light directions) use one Owen-scrambled Sobol sequence per pixel
//!   (Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4), via `sobol_burley`):
//!   any power-of-two prefix is stratified in 2-D and in both 1-D projections.

pub use crate::sampling::PixelFilter;

/// Most samples per pixel a Sobol-Burley sequence provides.
pub const MAX_SAMPLES: u32 = 1 << 16;
// The shot's limit on samples per pixel is what the sequences hold.
const _: () = assert!(MAX_SAMPLES as u64 == *crate::shot::limits::SPP.end());

/// The shading dimension pairs a camera sample uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Dimension {
    /// The offset of the wavelength packet and the emission lines' wavelengths, in a scene
    /// with lines (without, the offset is [`PixelSampler::wavelength_offset`]).
    Wavelengths = 0,
    /// Sky-light direction `k` uses the pair `SkyLight as u32 + k`.
    SkyLight = 1,
}

/// 1/φ₂ and 1/φ₂² for the plastic number φ₂ ≈ 1.3247 (Roberts 2018).
const R2: [f64; 2] = [0.754_877_666_246_692_7, 0.569_840_290_998_053_2];

/// Highest 2-D dimension pair index available.
pub const MAX_PAIRS: u32 = sobol_burley::NUM_DIMENSIONS / 2;

/// The sampler of one pixel.
#[derive(Clone, Copy, Debug)]
pub struct PixelSampler {
    seed: u32,
    /// The pixel's random shift of the R2 sequence.
    shift: [f64; 2],
    /// The pixel's random shift of the wavelength offsets' sequence.
    wavelength_shift: f64,
}

impl PixelSampler {
    /// The sampler for pixel `index` of an image rendered with `seed`.
    #[inline]
    pub fn new(seed: u64, index: u64) -> Self {
        // One finaliser call per pixel: its 64 bits give the two 32-bit shifts, and the Sobol
        // seed is their combination.
        let h = mix64(mix64(seed) ^ index);
        let unit = |v: u64| (v & 0xffff_ffff) as f64 * (1.0 / 4_294_967_296.0);
        let sobol_seed = (h ^ (h >> 29)) as u32;
        PixelSampler {
            seed: sobol_seed,
            shift: [unit(h), unit(h >> 32)],
            // From the Sobol seed, hashed again: independent of the R2 shifts. Once per pixel,
            // not per sample (a finaliser call was 1 % of a spectral sample).
            wavelength_shift: unit(mix64(sobol_seed as u64) >> 32),
        }
    }

    /// The offset in [0, 1) of sample `s`'s wavelength grid: the golden-ratio sequence
    /// frac(u + s/φ), shifted per pixel (see the module's notes).
    #[inline]
    pub fn wavelength_offset(&self, s: u32) -> f32 {
        let x = self.wavelength_shift + s as f64 * crate::sampling::GOLDEN;
        (x - (x as u32) as f64) as f32
    }

    /// Sub-pixel position of sample `s`, in [0, 1)².
    #[inline]
    pub fn pixel(&self, s: u32) -> (f64, f64) {
        // x ∈ [0, 2¹⁶ + 1): truncation is the floor, one instruction where `floor` is a call
        // on the baseline x86-64 target.
        let frac = |x: f64| x - (x as u32) as f64;
        (
            frac(self.shift[0] + s as f64 * R2[0]),
            frac(self.shift[1] + s as f64 * R2[1]),
        )
    }

    /// Sample `s` (< [`MAX_SAMPLES`]) of 2-D dimension pair `pair` (< [`MAX_PAIRS`]), in [0, 1)².
    #[inline]
    pub fn get_2d(&self, s: u32, pair: u32) -> (f32, f32) {
        debug_assert!(s < MAX_SAMPLES && pair < MAX_PAIRS);
        four_to_two(sobol_burley::sample_4d(s, pair / 2, self.seed), pair)
    }
}

/// Dimensions 2·pair and 2·pair + 1 out of the set of four that holds them. The crate's
/// `sample_4d` computes a set's four dimensions at once (SIMD), with the same values as four
/// calls of `sample`, for less than two of them.
#[inline(always)]
fn four_to_two(set: [f32; 4], pair: u32) -> (f32, f32) {
    let k = 2 * (pair as usize & 1);
    (set[k], set[k + 1])
}

impl PixelSampler {
    /// Sample `s` of 2-D pair `pair` for path vertex `bounce`: the same Sobol dimensions with a
    /// scramble of their own per bounce ("padding" by independent scrambles), so that any path
    /// length has stratified samples without running out of dimensions.
    #[inline]
    pub fn get_2d_bounce(&self, s: u32, pair: u32, bounce: u32) -> (f32, f32) {
        debug_assert!(s < MAX_SAMPLES && pair < MAX_PAIRS);
        let seed = (mix64(self.seed as u64 ^ ((bounce as u64 + 1) << 32)) >> 7) as u32;
        four_to_two(sobol_burley::sample_4d(s, pair / 2, seed), pair)
    }
}

/// The shading dimensions of camera sample `s` of a pixel: [`PixelSampler::get_2d`], with the
/// first set of four dimensions drawn once. The wavelength pair and the first sky direction
/// share that set, and the spectral path asks for both: the second Sobol evaluation was 5 % of
/// a spectral sample's instructions. Drawn when first asked for, so that a sample that needs
/// neither pair pays for none (the values are the sampler's, whatever is remembered).
pub struct SampleDims<'a> {
    sampler: &'a PixelSampler,
    s: u32,
    first: std::cell::Cell<Option<[f32; 4]>>,
}

impl<'a> SampleDims<'a> {
    #[inline]
    pub fn new(sampler: &'a PixelSampler, s: u32) -> Self {
        SampleDims {
            sampler,
            s,
            first: std::cell::Cell::new(None),
        }
    }

    /// The sample's index in the pixel.
    #[inline]
    pub fn index(&self) -> u32 {
        self.s
    }

    /// The pixel's sampler.
    #[inline]
    pub fn sampler(&self) -> &'a PixelSampler {
        self.sampler
    }

    /// [`PixelSampler::get_2d`] of this sample.
    #[inline]
    pub fn get_2d(&self, pair: u32) -> (f32, f32) {
        if pair >= 2 {
            return self.sampler.get_2d(self.s, pair);
        }
        let set = match self.first.get() {
            Some(set) => set,
            None => {
                debug_assert!(self.s < MAX_SAMPLES);
                let set = sobol_burley::sample_4d(self.s, 0, self.sampler.seed);
                self.first.set(Some(set));
                set
            }
        };
        four_to_two(set, pair)
    }
}

/// A 64-bit finaliser (splitmix64, Steele, Lea & Flood 2014): a bijective hash with full
/// avalanche, used to derive one independent sequence per pixel.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::FILTER_RADIUS;

    /// Strata of `n` equal parts along one projection holding one sample each.
    fn one_per_stratum(values: impl Iterator<Item = f32>, n: u32) -> bool {
        let mut cells: Vec<u32> = values.map(|v| (v * n as f32) as u32).collect();
        cells.sort_unstable();
        cells == (0..n).collect::<Vec<_>>()
    }

    /// Filter importance sampling: positions drawn through the inverse CDF follow the filter's
    /// density (a histogram against the normalised weights), stay within its radius, and are
    /// symmetric about the centre.
    #[test]
    fn filter_positions_follow_the_filter() {
        for f in [PixelFilter::Gaussian, PixelFilter::BlackmanHarris] {
            let n = 200_000;
            let bins = 30;
            let mut hist = vec![0u32; bins];
            let mut mean = 0.0;
            for k in 0..n {
                let x = f.position((k as f64 + 0.5) / n as f64) - 0.5;
                assert!(x.abs() <= FILTER_RADIUS + 1e-9);
                mean += x / n as f64;
                hist[(((x + FILTER_RADIUS) / (2.0 * FILTER_RADIUS)) * bins as f64) as usize
                    % bins] += 1;
            }
            assert!(mean.abs() < 1e-3, "{f:?}: mean {mean}");
            let width = 2.0 * FILTER_RADIUS / bins as f64;
            let norm: f64 = (0..10_000)
                .map(|i| f.weight(-FILTER_RADIUS + (i as f64 + 0.5) * 3e-4) * 3e-4)
                .sum();
            for (b, &count) in hist.iter().enumerate() {
                let x = -FILTER_RADIUS + (b as f64 + 0.5) * width;
                let expected = f.weight(x) / norm * width * n as f64;
                assert!(
                    (count as f64 - expected).abs()
                        < 0.02 * n as f64 / bins as f64 + 0.03 * expected,
                    "{f:?} bin {b}: {count} vs {expected}"
                );
            }
        }
        assert_eq!(PixelFilter::Box.position(0.25), 0.25);
    }

    #[test]
    fn power_of_two_prefixes_are_stratified() {
        for &n in &[1u32, 2, 4, 16, 64, 256] {
            let sampler = PixelSampler::new(42, 1234);
            let pts: Vec<_> = (0..n).map(|s| sampler.get_2d(s, 0)).collect();
            assert!(
                pts.iter()
                    .all(|&(x, y)| (0.0..1.0).contains(&x) && (0.0..1.0).contains(&y))
            );
            assert!(one_per_stratum(pts.iter().map(|p| p.0), n), "x, n = {n}");
            assert!(one_per_stratum(pts.iter().map(|p| p.1), n), "y, n = {n}");
        }
    }

    /// The R2 positions of any count are spread evenly: each of the k × k cells of the pixel
    /// (k = ⌊√n⌋) receives close to n/k² samples, far closer than independent random points do.
    #[test]
    fn pixel_positions_are_evenly_spread() {
        for &n in &[9u32, 16, 30, 64, 100] {
            let k = (n as f64).sqrt() as u32;
            for pixel in 0..50 {
                let sampler = PixelSampler::new(3, pixel);
                let mut cells = vec![0u32; (k * k) as usize];
                for s in 0..n {
                    let (x, y) = sampler.pixel(s);
                    assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
                    cells[((y * k as f64) as u32 * k + (x * k as f64) as u32) as usize] += 1;
                }
                let expected = n as f64 / (k * k) as f64;
                let worst = cells
                    .iter()
                    .map(|&c| (c as f64 - expected).abs())
                    .fold(0.0, f64::max);
                assert!(worst <= 2.0, "n = {n}, pixel {pixel}: {cells:?}");
            }
        }
    }

    /// A pair read from its set of four is the crate's scalar `sample` of those dimensions.
    #[test]
    fn pairs_are_the_scalar_sobol_dimensions() {
        let sampler = PixelSampler::new(5, 77);
        for s in [0, 1, 5, 63, 1000] {
            for pair in 0..6 {
                let (a, b) = sampler.get_2d(s, pair);
                assert_eq!(a, sobol_burley::sample(s, 2 * pair, sampler.seed));
                assert_eq!(b, sobol_burley::sample(s, 2 * pair + 1, sampler.seed));
            }
            // A sample's dimensions give the same values, whichever pair is asked for first.
            for order in [[0, 1, 2, 3], [1, 3, 0, 2], [3, 2, 1, 0]] {
                let dims = SampleDims::new(&sampler, s);
                for pair in order {
                    let expected = (
                        sobol_burley::sample(s, 2 * pair, sampler.seed),
                        sobol_burley::sample(s, 2 * pair + 1, sampler.seed),
                    );
                    assert_eq!(dims.get_2d(pair), expected, "s {s}, pair {pair}");
                    assert_eq!(dims.get_2d(pair), expected, "s {s}, pair {pair} again");
                }
            }
        }
    }

    /// The largest gap between sorted values in [0, 1), counting the wrap-around.
    fn largest_gap(mut v: Vec<f32>) -> f32 {
        v.sort_by(f32::total_cmp);
        let wrap = 1.0 - v[v.len() - 1] + v[0];
        v.windows(2).map(|w| w[1] - w[0]).fold(wrap, f32::max)
    }

    /// A pixel's wavelength offsets fill [0, 1) evenly for every sample count (the golden-ratio
    /// sequence leaves gaps of at most φ²/n, the three-gap theorem), and so do the offsets of
    /// the samples in each half of the pixel: an edge through the pixel leaves each side a
    /// spread of wavelengths (gaps within 5/k for k samples).
    #[test]
    fn wavelength_offsets_spread_over_the_spectrum_and_the_pixel() {
        for pixel in [0, 17, 40_000] {
            let sampler = PixelSampler::new(3, pixel);
            for n in [4u32, 16, 64, 1000] {
                let u: Vec<f32> = (0..n).map(|s| sampler.wavelength_offset(s)).collect();
                assert!(u.iter().all(|u| (0.0..1.0).contains(u)));
                let gap = largest_gap(u.clone());
                assert!(gap <= 2.62 / n as f32, "pixel {pixel}, n {n}: gap {gap}");
                for half in [0, 1] {
                    for axis in [0, 1] {
                        let side: Vec<f32> = (0..n)
                            .filter(|&s| {
                                let p = sampler.pixel(s);
                                let x = if axis == 0 { p.0 } else { p.1 };
                                (x < 0.5) == (half == 0)
                            })
                            .map(|s| u[s as usize])
                            .collect();
                        // Independent offsets would leave gaps near ln(k)/k (6.2/k at 500).
                        let (k, gap) = (side.len(), largest_gap(side));
                        assert!(
                            k < 8 || gap * k as f32 <= 5.0,
                            "pixel {pixel}, n {n}, half {half} of axis {axis}: {k} samples, gap {gap}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn deterministic_and_pixel_dependent() {
        let a = PixelSampler::new(7, 10).get_2d(3, 0);
        assert_eq!(a, PixelSampler::new(7, 10).get_2d(3, 0));
        assert_ne!(a, PixelSampler::new(7, 11).get_2d(3, 0));
        assert_ne!(a, PixelSampler::new(8, 10).get_2d(3, 0));
        assert_ne!(a, PixelSampler::new(7, 10).get_2d(3, 1));
        let p = PixelSampler::new(7, 10).pixel(3);
        assert_eq!(p, PixelSampler::new(7, 10).pixel(3));
        assert_ne!(p, PixelSampler::new(7, 11).pixel(3));
    }
}
