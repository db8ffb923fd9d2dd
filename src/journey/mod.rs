//! Journeys: the observer travels along a path, accelerating, and a frame is rendered at each
//! of evenly spaced instants of world time or of the traveller's proper time.
//!
//! Each frame uses the observer's instantaneous comoving frame — position and 4-velocity at
//! that event — which is exact for an accelerating observer (docs/physics.md §5.5): the image at an
//! event depends only on the light arriving there and on the camera's velocity there. The
//! camera looks along the velocity (or at a fixed target) and moves along it.

pub mod kinematics;
pub mod path;
pub mod views;

use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::relativity::Boost;
use crate::shot::Shot;
use glam::DVec3;
use kinematics::{Instant, Kinematics};
use path::Path;

/// How frames are spaced in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

    /// The time of frame `k`: k·duration/(frames − 1), s (world or proper, as `spacing` says).
    pub fn time_of(&self, k: u32) -> f64 {
        if self.frames > 1 {
            self.duration * k as f64 / (self.frames - 1) as f64
        } else {
            0.0
        }
    }

    /// The instant of frame `k`.
    pub fn state(&self, k: u32) -> FrameState {
        self.state_at(self.time_of(k))
    }

    /// The observer at `time` since the start, s (world or proper time, as `spacing` says):
    /// any instant, not only a frame's (the viewer plays a journey in real time).
    pub fn state_at(&self, time: f64) -> FrameState {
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

    /// The shot of frame `k` from `base` (which gives the image size, effects and settings):
    /// the traveller's position, orientation and velocity at that instant, the camera event's
    /// time, and the seed `base seed + k`, so a frame renders the same alone as in a full run.
    pub fn shot(&self, base: &Shot, k: u32) -> Result<Shot> {
        let seed = base.settings().seed.wrapping_add(k as u64);
        self.shot_at(base, self.time_of(k), seed)
            .map_err(|message| Error::Option {
                option: "journey",
                message: format!("frame {k}: {message}"),
            })
    }

    /// The shot at `time` since the start (as [`Journey::state_at`]) with `seed`.
    pub fn shot_at(&self, base: &Shot, time: f64, seed: u64) -> std::result::Result<Shot, String> {
        let s = self.state_at(time);
        let mut camera = base.camera().clone();
        camera.position = s.position;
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
            camera.observer_from_camera = m;
        }
        let observer = if s.instant.rapidity > 0.0 {
            Boost::from_rapidity(s.direction, s.instant.rapidity).unwrap_or(Boost::IDENTITY)
        } else {
            Boost::IDENTITY
        };
        let mut shot = base.clone();
        shot.set_camera(camera)?
            // The camera event's time, for moving objects (world time in light-travel units).
            .set_camera_time(
                self.start_time + s.instant.world_time * self.profile.speed_of_light(),
            )?
            .set_observer(observer)
            .set_seed(seed);
        Ok(shot)
    }

    /// The speed of light at frame `k`, scene units per second: the thesis's slowed light
    /// changes it along the journey (β = v/c already holds it).
    pub fn speed_of_light_at(&self, k: u32) -> f64 {
        self.profile
            .speed_of_light_at(self.state(k).instant.world_time)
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
