//! [`SceneFile`] → [`Loaded`]: every check that needs more than the TOML grammar, each reported
//! at the position of the offending value (or by the command-line option that gave it), then
//! the world is assembled and the BVH built.

use super::{Loaded, overrides, procedural};
use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::format::{
    self as file, MaterialFile, Num, PatternFile, SceneFile, SkyFile, TransformFile,
};
use crate::output::tonemap::{Display, Exposure, ToneMap};
use crate::relativity::Boost;
use crate::sampling::PixelFilter;
use crate::shot::{Effects, RenderSettings, Shading, Shot};
use crate::spectrum::upsample::UpsampledRgb;
use crate::world::geometry::MeshData;
use crate::world::light::{Emitter, Light};
use crate::world::material::{Albedo, Material, Specular};
use crate::world::sky::{EnvMap, Sky};
use crate::world::{SPEED_OF_LIGHT_SI, World};
use glam::{Affine3A, DVec3, EulerRot, Quat, Vec3};
use motion::Builders;
use std::ops::{Range, RangeInclusive};
use std::path::{Path, PathBuf};
use toml::Spanned;

use crate::shot::limits::{self, *};

mod motion;
mod shapes;
mod spectra;

pub(super) use spectra::Given;
use spectra::Role;

pub(super) struct Validator<'a> {
    pub file: &'a str,
    pub source: &'a str,
    pub dir: &'a Path,
    /// The spectra the file gives, as they are met.
    pub spectra: Given,
}

fn v3(a: &[Num; 3]) -> Vec3 {
    Vec3::new(a[0].0 as f32, a[1].0 as f32, a[2].0 as f32)
}
fn dv3(a: &[Num; 3]) -> DVec3 {
    DVec3::new(a[0].0, a[1].0, a[2].0)
}

