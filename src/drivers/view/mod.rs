//! `terrell view`: an interactive window on a scene whose every frame is the ground truth.
//! While the view changes, frames are rendered at a reduced resolution and one sample per
//! pixel, the resolution adapting to hold a frame-time target; once nothing changes, samples
//! accumulate progressively (the same passes as `terrell render --checkpoint`) up to the
//! scene's count, and then the viewer stops rendering.
//!
//! This is the viewer's logic, with no window: input events ([`Input`]) change the
//! [`Flight`] and the effects, [`Viewer::frame`] renders and composes the picture and its HUD.
//! The binary's window layer only turns key codes into [`Key`]s and shows the pixels.

pub mod controls;
pub mod flight;
mod hud;
mod panels;
mod pass;
mod scene_file;
#[cfg(feature = "lab")]
pub mod split;

pub use controls::{Action, Effect, Key};
pub use flight::Flight;
pub use pass::{Pass, Rendered, run};
pub use scene_file::{scene_file, write_scene_file, write_still};

use crate::error::{Error, Result};
use crate::film::Film;
use crate::journey::Journey;
use crate::output;
use crate::render::progressive::Accumulation;
use crate::shot::Shot;
use crate::world::World;
use image::RgbImage;
use rayon::prelude::*;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// The colour of the panels' and the split screen's labels.
const LABEL: image::Rgb<u8> = image::Rgb([255, 255, 160]);

/// What the user did, as the window layer reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Input {
    /// A key went down.
    Press(Key),
    /// A key is held for this many seconds (steering keys act while held).
    Hold(Key, f64),
    /// The mouse moved this many pixels with its button down.
    Drag(f64, f64),
    /// The wheel turned this many notches (positive: away from the user).
    Wheel(f64),
}

/// What the window layer must do after an input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Request {
    Quit,
    /// Write the view as a still (PNG + EXR) and its scene file.
    Still,
    /// Write the view as a scene file.
    SceneFile,
}

/// The journey as the viewer plays it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Playing {
    /// Time since the journey's start, s (world or proper, as its spacing says).
    time: f64,
    running: bool,
}

/// Numbers about the last frame, for the HUD and the benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameStats {
    /// Wall time of the last frame's rendering, s.
    pub seconds: f64,
    /// Camera rays traced for it.
    pub rays: u64,
    /// The size it was rendered at.
    pub size: (u32, u32),
    /// Samples per pixel every pixel has (1 while moving).
    pub spp: u32,
    /// The range of the Doppler factor D over the pixels.
    pub doppler: (f32, f32),
    /// Frames per second, smoothed.
    pub fps: f64,
}

/// The interactive viewer of one world.
pub struct Viewer<'w> {
    world: &'w World,
    /// The scene's shot: full size and samples (what a still is).
    scene: Shot,
    journey: Option<&'w Journey>,
    pub flight: Flight,
    playing: Option<Playing>,
    /// The window's size, pixels.
    window: (u32, u32),
    /// Resolution factor while moving, in (0, 1].
    scale: f64,
    /// Adapt `scale` to hold `target` (off: a fixed scale, for benchmarks).
    pub adapt: bool,
    pub target: Duration,
    help: bool,
    /// The shot the last frame showed, and its accumulation once the view stood still.
    last: Option<Shot>,
    acc: Option<Accumulation>,
    /// Samples added per pass while refining.
    pass: u32,
    picture: Option<RgbImage>,
    /// The last moving frame's film, lent to the next one: a frame then writes into memory
    /// it already has (11 MB at 480 × 270, whose first touch cost as much as a fifth of the
    /// frame) rather than a new film.
    spare: Option<Film>,
    /// The displayed colours of the last frame, memory the next one reuses.
    shown: Vec<glam::Vec3>,
    pub stats: FrameStats,
    /// Index into the techniques `T` cycles through (0: the ground truth).
    technique: usize,
    /// Split screen: ground truth | technique | error map.
    split: bool,
    /// The mean FLIP of the last split-screen frame.
    flip: Option<f64>,
    /// Whether the last panel frame (techniques, journey views) had the full samples.
    refined: bool,
}

