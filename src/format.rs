//! The scene file format: serde structs that mirror the TOML one to one, and the file's own
//! vocabulary of options (the lowest layer: it knows nothing of the loader or the runtime).
//!
//! Every table rejects unknown keys, and numbers that must be finite are [`Num`], so that `nan`
//! and `inf` (legal TOML) are refused with the file position. Values that validation may still
//! reject keep their position as [`Spanned`]. Nothing here is interpreted: the loader
//! (`crate::loader`) turns a [`SceneFile`] into a world and a shot. `scenes/README.md` documents every key.

use serde::{Deserialize, Deserializer};
use std::path::PathBuf;
use toml::Spanned;

/// A finite f64. Deserialising `nan`, `inf` or `-inf` is an error at that value's position.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Num(pub f64);

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() {
            Ok(Num(v))
        } else {
            Err(serde::de::Error::custom(format!(
                "expected a finite number, found {v}"
            )))
        }
    }
}

/// Three finite numbers, `[x, y, z]` or `[r, g, b]`.
pub type Vec3 = [Num; 3];

/// The whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// A name for outputs (`renders/<name>.png`); defaults to the file stem.
    pub name: Option<String>,
    pub camera: CameraFile,
    #[serde(default)]
    pub observer: ObserverFile,
    /// The speed of light in scene units per second (default 299 792 458, i.e. metres).
    pub speed_of_light: Option<Spanned<Num>>,
    #[serde(default)]
    pub effects: EffectsFile,
    #[serde(default)]
    pub render: RenderFile,
    #[serde(default)]
    pub sky: SkyFile,
    /// A journey: the observer travels a path, and `terrell animate` renders its frames.
    pub journey: Option<JourneyFile>,
    /// A star catalogue on the celestial sphere.
    pub stars: Option<StarsFile>,
    /// Single stars (added to the catalogue, if any).
    #[serde(default)]
    pub star: Vec<StarFile>,
    #[serde(default)]
    pub sun: Vec<SunFile>,
    #[serde(default)]
    pub point_light: Vec<PointLightFile>,
    #[serde(default)]
    pub ground: Vec<Spanned<GroundFile>>,
    #[serde(default)]
    pub lattice_tower: Vec<Spanned<LatticeTowerFile>>,
    #[serde(default)]
    pub twisted_tower: Vec<Spanned<TwistedTowerFile>>,
    #[serde(default)]
    pub hollow_cube: Vec<Spanned<HollowCubeFile>>,
    #[serde(default)]
    pub sphere: Vec<Spanned<SphereFile>>,
    #[serde(default)]
    pub cuboid: Vec<Spanned<CuboidFile>>,
    #[serde(default)]
    pub clock: Vec<Spanned<ClockFile>>,
    #[serde(default)]
    pub gltf: Vec<Spanned<GltfFile>>,
}

/// `[camera]`: a pinhole camera, described in the observer's own (moving) frame.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraFile {
    pub position: Vec3,
    /// Point the camera at this world position (exclusive with `euler_deg`).
    pub look_at: Option<Spanned<Vec3>>,
    /// Yaw, pitch, roll in degrees (exclusive with `look_at`); 0,0,0 looks along −Z, Y up.
    pub euler_deg: Option<Spanned<Vec3>>,
    /// The "up" hint for `look_at` (default +Y).
    pub up: Option<Spanned<Vec3>>,
    /// Vertical field of view in degrees (default 60).
    pub fov_deg: Option<Spanned<Num>>,
    pub width: Option<Spanned<u64>>,
    pub height: Option<Spanned<u64>>,
    /// World time of the image, s (default 0): when moving objects are where they are seen
    /// from (the camera event is (time, position)).
    pub time: Option<Spanned<Num>>,
}

/// `[observer]`: how the observer (the camera) moves relative to the world frame.
/// Give at most one speed; none means at rest.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverFile {
    /// Direction of motion in world coordinates (default: where the camera looks).
    pub direction: Option<Spanned<Vec3>>,
    pub beta: Option<Spanned<Num>>,
    pub gamma: Option<Spanned<Num>>,
    pub rapidity: Option<Spanned<Num>>,
    pub one_minus_beta: Option<Spanned<Num>>,
    /// Speed in scene units per second; needs `speed_of_light` to mean anything.
    pub speed: Option<Spanned<Num>>,
}

