//! The study's sweeps, as data: one [`Sweep`] row per kind, in the order they run. A sweep
//! renders its settings into [`Run::points`]; how its points are judged, plotted and reported
//! follows from its row.

use super::{Reference, Run, study_error, timed, with_settings, with_spp};
use crate::accel::Build;
use crate::error::Result;
use crate::relativity::Boost;
use crate::shot::{DopplerModel, Effects, HeadlightModel, RenderSettings};
use crate::techniques::{CubeMovers, CurveSettings, EdgeLimit, Filter, KINDS, MoverMorph};
use crate::techniques::{Technique, cubemap, vertex_morph};
use std::time::Instant;

/// How a sweep's points are judged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Judged {
    /// Against the study's one reference: its settings trade accuracy for time, and they
    /// compete on the Pareto front.
    Accuracy,
    /// The same image at every setting (only the time changes): on the error-against-time plot,
    /// off the front.
    SameImage,
    /// Each setting against a reference of its own (another speed, another wavelength count).
    OwnReference,
    /// Time only, no image compared: the thesis's cost curves.
    TimeOnly,
}

/// One kind of sweep.
pub struct Sweep {
    /// The name its points carry (a sweep of several series names them `NAME-…`).
    pub name: &'static str,
    /// The axis of its error plot: the swept parameter, in words and unit.
    pub axis: &'static str,
    /// Whether that axis is logarithmic.
    pub log_axis: bool,
    pub judged: Judged,
    /// Renders every setting into `run.points`.
    pub run: fn(&mut Run) -> Result<()>,
}

/// Every sweep, in the order a study runs them.
pub const SWEEPS: &[Sweep] = &[
    Sweep {
        name: "spp",
        axis: "samples per pixel",
        log_axis: true,
        judged: Judged::Accuracy,
        run: samples,
    },
    Sweep {
        name: "cubemap",
        axis: "face size",
        log_axis: true,
        judged: Judged::Accuracy,
        run: cube_sizes,
    },
    Sweep {
        name: "vertex-morph",
        axis: "max edge, degrees (0 = none)",
        log_axis: false,
        judged: Judged::Accuracy,
        run: tessellation,
    },
    Sweep {
        name: "bvh",
        axis: "build seconds",
        log_axis: false,
        judged: Judged::SameImage,
        run: bvh,
    },
    Sweep {
        name: "wavelengths",
        axis: "wavelengths per sample",
        log_axis: true,
        judged: Judged::OwnReference,
        run: wavelengths,
    },
    Sweep {
        name: "camera-f32",
        axis: "k in 1-beta = 10^-k",
        log_axis: false,
        judged: Judged::OwnReference,
        run: camera_f32,
    },
    Sweep {
        name: "resolution",
        axis: "pixels",
        log_axis: false,
        judged: Judged::TimeOnly,
        run: resolution,
    },
    Sweep {
        name: "vertices",
        axis: "vertices",
        log_axis: true,
        judged: Judged::TimeOnly,
        run: vertices,
    },
];

/// The row of the sweep a point's `sweep` name belongs to.
pub fn of(point_sweep: &str) -> &'static Sweep {
    SWEEPS
        .iter()
        .filter(|s| point_sweep == s.name || point_sweep.starts_with(&format!("{}-", s.name)))
        .max_by_key(|s| s.name.len())
        .unwrap_or(&SWEEPS[0])
}

/// Samples per pixel, on the study's own shot.
fn samples(run: &mut Run) -> Result<()> {
    for &spp in run.plan.sweeps.spp {
        (run.progress)(&format!("spp {spp}"));
        let (film, t) = timed(
            &run.world,
            &with_spp(run.shot, spp)?,
            Technique::GROUND_TRUTH,
        )?;
        let point = run.point(
            "spp",
            format!("ground truth, {spp} spp"),
            spp as f64,
            t,
            spp,
        );
        run.judge(point, &film, None);
    }
    Ok(())
}

