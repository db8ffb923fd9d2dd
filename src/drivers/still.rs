//! `terrell render`: one shot to PNG and EXR, in one go or progressively — in passes that can
//! stop on a time limit, be checkpointed to an exact OpenEXR file and resumed bit-identically
//! after a kill, or spend their samples where the error is (adaptive sampling).

use crate::error::{Error, Result};
use crate::film::Film;
use crate::output::{self, checkpoint};
use crate::render::progressive::{self, Accumulation, Ended, Schedule};
use crate::render::{self, Integrator, PixelBounds};
use crate::shot::Shot;
use crate::world::World;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

/// How a progressive render proceeds; see [`Progressive::check`] for what is accepted.
#[derive(Clone, Debug)]
pub struct Progressive {
    /// Samples added to each pixel per pass.
    pub pass_spp: u32,
    /// Stop after the pass that ends past this many seconds.
    pub time_limit: Option<f64>,
    /// Keep the accumulated samples in this checkpoint and resume from it if it exists.
    pub checkpoint: Option<PathBuf>,
    /// Seconds between checkpoints (0: after every pass).
    pub checkpoint_every: f64,
    /// Stop a pixel once the standard error of its mean is below this fraction of its value.
    pub adaptive: Option<f32>,
    /// Render only these pixels (a tile); the whole image when `None`.
    pub window: Option<PixelBounds>,
    /// Stop when this is set (by a signal): the checkpoint is written and the render returns
    /// [`Error::Stopped`], saying how far it got.
    pub stop: Option<Arc<AtomicBool>>,
}

impl Default for Progressive {
    fn default() -> Self {
        Progressive {
            pass_spp: 4,
            time_limit: None,
            checkpoint: None,
            checkpoint_every: 30.0,
            adaptive: None,
            window: None,
            stop: None,
        }
    }
}

/// What a render produced.
pub struct Still {
    pub film: Film,
    /// Samples in the image, over every run that contributed (a resumed render counts the
    /// checkpoint's too).
    pub samples: u64,
    /// Samples this run took (for its rate).
    pub samples_this_run: u64,
    /// Samples per pixel every pixel reached, when a time limit stopped the render short of
    /// the shot's; `None` when it completed.
    pub spp_reached: Option<u32>,
    /// A note for the summary line (why a progressive render ended), or empty.
    pub note: String,
    /// The observed spectrum in bands, when asked for ([`render_spectral`]).
    pub spectral: Option<crate::film::SpectralFilm>,
}

fn bad(option: &'static str, message: impl Into<String>) -> Error {
    Error::Option {
        option,
        message: message.into(),
    }
}

impl Progressive {
    /// Refuses meaningless values, by the option that gives them.
    pub fn check(&self) -> Result<()> {
        if self.pass_spp == 0 {
            return Err(bad("--pass-spp", "must be at least 1"));
        }
        if let Some(e) = self.adaptive
            && !(e > 0.0 && e.is_finite())
        {
            return Err(bad(
                "--adaptive",
                format!("must be a positive fraction, found {e}"),
            ));
        }
        if let Some(t) = self.time_limit
            && !(t >= 0.0 && t.is_finite())
        {
            return Err(bad(
                "--time-limit",
                format!("must be a number of seconds, found {t}"),
            ));
        }
        if !(self.checkpoint_every >= 0.0 && self.checkpoint_every.is_finite()) {
            return Err(bad("--checkpoint-every", "must be a number of seconds"));
        }
        Ok(())
    }
}

/// The default checkpoint of the output stem `stem`: `STEM.checkpoint.exr`.
pub fn checkpoint_path(stem: &Path) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(".checkpoint.exr");
    PathBuf::from(s)
}

/// Everything that fixes the samples' values of `shot` of `world`, but not how many are
/// wanted: a checkpoint of another scene (by the world's digest, so edited geometry under the
/// same name counts), size or seed is refused.
pub fn fingerprint(world: &World, shot: &Shot) -> String {
    let mut text: String = super::metadata(world, shot)
        .iter()
        .filter(|(k, _)| k != "spp")
        .map(|(k, v)| format!("{k}={v};"))
        .collect();
    text.push_str(&format!("world.digest={};", world.digest()));
    text
}

