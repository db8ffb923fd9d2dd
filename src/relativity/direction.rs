//! Unit viewing directions tagged with the frame they are expressed in.
//!
//! A *viewing direction* points from the camera toward what is seen (docs/physics.md §1.1, **d**);
//! the photon travels along −**d**. Both types hold f64 unit vectors: ray generation and frame
//! changes are done in double precision (docs/physics.md §4.3) and narrowed to f32 only for the BVH.

use glam::DVec3;

/// A unit viewing direction in the world frame S (the frame of the static scene).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldDir(DVec3);

/// A unit viewing direction in the observer (camera) frame S'.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverDir(DVec3);

macro_rules! unit_direction {
    ($t:ident) => {
        impl $t {
            /// Wraps a vector that is already of unit length (checked in debug builds).
            #[inline]
            pub fn new_unchecked(v: DVec3) -> Self {
                debug_assert!(
                    (v.length_squared() - 1.0).abs() < 1e-9,
                    "not a unit vector: {v}"
                );
                Self(v)
            }
            /// Normalises `v`; `None` for a zero or non-finite vector.
            pub fn new(v: DVec3) -> Option<Self> {
                let n = v.try_normalize()?;
                Some(Self(n))
            }
            /// The unit vector, in this type's frame.
            #[inline]
            pub fn get(self) -> DVec3 {
                self.0
            }
        }
    };
}

unit_direction!(WorldDir);
unit_direction!(ObserverDir);
