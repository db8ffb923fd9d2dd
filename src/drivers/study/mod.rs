//! `terrell study`: what accuracy costs in time. Each setting of each sweep is rendered (wall
//! time: the median of repeats), compared with a high-quality reference of the same frame
//! (the metrics of `terrell compare`), and the trade-off is written out as CSV, plots with the
//! Pareto front, and a markdown report that names the cheapest setting reaching an error
//! target.
//!
//! Sweeps: samples per pixel; wavelengths per sample (the spectral path); cube-map face size
//! and filter; vertex-morph tessellation; BVH build quality (obvhs presets); f32 against f64
//! ray generation at extreme speeds; and the thesis's cost curve, time against resolution for
//! the three techniques. Then the cost of each effect on its own.

pub mod pareto;
pub mod plot;

use crate::drivers::metrics::{self, Metrics};
use crate::error::{Error, Result};
use crate::film::Film;
use crate::loader::Loaded;
use crate::relativity::Boost;
use crate::shot::{DopplerModel, Effects, HeadlightModel, RenderSettings, Shot, Visible};
use crate::techniques::{CubeMovers, EdgeLimit, Filter, MoverMorph, Technique};
use crate::world::World;
use pareto::{Candidate, cheapest_below, median, pareto_front};
use plot::{Series, plot};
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
    /// Median wall time of the render, s.
    pub seconds: f64,
    /// Camera rays (pixels × samples) per second.
    pub rays_per_second: f64,
    pub metrics: Metrics,
}

/// The cost of one effect.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EffectCost {
    pub effect: String,
    pub seconds: f64,
    /// Over the previous line (the effects are switched on one after the other).
    pub added_seconds: f64,
}

/// What a study sweeps, as data: one table for the quick mode and one for the full study.
#[derive(Clone, Copy, Debug)]
pub struct Sweeps {
    /// Timing repeats per point (their median is reported).
    pub repeats: u32,
    /// Samples per pixel of the reference every point is judged against.
    pub reference_spp: u32,
    /// Samples per pixel of every point that does not sweep them.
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
    /// Latitude bands of the sphere of the time-against-vertices curve.
    pub sphere_segments: &'static [u32],
}

/// `terrell study --quick`: about a minute on two cores.
pub const QUICK: Sweeps = Sweeps {
    repeats: 1,
    reference_spp: 16,
    base_spp: 2,
    spp: &[1, 2, 4],
    cube_sizes: &[64, 256],
    cube_spp: 1,
    morph_degrees: &[0.0, 8.0, 2.0],
    bvh: &["fastest", "medium"],
    wavelengths: &[8, 32],
    one_minus_beta_exponents: &[4.0, 8.0],
    resolutions: &[(160, 120), (320, 240)],
    sphere_segments: &[32, 128],
};

/// `terrell study`.
pub const FULL: Sweeps = Sweeps {
    repeats: 3,
    reference_spp: 128,
    base_spp: 8,
    spp: &[1, 2, 4, 8, 16, 32],
    cube_sizes: &[128, 256, 512, 1024],
    cube_spp: 2,
    morph_degrees: &[0.0, 16.0, 8.0, 4.0, 2.0, 1.0],
    bvh: &["fastest", "fast", "medium", "slow"],
    wavelengths: &[8, 16, 24, 32, 48, 64],
    one_minus_beta_exponents: &[2.0, 4.0, 6.0, 8.0, 10.0],
    resolutions: &[(320, 240), (640, 480), (1024, 768)],
    sphere_segments: &[32, 128, 256, 512],
};

/// How thorough a study is: its sweeps and whether they are the quick ones.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    pub quick: bool,
    pub sweeps: Sweeps,
    /// Timing repeats per point (their median is reported).
    pub repeats: u32,
}

