//! Scenes: what is rendered, from where, at what speed, with which effects.
//!
//! Two phases, as in ripgrep's low/high arguments: [`file`] is the TOML as written (serde,
//! unknown keys rejected, positions kept); [`validate`] checks it and builds a [`Scene`] — the
//! frozen, render-ready form with the BVH built and the speed stored as a [`Boost`]. Rendering
//! never sees raw parsed data.

pub mod builtin;
pub mod file;
mod gltf;
pub mod light;
pub mod material;
pub mod procedural;
pub mod sky;
pub mod stars;
pub mod tangents;
pub mod texture;
mod validate;

/// Limits that keep a render's memory bounded and its parameters meaningful.
pub mod limits {
    /// Largest image width or height (the film's memory is also checked against the machine's).
    pub const MAX_IMAGE_SIDE: u64 = 32_768;
    /// Samples per pixel cost time, not memory; the sampler's sequences hold 2^16.
    pub const MAX_SPP: u64 = crate::render::sampler::MAX_SAMPLES as u64;
    /// Sky-light directions per camera sample (each uses one 2-D sampler dimension).
    pub const MAX_SKY_SAMPLES: u64 = 63;
    /// Longest path with path tracing.
    pub const MAX_BOUNCES: u64 = 64;
    /// Frames of a journey.
    pub const MAX_FRAMES: u64 = 100_000;
    /// Wavelengths per spectral sample (physics.md §3.6: 32 give p95 ΔE2000 ≈ 0.2).
    pub const WAVELENGTHS: std::ops::RangeInclusive<u64> = 8..=64;
    /// Tessellation counts of procedural objects (a 1024-band sphere has 4 million triangles).
    pub const MAX_SEGMENTS: u64 = 1025;
}

use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::geometry::World;
use crate::relativity::Boost;
pub use file::{DopplerModel, HeadlightModel, Shading};
use light::Light;
use sky::Sky;
use std::path::Path;

/// The speed of light in metres per second, the default scene unit.
pub const SPEED_OF_LIGHT_SI: f64 = 299_792_458.0;

/// Which relativistic effects a render simulates, as the scene asked for them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Effects {
    /// Map camera rays to world directions with the exact inverse aberration (physics.md §1.3).
    pub aberration: bool,
    /// The searchlight effect: D⁴ on an unshifted spectrum (bolometric), or D⁵ with the Doppler
    /// shift (physics.md §2).
    pub headlight: bool,
    /// Which brightness law the headlight uses (the thesis's is kept for emulation only).
    pub headlight_model: HeadlightModel,
    /// The Doppler colour shift, computed spectrally: λ = D·λ′ (physics.md §3).
    pub doppler: bool,
    /// How the shift is computed (the spectral ground truth, or an emulated shortcut).
    pub doppler_model: DopplerModel,
    /// Light-travel time. For a static scene ray tracing already is exact (physics.md §5.4), so
    /// this only matters once objects move.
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
    pub display: crate::output::tonemap::Display,
    pub shading: Shading,
    /// Sky-light samples per camera sample.
    pub sky_samples: u32,
    /// Longest path with path tracing.
    pub max_bounces: u32,
    /// Firefly clamp on each sample's radiance (maximum component), if asked for.
    pub clamp: Option<f32>,
    /// How samples are spread over (and weighted within) a pixel.
    pub filter: crate::render::sampler::PixelFilter,
    /// Camera-frame wavelengths per sample on the spectral path.
    pub wavelengths: u32,
    /// Generate and aberrate camera rays in f32 instead of f64 (an emulation for the study).
    pub camera_f32: bool,
}

/// A validated scene, ready to render.
pub struct Scene {
    pub name: String,
    pub camera: Camera,
    /// The observer's motion relative to the world frame.
    pub observer: Boost,
    /// In scene units per second.
    pub speed_of_light: f64,
    pub effects: Effects,
    pub settings: RenderSettings,
    /// The static scene, in the world frame.
    pub world: World,
    /// Moving objects, each in its own rest frame (empty for a static scene, which then never
    /// enters the spacetime tracer).
    pub movers: Vec<crate::spacetime::Mover>,
    /// World time of the camera event, in light-travel units (scene units; c = 1).
    pub camera_time: f64,
    /// Whether the camera sees the journey traveller's model (it is the traveller unless a
    /// journey view makes it an observer).
    pub show_traveller_model: bool,
    pub lights: Vec<Light>,
    pub sky: Sky,
    /// Point sources on the celestial sphere, splatted after the render.
    pub stars: Vec<stars::Star>,
    /// The journey `terrell animate` renders, if the scene has one.
    pub journey: Option<crate::journey::Journey>,
    /// Things that were accepted but skipped (e.g. non-triangle glTF primitives).
    pub warnings: Vec<String>,
}

impl Scene {
    /// Loads a scene file; relative paths inside it are relative to its folder.
    pub fn load(path: &Path) -> Result<Scene> {
        let source = std::fs::read_to_string(path)
            .map_err(|e| Error::file(path, format!("cannot read the scene file: {e}")))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("scene");
        Self::from_toml(&source, &path.display().to_string(), stem, dir)
    }

    /// Parses and validates scene text. `file` names it in errors, `default_name` names the
    /// outputs unless the scene sets `name`, and relative paths resolve against `dir`.
    pub fn from_toml(source: &str, file: &str, default_name: &str, dir: &Path) -> Result<Scene> {
        let parsed: file::SceneFile = toml::from_str(source).map_err(|e| {
            let span = e.span().unwrap_or(0..0);
            Error::at(
                file,
                source,
                span,
                e.message().trim_end().replace('\n', "; "),
            )
        })?;
        validate::Validator { file, source, dir }.scene(parsed, default_name)
    }

    /// Loads `name_or_path`: an embedded scene by name (see [`builtin`]), else a file.
    pub fn open(name_or_path: &str) -> Result<Scene> {
        let path = Path::new(name_or_path);
        match builtin::source(name_or_path) {
            Some(source) if !path.exists() => Self::from_toml(
                source,
                &format!("<built-in scene {name_or_path}>"),
                name_or_path,
                Path::new("."),
            ),
            _ => Self::load(path),
        }
    }
}