/// `motion` of an object: a constant velocity (one speed and a direction, with `start`), or
/// `keyframes`. The object's file position is its *anchor*; its shape is its rest shape.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionFile {
    /// Direction of motion, world frame (required with a speed).
    pub direction: Option<Spanned<Vec3>>,
    pub beta: Option<Spanned<Num>>,
    pub gamma: Option<Spanned<Num>>,
    pub rapidity: Option<Spanned<Num>>,
    pub one_minus_beta: Option<Spanned<Num>>,
    /// Speed in scene units per second.
    pub speed: Option<Spanned<Num>>,
    /// World time, s, at which the anchor is at the object's file position (default 0); the
    /// object's clocks read 0 there.
    pub start: Option<Num>,
    /// `[[t, x, y, z], ...]`: world times (s, increasing) and anchor positions, joined by
    /// straight inertial pieces (each slower than light); at rest before the first and after
    /// the last. Exclusive with a speed.
    pub keyframes: Option<Spanned<Vec<[Num; 4]>>>,
    /// `true`: the object is the traveller's model and follows the scene's `[journey]` (its
    /// anchor on the path); the traveller's own views leave it out.
    pub journey: Option<bool>,
}

/// `[effects]`: which relativistic effects to simulate.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EffectsFile {
    pub aberration: Option<bool>,
    pub headlight: Option<bool>,
    /// `"radiance"` (default: D⁴, or D⁵ with the Doppler shift) or `"thesis-eq-2.6"` (D²/γ,
    /// the thesis's formula, only to emulate it; not with the Doppler shift).
    pub headlight_model: Option<Spanned<HeadlightModel>>,
    pub doppler: Option<Spanned<bool>>,
    /// `"spectral"` (default, exact) or `"three-line-rgb"` (the shortcut of other renderers,
    /// only to compare with it).
    pub doppler_model: Option<DopplerModel>,
    pub light_travel_time: Option<bool>,
}

/// The models the file names are the shot's, defined once (`crate::models`).
pub use crate::models::{DopplerModel, HeadlightModel};

/// `[render]`: sampling and output settings.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderFile {
    pub spp: Option<Spanned<u64>>,
    pub seed: Option<u64>,
    /// Exposure for the PNG: stops, or `"auto"` (the EXR stays linear).
    pub exposure: Option<Spanned<ExposureFile>>,
    /// The PNG's tone curve: `"clip"` (default), `"reinhard"` or `"false-colour"`.
    pub tone_map: Option<ToneMap>,
    /// `"direct"` (default), `"path"` (path-traced global illumination) or `"none"`
    /// (primary visibility only: depth, D, directions).
    pub shading: Option<Shading>,
    /// Longest path (surface interactions) with `shading = "path"` (default 8).
    pub max_bounces: Option<Spanned<u64>>,
    /// Firefly clamp: each sample's radiance is scaled down to this maximum component
    /// (off by default: it biases the image).
    pub clamp: Option<Spanned<Num>>,
    /// Pixel reconstruction filter: `"box"` (default), `"gaussian"` or `"blackman-harris"`.
    pub filter: Option<PixelFilter>,
    /// Sky-light samples per camera sample (default 1; 0 turns sky lighting off).
    pub sky_samples: Option<Spanned<u64>>,
    /// Camera-frame wavelengths per sample on the spectral (Doppler) path (default 16, 8..64).
    pub wavelengths: Option<Spanned<u64>>,
    /// Render spectrally even at rest or without the Doppler shift (default false; a scene
    /// that gives spectra is rendered spectrally anyway).
    pub spectral: Option<bool>,
}

/// Exposure as a number of stops or the word `auto`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum ExposureFile {
    Stops(Num),
    Word(String),
}

/// `render.shading`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Shading {
    /// Direct light with shadow rays (default).
    #[default]
    Direct,
    /// Path tracing: multiple bounces with next-event estimation and MIS.
    Path,
    None,
}

