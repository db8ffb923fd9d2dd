//! The viewer's flight: where the observer is, where it moves and where it looks, how fast,
//! and the two clocks. Pure state and arithmetic, no window: input moves it, and [`Flight::shot`]
//! turns it into the [`Shot`] the renderer takes.
//!
//! Distances are scene units and the clock is kept in light-travel units (scene units, c = 1),
//! as the renderer keeps camera time. The *flight rate* says how many scene units light travels
//! per second of the user's time: the scene's speed of light when the scene slows it (the
//! thesis's walkable c), else a pace that crosses the scene in seconds. The image at a given β
//! does not depend on it; only how fast the flight and the world's clock run.

use crate::camera::Camera;
use crate::relativity::Boost;
use crate::shot::Shot;
use glam::{DMat3, DVec3};

/// The speeds the wheel and +/− step through, as 1 − β: tenths up to 0.9, then one more nine
/// per step (0.99, 0.999, …), the steps that make sense near c. Kept as 1 − β so that the
/// fastest are exact (docs/physics.md §4.1).
pub const SPEEDS: [f64; 16] = [
    1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7,
];

/// Steering rate of the heading and pitch keys, radians per second held.
pub const TURN_RATE: f64 = std::f64::consts::FRAC_PI_4;

/// Look rate of a mouse drag, radians per pixel.
pub const LOOK_PER_PIXEL: f64 = 0.005;

/// Pitch is kept this far from straight up or down, so the view's "up" stays defined.
const PITCH_LIMIT: f64 = 1.5;

#[derive(Clone, Debug, PartialEq)]
pub struct Flight {
    /// The observer's world position, scene units.
    pub position: DVec3,
    /// The direction of motion: yaw about +Y and pitch, radians (0, 0: along −Z).
    pub heading: (f64, f64),
    /// Where the camera looks, relative to the heading: yaw and pitch, radians.
    pub look: (f64, f64),
    /// Index into [`SPEEDS`].
    pub speed: usize,
    /// World time of the camera event, light-travel units (as [`Shot::camera_time`]).
    pub world_time: f64,
    /// The traveller's proper time since the viewer opened, light-travel units.
    pub proper_time: f64,
    /// Whether the clock runs (the observer moves, the world's objects move).
    pub running: bool,
    /// Scene units light travels per second of the user's time.
    pub rate: f64,
}

fn yaw_pitch(forward: DVec3) -> (f64, f64) {
    (
        f64::atan2(-forward.x, -forward.z),
        forward.y.clamp(-1.0, 1.0).asin(),
    )
}

fn rotation((yaw, pitch): (f64, f64)) -> DMat3 {
    Camera::euler(yaw, pitch, 0.0)
}

impl Flight {
    /// The flight `shot` starts from: its camera's place and view, its observer's heading and
    /// the nearest speed step, its camera time, the clock stopped. `speed_of_light` is the
    /// scene's (scene units per second); see the module's note on the rate.
    pub fn from_shot(shot: &Shot, speed_of_light: f64) -> Flight {
        let cam = shot.camera();
        let forward = -cam.observer_from_camera.z_axis;
        let observer = shot.observer();
        let heading_dir = if observer.is_identity() {
            forward
        } else {
            observer.axis()
        };
        let heading = yaw_pitch(heading_dir);
        let local = rotation(heading).transpose() * forward;
        let omb = observer.one_minus_beta();
        let speed = (0..SPEEDS.len())
            .min_by(|&a, &b| {
                let d = |i: usize| (SPEEDS[i].ln() - omb.ln()).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(0);
        let rate = if speed_of_light < 1e5 {
            speed_of_light
        } else {
            // A physical c (metres): cross the distance to the origin in a couple of seconds.
            cam.position.length().max(1.0) * 0.5
        };
        Flight {
            position: cam.position,
            heading,
            look: yaw_pitch(local),
            speed,
            world_time: shot.camera_time(),
            proper_time: 0.0,
            running: false,
            rate,
        }
    }

    /// The unit direction of motion, world frame.
    pub fn heading_dir(&self) -> DVec3 {
        rotation(self.heading) * DVec3::NEG_Z
    }

    /// The camera's orientation: the heading, then the look relative to it.
    pub fn orientation(&self) -> DMat3 {
        rotation(self.heading) * rotation(self.look)
    }

    /// 1 − β of the current speed step.
    pub fn one_minus_beta(&self) -> f64 {
        SPEEDS[self.speed]
    }

    /// The observer's motion relative to the world.
    pub fn observer(&self) -> Boost {
        let omb = self.one_minus_beta();
        if omb >= 1.0 {
            return Boost::IDENTITY;
        }
        Boost::from_one_minus_beta(self.heading_dir(), omb).unwrap_or(Boost::IDENTITY)
    }

    /// One step faster (`+1`) or slower (`−1`), within [`SPEEDS`].
    pub fn step_speed(&mut self, steps: i32) {
        let i = self.speed as i64 + steps as i64;
        self.speed = i.clamp(0, SPEEDS.len() as i64 - 1) as usize;
    }

    /// Turns the heading by `(yaw, pitch)` radians.
    pub fn steer(&mut self, (yaw, pitch): (f64, f64)) {
        self.heading.0 += yaw;
        self.heading.1 = (self.heading.1 + pitch).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Turns the view relative to the heading by `(yaw, pitch)` radians.
    pub fn look_by(&mut self, (yaw, pitch): (f64, f64)) {
        self.look.0 += yaw;
        self.look.1 = (self.look.1 + pitch).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Lets `seconds` of the user's time pass, if the clock runs: world time advances by
    /// `rate · seconds` light-travel units, the observer by β times that along its heading,
    /// its proper time by that over γ (docs/physics.md §5.5: dτ = dt/γ).
    pub fn advance(&mut self, seconds: f64) {
        if !(self.running && seconds > 0.0 && seconds.is_finite()) {
            return;
        }
        let dt = self.rate * seconds;
        let observer = self.observer();
        self.world_time += dt;
        self.position += self.heading_dir() * (observer.beta() * dt);
        self.proper_time += dt / observer.gamma();
    }

    /// `base` seen from this flight: its camera placed and turned, its observer moving, its
    /// camera time the flight's world time. Size, effects and settings stay `base`'s.
    pub fn shot(&self, base: &Shot) -> Result<Shot, String> {
        let camera = Camera {
            position: self.position,
            observer_from_camera: self.orientation(),
            ..base.camera().clone()
        };
        let mut shot = base.clone();
        shot.set_camera(camera)?
            .set_camera_time(self.world_time)?
            .set_observer(self.observer());
        Ok(shot)
    }
}
