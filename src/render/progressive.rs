//! Progressive rendering: samples added pass by pass to an [`Accumulation`] of per-pixel sums,
//! which a checkpoint stores exactly (`output::checkpoint`), so that a long still survives
//! being killed and resumes where it stopped. Every sample's value depends only on the seed,
//! the pixel and the sample's index, and each pixel adds its samples in index order, so a
//! resumed render is bit-identical to an uninterrupted one — and, without adaptive sampling, to
//! [`super::render`] with the same sample count.
//!
//! Adaptive sampling stops a pixel once it has `min_spp` samples and its estimated relative
//! error (the standard error of its mean over the mean, worst channel) is below the target;
//! the decision uses only the pixel's own sums, so it too is deterministic.

use super::{BAND_ROWS, Integrator, sample_pixel};
pub use crate::film::Accumulation;
use crate::film::{PixelSum, variance_of_mean};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// When to stop, and how to spend samples.
#[derive(Clone, Copy, Debug)]
pub struct Schedule<'a> {
    /// Samples per pixel to reach.
    pub spp: u32,
    /// Samples added to each pixel per pass.
    pub pass: u32,
    /// Stop after the pass that ends past this much time (the image so far is the result).
    pub time_limit: Option<Duration>,
    /// Adaptive sampling: stop a pixel at this relative standard error.
    pub target_error: Option<f32>,
    /// Samples every pixel takes before adaptive sampling may stop it.
    pub min_spp: u32,
    /// Stop as soon as this is set (a signal, a viewer moving on): pixels not yet given their
    /// pass keep their samples so far, so the accumulation stays exact and resumable.
    pub stop: Option<&'a AtomicBool>,
}

/// Why a progressive render ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// Every pixel reached its samples (or its error target).
    Complete,
    /// The time limit came first.
    TimeLimit,
    /// [`Schedule::stop`] was set.
    Stopped,
}

impl Schedule<'_> {
    fn stopped(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// Whether a pixel with `n` samples summing to `sum` still needs samples.
    fn needs_more(&self, sum: &PixelSum, n: u32) -> bool {
        if n >= self.spp {
            return false;
        }
        match self.target_error {
            Some(target) if n >= self.min_spp.max(2) => {
                let mean = sum.color / n as f32;
                let sd = variance_of_mean(sum.color, sum.color2, n).powf(0.5);
                let rel = (sd / mean.max(glam::Vec3::splat(1e-3))).max_element();
                rel > target
            }
            _ => true,
        }
    }
}

/// Renders pass after pass into `acc` (which may hold a resumed checkpoint) until `schedule`
/// is met. `checkpoint` is called after every pass with the state so far (it decides whether
/// to write); `progress(samples, total)` reports samples taken out of the most possible.
pub fn render(
    integrator: &Integrator,
    acc: &mut Accumulation,
    schedule: &Schedule,
    checkpoint: &mut dyn FnMut(&Accumulation) -> crate::error::Result<()>,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> crate::error::Result<Ended> {
    render_window(integrator, acc, (0, 0), schedule, checkpoint, progress)
}

/// [`render`] of a window of the image (a tile): `acc` holds the pixels from `origin` on, each
/// summing exactly the samples it would in the whole image.
pub fn render_window(
    integrator: &Integrator,
    acc: &mut Accumulation,
    origin: (u32, u32),
    schedule: &Schedule,
    checkpoint: &mut dyn FnMut(&Accumulation) -> crate::error::Result<()>,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> crate::error::Result<Ended> {
    let cam = integrator.shot().camera();
    let n = acc.width as usize * acc.height as usize;
    if origin.0 as u64 + acc.width as u64 > cam.width as u64
        || origin.1 as u64 + acc.height as u64 > cam.height as u64
        || acc.sums.len() != n
        || acc.samples.len() != n
    {
        return Err(crate::error::Error::Option {
            option: "--checkpoint",
            message: format!(
                "the accumulation is {} × {} at ({}, {}) in a {} × {} image",
                acc.width, acc.height, origin.0, origin.1, cam.width, cam.height
            ),
        });
    }
    let rays = cam.rays();
    let width = acc.width;
    let start = Instant::now();
    let most = n as u64 * schedule.spp as u64;
    let stride = BAND_ROWS as usize * width as usize;
    loop {
        if schedule.stopped() {
            return Ok(Ended::Stopped);
        }
        let active = acc
            .sums
            .iter()
            .zip(&acc.samples)
            .any(|(s, &n)| schedule.needs_more(s, n));
        if !active {
            return Ok(Ended::Complete);
        }
        acc.sums
            .par_chunks_mut(stride)
            .zip(acc.samples.par_chunks_mut(stride))
            .enumerate()
            .for_each(|(k, (sums, samples))| {
                for (i, (sum, n)) in sums.iter_mut().zip(samples.iter_mut()).enumerate() {
                    if !schedule.needs_more(sum, *n) || schedule.stopped() {
                        continue;
                    }
                    let pixel = k * stride + i;
                    let (x, y) = (
                        origin.0 + (pixel % width as usize) as u32,
                        origin.1 + (pixel / width as usize) as u32,
                    );
                    let end = (*n + schedule.pass).min(schedule.spp);
                    sample_pixel(integrator, &rays, (x, y), *n..end, sum);
                    *n = end;
                }
            });
        progress(acc.total_samples(), most);
        checkpoint(acc)?;
        if schedule
            .time_limit
            .is_some_and(|limit| start.elapsed() >= limit)
        {
            return Ok(Ended::TimeLimit);
        }
    }
}
