//! The `terrell` binary: parse the command line, call the library, report errors in one line.

mod cli;
#[cfg(feature = "view")]
mod window;

use clap::Parser;
use cli::{AssembleArgs, Cli, Command, RenderArgs};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock};
use std::time::{Duration, Instant};
use terrell::drivers::{animate as journey, still};
use terrell::{Error, Loaded, Overrides};

fn main() -> ExitCode {
    let cli = Cli::parse();
    // No subcommand: render the built-in default scene (`cargo run --release`).
    let command = cli.command.unwrap_or_else(|| {
        Command::Render(Box::new(RenderArgs {
            scene: "default".into(),
            ..RenderArgs::default()
        }))
    });
    if let Err(message) = terrell::memory::check_budget_variable() {
        eprintln!("error: {message}");
        return ExitCode::FAILURE;
    }
    let result = match command {
        Command::Render(args) => render(&args),
        Command::Assemble(args) => assemble(&args),
        Command::Gallery(args) => gallery(&args),
        Command::View(args) => view(&args),
        Command::Compare(args) => compare(&args),
        Command::Study(args) => study(&args),
        Command::Animate(args) => animate(&args),
        Command::Scenes => {
            for (name, _) in terrell::loader::builtin::SCENES {
                println!("{name}");
            }
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ Error::Stopped(_)) => {
            eprintln!("{e}");
            // What a shell reports for a process a signal ended: 128 + the signal.
            ExitCode::from(128 + SIGNAL.load(Ordering::Relaxed).min(127) as u8)
        }
        Err(e) => {
            // One line whatever a file put into the message.
            eprintln!("error: {}", terrell::error::printable(&e.to_string()));
            ExitCode::FAILURE
        }
    }
}

/// The signal that stopped a progressive render (0: none).
static SIGNAL: LazyLock<Arc<AtomicUsize>> = LazyLock::new(|| Arc::new(AtomicUsize::new(0)));

