//! The binary's commands, one module each: what a subcommand does with its arguments, over the
//! library (`terrell::drivers`). Not part of the library: nothing here is reachable from it.
//! What several commands share is below: signals, thread pools, progress bars, the scene
//! overrides of the render options, and tasks of a scheduler.

pub mod animate;
pub mod assemble;
pub mod compare;
pub mod gallery;
pub mod render;
pub mod study;
pub mod view;

use crate::cli::RenderArgs;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::{Arc, LazyLock};
use terrell::{Error, Overrides};

/// The signal that stopped a progressive render (0: none).
pub(crate) static SIGNAL: LazyLock<Arc<AtomicUsize>> =
    LazyLock::new(|| Arc::new(AtomicUsize::new(0)));

/// A flag that SIGTERM (what a scheduler sends before it kills a task) and SIGINT (Ctrl-C)
/// set, so that a progressive render stops, writes its checkpoint and exits; a second signal
/// ends the process at once.
pub(crate) fn stop_on_signals() -> Result<Arc<AtomicBool>, Error> {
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

pub(crate) fn overrides(args: &RenderArgs) -> Overrides {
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

/// The task `spec` names, from this process's environment where it says `env`.
pub(crate) fn resolve_task(
    spec: terrell::drivers::task::TaskSpec,
    option: &'static str,
) -> Result<terrell::drivers::task::Task, Error> {
    spec.resolve(&|name| std::env::var(name).ok())
        .map_err(|message| Error::Option { option, message })
}

/// A rayon pool of `threads` workers (all cores by default).
pub(crate) fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Error> {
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

/// A bar that stays hidden until the render has run for a second (see the render callback).
pub(crate) fn progress_bar(quiet: bool) -> ProgressBar {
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