/// `[sky]`: exactly one of its kinds.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum SkyFile {
    Uniform {
        radiance: Spanned<Vec3>,
    },
    Gradient {
        zenith: Spanned<Vec3>,
        horizon: Spanned<Vec3>,
        ground: Spanned<Vec3>,
    },
    /// A uniform blackbody of `temperature` kelvin, scaled either to a `luminance` at rest
    /// (default 1), or by `scale` scene units per W·m⁻²·sr⁻¹·nm⁻¹ of Planck radiance — the
    /// way to give the cosmic microwave background (2.725 K), which is black at rest.
    Blackbody {
        temperature: Spanned<Num>,
        luminance: Option<Spanned<Num>>,
        scale: Option<Spanned<Num>>,
    },
    /// A uniform sky of a given spectrum (spectral radiance).
    Spectrum(Spanned<SpectrumFile>),
    /// An equirectangular map (`.exr` or Radiance `.hdr`).
    Map {
        path: Spanned<PathBuf>,
        rotation_deg: Option<Num>,
        intensity: Option<Spanned<Num>>,
    },
}

impl Default for SkyFile {
    fn default() -> Self {
        SkyFile::Uniform {
            radiance: Spanned::new(0..0, [Num(0.0); 3]),
        }
    }
}

/// `[journey]`: along a spline, with constant proper acceleration from rest up to a top speed,
/// or with keyed speeds.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JourneyFile {
    /// Key positions the path passes through (a centripetal Catmull–Rom spline), world frame.
    pub path: Spanned<Vec<Vec3>>,
    /// Proper acceleration, scene units per s² (felt by the traveller); exclusive with `speeds`.
    pub acceleration: Option<Spanned<Num>>,
    /// `[[t, beta], ...]`: the speed at world times t (s from the start, increasing), the
    /// rapidity linear in time between them; exclusive with `acceleration`.
    pub speeds: Option<Spanned<Vec<[Num; 2]>>>,
    /// `[[t, v], ...]`: speeds in scene units per second at world times t, linear between;
    /// with `speed_of_light_keys`, the thesis's slowed light (β = v/c per frame).
    pub velocities: Option<Spanned<Vec<[Num; 2]>>>,
    /// `[[t, c], ...]`: the speed of light at world times t (scene units per second).
    pub speed_of_light_keys: Option<Spanned<Vec<[Num; 2]>>>,
    /// Top speed, at most one of these (default max_beta = 0.99); then the traveller coasts.
    pub max_beta: Option<Spanned<Num>>,
    pub max_gamma: Option<Spanned<Num>>,
    pub max_rapidity: Option<Spanned<Num>>,
    /// Number of frames (default 48).
    pub frames: Option<Spanned<u64>>,
    /// Time the frames span, s, in world or proper time as `spacing` says.
    pub duration: Spanned<Num>,
    /// `"world-time"` (default) or `"proper-time"`.
    pub spacing: Option<Spacing>,
    /// Look at this point instead of along the velocity.
    pub look_at: Option<Vec3>,
    /// `[[t, x, y, z], ...]`: look-at points at world times t (s from the start, increasing),
    /// interpolated between; exclusive with `look_at`.
    pub look_at_keys: Option<Spanned<Vec<[Num; 4]>>>,
    /// `"separate"` (default: one image per view) or `"side-by-side"` (one wide image).
    pub layout: Option<Layout>,
    /// Views of each frame (default: the traveller's alone).
    #[serde(default)]
    pub view: Vec<Spanned<ViewFile>>,
}

/// `[[journey.view]]`: one view of each journey frame.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewFile {
    /// `"traveller"`, `"rear"` or `"observer"` (a camera at rest at `position`).
    pub kind: ViewKind,
    pub position: Option<Vec3>,
    /// Where an observer looks (default: where the traveller is seen from there).
    pub look_at: Option<Vec3>,
    pub fov_deg: Option<Spanned<Num>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViewKind {
    Traveller,
    Rear,
    Observer,
}

