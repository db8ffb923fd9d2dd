//! How colour is carried through shading: as linear RGB triples (the classical path, and
//! headlight-only renders), or as spectra sampled at a packet's *source-frame* wavelengths
//! λ = D·λ′ (the Doppler path, docs/physics.md §3.1). Shading is written once, generic over
//! [`Radiometry`]; the RGB instance is the identity and costs nothing.

use crate::spectrum::blackbody::Blackbody;
use crate::spectrum::upsample::{Illuminant, Reflectance, UpsampledRgb, white_scaled_into};
use crate::spectrum::{Lambdas, MAX_WAVELENGTHS, Sampled, Spectrum, SpectrumId};
use crate::world::light::Emitter;
use glam::Vec3;
use std::ops::{Add, AddAssign, Mul};

/// A colour value that shading can add, scale and multiply.
pub trait Colour:
    Copy + Add<Output = Self> + AddAssign + Mul<Output = Self> + Mul<f32, Output = Self>
{
    const ZERO: Self;
    /// The largest component (Russian roulette's survival probability).
    fn max_value(&self) -> f32;
    /// a·ka + b·kb + grey, in that order of operations (in one pass for spectra).
    fn weighted_sum(a: &Self, ka: f32, b: &Self, kb: f32, grey: f32) -> Self;
}

impl Colour for Vec3 {
    const ZERO: Self = Vec3::ZERO;
    fn max_value(&self) -> f32 {
        self.max_element()
    }
    #[inline]
    fn weighted_sum(a: &Self, ka: f32, b: &Self, kb: f32, grey: f32) -> Self {
        *a * ka + *b * kb + Vec3::splat(grey)
    }
}

impl<const N: usize> Colour for Sampled<N> {
    const ZERO: Self = Sampled::<N>::ZERO;
    fn max_value(&self) -> f32 {
        self.largest()
    }
    #[inline]
    fn weighted_sum(a: &Self, ka: f32, b: &Self, kb: f32, grey: f32) -> Self {
        Sampled::weighted_sum(a, ka, b, kb, grey)
    }
}

/// Turns the scene's RGB descriptions into the render's colour type.
pub trait Radiometry: Clone {
    type C: Colour;
    /// A reflectance (albedo) given in linear sRGB.
    fn reflectance(&self, rgb: Vec3) -> Self::C;
    /// Emitted or incident radiance/irradiance given in linear sRGB.
    fn emission(&self, rgb: Vec3) -> Self::C;
    /// [`Radiometry::reflectance`] of a colour that changes with every lookup (a filtered
    /// texture's): the same colour, upsampled without the memo.
    fn texel_reflectance(&self, rgb: Vec3) -> Self::C {
        self.reflectance(rgb)
    }
    /// [`Radiometry::emission`] of a colour that changes with every lookup (a sky map's
    /// texel): the same colour, upsampled without the memo.
    fn texel_emission(&self, rgb: Vec3) -> Self::C {
        self.emission(rgb)
    }
    /// A wavelength-independent factor.
    fn grey(&self, v: f32) -> Self::C;
    /// A blackbody emitter, whose linear sRGB at rest is `rgb`.
    fn blackbody(&self, b: &Blackbody, rgb: Vec3) -> Self::C;
    /// An emitter given as one of the world's spectra, whose linear sRGB at rest is `rgb`.
    fn spectrum(&self, id: SpectrumId, rgb: Vec3) -> Self::C;
    /// A reflectance given as one of the world's spectra, whose colour at rest is `rgb`.
    fn reflectance_spectrum(&self, id: SpectrumId, rgb: Vec3) -> Self::C;
    /// An RGB emitter upsampled beforehand ([`Emitter::Upsampled`]): [`Radiometry::emission`]
    /// of its colour, without the upsampling.
    fn upsampled(&self, e: &UpsampledRgb) -> Self::C;
    /// The mixture (1 − t)·a + t·b of two RGB emitters ([`Emitter::Mix`]).
    fn mix(&self, a: &UpsampledRgb, b: &UpsampledRgb, t: f32) -> Self::C;
    /// The radiometry for light that reaches a *moving* surface from a source at rest in the
    /// world, whose light the surface receives with frequency ratio `d` = ν_surface/ν_world,
    /// and a brightness factor for the caller to apply (docs/physics.md §5.3): spectra are evaluated
    /// at wavelengths d·λ and scaled by d³ (the flux of a point or distant source) or d⁵
    /// (radiance); in RGB the bolometric d² or d⁴ when the headlight is on.
    fn incoming(&self, d: f64, law: Incoming) -> (Self, f32)
    where
        Self: Sized;
    /// Any emitter the scene describes: RGB, or a blackbody with its RGB. Inlined always:
    /// where the caller has just built the emitter (the sky's, from a direction), its kind
    /// is known there and the dispatch folds away (9 instructions a spectral sample fewer on
    /// the default scene).
    #[inline(always)]
    fn emitter(&self, e: &Emitter) -> Self::C {
        match e {
            Emitter::Rgb(rgb) => self.texel_emission(*rgb),
            Emitter::Upsampled(u) => self.upsampled(u),
            Emitter::Blackbody { spectrum, rgb } => self.blackbody(spectrum, *rgb),
            Emitter::Spectrum { id, rgb } => self.spectrum(*id, *rgb),
            Emitter::Mix { a, b, t } => self.mix(a, b, *t),
        }
    }
}

