//! The study written out: CSV, JSON, plots (error against time with the Pareto front, error
//! against each sweep's parameter, the cost curves) and the markdown report.

use super::sweeps::{self, Judged};
use super::{Beside, EffectCost, Plan, Point};
use crate::drivers::compare;
use crate::drivers::metrics::{self, Metrics};
use crate::drivers::pareto::{Candidate, cheapest_below, pareto_front};
use crate::drivers::plot::{Level, Series, plot};
use crate::error::Result;
use crate::shot::Shot;
use crate::world::World;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A CSV field: quoted, with quotes doubled.
fn csv_field(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

/// Sweeps that measure time only (no image is compared).
fn timing_only(sweep: &str) -> bool {
    sweeps::of(sweep).judged == Judged::TimeOnly
}

/// Sweeps whose settings trade accuracy for time against the one reference: not the BVH
/// presets (the same image), nor f32 rays and wavelengths (each against its own reference).
fn accuracy_sweep(sweep: &str) -> bool {
    sweeps::of(sweep).judged == Judged::Accuracy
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

pub(super) fn write_outputs(
    world: &World,
    shot: &Shot,
    dir: &Path,
    plan: Plan,
    points: &[Point],
    effects: &[EffectCost],
    beside: &Beside,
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
        .filter(|s| sweeps::of(s).judged != Judged::OwnReference)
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
        let sweep = sweeps::of(s);
        let log = sweep.log_axis;
        plot(
            &dir.join(format!("{s}_flip")),
            &format!("{}: {s}", world.name),
            (sweep.axis, "FLIP (mean)"),
            &[series_of(s, &|p| p.value.max(1e-3), &|p| p.metrics.flip)],
            &[],
            floor_level.as_ref().filter(|_| accuracy_sweep(s)),
            log,
        )?;
    }
    let resolution: Vec<Series> = sweeps
        .iter()
        .filter(|s| sweeps::of(s).name == "resolution")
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
        .filter(|s| sweeps::of(s).name == "vertices")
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
        let converged = beside.reference_noise <= 0.25 * f.linear_rel_rms;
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
            beside.reference_noise,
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
    md += &budget_section(&beside.budget);
    write("report.md", md)?;
    Ok(dir.join("report.md"))
}