/// Cube-map face size, nearest and bilinear.
fn cube_sizes(run: &mut Run) -> Result<()> {
    let cube_spp = run.plan.sweeps.cube_spp;
    for filter in [Filter::Nearest, Filter::Bilinear] {
        for &size in run.plan.sweeps.cube_sizes {
            // Few samples per texel: a cube's faces hold 6N² texels, far more than the image's
            // pixels, so they are sampled less than the image.
            let t = Technique::Cubemap(cubemap::Params {
                size,
                filter,
                spp: Some(cube_spp),
                movers: CubeMovers::default(),
            });
            (run.progress)(&t.label());
            let (film, secs) = timed(&run.world, &run.base_shot, t)?;
            let name = format!("cubemap-{}", format!("{filter:?}").to_lowercase());
            let setting = format!("{}, {cube_spp} spp per texel", t.label());
            let point = run.point(&name, setting, size as f64, secs, run.base);
            run.judge(point, &film, None);
        }
    }
    Ok(())
}

/// Vertex-morph tessellation (degrees per edge seen from the camera; 0 = none).
fn tessellation(run: &mut Run) -> Result<()> {
    for &deg in run.plan.sweeps.morph_degrees {
        let t = Technique::VertexMorph(vertex_morph::Params {
            max_edge: (deg > 0.0).then_some(EdgeLimit::Degrees(deg)),
            movers: MoverMorph::LightCone,
        });
        (run.progress)(&t.label());
        let (film, secs) = timed(&run.world, &run.base_shot, t)?;
        let point = run.point("vertex-morph", t.label(), deg, secs, run.base);
        run.judge(point, &film, None);
    }
    Ok(())
}

/// BVH build quality: build time plus render time (the image is the same).
fn bvh(run: &mut Run) -> Result<()> {
    let mut last = None;
    for (name, params) in bvh_presets(run.plan.sweeps.bvh) {
        last = Some(params);
        (run.progress)(&format!("bvh {name}"));
        let start = Instant::now();
        run.rebuild(params);
        let build = start.elapsed().as_secs_f64();
        let (film, secs) = timed(&run.world, &run.base_shot, Technique::GROUND_TRUTH)?;
        let setting = format!("ground truth, BVH {name} (build {build:.3} s)");
        let point = run.point("bvh", setting, build, secs, run.base);
        run.judge(point, &film, None);
    }
    // Back to the renderer's own build for the sweeps that follow, unless the sweep ended
    // with it (it does: `sah` is last), so that a large mesh is not built once more for nothing.
    if let Some(Build::Ploc(_)) = last {
        run.rebuild(Build::Sah);
    }
    Ok(())
}

/// Wavelengths per sample, on the spectral path (headlight and Doppler on), against a
/// 64-wavelength reference; only for a moving observer.
fn wavelengths(run: &mut Run) -> Result<()> {
    let shot = &run.base_shot;
    if shot.observer().is_identity() {
        return Ok(());
    }
    let mut spectral = shot.clone();
    spectral.set_effects(Effects {
        doppler: true,
        headlight: true,
        headlight_model: HeadlightModel::Radiance,
        doppler_model: DopplerModel::Spectral,
        ..shot.effects()
    });
    let with = |n| {
        let settings = RenderSettings {
            wavelengths: n,
            ..*spectral.settings()
        };
        with_settings(&spectral, settings)
    };
    (run.progress)("spectral reference");
    let reference = Reference::new(&run.world, &with(64)?, run.plan.reference_spp())?;
    for &n in run.plan.sweeps.wavelengths {
        (run.progress)(&format!("{n} wavelengths"));
        let (film, secs) = timed(&run.world, &with(n)?, Technique::GROUND_TRUTH)?;
        let point = run.point(
            "wavelengths",
            format!("{n} wavelengths"),
            n as f64,
            secs,
            run.base,
        );
        run.judge(point, &film, Some(&reference));
    }
    Ok(())
}

