//! `terrell study`: what accuracy costs in time. Each setting of each sweep is rendered (wall
//! time: the median of runs repeated until it settles, with their spread), compared with a
//! converged reference of the same frame (the metrics of `terrell compare`) beside the noise
//! floor (the ground truth at the same samples), and the trade-off is written out as CSV, plots
//! with the Pareto front, the error budget of the techniques, and a markdown report that names
//! the cheapest setting reaching an error target.
//!
//! The sweeps are rows of [`sweeps::SWEEPS`] (samples per pixel, cube-map face size and
//! filter, vertex-morph tessellation, BVH build quality, wavelengths per sample, f32 rays at
//! extreme speeds, the thesis's cost curves); then the cost of each effect on its own
//! ([`effects`]) and the techniques' error budget; [`report`] writes it all out.

mod effects;
mod report;
pub mod sweeps;

use crate::accel::Build;
use crate::drivers::compare;
use crate::drivers::metrics::{self, Metrics};
use crate::drivers::timing::{self, Timing};
use crate::error::{Error, Result};
use crate::film::Film;
use crate::loader::Loaded;
use crate::shot::{Effects, RenderSettings, Shot};
use crate::techniques::{Combination, Technique};
use crate::world::World;
pub use effects::EffectCost;
use std::path::{Path, PathBuf};

/// One measured setting.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Point {
    pub sweep: String,
    pub setting: String,
    /// The swept parameter's value (samples, wavelengths, face size, ...).
    pub value: f64,
    /// Wall time of the render: the median of runs repeated until it settles, with its spread.
    #[serde(flatten)]
    pub timing: Timing,
    /// Camera rays (pixels × samples) per second.
    pub rays_per_second: f64,
    pub metrics: Metrics,
}

/// What a study sweeps, as data: one table for the quick mode and one for the full study.
#[derive(Clone, Copy, Debug)]
pub struct Sweeps {
    /// Samples per pixel of the reference every point is judged against.
    pub reference_spp: u32,
    /// Samples per pixel of every point that does not sweep them (one of `spp`: that point is
    /// the noise floor of the others).
    pub base_spp: u32,
    pub spp: &'static [u32],
    /// Cube-map face sizes (each with the nearest and the bilinear filter), and the samples
    /// per texel of the faces.
    pub cube_sizes: &'static [u32],
    pub cube_spp: u32,
    /// Vertex-morph tessellation, degrees per edge seen from the camera (0: none).
    pub morph_degrees: &'static [f64],
    /// obvhs build presets, by name.
    pub bvh: &'static [&'static str],
    /// Wavelengths per sample on the spectral path.
    pub wavelengths: &'static [u32],
    /// f32 ray generation at 1−β = 10⁻ᵏ.
    pub one_minus_beta_exponents: &'static [f64],
    /// Image sizes of the thesis's time-against-resolution curve.
    pub resolutions: &'static [(u32, u32)],
    /// The cube map's face size in the two cost curves (the thesis's was 1024²), sampled at
    /// `cube_spp` per texel.
    pub cost_cube_size: u32,
    /// Latitude bands of the sphere of the time-against-vertices curve.
    pub sphere_segments: &'static [u32],
    /// The combinations whose error budget the report gives (`compare`'s grammar), with the
    /// headlight and the Doppler shift on.
    pub budget: &'static [&'static str],
}

/// `terrell study --quick`: about a minute on two cores.
pub const QUICK: Sweeps = Sweeps {
    reference_spp: 256,
    base_spp: 4,
    spp: &[1, 2, 4, 8],
    cube_sizes: &[64, 256],
    cube_spp: 1,
    morph_degrees: &[0.0, 8.0, 2.0],
    bvh: &["fastest", "medium", "sah"],
    wavelengths: &[8, 32],
    one_minus_beta_exponents: &[4.0, 8.0],
    resolutions: &[(160, 120), (320, 240)],
    cost_cube_size: 128,
    sphere_segments: &[32, 128],
    budget: &[
        "vertex-morph",
        "cubemap:64",
        "cubemap:256",
        "vertex-morph:untessellated:thesis+no-doppler+eq2.6",
        "cubemap:256:thesis+no-doppler+eq2.6",
    ],
};

/// `terrell study`.
pub const FULL: Sweeps = Sweeps {
    reference_spp: 1024,
    base_spp: 8,
    spp: &[1, 2, 4, 8, 16, 32],
    cube_sizes: &[128, 256, 512, 1024],
    cube_spp: 2,
    morph_degrees: &[0.0, 16.0, 8.0, 4.0, 2.0, 1.0],
    bvh: &["fastest", "fast", "medium", "slow", "sah"],
    wavelengths: &[8, 16, 24, 32, 48, 64],
    one_minus_beta_exponents: &[2.0, 4.0, 6.0, 8.0, 10.0],
    resolutions: &[(320, 240), (640, 480), (1024, 768)],
    cost_cube_size: 1024,
    sphere_segments: &[32, 128, 256, 512],
    budget: &[
        "vertex-morph",
        "cubemap:128",
        "cubemap:512",
        "cubemap:1024",
        "vertex-morph:untessellated:thesis+no-doppler+eq2.6",
        "cubemap:1024:thesis+no-doppler+eq2.6",
    ],
};

