//! Wavelength packets and spectra sampled at them.

use std::ops::{Add, AddAssign, Mul, MulAssign};

/// The visible range that camera-frame wavelengths cover, nm (the CIE table's support).
pub const LAMBDA_MIN: f32 = 360.0;
pub const LAMBDA_MAX: f32 = 830.0;
/// The most wavelengths a packet can hold.
pub const MAX_WAVELENGTHS: usize = 64;

/// Camera-frame wavelengths of one sample: a stratified grid over [360, 830] nm with one
/// random offset `u`, λ′_j = G((j + u)/n), where G maps [0, 1] onto the visible range with more
/// wavelengths where the colour-matching functions are large ([`Wavelengths::visible`],
/// docs/physics.md §3.6), or evenly ([`Wavelengths::uniform`]). Each wavelength carries its
/// weight w_j = 1/(n·p(λ′_j)), nm, so that Σ w_j f(λ′_j) estimates ∫ f dλ′ without bias for any
/// f. All samples of a packet shift by the same D.
///
/// A packet may also carry one wavelength per emission line of the scene after the grid
/// ([`Wavelengths::with_lines`]), with weights from the maximum heuristic.
///
/// The packet holds up to `N` wavelengths (`N` slots): the renderer picks the smallest of 8,
/// 16, 32 and 64 that holds a sample's, because spectra are copied and combined whole, and 64
/// slots for 8 wavelengths made the copies most of a spectral sample's cost.
#[derive(Clone, Copy, Debug)]
pub struct Wavelengths<const N: usize = MAX_WAVELENGTHS> {
    lambda: Lambdas<N>,
    /// Per-wavelength weights w_j, nm.
    weight: [f32; N],
}

/// Wavelengths without weights, nm, up to `N`: where spectra are evaluated. A packet's
/// camera-frame λ′ ([`Wavelengths::lambdas`]), or its source-frame λ = D·λ′
/// ([`Lambdas::scaled`]), which is all that the radiometry keeps: a whole packet is over 128
/// bytes from 16 slots on, and its copies were calls to `memcpy`. Slots past the length hold 0.
#[derive(Clone, Copy, Debug)]
pub struct Lambdas<const N: usize = MAX_WAVELENGTHS> {
    v: [f32; N],
    n: u32,
}

impl<const N: usize> Lambdas<N> {
    /// The same wavelengths times `factor`: λ = D·λ′.
    #[inline]
    pub fn scaled(&self, factor: f32) -> Self {
        let mut out = *self;
        out.scale(factor);
        out
    }

    /// [`Self::scaled`] in place (over all slots, which vectorises: 0 stays 0).
    #[inline]
    pub fn scale(&mut self, factor: f32) {
        for l in self.v.iter_mut() {
            *l *= factor;
        }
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
        self.v[j]
    }
    /// The wavelengths in use.
    #[inline]
    pub fn as_slice(&self) -> &[f32] {
        &self.v[..self.len()]
    }
    /// All `N` slots: the wavelengths in use, then zeros.
    #[inline]
    pub fn slots(&self) -> &[f32; N] {
        &self.v
    }
}

/// Nodes of the visible grid's map G: G is linear between G(k/K) = F⁻¹(k/K), where F⁻¹ is the
/// inverse distribution of a density p(λ) ∝ 1/cosh²(a (λ − λ₀)), the form of pbrt-v4's
/// visible-wavelength density (its `VisibleWavelengthsPDF`; Pharr, Jakob & Humphreys 2023),
/// a smooth bound on the colour-matching functions, with terrell's own width and centre
/// ([`VISIBLE_WIDTH`], [`VISIBLE_CENTRE_NM`]; docs/physics.md §3.6).
/// The density of λ = G(u) is then constant between nodes, 1/(K·(G_{k+1} − G_k)), and that is
/// the density the weights use: exact, whatever the table's resolution.
const VISIBLE_NODES: usize = 256;

/// a of the visible grid's density, per nm: wider than pbrt-v4's 0.0072 and centred lower than
/// its 538 nm. Chosen by one packet's colour error (`packet_error` in tests/it/spectral.rs,
/// blackbodies and upsampled RGB seen at D = 0.5 to 2): p95 ΔE2000 4.9 at 8 wavelengths where
/// pbrt-v4's parameters give 7.6, within 0.06 of them at 16 to 32 (docs/physics.md §3.6).
const VISIBLE_WIDTH: f64 = 0.005;
/// λ₀ of the visible grid's density, nm.
const VISIBLE_CENTRE_NM: f64 = 520.0;