impl Plan {
    pub fn new(quick: bool) -> Self {
        let sweeps = if quick { QUICK } else { FULL };
        Plan {
            quick,
            sweeps,
            repeats: sweeps.repeats,
        }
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

/// Renders with `technique` `repeats` times: the last film and the median time.
fn timed(world: &World, shot: &Shot, technique: Technique, repeats: u32) -> Result<(Film, f64)> {
    let mut times = Vec::new();
    let mut film = None;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        film = Some(technique.render(world, shot)?);
        times.push(start.elapsed().as_secs_f64());
    }
    Ok((film.expect("at least one render"), median(&times)))
}

/// A reference and the display every comparison against it uses.
struct Reference {
    film: Film,
    srgb: Vec<u8>,
    display: crate::output::tonemap::Display,
}

impl Reference {
    fn new(world: &World, shot: &Shot, spp: u32) -> Result<Self> {
        let film = Technique::GroundTruth.render(world, &with_spp(shot, spp)?)?;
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
               seconds: f64,
               spp: u32,
               reference: &Reference| {
        points.push(Point {
            sweep: sweep.into(),
            setting,
            value,
            seconds,
            rays_per_second: pixels * spp as f64 / seconds,
            metrics: reference.compare(film),
        });
    };
    // Samples per pixel.
    for &spp in plan.sweeps.spp {
        progress(&format!("spp {spp}"));
        let (film, t) = timed(
            &world,
            &with_spp(shot, spp)?,
            Technique::GroundTruth,
            plan.repeats,
        )?;
        add(
            &mut points,
            "spp",
            format!("{spp} spp"),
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
            let t = Technique::Cubemap {
                size,
                filter,
                spp: Some(plan.sweeps.cube_spp),
                movers: CubeMovers::default(),
            };
            progress(&t.label());
            let (film, secs) = timed(&world, shot, t, plan.repeats)?;
            add(
                &mut points,
                &format!("cubemap-{}", format!("{filter:?}").to_lowercase()),
                t.label(),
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
        let t = Technique::VertexMorph {
            max_edge: (deg > 0.0).then_some(EdgeLimit::Degrees(deg)),
            movers: MoverMorph::LightCone,
        };
        progress(&t.label());
        let (film, secs) = timed(&world, shot, t, plan.repeats)?;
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
    for (name, params) in bvh_presets(plan) {
        progress(&format!("bvh {name}"));
        let start = Instant::now();
        world = rebuilt(world, params);
        let build = start.elapsed().as_secs_f64();
        let (film, secs) = timed(&world, shot, Technique::GroundTruth, plan.repeats)?;
        add(
            &mut points,
            "bvh",
            format!("{name} (build {build:.3} s)"),
            build,
            &film,
            secs,
            base,
            &reference,
        );
    }
    // Back to the renderer's own build for the sweeps that follow.
    let world = rebuilt(world, obvhs::BvhBuildParams::slow_build());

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
            let (film, secs) = timed(
                &world,
                &wavelengths(n)?,
                Technique::GroundTruth,
                plan.repeats,
            )?;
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
        let (film, secs) = timed(&world, &f32_rays, Technique::GroundTruth, plan.repeats)?;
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
    for t in [
        Technique::GroundTruth,
        Technique::VertexMorph {
            max_edge: None,
            movers: MoverMorph::LightCone,
        },
        Technique::Cubemap {
            size: 512,
            filter: Filter::Bilinear,
            spp: None,
            movers: CubeMovers::default(),
        },
    ] {
        for &(w, h) in sizes {
            progress(&format!("{} at {w}×{h}", t.label()));
            let mut sized = shot.clone();
            sized.set_size(w, h).map_err(study_error)?;
            let (_, secs) = timed(&world, &sized, t, plan.repeats)?;
            points.push(Point {
                sweep: format!("resolution-{}", t.label()),
                setting: format!("{w}×{h}"),
                value: (w * h) as f64,
                seconds: secs,
                rays_per_second: (w * h * base) as f64 / secs,
                metrics: Metrics::unmeasured(),
            });
        }
    }

    // The thesis's other cost curve: time against the number of vertices, on a generated
    // scene (a tessellated sphere over a ground) at this study's size and speed.
    for &segments in plan.sweeps.sphere_segments {
        let field = vertex_scene(shot, segments)?;
        let vertices = (segments + 1) * (2 * segments + 1);
        for t in [
            Technique::GroundTruth,
            Technique::VertexMorph {
                max_edge: None,
                movers: MoverMorph::LightCone,
            },
            Technique::Cubemap {
                size: 512,
                filter: Filter::Bilinear,
                spp: None,
                movers: CubeMovers::default(),
            },
        ] {
            progress(&format!("{} with {vertices} vertices", t.label()));
            let (_, secs) = timed(&field.world, &field.shot, t, plan.repeats)?;
            points.push(Point {
                sweep: format!("vertices-{}", t.label()),
                setting: format!("{vertices} vertices"),
                value: vertices as f64,
                seconds: secs,
                rays_per_second: pixels * base as f64 / secs,
                metrics: Metrics::unmeasured(),
            });
        }
    }

    let effects = effect_costs(&world, shot, plan, progress)?;
    let report = write_outputs(&world, shot, dir, plan, &points, &effects)?;
    Ok(Report {
        points,
        effects,
        report,
    })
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

fn bvh_presets(plan: Plan) -> Vec<(&'static str, obvhs::BvhBuildParams)> {
    use obvhs::BvhBuildParams as P;
    let all = [
        ("fastest", P::fastest_build()),
        ("fast", P::fast_build()),
        ("medium", P::medium_build()),
        ("slow", P::slow_build()),
    ];
    all.into_iter()
        .filter(|(name, _)| plan.sweeps.bvh.contains(name))
        .collect()
}

/// `world` with its static BVH rebuilt with other obvhs parameters (the image is the same).
fn rebuilt(world: World, params: obvhs::BvhBuildParams) -> World {
    World {
        geometry: world.geometry.rebuilt(params),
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
        let (_, secs) = timed(world, &shot, Technique::GroundTruth, plan.repeats)?;
        let added = out.last().map_or(0.0, |l| secs - l.seconds);
        out.push(EffectCost {
            effect: name.into(),
            seconds: secs,
            added_seconds: added,
        });
    }
    let without = |part: fn(&mut Visible)| -> Result<f64> {
        let mut v = shot.visible();
        part(&mut v);
        let mut s = shot.clone();
        s.set_visible(v);
        Ok(timed(world, &s, Technique::GroundTruth, plan.repeats)?.1)
    };
    if !world.stars.is_empty() {
        progress("without the star sky");
        let without = without(|v| v.stars = false)?;
        let with = out.last().map_or(0.0, |l| l.seconds);
        out.push(EffectCost {
            effect: format!("star sky ({} stars)", world.stars.len()),
            seconds: with,
            added_seconds: with - without,
        });
    }
    if !world.movers.is_empty() {
        progress("without moving objects");
        let without = without(|v| v.movers = false)?;
        let with = out.last().map_or(0.0, |l| l.seconds);
        out.push(EffectCost {
            effect: format!("moving objects ({} world lines)", world.movers.len()),
            seconds: with,
            added_seconds: with - without,
        });
    }
    Ok(out)
}

/// Sweeps that measure time only (no image is compared).
fn timing_only(sweep: &str) -> bool {
    sweep.starts_with("resolution") || sweep.starts_with("vertices")
}

fn write_outputs(
    world: &World,
    shot: &Shot,
    dir: &Path,
    plan: Plan,
    points: &[Point],
    effects: &[EffectCost],
) -> Result<PathBuf> {
    let write = |name: &str, text: String| crate::output::write_text(&dir.join(name), &text);
    let mut csv = format!(
        "sweep,setting,value,seconds,rays_per_second,{}\n",
        Metrics::csv_header()
    );
    for p in points {
        let _ = writeln!(
            csv,
            "{},{},{},{:.6},{:.0},{}",
            p.sweep,
            p.setting.replace(',', ";"),
            p.value,
            p.seconds,
            p.rays_per_second,
            Metrics::csv_fields(Some(&p.metrics)),
        );
    }
    write("study.csv", csv)?;
    let mut ecsv = String::from("effect,seconds,added_seconds\n");
    for e in effects {
        let _ = writeln!(ecsv, "{},{:.6},{:.6}", e.effect, e.seconds, e.added_seconds);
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
        .filter(|p| !timing_only(&p.sweep) && p.sweep != "camera-f32" && p.sweep != "wavelengths")
        .map(|p| Candidate {
            label: p.setting.clone(),
            seconds: p.seconds,
            error: p.metrics.flip,
        })
        .collect();
    let front = pareto_front(&candidates);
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
        .map(|s| series_of(s, &|p| p.seconds, &|p| p.metrics.flip))
        .collect();
    plot(
        &dir.join("flip_vs_time"),
        &format!("{}: FLIP against render time", world.name),
        ("seconds (log)", "FLIP (mean)"),
        &comparable,
        &front,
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
            log,
        )?;
    }
    let resolution: Vec<Series> = sweeps
        .iter()
        .filter(|s| s.starts_with("resolution"))
        .map(|s| series_of(s, &|p| p.value, &|p| p.seconds))
        .collect();
    plot(
        &dir.join("time_vs_resolution"),
        &format!("{}: time per frame against resolution", world.name),
        ("pixels", "seconds"),
        &resolution,
        &[],
        false,
    )?;
    let vertices: Vec<Series> = sweeps
        .iter()
        .filter(|s| s.starts_with("vertices"))
        .map(|s| series_of(s, &|p| p.value, &|p| p.seconds))
        .collect();
    plot(
        &dir.join("time_vs_vertices"),
        "time per frame against vertices (generated sphere scene)",
        ("vertices (log)", "seconds"),
        &vertices,
        &[],
        true,
    )?;

    let json = serde_json::json!({ "points": points, "effects": effects });
    write(
        "study.json",
        serde_json::to_string_pretty(&json).unwrap_or_default(),
    )?;

    // The report.
    let mut md = format!(
        "# Study: {}\n\n{} × {}, reference: the ground truth at {} samples per pixel; points at \
         {} unless swept; times are medians of {} run(s) on this machine ({} threads).{}\n\n",
        world.name,
        shot.camera().width,
        shot.camera().height,
        plan.reference_spp(),
        plan.base_spp(),
        plan.repeats,
        rayon::current_num_threads(),
        if plan.quick { " Quick mode." } else { "" }
    );
    md += "![](flip_vs_time.png)\n\n";
    for (target_name, target, metric) in [
        ("FLIP < 0.05", 0.05, 0usize),
        ("ΔE2000 p95 < 1", 1.0, 1usize),
    ] {
        let c: Vec<Candidate> = points
            .iter()
            .filter(|p| {
                !timing_only(&p.sweep) && p.sweep != "camera-f32" && p.sweep != "wavelengths"
            })
            .map(|p| Candidate {
                label: p.setting.clone(),
                seconds: p.seconds,
                error: if metric == 0 {
                    p.metrics.flip
                } else {
                    p.metrics.de2000_p95
                },
            })
            .collect();
        md += &match cheapest_below(&c, target) {
            Some(best) => format!(
                "- Cheapest setting with **{target_name}**: {} ({:.3} s, {} = {:.4}).\n",
                best.label,
                best.seconds,
                if metric == 0 { "FLIP" } else { "ΔE2000 p95" },
                best.error
            ),
            None => format!("- No setting reached {target_name}.\n"),
        };
    }
    md += "\nPareto front (FLIP against time):\n\n| setting | seconds | FLIP |\n|---|---|---|\n";
    for c in &front {
        let _ = writeln!(md, "| {} | {:.3} | {:.4} |", c.label, c.seconds, c.error);
    }
    for s in &sweeps {
        let _ = write!(md, "\n## {s}\n\n");
        if !timing_only(s) {
            let _ = writeln!(md, "![]({s}_flip.png)\n");
        }
        md += "| setting | seconds | Mrays/s | FLIP | PSNR dB | SSIM | ΔE2000 mean | ΔE2000 p95 | object mismatch | edge px |\n|---|---|---|---|---|---|---|---|---|---|\n";
        for p in points.iter().filter(|p| &p.sweep == s) {
            let m = &p.metrics;
            let _ = writeln!(
                md,
                "| {} | {:.3} | {:.2} | {:.4} | {:.2} | {:.3} | {:.3} | {:.3} | {:.4} | {:.3} |",
                p.setting,
                p.seconds,
                p.rays_per_second / 1e6,
                m.flip,
                m.psnr_db,
                m.ssim,
                m.de2000_mean,
                m.de2000_p95,
                m.object_mismatch,
                m.edge_displacement_px
            );
        }
    }
    md += "\n![](time_vs_resolution.png)\n\n![](time_vs_vertices.png)\n\n## Cost of each effect\n\n| effect | seconds | added |\n|---|---|---|\n";
    for e in effects {
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:+.3} |",
            e.effect, e.seconds, e.added_seconds
        );
    }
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
            assert!(plan.repeats >= 1 && (quick || plan.repeats >= 3));
        }
    }
}
