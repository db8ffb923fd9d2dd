//! The command line (clap). Every subcommand is a thin layer over the library.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// terrell renders what an observer moving close to the speed of light really sees.
///
/// Camera rays are generated in the observer's own frame and mapped to world-frame directions
/// by the exact relativistic aberration, then traced through the static scene. With no
/// arguments it renders the built-in default scene into renders/.
#[derive(Debug, Parser)]
#[command(name = "terrell", version, about, long_about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene to PNG (for viewing) and OpenEXR (linear, with depth, Doppler factor D and
    /// world-frame ray direction layers).
    Render(Box<RenderArgs>),
    /// Merge the tiles of a still (`render --tile` or `--pixel-bounds`, OUT.tile-*.exr) into
    /// OUT.png and OUT.exr, bit-identical to the render made in one process. Takes the scene
    /// and the options the tiles were rendered with; refuses tiles of another scene, shot or
    /// seed, overlaps and missing pixels.
    Assemble(Box<AssembleArgs>),
    /// List the scenes built into the binary, each with what it shows.
    Scenes,
    /// Render a journey (the scene's [journey]) as a numbered frame sequence, resumably, and
    /// encode it with ffmpeg when that is installed.
    Animate(Box<AnimateArgs>),
    /// Compare the thesis's real-time techniques, emulated, with a converged reference: each
    /// technique's error on the linear image and perceptually (FLIP, PSNR, SSIM, ΔE2000, object
    /// mismatch, edge displacement) beside the noise floor, and its error budget (geometry,
    /// colour model, brightness law alone), as PNG, EXR, JSON, CSV and plots in
    /// renders/compare/<scene>/.
    Compare(Box<CompareArgs>),
    /// What accuracy costs in time: sweep samples, wavelengths, cube-map size and filter,
    /// vertex-morph tessellation, BVH quality and f32 rays against a converged reference,
    /// beside the noise floor; CSV, plots with the Pareto front, the cost of each effect, the
    /// techniques' error budget, and a report in renders/study/<scene>/.
    Study(Box<StudyArgs>),
    /// Fly through a scene in a window, every frame the ground truth: WASD/QE to steer and
    /// thrust, drag to look, +/- or the wheel for the speed (0.9, 0.99, ...), 1-4 to toggle
    /// the effects, Space for the clock, J to play the journey, P for a full-quality still,
    /// H for help, Esc to quit. Needs a display (X11).
    View(Box<ViewArgs>),
    /// Render contact sheets: scenes at several speeds, each image and a 2-column sheet, into
    /// renders/gallery/ (the thesis-like scenes at β = 0, 0.5, 0.9, 0.99 by default).
    Gallery(Box<GalleryArgs>),
}

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// A scene file or the name of a built-in scene.
    pub scene: String,
    /// A short run (about a minute): fewer points, a small image, a 256-spp reference.
    #[arg(long)]
    pub quick: bool,
    /// Output folder (default: renders/study/<scene name>).
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Image width (default 480, 160 with --quick).
    #[arg(long, value_name = "W")]
    pub width: Option<u32>,
    /// Image height (default 270, 90 with --quick).
    #[arg(long, value_name = "H")]
    pub height: Option<u32>,
    /// Speed of the observer, if the scene's should be replaced.
    #[command(flatten)]
    pub speed: SpeedArgs,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// A scene file or the name of a built-in scene.
    pub scene: String,
    /// What to compare with the reference: TECHNIQUE[+COLOUR][+BRIGHTNESS], repeated or
    /// separated by commas (--help lists every word).
    #[arg(
        long = "technique",
        long_help = terrell::techniques::combination::help(),
        value_delimiter = ',',
        value_parser = terrell::techniques::Combination::parse,
        default_value = "vertex-morph,cubemap:1024:bilinear"
    )]
    pub techniques: Vec<terrell::techniques::Combination>,
    /// Samples per pixel of the reference (default: 32 × the techniques' --spp, so that its
    /// noise is under a quarter of the noise floor's); the report says whether it converged.
    #[arg(long, value_name = "N")]
    pub reference_spp: Option<u32>,
    /// Random seed of the sampler.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// How surfaces are lit: direct (default), path or none.
    #[arg(long, value_parser = words::<terrell::format::Shading>())]
    pub shading: Option<terrell::format::Shading>,
    /// Output folder (default: renders/compare/<scene name>).
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub size: SizeArgs,
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Direction of motion in world coordinates, e.g. 0,0,-1.
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub direction: Option<[f64; 3]>,
    #[command(flatten)]
    pub look: LookArgs,
}