fn visible_nodes() -> &'static [f32; VISIBLE_NODES + 1] {
    static NODES: std::sync::LazyLock<[f32; VISIBLE_NODES + 1]> = std::sync::LazyLock::new(|| {
        // F⁻¹ of p(λ) ∝ sech²(a (λ − λ₀)) on [360, 830]: F(λ) ∝ tanh(a (λ − λ₀)) − tanh(a (360 − λ₀)).
        let (a, centre) = (VISIBLE_WIDTH, VISIBLE_CENTRE_NM);
        let (t0, t1) = (
            (a * (LAMBDA_MIN as f64 - centre)).tanh(),
            (a * (LAMBDA_MAX as f64 - centre)).tanh(),
        );
        let mut g = [0.0; VISIBLE_NODES + 1];
        for (k, x) in g.iter_mut().enumerate() {
            let u = k as f64 / VISIBLE_NODES as f64;
            *x = (centre + (t0 + u * (t1 - t0)).atanh() / a) as f32;
        }
        // The ends exactly, so that the grid covers the range and no more.
        g[0] = LAMBDA_MIN;
        g[VISIBLE_NODES] = LAMBDA_MAX;
        g
    });
    &NODES
}

/// The visible grid's density per wavelength for `n` wavelengths, n·p(λ), at λ nm (per nm):
/// zero outside [360, 830].
pub fn visible_density(n: usize, lambda: f32) -> f32 {
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return 0.0;
    }
    let g = visible_nodes();
    let k = (g.partition_point(|&x| x <= lambda).max(1) - 1).min(VISIBLE_NODES - 1);
    n as f32 / (VISIBLE_NODES as f32 * (g[k + 1] - g[k]))
}

impl<const N: usize> Wavelengths<N> {
    /// `n` (1..=N) wavelengths evenly spaced, offset by `u` ∈ [0, 1) of a grid cell: λ′_j = 360 +
    /// (j + u)·Δ, Δ = 470/n, each of weight Δ.
    pub fn uniform(n: usize, u: f32) -> Self {
        debug_assert!((1..=N).contains(&n));
        let spacing = (LAMBDA_MAX - LAMBDA_MIN) / n as f32;
        let mut lambda = [0.0; N];
        let mut weight = [0.0; N];
        for j in 0..n {
            lambda[j] = LAMBDA_MIN + (j as f32 + u) * spacing;
            weight[j] = spacing;
        }
        Wavelengths {
            lambda: Lambdas {
                v: lambda,
                n: n as u32,
            },
            weight,
        }
    }

