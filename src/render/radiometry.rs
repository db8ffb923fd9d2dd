//! How colour is carried through shading: as linear RGB triples (the classical path, and
//! headlight-only renders), or as spectra sampled at a packet's *source-frame* wavelengths
//! λ = D·λ′ (the Doppler path, docs/physics.md §3.1). Shading is written once, generic over
//! [`Radiometry`]; the RGB instance is the identity and costs nothing.

use crate::spectrum::blackbody::Blackbody;
use crate::spectrum::upsample::{Illuminant, Reflectance, white_scaled_into};
use crate::spectrum::{MAX_WAVELENGTHS, Sampled, Spectrum, SpectrumId, Wavelengths};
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
    /// A wavelength-independent factor.
    fn grey(&self, v: f32) -> Self::C;
    /// A blackbody emitter, whose linear sRGB at rest is `rgb`.
    fn blackbody(&self, b: &Blackbody, rgb: Vec3) -> Self::C;
    /// An emitter given as one of the world's spectra, whose linear sRGB at rest is `rgb`.
    fn spectrum(&self, id: SpectrumId, rgb: Vec3) -> Self::C;
    /// A reflectance given as one of the world's spectra, whose colour at rest is `rgb`.
    fn reflectance_spectrum(&self, id: SpectrumId, rgb: Vec3) -> Self::C;
    /// The radiometry for light that reaches a *moving* surface from a source at rest in the
    /// world, whose light the surface receives with frequency ratio `d` = ν_surface/ν_world,
    /// and a brightness factor for the caller to apply (docs/physics.md §5.3): spectra are evaluated
    /// at wavelengths d·λ and scaled by d³ (the flux of a point or distant source) or d⁵
    /// (radiance); in RGB the bolometric d² or d⁴ when the headlight is on.
    fn incoming(&self, d: f64, law: Incoming) -> (Self, f32)
    where
        Self: Sized;
    /// Any emitter the scene describes: RGB, or a blackbody with its RGB.
    #[inline]
    fn emitter(&self, e: &Emitter) -> Self::C {
        match e {
            Emitter::Rgb(rgb) => self.emission(*rgb),
            Emitter::Blackbody { spectrum, rgb } => self.blackbody(spectrum, *rgb),
            Emitter::Spectrum { id, rgb } => self.spectrum(*id, *rgb),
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
    source: Wavelengths<N>,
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
    pub fn new(
        source: Wavelengths<N>,
        scale: f64,
        headlight: bool,
        spectra: &'a [Spectrum],
    ) -> Self {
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
        let r = Reflectance::from_rgb(rgb);
        Sampled::from_fn(&self.source, |l| r.eval(l))
    }
    #[inline]
    fn emission(&self, rgb: Vec3) -> Sampled<N> {
        if rgb == Vec3::ZERO {
            return Sampled::<N>::ZERO;
        }
        let e = Illuminant::from_rgb(rgb);
        Sampled::from_fn_with(&self.source, &self.white, |l, w| e.eval_with_white(l, w))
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
