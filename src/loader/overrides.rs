//! Command-line overrides of a scene (`--beta 0.99`, `--width 320`, ...), applied to the scene
//! *file* before validation: every value then goes through the one check the file's own value
//! would, and an error names the option that gave the value rather than a file position.
//!
//! An overridden value carries a span beyond any file, [`OVERRIDE_SPANS`] + its option's index
//! in [`OPTIONS`]; the validator turns an error at such a span into one about that option.

use crate::format::{self, ExposureFile, Num, SceneFile};
use crate::output::tonemap::Exposure;
use glam::DVec3;
use std::ops::Range;
use toml::Spanned;

/// One way of giving the observer's speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    Beta(f64),
    Gamma(f64),
    Rapidity(f64),
    OneMinusBeta(f64),
}

/// Values that replace the scene file's own.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub spp: Option<u32>,
    pub seed: Option<u64>,
    pub fov_deg: Option<f64>,
    pub exposure: Option<Exposure>,
    pub tone_map: Option<format::ToneMap>,
    pub speed: Option<Speed>,
    /// Direction of motion (world frame); keeps the scene's speed if no speed is given.
    pub direction: Option<DVec3>,
    pub aberration: Option<bool>,
    pub headlight: Option<bool>,
    pub doppler: Option<bool>,
    pub doppler_model: Option<format::DopplerModel>,
    /// World time of the camera event, s (where moving objects are seen).
    pub time: Option<f64>,
    pub shading: Option<format::Shading>,
    pub max_bounces: Option<u32>,
}

/// The options whose values can reach the validator, by index.
const OPTIONS: &[&str] = &[
    "--width",
    "--height",
    "--spp",
    "--fov",
    "--exposure",
    "--beta",
    "--gamma",
    "--rapidity",
    "--one-minus-beta",
    "--direction",
    "--doppler",
    "--time",
    "--max-bounces",
];

/// Where override spans start: far beyond any scene file a machine could hold.
const OVERRIDE_SPANS: usize = usize::MAX / 2;

/// `value` at the span that stands for `option`.
fn at<T>(option: &'static str, value: T) -> Spanned<T> {
    let i = OPTIONS
        .iter()
        .position(|o| *o == option)
        .expect("every overridable option is listed in OPTIONS");
    Spanned::new(OVERRIDE_SPANS + i..OVERRIDE_SPANS + i + 1, value)
}

/// The option an override span stands for; `None` for a span in the file.
pub(crate) fn option_of(span: &Range<usize>) -> Option<&'static str> {
    span.start
        .checked_sub(OVERRIDE_SPANS)
        .and_then(|i| OPTIONS.get(i).copied())
}

impl Overrides {
    /// Writes the overrides into the parsed file `f`, replacing its values.
    pub fn apply_to(&self, f: &mut SceneFile) {
        let camera = &mut f.camera;
        if let Some(w) = self.width {
            camera.width = Some(at("--width", w as u64));
        }
        if let Some(h) = self.height {
            camera.height = Some(at("--height", h as u64));
        }
        if let Some(fov) = self.fov_deg {
            camera.fov_deg = Some(at("--fov", Num(fov)));
        }
        if let Some(t) = self.time {
            camera.time = Some(at("--time", Num(t)));
        }
        let render = &mut f.render;
        if let Some(spp) = self.spp {
            render.spp = Some(at("--spp", spp as u64));
        }
        if let Some(seed) = self.seed {
            render.seed = Some(seed);
        }
        if let Some(e) = self.exposure {
            render.exposure = Some(at(
                "--exposure",
                match e {
                    Exposure::Stops(s) => ExposureFile::Stops(Num(s as f64)),
                    Exposure::Auto(_) => ExposureFile::Word("auto".into()),
                },
            ));
        }
        if let Some(t) = self.tone_map {
            render.tone_map = Some(t);
        }
        if let Some(s) = self.shading {
            render.shading = Some(s);
        }
        if let Some(b) = self.max_bounces {
            render.max_bounces = Some(at("--max-bounces", b as u64));
        }
        let effects = &mut f.effects;
        if let Some(a) = self.aberration {
            effects.aberration = Some(a);
        }
        if let Some(h) = self.headlight {
            effects.headlight = Some(h);
        }
        if let Some(m) = self.doppler_model {
            effects.doppler_model = Some(m);
        }
        if let Some(d) = self.doppler {
            effects.doppler = Some(at("--doppler", d));
        }
        let observer = &mut f.observer;
        if let Some(d) = self.direction {
            observer.direction = Some(at("--direction", d.to_array().map(Num)));
        }
        if let Some(speed) = self.speed {
            // One speed replaces whichever the file gave.
            observer.beta = None;
            observer.gamma = None;
            observer.rapidity = None;
            observer.one_minus_beta = None;
            observer.speed = None;
            match speed {
                Speed::Beta(b) => observer.beta = Some(at("--beta", Num(b))),
                Speed::Gamma(g) => observer.gamma = Some(at("--gamma", Num(g))),
                Speed::Rapidity(r) => observer.rapidity = Some(at("--rapidity", Num(r))),
                Speed::OneMinusBeta(d) => {
                    observer.one_minus_beta = Some(at("--one-minus-beta", Num(d)))
                }
            }
        }
    }
}
