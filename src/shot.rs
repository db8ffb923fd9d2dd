//! A shot: everything about one image that is not the world — the camera, the observer's
//! motion, the camera event's time, the effects simulated, and the render settings.
//!
//! A [`Shot`] is small and cheap to copy; drivers make many from one [`crate::World`]
//! (command-line overrides, journey frames, views, the study's sweeps, the emulated
//! techniques' cube faces, a viewer's every frame) and never touch the world. It cannot hold
//! an invalid value: its setters apply the checks of [`limits`], the same functions the loader
//! applies to a scene file, so a shot built without a file is as sound as a loaded one.

use crate::camera::Camera;
use crate::output::tonemap::Display;
use crate::relativity::Boost;
use crate::sampling::PixelFilter;

/// Limits that keep a render's memory bounded and its parameters meaningful, and the checks
/// that apply them. Each check returns what was wrong as a message; the loader reports it at
/// the value's file position, a command-line option by the option's name.
pub mod limits {
    use std::ops::RangeInclusive;

    /// The camera of a scene file that says nothing else: 960 × 540, 60° vertical field.
    pub const DEFAULT_SIZE: (u32, u32) = (960, 540);
    pub const DEFAULT_FOV_DEG: f64 = 60.0;
    /// Image width or height (the film's memory is also checked against the machine's).
    pub const IMAGE_SIDE: RangeInclusive<u64> = 1..=32_768;
    /// Samples per pixel cost time, not memory; the sampler's sequences hold 2^16.
    pub const SPP: RangeInclusive<u64> = 1..=1 << 16;
    /// Sky-light directions per camera sample (each uses one 2-D sampler dimension).
    pub const SKY_SAMPLES: RangeInclusive<u64> = 0..=63;
    /// Path length with path tracing.
    pub const BOUNCES: RangeInclusive<u64> = 1..=64;
    /// Frames of a journey.
    pub const FRAMES: RangeInclusive<u64> = 1..=100_000;
    /// Wavelengths per spectral sample (docs/physics.md §3.6: one packet of 32 is within p95
    /// ΔE2000 ≈ 0.35 of the converged colour).
    pub const WAVELENGTHS: RangeInclusive<u64> = 8..=64;
    /// Most tessellation segments of a procedural object (a 1024-band sphere has 4 million
    /// triangles).
    pub const MAX_SEGMENTS: u64 = 1024;

    /// `value` if it lies in `range`; `what` names it in the message.
    pub fn count(value: u64, range: &RangeInclusive<u64>, what: &str) -> Result<u64, String> {
        if range.contains(&value) {
            Ok(value)
        } else {
            Err(format!(
                "{what} must be between {} and {}, found {value}",
                range.start(),
                range.end()
            ))
        }
    }

    /// tan(fov/2) of a vertical field of view in degrees, strictly between 0 and 180.
    pub fn tan_half_fov(fov_deg: f64) -> Result<f64, String> {
        if fov_deg > 0.0 && fov_deg < 180.0 {
            Ok((fov_deg.to_radians() * 0.5).tan())
        } else {
            Err(format!(
                "the field of view must lie strictly between 0 and 180 degrees, found {fov_deg}"
            ))
        }
    }

    /// A firefly clamp must be a positive finite radiance.
    pub fn clamp(value: f32) -> Result<f32, String> {
        if value > 0.0 && value.is_finite() {
            Ok(value)
        } else {
            Err(format!("clamp must be positive, found {value}"))
        }
    }
}

/// How surfaces are lit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shading {
    /// Direct light: sun, point lights and sky with shadow rays.
    #[default]
    Direct,
    /// Path tracing: multiple bounces with next-event estimation and MIS.
    Path,
    /// Primary visibility only: depth, D, directions.
    None,
}

pub use crate::models::{DopplerModel, HeadlightModel};