#[derive(Debug, Args)]
pub struct ViewArgs {
    /// A scene file or the name of a built-in scene.
    #[arg(default_value = "default")]
    pub scene: String,
    /// Window width in pixels (default: the scene's, at most 960).
    #[arg(long)]
    pub width: Option<u32>,
    /// Window height in pixels (default: the scene's aspect).
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel the view refines to once it stands still (default: the scene's).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Render moving frames at this fraction of the window's resolution, fixed (default:
    /// adapt it to hold 30 frames per second).
    #[arg(long, value_name = "FRACTION")]
    pub scale: Option<f64>,
    /// Folder for stills and scene files written from the view (P, O).
    #[arg(short, long, value_name = "DIR", default_value = "renders")]
    pub output: PathBuf,
    /// Log, for each key press, when the first frame showing it was on screen (microseconds
    /// since the Unix epoch), to measure input-to-display latency (benches/view-latency).
    #[arg(long, value_name = "FILE")]
    pub latency_log: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// A scene file with a [journey], or the name of a built-in one.
    pub scene: String,
    /// Frames to render, e.g. 0..48 (end exclusive): split a run across machines; each frame
    /// is the same as in a full run.
    #[arg(long, value_name = "A..B", value_parser = parse_range)]
    pub frames: Option<std::ops::Range<u32>>,
    /// Render only this task's share of the frames: I/N (0-based task I of N: one contiguous
    /// chunk, the same split whatever runs it) or env (a Slurm job array's
    /// SLURM_ARRAY_TASK_ID/_MIN/_STEP/_COUNT, or a Kubernetes Indexed Job's
    /// JOB_COMPLETION_INDEX with TERRELL_TASK_COUNT). Leaves the sheet and the video to a run
    /// without --task.
    #[arg(long, value_name = "I/N|env", value_parser = terrell::drivers::task::TaskSpec::parse)]
    pub task: Option<terrell::drivers::task::TaskSpec>,
    /// Render nothing: say which frames are finished and which are missing (exit code 0).
    #[arg(long, conflicts_with_all = ["task", "force", "sheet"])]
    pub status: bool,
    /// Output folder (default: renders/journeys/<scene name>).
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Also write each frame's OpenEXR.
    #[arg(long)]
    pub exr: bool,
    /// Render frames again even if their files exist.
    #[arg(long)]
    pub force: bool,
    /// Also tile this many evenly spaced frames into DIR/sheet.png.
    #[arg(long, value_name = "N")]
    pub sheet: Option<u32>,
    #[command(flatten)]
    pub size: SizeArgs,
    #[command(flatten)]
    pub look: LookArgs,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

fn parse_range(s: &str) -> Result<std::ops::Range<u32>, String> {
    let (a, b) = s
        .split_once("..")
        .ok_or_else(|| format!("expected A..B, found {s:?}"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<u32>()
            .map_err(|_| format!("{t:?} is not a frame number"))
    };
    Ok(num(a)?..num(b)?)
}

#[derive(Debug, Args)]
pub struct GalleryArgs {
    /// Scenes (built-in names or files).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "default,towers,hollow-cube"
    )]
    pub scenes: Vec<String>,
    /// Speeds β, one image each.
    #[arg(long, value_delimiter = ',', default_value = "0,0.5,0.9,0.99")]
    pub betas: Vec<f64>,
    /// Output folder.
    #[arg(long, default_value = "renders/gallery")]
    pub out: PathBuf,
    /// Appended to every file name, e.g. _doppler.
    #[arg(long, default_value = "")]
    pub tag: String,
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    #[arg(long, default_value_t = 360)]
    pub height: u32,
    #[arg(long, default_value_t = 16)]
    pub spp: u32,
    #[command(flatten)]
    pub look: LookArgs,
}

#[derive(Debug, Args, Default)]
pub struct RenderArgs {
    /// A scene file (TOML, see scenes/README.md) or the name of a built-in scene.
    #[arg(default_value = "default")]
    pub scene: String,
    /// Output path; OUT.png and OUT.exr are written (default: renders/<scene name>).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub size: SizeArgs,
    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long, value_name = "T")]
    pub threads: Option<usize>,
    /// Random seed of the sampler.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Direction of motion in world coordinates, e.g. 0,0,-1 (default: the scene's, else where
    /// the camera looks).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub direction: Option<[f64; 3]>,
    /// Vertical field of view in degrees, in the observer's frame.
    #[arg(long, value_name = "DEG")]
    pub fov: Option<f64>,
    /// World time of the image in seconds (the camera event; moving objects are seen where
    /// their light left them).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    pub time: Option<f64>,
    #[command(flatten)]
    pub look: LookArgs,
    /// Switch aberration off: the classical image, whatever the speed.
    #[arg(long)]
    pub no_aberration: bool,
    /// How surfaces are lit: direct (sun, lights, sky; default), path (global illumination)
    /// or none (primary visibility only).
    #[arg(long, value_parser = words::<terrell::format::Shading>())]
    pub shading: Option<terrell::format::Shading>,
    /// Longest path with --shading path.
    #[arg(long, value_name = "N")]
    pub max_bounces: Option<u32>,
    /// Render only tile I of N (0-based; bands of whole rows) into OUT.tile-X0-X1-Y0-Y1.exr,
    /// for `terrell assemble`; env reads the task from a Slurm job array or a Kubernetes
    /// Indexed Job, as `animate --task env` does.
    #[arg(long, value_name = "I/N|env", value_parser = terrell::drivers::task::TaskSpec::parse,
          conflicts_with = "pixel_bounds")]
    pub tile: Option<terrell::drivers::task::TaskSpec>,
    /// Render only the pixels x0..x1, y0..y1 (half-open, as pbrt-v4's --pixelbounds) into
    /// OUT.tile-X0-X1-Y0-Y1.exr, for `terrell assemble`.
    #[arg(long, value_name = "X0,X1,Y0,Y1", value_parser = terrell::drivers::tiles::parse_bounds)]
    pub pixel_bounds: Option<terrell::render::PixelBounds>,
    #[command(flatten)]
    pub progressive: ProgressiveArgs,
    #[command(flatten)]
    pub spectral: SpectralArgs,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Spectral images out: bands of observed spectral radiance in the EXR, per-pixel spectra.
