//! `terrell compare`: each combination of a technique's parts (geometry × colour model ×
//! brightness law, [`Combination`]) against a converged reference, with the error of each part
//! alone beside the noise floor.
//!
//! - The **reference** is the ground truth with the exact colour and brightness, rendered at
//!   `reference_spp` samples per pixel. Its own noise (the relative RMS its variance layer
//!   predicts) is reported, and the reference counts as converged when that noise is at most a
//!   quarter of the noise floor: every error is measured against the reference, its noise adds
//!   in quadrature, and so inflates the smallest error (the floor) by at most 3 % and every
//!   larger one by less.
//! - Every combination is rendered at the shot's samples per pixel, and so is the ground truth
//!   once more: its error against the reference is the **noise floor**, the error a technique
//!   would show if it were exact.
//! - The **error budget** renders each part alone on otherwise exact parts.
//! - Errors are measured on the linear HDR images (relative mean absolute error, the budget's
//!   metric, and relative RMS), and perceptually (FLIP and the other display metrics) on
//!   display images with one exposure fixed from the reference.
//!
//! Outputs: `LABEL.png` and `LABEL.exr` (linear, with the scene's parameters) per image,
//! `errors.exr` (float FLIP and linear error maps per combination), `plate.png`,
//! `metrics.json`/`.csv`, `budget.json`/`.csv` and `budget.png`.

pub mod budget;
pub mod plate;

use super::metrics::{self, Metrics, predicted_noise};
use super::timing::{self, Timing};
use crate::error::{Error, Result};
use crate::output;
use crate::render::Film;
use crate::shot::Shot;
use crate::techniques::cost::{GpuCost, gpu_cost};
use crate::techniques::{BrightnessLaw, ColourModel, Combination, Technique};
use crate::world::World;
use budget::Budget;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One rendered image's result.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Entry {
    pub label: String,
    #[serde(flatten)]
    pub combination: Combination,
    pub spp: u32,
    /// Wall time of the render, s (a cube's faces and a morph's BVH included): the median of
    /// runs repeated until it settles, with their spread (the reference: one run).
    #[serde(flatten)]
    pub timing: Timing,
    /// Against the reference (`None` for the reference itself).
    pub metrics: Option<Metrics>,
    /// What it would cost on a GPU by the thesis's shader counts (counted, not measured;
    /// `None` for the ground truth): [`crate::techniques::cost`].
    pub gpu: Option<GpuCost>,
}

/// What a comparison measured and wrote.
#[derive(Debug, serde::Serialize)]
pub struct Report {
    pub reference_spp: u32,
    pub spp: u32,
    /// The reference's own noise: the relative RMS error its variance layer predicts.
    pub reference_noise: f64,
    /// Whether the reference's noise is at most a quarter of the noise floor.
    pub reference_converged: bool,
    /// The reference, the noise floor (ground truth at `spp`), then each combination.
    pub entries: Vec<Entry>,
    pub budgets: Vec<Budget>,
    #[serde(skip)]
    pub plate: PathBuf,
    #[serde(skip)]
    pub dir: PathBuf,
}

/// The exact parts for `shot`: the spectral shift if it asks for a shift, the radiance law if
/// it asks for a headlight.
fn exact(shot: &Shot) -> (ColourModel, BrightnessLaw) {
    let e = shot.effects();
    (
        if e.doppler {
            ColourModel::Spectral
        } else {
            ColourModel::NoDoppler
        },
        if e.headlight {
            BrightnessLaw::RadianceLaw
        } else {
            BrightnessLaw::NoHeadlight
        },
    )
}

fn combination(technique: Technique, (c, b): (ColourModel, BrightnessLaw)) -> Combination {
    Combination {
        technique,
        colour: Some(c),
        brightness: Some(b),
    }
}