/// How thorough a study is: its sweeps and whether they are the quick ones.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    pub quick: bool,
    pub sweeps: Sweeps,
}

impl Plan {
    pub fn new(quick: bool) -> Self {
        let sweeps = if quick { QUICK } else { FULL };
        Plan { quick, sweeps }
    }
    fn reference_spp(&self) -> u32 {
        self.sweeps.reference_spp
    }
    fn base_spp(&self) -> u32 {
        self.sweeps.base_spp
    }
}

/// What a study wrote.
pub struct Report {
    pub points: Vec<Point>,
    pub effects: Vec<EffectCost>,
    pub report: PathBuf,
}

/// Renders with `technique` until the median wall time settles: the film and the timing.
fn timed(world: &World, shot: &Shot, technique: Technique) -> Result<(Film, Timing)> {
    timing::timed(|| technique.render(world, shot))
}

/// A reference and the display every comparison against it uses.
struct Reference {
    film: Film,
    srgb: Vec<u8>,
    display: crate::output::tonemap::Display,
}

impl Reference {
    fn new(world: &World, shot: &Shot, spp: u32) -> Result<Self> {
        let film = Technique::GROUND_TRUTH.render(world, &with_spp(shot, spp)?)?;
        let display = shot.settings().display.fixed_for(&film.color);
        let srgb = crate::output::to_srgb8(&film, &display);
        Ok(Reference {
            film,
            srgb,
            display,
        })
    }

    fn compare(&self, film: &Film) -> Metrics {
        let srgb = crate::output::to_srgb8(film, &self.display);
        metrics::compare(&self.film, &self.srgb, film, &srgb).0
    }
}

/// `shot` with `spp` samples per pixel.
fn with_spp(shot: &Shot, spp: u32) -> Result<Shot> {
    let mut s = shot.clone();
    s.set_spp(spp).map_err(study_error)?;
    Ok(s)
}

/// `shot` with `settings`.
fn with_settings(shot: &Shot, settings: RenderSettings) -> Result<Shot> {
    let mut s = shot.clone();
    s.set_settings(settings).map_err(study_error)?;
    Ok(s)
}

fn study_error(message: String) -> Error {
    Error::Option {
        option: "study",
        message,
    }
}

/// What a sweep works with: the world (the BVH sweep rebuilds it), the study's shot and the
/// same at the base samples, the reference, and the points measured so far.
pub struct Run<'a> {
    pub world: World,
    /// The study's own shot (the samples sweep sweeps its samples).
    pub shot: &'a Shot,
    /// The shot at the base samples, for every sweep that does not sweep them.
    pub base_shot: Shot,
    pub plan: Plan,
    /// Samples per pixel of `base_shot`.
    pub base: u32,
    pub progress: &'a dyn Fn(&str),
    pub points: Vec<Point>,
    reference: Reference,
    pixels: f64,
}

impl Run<'_> {
    /// A point of `sweep` at `setting` (`value` on its axis), timed; its camera rays per second
    /// at `spp` samples per pixel; not yet compared with any image.
    fn point(&self, sweep: &str, setting: String, value: f64, timing: Timing, spp: u32) -> Point {
        Point {
            sweep: sweep.into(),
            setting,
            value,
            timing,
            rays_per_second: self.pixels * spp as f64 / timing.seconds,
            metrics: Metrics::unmeasured(),
        }
    }

    /// `point` with the metrics of `film` against `reference` (the study's own by default),
    /// added to the points.
    fn judge(&mut self, mut point: Point, film: &Film, reference: Option<&Reference>) {
        point.metrics = reference.unwrap_or(&self.reference).compare(film);
        self.points.push(point);
    }

    /// Rebuilds the world's static BVH with `build`.
    fn rebuild(&mut self, build: Build) {
        let empty = crate::world::GeometryBuilder::default().build();
        let geometry = std::mem::replace(&mut self.world.geometry, empty);
        self.world.geometry = geometry.rebuilt(build);
    }
}