/// `[stars]`: a star catalogue.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StarsFile {
    /// `"builtin"` (default: 8,874 stars to V = 6.5) or a d3-celestial GeoJSON file.
    pub catalogue: Option<Spanned<PathBuf>>,
    /// Faintest V magnitude drawn (default 6.5).
    pub magnitude_limit: Option<Spanned<Num>>,
    /// Flux per nm at 550 nm of a V = 0 star, scene units (default 1).
    pub brightness: Option<Spanned<Num>>,
}

/// `[[star]]`: one star.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StarFile {
    pub ra_deg: Num,
    pub dec_deg: Num,
    /// V magnitude.
    pub magnitude: Num,
    /// B−V colour index (default 0.65, the Sun's).
    pub bv: Option<Num>,
}

/// `[[sun]]`: a directional light.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SunFile {
    /// Direction *toward* the sun, world frame.
    pub direction: Spanned<Vec3>,
    /// Irradiance on a surface facing the sun, linear RGB (or give `spectrum`).
    pub irradiance: Option<Spanned<Vec3>>,
    /// Make it a blackbody of this temperature (the Sun: 5772 K) with the irradiance's luminance.
    pub temperature: Option<Spanned<Num>>,
    /// Its spectral irradiance (W·m⁻²·nm⁻¹; `luminance` in lx).
    pub spectrum: Option<Spanned<SpectrumFile>>,
}

/// `[[point_light]]`: an isotropic point light.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointLightFile {
    pub position: Spanned<Vec3>,
    /// Radiant intensity (per steradian), linear RGB (or give `spectrum`).
    pub intensity: Option<Spanned<Vec3>>,
    /// Make it a blackbody of this temperature with the intensity's luminance.
    pub temperature: Option<Spanned<Num>>,
    /// Its spectral intensity (W·sr⁻¹·nm⁻¹; `luminance` in cd).
    pub spectrum: Option<Spanned<SpectrumFile>>,
}

/// A spectrum as a physicist gives it: Gaussian `lines`, a `table` from a CSV file, or both
/// summed. Values are absolute — a table's in W·m⁻²·sr⁻¹·nm⁻¹ (per nm; per steradian for a
/// point light, per m² for the sun), a line's `radiance` integrated over the line — times
/// `scale`; or, with `luminance`, scaled to that many cd/m² (cd, lx). A reflectance is a
/// table of fractions in [0, 1], without a scale.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectrumFile {
    #[serde(default)]
    pub lines: Vec<Spanned<LineFile>>,
    /// A CSV file: wavelength in nm, value (after `#` comments and a header line).
    pub table: Option<Spanned<PathBuf>>,
    /// The table's column by header name (needed when the file has several value columns).
    pub column: Option<Spanned<String>>,
    /// A table written in the scene file, `[[nm, value], ...]` (exclusive with `table`).
    pub samples: Option<Spanned<Vec<[Num; 2]>>>,
    /// What the table gives outside its range: `"zero"` (default) or `"clamp"` (end values).
    pub outside: Option<Outside>,
    pub scale: Option<Spanned<Num>>,
    pub luminance: Option<Spanned<Num>>,
}

/// One Gaussian emission line.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineFile {
    /// Centre wavelength, nm, in the emitter's rest frame.
    pub line_nm: Spanned<Num>,
    /// Full width at half maximum, nm.
    pub width_nm: Spanned<Num>,
    /// The line's integrated radiance (default 1): W·m⁻²·sr⁻¹, or relative with `luminance`.
    pub radiance: Option<Spanned<Num>>,
}

/// `outside` of a tabulated spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outside {
    Zero,
    Clamp,
}

/// Spectra for a material: its base reflectance and its emission.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpectraFile {
    pub albedo: Option<Spanned<SpectrumFile>>,
    pub emission: Option<Spanned<SpectrumFile>>,
}

/// Placement of an object: translate · rotate (yaw, pitch, roll in degrees) · uniform scale.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformFile {
    pub position: Option<Spanned<Vec3>>,
    pub rotation_deg: Option<Vec3>,
    pub scale: Option<Spanned<Num>>,
}

