//! How surfaces scatter light: the [`Bsdf`] interface and its material models, one file each,
//! one row each in [`SurfaceBsdf`].
//!
//! - [`metallic_roughness`]: glTF 2.0's metallic-roughness BSDF (Lambert under a dielectric
//!   GGX layer, mixed with a GGX conductor), the model of every glTF and procedural material.
//!
//! A model returns its value as [`Lobes`], weights on the surface point's base colour, its
//! dielectric F0 colour and grey, so that the spectral path multiplies two reflectance
//! spectra by wavelength-free numbers and the RGB path three colours. A sampled direction
//! says whether it was transmitted: the integrator continues a path on that side.

pub mod metallic_roughness;

pub use metallic_roughness::MetallicRoughness;

use crate::world::material::SurfacePoint;
use glam::{Vec2, Vec3A};

/// f = base·`base` + F0·`tint` + `grey` (each weight per steradian).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lobes {
    pub base: f32,
    pub tint: f32,
    pub grey: f32,
}

/// A direction drawn by [`Bsdf::sample`], its density and the BSDF's value there.
#[derive(Clone, Copy, Debug)]
pub struct Sampled {
    pub wi: Vec3A,
    /// Per unit solid angle.
    pub pdf: f32,
    pub f: Lobes,
    /// Whether `wi` passed through the surface (it lies below the geometric normal).
    pub transmitted: bool,
}

impl Sampled {
    /// Whether `wi` is on the side of the surface with geometric normal `n_geo` that it was
    /// drawn for: above for reflection, below for transmission (interpolated and mapped
    /// normals can draw a direction on the wrong side, which is then dropped).
    #[inline]
    pub fn on_its_side(&self, n_geo: Vec3A) -> bool {
        let cos = n_geo.dot(self.wi);
        if self.transmitted {
            cos < 0.0
        } else {
            cos > 0.0
        }
    }
}

/// What a material model does at one shading point; directions are unit vectors in the
/// world (or the moving surface's rest frame), `wo` toward the viewer, `wi` toward the light.
pub trait Bsdf {
    /// f(wo, wi).
    fn eval(&self, wo: Vec3A, wi: Vec3A) -> Lobes;
    /// A direction drawn from two uniform numbers, with its density and f there, bit for bit
    /// what [`Bsdf::pdf`] and [`Bsdf::eval`] give for it; `None` where nothing is drawn.
    fn sample(&self, wo: Vec3A, u: Vec2) -> Option<Sampled>;
    /// The density per unit solid angle of [`Bsdf::sample`] drawing `wi`.
    fn pdf(&self, wo: Vec3A, wi: Vec3A) -> f32;
}

/// The material models, one row each: what a shading vertex holds (a value, no allocation per
/// ray).
#[derive(Clone, Copy, Debug)]
pub enum SurfaceBsdf {
    MetallicRoughness(MetallicRoughness),
}

impl SurfaceBsdf {
    /// The BSDF of surface point `point` with shading normal `normal`: the point's material
    /// model, at its values there.
    #[inline]
    pub fn at(point: &SurfacePoint, normal: Vec3A) -> Self {
        SurfaceBsdf::MetallicRoughness(MetallicRoughness::at(point, normal))
    }
}

impl Bsdf for SurfaceBsdf {
    #[inline]
    fn eval(&self, wo: Vec3A, wi: Vec3A) -> Lobes {
        match self {
            SurfaceBsdf::MetallicRoughness(b) => Bsdf::eval(b, wo, wi),
        }
    }

    #[inline]
    fn sample(&self, wo: Vec3A, u: Vec2) -> Option<Sampled> {
        match self {
            SurfaceBsdf::MetallicRoughness(b) => b.sample(wo, u),
        }
    }

    #[inline]
    fn pdf(&self, wo: Vec3A, wi: Vec3A) -> f32 {
        match self {
            SurfaceBsdf::MetallicRoughness(b) => Bsdf::pdf(b, wo, wi),
        }
    }
}
