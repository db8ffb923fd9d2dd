//! One ground-truth frame's work as a value: [`Viewer::plan`](super::Viewer::plan) makes a [`Pass`], [`run`]
//! renders it (on any thread: everything in it is owned), [`Viewer::show`](super::Viewer::show) takes the
//! [`Rendered`] result. The window layer runs passes on a worker thread, so that it reads
//! input while a frame renders and can stop a refinement pass that the user made useless.

use crate::error::Result;
use crate::film::Film;
use crate::render::progressive::{self, Accumulation, Schedule};
use crate::render::{self, Integrator};
use crate::shot::Shot;
use crate::world::World;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// One ground-truth frame's work, planned by [`Viewer::plan`](super::Viewer::plan): a shot and the accumulation
/// its samples go into. Everything in it is owned, so it can be rendered on another thread.
pub struct Pass {
    /// What is rendered (the window's shot, reduced while moving).
    pub(super) shot: Shot,
    /// The window's shot it stands for.
    pub(super) key: Shot,
    pub(super) acc: Accumulation,
    /// Samples per pixel to reach, and per pass.
    pub(super) spp: u32,
    pub(super) pass: u32,
    pub(super) moving: bool,
    /// A film to render a moving frame into, if it has the frame's size.
    pub(super) spare: Option<Film>,
}

impl Pass {
    /// A moving frame (which the user's input does not stop), or a refinement pass (which it
    /// does, so the next frame starts at once).
    pub fn moving(&self) -> bool {
        self.moving
    }
}

/// A rendered [`Pass`], for [`Viewer::show`](super::Viewer::show).
pub struct Rendered {
    pub(super) pass: Pass,
    pub(super) film: Film,
    pub(super) rays: u64,
    pub(super) seconds: f64,
    pub(super) stopped: bool,
}

/// Renders `pass` of `world`: a moving frame in one go (the renderer's bands of rows), a
/// refinement pass progressively, which `stop` ends early (between pixels; the result is
/// then dropped).
pub fn run(world: &World, mut pass: Pass, stop: &AtomicBool) -> Result<Rendered> {
    let start = Instant::now();
    if pass.moving {
        let cam = pass.shot.camera();
        // A moving frame fills only the layers the picture shows (render::render_shown_into).
        let mut film = match pass.spare.take() {
            Some(film) if (film.width, film.height) == (cam.width, cam.height) => film,
            _ => {
                render::check_memory(cam.width, cam.height)?;
                Film::new(cam.width, cam.height)
            }
        };
        render::render_shown_into(world, &pass.shot, &mut film)?;
        return Ok(Rendered {
            rays: film.width as u64 * film.height as u64,
            seconds: start.elapsed().as_secs_f64(),
            stopped: false,
            pass,
            film,
        });
    }
    let schedule = Schedule {
        spp: pass.spp,
        pass: pass.pass,
        time_limit: None,
        target_error: None,
        min_spp: pass.spp,
        stop: Some(stop),
    };
    let integrator = Integrator::new(world, &pass.shot);
    let before = pass.acc.total_samples();
    let ended = progressive::render(
        &integrator,
        &mut pass.acc,
        &schedule,
        &mut |_| Ok(()),
        &|_, _| {},
    )?;
    let mut film = pass.acc.film();
    render::finish(&integrator, &mut film);
    Ok(Rendered {
        rays: pass.acc.total_samples() - before,
        seconds: start.elapsed().as_secs_f64(),
        stopped: ended == progressive::Ended::Stopped,
        pass,
        film,
    })
}
