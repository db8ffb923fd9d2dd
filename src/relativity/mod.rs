//! Special relativity as pure functions: no rendering knowledge lives here.
//!
//! Everything the renderer needs from relativity is in this module and is called from elsewhere:
//! - [`Boost`]: the velocity of the observer or of a moving object, stored as unit axis +
//!   rapidity, with the exact aberration of viewing directions in both directions and the
//!   Doppler factor (docs/physics.md §1.2–§1.4, §4.3);
//! - [`lorentz`]: events and full 4×4 Lorentz transformations, which compose boosts with their
//!   Thomas–Wigner rotation (docs/physics.md §5.1–§5.2);
//! - [`radiance`]: how radiance transforms between frames (docs/physics.md §2);
//! - [`worldline`]: world lines of moving objects, inertial pieces joined at keyframes (§5.3).
//!
//! Directions carry their frame in their type ([`WorldDir`], [`ObserverDir`]) so that a camera
//! ray can not be traced in the world before it has been aberrated.

mod boost;
mod direction;
pub mod lorentz;
pub mod radiance;
pub mod worldline;

pub use boost::{Boost, MAX_RAPIDITY, SpeedError};
pub use direction::{ObserverDir, WorldDir};
pub use lorentz::{Event, Lorentz};