/// Runs the study on `shot` of `world` and writes it into `dir`; the study owns the world so
/// that its BVH sweep can rebuild the tree. `progress` hears each setting.
pub fn study(
    world: World,
    shot: &Shot,
    dir: &Path,
    plan: Plan,
    progress: &dyn Fn(&str),
) -> Result<Report> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file(dir, format!("cannot create the folder: {e}")))?;
    let cam = shot.camera();
    progress("reference");
    let reference = Reference::new(&world, shot, plan.reference_spp())?;
    let mut run = Run {
        base_shot: with_spp(shot, plan.base_spp())?,
        world,
        shot,
        plan,
        base: plan.base_spp(),
        progress,
        points: Vec::new(),
        reference,
        pixels: cam.width as f64 * cam.height as f64,
    };
    for sweep in sweeps::SWEEPS {
        (sweep.run)(&mut run)?;
    }
    let Run {
        world,
        base_shot: shot,
        points,
        reference,
        ..
    } = run;
    let effects = effects::effect_costs(&world, &shot, plan, progress)?;
    let budget = error_budget(&world, &shot, dir, plan, progress)?;
    let beside = Beside {
        reference_noise: metrics::predicted_noise(&reference.film),
        budget,
    };
    let report = report::write_outputs(&world, &shot, dir, plan, &points, &effects, &beside)?;
    Ok(Report {
        points,
        effects,
        report,
    })
}

/// What the report says beside the sweeps: the reference's own noise and the techniques'
/// error budget.
struct Beside {
    /// The relative RMS error the reference's variance layer predicts.
    reference_noise: f64,
    budget: compare::Report,
}

/// The error budget of [`Sweeps::budget`]'s combinations (`terrell compare` into
/// `dir/budget`), with the headlight and the Doppler shift on, at the base samples against the
/// study's reference samples.
fn error_budget(
    world: &World,
    shot: &Shot,
    dir: &Path,
    plan: Plan,
    progress: &dyn Fn(&str),
) -> Result<compare::Report> {
    let combinations = plan
        .sweeps
        .budget
        .iter()
        .map(|c| Combination::parse(c).map_err(study_error))
        .collect::<Result<Vec<_>>>()?;
    let mut lit = with_spp(shot, plan.base_spp())?;
    lit.set_effects(Effects {
        doppler: true,
        headlight: true,
        ..shot.effects()
    });
    compare::compare(
        world,
        &lit,
        &combinations,
        plan.reference_spp(),
        &dir.join("budget"),
        &|label| progress(&format!("budget: {label}")),
    )
}

/// A sphere of `segments` latitude bands (2·segments longitude) over a ground, seen like
/// `shot` (its size, samples and observer speed along the view).
fn vertex_scene(shot: &Shot, segments: u32) -> Result<Loaded> {
    let beta = shot.observer().beta();
    let text = format!(
        "[camera]\nposition = [0, 3, 12]\nlook_at = [0, 2, 0]\nwidth = {}\nheight = {}\n\
         [observer]\nbeta = {beta}\n[render]\nspp = {}\nsky_samples = 0\n\
         [sky.gradient]\nzenith = [0.2, 0.3, 0.8]\nhorizon = [0.8, 0.8, 0.9]\nground = [0.3, 0.3, 0.3]\n\
         [[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [2, 2, 2]\n\
         [[ground]]\nsize = 400\n\
         [[sphere]]\nradius = 2\nsegments = {segments}\ntransform = {{ position = [0, 2, 0] }}\n",
        shot.camera().width,
        shot.camera().height,
        shot.settings().spp,
    );
    Loaded::from_toml(&text, "<study vertex scene>", "vertices", Path::new("."))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reference is better sampled than every point it judges, in both modes.
    #[test]
    fn the_reference_outsamples_every_point() {
        for quick in [true, false] {
            let plan = Plan::new(quick);
            let swept = plan.sweeps.spp;
            assert!(swept.iter().all(|&s| s < plan.reference_spp()));
            assert!(plan.base_spp() < plan.reference_spp());
            // The points at the base samples have their noise floor among the spp points.
            assert!(swept.contains(&plan.base_spp()));
            for c in plan.sweeps.budget {
                Combination::parse(c).unwrap();
            }
        }
    }

    /// An added time inside the two timings' spreads is no measured cost; outside, it is a
    /// signed time with its uncertainty.
    #[test]
    fn an_added_time_within_the_spread_is_not_a_cost() {
        let t = |median: f64, min: f64, max: f64| Timing {
            seconds: median,
            seconds_min: min,
            seconds_max: max,
            runs: 3,
        };
        let noisy = EffectCost::new(
            "a".into(),
            t(0.100, 0.090, 0.120),
            Some(t(0.107, 0.100, 0.110)),
        );
        assert!((noisy.added_seconds.unwrap() + 0.007).abs() < 1e-12);
        assert!((noisy.added_noise_seconds - 0.020).abs() < 1e-12);
        assert_eq!(noisy.added_text(), "within noise (±0.020 s)");
        let real = EffectCost::new(
            "b".into(),
            t(0.200, 0.198, 0.202),
            Some(t(0.100, 0.099, 0.101)),
        );
        assert_eq!(real.added_text(), "+0.100 s (±0.003)");
        let first = EffectCost::new("c".into(), t(1.0, 1.0, 1.0), None);
        assert_eq!(
            (first.added_seconds, first.added_text().as_str()),
            (None, "(baseline)")
        );
    }
}