/// How light from a world-frame source reaches a moving surface (docs/physics.md §5.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Incoming {
    /// A point source or the sun: flux, F′_λ(λ′) = d³ F_λ(dλ′), bolometric d².
    Flux,
    /// An extended source (the sky): radiance, L′_λ(λ′) = d⁵ L_λ(dλ′), bolometric d⁴.
    Radiance,
}

impl Incoming {
    /// The exponent of d on spectral values (per unit wavelength).
    fn spectral_power(self) -> i32 {
        match self {
            Incoming::Flux => 3,
            Incoming::Radiance => 5,
        }
    }
}

/// Linear RGB: every conversion is the identity. `headlight` says whether brightness changes
/// between frames are shown (bolometrically), which matters only for moving surfaces.
#[derive(Clone)]
pub struct Rgb {
    pub headlight: bool,
}

impl Radiometry for Rgb {
    type C = Vec3;
    #[inline]
    fn reflectance(&self, rgb: Vec3) -> Vec3 {
        rgb
    }
    #[inline]
    fn emission(&self, rgb: Vec3) -> Vec3 {
        rgb
    }
    #[inline]
    fn grey(&self, v: f32) -> Vec3 {
        Vec3::splat(v)
    }
    #[inline]
    fn blackbody(&self, _: &Blackbody, rgb: Vec3) -> Vec3 {
        rgb
    }
    #[inline]
    fn spectrum(&self, _: SpectrumId, rgb: Vec3) -> Vec3 {
        rgb
    }
    #[inline]
    fn reflectance_spectrum(&self, _: SpectrumId, rgb: Vec3) -> Vec3 {
        rgb
    }
    #[inline]
    fn upsampled(&self, e: &UpsampledRgb) -> Vec3 {
        e.rgb
    }
    #[inline]
    fn mix(&self, a: &UpsampledRgb, b: &UpsampledRgb, t: f32) -> Vec3 {
        a.rgb.lerp(b.rgb, t)
    }
    fn incoming(&self, d: f64, law: Incoming) -> (Self, f32) {
        let factor = if self.headlight {
            d.powi(law.spectral_power() - 1).min(f32::MAX as f64) as f32
        } else {
            1.0
        };
        (
            Rgb {
                headlight: self.headlight,
            },
            factor,
        )
    }
}

/// Spectra at the source-frame wavelengths of one camera sample, with every emitter
/// pre-multiplied by `scale` (D⁵ for the headlight) in f64 before it is narrowed to f32: a
/// 2.7 K background seen at D = 1e13 emits 1e-50 per nm at λ = D·λ′, which f32 cannot hold,
/// but D⁵ times it (1e16) it can. Radiance is linear in the emitters, so this equals scaling
/// the result. `headlight` says whether brightness changes between frames are applied (for
/// light reaching moving surfaces, see [`Radiometry::incoming`]).
///
/// `spectra` are the world's given spectra, which emitters and materials refer to by id.
#[derive(Clone)]
pub struct Spectral<'a, const N: usize = MAX_WAVELENGTHS> {
    source: Lambdas<N>,
    /// The sRGB white W(λ) at those wavelengths, times `scale`, shared by every RGB emitter.
    white: Sampled<N>,
    scale: f64,
    headlight: bool,
    spectra: &'a [Spectrum],
    /// Whether light reaching moving surfaces is shifted (off for the unshifted spectral path).
    shift: bool,
}