/// Renders and compares `combinations` of `shot` of `world` (see the module's comment) into
/// `dir`. Every combination is checked before anything renders. `progress` hears each label
/// as its render starts.
pub fn compare(
    world: &World,
    shot: &Shot,
    combinations: &[Combination],
    reference_spp: u32,
    dir: &Path,
    progress: &dyn Fn(&str),
) -> Result<Report> {
    let exact_models = exact(shot);
    let reference = combination(Technique::GROUND_TRUTH, exact_models);
    // Each combination with its parts alone; the same render is made once.
    let mut wanted: Vec<Combination> = vec![reference];
    let mut parts = Vec::new();
    for c in combinations {
        let (colour, brightness) = c.models(shot);
        let full = combination(c.technique, (colour, brightness));
        let geometry = (c.technique != Technique::GROUND_TRUTH)
            .then(|| combination(c.technique, exact_models));
        // The cube map's spectral model shifts the looked-up RGB (its faces hold no spectra):
        // on exact geometry that is `spectral-of-rgb`, whose residual on lit surfaces is then
        // its colour part.
        let colour = c.technique.colour_on_exact_geometry(colour);
        let colour_alone = (colour != exact_models.0)
            .then(|| combination(Technique::GROUND_TRUTH, (colour, exact_models.1)));
        let brightness_alone = (brightness != exact_models.1)
            .then(|| combination(Technique::GROUND_TRUTH, (exact_models.0, brightness)));
        let movers_alone = c
            .technique
            .movers_alone(world)
            .map(|t| combination(t, exact_models));
        for x in [
            Some(full),
            geometry,
            colour_alone,
            brightness_alone,
            movers_alone,
        ]
        .into_iter()
        .flatten()
        {
            if !wanted.contains(&x) {
                wanted.push(x);
            }
        }
        parts.push((full, geometry, colour_alone, brightness_alone, movers_alone));
    }
    for c in &wanted {
        c.check(world, shot).map_err(|message| Error::Option {
            option: "--technique",
            message,
        })?;
    }
    let with_spp = |spp: u32| -> Result<Shot> {
        let mut s = shot.clone();
        s.set_spp(spp).map_err(|message| Error::Option {
            option: "--reference-spp",
            message,
        })?;
        Ok(s)
    };
    let reference_shot = with_spp(reference_spp)?;
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file(dir, format!("cannot create the folder: {e}")))?;

    // Renders: the reference at its sample count, then everything at the shot's.
    let mut films: Vec<(Combination, u32, Film, Timing)> = Vec::new();
    for (k, c) in wanted.iter().enumerate() {
        let s = if k == 0 { &reference_shot } else { shot };
        let label = c.label(s);
        progress(&format!("{label} at {} spp", s.settings().spp));
        let (film, timing) = if k == 0 {
            // The reference is not a timing anyone compares: one run.
            let start = Instant::now();
            let film = c.render(world, s)?;
            (film, Timing::of(&[start.elapsed().as_secs_f64()]))
        } else {
            timing::timed(|| c.render(world, s))?
        };
        films.push((*c, s.settings().spp, film, timing));
    }
    // The noise floor: the reference's combination at the shot's samples.
    let spp = shot.settings().spp;
    progress(&format!(
        "{} at {spp} spp (noise floor)",
        reference.label(shot)
    ));
    let (floor, floor_timing) = timing::timed(|| reference.render(world, shot))?;
    films.insert(1, (reference, spp, floor, floor_timing));

    let reference_film = &films[0].2;
    let display = shot.settings().display.fixed_for(&reference_film.color);
    let reference_srgb = output::to_srgb8(reference_film, &display);
    let (w, h) = (reference_film.width, reference_film.height);
    let meta = super::metadata(world, shot);
    let mut entries = Vec::new();
    let mut tiles = Vec::new();
    let mut maps: Vec<(String, Vec<f32>)> = Vec::new();
    let k_shrink = w.div_ceil(480).max(1);
    for (k, (c, n, film, timing)) in films.iter().enumerate() {
        let s = if k == 0 { &reference_shot } else { shot };
        let label = if k == 1 {
            format!("{}+{n}spp", c.label(s))
        } else {
            c.label(s)
        };
        let srgb = output::to_srgb8(film, &display);
        output::write_rgb8(&dir.join(format!("{label}.png")), &srgb, w, h)?;
        // The scene's parameters, with this image's own combination and sample count.
        let mut m: Vec<(String, String)> = meta
            .iter()
            .filter(|(key, _)| key != "spp")
            .cloned()
            .collect();
        m.push(("spp".into(), n.to_string()));
        m.push(("compare.combination".into(), label.clone()));
        output::exr::write_exr(film, &m, &dir.join(format!("{label}.exr")))?;
        let metrics = (k > 0).then(|| {
            let (metrics, error_maps) =
                metrics::compare(reference_film, &reference_srgb, film, &srgb);
            maps.push((format!("{label}.flip"), error_maps.flip.clone()));
            maps.push((format!("{label}.hdr_flip"), error_maps.hdr_flip));
            maps.push((format!("{label}.linear"), error_maps.linear));
            tiles.push(plate::Tile {
                label: label.clone(),
                image: plate::shrink(&srgb, w, h, k_shrink),
                flip: Some(plate::shrink_values(&error_maps.flip, w, h, k_shrink)),
            });
            metrics
        });
        if k == 0 {
            tiles.push(plate::Tile {
                label: format!("reference+{n}spp"),
                image: plate::shrink(&srgb, w, h, k_shrink),
                flip: None,
            });
        }
        entries.push(Entry {
            label,
            combination: *c,
            spp: *n,
            timing: *timing,
            metrics,
            gpu: gpu_cost(c, world, s),
        });
    }
    let error_of = |c: &Option<Combination>| -> Option<f64> {
        let c = (*c)?;
        films
            .iter()
            .zip(&entries)
            .skip(2)
            .find(|((x, ..), _)| *x == c)
            .and_then(|(_, e)| e.metrics.map(|m| m.linear_rel_mae))
    };
    let noise_floor = entries[1].metrics.map_or(0.0, |m| m.linear_rel_mae);
    // The reference's predicted noise is an RMS: against the floor's RMS.
    let floor_rms = entries[1].metrics.map_or(0.0, |m| m.linear_rel_rms);
    let budgets: Vec<Budget> = parts
        .iter()
        .map(|(full, geometry, colour, brightness, movers)| Budget {
            combination: full.label(shot),
            noise_floor,
            geometry: error_of(geometry),
            colour: error_of(colour),
            brightness: error_of(brightness),
            movers: error_of(movers),
            movers_none: full.technique.movers_none(world),
            all: error_of(&Some(*full)).unwrap_or(noise_floor),
        })
        .collect();
    let reference_noise = predicted_noise(reference_film);
    let report = Report {
        reference_spp,
        spp,
        reference_noise,
        reference_converged: reference_noise <= 0.25 * floor_rms,
        entries,
        budgets,
        plate: dir.join("plate.png"),
        dir: dir.to_path_buf(),
    };
    let (pw, ph, pixels) = plate::plate(&tiles, w / k_shrink, h / k_shrink);
    output::write_rgb8(&report.plate, &pixels, pw, ph)?;
    write_maps(&dir.join("errors.exr"), &maps, w, h, &meta)?;
    write_json(&dir.join("metrics.json"), &report)?;
    write_json(&dir.join("budget.json"), &report.budgets)?;
    output::write_text(&dir.join("metrics.csv"), &csv_text(&report.entries))?;
    output::write_text(&dir.join("budget.csv"), &budget::csv(&report.budgets))?;
    budget::plot(
        &dir.join("budget.png"),
        &format!(
            "{}: error of each part alone (reference {reference_spp} spp, parts at {spp} spp)",
            world.name
        ),
        &report.budgets,
    )?;
    Ok(report)
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Error::file(path, e.to_string()))?;
    output::write_text(path, &text)
}

