//! How colour is carried through shading: as linear RGB triples (the classical path, and
//! headlight-only renders), or as spectra sampled at a packet's *source-frame* wavelengths
//! λ = D·λ′ (the Doppler path, physics.md §3.1). Shading is written once, generic over
//! [`Radiometry`]; the RGB instance is the identity and costs nothing.

use crate::scene::light::Emitter;
use crate::spectrum::blackbody::Blackbody;
use crate::spectrum::upsample::{Illuminant, Reflectance, white_in, white_table};
use crate::spectrum::{Sampled, Wavelengths};
use glam::Vec3;
use std::ops::{Add, AddAssign, Mul};

/// A colour value that shading can add, scale and multiply.
pub trait Colour:
    Copy + Add<Output = Self> + AddAssign + Mul<Output = Self> + Mul<f32, Output = Self>
{
    const ZERO: Self;
}

impl Colour for Vec3 {
    const ZERO: Self = Vec3::ZERO;
}

impl Colour for Sampled {
    const ZERO: Self = Sampled::ZERO;
}

/// Turns the scene's RGB descriptions into the render's colour type.
pub trait Radiometry {
    type C: Colour;
    /// A reflectance (albedo) given in linear sRGB.
    fn reflectance(&self, rgb: Vec3) -> Self::C;
    /// Emitted or incident radiance/irradiance given in linear sRGB.
    fn emission(&self, rgb: Vec3) -> Self::C;
    /// A wavelength-independent factor.
    fn grey(&self, v: f32) -> Self::C;
    /// A blackbody emitter, whose linear sRGB at rest is `rgb`.
    fn blackbody(&self, b: &Blackbody, rgb: Vec3) -> Self::C;
    /// Any emitter the scene describes: RGB, or a blackbody with its RGB.
    #[inline]
    fn emitter(&self, e: &Emitter) -> Self::C {
        match e {
            Emitter::Rgb(rgb) => self.emission(*rgb),
            Emitter::Blackbody { spectrum, rgb } => self.blackbody(spectrum, *rgb),
        }
    }
}

/// Linear RGB: every conversion is the identity.
pub struct Rgb;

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
}

/// Spectra at the source-frame wavelengths of one camera sample, with every emitter
/// pre-multiplied by `scale` (D⁵ for the headlight) in f64 before it is narrowed to f32: a
/// 2.7 K background seen at D = 1e13 emits 1e-50 per nm at λ = D·λ′, which f32 cannot hold,
/// but D⁵ times it (1e16) it can. Radiance is linear in the emitters, so this equals scaling
/// the result.
pub struct Spectral {
    source: Wavelengths,
    /// The sRGB white W(λ) at those wavelengths, times `scale`, shared by every RGB emitter.
    white: Sampled,
    scale: f64,
}

impl Spectral {
    pub fn new(source: Wavelengths, scale: f64) -> Self {
        let table = white_table();
        let white = Sampled::from_fn(&source, |l| {
            (white_in(table, l) as f64 * scale).min(f32::MAX as f64) as f32
        });
        Spectral {
            source,
            white,
            scale,
        }
    }
}

impl Radiometry for Spectral {
    type C = Sampled;
    #[inline]
    fn reflectance(&self, rgb: Vec3) -> Sampled {
        let r = Reflectance::from_rgb(rgb);
        Sampled::from_fn(&self.source, |l| r.eval(l))
    }
    #[inline]
    fn emission(&self, rgb: Vec3) -> Sampled {
        if rgb == Vec3::ZERO {
            return Sampled::ZERO;
        }
        let e = Illuminant::from_rgb(rgb);
        Sampled::from_fn_with(&self.source, &self.white, |l, w| e.eval_with_white(l, w))
    }
    #[inline]
    fn grey(&self, v: f32) -> Sampled {
        Sampled::splat(v)
    }
    #[inline]
    fn blackbody(&self, b: &Blackbody, _: Vec3) -> Sampled {
        Sampled::from_fn(&self.source, |l| {
            (b.eval(l as f64) * self.scale).min(f32::MAX as f64) as f32
        })
    }
}