/// A flag that SIGTERM (what a scheduler sends before it kills a task) and SIGINT (Ctrl-C)
/// set, so that a progressive render stops, writes its checkpoint and exits; a second signal
/// ends the process at once.
fn stop_on_signals() -> Result<Arc<AtomicBool>, Error> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [SIGTERM, SIGINT] {
        let registered = signal_hook::flag::register_conditional_shutdown(
            signal,
            128 + signal,
            Arc::clone(&stop),
        )
        .and_then(|_| signal_hook::flag::register(signal, Arc::clone(&stop)))
        .and_then(|_| {
            signal_hook::flag::register_usize(signal, Arc::clone(&SIGNAL), signal as usize)
        });
        if let Err(e) = registered {
            return Err(Error::Option {
                option: "--checkpoint",
                message: format!("cannot catch signal {signal}: {e}"),
            });
        }
    }
    Ok(stop)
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
    let pool = thread_pool(args.threads)?;
    pool.install(|| {
        let start = Instant::now();
        let Loaded {
            world,
            shot,
            warnings,
            notes,
            ..
        } = Loaded::open_with(&args.scene, &overrides(args))?;
        for w in &warnings {
            eprintln!("warning: {w}");
        }
        for n in &notes {
            eprintln!("note: {n}");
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
            .unwrap_or_else(|| PathBuf::from("renders").join(&world.name));
        let p = &args.progressive;
        let how = still::Progressive {
            pass_spp: p.pass_spp,
            time_limit: p.time_limit,
            checkpoint: None,
            checkpoint_every: p.checkpoint_every,
            adaptive: p.adaptive,
            window: None,
            stop: if p.wanted() {
                Some(stop_on_signals()?)
            } else {
                None
            },
        };
        let notice = |n: &str| eprintln!("{n}");
        let samples = |d: u64, t: u64| show(d as usize, t as usize);
        let bands = args.spectral.bands()?;
        let cam = shot.camera();
        if let Some((x, y)) = args
            .spectral
            .spectrum_at
            .iter()
            .find(|(x, y)| *x >= cam.width || *y >= cam.height)
        {
            return Err(Error::Option {
                option: "--spectrum-at",
                message: format!(
                    "pixel {x},{y} is outside the {} × {} image",
                    cam.width, cam.height
                ),
            });
        }
        if let (Some(_), true) = (bands, args.tile.is_some() || args.pixel_bounds.is_some()) {
            return Err(Error::Option {
                option: "--spectral-bins",
                message: "spectral images are not rendered in tiles".into(),
            });
        }
        if let Some(bounds) = tile_bounds(args, &shot)? {
            use terrell::drivers::tiles::{self, TileOutcome};
            let how = still::Progressive {
                checkpoint: p.checkpoint.as_ref().map(|c| {
                    c.clone()
                        .unwrap_or_else(|| tiles::checkpoint_path(&stem, bounds))
                }),
                ..how
            };
            let how = p.wanted().then_some(&how);
            let outcome =
                tiles::render_tile(&world, &shot, bounds, &stem, how, &notice, &samples)?;
            bar.finish_and_clear();
            let cam = shot.camera();
            let (path, what) = match outcome {
                TileOutcome::Rendered(path) => {
                    let secs = (start.elapsed() - loaded).as_secs_f64();
                    (path, format!("render {secs:.2} s"))
                }
                TileOutcome::AlreadyDone(path) => (path, "already rendered, kept".into()),
            };
            eprintln!(
                "{}: pixels {bounds} (x0,x1,y0,y1) of {}×{}, {} spp; {what}; \
                 `terrell assemble` merges the tiles",
                path.display(),
                cam.width,
                cam.height,
                shot.settings().spp,
            );
            return Ok(());
        }
        if let (Some(_), true) = (bands, p.wanted()) {
            return Err(Error::Option {
                option: "--spectral-bins",
                message: "spectral images are rendered in one go: leave out the progressive \
                          options (--time-limit, --checkpoint, --adaptive)"
                    .into(),
            });
        }
        let image = if let Some(bands) = bands {
            still::render_spectral(&world, &shot, bands, &show)?
        } else if p.wanted() {
            let how = still::Progressive {
                checkpoint: p.checkpoint.as_ref().map(|c| {
                    c.clone().unwrap_or_else(|| still::checkpoint_path(&stem))
                }),
                ..how
            };
            still::render_progressive(&world, &shot, &how, &notice, &samples)?
        } else {
            still::render(&world, &shot, &show)?
        };
        bar.finish_and_clear();
        let rendered = start.elapsed() - loaded;
        let (png, exr) = still::output_paths(&stem);
        still::write(&world, &shot, &image, &png, &exr)?;
        if let (false, Some(spectral)) = (args.spectral.spectrum_at.is_empty(), &image.spectral) {
            let pixels = &args.spectral.spectrum_at;
            let stem = png.with_extension("spectrum");
            // OUT.spectrum.csv and OUT.spectrum.png
            let csv = terrell::drivers::spectra::write(&world, &shot, &image, spectral, pixels, &stem)?;
            eprintln!("{}: the observed spectrum of {} pixels", csv.display(), pixels.len());
        }
        let film = &image.film;
        eprintln!(
            "{} and {}: {}×{}, {} spp{}, {} ({}), {} triangles{}; scene {:.2} s, render {:.2} s ({:.2} M camera rays/s)",
            png.display(),
            exr.display(),
            film.width,
            film.height,
            shot.settings().spp,
            image.note,
            still::speed_label(shot.observer()),
            still::effects_label(&world, &shot),
            world.triangle_count(),
            match world.movers.len() {
                0 => String::new(),
                n => format!(" ({n} moving world lines)"),
            },
            loaded.as_secs_f64(),
            rendered.as_secs_f64(),
            image.samples_this_run as f64 / rendered.as_secs_f64() / 1e6
        );
        Ok(())
    })
}

/// The task `spec` names, from this process's environment where it says `env`.
fn resolve_task(
    spec: terrell::drivers::task::TaskSpec,
    option: &'static str,
) -> Result<terrell::drivers::task::Task, Error> {
    spec.resolve(&|name| std::env::var(name).ok())
        .map_err(|message| Error::Option { option, message })
}

/// The window `--tile` or `--pixel-bounds` asks for, if any.
fn tile_bounds(
    args: &RenderArgs,
    shot: &terrell::shot::Shot,
) -> Result<Option<terrell::render::PixelBounds>, Error> {
    let cam = shot.camera();
    match (args.tile, args.pixel_bounds) {
        (_, Some(b)) => Ok(Some(b)),
        (Some(spec), None) => {
            let task = resolve_task(spec, "--tile")?;
            if task.count > cam.height {
                return Err(Error::Option {
                    option: "--tile",
                    message: format!(
                        "{} tiles of whole rows for a {}-row image: use at most {} tiles",
                        task.count, cam.height, cam.height
                    ),
                });
            }
            Ok(Some(terrell::drivers::tiles::tile_bounds(
                task,
                (cam.width, cam.height),
            )))
        }
        (None, None) => Ok(None),
    }
}

