//! The scene's light: emitters (RGB, blackbodies, given spectra), the sky, the star
//! catalogue and the lights, checked with file:line:column errors.

use super::spectra::Role;
use super::{Validator, v3};
use crate::error::Result;
use crate::format::{self as file, Num, SceneFile, SkyFile};
use crate::spectrum::upsample::UpsampledRgb;
use crate::world::light::{Emitter, Light};
use crate::world::sky::{EnvMap, Sky};
use glam::Vec3;
use std::ops::Range;
use toml::Spanned;

impl Validator<'_> {
    pub(super) fn temperature(&self, t: &Spanned<Num>) -> Result<f64> {
        self.num_in(
            t,
            |x| x > 0.0 && x < 1e12,
            "temperature must be a positive number of kelvin (below 1e12)",
        )
    }

    /// An emitter: RGB, a blackbody with the RGB's luminance, or a given spectrum. `key`
    /// names the RGB key, for the error when neither it nor `spectrum` is given at `at`.
    pub(super) fn emitter(
        &self,
        (rgb, key): (&Option<Spanned<[Num; 3]>>, &str),
        temperature: &Option<Spanned<Num>>,
        spectrum: (&Option<Spanned<file::SpectrumFile>>, Role),
        at: Range<usize>,
    ) -> Result<Emitter> {
        match (rgb, temperature, spectrum.0) {
            (Some(rgb), None, None) => {
                Ok(Emitter::Upsampled(UpsampledRgb::new(self.radiance(rgb)?)))
            }
            (Some(rgb), Some(t), None) => Ok(Emitter::blackbody(
                self.temperature(t)?,
                self.radiance(rgb)?,
            )),
            (None, _, Some(s)) => {
                if let Some(t) = temperature {
                    return Err(self.err(t.span(), "give either temperature or spectrum, not both"));
                }
                let (id, rgb) = self.spectrum(s, spectrum.1)?;
                Ok(Emitter::Spectrum { id, rgb })
            }
            (Some(rgb), _, Some(_)) => Err(self.err(
                rgb.span(),
                format!("give either {key} or spectrum, not both"),
            )),
            (None, _, None) => Err(self.err(at, format!("give {key} or spectrum"))),
        }
    }

    pub(super) fn radiance(&self, v: &Spanned<[Num; 3]>) -> Result<Vec3> {
        if v.get_ref().iter().all(|c| c.0 >= 0.0) {
            Ok(v3(v.get_ref()))
        } else {
            Err(self.err(
                v.span(),
                "light and radiance components must not be negative",
            ))
        }
    }

    pub(super) fn sky(&self, s: &SkyFile) -> Result<Sky> {
        Ok(match s {
            SkyFile::Uniform { radiance } => {
                Sky::Uniform(UpsampledRgb::new(self.radiance(radiance)?))
            }
            SkyFile::Gradient {
                zenith,
                horizon,
                ground,
            } => Sky::Gradient {
                zenith: UpsampledRgb::new(self.radiance(zenith)?),
                horizon: UpsampledRgb::new(self.radiance(horizon)?),
                ground: UpsampledRgb::new(self.radiance(ground)?),
            },
            SkyFile::Blackbody {
                temperature,
                luminance,
                scale,
            } => {
                let t = self.temperature(temperature)?;
                match (luminance, scale) {
                    (Some(_), Some(s)) => {
                        return Err(self.err(s.span(), "give either luminance or scale, not both"));
                    }
                    (None, Some(s)) => {
                        let k = self.num_in(s, |x| x >= 0.0, "scale must not be negative")?;
                        Sky::Spectral(Emitter::physical_blackbody(t, k))
                    }
                    (l, None) => {
                        let y = match l {
                            None => 1.0,
                            Some(l) => {
                                self.num_in(l, |x| x >= 0.0, "luminance must not be negative")?
                            }
                        };
                        Sky::Spectral(Emitter::blackbody(t, Vec3::splat(y as f32)))
                    }
                }
            }
            SkyFile::Spectrum(s) => {
                let (id, rgb) = self.spectrum(s, Role::Radiance)?;
                Sky::Spectral(Emitter::Spectrum { id, rgb })
            }
            SkyFile::Map {
                path,
                rotation_deg,
                intensity,
            } => {
                let resolved = self.path(path)?;
                let map = EnvMap::load(&resolved).map_err(|e| {
                    self.err(path.span(), format!("sky map {}: {e}", resolved.display()))
                })?;
                Sky::Map {
                    map,
                    rotation: rotation_deg.map_or(0.0, |r| r.0.to_radians() as f32),
                    intensity: match intensity {
                        None => 1.0,
                        Some(i) => {
                            self.num_in(i, |x| x >= 0.0, "intensity must not be negative")? as f32
                        }
                    },
                }
            }
        })
    }

    pub(super) fn stars(&self, f: &SceneFile) -> Result<Vec<crate::world::stars::Star>> {
        use crate::world::stars;
        let (limit, brightness) = match &f.stars {
            None => (6.5, 1.0),
            Some(s) => (
                match &s.magnitude_limit {
                    None => 6.5,
                    Some(m) => self.num_in(m, |x| x < 30.0, "magnitude_limit must be below 30")?,
                },
                match &s.brightness {
                    None => 1.0,
                    Some(b) => self.num_in(b, |x| x >= 0.0, "brightness must not be negative")?,
                },
            ),
        };
        let mut out = match &f.stars {
            None => Vec::new(),
            Some(s) => match &s.catalogue {
                None => stars::builtin(limit, brightness),
                Some(p) if p.get_ref().as_os_str() == "builtin" => {
                    stars::builtin(limit, brightness)
                }
                Some(p) => {
                    let path = self.path(p)?;
                    // The parsed JSON takes several times the text: check before reading.
                    let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
                    crate::memory::check(
                        &format!("the star catalogue {} ({bytes} bytes)", path.display()),
                        bytes.saturating_mul(8),
                    )
                    .map_err(|e| self.err(p.span(), e))?;
                    let text = std::fs::read_to_string(&path).map_err(|e| {
                        self.err(
                            p.span(),
                            format!("cannot read star catalogue {}: {e}", path.display()),
                        )
                    })?;
                    stars::from_geojson(&text, limit, brightness).map_err(|e| {
                        self.err(p.span(), format!("star catalogue {}: {e}", path.display()))
                    })?
                }
            },
        };
        for s in &f.star {
            let bv = s.bv.map_or(0.65, |b| b.0);
            out.push(stars::Star::new(
                s.ra_deg.0,
                s.dec_deg.0,
                s.magnitude.0,
                bv,
                brightness,
            ));
        }
        Ok(out)
    }

    pub(super) fn lights(&self, f: &SceneFile) -> Result<Vec<Light>> {
        let mut lights = Vec::new();
        for s in &f.sun {
            let to_light = v3(s.direction.get_ref()).try_normalize().ok_or_else(|| {
                self.err(
                    s.direction.span(),
                    "sun direction must be a non-zero vector",
                )
            })?;
            lights.push(Light::Sun {
                to_light,
                irradiance: self.emitter(
                    (&s.irradiance, "irradiance"),
                    &s.temperature,
                    (&s.spectrum, Role::Irradiance),
                    s.direction.span(),
                )?,
            });
        }
        for p in &f.point_light {
            lights.push(Light::Point {
                position: v3(p.position.get_ref()),
                intensity: self.emitter(
                    (&p.intensity, "intensity"),
                    &p.temperature,
                    (&p.spectrum, Role::Intensity),
                    p.position.span(),
                )?,
            });
        }
        Ok(lights)
    }
}
