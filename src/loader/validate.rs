//! [`SceneFile`] → [`Loaded`]: every check that needs more than the TOML grammar, each reported
//! at the position of the offending value (or by the command-line option that gave it), then
//! the world is assembled and the BVH built.

use super::{Loaded, overrides, procedural};
use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::format::{self as file, MaterialFile, Num, PatternFile, SceneFile, TransformFile};
use crate::output::tonemap::{Display, Exposure, ToneMap};
use crate::relativity::Boost;
use crate::sampling::PixelFilter;
use crate::shot::{Effects, RenderSettings, Shading, Shot};
use crate::world::geometry::MeshData;
use crate::world::material::{Albedo, Material, Specular};
use crate::world::{SPEED_OF_LIGHT_SI, World};
use glam::{Affine3A, DVec3, EulerRot, Quat, Vec3};
use motion::Builders;
use std::ops::{Range, RangeInclusive};
use std::path::{Path, PathBuf};
use toml::Spanned;

use crate::shot::limits::{self, *};

mod journey;
mod lights;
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
