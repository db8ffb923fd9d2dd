//! `terrell compare`: techniques against a converged reference, with error budgets.

use crate::cli;
use std::path::PathBuf;
use terrell::{Error, Loaded, Overrides};

pub(crate) fn compare(args: &cli::CompareArgs) -> Result<(), Error> {
    let overrides = Overrides {
        width: args.size.width,
        height: args.size.height,
        spp: args.size.spp,
        seed: args.seed,
        shading: args.shading,
        speed: args.speed.speed(),
        direction: args.direction.map(glam::DVec3::from),
        ..args.look.overrides()
    };
    let Loaded { world, shot, .. } = Loaded::open_with(&args.scene, &overrides)?;
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders/compare").join(&world.name));
    let reference_spp = args
        .reference_spp
        .unwrap_or(shot.settings().spp.saturating_mul(32));
    let report = terrell::drivers::compare::compare(
        &world,
        &shot,
        &args.techniques,
        reference_spp,
        &dir,
        &|label| eprintln!("rendering {label}"),
    )?;
    use terrell::drivers::metrics::Metrics;
    let width = report
        .entries
        .iter()
        .map(|e| e.label.len())
        .max()
        .unwrap_or(9);
    println!(
        "{:<width$} {:>8} {:>7} {}",
        "image",
        "time s",
        "spread",
        Metrics::table_header()
    );
    for e in &report.entries {
        // The median of the runs, and (max − min)/median over them.
        let t = &e.timing;
        let time = format!("{:>8.3} {:>6.0}%", t.seconds, 100.0 * t.spread());
        match e.metrics {
            None => println!("{:<width$} {time}", e.label),
            Some(m) => println!("{:<width$} {time} {}", e.label, m.table_row()),
        }
    }
    println!(
        "\nGPU cost per frame, counted by the thesis's shader counts (Table 5.1, GeForce 8), not measured:\n{:<width$} {:>10} {:>10} {:>10} {:>10} {:>7}",
        "image", "M instr", "M cycles", "vertices", "table KiB", "taps/px"
    );
    for e in &report.entries {
        if let Some(g) = e.gpu {
            println!(
                "{:<width$} {:>10.1} {:>10.1} {:>10} {:>10.1} {:>7}",
                e.label,
                g.instructions as f64 / 1e6,
                g.cycles as f64 / 1e6,
                g.vertices,
                g.table_bytes as f64 / 1024.0,
                g.taps_per_pixel
            );
        }
    }
    println!(
        "reference noise {:.5} (relative RMS from its variance): {}",
        report.reference_noise,
        if report.reference_converged {
            "converged (at most a quarter of the noise floor: every error inflated ≤ 3 %)"
        } else {
            "NOT converged (more than a quarter of the noise floor); raise --reference-spp"
        }
    );
    eprintln!(
        "{}: plate.png, budget.png, *.exr, metrics and budget as JSON and CSV",
        dir.display()
    );
    Ok(())
}