impl<'a, const N: usize> Spectral<'a, N> {
    #[inline(always)]
    pub fn new(source: Lambdas<N>, scale: f64, headlight: bool, spectra: &'a [Spectrum]) -> Self {
        let white = Sampled::from_slice_fn(&source, |l, out| white_scaled_into(l, scale, out));
        Spectral {
            source,
            white,
            scale,
            headlight,
            spectra,
            shift: true,
        }
    }

    /// An RGB emitter's spectrum `e` at the source wavelengths, with the white and its scale.
    #[inline]
    fn illuminant(&self, e: Illuminant) -> Sampled<N> {
        Sampled::from_slots_with(&self.source, &self.white, |l, w| e.eval_with_white(l, w))
    }

    /// Reflectance spectrum `r` at the source wavelengths.
    #[inline(always)]
    fn reflectance_of(&self, r: Reflectance) -> Sampled<N> {
        Sampled::from_slots(&self.source, |l| r.eval(l))
    }

    /// RGB radiance `rgb` upsampled by `upsample` (with the memo or without), at the source
    /// wavelengths; black without upsampling.
    #[inline(always)]
    fn emission_of(&self, rgb: Vec3, upsample: impl FnOnce(Vec3) -> Illuminant) -> Sampled<N> {
        if rgb == Vec3::ZERO {
            return Sampled::<N>::ZERO;
        }
        self.illuminant(upsample(rgb))
    }

    /// The same, with the frequency change of light reaching moving surfaces applied or not
    /// (the Doppler shift off: only the headlight's bolometric d² or d⁴ remains).
    pub fn shifting(mut self, shift: bool) -> Self {
        self.shift = shift;
        self
    }
}