    /// `n` (1..=N) wavelengths at λ′_j = G((j + u)/n), u ∈ [0, 1): denser where the eye is
    /// sensitive (see [`VISIBLE_NODES`]), each of weight 1/(n·p(λ′_j)). What the renderer uses:
    /// fewer wavelengths reach a colour error than on the even grid (docs/physics.md §3.6).
    pub fn visible(n: usize, u: f32) -> Self {
        debug_assert!((1..=N).contains(&n));
        let mut w = Wavelengths {
            lambda: Lambdas {
                v: [0.0; N],
                n: n as u32,
            },
            weight: [0.0; N],
        };
        // Nodes per wavelength: the step in x, and the weight per unit of cell width.
        let step = VISIBLE_NODES as f32 / n as f32;
        let mut done = 0;
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked above).
            done = unsafe { w.visible_avx2(u, step) };
        }
        let g = visible_nodes();
        for j in done..n {
            let x = (j as f32 + u) * step;
            // Through i32, which converts in one instruction (x is in [0, 256)).
            let k = (x as i32).clamp(0, VISIBLE_NODES as i32 - 1) as usize;
            let cell = g[k + 1] - g[k];
            w.lambda.v[j] = g[k] + (x - k as f32) * cell;
            w.weight[j] = cell * step;
        }
        w
    }

    /// The first wavelengths of [`Wavelengths::visible`], eight at a time: the same
    /// operations on eight lanes (the table read by gathers), so the same bits. Returns how
    /// many it filled, a multiple of eight; the loop above does the rest. The lookups were a
    /// ninth of a spectral sample's instructions.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn visible_avx2(&mut self, u: f32, step: f32) -> usize {
        use std::arch::x86_64::*;
        let g = visible_nodes();
        let full = self.len() / 8 * 8;
        let (vu, vstep) = (_mm256_set1_ps(u), _mm256_set1_ps(step));
        let last = _mm256_set1_epi32(VISIBLE_NODES as i32 - 1);
        for j0 in (0..full).step_by(8) {
            let j = _mm256_add_epi32(
                _mm256_set1_epi32(j0 as i32),
                _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
            );
            let x = _mm256_mul_ps(_mm256_add_ps(_mm256_cvtepi32_ps(j), vu), vstep);
            // x is in [0, 256]: truncation is `as i32`'s, then the same clamp.
            let k = _mm256_min_epi32(
                _mm256_max_epi32(_mm256_cvttps_epi32(x), _mm256_setzero_si256()),
                last,
            );
            // SAFETY: k and k + 1 are within the table's 257 entries (k ≤ 255), and
            // j0 + 8 ≤ len ≤ N, so the stores stay inside both arrays.
            unsafe {
                let g0 = _mm256_i32gather_ps::<4>(g.as_ptr(), k);
                let g1 =
                    _mm256_i32gather_ps::<4>(g.as_ptr(), _mm256_add_epi32(k, _mm256_set1_epi32(1)));
                let cell = _mm256_sub_ps(g1, g0);
                let offset = _mm256_sub_ps(x, _mm256_cvtepi32_ps(k));
                let lambda = _mm256_add_ps(g0, _mm256_mul_ps(offset, cell));
                _mm256_storeu_ps(self.lambda.v.as_mut_ptr().add(j0), lambda);
                _mm256_storeu_ps(self.weight.as_mut_ptr().add(j0), _mm256_mul_ps(cell, vstep));
            }
        }
        full
    }

    /// The grid of [`Wavelengths::visible`] (`n`, `u`) and after it one wavelength per line
    /// of `lines` (source-frame profiles, seen with Doppler factor `doppler`, so at λ′ = λ/D),
    /// drawn from the line's profile at a golden-ratio sequence started at `u_lines`. The
    /// wavelengths are combined by the maximum heuristic over the grid (density n·p(λ′) on
    /// 360–830 nm) and the lines (D·g(D·λ′) each): a wavelength counts, with weight 1/p,
    /// only where its own technique's density p is the largest. The sum Σ w_j f(λ′_j) is then
    /// an unbiased estimate of ∫ f dλ′ over 360–830 nm for any f, and a line narrower than the
    /// grid's spacing is seen through its own wavelength alone, without the rare grid hits
    /// the balance heuristic would add as noise (docs/physics.md §3.7). The caller keeps `n + lines.len()` ≤ `N`.
    #[inline(always)]
    pub fn with_lines(n: usize, u: f32, lines: &[super::Line], u_lines: f32, doppler: f64) -> Self {
        let mut w = Wavelengths::visible(n, u);
        if lines.is_empty() {
            return w;
        }
        debug_assert!(n + lines.len() <= N);
        let d = doppler.clamp(1e-30, 1e30);
        for (k, line) in lines.iter().enumerate() {
            let uk = (u_lines as f64 + k as f64 * crate::sampling::GOLDEN).fract();
            // Keep u inside (0, 1): the profile's quantile is infinite at the ends.
            let uk = uk.clamp(1e-12, 1.0 - 1e-12);
            w.lambda.v[n + k] = (line.sample(uk) / d) as f32;
        }
        w.lambda.n = (n + lines.len()) as u32;
        for j in 0..w.len() {
            let l = w.lambda.v[j] as f64;
            // The grid's own wavelengths know their density; a line's looks it up.
            let grid = if j < n {
                1.0 / w.weight[j] as f64
            } else {
                visible_density(n, w.lambda.v[j]) as f64
            };
            let density = |k: usize| d * lines[k].pdf(d * l);
            let weight = if j < n {
                // A grid wavelength counts where no line's density exceeds the grid's.
                let lines_max = (0..lines.len()).map(density).fold(0.0, f64::max);
                if lines_max <= grid { 1.0 / grid } else { 0.0 }
            } else {
                // A line's own wavelength counts where its density is the largest.
                let own = density(j - n);
                let others = (0..lines.len())
                    .filter(|&k| k != j - n)
                    .map(density)
                    .fold(0.0, f64::max);
                if own > grid && own >= others {
                    1.0 / own
                } else {
                    0.0
                }
            };
            w.weight[j] = weight as f32;
        }
        w
    }

    /// The weight of wavelength `j` in Σ w_j f(λ′_j) ≈ ∫ f dλ′, nm.
    #[inline]
    pub fn weight(&self, j: usize) -> f32 {
        self.weight[j]
    }

    /// The wavelengths without their weights.
    #[inline]
    pub fn lambdas(&self) -> &Lambdas<N> {
        &self.lambda
    }
    /// The source-frame wavelengths λ = D·λ′ for `factor` D.
    #[inline]
    pub fn scaled(&self, factor: f32) -> Lambdas<N> {
        self.lambda.scaled(factor)
    }

    /// The same packet, its wavelengths times `factor` and its weights kept: for tests that
    /// need packets reaching past the visible range.
    #[cfg(test)]
    pub(crate) fn stretched(&self, factor: f32) -> Self {
        let mut out = *self;
        out.lambda.scale(factor);
        out
    }

    #[inline]
    pub fn len(&self) -> usize {
        self.lambda.len()
    }
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.lambda.is_empty()
    }
    #[inline]
    pub fn get(&self, j: usize) -> f32 {
        self.lambda.v[j]
    }
    /// The wavelengths in use.
    pub fn as_slice(&self) -> &[f32] {
        self.lambda.as_slice()
    }
    /// The weights of the wavelengths in use, nm ([`Self::weight`]).
    pub fn weights(&self) -> &[f32] {
        &self.weight[..self.len()]
    }
    /// The weights in all `N` slots (those past the length are not used).
    #[inline]
    pub fn weight_slots(&self) -> &[f32; N] {
        &self.weight
    }
}

