//! Journeys: the observer travels along a path, accelerating, and a frame is rendered at each
//! of evenly spaced instants of world time or of the traveller's proper time.
//!
//! Each frame uses the observer's instantaneous comoving frame — position and 4-velocity at
//! that event — which is exact for an accelerating observer (physics.md §5.5): the image at an
//! event depends only on the light arriving there and on the camera's velocity there. The
//! camera looks along the velocity (or at a fixed target) and moves along it.

pub mod kinematics;
pub mod path;
pub mod views;

use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::output;
use crate::relativity::Boost;
use crate::scene::Scene;
use glam::DVec3;
use kinematics::{Instant, Kinematics};
use path::Path;
use std::ops::Range;
use std::path::PathBuf;

/// How frames are spaced in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spacing {
    /// Evenly in world (scene-frame) time.
    WorldTime,
    /// Evenly in the traveller's proper time, dτ = dt/γ.
    ProperTime,
}

/// A journey through the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Journey {
    pub path: Path,
    pub profile: Kinematics,
    pub frames: u32,
    pub spacing: Spacing,
    /// Time covered by the frames, s (world or proper, as `spacing` says).
    pub duration: f64,
    /// Where the camera looks; `None`: along the velocity.
    pub look_at: Option<DVec3>,
    /// Keyed look-at targets (world time since the start, s; point), linearly interpolated
    /// and held before the first and after the last; used when not empty.
    pub look_keys: Vec<(f64, DVec3)>,
    /// World time of the first frame, light-travel units (the scene's camera time).
    pub start_time: f64,
    /// The views of each frame (the traveller's alone by default) and how they are written.
    pub views: Vec<views::View>,
    pub layout: views::Layout,
}

/// The observer at one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameState {
    pub instant: Instant,
    pub position: DVec3,
    /// Unit direction of motion.
    pub direction: DVec3,
}

impl Journey {
    /// World time of the last frame since the start, light-travel units.
    pub fn end_time(&self) -> f64 {
        self.state(self.frames.saturating_sub(1)).instant.world_time * self.profile.speed_of_light()
    }

    /// The instant of frame `k`: times k·duration/(frames − 1).
    pub fn state(&self, k: u32) -> FrameState {
        let time = if self.frames > 1 {
            self.duration * k as f64 / (self.frames - 1) as f64
        } else {
            0.0
        };
        let instant = match self.spacing {
            Spacing::WorldTime => self.profile.at_world_time(time),
            Spacing::ProperTime => self.profile.at_proper_time(time),
        };
        let (position, direction) = self.path.at(instant.distance);
        FrameState {
            instant,
            position,
            direction,
        }
    }

    /// Puts the scene's observer at frame `k`: position, orientation, velocity, and the seed
    /// `base_seed + k`, so a frame renders the same alone as in a full run.
    pub fn apply(&self, scene: &mut Scene, k: u32, base_seed: u64) {
        let s = self.state(k);
        scene.camera.position = s.position;
        // The camera event's time, for moving objects (world time in light-travel units).
        scene.camera_time = self.start_time + s.instant.world_time * self.profile.speed_of_light();
        // The view direction is built from directions, not from `position + direction`: far
        // along a journey (1e17 m at γ = 100 under 1 g) adding a unit vector is lost to rounding.
        let target = match self.look_keys.as_slice() {
            [] => self.look_at,
            keys => Some(interpolate(keys, s.instant.world_time)),
        };
        let view = match target {
            Some(target) => (target - s.position).try_normalize().unwrap_or(s.direction),
            None => s.direction,
        };
        let up = if view.y.abs() > 0.99 {
            DVec3::Z
        } else {
            DVec3::Y
        };
        if let Some(m) = Camera::look_at(DVec3::ZERO, view, up) {
            scene.camera.observer_from_camera = m;
        }
        // Slowed light: the frame's speed of light (β = v/c already holds it).
        scene.speed_of_light = self.profile.speed_of_light_at(s.instant.world_time);
        scene.observer = if s.instant.rapidity > 0.0 {
            Boost::from_rapidity(s.direction, s.instant.rapidity).unwrap_or(Boost::IDENTITY)
        } else {
            Boost::IDENTITY
        };
        scene.settings.seed = base_seed.wrapping_add(k as u64);
    }
}