/// f32 against f64 ray generation, at 1−β = 10⁻ᵏ along the scene's direction of motion (or
/// the view): the f32 image against the f64 one.
fn camera_f32(run: &mut Run) -> Result<()> {
    let shot = run.base_shot.clone();
    let observer = shot.observer();
    let axis = if observer.is_identity() {
        -shot.camera().observer_from_camera.z_axis
    } else {
        observer.axis()
    };
    for &k in run.plan.sweeps.one_minus_beta_exponents {
        let boost = Boost::from_one_minus_beta(axis, 10f64.powf(-k)).unwrap_or(observer);
        let mut fast = shot.clone();
        fast.set_observer(boost);
        (run.progress)(&format!("f32 camera at 1-beta = 1e-{k}"));
        let exact = Reference::new(&run.world, &fast, run.base)?;
        let settings = RenderSettings {
            camera_f32: true,
            ..*fast.settings()
        };
        let f32_rays = with_settings(&fast, settings)?;
        let (film, secs) = timed(&run.world, &f32_rays, Technique::GROUND_TRUTH)?;
        let setting = format!("f32 rays at 1-beta = 1e-{k}");
        let point = run.point("camera-f32", setting, k, secs, run.base);
        run.judge(point, &film, Some(&exact));
    }
    Ok(())
}

/// The techniques of the thesis's cost curves, each as the registry runs it there.
fn cost_curve_techniques(run: &Run) -> Vec<Technique> {
    let settings = CurveSettings {
        cube_size: run.plan.sweeps.cost_cube_size,
        cube_spp: run.plan.sweeps.cube_spp,
    };
    KINDS
        .iter()
        .filter_map(|k| k.cost_curve.map(|curve| curve(&settings)))
        .collect()
}

/// The thesis's cost curve: time against resolution for each technique.
fn resolution(run: &mut Run) -> Result<()> {
    for t in cost_curve_techniques(run) {
        for &(w, h) in run.plan.sweeps.resolutions {
            (run.progress)(&format!("{} at {w}×{h}", t.label()));
            let mut sized = run.base_shot.clone();
            sized.set_size(w, h).map_err(study_error)?;
            let (_, secs) = timed(&run.world, &sized, t)?;
            let mut point = run.point(
                &format!("resolution-{}", t.label()),
                format!("{w}×{h}"),
                (w * h) as f64,
                secs,
                run.base,
            );
            point.rays_per_second = (w * h * run.base) as f64 / secs.seconds;
            run.points.push(point);
        }
    }
    Ok(())
}

/// The thesis's other cost curve: time against the number of vertices, on a generated scene
/// (a tessellated sphere over a ground) at this study's size and speed.
fn vertices(run: &mut Run) -> Result<()> {
    for &segments in run.plan.sweeps.sphere_segments {
        let field = super::vertex_scene(&run.base_shot, segments)?;
        let vertices = (segments + 1) * (2 * segments + 1);
        for t in cost_curve_techniques(run) {
            (run.progress)(&format!("{} with {vertices} vertices", t.label()));
            let (_, secs) = timed(&field.world, &field.shot, t)?;
            let point = run.point(
                &format!("vertices-{}", t.label()),
                format!("{vertices} vertices"),
                vertices as f64,
                secs,
                run.base,
            );
            run.points.push(point);
        }
    }
    Ok(())
}

/// The obvhs presets named in `names`, in the order of their build quality.
fn bvh_presets(names: &[&str]) -> Vec<(&'static str, Build)> {
    use obvhs::BvhBuildParams as P;
    let all = [
        ("fastest", Build::Ploc(P::fastest_build())),
        ("fast", Build::Ploc(P::fast_build())),
        ("medium", Build::Ploc(P::medium_build())),
        ("slow", Build::Ploc(P::slow_build())),
        ("sah", Build::Sah),
    ];
    all.into_iter()
        .filter(|(name, _)| names.contains(name))
        .collect()
}