impl Validator<'_> {
    /// An error at `span`: a file position, or the command-line option whose override put the
    /// value there.
    fn err(&self, span: Range<usize>, message: impl Into<String>) -> Error {
        match overrides::option_of(&span) {
            Some(option) => Error::Option {
                option,
                message: message.into(),
            },
            None => Error::at(self.file, self.source, span, message),
        }
    }

    /// A number that must lie in `range`, with `what` saying what it is.
    fn num_in(&self, v: &Spanned<Num>, ok: impl Fn(f64) -> bool, what: &str) -> Result<f64> {
        let x = v.get_ref().0;
        if ok(x) {
            Ok(x)
        } else {
            Err(self.err(v.span(), format!("{what}, found {x}")))
        }
    }

    fn positive(&self, v: &Option<Spanned<Num>>, default: f64, what: &str) -> Result<f32> {
        v.as_ref()
            .map_or(Ok(default as f32), |v| self.positive_at(v, what))
    }

    /// A positive length or factor that the f32 geometry can hold.
    fn positive_at(&self, v: &Spanned<Num>, what: &str) -> Result<f32> {
        let ok = |x: f64| x > 0.0 && (x as f32).is_finite() && (x as f32) > 0.0;
        Ok(self.num_in(
            v,
            ok,
            &format!("{what} must be positive and within 1e-38..3.4e38"),
        )? as f32)
    }

    fn count(
        &self,
        v: &Option<Spanned<u64>>,
        default: u64,
        range: RangeInclusive<u64>,
        what: &str,
    ) -> Result<u64> {
        match v {
            None => Ok(default),
            Some(v) => limits::count(*v.get_ref(), &range, what).map_err(|m| self.err(v.span(), m)),
        }
    }

    fn unit_interval(&self, v: &Spanned<[Num; 3]>, what: &str) -> Result<Vec3> {
        if v.get_ref().iter().all(|c| (0.0..=1.0).contains(&c.0)) {
            Ok(v3(v.get_ref()))
        } else {
            Err(self.err(
                v.span(),
                format!("{what} components must lie in [0, 1] (a reflectance)"),
            ))
        }
    }

    /// Resolves a path from the scene: `$TERRELL_SHARED/...` from the environment, otherwise
    /// relative to the scene file's folder.
    fn path(&self, p: &Spanned<PathBuf>) -> Result<PathBuf> {
        let raw = p.get_ref();
        if let Ok(rest) = raw.strip_prefix("$TERRELL_SHARED") {
            return match std::env::var_os("TERRELL_SHARED") {
                Some(shared) => Ok(PathBuf::from(shared).join(rest)),
                None => Err(self.err(
                    p.span(),
                    "the path starts with $TERRELL_SHARED but that environment variable is not set; \
                     set it to the folder holding terrell's shared assets (e.g. ../shared)",
                )),
            };
        }
        Ok(self.dir.join(raw))
    }

    pub fn scene(&self, f: SceneFile, default_name: &str) -> Result<Loaded> {
        let camera = self.camera(&f.camera)?;
        let speed_of_light = match &f.speed_of_light {
            None => SPEED_OF_LIGHT_SI,
            Some(c) => self.num_in(c, |x| x > 0.0, "speed_of_light must be positive")?,
        };
        let forward = -camera.observer_from_camera.z_axis;
        let observer = self.observer(&f.observer, forward, speed_of_light)?;
        let effects = self.effects(&f.effects)?;
        let mut settings = self.settings(&f.render)?;
        let mut notes = Vec::new();
        // The headlight multiplies radiance ahead by D⁴ (10⁴ at β = 0.9): at the default fixed
        // exposure everything ahead clips to white. Without an exposure of the user's, the PNG
        // is exposed for the image (the EXR is linear either way).
        if effects.headlight && !observer.is_identity() && f.render.exposure.is_none() {
            settings.display.exposure = Exposure::Auto(0.0);
            notes.push(
                "the headlight is on and no exposure is set: the PNG is exposed automatically \
                 (--exposure EV or render.exposure fixes one)"
                    .to_owned(),
            );
        }
        let sky = self.sky(&f.sky)?;
        let lights = self.lights(&f)?;
        let stars = self.stars(&f)?;
        let camera_time = match &f.camera.time {
            None => 0.0,
            Some(t) => self.light_time(t.get_ref().0, speed_of_light, t.span())?,
        };
        // A journey starts at the camera's time.
        let journey = match &f.journey {
            None => None,
            Some(j) => Some(crate::journey::Journey {
                start_time: camera_time,
                ..self.journey(j, speed_of_light)?
            }),
        };
        let (geometry, movers, warnings) = self.world(&f, speed_of_light, journey.as_ref())?;
        let wavelengths_at = f.render.wavelengths.as_ref().map_or(0..0, |w| w.span());
        self.check_packet_room(settings.wavelengths, wavelengths_at)?;
        if let (Some(k), false) = (
            f.journey
                .as_ref()
                .and_then(|j| j.speed_of_light_keys.as_ref()),
            movers.is_empty(),
        ) {
            return Err(self.err(
                k.span(),
                "a speed of light that changes along the journey cannot be combined with moving \
                 objects (their light-travel times assume one speed of light)",
            ));
        }
        // Every value was checked above, at its file position; the shot's own checks can only
        // fail on something this validator let through, reported at the camera table.
        let at_camera = |m: String| self.err(0..0, format!("[camera]: {m}"));
        let mut shot = Shot::new(camera).map_err(at_camera)?;
        shot.set_observer(observer)
            .set_camera_time(camera_time)
            .map_err(at_camera)?
            .set_effects(effects)
            .set_settings(settings)
            .map_err(at_camera)?;
        Ok(Loaded {
            world: World {
                name: f.name.unwrap_or_else(|| default_name.to_owned()),
                geometry,
                movers,
                lights,
                sky,
                stars,
                speed_of_light,
                spectra: self.spectra.take(),
            },
            shot,
            journey,
            warnings,
            notes,
        })
    }

    /// A time in seconds as light-travel distance (c = 1), which must stay finite.
    fn light_time(&self, seconds: f64, c: f64, span: Range<usize>) -> Result<f64> {
        let t = seconds * c;
        if t.is_finite() {
            Ok(t)
        } else {
            Err(self.err(
                span,
                format!("{seconds:e} s is beyond the range of light-travel distances at this speed_of_light; use a smaller time"),
            ))
        }
    }

    fn journey(&self, j: &file::JourneyFile, c: f64) -> Result<crate::journey::Journey> {
        use crate::journey::{Journey, Spacing, kinematics::Kinematics, path::Path};
        let keys: Vec<DVec3> = j.path.get_ref().iter().map(dv3).collect();
        let path = Path::through(&keys).ok_or_else(|| {
            self.err(
                j.path.span(),
                "the path needs at least two key positions, consecutive ones distinct",
            )
        })?;
        let given = [
            j.acceleration.as_ref().map(|a| a.span()),
            j.speeds.as_ref().map(|a| a.span()),
            j.velocities.as_ref().map(|a| a.span()),
        ];
        if let Some(second) = given.iter().flatten().nth(1) {
            return Err(self.err(
                second.clone(),
                "give one of acceleration, speeds or velocities for a journey",
            ));
        }
        let profile = match (&j.acceleration, &j.speeds, &j.velocities) {
            (Some(a), ..) => Kinematics::Accelerate(self.acceleration(j, a, c)?),
            (_, Some(k), _) => Kinematics::Keyed(self.speed_keys(k, c)?),
            (.., Some(v)) => {
                let pairs = |k: &Spanned<Vec<[Num; 2]>>| -> Vec<(f64, f64)> {
                    k.get_ref().iter().map(|[t, x]| (t.0, x.0)).collect()
                };
                let light = match &j.speed_of_light_keys {
                    Some(l) => pairs(l),
                    None => vec![(0.0, c)],
                };
                Kinematics::SlowLight(
                    crate::journey::kinematics::SlowLight::new(pairs(v), light).ok_or_else(
                        || {
                            self.err(
                            v.span(),
                            "journey.velocities and speed_of_light_keys need increasing times from \
                             t >= 0, speeds >= 0 and below the speed of light at every key",
                        )
                        },
                    )?,
                )
            }
            _ => {
                return Err(self.err(
                    j.path.span(),
                    "a journey needs acceleration = … (proper, from rest), speeds = [[t, beta], …] \
                     or velocities = [[t, v], …]",
                ));
            }
        };
        if let (Some(l), None) = (&j.speed_of_light_keys, &j.velocities) {
            return Err(self.err(
                l.span(),
                "speed_of_light_keys go with velocities = [[t, v], …] (speeds in scene units)",
            ));
        }
        let duration = self.num_in(&j.duration, |x| x > 0.0, "duration must be positive")?;
        Ok(Journey {
            path,
            profile,
            frames: self.count(&j.frames, 48, FRAMES, "journey.frames")? as u32,
            spacing: match j.spacing {
                None | Some(file::Spacing::WorldTime) => Spacing::WorldTime,
                Some(file::Spacing::ProperTime) => Spacing::ProperTime,
            },
            duration,
            look_at: j.look_at.as_ref().map(dv3),
            look_keys: self.look_keys(j)?,
            start_time: 0.0,
            views: self.views(&j.view)?,
            layout: match j.layout.unwrap_or_default() {
                file::Layout::Separate => crate::journey::views::Layout::Separate,
                file::Layout::SideBySide => crate::journey::views::Layout::SideBySide,
            },
        })
    }

    /// Constant proper acceleration `a` up to the journey's top speed.
    fn acceleration(
        &self,
        j: &file::JourneyFile,
        a: &Spanned<Num>,
        c: f64,
    ) -> Result<crate::journey::kinematics::Profile> {
        let acceleration = self.num_in(a, |x| x > 0.0, "acceleration must be positive")?;
        let tops = [
            ("max_beta", &j.max_beta),
            ("max_gamma", &j.max_gamma),
            ("max_rapidity", &j.max_rapidity),
        ];
        let given: Vec<_> = tops
            .iter()
            .filter_map(|(k, v)| v.as_ref().map(|v| (*k, v)))
            .collect();
        let max_rapidity = match given.as_slice() {
            [] => 0.99f64.atanh(),
            [(key, v)] => {
                let x = v.get_ref().0;
                let b = match *key {
                    "max_beta" => Boost::from_beta(DVec3::X, x),
                    "max_gamma" => Boost::from_gamma(DVec3::X, x),
                    _ => Boost::from_rapidity(DVec3::X, x),
                };
                let b = b.map_err(|e| self.err(v.span(), format!("journey.{key}: {e}")))?;
                if b.rapidity() == 0.0 {
                    return Err(self.err(v.span(), "the top speed must be above zero"));
                }
                b.rapidity()
            }
            [_, (b, v), ..] => {
                return Err(self.err(
                    v.span(),
                    format!("give at most one top speed, found {b} too"),
                ));
            }
        };
        Ok(crate::journey::kinematics::Profile {
            acceleration,
            max_rapidity,
            speed_of_light: c,
        })
    }

    /// Keyed look-at points `[[t, x, y, z], ...]`, times increasing.
    fn look_keys(&self, j: &file::JourneyFile) -> Result<Vec<(f64, DVec3)>> {
        let Some(k) = &j.look_at_keys else {
            return Ok(Vec::new());
        };
        if j.look_at.is_some() {
            return Err(self.err(k.span(), "give look_at or look_at_keys, not both"));
        }
        let keys: Vec<(f64, DVec3)> = k
            .get_ref()
            .iter()
            .map(|[t, x, y, z]| (t.0, DVec3::new(x.0, y.0, z.0)))
            .collect();
        if keys.is_empty() || keys.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err(self.err(
                k.span(),
                "look_at_keys needs [t, x, y, z] entries with increasing times",
            ));
        }
        Ok(keys)
    }

    /// Keyed speeds `[[t, beta], ...]`.
    fn speed_keys(
        &self,
        k: &Spanned<Vec<[Num; 2]>>,
        c: f64,
    ) -> Result<crate::journey::kinematics::SpeedKeys> {
        let keys = k
            .get_ref()
            .iter()
            .map(|[t, beta]| {
                Boost::from_beta(DVec3::X, beta.0)
                    .map(|b| (t.0, b.rapidity()))
                    .map_err(|e| self.err(k.span(), format!("journey.speeds: {e}")))
            })
            .collect::<Result<Vec<_>>>()?;
        crate::journey::kinematics::SpeedKeys::new(keys, c).ok_or_else(|| {
            self.err(
                k.span(),
                "journey.speeds needs [t, beta] pairs with times increasing from t >= 0",
            )
        })
    }

    fn views(&self, views: &[Spanned<file::ViewFile>]) -> Result<Vec<crate::journey::views::View>> {
        use crate::journey::views::View;
        views
            .iter()
            .map(|v| {
                let (f, span) = (v.get_ref(), v.span());
                let fov_deg = match &f.fov_deg {
                    None => None,
                    Some(x) => Some(self.num_in(
                        x,
                        |x| x > 0.0 && x < 180.0,
                        "fov_deg must lie strictly between 0 and 180",
                    )?),
                };
                Ok(match f.kind {
                    file::ViewKind::Traveller => View::Traveller,
                    file::ViewKind::Rear => View::Rear,
                    file::ViewKind::Observer => View::Observer {
                        position: f.position.as_ref().map(dv3).ok_or_else(|| {
                            self.err(span, "an observer view needs a position = [x, y, z]")
                        })?,
                        look_at: f.look_at.as_ref().map(dv3),
                        fov_deg,
                    },
                })
            })
            .collect()
    }

    fn camera(&self, c: &file::CameraFile) -> Result<Camera> {
        let position = dv3(&c.position);
        let observer_from_camera = match (&c.look_at, &c.euler_deg) {
            (Some(_), Some(e)) => {
                return Err(self.err(e.span(), "give either look_at or euler_deg, not both"));
            }
            (Some(target), None) => {
                let up = c.up.as_ref().map_or(DVec3::Y, |u| dv3(u.get_ref()));
                Camera::look_at(position, dv3(target.get_ref()), up).ok_or_else(|| {
                    self.err(
                        target.span(),
                        "look_at must differ from the camera position and not lie straight along `up`",
                    )
                })?
            }
            (None, e) => {
                let e = e.as_ref().map_or(DVec3::ZERO, |e| dv3(e.get_ref()));
                let r = e * (std::f64::consts::PI / 180.0);
                Camera::euler(r.x, r.y, r.z)
            }
        };
        let fov = match &c.fov_deg {
            None => DEFAULT_FOV_DEG,
            Some(v) => self.num_in(
                v,
                |x| x > 0.0 && x < 180.0,
                "fov_deg must lie strictly between 0 and 180",
            )?,
        };
        let (w, h) = DEFAULT_SIZE;
        let width = self.count(&c.width, w as u64, IMAGE_SIDE, "width")? as u32;
        let height = self.count(&c.height, h as u64, IMAGE_SIDE, "height")? as u32;
        Ok(Camera {
            position,
            observer_from_camera,
            tan_half_fov: (fov.to_radians() * 0.5).tan(),
            width,
            height,
        })
    }

    fn observer(&self, o: &file::ObserverFile, forward: DVec3, c: f64) -> Result<Boost> {
        let speeds = [
            ("beta", &o.beta),
            ("gamma", &o.gamma),
            ("rapidity", &o.rapidity),
            ("one_minus_beta", &o.one_minus_beta),
            ("speed", &o.speed),
        ];
        let axis = o.direction.as_ref().map_or(forward, |d| dv3(d.get_ref()));
        Ok(self
            .speed("observer", &speeds, axis, o.direction.as_ref(), c)?
            .unwrap_or(Boost::IDENTITY))
    }

    /// At most one speed of `speeds` (named keys of table `table`) along `axis`; `None` when
    /// none is given. A speed that means rest gives the identity.
    fn speed(
        &self,
        table: &str,
        speeds: &[(&str, &Option<Spanned<Num>>)],
        axis: DVec3,
        direction: Option<&Spanned<file::Vec3>>,
        c: f64,
    ) -> Result<Option<Boost>> {
        let given: Vec<(&str, &Spanned<Num>)> = speeds
            .iter()
            .filter_map(|(k, v)| v.as_ref().map(|v| (*k, v)))
            .collect();
        let (key, value) = match given.as_slice() {
            [] => return Ok(None),
            [one] => *one,
            [(a, _), (b, second), ..] => {
                return Err(self.err(
                    second.span(),
                    format!(
                        "give exactly one speed (beta, gamma, rapidity, one_minus_beta or speed), \
                         found both {a} and {b}"
                    ),
                ));
            }
        };
        let x = value.get_ref().0;
        let at_rest = match key {
            "gamma" => x == 1.0,
            "one_minus_beta" => x == 1.0,
            _ => x == 0.0,
        };
        if at_rest {
            return Ok(Some(Boost::IDENTITY));
        }
        let boost = match key {
            "beta" => Boost::from_beta(axis, x),
            "gamma" => Boost::from_gamma(axis, x),
            "rapidity" => Boost::from_rapidity(axis, x),
            "one_minus_beta" => Boost::from_one_minus_beta(axis, x),
            _ => Boost::from_speed(axis, x, c),
        };
        boost.map(Some).map_err(|e| match (&e, direction) {
            (crate::relativity::SpeedError::Axis(_), Some(d)) => self.err(d.span(), e.to_string()),
            _ => self.err(value.span(), format!("{table}.{key}: {e}")),
        })
    }

    fn effects(&self, e: &file::EffectsFile) -> Result<Effects> {
        let default = Effects::default();
        let effects = Effects {
            aberration: e.aberration.unwrap_or(default.aberration),
            headlight: e.headlight.unwrap_or(default.headlight),
            headlight_model: e
                .headlight_model
                .as_ref()
                .map_or(default.headlight_model, |m| *m.get_ref()),
            doppler: e.doppler.as_ref().map_or(default.doppler, |d| *d.get_ref()),
            doppler_model: e.doppler_model.unwrap_or(default.doppler_model),
            light_travel_time: e.light_travel_time.unwrap_or(default.light_travel_time),
        };
        Ok(effects)
    }

    fn temperature(&self, t: &Spanned<Num>) -> Result<f64> {
        self.num_in(
            t,
            |x| x > 0.0 && x < 1e12,
            "temperature must be a positive number of kelvin (below 1e12)",
        )
    }

    /// An emitter: RGB, a blackbody with the RGB's luminance, or a given spectrum. `key`
    /// names the RGB key, for the error when neither it nor `spectrum` is given at `at`.
    fn emitter(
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

    fn settings(&self, r: &file::RenderFile) -> Result<RenderSettings> {
        let default = RenderSettings::default();
        let count = |v, default: u32, range, what| -> Result<u32> {
            Ok(self.count(v, default as u64, range, what)? as u32)
        };
        Ok(RenderSettings {
            spp: count(&r.spp, default.spp, SPP, "render.spp")?,
            seed: r.seed.unwrap_or(default.seed),
            display: Display {
                exposure: match &r.exposure {
                    None => default.display.exposure,
                    Some(e) => {
                        match e.get_ref() {
                            file::ExposureFile::Stops(n) => Exposure::Stops(n.0 as f32),
                            file::ExposureFile::Word(w) if w == "auto" => Exposure::Auto(0.0),
                            file::ExposureFile::Word(w) => {
                                return Err(self.err(
                                e.span(),
                                format!("exposure must be a number of stops or \"auto\", found {w:?}"),
                            ));
                            }
                        }
                    }
                },
                tone_map: r.tone_map.map_or(default.display.tone_map, tone_map),
            },
            shading: r.shading.map_or(default.shading, shading),
            max_bounces: count(
                &r.max_bounces,
                default.max_bounces,
                BOUNCES,
                "render.max_bounces",
            )?,
            clamp: match &r.clamp {
                None => default.clamp,
                Some(c) => Some(self.positive_at(c, "render.clamp")?),
            },
            filter: r.filter.map_or(default.filter, filter),
            sky_samples: count(
                &r.sky_samples,
                default.sky_samples,
                SKY_SAMPLES,
                "render.sky_samples",
            )?,
            wavelengths: count(
                &r.wavelengths,
                default.wavelengths,
                WAVELENGTHS,
                "render.wavelengths",
            )?,
            camera_f32: default.camera_f32,
            spectral: r.spectral.unwrap_or(default.spectral),
        })
    }

    fn radiance(&self, v: &Spanned<[Num; 3]>) -> Result<Vec3> {
        if v.get_ref().iter().all(|c| c.0 >= 0.0) {
            Ok(v3(v.get_ref()))
        } else {
            Err(self.err(
                v.span(),
                "light and radiance components must not be negative",
            ))
        }
    }

    fn sky(&self, s: &SkyFile) -> Result<Sky> {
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

    fn stars(&self, f: &SceneFile) -> Result<Vec<crate::world::stars::Star>> {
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

    fn lights(&self, f: &SceneFile) -> Result<Vec<Light>> {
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

    fn transform(&self, t: &TransformFile) -> Result<Affine3A> {
        let scale = self.positive(&t.scale, 1.0, "scale")?;
        let r = t.rotation_deg.as_ref().map_or(Vec3::ZERO, v3) * (std::f32::consts::PI / 180.0);
        let rotation = Quat::from_euler(EulerRot::YXZ, r.x, r.y, r.z);
        let position = match &t.position {
            None => Vec3::ZERO,
            Some(p) if v3(p.get_ref()).is_finite() => v3(p.get_ref()),
            Some(p) => {
                return Err(self.err(p.span(), "position components must lie within ±3.4e38"));
            }
        };
        Ok(Affine3A::from_scale_rotation_translation(
            Vec3::splat(scale),
            rotation,
            position,
        ))
    }

    fn material(&self, m: &MaterialFile, default_albedo: Vec3) -> Result<Material> {
        let albedo = match &m.albedo {
            Some(a) => self.unit_interval(a, "albedo")?,
            None => default_albedo,
        };
        let albedo = match &m.pattern {
            None => Albedo::Constant(albedo),
            Some(PatternFile::Checker { size, albedo: b }) => Albedo::Checker {
                size: self.positive_at(size, "pattern size")?,
                a: albedo,
                b: self.unit_interval(b, "pattern albedo")?,
            },
            Some(PatternFile::Grid {
                size,
                line_width,
                albedo: b,
            }) => {
                let size_v = self.positive_at(size, "pattern size")?;
                let lw = self.num_in(
                    line_width,
                    |x| x > 0.0 && (x as f32) < size_v,
                    "line_width must be positive and smaller than size",
                )?;
                Albedo::Grid {
                    size: size_v,
                    line_width: lw as f32,
                    a: albedo,
                    b: self.unit_interval(b, "pattern albedo")?,
                }
            }
        };
        let defaults = Material::default();
        let roughness = match &m.roughness {
            None => defaults.roughness,
            Some(r) => {
                self.num_in(r, |x| x > 0.0 && x <= 1.0, "roughness must lie in (0, 1]")? as f32
            }
        };
        let unit = |v: &Option<Spanned<file::Num>>, default: f32, what: &str| match v {
            None => Ok(default),
            Some(s) => self
                .num_in(
                    s,
                    |x| (0.0..=1.0).contains(&x),
                    &format!("{what} must lie in [0, 1]"),
                )
                .map(|x| x as f32),
        };
        Ok(Material {
            albedo,
            roughness,
            metallic: unit(&m.metallic, defaults.metallic, "metallic")?,
            // `specular = 0` removes the dielectric layer altogether: a pure Lambertian.
            specular: match unit(&m.specular, defaults.specular.f0, "specular")? {
                0.0 => Specular {
                    f0: 0.0,
                    weight: 0.0,
                    ..Specular::default()
                },
                f0 => Specular {
                    f0,
                    ..Specular::default()
                },
            },
            emission: match &m.emission {
                None => Vec3::ZERO,
                Some(e) => self.radiance(e)?,
            },
            spectra: self.material_spectra(
                (&m.albedo_spectrum, m.albedo.as_ref().map(|a| a.span())),
                (&m.emission_spectrum, m.emission.as_ref().map(|e| e.span())),
            )?,
            ..defaults
        })
    }

    /// A material's spectra; each excludes its RGB key (whose span is given when present).
    fn material_spectra(
        &self,
        albedo: (&Option<Spanned<file::SpectrumFile>>, Option<Range<usize>>),
        emission: (&Option<Spanned<file::SpectrumFile>>, Option<Range<usize>>),
    ) -> Result<crate::world::material::MaterialSpectra> {
        let mut out = crate::world::material::MaterialSpectra::default();
        for ((spectrum, rgb), role, key) in [
            (albedo, Role::Reflectance, "albedo"),
            (emission, Role::Radiance, "emission"),
        ] {
            let Some(s) = spectrum else { continue };
            if let Some(span) = rgb {
                return Err(self.err(
                    span,
                    format!("give either {key} or {key}_spectrum, not both"),
                ));
            }
            let (id, _) = self.spectrum(s, role)?;
            match role {
                Role::Reflectance => out.albedo = Some(id),
                _ => out.emission = Some(id),
            }
        }
        Ok(out)
    }

    /// The spectra a `[[gltf]]` entry gives its materials, by name.
    fn gltf_spectra(
        &self,
        g: &file::GltfFile,
    ) -> Result<std::collections::HashMap<String, crate::world::material::MaterialSpectra>> {
        g.spectra
            .iter()
            .map(|(name, m)| {
                let spectra = self.material_spectra((&m.albedo, None), (&m.emission, None))?;
                Ok((name.clone(), spectra))
            })
            .collect()
    }

    /// Adds one built-in object with a material already built.
    #[allow(clippy::too_many_arguments)]
    fn place_material(
        &self,
        w: &mut Builders,
        (motion, ctx): (&Option<Spanned<file::MotionFile>>, &motion::Context),
        span: Range<usize>,
        name: String,
        mesh: MeshData,
        t: &TransformFile,
        material: Material,
    ) -> Result<()> {
        let to_world = self.transform(t)?;
        let motion = self.motion(motion, t, ctx)?;
        let w = w.get(motion, &name);
        let object = w.add_object(name.clone());
        let material = w.add_material(material);
        w.add_mesh(&mesh, to_world, material, object)
            .map_err(|e| self.err(span, format!("{name}: {e}")))
    }

    /// Positive parameter `key` of `kind`: the file's value, else the table's default given
    /// the parameters `known` so far; `what` names it in errors.
    fn length(
        &self,
        kind: &procedural::Kind,
        key: &str,
        v: &Option<Spanned<Num>>,
        known: &[(&str, f64)],
        what: &str,
    ) -> Result<f32> {
        match v {
            Some(v) => self.positive_at(v, what),
            None => Ok(kind
                .default_of(key, known)
                .unwrap_or_else(|| panic!("{}.{key} has a default in KINDS", kind.table))
                as f32),
        }
    }

    /// A tessellation count `key` of `kind`, at least `min`.
    fn segments(
        &self,
        kind: &procedural::Kind,
        key: &str,
        v: &Option<Spanned<u64>>,
        min: u64,
    ) -> Result<u32> {
        let default = kind.default_of(key, &[]).unwrap_or(min as f64) as u64;
        Ok(self.count(v, default, min..=MAX_SEGMENTS, key)? as u32)
    }

    /// The static world and the moving objects; `speed_of_light` (seconds → light
    /// travel units for motions) and the journey (for the traveller's model).
    fn world(
        &self,
        f: &SceneFile,
        speed_of_light: f64,
        journey: Option<&crate::journey::Journey>,
    ) -> Result<(
        crate::world::Geometry,
        Vec<crate::spacetime::Mover>,
        Vec<String>,
    )> {
        let mut w = Builders::default();
        let ctx = motion::Context {
            speed_of_light,
            journey,
        };
        let mut warnings = Vec::new();
        // Each object is placed as soon as it is built, so that only one mesh is held at once.
        self.procedural(f, speed_of_light, &mut |o| {
            self.place_material(
                &mut w,
                (o.motion, &ctx),
                o.span,
                o.name,
                o.mesh,
                o.transform,
                o.material,
            )
        })?;
        for g in &f.gltf {
            let o = g.get_ref();
            let path = self.path(&o.path)?;
            let to_world = self.transform(&o.transform)?;
            let name = path.display().to_string();
            let w = w.get(self.motion(&o.motion, &o.transform, &ctx)?, &name);
            let object = w.add_object(name);
            let spectra = self.gltf_spectra(o)?;
            let found = super::gltf::load_into(w, &path, (to_world, object), &spectra)
                .map_err(|e| self.err(o.path.span(), format!("glTF {}: {e}", path.display())))?;
            warnings.extend(
                found
                    .into_iter()
                    .map(|m| format!("{}: {m}", path.display())),
            );
        }
        let (world, movers) = w.build();
        Ok((world, movers, warnings))
    }
}

/// The file's option words as the runtime's values.
pub(super) fn shading(s: file::Shading) -> Shading {
    match s {
        file::Shading::Direct => Shading::Direct,
        file::Shading::Path => Shading::Path,
        file::Shading::None => Shading::None,
    }
}

pub(super) fn tone_map(t: file::ToneMap) -> ToneMap {
    match t {
        file::ToneMap::Clip => ToneMap::Clip,
        file::ToneMap::Reinhard => ToneMap::Reinhard,
        file::ToneMap::FalseColour => ToneMap::FalseColour,
    }
}

fn filter(f: file::PixelFilter) -> PixelFilter {
    match f {
        file::PixelFilter::Box => PixelFilter::Box,
        file::PixelFilter::Gaussian => PixelFilter::Gaussian,
        file::PixelFilter::BlackmanHarris => PixelFilter::BlackmanHarris,
    }
}

/// A procedural object read from its table, ready to place.
struct Procedural<'f> {
    name: String,
    span: Range<usize>,
    transform: &'f TransformFile,
    motion: &'f Option<Spanned<file::MotionFile>>,
    mesh: MeshData,
    material: Material,
}
