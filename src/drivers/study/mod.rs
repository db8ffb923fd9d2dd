//! `terrell study`: what accuracy costs in time. Each setting of each sweep is rendered (wall
//! time: the median of runs repeated until it settles, with their spread), compared with a
//! converged reference of the same frame (the metrics of `terrell compare`) beside the noise
//! floor (the ground truth at the same samples), and the trade-off is written out as CSV, plots
//! with the Pareto front, the error budget of the techniques, and a markdown report that names
//! the cheapest setting reaching an error target.
//!
//! Sweeps: samples per pixel; wavelengths per sample (the spectral path); cube-map face size
//! and filter; vertex-morph tessellation; BVH build quality (obvhs presets); f32 against f64
//! ray generation at extreme speeds; and the thesis's cost curve, time against resolution for
//! the three techniques. Then the cost of each effect on its own.

use super::pareto::{Candidate, cheapest_below, pareto_front};
use super::plot::{Level, Series, plot};
use crate::accel::Build;
use crate::drivers::compare;
use crate::drivers::metrics::{self, Metrics};
use crate::drivers::timing::{self, Timing};
use crate::error::{Error, Result};
use crate::film::Film;
use crate::loader::Loaded;
use crate::relativity::Boost;
use crate::shot::{DopplerModel, Effects, HeadlightModel, RenderSettings, Shot, Visible};
use crate::techniques::{Combination, CubeMovers, EdgeLimit, Filter, MoverMorph, Technique};
use crate::techniques::{CurveSettings, KINDS, cubemap, vertex_morph};
use crate::world::World;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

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

/// The cost of one effect.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EffectCost {
    pub effect: String,
    #[serde(flatten)]
    pub timing: Timing,
    /// Over the previous line (the effects are switched on one after the other), or over the
    /// render without this part; `None` for the first line, the baseline.
    pub added_seconds: Option<f64>,
    /// What the two timings' spreads allow the difference to be off by: half the sum of their
    /// ranges (max − min). An `added_seconds` smaller than this is not a measured cost.
    pub added_noise_seconds: f64,
}

impl EffectCost {
    fn new(effect: String, with: Timing, without: Option<Timing>) -> Self {
        let range = |t: &Timing| t.seconds_max - t.seconds_min;
        EffectCost {
            effect,
            timing: with,
            added_seconds: without.map(|w| with.seconds - w.seconds),
            added_noise_seconds: without.map_or(0.0, |w| 0.5 * (range(&with) + range(&w))),
        }
    }