/// The point of `keys` (times increasing) at time `t`, linear between keys, held outside.
fn interpolate(keys: &[(f64, DVec3)], t: f64) -> DVec3 {
    let i = keys.partition_point(|k| k.0 <= t);
    match (i.checked_sub(1).map(|j| keys[j]), keys.get(i)) {
        (Some((ta, a)), Some(&(tb, b))) => a.lerp(b, (t - ta) / (tb - ta)),
        (Some((_, a)), None) => a,
        (None, Some(&(_, b))) => b,
        (None, None) => DVec3::ZERO,
    }
}

/// What one call of [`animate`] did with a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum FrameOutcome {
    Rendered(PathBuf),
    /// Already on disk (resumed runs skip finished frames).
    Skipped(PathBuf),
}

/// Renders frames `range` of the scene's journey into `dir` as `frame_NNNN.png` (and `.exr`
/// with `exr`), skipping frames whose files exist unless `force`. Frames are rendered one
/// after the other, each in parallel; `done(k, outcome)` is called after each.
pub fn animate(
    scene: &mut Scene,
    range: Range<u32>,
    dir: &std::path::Path,
    exr: bool,
    force: bool,
    done: &dyn Fn(u32, &FrameOutcome),
) -> Result<Vec<FrameOutcome>> {
    let journey = scene.journey.clone().ok_or_else(|| Error::Option {
        option: "animate",
        message: format!("the scene {:?} has no [journey] to animate", scene.name),
    })?;
    if range.end > journey.frames || range.start >= range.end {
        return Err(Error::Option {
            option: "--frames",
            message: format!(
                "must be a non-empty range within 0..{}, found {range:?}",
                journey.frames
            ),
        });
    }
    let base_seed = scene.settings.seed;
    let mut outcomes = Vec::new();
    let single = journey.views.len() <= 1
        && journey
            .views
            .first()
            .is_none_or(|v| *v == views::View::Traveller);
    for k in range {
        let outcome = if single {
            single_view_frame(scene, &journey, k, dir, exr, force, base_seed)?
        } else {
            views_frame(scene, &journey, k, dir, exr, force, base_seed)?
        };
        done(k, &outcome);
        outcomes.push(outcome);
    }
    scene.settings.seed = base_seed;
    Ok(outcomes)
}

/// Frame `k` of the traveller's view alone: `frame_NNNN.png` (and `.exr`).
fn single_view_frame(
    scene: &mut Scene,
    journey: &Journey,
    k: u32,
    dir: &std::path::Path,
    exr: bool,
    force: bool,
    base_seed: u64,
) -> Result<FrameOutcome> {
    let png = dir.join(format!("frame_{k:04}.png"));
    let exr_path = png.with_extension("exr");
    if !force && png.exists() && (!exr || exr_path.exists()) {
        return Ok(FrameOutcome::Skipped(png));
    }
    journey.apply(scene, k, base_seed);
    let film = crate::render(scene, &|_, _| {})?;
    write_frame(scene, journey, k, &film, &png, exr.then_some(&exr_path))?;
    Ok(FrameOutcome::Rendered(png))
}

