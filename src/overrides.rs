//! Command-line overrides of a loaded scene (`--beta 0.99`, `--width 320`, ...), applied to the
//! validated [`Scene`] with the same checks as the file, and reported by option name.

use crate::error::{Error, Result};
use crate::relativity::Boost;
use crate::scene::Scene;
use glam::DVec3;

/// One way of giving the observer's speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    Beta(f64),
    Gamma(f64),
    Rapidity(f64),
    OneMinusBeta(f64),
}

/// Values that replace the scene's own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub spp: Option<u32>,
    pub seed: Option<u64>,
    pub fov_deg: Option<f64>,
    pub exposure: Option<crate::output::tonemap::Exposure>,
    pub tone_map: Option<crate::output::tonemap::ToneMap>,
    pub speed: Option<Speed>,
    /// Direction of motion (world frame); keeps the scene's speed if no speed is given.
    pub direction: Option<DVec3>,
    pub aberration: Option<bool>,
    pub headlight: Option<bool>,
    pub doppler: Option<bool>,
    pub doppler_model: Option<crate::scene::DopplerModel>,
    /// World time of the camera event, s (where moving objects are seen).
    pub time: Option<f64>,
    pub shading: Option<crate::scene::Shading>,
    pub max_bounces: Option<u32>,
}

fn bad(option: &'static str, message: impl Into<String>) -> Error {
    Error::Option {
        option,
        message: message.into(),
    }
}

impl Overrides {
    /// Applies the overrides to `scene`, checking each like the scene file would.
    pub fn apply(&self, scene: &mut Scene) -> Result<()> {
        use crate::scene::limits::{MAX_IMAGE_SIDE, MAX_SPP};
        let side = |option, v: u32| {
            if v == 0 || v as u64 > MAX_IMAGE_SIDE {
                Err(bad(
                    option,
                    format!("must be between 1 and {MAX_IMAGE_SIDE}, found {v}"),
                ))
            } else {
                Ok(v)
            }
        };
        if let Some(w) = self.width {
            scene.camera.width = side("--width", w)?;
        }
        if let Some(h) = self.height {
            scene.camera.height = side("--height", h)?;
        }
        if let Some(spp) = self.spp {
            if spp == 0 || spp as u64 > MAX_SPP {
                return Err(bad(
                    "--spp",
                    format!("must be between 1 and {MAX_SPP}, found {spp}"),
                ));
            }
            scene.settings.spp = spp;
        }
        if let Some(seed) = self.seed {
            scene.settings.seed = seed;
        }
        if let Some(fov) = self.fov_deg {
            if !(fov > 0.0 && fov < 180.0) {
                return Err(bad(
                    "--fov",
                    format!("must lie strictly between 0 and 180 degrees, found {fov}"),
                ));
            }
            scene.camera.tan_half_fov = (fov.to_radians() * 0.5).tan();
        }
        if let Some(t) = self.time {
            if !t.is_finite() {
                return Err(bad("--time", format!("must be a finite number, found {t}")));
            }
            scene.camera_time = t * scene.speed_of_light;
        }
        if let Some(e) = self.exposure {
            scene.settings.display.exposure = e;
        }
        if let Some(shading) = self.shading {
            scene.settings.shading = shading;
        }
        if let Some(b) = self.max_bounces {
            use crate::scene::limits::MAX_BOUNCES;
            if b == 0 || b as u64 > MAX_BOUNCES {
                return Err(bad(
                    "--max-bounces",
                    format!("must be between 1 and {MAX_BOUNCES}, found {b}"),
                ));
            }
            scene.settings.max_bounces = b;
        }
        if let Some(t) = self.tone_map {
            scene.settings.display.tone_map = t;
        }
        if let Some(a) = self.aberration {
            scene.effects.aberration = a;
        }
        if let Some(h) = self.headlight {
            scene.effects.headlight = h;
        }
        if let Some(m) = self.doppler_model {
            scene.effects.doppler_model = m;
        }
        if let Some(d) = self.doppler {
            if d && scene.effects.headlight_model == crate::scene::HeadlightModel::ThesisEq26 {
                return Err(bad(
                    "--doppler",
                    "the scene uses the thesis's eq. 2.6, an RGB law; it cannot be shifted",
                ));
            }
            scene.effects.doppler = d;
        }
        self.apply_motion(scene)
    }

    fn apply_motion(&self, scene: &mut Scene) -> Result<()> {
        let current = scene.observer;
        let axis = match self.direction {
            Some(d) => d,
            None if !current.is_identity() => current.axis(),
            None => -scene.camera.observer_from_camera.z_axis,
        };
        let (option, boost) = match (self.speed, self.direction) {
            (None, None) => return Ok(()),
            (None, Some(_)) => (
                "--direction",
                Boost::from_rapidity(axis, current.rapidity()),
            ),
            (Some(Speed::Beta(b)), _) => ("--beta", Boost::from_beta(axis, b)),
            (Some(Speed::Gamma(g)), _) => ("--gamma", Boost::from_gamma(axis, g)),
            (Some(Speed::Rapidity(r)), _) => ("--rapidity", Boost::from_rapidity(axis, r)),
            (Some(Speed::OneMinusBeta(d)), _) => {
                ("--one-minus-beta", Boost::from_one_minus_beta(axis, d))
            }
        };
        scene.observer = boost.map_err(|e| bad(option, e.to_string()))?;
        Ok(())
    }
}