#[derive(Args, Debug, Clone, Default)]
pub struct SpectralArgs {
    /// Add N bands of observed spectral radiance to the EXR (S0.<λ>nm channels of the spectral
    /// OpenEXR layout, W·m⁻²·sr⁻¹·nm⁻¹) and its luminance in cd/m²; renders spectrally.
    #[arg(long, value_name = "N")]
    pub spectral_bins: Option<u32>,
    /// The bands' range, nm (default 360,830).
    #[arg(long, value_name = "LO,HI", value_parser = parse_nm_range, requires = "spectral_bins")]
    pub spectral_range: Option<(f64, f64)>,
    /// Write the observed spectrum of pixel X,Y to OUT.spectrum.csv and plot it
    /// (OUT.spectrum.png) beside the closed form where the pixel sees a given spectrum alone;
    /// repeatable. Without --spectral-bins, 94 bands of 5 nm.
    #[arg(long, value_name = "X,Y", value_parser = parse_pixel)]
    pub spectrum_at: Vec<(u32, u32)>,
}

impl SpectralArgs {
    /// The bands asked for, if any.
    pub fn bands(&self) -> Result<Option<terrell::render::SpectralBands>, terrell::Error> {
        let count = match (self.spectral_bins, self.spectrum_at.is_empty()) {
            (Some(n), _) => n,
            (None, false) => 94,
            (None, true) => return Ok(None),
        };
        let (lo, hi) = self.spectral_range.unwrap_or((360.0, 830.0));
        terrell::render::SpectralBands::new(lo, hi, count)
            .map(Some)
            .map_err(|message| terrell::Error::Option {
                option: "--spectral-bins",
                message,
            })
    }
}