/// A spectral quantity sampled at a packet's wavelengths (radiance per nm, reflectance, ...).
/// Its length `n` is the packet's, or `N` for constants ([`Sampled::splat`]), so that
/// combining the two keeps the packet's length; arithmetic runs over all `N` slots (it
/// vectorises), and slots past the length are never read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampled<const N: usize = MAX_WAVELENGTHS> {
    v: [f32; N],
    n: u32,
}

impl<const N: usize> Sampled<N> {
    pub const ZERO: Self = Sampled {
        v: [0.0; N],
        n: N as u32,
    };

    /// The same value at every wavelength.
    pub fn splat(v: f32) -> Self {
        Sampled {
            v: [v; N],
            n: N as u32,
        }
    }
    /// Evaluates `f` at each wavelength of `w`.
    #[inline]
    pub fn from_fn(w: &Lambdas<N>, mut f: impl FnMut(f32) -> f32) -> Self {
        let mut v = [0.0; N];
        for (x, &l) in v.iter_mut().zip(w.as_slice()) {
            *x = f(l);
        }
        Sampled { v, n: w.n }
    }
    /// Values that `f` writes for the wavelengths of `w` at once (`f(λ, out)`, both of
    /// `w.len()` entries), for loops that take several wavelengths a step.
    #[inline]
    pub fn from_slice_fn(w: &Lambdas<N>, f: impl FnOnce(&[f32], &mut [f32])) -> Self {
        let mut v = [0.0; N];
        f(w.as_slice(), &mut v[..w.len()]);
        Sampled { v, n: w.n }
    }
    /// `f(λ_j, a_j)` for the wavelengths of `w` and the values of `a`, evaluated at every one
    /// of the `N` slots, those past the packet's length too (at wavelength 0, with `a`'s
    /// leftovers): a loop of fixed length,
    /// which vectorises where `f` does; the slots past the length are never read. For `f`
    /// that is cheap and finite everywhere, as the sigmoid spectra are: evaluated one
    /// wavelength at a time, an RGB emitter was a fifth of a spectral sample.
    #[inline]
    pub fn from_slots_with(
        w: &Lambdas<N>,
        a: &Sampled<N>,
        mut f: impl FnMut(f32, f32) -> f32,
    ) -> Self {
        let mut v = [0.0; N];
        for ((x, &l), &y) in v.iter_mut().zip(&w.v).zip(&a.v) {
            *x = f(l, y);
        }
        Sampled { v, n: w.n }
    }
    /// [`Sampled::from_fn`] at every slot (see [`Sampled::from_slots_with`]).
    #[inline]
    pub fn from_slots(w: &Lambdas<N>, mut f: impl FnMut(f32) -> f32) -> Self {
        let mut v = [0.0; N];
        for (x, &l) in v.iter_mut().zip(&w.v) {
            *x = f(l);
        }
        Sampled { v, n: w.n }
    }
    #[inline]
    pub fn get(&self, j: usize) -> f32 {
        self.v[j]
    }
    /// All `N` slots (those past the length hold whatever arithmetic left there).
    #[inline]
    pub fn slots(&self) -> &[f32; N] {
        &self.v
    }
}