impl<'w> Viewer<'w> {
    /// A viewer of `world` from `scene` (its camera, observer, effects and samples) in a window
    /// of `window` pixels; `journey` is the scene's, if it has one.
    pub fn new(
        world: &'w World,
        scene: &Shot,
        journey: Option<&'w Journey>,
        window: (u32, u32),
    ) -> Result<Viewer<'w>> {
        let view = Viewer {
            world,
            scene: scene.clone(),
            journey,
            flight: Flight::from_shot(scene, world.speed_of_light),
            playing: None,
            window,
            scale: 0.5,
            adapt: true,
            target: Duration::from_millis(33),
            help: false,
            last: None,
            acc: None,
            pass: 1,
            picture: None,
            shown: Vec::new(),
            spare: None,
            stats: FrameStats::default(),
            technique: 0,
            split: false,
            flip: None,
            refined: false,
        };
        view.shot_at(window)?;
        Ok(view)
    }

    /// The last picture composed.
    pub fn picture(&self) -> Option<&RgbImage> {
        self.picture.as_ref()
    }

    /// The window's size.
    pub fn window(&self) -> (u32, u32) {
        self.window
    }

    /// Sets the resolution factor used while moving (with `adapt` off, it stays).
    pub fn set_scale(&mut self, scale: f64) {
        self.scale = scale.clamp(0.05, 1.0);
    }

    /// Applies one input; says what the window layer must do, if anything.
    pub fn input(&mut self, input: Input) -> Option<Request> {
        match input {
            Input::Hold(key, seconds) => {
                if let Action::Steer(yaw, pitch) = controls::action(key) {
                    self.flight.steer((yaw * seconds, pitch * seconds));
                }
                None
            }
            Input::Drag(dx, dy) => {
                let k = flight::LOOK_PER_PIXEL;
                self.flight.look_by((-dx * k, -dy * k));
                None
            }
            Input::Wheel(notches) => {
                self.flight.step_speed(notches.round() as i32);
                None
            }
            Input::Press(key) => self.act(controls::action(key)),
        }
    }

    fn act(&mut self, action: Action) -> Option<Request> {
        let mut effects = self.scene.effects();
        match action {
            Action::Steer(..) => {}
            Action::Speed(steps) => self.flight.step_speed(steps),
            Action::Pause => match &mut self.playing {
                Some(p) => p.running = !p.running,
                None => self.flight.running = !self.flight.running,
            },
            Action::Toggle(effect) => {
                let flag = match effect {
                    Effect::Aberration => &mut effects.aberration,
                    Effect::Headlight => &mut effects.headlight,
                    Effect::Doppler => &mut effects.doppler,
                    Effect::LightTravelTime => &mut effects.light_travel_time,
                };
                *flag = !*flag;
                self.scene.set_effects(effects);
            }
            Action::LookBack => self.flight.look = (std::f64::consts::PI, 0.0),
            Action::LookAhead => self.flight.look = (0.0, 0.0),
            Action::Rate(factor) => self.flight.rate *= factor,
            Action::Journey => {
                self.playing = match (self.playing, self.journey) {
                    (None, Some(_)) => Some(Playing {
                        time: 0.0,
                        running: true,
                    }),
                    _ => None,
                };
            }
            Action::Scrub(seconds) => {
                if let (Some(p), Some(j)) = (&mut self.playing, self.journey) {
                    p.time = (p.time + seconds).clamp(0.0, j.duration);
                }
            }
            Action::Still => return Some(Request::Still),
            Action::SceneFile => return Some(Request::SceneFile),
            Action::Technique(step) => {
                // Cycles both ways (without the lab there is one technique).
                let n = TECHNIQUE_COUNT as i64;
                self.technique = (self.technique as i64 + step as i64).rem_euclid(n) as usize;
                self.flip = None;
                self.picture = None;
                self.last = None;
            }
            Action::Split => {
                self.split = !self.split && TECHNIQUE_COUNT > 1;
                self.flip = None;
                self.picture = None;
                self.last = None;
            }
            Action::Help => {
                self.help = !self.help;
                // Shown at once, even on a converged view.
                self.picture = None;
            }
            Action::Quit => return Some(Request::Quit),
        }
        None
    }

    /// Lets `seconds` of the user's time pass: the flight's clock, or the journey's.
    pub fn advance(&mut self, seconds: f64) {
        match (&mut self.playing, self.journey) {
            (Some(p), Some(j)) if p.running => {
                p.time = (p.time + seconds).min(j.duration);
                p.running = p.time < j.duration;
            }
            (Some(_), _) => {}
            (None, _) => self.flight.advance(seconds),
        }
    }

    /// The view as a shot of `size`: the journey's traveller while it plays, else the flight.
    fn shot_at(&self, (width, height): (u32, u32)) -> Result<Shot> {
        let bad = |message: String| Error::Option {
            option: "view",
            message,
        };
        let mut base = self.scene.clone();
        base.set_size(width, height).map_err(bad)?;
        match (self.playing, self.journey) {
            (Some(p), Some(j)) => j.shot_at(&base, p.time, base.settings().seed).map_err(bad),
            _ => self.flight.shot(&base).map_err(bad),
        }
    }

    /// The view at the scene's full size and samples: what a still of it renders.
    pub fn still_shot(&self) -> Result<Shot> {
        let cam = self.scene.camera();
        self.shot_at((cam.width, cam.height))
    }

    /// The world this viewer shows.
    pub fn world(&self) -> &'w World {
        self.world
    }

    /// Renders the next frame and composes it with the HUD (and help) at the window's size.
    /// Returns `None` once the view has every sample and nothing changed: there is nothing
    /// new to show, and the window layer can wait for input.
    pub fn frame(&mut self) -> Result<Option<&RgbImage>> {
        if let (Some(p), Some(j)) = (self.playing, self.journey)
            && j.views.len() > 1
        {
            return self.journey_frame(j, p.time);
        }
        if self.technique != 0 || self.split {
            return self.technique_frame();
        }
        match self.plan()? {
            Some(pass) => {
                let rendered = run(self.world, pass, &AtomicBool::new(false))?;
                Ok(self.show(rendered))
            }
            None => Ok(None),
        }
    }

    /// Whether frames are panels (techniques, a journey's views), which [`Viewer::frame`]
    /// renders in place; otherwise the window layer may render [`Viewer::plan`]'s passes on
    /// another thread ([`run`]) and keep reading input meanwhile.
    pub fn panels(&self) -> bool {
        let journey_views =
            self.playing.is_some() && self.journey.is_some_and(|j| j.views.len() > 1);
        journey_views || self.technique != 0 || self.split
    }

    /// The next ground-truth frame's work: a moving frame (reduced size, 1 spp) if the view
    /// changed since the last frame shown, else the next refinement pass; `None` once the view
    /// has all its samples.
    pub fn plan(&mut self) -> Result<Option<Pass>> {
        let key = self.shot_at(self.window)?;
        if self.last.as_ref() == Some(&key) {
            let spp = key.settings().spp;
            let acc = self
                .acc
                .take()
                .unwrap_or_else(|| Accumulation::new(self.window.0, self.window.1));
            if acc.min_samples() >= spp && self.picture.is_some() {
                self.acc = Some(acc);
                return Ok(None);
            }
            let reached = (acc.min_samples() + self.pass).min(spp);
            return Ok(Some(Pass {
                shot: key.clone(),
                key,
                acc,
                spp: reached,
                pass: self.pass,
                moving: false,
                spare: None,
            }));
        }
        self.acc = None;
        self.pass = 1;
        let small = self.reduced(&key)?;
        Ok(Some(Pass {
            shot: small,
            key,
            acc: Accumulation::new(0, 0),
            spp: 1,
            pass: 1,
            moving: true,
            spare: self.spare.take(),
        }))
    }

    /// Takes a pass [`run`] rendered: keeps its samples, adapts the sizes, composes the picture
    /// with the HUD. A pass that was stopped (the user changed the view) is dropped: `None`.
    pub fn show(&mut self, r: Rendered) -> Option<&RgbImage> {
        if r.stopped {
            return None;
        }
        let took = Duration::from_secs_f64(r.seconds);
        if r.pass.moving {
            self.adapt_scale(took);
        } else {
            // Passes grow while they fit in a quarter of the frame-time target: a key pressed
            // while the view refines waits at most that long to be read.
            if took < self.target / 4 {
                self.pass = (self.pass * 2).min(64);
            } else if self.pass > 1 {
                self.pass /= 2;
            }
        }
        let film = &r.film;
        self.stats.rays = r.rays;
        self.stats.seconds = r.seconds;
        self.stats.size = (film.width, film.height);
        self.stats.spp = if r.pass.moving {
            // Every pixel of a moving frame has its one sample: no pass over the film.
            1
        } else {
            // In parallel, as the frame's serial part waits for it.
            film.samples.par_iter().copied().min().unwrap_or(0)
        };
        self.stats.doppler = doppler_range(film);
        let fps = 1.0 / r.seconds.max(1e-6);
        self.stats.fps = if self.stats.fps > 0.0 {
            0.8 * self.stats.fps + 0.2 * fps
        } else {
            fps
        };
        // The last picture's memory for this one's pixels.
        let bytes = self
            .picture
            .take()
            .map(RgbImage::into_raw)
            .unwrap_or_default();
        let picture = self.compose(film, &r.pass.key, bytes);
        if r.pass.moving {
            self.spare = Some(r.film);
        } else {
            self.acc = Some(r.pass.acc);
        }
        self.last = Some(r.pass.key);
        Some(&*self.picture.insert(picture))
    }

    /// The technique shown, as `terrell compare` names it.
    pub fn technique_label(&self) -> String {
        #[cfg(feature = "lab")]
        if self.technique != 0 {
            return split::technique(self.technique).label();
        }
        "ground truth".into()
    }

    /// The mean FLIP of the split screen's last frame.
    pub fn flip(&self) -> Option<f64> {
        self.flip
    }

    /// `shot` as a moving frame renders it: its size times the scale, at 1 spp.
    fn reduced(&self, shot: &Shot) -> Result<Shot> {
        let side = |n: u32| ((n as f64 * self.scale).round() as u32).clamp(1, n);
        let cam = shot.camera();
        let mut small = shot.clone();
        small
            .set_size(side(cam.width), side(cam.height))
            .and_then(|s| s.set_spp(1))
            .map_err(|message| Error::Option {
                option: "view",
                message,
            })?;
        Ok(small)
    }

    /// Moves the scale toward the size whose frame takes the target time (rays ∝ scale²).
    fn adapt_scale(&mut self, took: Duration) {
        if !self.adapt {
            return;
        }
        let ratio = self.target.as_secs_f64() / took.as_secs_f64().max(1e-4);
        let next = self.scale * ratio.sqrt().clamp(0.7, 1.3);
        self.scale = next.clamp(0.1, 1.0);
    }

    /// The film shown at the window's size (nearest pixel), with the HUD and the help.
    fn compose(&mut self, film: &Film, shot: &Shot, bytes: Vec<u8>) -> RgbImage {
        let display = &shot.settings().display;
        let small = output::display_image_reusing(film, display, &mut self.shown, bytes);
        let (w, h) = self.window;
        let mut picture = if small.dimensions() == (w, h) {
            small
        } else {
            image::imageops::resize(&small, w, h, image::imageops::FilterType::Nearest)
        };
        let lines = hud::lines(self, shot);
        hud::draw(&mut picture, &lines, self.help.then(controls::help_lines));
        picture
    }

    /// The journey's clock while it plays: (time, duration), s.
    pub fn journey_time(&self) -> Option<(f64, f64)> {
        match (self.playing, self.journey) {
            (Some(p), Some(j)) => Some((p.time, j.duration)),
            _ => None,
        }
    }
}