    /// The added time as the report states it: a signed time, or "within noise".
    pub fn added_text(&self) -> String {
        match self.added_seconds {
            None => "(baseline)".into(),
            Some(a) if a.abs() <= self.added_noise_seconds => {
                format!("within noise (±{:.3} s)", self.added_noise_seconds)
            }
            Some(a) => format!("{a:+.3} s (±{:.3})", self.added_noise_seconds),
        }
    }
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

/// The techniques of the thesis's cost curves, each as the registry runs it there.
fn cost_curve_techniques(plan: &Plan) -> Vec<Technique> {
    let settings = CurveSettings {
        cube_size: plan.sweeps.cost_cube_size,
        cube_spp: plan.sweeps.cube_spp,
    };
    KINDS
        .iter()
        .filter_map(|k| k.cost_curve.map(|curve| curve(&settings)))
        .collect()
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
    let mut world = world;
    let cam = shot.camera();
    let pixels = cam.width as f64 * cam.height as f64;
    let base = plan.base_spp();
    progress("reference");
    let reference = Reference::new(&world, shot, plan.reference_spp())?;
    let mut points = Vec::new();
    let add = |points: &mut Vec<Point>,
               sweep: &str,
               setting: String,
               value: f64,
               film: &Film,
               timing: Timing,
               spp: u32,
               reference: &Reference| {
        points.push(Point {
            sweep: sweep.into(),
            setting,
            value,
            timing,
            rays_per_second: pixels * spp as f64 / timing.seconds,
            metrics: reference.compare(film),
        });
    };
    // Samples per pixel.
    for &spp in plan.sweeps.spp {
        progress(&format!("spp {spp}"));
        let (film, t) = timed(&world, &with_spp(shot, spp)?, Technique::GROUND_TRUTH)?;
        add(
            &mut points,
            "spp",
            format!("ground truth, {spp} spp"),
            spp as f64,
            &film,
            t,
            spp,
            &reference,
        );
    }
    let shot = &with_spp(shot, base)?;

    // Cube-map face size and filter.
    for filter in [Filter::Nearest, Filter::Bilinear] {
        for &size in plan.sweeps.cube_sizes {
            // Two samples per texel: a cube's faces hold 6N² texels, far more than the image's
            // pixels, so they are sampled less than the image.
            let t = Technique::Cubemap(cubemap::Params {
                size,
                filter,
                spp: Some(plan.sweeps.cube_spp),
                movers: CubeMovers::default(),
            });
            progress(&t.label());
            let (film, secs) = timed(&world, shot, t)?;
            add(
                &mut points,
                &format!("cubemap-{}", format!("{filter:?}").to_lowercase()),
                format!("{}, {} spp per texel", t.label(), plan.sweeps.cube_spp),
                size as f64,
                &film,
                secs,
                base,
                &reference,
            );
        }
    }

    // Vertex-morph tessellation (degrees per edge seen from the camera; 0 = none).
    for &deg in plan.sweeps.morph_degrees {
        let t = Technique::VertexMorph(vertex_morph::Params {
            max_edge: (deg > 0.0).then_some(EdgeLimit::Degrees(deg)),
            movers: MoverMorph::LightCone,
        });
        progress(&t.label());
        let (film, secs) = timed(&world, shot, t)?;
        add(
            &mut points,
            "vertex-morph",
            t.label(),
            deg,
            &film,
            secs,
            base,
            &reference,
        );
    }

    // BVH build quality: build time plus render time (the image is the same).
    let mut last = None;
    for (name, params) in bvh_presets(plan) {
        last = Some(params);
        progress(&format!("bvh {name}"));
        let start = Instant::now();
        world = rebuilt(world, params);
        let build = start.elapsed().as_secs_f64();
        let (film, secs) = timed(&world, shot, Technique::GROUND_TRUTH)?;
        add(
            &mut points,
            "bvh",
            format!("ground truth, BVH {name} (build {build:.3} s)"),
            build,
            &film,
            secs,
            base,
            &reference,
        );
    }
    // Back to the renderer's own build for the sweeps that follow, unless the sweep ended
    // with it (it does: `sah` is last), so that a large mesh is not built once more for nothing.
    let world = match last {
        Some(Build::Ploc(_)) => rebuilt(world, Build::Sah),
        _ => world,
    };

    // Wavelengths per sample, on the spectral path (headlight and Doppler on), against a
    // 64-wavelength reference; only for a moving observer.
    if !shot.observer().is_identity() {
        let mut spectral = shot.clone();
        spectral.set_effects(Effects {
            doppler: true,
            headlight: true,
            headlight_model: HeadlightModel::Radiance,
            doppler_model: DopplerModel::Spectral,
            ..shot.effects()
        });
        let wavelengths = |n| {
            with_settings(
                &spectral,
                RenderSettings {
                    wavelengths: n,
                    ..*spectral.settings()
                },
            )
        };
        progress("spectral reference");
        let spectral_ref = Reference::new(&world, &wavelengths(64)?, plan.reference_spp())?;
        for &n in plan.sweeps.wavelengths {
            progress(&format!("{n} wavelengths"));
            let (film, secs) = timed(&world, &wavelengths(n)?, Technique::GROUND_TRUTH)?;
            add(
                &mut points,
                "wavelengths",
                format!("{n} wavelengths"),
                n as f64,
                &film,
                secs,
                base,
                &spectral_ref,
            );
        }
    }

    // f32 against f64 ray generation, at 1−β = 10⁻ᵏ along the scene's direction of motion
    // (or the view): the f32 image against the f64 one.
    let observer = shot.observer();
    let axis = if observer.is_identity() {
        -shot.camera().observer_from_camera.z_axis
    } else {
        observer.axis()
    };
    for &k in plan.sweeps.one_minus_beta_exponents {
        let boost = Boost::from_one_minus_beta(axis, 10f64.powf(-k)).unwrap_or(observer);
        let mut fast = shot.clone();
        fast.set_observer(boost);
        progress(&format!("f32 camera at 1-beta = 1e-{k}"));
        let exact = Reference::new(&world, &fast, base)?;
        let f32_rays = with_settings(
            &fast,
            RenderSettings {
                camera_f32: true,
                ..*fast.settings()
            },
        )?;
        let (film, secs) = timed(&world, &f32_rays, Technique::GROUND_TRUTH)?;
        add(
            &mut points,
            "camera-f32",
            format!("f32 rays at 1-beta = 1e-{k}"),
            k,
            &film,
            secs,
            base,
            &exact,
        );
    }

    // The thesis's cost curve: time against resolution for the three techniques.
    let sizes = plan.sweeps.resolutions;
    for t in cost_curve_techniques(&plan) {
        for &(w, h) in sizes {
            progress(&format!("{} at {w}×{h}", t.label()));
            let mut sized = shot.clone();
            sized.set_size(w, h).map_err(study_error)?;
            let (_, secs) = timed(&world, &sized, t)?;
            points.push(Point {
                sweep: format!("resolution-{}", t.label()),
                setting: format!("{w}×{h}"),
                value: (w * h) as f64,
                timing: secs,
                rays_per_second: (w * h * base) as f64 / secs.seconds,
                metrics: Metrics::unmeasured(),
            });
        }
    }

    // The thesis's other cost curve: time against the number of vertices, on a generated
    // scene (a tessellated sphere over a ground) at this study's size and speed.
    for &segments in plan.sweeps.sphere_segments {
        let field = vertex_scene(shot, segments)?;
        let vertices = (segments + 1) * (2 * segments + 1);
        for t in cost_curve_techniques(&plan) {
            progress(&format!("{} with {vertices} vertices", t.label()));
            let (_, secs) = timed(&field.world, &field.shot, t)?;
            points.push(Point {
                sweep: format!("vertices-{}", t.label()),
                setting: format!("{vertices} vertices"),
                value: vertices as f64,
                timing: secs,
                rays_per_second: pixels * base as f64 / secs.seconds,
                metrics: Metrics::unmeasured(),
            });
        }
    }

    let effects = effect_costs(&world, shot, plan, progress)?;
    let budget = error_budget(&world, shot, dir, plan, progress)?;
    let judged = Judged {
        reference_noise: metrics::predicted_noise(&reference.film),
        budget,
    };
    let report = write_outputs(&world, shot, dir, plan, &points, &effects, &judged)?;
    Ok(Report {
        points,
        effects,
        report,
    })
}

/// What the report says beside the sweeps: the reference's own noise and the techniques'
/// error budget.
struct Judged {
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

/// A CSV field: quoted, with quotes doubled.
fn csv_field(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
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

fn bvh_presets(plan: Plan) -> Vec<(&'static str, Build)> {
    use obvhs::BvhBuildParams as P;
    let all = [
        ("fastest", Build::Ploc(P::fastest_build())),
        ("fast", Build::Ploc(P::fast_build())),
        ("medium", Build::Ploc(P::medium_build())),
        ("slow", Build::Ploc(P::slow_build())),
        ("sah", Build::Sah),
    ];
    all.into_iter()
        .filter(|(name, _)| plan.sweeps.bvh.contains(name))
        .collect()
}

/// `world` with its static BVH built another way (the image is the same).
fn rebuilt(world: World, build: Build) -> World {
    World {
        geometry: world.geometry.rebuilt(build),
        ..world
    }
}

/// One change to a shot (switching an effect on).
type Step = Box<dyn Fn(&mut Shot) -> std::result::Result<(), String>>;

/// The time each effect adds, switched on one after the other at the base sample count.
fn effect_costs(
    world: &World,
    shot: &Shot,
    plan: Plan,
    progress: &dyn Fn(&str),
) -> Result<Vec<EffectCost>> {
    let mut shot = with_spp(shot, plan.base_spp())?;
    let observer = shot.observer();
    let moving = if observer.is_identity() {
        Boost::from_beta(-shot.camera().observer_from_camera.z_axis, 0.9).unwrap_or(observer)
    } else {
        observer
    };
    let effects = |s: &mut Shot, change: fn(&mut Effects)| {
        let mut e = s.effects();
        change(&mut e);
        s.set_effects(e);
        Ok::<(), String>(())
    };
    let mut steps: Vec<(&str, Step)> = vec![
        (
            "classical (observer at rest)",
            Box::new(move |s: &mut Shot| {
                s.set_observer(Boost::IDENTITY);
                effects(s, |e| {
                    e.headlight = false;
                    e.doppler = false;
                })
            }),
        ),
        (
            "+ aberration",
            Box::new(move |s: &mut Shot| {
                s.set_observer(moving);
                Ok(())
            }),
        ),
        (
            "+ headlight (D⁴)",
            Box::new(move |s: &mut Shot| effects(s, |e| e.headlight = true)),
        ),
        (
            "+ Doppler (spectral, D⁵)",
            Box::new(move |s: &mut Shot| effects(s, |e| e.doppler = true)),
        ),
    ];
    if !world.stars.is_empty() {
        steps.insert(
            1,
            (
                "stars (all of them, at rest)",
                Box::new(|_: &mut Shot| Ok(())),
            ),
        );
    }
    let mut out: Vec<EffectCost> = Vec::new();
    for (name, step) in steps {
        progress(name);
        step(&mut shot).map_err(study_error)?;
        let (_, t) = timed(world, &shot, Technique::GROUND_TRUTH)?;
        out.push(EffectCost::new(
            name.into(),
            t,
            out.last().map(|l| l.timing),
        ));
    }
    // Parts of the scene, each timed against the render without it.
    let all = out.last().map(|l| l.timing);
    let without = |part: fn(&mut Visible)| -> Result<Timing> {
        let mut v = shot.visible();
        part(&mut v);
        let mut s = shot.clone();
        s.set_visible(v);
        Ok(timed(world, &s, Technique::GROUND_TRUTH)?.1)
    };
    if let (false, Some(all)) = (world.stars.is_empty(), all) {
        progress("without the star sky");
        let t = without(|v| v.stars = false)?;
        let name = format!("star sky ({} stars)", world.stars.len());
        out.push(EffectCost::new(name, all, Some(t)));
    }
    if let (false, Some(all)) = (world.movers.is_empty(), all) {
        progress("without moving objects");
        let t = without(|v| v.movers = false)?;
        let name = format!("moving objects ({} world lines)", world.movers.len());
        out.push(EffectCost::new(name, all, Some(t)));
    }
    Ok(out)
}

/// Sweeps that measure time only (no image is compared).
fn timing_only(sweep: &str) -> bool {
    sweep.starts_with("resolution") || sweep.starts_with("vertices")
}

/// Sweeps whose settings trade accuracy for time against the one reference: not the BVH
/// presets (the same image), nor f32 rays and wavelengths (each against its own reference).
fn accuracy_sweep(sweep: &str) -> bool {
    !timing_only(sweep) && !matches!(sweep, "camera-f32" | "wavelengths" | "bvh")
}

/// The noise floor of the points at the base samples: the ground truth at those samples.
fn noise_floor(points: &[Point], plan: Plan) -> Option<&Point> {
    points
        .iter()
        .find(|p| p.sweep == "spp" && p.value == plan.base_spp() as f64)
}

/// The report's error-budget section: the table of `compare`'s budget and its plot.
fn budget_section(report: &compare::Report) -> String {
    let mut md = format!(
        "\n## Error budget of the techniques\n\nWith the headlight and the Doppler shift on: \
         each part of each combination alone on otherwise exact parts (relative mean absolute \
         error of the linear image; `exact` where the part is the exact one), against the \
         ground truth at {} spp (reference {} spp). Made by `terrell compare` in `budget/`.\n\n\
         ![](budget/budget.png)\n\n",
        report.spp, report.reference_spp
    );
    md += &compare::budget::markdown(&report.budgets);
    md
}

fn write_outputs(
    world: &World,
    shot: &Shot,
    dir: &Path,
    plan: Plan,
    points: &[Point],
    effects: &[EffectCost],
    judged: &Judged,
) -> Result<PathBuf> {
    let write = |name: &str, text: String| crate::output::write_text(&dir.join(name), &text);
    let mut csv = format!(
        "sweep,setting,value,seconds,seconds_min,seconds_max,runs,rays_per_second,{}\n",
        Metrics::csv_header()
    );
    for p in points {
        let t = &p.timing;
        let _ = writeln!(
            csv,
            "{},{},{},{:.6},{:.6},{:.6},{},{:.0},{}",
            p.sweep,
            csv_field(&p.setting),
            p.value,
            t.seconds,
            t.seconds_min,
            t.seconds_max,
            t.runs,
            p.rays_per_second,
            Metrics::csv_fields(Some(&p.metrics)),
        );
    }
    write("study.csv", csv)?;
    let mut ecsv = String::from(
        "effect,seconds,seconds_min,seconds_max,runs,added_seconds,added_noise_seconds\n",
    );
    for e in effects {
        let t = &e.timing;
        let _ = writeln!(
            ecsv,
            "{},{:.6},{:.6},{:.6},{},{},{:.6}",
            csv_field(&e.effect),
            t.seconds,
            t.seconds_min,
            t.seconds_max,
            t.runs,
            e.added_seconds.map_or(String::new(), |a| format!("{a:.6}")),
            e.added_noise_seconds
        );
    }
    write("effects.csv", ecsv)?;

    // Plots: error against time with the Pareto front of the image sweeps, error against
    // each sweep's parameter, and time against resolution.
    // Sweep names in order of first appearance.
    let sweeps: Vec<String> = points.iter().fold(Vec::new(), |mut seen, p| {
        if !seen.contains(&p.sweep) {
            seen.push(p.sweep.clone());
        }
        seen
    });
    let image_sweeps: Vec<&String> = sweeps.iter().filter(|s| !timing_only(s)).collect();
    let candidates: Vec<Candidate> = points
        .iter()
        .filter(|p| accuracy_sweep(&p.sweep))
        .map(|p| Candidate {
            label: p.setting.clone(),
            seconds: p.timing.seconds,
            error: p.metrics.flip,
        })
        .collect();
    let front = pareto_front(&candidates);
    // The noise floor: the ground truth at the base samples.
    let floor_level = noise_floor(points, plan).map(|p| Level {
        name: format!("noise floor (ground truth, {} spp)", plan.base_spp()),
        y: p.metrics.flip,
    });
    let series_of = |sweep: &str, x: &dyn Fn(&Point) -> f64, y: &dyn Fn(&Point) -> f64| Series {
        name: sweep.to_owned(),
        points: points
            .iter()
            .filter(|p| p.sweep == sweep)
            .map(|p| (x(p), y(p)))
            .collect(),
    };
    let comparable: Vec<Series> = image_sweeps
        .iter()
        .filter(|s| s.as_str() != "camera-f32" && s.as_str() != "wavelengths")
        .map(|s| series_of(s, &|p| p.timing.seconds, &|p| p.metrics.flip))
        .collect();
    plot(
        &dir.join("flip_vs_time"),
        &format!("{}: FLIP against render time", world.name),
        ("seconds (log)", "FLIP (mean)"),
        &comparable,
        &front,
        floor_level.as_ref(),
        true,
    )?;
    for s in &image_sweeps {
        let x_name = match s.as_str() {
            "spp" => "samples per pixel",
            "wavelengths" => "wavelengths per sample",
            "vertex-morph" => "max edge, degrees (0 = none)",
            "bvh" => "build seconds",
            "camera-f32" => "k in 1-beta = 10^-k",
            _ => "face size",
        };
        let log = matches!(s.as_str(), "spp" | "wavelengths") || s.starts_with("cubemap");
        plot(
            &dir.join(format!("{s}_flip")),
            &format!("{}: {s}", world.name),
            (x_name, "FLIP (mean)"),
            &[series_of(s, &|p| p.value.max(1e-3), &|p| p.metrics.flip)],
            &[],
            floor_level.as_ref().filter(|_| accuracy_sweep(s)),
            log,
        )?;
    }
    let resolution: Vec<Series> = sweeps
        .iter()
        .filter(|s| s.starts_with("resolution"))
        .map(|s| series_of(s, &|p| p.value, &|p| p.timing.seconds))
        .collect();
    plot(
        &dir.join("time_vs_resolution"),
        &format!("{}: time per frame against resolution", world.name),
        ("pixels", "seconds"),
        &resolution,
        &[],
        None,
        false,
    )?;
    let vertices: Vec<Series> = sweeps
        .iter()
        .filter(|s| s.starts_with("vertices"))
        .map(|s| series_of(s, &|p| p.value, &|p| p.timing.seconds))
        .collect();
    plot(
        &dir.join("time_vs_vertices"),
        "time per frame against vertices (generated sphere scene)",
        ("vertices (log)", "seconds"),
        &vertices,
        &[],
        None,
        true,
    )?;

    let json = serde_json::json!({ "points": points, "effects": effects });
    write(
        "study.json",
        serde_json::to_string_pretty(&json).unwrap_or_default(),
    )?;

    // The report.
    let floor = noise_floor(points, plan).map(|p| p.metrics);
    let mut md = format!(
        "# Study: {}\n\n{} × {}. Reference: the ground truth at {} samples per pixel; every \
         point at {} samples per pixel unless it sweeps them. Times: medians of runs repeated \
         until the median settles (3 to 9 runs; the tables give the spread), on this machine \
         ({} threads).{}\n\n",
        world.name,
        shot.camera().width,
        shot.camera().height,
        plan.reference_spp(),
        plan.base_spp(),
        rayon::current_num_threads(),
        if plan.quick { " Quick mode." } else { "" }
    );
    if let Some(f) = floor {
        let converged = judged.reference_noise <= 0.25 * f.linear_rel_rms;
        let _ = write!(
            md,
            "**Noise floor**: the ground truth at {} spp scores FLIP {:.4} and a linear relative \
             MAE of {:.4} against the reference: an approximation measured at these samples \
             cannot show less, and one near it is limited by noise, not by its approximation. \
             The reference's own noise (relative RMS, from its variance layer) is {:.5}, {} a \
             quarter of the floor's ({:.5}){}.\n\n",
            plan.base_spp(),
            f.flip,
            f.linear_rel_mae,
            judged.reference_noise,
            if converged { "below" } else { "above" },
            0.25 * f.linear_rel_rms,
            if converged {
                ": it inflates the floor by at most 3 %"
            } else {
                ": not converged, so small errors are overstated"
            }
        );
    }
    md += "![](flip_vs_time.png)\n\n";
    let accuracy: Vec<&Point> = points.iter().filter(|p| accuracy_sweep(&p.sweep)).collect();
    for (target_name, target, metric) in [
        ("FLIP < 0.05", 0.05, 0usize),
        ("linear relative MAE < 0.05", 0.05, 1),
        ("ΔE2000 p95 < 1", 1.0, 2),
    ] {
        let value = |m: &Metrics| match metric {
            0 => m.flip,
            1 => m.linear_rel_mae,
            _ => m.de2000_p95,
        };
        let c: Vec<Candidate> = accuracy
            .iter()
            .map(|p| Candidate {
                label: p.setting.clone(),
                seconds: p.timing.seconds,
                error: value(&p.metrics),
            })
            .collect();
        md += &match cheapest_below(&c, target) {
            Some(best) => format!(
                "- Cheapest setting with **{target_name}**: {} ({:.3} s; {:.4}).\n",
                best.label, best.seconds, best.error
            ),
            None => format!("- No setting reached {target_name}.\n"),
        };
    }
    md += "\n(BVH presets change the time, not the image; f32 rays and wavelengths are judged \
           against their own references: see their tables.)\n\n\
           Pareto front (FLIP against time):\n\n| setting | seconds | FLIP |\n|---|---|---|\n";
    for c in &front {
        let _ = writeln!(md, "| {} | {:.3} | {:.4} |", c.label, c.seconds, c.error);
    }
    let header = |md: &mut String| {
        let names: Vec<&str> = metrics::COLUMNS.iter().map(|c| c.heading).collect();
        let _ = writeln!(
            md,
            "| setting | seconds | spread | Mrays/s | {} |\n|---|---|---|---|{}",
            names.join(" | "),
            "---|".repeat(names.len())
        );
    };
    for s in &sweeps {
        let _ = write!(md, "\n## {s}\n\n");
        if !timing_only(s) {
            let _ = writeln!(md, "![]({s}_flip.png)\n");
        }
        header(&mut md);
        for p in points.iter().filter(|p| &p.sweep == s) {
            let values: Vec<String> = metrics::COLUMNS
                .iter()
                .map(|c| format!("{:.*}", c.decimals, (c.get)(&p.metrics)))
                .collect();
            let _ = writeln!(
                md,
                "| {} | {:.3} | {:.0} % | {:.2} | {} |",
                p.setting,
                p.timing.seconds,
                100.0 * p.timing.spread(),
                p.rays_per_second / 1e6,
                values.join(" | ")
            );
        }
    }
    md += "\n![](time_vs_resolution.png)\n\n![](time_vs_vertices.png)\n\n## Cost of each effect\n\n\
           Each line switches one more effect on; the parts of the scene are timed against the \
           render without them. A difference within the spread of the two timings is not a \
           measured cost.\n\n| effect | seconds | spread | added |\n|---|---|---|---|\n";
    for e in effects {
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:.0} % | {} |",
            e.effect,
            e.timing.seconds,
            100.0 * e.timing.spread(),
            e.added_text()
        );
    }
    md += &budget_section(&judged.budget);
    write("report.md", md)?;
    Ok(dir.join("report.md"))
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