impl<const N: usize> Sampled<N> {
    /// a·ka + b·kb + grey per wavelength, in one pass (the same operations, in the same order,
    /// as the three packet operations it replaces), over the shorter packet.
    #[inline]
    pub fn weighted_sum(a: &Self, ka: f32, b: &Self, kb: f32, grey: f32) -> Self {
        let mut v = [0.0; N];
        for ((x, &p), &q) in v.iter_mut().zip(&a.v).zip(&b.v) {
            *x = p * ka + q * kb + grey;
        }
        Sampled { v, n: a.n.min(b.n) }
    }

    /// The largest value of the packet.
    pub fn largest(&self) -> f32 {
        self.v[..self.n as usize]
            .iter()
            .copied()
            .fold(f32::MIN, f32::max)
    }
}

impl<const N: usize> Add for Sampled<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self += o;
        self
    }
}
impl<const N: usize> AddAssign for Sampled<N> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        // Over all N slots, which vectorises: those past the length are never read.
        for (a, b) in self.v.iter_mut().zip(&o.v) {
            *a += b;
        }
        self.n = self.n.min(o.n);
    }
}
impl<const N: usize> Mul for Sampled<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, o: Self) -> Self {
        for (a, b) in self.v.iter_mut().zip(&o.v) {
            *a *= b;
        }
        self.n = self.n.min(o.n);
        self
    }
}
impl<const N: usize> MulAssign<f32> for Sampled<N> {
    #[inline]
    fn mul_assign(&mut self, s: f32) {
        for a in self.v.iter_mut() {
            *a *= s;
        }
    }
}
impl<const N: usize> Mul<f32> for Sampled<N> {
    type Output = Self;
    #[inline]
    fn mul(mut self, s: f32) -> Self {
        self *= s;
        self
    }
}

#[cfg(test)]
mod tests {
    /// The grid filled eight wavelengths at a time (AVX2, where the processor has it) equals
    /// the grid's definition evaluated one wavelength at a time, bit for bit, for every size
    /// of packet and offsets from 0 to just below 1; slots past the grid stay zero.
    #[test]
    fn the_visible_grid_is_its_definition_bit_for_bit() {
        let g = visible_nodes();
        for n in 1..=MAX_WAVELENGTHS {
            for k in 0..=64u32 {
                let u = (k as f32 / 64.0).min(1.0 - f32::EPSILON / 2.0);
                let w = Wavelengths::<MAX_WAVELENGTHS>::visible(n, u);
                let step = VISIBLE_NODES as f32 / n as f32;
                for j in 0..MAX_WAVELENGTHS {
                    let (lambda, weight) = if j < n {
                        let x = (j as f32 + u) * step;
                        let k = (x as i32).clamp(0, VISIBLE_NODES as i32 - 1) as usize;
                        let cell = g[k + 1] - g[k];
                        (g[k] + (x - k as f32) * cell, cell * step)
                    } else {
                        (0.0, 0.0)
                    };
                    assert_eq!(
                        w.lambda.v[j].to_bits(),
                        lambda.to_bits(),
                        "n {n}, u {u}, j {j}"
                    );
                    assert_eq!(
                        w.weight[j].to_bits(),
                        weight.to_bits(),
                        "n {n}, u {u}, j {j}"
                    );
                }
            }
        }
    }

    use super::*;

    #[test]
    fn grid_covers_the_visible_range() {
        let w: Wavelengths = Wavelengths::uniform(32, 0.5);
        assert_eq!(w.len(), 32);
        assert!((w.get(0) - (360.0 + 0.5 * 470.0 / 32.0)).abs() < 1e-4);
        assert!(w.as_slice().iter().all(|&l| (360.0..830.0).contains(&l)));
        let s = w.scaled(2.0);
        assert!((s.get(3) - 2.0 * w.get(3)).abs() < 1e-4);
    }
}