/// [`fingerprint`] of the pixels `window` of the image (a tile's checkpoint), or of the whole.
pub fn window_fingerprint(world: &World, shot: &Shot, window: Option<PixelBounds>) -> String {
    let mut text = fingerprint(world, shot);
    if let Some(w) = window {
        text.push_str(&format!("window={w};"));
    }
    text
}

/// Renders `shot` in one go; `progress(done, total)` as bands finish.
pub fn render(
    world: &World,
    shot: &Shot,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Still> {
    let film = render::render(world, shot, progress)?;
    Ok(in_one_go(film, shot, None))
}

/// A still rendered in one go: every pixel has the shot's samples.
fn in_one_go(film: Film, shot: &Shot, spectral: Option<crate::film::SpectralFilm>) -> Still {
    let samples = film.width as u64 * film.height as u64 * shot.settings().spp as u64;
    Still {
        film,
        samples,
        samples_this_run: samples,
        spp_reached: None,
        note: String::new(),
        spectral,
    }
}

/// Renders `shot` in one go, spectrally, with the observed spectrum in `bands` beside it.
pub fn render_spectral(
    world: &World,
    shot: &Shot,
    bands: crate::film::SpectralBands,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Still> {
    let (film, spectral) = render::render_spectral(world, shot, bands, progress)?;
    Ok(in_one_go(film, shot, Some(spectral)))
}

/// Renders `shot` progressively: resumed from its checkpoint if there is one, checkpointed as
/// it goes, stopped by the time limit, the error target or [`Progressive::stop`]. `notice`
/// hears what a user should know (a resumed checkpoint); `progress(samples, total)` as passes
/// advance.
pub fn render_progressive(
    world: &World,
    shot: &Shot,
    how: &Progressive,
    notice: &dyn Fn(&str),
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<Still> {
    how.check()?;
    let cam = shot.camera();
    let window = how.window.unwrap_or(PixelBounds {
        x0: 0,
        x1: cam.width,
        y0: 0,
        y1: cam.height,
    });
    window.check_within(cam.width, cam.height)?;
    let fingerprint = window_fingerprint(world, shot, how.window);
    let (w, h) = (window.x1 - window.x0, window.y1 - window.y0);
    let spp = shot.settings().spp;
    let mut acc = match &how.checkpoint {
        Some(p) if p.exists() => {
            let acc = checkpoint::read(p, &fingerprint, (w, h))?;
            notice(&format!(
                "resuming from {} ({} of {spp} samples per pixel)",
                p.display(),
                acc.min_samples(),
            ));
            acc
        }
        _ => {
            render::check_memory(w, h)?;
            Accumulation::new(w, h)
        }
    };
    let before = acc.total_samples();
    let schedule = Schedule {
        spp,
        pass: how.pass_spp,
        time_limit: how.time_limit.map(Duration::from_secs_f64),
        target_error: how.adaptive,
        min_spp: 16.min(spp),
        stop: how.stop.as_deref(),
    };
    let every = Duration::from_secs_f64(how.checkpoint_every);
    let mut last = Instant::now();
    let mut save = |acc: &Accumulation| -> Result<()> {
        if let Some(p) = &how.checkpoint
            && last.elapsed() >= every
        {
            checkpoint::write(acc, &fingerprint, p)?;
            last = Instant::now();
        }
        Ok(())
    };
    let integrator = Integrator::new(world, shot);
    let origin = (window.x0, window.y0);
    let ended = progressive::render_window(
        &integrator,
        &mut acc,
        origin,
        &schedule,
        &mut save,
        progress,
    )?;
    if let Some(p) = &how.checkpoint {
        checkpoint::write(&acc, &fingerprint, p)?;
    }
    if ended == Ended::Stopped {
        return Err(Error::Stopped(match &how.checkpoint {
            Some(p) => format!(
                "{} holds at least {} of the {spp} samples per pixel; the same command resumes",
                p.display(),
                acc.min_samples()
            ),
            None => "nothing kept (no --checkpoint)".into(),
        }));
    }
    let mut film = acc.film();
    render::finish_window(&integrator, &mut film, origin);
    let note = match ended {
        Ended::TimeLimit => format!(
            " (time limit: {} reached by every pixel)",
            acc.min_samples()
        ),
        Ended::Complete if how.adaptive.is_some() => format!(
            " (adaptive: {:.1} on average)",
            acc.total_samples() as f64 / (w as f64 * h as f64)
        ),
        Ended::Complete | Ended::Stopped => String::new(),
    };
    Ok(Still {
        film,
        samples: acc.total_samples(),
        samples_this_run: acc.total_samples() - before,
        spp_reached: (ended == Ended::TimeLimit).then(|| acc.min_samples()),
        note,
        spectral: None,
    })
}

/// The observer's speed as a summary line shows it: β to six decimals while they mean
/// something, γ and 1 − β once β would print as 1.000000 (which terrell refuses as a speed).
pub fn speed_label(observer: crate::relativity::Boost) -> String {
    if observer.one_minus_beta() >= 5e-7 {
        format!("β = {:.6}", observer.beta())
    } else {
        format!(
            "γ = {:.4e}, 1−β = {:.3e}",
            observer.gamma(),
            observer.one_minus_beta()
        )
    }
}

/// The observer's speed as an image's caption shows it: [`speed_label`] with β's trailing
/// zeros dropped (β = 0.9, not β = 0.900000).
pub fn speed_caption(observer: crate::relativity::Boost) -> String {
    if observer.one_minus_beta() >= 5e-7 {
        let beta = format!("{:.6}", observer.beta());
        format!("β = {}", beta.trim_end_matches('0').trim_end_matches('.'))
    } else {
        speed_label(observer)
    }
}

/// The relativistic effects `shot` asks for, as a summary line lists them.
pub fn effects_label(world: &World, shot: &Shot) -> String {
    let e = shot.effects();
    let mut on = Vec::new();
    if e.aberration {
        on.push("aberration");
    }
    if e.headlight {
        on.push(e.headlight_model.label());
    }
    if e.doppler {
        on.push(e.doppler_model.label());
    }
    if e.light_travel_time && !world.movers.is_empty() {
        on.push("light-travel time");
    }
    if on.is_empty() {
        "no relativistic effects".into()
    } else {
        on.join(", ")
    }
}

/// OUT.png and OUT.exr for `-o OUT`; an OUT that already ends in .png or .exr names both by
/// its stem, and any other dot in OUT (`-o beta_0.9`) is kept.
pub fn output_paths(out: &Path) -> (PathBuf, PathBuf) {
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

/// Writes `still` as `png` (through the shot's display) and `exr` (linear, with the layers and
/// the shot's parameters in the header).
pub fn write(world: &World, shot: &Shot, still: &Still, png: &Path, exr: &Path) -> Result<()> {
    output::write_png(&still.film, &shot.settings().display, png)?;
    let mut metadata = super::metadata(world, shot);
    if let Some(reached) = still.spp_reached {
        // Stopped by the time limit: `spp` says what every pixel has (the `spp` layer says
        // what each has), and what was asked for is kept beside it.
        for (key, value) in metadata.iter_mut() {
            if key == "spp" {
                *value = reached.to_string();
            }
        }
        metadata.push(("spp_requested".into(), shot.settings().spp.to_string()));
    }
    metadata.push(("samples_taken".into(), still.samples.to_string()));
    match &still.spectral {
        Some(s) => output::write_spectral_exr(&still.film, s, &metadata, exr),
        None => output::write_exr(&still.film, &metadata, exr),
    }
}

#[cfg(test)]
mod tests {
    use super::speed_caption;
    use crate::relativity::Boost;
    use glam::DVec3;

    #[test]
    fn captions_drop_trailing_zeros_and_keep_the_near_c_form() {
        let at = |beta| speed_caption(Boost::from_beta(DVec3::Z, beta).unwrap());
        assert_eq!(at(0.0), "β = 0");
        assert_eq!(at(0.9), "β = 0.9");
        assert_eq!(at(0.99), "β = 0.99");
        let near = speed_caption(Boost::from_one_minus_beta(DVec3::Z, 1e-9).unwrap());
        assert_eq!(near, "γ = 2.2361e4, 1−β = 1.000e-9");
    }
}
