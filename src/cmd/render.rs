//! `terrell render`: one still, in one go, progressively with a checkpoint, or as a tile.

use super::{overrides, progress_bar, resolve_task, stop_on_signals, thread_pool};
use crate::cli::RenderArgs;
use indicatif::ProgressDrawTarget;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use terrell::drivers::still;
use terrell::{Error, Loaded};

pub(crate) fn render(args: &RenderArgs) -> Result<(), Error> {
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

/// The window `--tile` or `--pixel-bounds` asks for, if any.
pub(crate) fn tile_bounds(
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