impl<const N: usize> Radiometry for Spectral<'_, N> {
    type C = Sampled<N>;
    #[inline]
    fn reflectance(&self, rgb: Vec3) -> Sampled<N> {
        self.reflectance_of(Reflectance::from_rgb(rgb))
    }
    #[inline]
    fn emission(&self, rgb: Vec3) -> Sampled<N> {
        self.emission_of(rgb, Illuminant::from_rgb)
    }
    #[inline]
    fn texel_reflectance(&self, rgb: Vec3) -> Sampled<N> {
        self.reflectance_of(Reflectance::from_texel(rgb))
    }
    #[inline]
    fn texel_emission(&self, rgb: Vec3) -> Sampled<N> {
        self.emission_of(rgb, Illuminant::from_texel)
    }
    #[inline]
    fn grey(&self, v: f32) -> Sampled<N> {
        Sampled::splat(v)
    }
    #[inline]
    fn blackbody(&self, b: &Blackbody, _: Vec3) -> Sampled<N> {
        Sampled::from_fn(&self.source, |l| {
            (b.eval(l as f64) * self.scale).min(f32::MAX as f64) as f32
        })
    }
    #[inline]
    fn spectrum(&self, id: SpectrumId, _: Vec3) -> Sampled<N> {
        let s = &self.spectra[id.0 as usize];
        Sampled::from_fn(&self.source, |l| {
            (s.eval(l as f64) * self.scale).min(f32::MAX as f64) as f32
        })
    }
    #[inline]
    fn reflectance_spectrum(&self, id: SpectrumId, _: Vec3) -> Sampled<N> {
        let s = &self.spectra[id.0 as usize];
        Sampled::from_fn(&self.source, |l| s.eval(l as f64) as f32)
    }
    #[inline]
    fn upsampled(&self, e: &UpsampledRgb) -> Sampled<N> {
        self.illuminant(e.spectrum)
    }
    #[inline]
    fn mix(&self, a: &UpsampledRgb, b: &UpsampledRgb, t: f32) -> Sampled<N> {
        // The spectra were upsampled when the world was built: no table fetch here.
        let (a, b) = (a.spectrum, b.spectrum);
        Sampled::from_slots_with(&self.source, &self.white, |l, w| {
            (1.0 - t) * a.eval_with_white(l, w) + t * b.eval_with_white(l, w)
        })
    }
    fn incoming(&self, d: f64, law: Incoming) -> (Self, f32) {
        // Wavelengths far beyond any spectrum's support are clamped to stay finite; the power
        // of d goes through logarithms so that it cannot overflow (as for D⁵ at the camera).
        let d = d.clamp(1e-30, 1e30);
        if !self.shift {
            let power = law.spectral_power() - 1;
            let factor = if self.headlight {
                (power as f64 * d.ln()).min(700.0).exp()
            } else {
                1.0
            };
            return (self.clone(), factor.min(f32::MAX as f64) as f32);
        }
        let scale = if self.headlight {
            (law.spectral_power() as f64 * d.ln() + self.scale.ln())
                .min(700.0)
                .exp()
        } else {
            self.scale
        };
        let source = self.source.scaled(d as f32);
        (
            Spectral::new(source, scale, self.headlight, self.spectra).shifting(true),
            1.0,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::blackbody::xyz_of;
    use crate::spectrum::xyz_to_linear_srgb;

    /// A texel's colour, upsampled without the memo, is the same spectrum bit for bit as the
    /// memo's (asked twice, so that the second reads the memo).
    #[test]
    fn texels_skip_the_memo_but_not_the_spectrum() {
        let w: crate::spectrum::Wavelengths<8> = crate::spectrum::Wavelengths::visible(8, 0.61);
        let r = Spectral::new(*w.lambdas(), 1.7, true, &[]);
        let mut next = crate::spectrum::uniforms(0x5eed);
        for _ in 0..200 {
            let rgb = Vec3::new(next(), next(), next()) * 3.0;
            for _ in 0..2 {
                let (a, b) = (r.reflectance(rgb), r.texel_reflectance(rgb));
                let (c, d) = (r.emission(rgb), r.texel_emission(rgb));
                for j in 0..8 {
                    assert_eq!(a.get(j).to_bits(), b.get(j).to_bits(), "{rgb}");
                    assert_eq!(c.get(j).to_bits(), d.get(j).to_bits(), "{rgb}");
                }
            }
        }
    }

    /// A mixture's spectrum is the mixture of its colours' spectra, wavelength by wavelength,
    /// and its colour at rest the mixture of theirs (the default sky's horizon and zenith).
    #[test]
    fn a_mixture_of_emitters_mixes_their_spectra() {
        let (ra, rb) = (Vec3::new(0.75, 0.82, 0.95), Vec3::new(0.18, 0.32, 0.75));
        let (a, b) = (UpsampledRgb::new(ra), UpsampledRgb::new(rb));
        let w: crate::spectrum::Wavelengths<16> = crate::spectrum::Wavelengths::visible(13, 0.37);
        let r = Spectral::new(*w.lambdas(), 2.5, true, &[]);
        for t in [0.0, 0.3, 0.5, 1.0] {
            let mix = r.mix(&a, &b, t);
            let (sa, sb) = (r.emission(ra), r.emission(rb));
            for j in 0..w.len() {
                let expected = (1.0 - t) * sa.get(j) + t * sb.get(j);
                assert!(
                    (mix.get(j) - expected).abs() <= 1e-6 * expected.abs(),
                    "t {t}, λ {}: {} vs {expected}",
                    w.get(j),
                    mix.get(j)
                );
            }
            // At rest, integrated on a fine grid: the blend of the two RGB colours, to the
            // upsampling's round-trip accuracy (7 % of the largest channel, as for one colour).
            let mixed = xyz_of(|l| {
                let l = l as f32;
                ((1.0 - t) * a.spectrum.eval(l) + t * b.spectrum.eval(l)) as f64
            });
            let (back, blend) = (xyz_to_linear_srgb(mixed).as_vec3(), ra.lerp(rb, t));
            assert!(
                (back - blend).abs().max_element() < 0.07 * blend.max_element(),
                "t {t}: {back} vs {blend}"
            );
        }
        let e = Emitter::Mix { a, b, t: 0.25 };
        assert_eq!(e.rgb(), ra.lerp(rb, 0.25));
        assert_eq!(Rgb { headlight: true }.emitter(&e), ra.lerp(rb, 0.25));
    }
}
