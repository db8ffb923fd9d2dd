//! Wavelength packets and spectra sampled at them.

use std::ops::{Add, AddAssign, Mul, MulAssign};

/// The visible range that camera-frame wavelengths cover, nm (the CIE table's support).
pub const LAMBDA_MIN: f32 = 360.0;
pub const LAMBDA_MAX: f32 = 830.0;
/// The most wavelengths a packet can hold.
pub const MAX_WAVELENGTHS: usize = 64;

/// Camera-frame wavelengths of one sample: a uniform grid over [360, 830] nm with one random
/// offset, λ′_j = 360 + (j + u)·Δ, Δ = 470/n (docs/physics.md §3.6: 32 of them give worst-case
/// p95 ΔE2000 ≈ 0.22 with no other noise). All samples of a packet shift by the same D.
#[derive(Clone, Copy, Debug)]
pub struct Wavelengths {
    lambda: [f32; MAX_WAVELENGTHS],
    n: u32,
}

impl Wavelengths {
    /// `n` (1..=64) wavelengths offset by `u` ∈ [0, 1) of a grid cell.
    pub fn uniform(n: usize, u: f32) -> Self {
        debug_assert!((1..=MAX_WAVELENGTHS).contains(&n));
        let spacing = (LAMBDA_MAX - LAMBDA_MIN) / n as f32;
        let mut lambda = [0.0; MAX_WAVELENGTHS];
        for (j, l) in lambda.iter_mut().take(n).enumerate() {
            *l = LAMBDA_MIN + (j as f32 + u) * spacing;
        }
        Wavelengths {
            lambda,
            n: n as u32,
        }
    }

    /// The same packet scaled by `factor`: the source-frame wavelengths λ = D·λ′.
    #[inline]
    pub fn scaled(&self, factor: f32) -> Self {
        let mut out = *self;
        for l in out.lambda.iter_mut().take(self.len()) {
            *l *= factor;
        }
        out
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.n as usize
    }
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
    #[inline]
    pub fn get(&self, j: usize) -> f32 {
        self.lambda[j]
    }
    /// Grid spacing Δλ of the camera-frame packet, nm.
    #[inline]
    pub fn spacing(&self) -> f32 {
        (LAMBDA_MAX - LAMBDA_MIN) / self.n as f32
    }
    /// The wavelengths in use.
    pub fn as_slice(&self) -> &[f32] {
        &self.lambda[..self.len()]
    }
}

/// A spectral quantity sampled at a packet's wavelengths (radiance per nm, reflectance, ...).
/// Arithmetic runs over the first `n` slots only: the packet's length, or all 64 for
/// constants ([`Sampled::splat`]), so that combining the two keeps the packet's length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampled {
    v: [f32; MAX_WAVELENGTHS],
    n: u32,
}

impl Sampled {
    pub const ZERO: Sampled = Sampled {
        v: [0.0; MAX_WAVELENGTHS],
        n: MAX_WAVELENGTHS as u32,
    };

    /// The same value at every wavelength.
    pub fn splat(v: f32) -> Self {
        Sampled {
            v: [v; MAX_WAVELENGTHS],
            n: MAX_WAVELENGTHS as u32,
        }
    }
    /// Evaluates `f` at each wavelength of `w`.
    #[inline]
    pub fn from_fn(w: &Wavelengths, mut f: impl FnMut(f32) -> f32) -> Self {
        let mut v = [0.0; MAX_WAVELENGTHS];
        for (x, &l) in v.iter_mut().zip(w.as_slice()) {
            *x = f(l);
        }
        Sampled { v, n: w.n }
    }
    /// `f(λ_j, a_j)` for the wavelengths of `w` and the values of `a`.
    #[inline]
    pub fn from_fn_with(w: &Wavelengths, a: &Sampled, mut f: impl FnMut(f32, f32) -> f32) -> Self {
        let mut v = [0.0; MAX_WAVELENGTHS];
        for ((x, &l), &y) in v.iter_mut().zip(w.as_slice()).zip(&a.v) {
            *x = f(l, y);
        }
        Sampled { v, n: w.n }
    }
    #[inline]
    pub fn get(&self, j: usize) -> f32 {
        self.v[j]
    }
    #[inline]
    fn len(&self) -> usize {
        self.n as usize
    }
}

impl Sampled {
    /// The largest value of the packet.
    pub fn largest(&self) -> f32 {
        self.v[..self.n as usize]
            .iter()
            .copied()
            .fold(f32::MIN, f32::max)
    }
}

impl Add for Sampled {
    type Output = Sampled;
    #[inline]
    fn add(mut self, o: Sampled) -> Sampled {
        self += o;
        self
    }
}
impl AddAssign for Sampled {
    #[inline]
    fn add_assign(&mut self, o: Sampled) {
        let n = self.len().min(o.len());
        for (a, b) in self.v[..n].iter_mut().zip(&o.v[..n]) {
            *a += b;
        }
        self.n = n as u32;
    }
}
impl Mul for Sampled {
    type Output = Sampled;
    #[inline]
    fn mul(mut self, o: Sampled) -> Sampled {
        let n = self.len().min(o.len());
        for (a, b) in self.v[..n].iter_mut().zip(&o.v[..n]) {
            *a *= b;
        }
        self.n = n as u32;
        self
    }
}
impl MulAssign<f32> for Sampled {
    #[inline]
    fn mul_assign(&mut self, s: f32) {
        let n = self.len();
        for a in self.v[..n].iter_mut() {
            *a *= s;
        }
    }
}
impl Mul<f32> for Sampled {
    type Output = Sampled;
    #[inline]
    fn mul(mut self, s: f32) -> Sampled {
        self *= s;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_covers_the_visible_range() {
        let w = Wavelengths::uniform(32, 0.5);
        assert_eq!(w.len(), 32);
        assert!((w.get(0) - (360.0 + 0.5 * 470.0 / 32.0)).abs() < 1e-4);
        assert!(w.as_slice().iter().all(|&l| (360.0..830.0).contains(&l)));
        let s = w.scaled(2.0);
        assert!((s.get(3) - 2.0 * w.get(3)).abs() < 1e-4);
    }
}