fn parse_nm_range(s: &str) -> Result<(f64, f64), String> {
    let parts: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("expected two numbers like 380,780, found {s:?}"))?;
    match parts[..] {
        [lo, hi] if lo.is_finite() && hi.is_finite() => Ok((lo, hi)),
        _ => Err(format!("expected two numbers like 380,780, found {s:?}")),
    }
}

fn parse_pixel(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("expected a pixel's column and row like 120,64, found {s:?}");
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    Ok((
        x.trim().parse().map_err(|_| bad())?,
        y.trim().parse().map_err(|_| bad())?,
    ))
}

/// `terrell assemble`: the render's options, and a report instead of an assembly.
#[derive(Debug, Args)]
pub struct AssembleArgs {
    #[command(flatten)]
    pub render: RenderArgs,
    /// Report which tiles are done, in progress (checkpointed) and missing, and assemble
    /// nothing.
    #[arg(long)]
    pub status: bool,
    /// With --status: the number of tasks the still was split into (`--tile I/N`), to name
    /// the tasks still to run.
    #[arg(long, value_name = "N", requires = "status")]
    pub tiles: Option<u32>,
}

/// Progressive rendering: any of these renders in passes, so that a still can stop on time,
/// be checkpointed and resumed, or spend its samples where the error is.
#[derive(Debug, Args, Default)]
pub struct ProgressiveArgs {
    /// Stop after the pass that ends past this many seconds; the image so far is written.
    #[arg(long, value_name = "SECONDS")]
    pub time_limit: Option<f64>,
    /// Keep the accumulated samples in this OpenEXR checkpoint (default OUT.checkpoint.exr)
    /// and resume from it if it exists: a killed render continues where it stopped, and the
    /// result is bit-identical to an uninterrupted one.
    #[arg(long, value_name = "PATH", num_args = 0..=1)]
    #[allow(clippy::option_option)]
    pub checkpoint: Option<Option<PathBuf>>,
    /// Seconds between checkpoints (0: after every pass).
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0)]
    pub checkpoint_every: f64,
    /// Adaptive sampling: stop sampling a pixel once the standard error of its mean is below
    /// this fraction of its value (e.g. 0.01), after at least 16 samples.
    #[arg(long, value_name = "ERROR")]
    pub adaptive: Option<f32>,
    /// Samples added to each pixel per pass.
    #[arg(long, value_name = "N", default_value_t = 4)]
    pub pass_spp: u32,
}

impl ProgressiveArgs {
    /// Whether any option asks for progressive rendering.
    pub fn wanted(&self) -> bool {
        self.time_limit.is_some() || self.checkpoint.is_some() || self.adaptive.is_some()
    }
}

/// Image size and samples, replacing the scene's.
#[derive(Debug, Args, Default)]
pub struct SizeArgs {
    /// Image width in pixels.
    #[arg(long, value_name = "W")]
    pub width: Option<u32>,
    /// Image height in pixels.
    #[arg(long, value_name = "H")]
    pub height: Option<u32>,
    /// Camera samples per pixel (anti-aliasing and soft sky light).
    #[arg(long, value_name = "N")]
    pub spp: Option<u32>,
}