/// Surface appearance of a built-in object.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialFile {
    /// Linear RGB reflectance in [0, 1].
    pub albedo: Option<Spanned<Vec3>>,
    /// A second colour: turns the albedo into a checkerboard or grid.
    pub pattern: Option<PatternFile>,
    /// GGX roughness in (0, 1] (default 0.6).
    pub roughness: Option<Spanned<Num>>,
    /// Normal-incidence specular reflectance F0 in [0, 1] of the dielectric layer (default 0.04).
    pub specular: Option<Spanned<Num>>,
    /// Metalness in [0, 1] (default 0): a metal reflects its albedo as F0 and has no diffuse part.
    pub metallic: Option<Spanned<Num>>,
    /// Emitted radiance, linear RGB (default black).
    pub emission: Option<Spanned<Vec3>>,
    /// The base reflectance as a spectrum (in place of `albedo` on the spectral path).
    pub albedo_spectrum: Option<Spanned<SpectrumFile>>,
    /// The emitted spectral radiance (in place of `emission`).
    pub emission_spectrum: Option<Spanned<SpectrumFile>>,
}

/// A procedural texture in the object's texture coordinates (scene units for the ground).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum PatternFile {
    Checker {
        size: Spanned<Num>,
        albedo: Spanned<Vec3>,
    },
    Grid {
        size: Spanned<Num>,
        line_width: Spanned<Num>,
        albedo: Spanned<Vec3>,
    },
}

macro_rules! object_file {
    ($(#[$doc:meta])* $name:ident { $($(#[$fdoc:meta])* $field:ident : $ty:ty),* $(,)? }) => {
        $(#[$doc])*
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            #[serde(default)]
            pub transform: TransformFile,
            #[serde(default)]
            pub material: MaterialFile,
            /// How the object moves (default: at rest in the world frame).
            pub motion: Option<Spanned<MotionFile>>,
            $($(#[$fdoc])* pub $field: $ty,)*
        }

        impl $name {
            /// What every object kind has: its transform, material and motion.
            pub fn common(&self) -> (&TransformFile, &MaterialFile, &Option<Spanned<MotionFile>>) {
                (&self.transform, &self.material, &self.motion)
            }
        }
    };
}

object_file!(
    /// `[[ground]]`: a square plane at y = 0 (before the transform).
    GroundFile {
        /// Edge length. (Defaults of every object kind: `loader::procedural::KINDS`.)
        size: Option<Spanned<Num>>,
    }
);
object_file!(
    /// `[[lattice_tower]]`: an Eiffel-like lattice tower standing on y = 0.
    LatticeTowerFile {
        height: Option<Spanned<Num>>,
        /// Base width.
        base: Option<Spanned<Num>>,
        /// Number of lattice storeys.
        levels: Option<Spanned<u64>>,
    }
);
object_file!(
    /// `[[twisted_tower]]`: a Turning-Torso-like stack of twisted boxes.
    TwistedTowerFile {
        height: Option<Spanned<Num>>,
        width: Option<Spanned<Num>>,
        /// Number of segments.
        segments: Option<Spanned<u64>>,
        /// Total twist in degrees.
        twist_deg: Option<Num>,
    }
);
object_file!(
    /// `[[hollow_cube]]`: a cube frame with open faces, large enough to fly through.
    HollowCubeFile {
        size: Option<Spanned<Num>>,
        /// Thickness of the frame bars.
        bar: Option<Spanned<Num>>,
    }
);
object_file!(
    /// `[[sphere]]`: a tessellated sphere.
    SphereFile {
        radius: Spanned<Num>,
        /// Latitude bands; longitude gets twice as many.
        segments: Option<Spanned<u64>>,
    }
);
object_file!(
    /// `[[clock]]`: a clock face (a disc facing +Z before the transform) whose hand turns once
    /// per `period` of the clock's own time, seen at the time its light left it.
    ClockFile {
        /// Face radius.
        radius: Option<Spanned<Num>>,
        /// Seconds per turn of the hand.
        period: Option<Spanned<Num>>,
        /// Colour of the hand and hour marks, linear RGB (default near black).
        hand: Option<Spanned<Vec3>>,
    }
);
object_file!(
    /// `[[cuboid]]`: an axis-aligned box centred on the origin (before the transform).
    CuboidFile {
        size: Spanned<Vec3>,
    }
);

/// `[[gltf]]`: a glTF 2.0 file (`.gltf` or `.glb`); the path is relative to the scene file,
/// and may start with `$TERRELL_SHARED/`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GltfFile {
    pub path: Spanned<PathBuf>,
    #[serde(default)]
    pub transform: TransformFile,
    /// How the model moves (default: at rest in the world frame).
    pub motion: Option<Spanned<MotionFile>>,
    /// Spectra for the file's materials, by material name.
    #[serde(default)]
    pub spectra: std::collections::BTreeMap<String, MaterialSpectraFile>,
}

/// `render.tone_map`: the PNG's tone curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ToneMap {
    /// Linear, clipped at 1.
    #[default]
    Clip,
    /// Reinhard's global operator on luminance, hue-preserving.
    Reinhard,
    /// log₁₀ luminance in false colour (viridis).
    FalseColour,
}

/// `render.filter`: the pixel reconstruction filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PixelFilter {
    #[default]
    Box,
    Gaussian,
    BlackmanHarris,
}

