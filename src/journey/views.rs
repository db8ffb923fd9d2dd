//! Several views of one journey frame, as the thesis's monitors showed them: the traveller's
//! view, a rear view, and static observers watching the traveller's model fly past (a moving
//! object on the journey's world line, seen with light-travel time) — rendered to separate
//! files or composited side by side (the thesis's split screen, multi-monitor walls).

use super::Journey;
use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::relativity::Boost;
use crate::relativity::worldline::{Keyframe, WorldLine};
use crate::shot::{Shot, Visible};
use glam::{DMat3, DVec3};

/// One view of a journey frame.
#[derive(Clone, Debug, PartialEq)]
pub enum View {
    /// The traveller looking ahead (along the velocity, or at the journey's `look_at`).
    Traveller,
    /// The traveller looking back.
    Rear,
    /// A camera at rest at `position` with vertical field of view `fov_deg` (default: the
    /// scene's), looking at `look_at`, or, without one, at where the traveller is *seen* from
    /// there (its retarded position), so that the model stays in view.
    Observer {
        position: DVec3,
        look_at: Option<DVec3>,
        fov_deg: Option<f64>,
    },
}

impl View {
    /// A name for files: `traveller`, `rear`, `observer`.
    pub fn name(&self) -> &'static str {
        match self {
            View::Traveller => "traveller",
            View::Rear => "rear",
            View::Observer { .. } => "observer",
        }
    }
}

/// How a frame's views are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Layout {
    /// One image per view: `frame_NNNN_<view>.png`.
    #[default]
    Separate,
    /// All views in a row in one image `frame_NNNN.png` (the thesis's split screen; three
    /// 1920 × 1200 views make a 5760 × 1200 wall).
    SideBySide,
}

/// The world line of the traveller's model: the journey's path sampled at `samples` instants
/// of world time from the start to `t_end` (light-travel units), joined by inertial pieces, at
/// rest at the start before it and coasting on after.
pub fn model_world_line(j: &Journey, t_end: f64, samples: usize) -> Option<WorldLine> {
    let c = j.profile.speed_of_light();
    let at = |t_light: f64| {
        let i = j.profile.at_world_time(t_light / c);
        j.path.at(i.distance).0
    };
    let n = samples.max(2);
    let mut keys: Vec<Keyframe> = (0..=n)
        .map(|k| {
            let t = t_end * k as f64 / n as f64;
            Keyframe {
                t: j.start_time + t,
                position: at(t),
            }
        })
        .collect();
    // Coast on for as long again, so that observers see the model keep moving.
    let last = *keys.last()?;
    let v = (last.position - keys[keys.len() - 2].position) / (t_end / n as f64);
    keys.push(Keyframe {
        t: last.t + 10.0 * t_end,
        position: last.position + v * (10.0 * t_end),
    });
    WorldLine::keyframed(&keys)
}

/// Where the journey's traveller is seen from `position` at world time `t` (light-travel
/// units): the path point whose light, leaving at t_e = t − |x(t_e) − position|, arrives then.
/// The fixed-point iteration contracts because the traveller is slower than light.
fn retarded_position(j: &Journey, position: DVec3, t: f64) -> DVec3 {
    let c = j.profile.speed_of_light();
    let x_at = |t_light: f64| {
        let i = j
            .profile
            .at_world_time(((t_light - j.start_time) / c).max(0.0));
        j.path.at(i.distance).0
    };
    let mut t_e = t;
    for _ in 0..200 {
        let next = t - (x_at(t_e) - position).length();
        if (next - t_e).abs() < 1e-12 * (1.0 + t.abs()) {
            break;
        }
        t_e = next;
    }
    x_at(t_e)
}

impl Journey {
    /// The shot of view `view` of frame `k`: the frame's shot ([`Journey::shot`]) seen from the
    /// view's camera; observers see the traveller's model, the traveller's own views do not.
    pub fn view_shot(&self, base: &Shot, k: u32, view: &View) -> Result<Shot> {
        let seed = base.settings().seed.wrapping_add(k as u64);
        self.view_shot_at(base, self.time_of(k), seed, view)
            .map_err(|message| Error::Option {
                option: "journey.view",
                message: format!("frame {k}, {} view: {message}", view.name()),
            })
    }

    /// [`Journey::view_shot`] at any `time` since the start (s, as the spacing says), with
    /// `seed`: the viewer plays a journey's views in real time.
    pub fn view_shot_at(
        &self,
        base: &Shot,
        time: f64,
        seed: u64,
        view: &View,
    ) -> std::result::Result<Shot, String> {
        let mut shot = self.shot_at(base, time, seed)?;
        let mut camera = shot.camera().clone();
        let mut observer = shot.observer();
        match view {
            View::Traveller => {}
            View::Rear => {
                // Turned around about its up axis (the boost, a velocity, is unchanged).
                let m = camera.observer_from_camera;
                camera.observer_from_camera = DMat3::from_cols(-m.x_axis, m.y_axis, -m.z_axis);
            }
            View::Observer {
                position,
                look_at,
                fov_deg,
            } => {
                let target = look_at
                    .unwrap_or_else(|| retarded_position(self, *position, shot.camera_time()));
                camera.position = *position;
                if let Some(m) = Camera::look_at(*position, target, DVec3::Y) {
                    camera.observer_from_camera = m;
                }
                if let Some(f) = fov_deg {
                    camera.tan_half_fov = (f.to_radians() * 0.5).tan();
                }
                observer = Boost::IDENTITY;
            }
        }
        let visible = Visible {
            traveller_model: matches!(view, View::Observer { .. }),
            ..shot.visible()
        };
        shot.set_camera(camera)?
            .set_observer(observer)
            .set_visible(visible);
        Ok(shot)
    }
}