/// Which relativistic effects a render simulates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Effects {
    /// Map camera rays to world directions with the exact inverse aberration
    /// (docs/physics.md §1.3).
    pub aberration: bool,
    /// The searchlight effect: D⁴ on an unshifted spectrum (bolometric), or D⁵ with the Doppler
    /// shift (docs/physics.md §2).
    pub headlight: bool,
    /// Which brightness law the headlight uses (the thesis's is kept for emulation only).
    pub headlight_model: HeadlightModel,
    /// The Doppler colour shift, computed spectrally: λ = D·λ′ (docs/physics.md §3).
    pub doppler: bool,
    /// How the shift is computed (the spectral ground truth, or an emulated shortcut).
    pub doppler_model: DopplerModel,
    /// Light-travel time. For a static scene ray tracing already is exact (docs/physics.md
    /// §5.4), so this only matters once objects move.
    pub light_travel_time: bool,
}

impl Default for Effects {
    fn default() -> Self {
        Effects {
            aberration: true,
            headlight: false,
            headlight_model: HeadlightModel::Radiance,
            doppler: false,
            doppler_model: DopplerModel::Spectral,
            light_travel_time: true,
        }
    }
}

/// Sampling and output settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Camera samples per pixel.
    pub spp: u32,
    pub seed: u64,
    /// How the PNG is displayed: exposure and tone curve (the EXR is always linear).
    pub display: Display,
    pub shading: Shading,
    /// Sky-light samples per camera sample.
    pub sky_samples: u32,
    /// Longest path with path tracing.
    pub max_bounces: u32,
    /// Firefly clamp on each sample's radiance (maximum component), if asked for.
    pub clamp: Option<f32>,
    /// How samples are spread over (and weighted within) a pixel.
    pub filter: PixelFilter,
    /// Camera-frame wavelengths per sample on the spectral path.
    pub wavelengths: u32,
    /// Generate and aberrate camera rays in f32 instead of f64 (an emulation for the study).
    pub camera_f32: bool,
    /// Render spectrally even where RGB would do (at rest, or without the Doppler shift):
    /// asked for by `render.spectral` and by spectral images out. A scene that gives spectra
    /// (tables, lines) is rendered spectrally anyway.
    pub spectral: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            spp: 16,
            seed: 0,
            display: Display::default(),
            shading: Shading::Direct,
            sky_samples: 1,
            max_bounces: 8,
            clamp: None,
            filter: PixelFilter::Box,
            wavelengths: 16,
            camera_f32: false,
            spectral: false,
        }
    }
}

impl RenderSettings {
    /// Every count within its limit.
    pub fn check(self) -> Result<Self, String> {
        use limits::*;
        count(self.spp as u64, &SPP, "spp")?;
        count(self.sky_samples as u64, &SKY_SAMPLES, "sky_samples")?;
        count(self.max_bounces as u64, &BOUNCES, "max_bounces")?;
        count(self.wavelengths as u64, &WAVELENGTHS, "wavelengths")?;
        if let Some(c) = self.clamp {
            clamp(c)?;
        }
        Ok(self)
    }
}

/// What of the world a shot shows. Everything by default; the traveller's model only from
/// outside (a journey's observer views), and the study and the cube map's faces leave parts
/// out to measure or emulate without them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Visible {
    /// The moving objects (all of them).
    pub movers: bool,
    /// The journey traveller's own model (`motion = { journey = true }`), among the movers.
    pub traveller_model: bool,
    /// The point-source stars.
    pub stars: bool,
}

impl Default for Visible {
    fn default() -> Self {
        Visible {
            movers: true,
            traveller_model: false,
            stars: true,
        }
    }
}

/// One image of a world: from where, how fast, when, with which effects and settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Shot {
    camera: Camera,
    observer: Boost,
    camera_time: f64,
    effects: Effects,
    settings: RenderSettings,
    visible: Visible,
}

impl Shot {
    /// A shot from `camera`, at rest at world time 0, with the default effects and settings.
    pub fn new(camera: Camera) -> Result<Shot, String> {
        let mut shot = Shot {
            camera: camera.clone(),
            observer: Boost::IDENTITY,
            camera_time: 0.0,
            effects: Effects::default(),
            settings: RenderSettings::default(),
            visible: Visible::default(),
        };
        shot.set_camera(camera)?;
        Ok(shot)
    }

