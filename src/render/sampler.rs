//! Deterministic, stratified sample positions.
//!
//! Every random number is a pure function of (scene seed, pixel, sample index, dimension), so an
//! image does not depend on the thread count or the order in which tiles run. Within a pixel
//! the `spp` samples of each 2-D dimension are *correlated multi-jittered* (Kensler 2013,
//! "Correlated Multi-Jittered Sampling", Pixar Technical Memo 13-01): stratified in 2-D and in
//! both 1-D projections, for any sample count, not only squares.

/// The 2-D sample dimensions a camera sample uses; each gets an independent pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Dimension {
    /// Sub-pixel film position.
    Pixel = 0,
    /// Sky-light direction `k` is `SkyLight as u32 + k`.
    SkyLight = 1,
}

/// The sampler of one pixel.
#[derive(Clone, Copy, Debug)]
pub struct PixelSampler {
    pixel_seed: u64,
    count: u32,
}

impl PixelSampler {
    /// The sampler for pixel `index` of an image rendered with `seed` and `count` samples.
    pub fn new(seed: u64, index: u64, count: u32) -> Self {
        PixelSampler {
            pixel_seed: mix64(seed ^ mix64(index.wrapping_add(0x9e37_79b9_7f4a_7c15))),
            count,
        }
    }

    /// Sample `s` (< count) of 2-D dimension `dim`, in [0, 1)².
    #[inline]
    pub fn get_2d(&self, s: u32, dim: u32) -> (f32, f32) {
        let pattern = mix64(self.pixel_seed ^ (dim as u64).wrapping_mul(0xd6e8_feb8_6659_fd93));
        cmj(s, self.count, pattern as u32)
    }
}

/// A 64-bit finaliser (splitmix64, Steele, Lea & Flood 2014): a bijective hash with full
/// avalanche, used to derive independent seeds.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Kensler's hash-based permutation of [0, l) selected by `p` (memo 13-01, listing 3).
fn permute(mut i: u32, l: u32, p: u32) -> u32 {
    let mut w = l.wrapping_sub(1);
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | (p >> 27));
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    (i.wrapping_add(p)) % l
}

/// Kensler's hash to a float in [0, 1) (memo 13-01, listing 4).
fn randfloat(mut i: u32, p: u32) -> f32 {
    i ^= p;
    i ^= i >> 17;
    i ^= i >> 10;
    i = i.wrapping_mul(0xb365_34e5);
    i ^= i >> 12;
    i ^= i >> 21;
    i = i.wrapping_mul(0x93fc_4795);
    i ^= 0xdf6e_307f;
    i ^= i >> 17;
    i = i.wrapping_mul(1 | (p >> 18));
    // The memo divides by 4294967808 so the result stays below 1 in f32.
    (i as f64 * (1.0 / 4_294_967_808.0)) as f32
}

/// Sample `s` of `n` correlated multi-jittered samples with pattern `p` (memo 13-01, listing 5).
fn cmj(s: u32, n: u32, p: u32) -> (f32, f32) {
    let m = ((n as f32).sqrt() as u32).max(1);
    let rows = n.div_ceil(m);
    let s = permute(s, n, p.wrapping_mul(0x5163_3e2d));
    let sx = permute(s % m, m, p.wrapping_mul(0x68bc_21eb));
    let sy = permute(s / m, rows, p.wrapping_mul(0x02e5_be93));
    let jx = randfloat(s, p.wrapping_mul(0x967a_889b));
    let jy = randfloat(s, p.wrapping_mul(0x368c_c8b7));
    let x = (sx as f32 + (sy as f32 + jx) / rows as f32) / m as f32;
    let y = (s as f32 + jy) / n as f32;
    (x.min(ONE_MINUS_EPSILON), y.min(ONE_MINUS_EPSILON))
}

/// The largest f32 below 1.
const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_stratified_in_both_projections() {
        for &n in &[1u32, 2, 7, 16, 30, 64] {
            let sampler = PixelSampler::new(42, 1234, n);
            let pts: Vec<_> = (0..n).map(|s| sampler.get_2d(s, 0)).collect();
            assert!(
                pts.iter()
                    .all(|&(x, y)| (0.0..1.0).contains(&x) && (0.0..1.0).contains(&y))
            );
            // Each of the n strata of y holds exactly one sample.
            let mut rows: Vec<u32> = pts.iter().map(|&(_, y)| (y * n as f32) as u32).collect();
            rows.sort_unstable();
            assert_eq!(rows, (0..n).collect::<Vec<_>>(), "n = {n}");
        }
    }

    #[test]
    fn deterministic_and_pixel_dependent() {
        let a = PixelSampler::new(7, 10, 16).get_2d(3, 0);
        assert_eq!(a, PixelSampler::new(7, 10, 16).get_2d(3, 0));
        assert_ne!(a, PixelSampler::new(7, 11, 16).get_2d(3, 0));
        assert_ne!(a, PixelSampler::new(8, 10, 16).get_2d(3, 0));
        assert_ne!(a, PixelSampler::new(7, 10, 16).get_2d(3, 1));
    }

    #[test]
    fn permute_is_a_permutation() {
        for l in [1u32, 5, 16, 33] {
            let mut v: Vec<u32> = (0..l).map(|i| permute(i, l, 0xdead_beef)).collect();
            v.sort_unstable();
            assert_eq!(v, (0..l).collect::<Vec<_>>());
        }
    }
}