/// `journey.spacing`: how frames are spaced in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spacing {
    /// Evenly in world (scene-frame) time.
    WorldTime,
    /// Evenly in the traveller's proper time.
    ProperTime,
}

/// `journey.layout`: how a frame's views are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// One image per view.
    #[default]
    Separate,
    /// All views in a row in one image.
    SideBySide,
}

/// The words the scene file (and the command line, which writes into it) uses for an option's
/// values, with a line of help for each: one list, so the two cannot disagree (a test checks
/// them against serde's names).
pub trait Words: Sized + Copy + 'static {
    const WORDS: &'static [(&'static str, Self, &'static str)];

    /// The value called `word`.
    fn from_word(word: &str) -> Option<Self> {
        Self::WORDS
            .iter()
            .find(|(w, ..)| *w == word)
            .map(|(_, v, _)| *v)
    }
}

impl Words for Shading {
    const WORDS: &'static [(&'static str, Self, &'static str)] = &[
        (
            "direct",
            Shading::Direct,
            "sun, point lights and sky light with shadow rays",
        ),
        ("path", Shading::Path, "path-traced global illumination"),
        (
            "none",
            Shading::None,
            "primary visibility only: depth, D, directions",
        ),
    ];
}

impl Words for DopplerModel {
    const WORDS: &'static [(&'static str, Self, &'static str)] = &[
        (
            "spectral",
            DopplerModel::Spectral,
            "spectra at λ = D·λ′, integrated against the CIE 1931 functions (exact)",
        ),
        (
            "three-line-rgb",
            DopplerModel::ThreeLineRgb,
            "each RGB channel one spectral line shifted to λ/D: the real-time shortcut, emulated",
        ),
        (
            "colour-only",
            DopplerModel::ColourOnly,
            "for teaching: the spectral shift's colour at the brightness of the unshifted light",
        ),
    ];
}

impl Words for ToneMap {
    const WORDS: &'static [(&'static str, Self, &'static str)] = &[
        ("clip", ToneMap::Clip, "linear, clipped at 1"),
        (
            "reinhard",
            ToneMap::Reinhard,
            "Reinhard on luminance, hue-preserving",
        ),
        (
            "false-colour",
            ToneMap::FalseColour,
            "log₁₀ luminance in false colour",
        ),
    ];
}

#[cfg(test)]
mod words {
    use super::*;

    /// Every word parses through serde to its value, as a scene file would write it.
    fn agree<T: Words + PartialEq + std::fmt::Debug + for<'de> Deserialize<'de>>() {
        #[derive(Deserialize)]
        struct One<T> {
            v: T,
        }
        for (word, value, _) in T::WORDS {
            let one: One<T> = toml::from_str(&format!("v = {word:?}")).unwrap();
            assert_eq!(one.v, *value, "{word}");
            assert_eq!(T::from_word(word), Some(*value));
        }
    }

    #[test]
    fn the_words_are_serdes_names() {
        agree::<Shading>();
        agree::<DopplerModel>();
        agree::<ToneMap>();
    }
}
