//! The `terrell` binary: parse the command line, call the library, report errors in one line.

mod cli;

use clap::Parser;
use cli::{Cli, Command, RenderArgs};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};
use terrell::{Error, Overrides, Scene, output};

fn main() -> ExitCode {
    let cli = Cli::parse();
    // No subcommand: render the built-in default scene (`cargo run --release`).
    let command = cli.command.unwrap_or_else(|| {
        Command::Render(Box::new(RenderArgs {
            scene: "default".into(),
            ..RenderArgs::default()
        }))
    });
    let result = match command {
        Command::Render(args) => render(&args),
        Command::Gallery(args) => gallery(&args),
        Command::Compare(args) => compare(&args),
        Command::Study(args) => study(&args),
        Command::Animate(args) => animate(&args),
        Command::Scenes => {
            for (name, _) in terrell::scene::builtin::SCENES {
                println!("{name}");
            }
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn overrides(args: &RenderArgs) -> Overrides {
    let speed = args.speed.speed();
    Overrides {
        width: args.size.width,
        height: args.size.height,
        spp: args.size.spp,
        seed: args.seed,
        fov_deg: args.fov,
        speed,
        direction: args.direction.map(glam::DVec3::from),
        aberration: args.no_aberration.then_some(false),
        time: args.time,
        shading: args.shading,
        max_bounces: args.max_bounces,
        ..args.look.overrides()
    }
}

fn render(args: &RenderArgs) -> Result<(), Error> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        if t == 0 {
            return Err(Error::Option {
                option: "--threads",
                message: "must be at least 1".into(),
            });
        }
        pool = pool.num_threads(t);
    }
    let pool = pool.build().map_err(|e| Error::Option {
        option: "--threads",
        message: e.to_string(),
    })?;
    pool.install(|| {
        let start = Instant::now();
        let mut scene = Scene::open(&args.scene)?;
        overrides(args).apply(&mut scene)?;
        for w in &scene.warnings {
            eprintln!("warning: {w}");
        }
        let loaded = start.elapsed();
        let bar = progress_bar(args.quiet);
        let show = |done: usize, total: usize| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            if bar.is_hidden() && !args.quiet && bar.elapsed() > Duration::from_secs(1) {
                bar.set_draw_target(ProgressDrawTarget::stderr());
            }
        };
        let stem = args
            .output
            .clone()
            .unwrap_or_else(|| PathBuf::from("renders").join(&scene.name));
        let (film, samples, note) = if args.progressive.wanted() {
            progressive(&scene, &args.progressive, &stem, &|d, t| show(d as usize, t as usize))?
        } else {
            let film = terrell::render(&scene, &show)?;
            let n = film.width as u64 * film.height as u64 * scene.settings.spp as u64;
            (film, n, String::new())
        };
        bar.finish_and_clear();
        let rendered = start.elapsed() - loaded;
        let (png, exr) = output_paths(&stem);
        output::write_png(&film, &scene.settings.display, &png)?;
        let mut metadata = scene.metadata();
        metadata.push(("samples_taken".into(), samples.to_string()));
        output::write_exr(&film, &metadata, &exr)?;
        let rays = samples as f64;
        eprintln!(
            "{} and {}: {}×{}, {} spp{note}, β = {:.6}, {} triangles{}; scene {:.2} s, render {:.2} s ({:.2} M camera rays/s)",
            png.display(),
            exr.display(),
            film.width,
            film.height,
            scene.settings.spp,
            scene.observer.beta(),
            scene.triangle_count(),
            match scene.movers.len() {
                0 => String::new(),
                n => format!(" ({n} moving world lines)"),
            },
            loaded.as_secs_f64(),
            rendered.as_secs_f64(),
            rays / rendered.as_secs_f64() / 1e6
        );
        Ok(())
    })
}

