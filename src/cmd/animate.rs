//! `terrell animate`: a journey's frames, resumably, with contact sheets and video.

use super::resolve_task;
use crate::cli;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use terrell::drivers::{animate as journey, still};
use terrell::{Error, Loaded, Overrides};

pub(crate) fn animate(args: &cli::AnimateArgs) -> Result<(), Error> {
    use journey::FrameOutcome;
    let overrides = Overrides {
        width: args.size.width,
        height: args.size.height,
        spp: args.size.spp,
        ..args.look.overrides()
    };
    let Loaded {
        world,
        shot,
        journey: path,
        ..
    } = Loaded::open_with(&args.scene, &overrides)?;
    let frames = path.as_ref().map_or(0, |j| j.frames);
    let range = args.frames.clone().unwrap_or(0..frames);
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders/journeys").join(&world.name));
    if let (true, Some(j)) = (args.status, &path) {
        let missing = journey::missing_frames(j, &dir, range.clone(), args.exr);
        println!(
            "{}: {} of {} frames ({range:?}) finished; missing: {}",
            dir.display(),
            range.len() - missing.len(),
            range.len(),
            if missing.is_empty() {
                "none".to_string()
            } else {
                journey::runs_text(&missing)
            }
        );
        return Ok(());
    }
    let task = args
        .task
        .map(|spec| resolve_task(spec, "--task"))
        .transpose()?;
    if let (Some(_), Some(_)) = (task, args.sheet) {
        return Err(Error::Option {
            option: "--sheet",
            message: "a task renders only its share of the frames: make the sheet with a run \
                      without --task once every task is done"
                .into(),
        });
    }
    let range = match task {
        Some(t) => {
            let share = t.share(range.clone());
            eprintln!(
                "task {}/{}: frames {share:?} of {range:?}",
                t.index, t.count
            );
            if share.is_empty() {
                eprintln!("(more tasks than frames: nothing to render)");
                return Ok(());
            }
            share
        }
        None => range,
    };
    // Checked before any frame is rendered.
    if let Some(n) = args.sheet.filter(|&n| n == 0 || n as usize > range.len()) {
        return Err(Error::Option {
            option: "--sheet",
            message: format!(
                "must be between 1 and the {} frames rendered ({range:?}), found {n}",
                range.len()
            ),
        });
    }
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(range.len() as u64).with_style(
            ProgressStyle::with_template(
                "{spinner} frames [{elapsed_precise}] {wide_bar} {pos}/{len} ETA {eta}",
            )
            .expect("a valid template"),
        )
    };
    // Frame k's observer, whose speed each frame's line and the sheet's captions show.
    let observer_at = |k: u32| {
        path.as_ref()
            .and_then(|j| j.shot(&shot, k).ok())
            .map(|s| s.observer())
    };
    let outcomes = journey::animate(
        &world,
        &shot,
        path.as_ref(),
        range.clone(),
        &journey::FrameFiles {
            dir: &dir,
            exr: args.exr,
            force: args.force,
        },
        &|k, outcome| {
            let speed = observer_at(k).map_or(String::new(), still::speed_label);
            let what = match outcome {
                FrameOutcome::Rendered(p) => format!("{}", p.display()),
                FrameOutcome::Skipped(p) => format!("{} (already there)", p.display()),
            };
            let line = format!("frame {k:4}  {speed}  {what}");
            match (args.quiet, bar.is_hidden()) {
                (true, _) => {}
                // Not a terminal: indicatif would drop the line.
                (false, true) => eprintln!("{line}"),
                (false, false) => bar.println(line),
            }
            bar.inc(1);
        },
    )?;
    bar.finish_and_clear();
    let rendered = outcomes
        .iter()
        .filter(|o| matches!(o, FrameOutcome::Rendered(_)))
        .count();
    eprintln!(
        "{}: {} frames rendered, {} already there",
        dir.display(),
        rendered,
        outcomes.len() - rendered
    );
    let suffix = path.as_ref().map_or(String::new(), journey::frame_suffix);
    if let Some(n) = args.sheet {
        eprintln!(
            "{}",
            journey::contact_sheet_of(&dir, range.clone(), n, &suffix, &|k| {
                let caption = observer_at(k).map_or(String::new(), still::speed_caption);
                format!("frame {k}  {caption}")
            })?
            .display()
        );
    }
    // Concurrent tasks would race to encode it: the video is a run without --task's job.
    if task.is_none() {
        eprintln!(
            "{}",
            journey::encode_video(&dir, &world.name, frames, &suffix)
        );
    }
    Ok(())
}