/// Brightness and colour: the effects that change them, and how the PNG shows them.
#[derive(Debug, Args, Default)]
pub struct LookArgs {
    /// The headlight (searchlight) effect: brightness × D⁴ on an unshifted spectrum, or with
    /// --doppler the exact D⁵ per wavelength.
    #[arg(long)]
    pub headlight: bool,
    /// Switch the headlight off even if the scene asks for it.
    #[arg(long, conflicts_with = "headlight")]
    pub no_headlight: bool,
    /// The Doppler colour shift, rendered spectrally: light seen at λ′ was emitted at D·λ′.
    #[arg(long)]
    pub doppler: bool,
    /// Switch the Doppler shift off even if the scene asks for it.
    #[arg(long, conflicts_with = "doppler")]
    pub no_doppler: bool,
    /// How --doppler computes the shift: spectral (exact) or three-line-rgb (the shortcut of
    /// real-time renderers, for comparison).
    #[arg(long, value_name = "MODEL", value_parser = words::<terrell::format::DopplerModel>())]
    pub doppler_model: Option<terrell::format::DopplerModel>,
    /// PNG exposure: stops (physical, for comparisons), or "auto" from the log-average
    /// luminance (the EXR stays linear).
    #[arg(long, value_name = "EV|auto", allow_hyphen_values = true, value_parser = parse_exposure)]
    pub exposure: Option<terrell::output::tonemap::Exposure>,
    /// PNG tone curve: clip, reinhard (hue-preserving, for many decades) or false-colour
    /// (log luminance).
    #[arg(long, value_name = "CURVE", value_parser = words::<terrell::format::ToneMap>())]
    pub tone_map: Option<terrell::format::ToneMap>,
}

impl LookArgs {
    /// These choices as overrides of a scene.
    pub fn overrides(&self) -> terrell::Overrides {
        terrell::Overrides {
            headlight: flag(self.headlight, self.no_headlight),
            doppler: flag(self.doppler, self.no_doppler),
            doppler_model: self.doppler_model,
            exposure: self.exposure,
            tone_map: self.tone_map,
            ..terrell::Overrides::default()
        }
    }
}

/// `--x` → Some(true), `--no-x` → Some(false), neither → the scene's own.
fn flag(on: bool, off: bool) -> Option<bool> {
    (on || off).then_some(on)
}

/// The observer's speed, replacing the scene's; at most one.
#[derive(Debug, Args, Default)]
#[group(multiple = false)]
pub struct SpeedArgs {
    /// Speed as a fraction of the speed of light, 0 <= β < 1.
    #[arg(long, value_name = "β", allow_negative_numbers = true)]
    pub beta: Option<f64>,
    /// Speed as the Lorentz factor γ >= 1.
    #[arg(long, value_name = "γ", allow_negative_numbers = true)]
    pub gamma: Option<f64>,
    /// Speed as the rapidity η = atanh β >= 0.
    #[arg(long, value_name = "η", allow_negative_numbers = true)]
    pub rapidity: Option<f64>,
    /// Speed as 1 − β, exact even within 1e-15 of the speed of light.
    #[arg(long, value_name = "1−β", allow_negative_numbers = true)]
    pub one_minus_beta: Option<f64>,
}

impl SpeedArgs {
    /// The speed given, in whichever form (clap makes them mutually exclusive).
    pub fn speed(&self) -> Option<terrell::Speed> {
        use terrell::Speed;
        self.beta
            .map(Speed::Beta)
            .or(self.gamma.map(Speed::Gamma))
            .or(self.rapidity.map(Speed::Rapidity))
            .or(self.one_minus_beta.map(Speed::OneMinusBeta))
    }
}

fn parse_exposure(s: &str) -> Result<terrell::output::tonemap::Exposure, String> {
    use terrell::output::tonemap::Exposure;
    if s == "auto" {
        return Ok(Exposure::Auto(0.0));
    }
    s.parse::<f32>()
        .ok()
        .filter(|v| v.is_finite())
        .map(Exposure::Stops)
        .ok_or_else(|| format!("expected a number of stops or \"auto\", found {s:?}"))
}

fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!(
            "expected three comma-separated numbers like 0,0,-1, found {s:?}"
        ));
    };
    let num = |t: &str| {
        t.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{t:?} is not a finite number"))
    };
    Ok([num(x)?, num(y)?, num(z)?])
}

/// A parser of the scene file's words for an option (`terrell::format::Words`), listing them
/// with their help in `--help`.
fn words<T>() -> impl clap::builder::TypedValueParser<Value = T>
where
    T: terrell::format::Words + Default + Clone + Send + Sync,
{
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        T::WORDS
            .iter()
            .map(|(word, _, help)| PossibleValue::new(*word).help(*help)),
    )
    // The words were checked by the parser above, so the lookup cannot miss.
    .map(|word: String| T::from_word(&word).unwrap_or_default())
}
