//! `terrell study`: sweeps against a converged reference.

use crate::cli;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::time::Duration;
use terrell::{Error, Loaded, Overrides};

pub(crate) fn study(args: &cli::StudyArgs) -> Result<(), Error> {
    let (w, h) = if args.quick { (160, 90) } else { (480, 270) };
    let overrides = Overrides {
        width: Some(args.width.unwrap_or(w)),
        height: Some(args.height.unwrap_or(h)),
        speed: args.speed.speed(),
        ..Overrides::default()
    };
    let Loaded { world, shot, .. } = Loaded::open_with(&args.scene, &overrides)?;
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders/study").join(&world.name));
    let bar = ProgressBar::new_spinner().with_style(
        ProgressStyle::with_template("{spinner} study [{elapsed_precise}] {msg}")
            .expect("a valid template"),
    );
    bar.enable_steady_tick(Duration::from_millis(200));
    let plan = terrell::drivers::study::Plan::new(args.quick);
    let report = terrell::drivers::study::study(world, &shot, &dir, plan, &|what| {
        bar.set_message(what.to_owned())
    })?;
    bar.finish_and_clear();
    eprintln!(
        "{}: {} settings measured; {}",
        dir.display(),
        report.points.len(),
        report.report.display()
    );
    Ok(())
}