    pub fn camera(&self) -> &Camera {
        &self.camera
    }
    /// The observer's motion relative to the world frame.
    pub fn observer(&self) -> Boost {
        self.observer
    }
    /// World time of the camera event, in light-travel units (scene units; c = 1).
    pub fn camera_time(&self) -> f64 {
        self.camera_time
    }
    pub fn effects(&self) -> Effects {
        self.effects
    }
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }
    pub fn visible(&self) -> Visible {
        self.visible
    }

    /// Replaces the camera: a size within [`limits::IMAGE_SIDE`], a field of view strictly
    /// between 0 and 180°, a finite position and an orthonormal orientation.
    pub fn set_camera(&mut self, camera: Camera) -> Result<&mut Self, String> {
        use limits::*;
        count(camera.width as u64, &IMAGE_SIDE, "the image width")?;
        count(camera.height as u64, &IMAGE_SIDE, "the image height")?;
        if !(camera.tan_half_fov > 0.0 && camera.tan_half_fov.is_finite()) {
            return Err(format!(
                "the field of view must lie strictly between 0 and 180 degrees, found tan(fov/2) = {}",
                camera.tan_half_fov
            ));
        }
        if !camera.position.is_finite() {
            return Err(format!(
                "the camera position must be finite, found {:?}",
                camera.position.to_array()
            ));
        }
        let m = camera.observer_from_camera;
        let orthonormal = (m.transpose() * m - glam::DMat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|e| e.abs() < 1e-9);
        if !orthonormal {
            return Err("the camera orientation must be a rotation".into());
        }
        self.camera = camera;
        Ok(self)
    }

    /// The image size, each side within [`limits::IMAGE_SIDE`].
    pub fn set_size(&mut self, width: u32, height: u32) -> Result<&mut Self, String> {
        let camera = Camera {
            width,
            height,
            ..self.camera.clone()
        };
        self.set_camera(camera)
    }

    /// The vertical field of view in degrees.
    pub fn set_fov_deg(&mut self, fov_deg: f64) -> Result<&mut Self, String> {
        let camera = Camera {
            tan_half_fov: limits::tan_half_fov(fov_deg)?,
            ..self.camera.clone()
        };
        self.set_camera(camera)
    }

    /// The observer's motion; a [`Boost`] is valid by construction.
    pub fn set_observer(&mut self, observer: Boost) -> &mut Self {
        self.observer = observer;
        self
    }

    /// The camera event's world time, light-travel units; finite.
    pub fn set_camera_time(&mut self, time: f64) -> Result<&mut Self, String> {
        if !time.is_finite() {
            return Err(format!(
                "the camera time must be finite (in light-travel units), found {time}"
            ));
        }
        self.camera_time = time;
        Ok(self)
    }

    /// Every combination of effects is meaningful: the thesis's eq. 2.6 with the colour shift
    /// is the shifted spectrum (no D⁵) times D²/γ.
    pub fn set_effects(&mut self, effects: Effects) -> &mut Self {
        self.effects = effects;
        self
    }

    pub fn set_settings(&mut self, settings: RenderSettings) -> Result<&mut Self, String> {
        self.settings = settings.check()?;
        Ok(self)
    }

    /// The sampler's seed (any value).
    pub fn set_seed(&mut self, seed: u64) -> &mut Self {
        self.settings.seed = seed;
        self
    }

    /// Samples per pixel, within [`limits::SPP`].
    pub fn set_spp(&mut self, spp: u32) -> Result<&mut Self, String> {
        let settings = RenderSettings {
            spp,
            ..self.settings
        };
        self.set_settings(settings)
    }

    pub fn set_visible(&mut self, visible: Visible) -> &mut Self {
        self.visible = visible;
        self
    }

    /// The same shot at rest with every relativistic effect off: what the classical renderer
    /// sees from the camera event (the cube map's faces, the study's baselines).
    pub fn classical(&self) -> Shot {
        Shot {
            observer: Boost::IDENTITY,
            effects: Effects {
                aberration: false,
                headlight: false,
                doppler: false,
                ..self.effects
            },
            ..self.clone()
        }
    }
}
