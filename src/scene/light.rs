//! Lights of the static scene, in the world frame.

use glam::Vec3;

/// A light that shading samples directly, with a shadow ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// A directional light: `to_light` is the unit direction toward it, `irradiance` what a
    /// surface facing it receives (linear RGB).
    Sun { to_light: Vec3, irradiance: Vec3 },
    /// An isotropic point light of radiant `intensity` (per steradian, linear RGB).
    Point { position: Vec3, intensity: Vec3 },
}

/// One light as seen from a shading point: direction toward it, distance and irradiance on a
/// surface facing it.
pub struct Incidence {
    pub to_light: Vec3,
    pub distance: f32,
    pub irradiance: Vec3,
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
                irradiance,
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
                        irradiance: intensity / r2,
                    }
                })
            }
        }
    }
}