/// How many techniques `T` cycles through (the ground truth alone without the lab).
#[cfg(feature = "lab")]
const TECHNIQUE_COUNT: usize = crate::techniques::viewer_cycle_len();
#[cfg(not(feature = "lab"))]
const TECHNIQUE_COUNT: usize = 1;

/// The smallest and largest Doppler factor over the film's pixels (in parallel, as every
/// frame's serial part waits for it; min and max do not depend on the order).
fn doppler_range(film: &Film) -> (f32, f32) {
    let empty = (f32::INFINITY, 0.0f32);
    let join = |a: (f32, f32), b: (f32, f32)| (a.0.min(b.0), a.1.max(b.1));
    film.doppler
        .par_iter()
        .filter(|d| d.is_finite() && **d > 0.0)
        .fold(|| empty, |r, &d| join(r, (d, d)))
        .reduce(|| empty, join)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The HUD's range of D: the least and greatest positive finite factor, whatever else the
    /// film holds (sky pixels with no factor, NaN), over enough pixels to split the work.
    #[test]
    fn the_doppler_range_takes_positive_finite_factors() {
        let mut film = Film::new(300, 200);
        for (i, d) in film.doppler.iter_mut().enumerate() {
            *d = 1.0 + (i % 977) as f32 / 1000.0;
        }
        film.doppler[12_345] = 0.25;
        film.doppler[54_321] = 7.5;
        film.doppler[3] = f32::NAN;
        film.doppler[4] = f32::INFINITY;
        film.doppler[5] = 0.0;
        film.doppler[6] = -2.0;
        assert_eq!(doppler_range(&film), (0.25, 7.5));
        film.doppler.iter_mut().for_each(|d| *d = f32::NAN);
        assert_eq!(doppler_range(&film), (f32::INFINITY, 0.0));
    }
}