/// Frame `k` with several views: one image per view (`frame_NNNN_<view>.png`, numbered when
/// a kind repeats) or all side by side (`frame_NNNN.png`).
fn views_frame(
    scene: &mut Scene,
    journey: &Journey,
    k: u32,
    dir: &std::path::Path,
    exr: bool,
    force: bool,
    base_seed: u64,
) -> Result<FrameOutcome> {
    let names = view_names(&journey.views);
    let pngs: Vec<PathBuf> = match journey.layout {
        views::Layout::SideBySide => vec![dir.join(format!("frame_{k:04}.png"))],
        views::Layout::Separate => names
            .iter()
            .map(|n| dir.join(format!("frame_{k:04}_{n}.png")))
            .collect(),
    };
    let done = pngs
        .iter()
        .all(|p| p.exists() && (!exr || p.with_extension("exr").exists()));
    if !force && done {
        return Ok(FrameOutcome::Skipped(pngs[0].clone()));
    }
    let films: Vec<crate::render::Film> = journey
        .views
        .iter()
        .map(|v| views::render_view(scene, journey, k, v, base_seed))
        .collect();
    let films = match journey.layout {
        views::Layout::SideBySide => vec![views::side_by_side(&films)],
        views::Layout::Separate => films,
    };
    journey.apply(scene, k, base_seed);
    for (film, png) in films.iter().zip(&pngs) {
        let exr_path = png.with_extension("exr");
        write_frame(scene, journey, k, film, png, exr.then_some(&exr_path))?;
    }
    Ok(FrameOutcome::Rendered(pngs[0].clone()))
}

/// File names of views: their kind, numbered from the second of a kind on (`observer2`).
pub fn view_names(views: &[views::View]) -> Vec<String> {
    let mut seen = std::collections::HashMap::new();
    views
        .iter()
        .map(|v| {
            let n = seen.entry(v.name()).or_insert(0);
            *n += 1;
            if *n == 1 {
                v.name().to_owned()
            } else {
                format!("{}{n}", v.name())
            }
        })
        .collect()
}

/// Writes one frame's PNG and, if asked, its EXR with the frame's times in the header.
fn write_frame(
    scene: &Scene,
    journey: &Journey,
    k: u32,
    film: &crate::render::Film,
    png: &std::path::Path,
    exr: Option<&PathBuf>,
) -> Result<()> {
    output::write_png(film, &scene.settings.display, png)?;
    if let Some(exr_path) = exr {
        let mut meta = scene.metadata();
        let s = journey.state(k);
        meta.push(("frame".into(), k.to_string()));
        meta.push((
            "journey.world_time".into(),
            format!("{:.17e}", s.instant.world_time),
        ));
        meta.push((
            "journey.proper_time".into(),
            format!("{:.17e}", s.instant.proper_time),
        ));
        output::write_exr(film, &meta, exr_path)?;
    }
    Ok(())
}

/// Tiles `count` evenly spaced frames of `dir` (0 … frames − 1) into `dir/sheet.png`, two to a
/// row, for looking at a journey at a glance.
pub fn contact_sheet(dir: &std::path::Path, frames: u32, count: u32) -> Result<PathBuf> {
    contact_sheet_of(dir, frames, count, "")
}

/// The file suffix of the frames that sheets and videos are made of: none for one image per
/// frame, `_<first view>` when views are written separately.
pub fn frame_suffix(journey: &Journey) -> String {
    let several = journey.views.len() > 1;
    match (several, journey.layout) {
        (true, views::Layout::Separate) => format!("_{}", view_names(&journey.views)[0]),
        _ => String::new(),
    }
}

/// [`contact_sheet`] of the frames `frame_NNNN<suffix>.png`.
pub fn contact_sheet_of(
    dir: &std::path::Path,
    frames: u32,
    count: u32,
    suffix: &str,
) -> Result<PathBuf> {
    let count = count.clamp(1, frames.max(1));
    let pick = |i: u32| {
        if count > 1 {
            i * (frames - 1) / (count - 1)
        } else {
            0
        }
    };
    let mut tiles = Vec::new();
    for i in 0..count {
        let path = dir.join(format!("frame_{:04}{suffix}.png", pick(i)));
        let img = image::open(&path)
            .map_err(|e| Error::file(&path, format!("cannot read the frame: {e}")))?;
        tiles.push(img.to_rgb8());
    }
    let sheet = crate::gallery::sheet(&tiles);
    let path = dir.join("sheet.png");
    output::write_atomically(&path, |tmp| {
        sheet
            .save_with_format(tmp, image::ImageFormat::Png)
            .map_err(|e| e.to_string())
    })?;
    Ok(path)
}