/// Float error maps, one channel each, in one EXR.
fn write_maps(
    path: &Path,
    maps: &[(String, Vec<f32>)],
    w: u32,
    h: u32,
    meta: &[(String, String)],
) -> Result<()> {
    use exr::prelude::*;
    if maps.is_empty() {
        return Ok(());
    }
    let channels: Vec<AnyChannel<FlatSamples>> = maps
        .iter()
        .map(|(name, v)| AnyChannel::new(name.as_str(), FlatSamples::F32(v.clone())))
        .collect();
    let mut attributes = LayerAttributes::named("errors");
    for (k, v) in meta {
        if let (Some(k), Some(v)) = (
            Text::new_or_none(format!("terrell.{k}")),
            Text::new_or_none(v),
        ) {
            attributes.other.insert(k, AttributeValue::Text(v));
        }
    }
    let layer = Layer::new(
        (w as usize, h as usize),
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    output::write_atomically(path, |tmp| {
        Image::from_layer(layer)
            .write()
            .to_file(tmp)
            .map_err(|e| e.to_string())?;
        output::exr::sort_file_header(tmp)
    })
}

fn csv_text(entries: &[Entry]) -> String {
    let mut s = format!(
        "label,spp,seconds,seconds_min,seconds_max,runs,{},gpu_instructions,gpu_cycles,\
         gpu_vertices,gpu_table_bytes,gpu_taps_per_pixel\n",
        Metrics::csv_header()
    );
    for e in entries {
        let m = Metrics::csv_fields(e.metrics.as_ref());
        let t = &e.timing;
        let gpu = e.gpu.map_or(",,,,".to_string(), |g| {
            format!(
                "{},{},{},{},{}",
                g.instructions, g.cycles, g.vertices, g.table_bytes, g.taps_per_pixel
            )
        });
        s += &format!(
            "{},{},{:.4},{:.4},{:.4},{},{m},{gpu}\n",
            e.label, e.spp, t.seconds, t.seconds_min, t.seconds_max, t.runs
        );
    }
    s
}
