//! Lights of the static scene, in the world frame.

use crate::spectrum::SpectrumId;
use crate::spectrum::blackbody::Blackbody;
use crate::spectrum::upsample::UpsampledRgb;
use glam::Vec3;

/// What an emitter emits: linear sRGB (upsampled to a spectrum when the Doppler shift needs
/// one), a blackbody spectrum, one of the world's given spectra (`World::spectra`), or a
/// mixture of two RGB emitters, each with its sRGB colour at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Emitter {
    /// A colour met while rendering (a sky map's texel), upsampled when a spectrum is asked
    /// for, without the memo of constant colours (the radiometry's `texel_emission`).
    Rgb(Vec3),
    /// A colour of the scene file (a light's, a uniform sky's), upsampled once when the world
    /// is built.
    Upsampled(UpsampledRgb),
    Blackbody {
        spectrum: Blackbody,
        rgb: Vec3,
    },
    Spectrum {
        id: SpectrumId,
        rgb: Vec3,
    },
    /// A mixture (1 − t)·a + t·b of two RGB emitters, in RGB and in spectrum alike: the
    /// spectrum is the same mixture of the two colours' spectra (docs/physics.md §3.2), whose
    /// colour at rest is the mixture of their colours.
    Mix {
        a: UpsampledRgb,
        b: UpsampledRgb,
        t: f32,
    },
}

impl Emitter {
    /// A blackbody at `temperature` with the luminance of `rgb`.
    pub fn blackbody(temperature: f64, rgb: Vec3) -> Emitter {
        let luminance = crate::color::luminance(rgb) as f64;
        let spectrum = Blackbody::with_luminance(temperature, luminance);
        let colour = crate::spectrum::xyz_to_linear_srgb(spectrum.xyz()).as_vec3();
        Emitter::Blackbody {
            spectrum,
            rgb: colour.max(Vec3::ZERO),
        }
    }

    /// A blackbody at `temperature` in physical units times `scale` (scene units per
    /// W·m⁻²·sr⁻¹·nm⁻¹).
    pub fn physical_blackbody(temperature: f64, scale: f64) -> Emitter {
        let spectrum = Blackbody { temperature, scale };
        let colour = crate::spectrum::xyz_to_linear_srgb(spectrum.xyz()).as_vec3();
        Emitter::Blackbody {
            spectrum,
            rgb: colour.max(Vec3::ZERO),
        }
    }

    /// Linear sRGB at rest.
    pub fn rgb(&self) -> Vec3 {
        match self {
            Emitter::Rgb(c) => *c,
            Emitter::Upsampled(u) => u.rgb,
            Emitter::Blackbody { rgb, .. } | Emitter::Spectrum { rgb, .. } => *rgb,
            Emitter::Mix { a, b, t } => a.rgb.lerp(b.rgb, *t),
        }
    }
}

/// A light that shading samples directly, with a shadow ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A directional light: `to_light` is the unit direction toward it, `irradiance` what a
    /// surface facing it receives.
    Sun { to_light: Vec3, irradiance: Emitter },
    /// An isotropic point light of radiant `intensity` (per steradian).
    Point { position: Vec3, intensity: Emitter },
}

/// One light as seen from a shading point: direction toward it, distance, and the factor by
/// which its emitter reaches a surface facing it (1 for the sun, 1/r² for a point light).
pub struct Incidence {
    pub to_light: Vec3,
    pub distance: f32,
    pub emitter: Emitter,
    pub attenuation: f32,
}

impl Light {
    /// How this light reaches world point `p`; `None` when `p` coincides with a point light.
    pub fn incidence(&self, p: Vec3) -> Option<Incidence> {
        match *self {
            Light::Sun {
                to_light,
                irradiance,
            } => Some(Incidence {
                to_light,
                distance: f32::INFINITY,
                emitter: irradiance,
                attenuation: 1.0,
            }),
            Light::Point {
                position,
                intensity,
            } => {
                let d = position - p;
                let r2 = d.length_squared();
                (r2 > 0.0).then(|| {
                    let r = r2.sqrt();
                    // Inverse-square law: E = I / r².
                    Incidence {
                        to_light: d / r,
                        distance: r,
                        emitter: intensity,
                        attenuation: 1.0 / r2,
                    }
                })
            }
        }
    }
}
