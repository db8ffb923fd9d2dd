//! The world: what is there to be seen, fixed once loaded — the static geometry and its BVH,
//! the moving objects in their rest frames, the lights, the sky, the stars, the materials and
//! textures, and the speed of light.
//!
//! Only the loader builds a [`World`]; everything else borrows it (`&World`, shared between
//! threads) and describes what to make of it with a [`crate::Shot`]. An emulated technique that
//! needs other geometry (the vertex morph's morphed triangles) builds and owns that geometry
//! itself.

pub mod digest;
pub mod geometry;
pub mod light;
pub mod material;
pub mod sky;
pub mod stars;
pub mod texture;

pub use geometry::{Geometry, GeometryBuilder};

use crate::relativity::worldline::WorldLine;
use glam::DVec3;
use light::Light;
use sky::Sky;

/// The speed of light in metres per second, the default scene unit.
pub const SPEED_OF_LIGHT_SI: f64 = 299_792_458.0;

/// A moving object (or several that share one world line): rest-frame geometry and motion.
/// `crate::spacetime` traces it.
pub struct Mover {
    pub name: String,
    /// Triangles, attributes and BVH in the rest frame (file coordinates).
    pub geometry: Geometry,
    pub line: WorldLine,
    /// The anchor in rest-frame coordinates (the file position the world line moves).
    pub anchor: DVec3,
    /// Radius of a sphere about the anchor that holds all the geometry (rest frame).
    pub radius: f64,
    /// The journey traveller's model (`motion = { journey = true }`): the traveller's own
    /// camera does not see it.
    pub traveller_model: bool,
}

/// A loaded world, ready to be rendered from any number of shots.
pub struct World {
    /// Names the outputs (`renders/<name>.png`).
    pub name: String,
    /// The static scene, in the world frame.
    pub geometry: Geometry,
    /// Moving objects, each in its own rest frame (empty for a static scene, which then never
    /// enters the spacetime tracer).
    pub movers: Vec<Mover>,
    pub lights: Vec<Light>,
    pub sky: Sky,
    /// Point sources on the celestial sphere, splatted after the render.
    pub stars: Vec<stars::Star>,
    /// In scene units per second.
    pub speed_of_light: f64,
    /// The spectra the scene gives (tables, lines), referred to by emitters and materials.
    pub spectra: Vec<crate::spectrum::Spectrum>,
}

impl World {
    /// The emission lines of every given spectrum, each once (the spectral path gives each
    /// its own wavelength, docs/physics.md §3.7).
    pub fn emission_lines(&self) -> Vec<crate::spectrum::Line> {
        crate::spectrum::distinct_lines(&self.spectra)
    }

    /// Whether the scene gives any spectrum beyond RGB and blackbodies: then it is rendered
    /// spectrally even at rest, since an RGB product cannot stand for a product of spectra.
    pub fn has_given_spectra(&self) -> bool {
        !self.spectra.is_empty()
    }

    /// Triangles of the static world and of every moving object.
    pub fn triangle_count(&self) -> usize {
        self.geometry.accel.len()
            + self
                .movers
                .iter()
                .map(|m| m.geometry.accel.len())
                .sum::<usize>()
    }
}