#[cfg(test)]
mod visible_tests {
    use super::*;

    /// Σ w_j f(λ′_j) averaged over offsets u is ∫ f over 360–830 nm, for f whose integral is
    /// known in closed form: a constant (470 nm), a line's slope and an exponential.
    #[test]
    fn the_visible_grid_estimates_integrals_without_bias() {
        let (a, b) = (LAMBDA_MIN as f64, LAMBDA_MAX as f64);
        type Case = (fn(f64) -> f64, f64);
        let cases: [Case; 3] = [
            (|_| 1.0, b - a),
            (|l| l, (b * b - a * a) / 2.0),
            (
                |l| (-(l - 360.0) / 100.0).exp(),
                100.0 * (1.0 - (-(b - a) / 100.0).exp()),
            ),
        ];
        for n in [8, 16, 32] {
            for (f, exact) in cases {
                let m = 20_000;
                let sum: f64 = (0..m)
                    .map(|i| {
                        let w: Wavelengths = Wavelengths::visible(n, (i as f32 + 0.5) / m as f32);
                        (0..n)
                            .map(|j| w.weight(j) as f64 * f(w.get(j) as f64))
                            .sum::<f64>()
                    })
                    .sum();
                let mean = sum / m as f64;
                assert!(
                    (mean / exact - 1.0).abs() < 1e-4,
                    "n {n}: {mean} vs {exact}"
                );
            }
        }
    }

    /// The grid covers the range in increasing order, denser near its centre than at the ends, and
    /// the density the line wavelengths look up is the one the grid's weights use.
    #[test]
    fn the_visible_grid_is_denser_where_the_eye_sees() {
        let w: Wavelengths = Wavelengths::visible(32, 0.3);
        let l = w.as_slice();
        assert!(l.windows(2).all(|p| p[0] < p[1]));
        assert!(l[0] >= LAMBDA_MIN && l[31] < LAMBDA_MAX);
        // Spacing where the grid starts, near its centre and where it ends.
        let mid = l
            .iter()
            .position(|&v| v > VISIBLE_CENTRE_NM as f32)
            .unwrap();
        let (start, middle, end) = (l[1] - l[0], l[mid] - l[mid - 1], l[31] - l[30]);
        assert!(
            middle < 0.7 * start && middle < 0.5 * end,
            "{start} {middle} {end}"
        );
        for j in 0..32 {
            let p = visible_density(32, w.get(j));
            assert!(
                (p * w.weight(j) - 1.0).abs() < 1e-4,
                "{j}: {p} × {}",
                w.weight(j)
            );
        }
        assert_eq!(visible_density(32, 359.0), 0.0);
        assert_eq!(visible_density(32, 831.0), 0.0);
    }
}

#[cfg(test)]
mod lines_tests {
    use super::*;
    use crate::spectrum::Line;

    /// The estimate Σ w_j f(λ′_j) of ∫ f over many packets, for f a narrow line that a wider
    /// one overlaps (both given wavelengths), at D = 1 and D = 1.3.
    #[test]
    fn overlapping_lines_are_estimated_without_bias() {
        let narrow = Line {
            center_nm: 550.0,
            fwhm_nm: 0.05,
            power: 1.0,
        };
        let wide = Line {
            center_nm: 550.0,
            fwhm_nm: 0.5,
            power: 1.0,
        };
        for d in [1.0, 1.3] {
            let n = 20_000;
            let mut sum = 0.0;
            for i in 0..n {
                let u = (i as f64 + 0.5) / n as f64;
                let v = (i as f64 * 0.754_877_666).fract();
                let w: Wavelengths =
                    Wavelengths::with_lines(32, v as f32, &[narrow, wide], u as f32, d);
                for j in 0..w.len() {
                    // The observed line: D·g(D·λ′) has unit area in λ′.
                    let l = w.get(j) as f64;
                    sum += w.weight(j) as f64 * d * narrow.eval(d * l);
                }
            }
            let mean = sum / n as f64;
            assert!((mean - 1.0).abs() < 2e-3, "D {d}: {mean}");
        }
    }
}
