//! The pinhole camera, in the observer's own (moving) frame S'.
//!
//! The camera's axes are the world axes carried over by the pure boost: a pure boost does not
//! rotate the spatial axes, so "look at the tower" means "point the camera, in its own frame,
//! along the direction in which the tower lies in the *world* frame". At speed the tower then
//! appears displaced toward the direction of motion (aberration), as it should. Rays are built
//! in f64 (docs/physics.md §4.3).

use crate::relativity::ObserverDir;
use glam::{DMat3, DVec3};

/// A pinhole camera at a world position, with an orientation and a vertical field of view.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// World-frame position of the observer at the moment the image is taken.
    pub position: DVec3,
    /// Columns: right, up, backward (the camera looks along −column 2, as in glTF).
    pub observer_from_camera: DMat3,
    /// tan(vertical fov / 2).
    pub tan_half_fov: f64,
    pub width: u32,
    pub height: u32,
}

impl Camera {
    /// A camera at `position` looking toward `target` with `up` as the up hint. `None` when the
    /// target coincides with the position or lies along `up`.
    pub fn look_at(position: DVec3, target: DVec3, up: DVec3) -> Option<DMat3> {
        let forward = (target - position).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let up = right.cross(forward);
        Some(DMat3::from_cols(right, up, -forward))
    }

    /// Orientation from yaw (about +Y), pitch (about the camera's right) and roll (about its
    /// view axis), in radians; all zero looks along −Z with +Y up.
    pub fn euler(yaw: f64, pitch: f64, roll: f64) -> DMat3 {
        DMat3::from_rotation_y(yaw) * DMat3::from_rotation_x(pitch) * DMat3::from_rotation_z(roll)
    }

    /// Aspect ratio width / height.
    pub fn aspect(&self) -> f64 {
        self.width as f64 / self.height as f64
    }

    /// The observer-frame viewing direction through film position (x, y) in pixels, measured
    /// from the top-left corner of the image (pixel (i, j) covers [i, i+1) × [j, j+1)).
    #[inline]
    pub fn direction(&self, x: f64, y: f64) -> ObserverDir {
        self.rays().direction(x, y)
    }

    /// The per-render constants of ray generation, so the hot loop does no divisions.
    pub fn rays(&self) -> PinholeRays {
        let sx = 2.0 * self.tan_half_fov * self.aspect() / self.width as f64;
        let sy = 2.0 * self.tan_half_fov / self.height as f64;
        // d = M · (x·sx − tan·aspect, tan − y·sy, −1), with M's columns pre-scaled.
        let m = self.observer_from_camera;
        PinholeRays {
            per_x: m.x_axis * sx,
            per_y: m.y_axis * -sy,
            corner: m.x_axis * -(self.tan_half_fov * self.aspect()) + m.y_axis * self.tan_half_fov
                - m.z_axis,
        }
    }

    /// The film position (x, y) in pixels where an observer-frame direction is imaged, or
    /// `None` if it points behind the camera. Inverse of [`Camera::direction`].
    pub fn project(&self, dir: ObserverDir) -> Option<(f64, f64)> {
        let c = self.observer_from_camera.transpose() * dir.get();
        if c.z >= 0.0 {
            return None;
        }
        let (sx, sy) = (c.x / -c.z, c.y / -c.z);
        let x = (sx / (self.tan_half_fov * self.aspect()) + 1.0) * 0.5 * self.width as f64;
        let y = (1.0 - sy / self.tan_half_fov) * 0.5 * self.height as f64;
        Some((x, y))
    }
}

/// Camera ray directions with the per-image constants folded in: `corner + x·per_x + y·per_y`,
/// normalised (observer frame).
#[derive(Clone, Copy, Debug)]
pub struct PinholeRays {
    per_x: DVec3,
    per_y: DVec3,
    corner: DVec3,
}

impl PinholeRays {
    /// See [`Camera::direction`].
    #[inline]
    pub fn direction(&self, x: f64, y: f64) -> ObserverDir {
        let d = self.corner + self.per_x * x + self.per_y * y;
        ObserverDir::new_unchecked(d.normalize())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn project_inverts_direction() {
        let cam = Camera {
            position: DVec3::ZERO,
            observer_from_camera: Camera::euler(0.3, -0.2, 0.1),
            tan_half_fov: (30f64).to_radians().tan(),
            width: 320,
            height: 200,
        };
        for &(x, y) in &[(0.0, 0.0), (160.0, 100.0), (319.5, 12.25)] {
            let (px, py) = cam.project(cam.direction(x, y)).unwrap();
            assert!((px - x).abs() < 1e-9 && (py - y).abs() < 1e-9);
        }
        // The image centre looks along the camera's forward axis.
        let f = cam.direction(160.0, 100.0).get();
        assert!((f + cam.observer_from_camera.z_axis).length() < 1e-12);
    }

    #[test]
    fn look_at_points_forward() {
        let m = Camera::look_at(DVec3::ZERO, DVec3::new(0.0, 0.0, -5.0), DVec3::Y).unwrap();
        assert!((m - DMat3::IDENTITY).abs_diff_eq(DMat3::ZERO, 1e-12));
        assert!(Camera::look_at(DVec3::ZERO, DVec3::Y, DVec3::Y).is_none());
    }
}