/// `terrell assemble`: the tiles of OUT into OUT.png and OUT.exr, or (`--status`) what is
/// done and missing.
fn assemble(a: &AssembleArgs) -> Result<(), Error> {
    let args = &a.render;
    let p = &args.progressive;
    if args.tile.is_some()
        || args.pixel_bounds.is_some()
        || p.time_limit.is_some()
        || p.checkpoint.is_some()
    {
        return Err(Error::Option {
            option: "assemble",
            message: "takes the options the tiles were rendered with (--adaptive among \
                      them), but not --tile, --pixel-bounds, --time-limit or --checkpoint"
                .into(),
        });
    }
    let Loaded { world, shot, .. } = Loaded::open_with(&args.scene, &overrides(args))?;
    let stem = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders").join(&world.name));
    if a.status {
        let tiles = terrell::drivers::tiles::status(&world, &shot, &stem, p.adaptive, a.tiles)?;
        let cam = shot.camera();
        println!("{}", tiles.line(&stem, (cam.width, cam.height)));
        return Ok(());
    }
    let image = terrell::drivers::tiles::assemble(&world, &shot, &stem, p.adaptive)?;
    let (png, exr) = still::output_paths(&stem);
    still::write(&world, &shot, &image, &png, &exr)?;
    eprintln!(
        "{} and {}: {}×{}, {} spp{}",
        png.display(),
        exr.display(),
        image.film.width,
        image.film.height,
        shot.settings().spp,
        image.note
    );
    Ok(())
}

/// `terrell view`: the scene in a window.
#[cfg(feature = "view")]
fn view(args: &cli::ViewArgs) -> Result<(), Error> {
    use terrell::drivers::view::{self, Request, Viewer};
    let overrides = Overrides {
        spp: args.spp,
        ..Overrides::default()
    };
    let Loaded {
        world,
        shot,
        journey,
        warnings,
        ..
    } = Loaded::open_with(&args.scene, &overrides)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    // The scene's text and folder, for the scene files and stills the view writes.
    let path = std::path::Path::new(&args.scene);
    let (source, dir) = match terrell::loader::builtin::source(&args.scene) {
        Some(text) if !path.exists() => (text.to_string(), PathBuf::from(".")),
        _ => (
            std::fs::read_to_string(path).map_err(|e| Error::file(path, e.to_string()))?,
            path.parent().map_or(PathBuf::from("."), PathBuf::from),
        ),
    };
    let cam = shot.camera();
    let width = args.width.unwrap_or(cam.width.min(960));
    let height = args
        .height
        .unwrap_or(((width as f64 / cam.aspect()).round() as u32).max(1));
    let mut viewer = Viewer::new(&world, &shot, journey.as_ref(), (width, height))?;
    if let Some(scale) = args.scale {
        if !(scale > 0.0 && scale <= 1.0) {
            return Err(Error::Option {
                option: "--scale",
                message: format!(
                    "must be a fraction in (0, 1] of the window's side, found {scale}"
                ),
            });
        }
        viewer.adapt = false;
        viewer.set_scale(scale);
    }
    let mut count = 0;
    let mut request = |r: Request, v: &Viewer| -> Result<String, Error> {
        count += 1;
        let stem = args.output.join(format!("view-{}-{count}", world.name));
        match r {
            Request::Still => view::write_still(v, &source, &args.scene, &dir, &stem, &|_, _| {}),
            _ => view::write_scene_file(v, &source, &args.scene, &dir, &stem)
                .map(|p| format!("{}: the view as a scene file", p.display())),
        }
    };
    let title = format!("terrell view: {}", world.name);
    window::run(
        &mut viewer,
        &title,
        args.latency_log.as_deref(),
        &mut request,
    )
}

#[cfg(not(feature = "view"))]
fn view(_: &cli::ViewArgs) -> Result<(), Error> {
    Err(Error::Option {
        option: "view",
        message: "this terrell was built without the viewer (feature \"view\")".into(),
    })
}

/// A rayon pool of `threads` workers (all cores by default).
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        if t == 0 {
            return Err(Error::Option {
                option: "--threads",
                message: "must be at least 1".into(),
            });
        }
        pool = pool.num_threads(t);
    }
    pool.build().map_err(|e| Error::Option {
        option: "--threads",
        message: e.to_string(),
    })
}

fn animate(args: &cli::AnimateArgs) -> Result<(), Error> {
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

fn study(args: &cli::StudyArgs) -> Result<(), Error> {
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

fn compare(args: &cli::CompareArgs) -> Result<(), Error> {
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

fn gallery(args: &cli::GalleryArgs) -> Result<(), Error> {
    let g = terrell::drivers::gallery::Gallery {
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