/// A progressive render of `scene`: resumed from its checkpoint if there is one, checkpointed
/// as it goes, stopped by the time limit or the error target. Returns the film, the samples
/// taken by this run, and a note for the summary line.
fn progressive(
    scene: &Scene,
    args: &cli::ProgressiveArgs,
    stem: &std::path::Path,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<(terrell::Film, u64, String), Error> {
    use terrell::output::checkpoint;
    use terrell::render::progressive::{self, Accumulation, Ended, Schedule};
    let bad = |option, message: String| Error::Option { option, message };
    if args.pass_spp == 0 {
        return Err(bad("--pass-spp", "must be at least 1".into()));
    }
    if let Some(e) = args.adaptive
        && !(e > 0.0 && e.is_finite())
    {
        return Err(bad(
            "--adaptive",
            format!("must be a positive fraction, found {e}"),
        ));
    }
    let time_limit = match args.time_limit {
        Some(t) if !(t >= 0.0 && t.is_finite()) => {
            return Err(bad(
                "--time-limit",
                format!("must be a number of seconds, found {t}"),
            ));
        }
        t => t.map(Duration::from_secs_f64),
    };
    if !(args.checkpoint_every >= 0.0 && args.checkpoint_every.is_finite()) {
        return Err(bad(
            "--checkpoint-every",
            "must be a number of seconds".into(),
        ));
    }
    let path = args.checkpoint.as_ref().map(|p| match p {
        Some(p) => p.clone(),
        None => {
            let mut s = stem.as_os_str().to_owned();
            s.push(".checkpoint.exr");
            PathBuf::from(s)
        }
    });
    // Everything that fixes the samples' values, but not how many are wanted.
    let fingerprint: String = scene
        .metadata()
        .iter()
        .filter(|(k, _)| k != "spp")
        .map(|(k, v)| format!("{k}={v};"))
        .collect();
    let (w, h) = (scene.camera.width, scene.camera.height);
    let mut acc = match &path {
        Some(p) if p.exists() => {
            let acc = checkpoint::read(p, &fingerprint)?;
            eprintln!(
                "resuming from {} ({} of {} samples per pixel)",
                p.display(),
                acc.min_samples(),
                scene.settings.spp
            );
            acc
        }
        _ => Accumulation::new(w, h),
    };
    let before = acc.total_samples();
    let schedule = Schedule {
        spp: scene.settings.spp,
        pass: args.pass_spp,
        time_limit,
        target_error: args.adaptive,
        min_spp: 16.min(scene.settings.spp),
    };
    let every = Duration::from_secs_f64(args.checkpoint_every);
    let mut last = Instant::now();
    let mut save = |acc: &Accumulation| -> terrell::Result<()> {
        if let Some(p) = &path
            && last.elapsed() >= every
        {
            checkpoint::write(acc, &fingerprint, p)?;
            last = Instant::now();
        }
        Ok(())
    };
    let integrator = terrell::render::Integrator::new(scene);
    let ended = progressive::render(&integrator, &mut acc, &schedule, &mut save, progress)?;
    if let Some(p) = &path {
        checkpoint::write(&acc, &fingerprint, p)?;
    }
    let mut film = acc.film();
    terrell::render::finish(&integrator, &mut film);
    let note = match ended {
        Ended::TimeLimit => format!(
            " (time limit: {} reached by every pixel)",
            acc.min_samples()
        ),
        Ended::Complete if args.adaptive.is_some() => format!(
            " (adaptive: {:.1} on average)",
            acc.total_samples() as f64 / (w as f64 * h as f64)
        ),
        Ended::Complete => String::new(),
    };
    Ok((film, acc.total_samples() - before, note))
}

fn animate(args: &cli::AnimateArgs) -> Result<(), Error> {
    use terrell::journey::{self, FrameOutcome};
    let mut scene = Scene::open(&args.scene)?;
    Overrides {
        width: args.size.width,
        height: args.size.height,
        spp: args.size.spp,
        ..args.look.overrides()
    }
    .apply(&mut scene)?;
    let frames = scene.journey.as_ref().map_or(0, |j| j.frames);
    let range = args.frames.clone().unwrap_or(0..frames);
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders/journeys").join(&scene.name));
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
    let outcomes = journey::animate(&mut scene, range, &dir, args.exr, args.force, &|_, _| {
        bar.inc(1)
    })?;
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
    let suffix = scene
        .journey
        .as_ref()
        .map_or(String::new(), journey::frame_suffix);
    if let Some(n) = args.sheet {
        eprintln!(
            "{}",
            journey::contact_sheet_of(&dir, frames, n, &suffix)?.display()
        );
    }
    encode_video(&dir, &scene.name, frames, &suffix);
    Ok(())
}

/// Encodes `dir/frame_%04d.png` into `dir/NAME.mp4` with ffmpeg when it is installed and every
/// frame exists; says so when it is not.
fn encode_video(dir: &std::path::Path, name: &str, frames: u32, suffix: &str) {
    let all = (0..frames).all(|k| dir.join(format!("frame_{k:04}{suffix}.png")).exists());
    if !all {
        eprintln!("not all {frames} frames exist yet: no video (render the rest, then run again)");
        return;
    }
    let ffmpeg = std::process::Command::new("ffmpeg")
        .arg("-version")
        .output();
    if !ffmpeg.is_ok_and(|o| o.status.success()) {
        eprintln!(
            "ffmpeg is not installed: the frames are in {} (install ffmpeg for {name}.mp4)",
            dir.display()
        );
        return;
    }
    let video = dir.join(format!("{name}.mp4"));
    let status = std::process::Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-framerate", "24", "-i"])
        .arg(dir.join(format!("frame_%04d{suffix}.png")))
        .args([
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-crf",
            "18",
        ])
        .arg(&video)
        .status();
    match status {
        Ok(s) if s.success() => eprintln!("{}", video.display()),
        _ => eprintln!("ffmpeg failed to encode {}", video.display()),
    }
}

fn study(args: &cli::StudyArgs) -> Result<(), Error> {
    let mut scene = Scene::open(&args.scene)?;
    let (w, h) = if args.quick { (160, 90) } else { (480, 270) };
    Overrides {
        width: Some(args.width.unwrap_or(w)),
        height: Some(args.height.unwrap_or(h)),
        speed: args.speed.speed(),
        ..Overrides::default()
    }
    .apply(&mut scene)?;
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders/study").join(&scene.name));
    let bar = ProgressBar::new_spinner().with_style(
        ProgressStyle::with_template("{spinner} study [{elapsed_precise}] {msg}")
            .expect("a valid template"),
    );
    bar.enable_steady_tick(Duration::from_millis(200));
    let plan = terrell::study::Plan::new(args.quick);
    let report = terrell::study::study(&mut scene, &dir, plan, &|what| {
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

fn compare(args: &cli::CompareArgs) -> Result<(), Error> {
    let mut scene = Scene::open(&args.scene)?;
    Overrides {
        width: args.size.width,
        height: args.size.height,
        spp: args.size.spp,
        speed: args.speed.speed(),
        direction: args.direction.map(glam::DVec3::from),
        ..args.look.overrides()
    }
    .apply(&mut scene)?;
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders/compare").join(&scene.name));
    let report = terrell::compare::compare(&mut scene, &args.techniques, &dir, &|label| {
        eprintln!("rendering {label}")
    })?;
    println!(
        "{:<28} {:>8} {:>7} {:>8} {:>6} {:>8} {:>8} {:>9} {:>8}",
        "technique",
        "time s",
        "FLIP",
        "PSNR dB",
        "SSIM",
        "ΔE mean",
        "ΔE p95",
        "mismatch",
        "edge px"
    );
    for e in &report.entries {
        match e.metrics {
            None => println!("{:<28} {:>8.3}", e.label, e.seconds),
            Some(m) => println!(
                "{:<28} {:>8.3} {:>7.4} {:>8.2} {:>6.3} {:>8.3} {:>8.3} {:>9.4} {:>8.3}",
                e.label,
                e.seconds,
                m.flip,
                m.psnr_db,
                m.ssim,
                m.de2000_mean,
                m.de2000_p95,
                m.object_mismatch,
                m.edge_displacement_px
            ),
        }
    }
    eprintln!(
        "{}, {}, {}",
        report.plate.display(),
        report.json.display(),
        report.csv.display()
    );
    Ok(())
}

fn gallery(args: &cli::GalleryArgs) -> Result<(), Error> {
    let g = terrell::gallery::Gallery {
        scenes: args.scenes.clone(),
        betas: args.betas.clone(),
        base: Overrides {
            width: Some(args.width),
            height: Some(args.height),
            spp: Some(args.spp),
            ..args.look.overrides()
        },
        out_dir: args.out.clone(),
        tag: args.tag.clone(),
    };
    g.render(&|p| eprintln!("{}", p.display()))?;
    Ok(())
}

/// OUT.png and OUT.exr for `-o OUT`; an OUT that already ends in .png or .exr names both by
/// its stem, and any other dot in OUT (`-o beta_0.9`) is kept.
fn output_paths(out: &std::path::Path) -> (PathBuf, PathBuf) {
    let known = out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png") || e.eq_ignore_ascii_case("exr"));
    let stem = if known {
        out.with_extension("")
    } else {
        out.to_path_buf()
    };
    let with = |ext: &str| {
        let mut name = stem.clone().into_os_string();
        name.push(ext);
        PathBuf::from(name)
    };
    (with(".png"), with(".exr"))
}

/// A bar that stays hidden until the render has run for a second (see the render callback).
fn progress_bar(quiet: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    if !quiet {
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} rendering [{elapsed_precise}] {wide_bar} {percent}% ETA {eta}",
            )
            .expect("a valid template"),
        );
    }
    bar
}
