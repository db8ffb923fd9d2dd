//! # terrell — what an observer moving close to the speed of light really sees
//!
//! A CPU ray tracer for special relativity. Camera rays are generated in the observer's moving
//! frame, mapped to world-frame directions by the exact inverse aberration (in f64, in the
//! stable half-angle form of `docs/physics.md`), and traced through an obvhs BVH.
//!
//! The layers, each using only those below it (ARCHITECTURE.md draws them):
//!
//! ```text
//! format      the scene file as written (serde types, the file's own option enums)
//! loader      file → World + Shot (+ journey); overrides edit the file before validation
//! runtime     world, shot, relativity, spectrum, accel, spacetime, camera, film, render,
//!             output, techniques, journey — never the loader or the file format
//! drivers     still, animate, gallery, compare (+ metrics), study: they make shots
//! binary      main.rs: flags → a driver call
//! ```
//!
//! ```no_run
//! let scene = terrell::Loaded::open("default")?;
//! let film = terrell::render(&scene.world, &scene.shot, &|_, _| {})?;
//! terrell::output::write_png(&film, &scene.shot.settings().display, "out.png".as_ref())?;
//! # Ok::<(), terrell::Error>(())
//! ```

// The file format and the loader.
pub mod format;
pub mod loader;

// The runtime.
pub mod accel;
pub mod camera;
pub mod color;
pub mod error;
pub mod film;
pub mod journey;
pub mod memory;
pub mod models;
pub mod output;
pub mod relativity;
pub mod render;
pub mod sampling;
pub mod shot;
pub mod spacetime;
pub mod spectrum;
pub mod techniques;
pub mod world;

// The drivers.
pub mod drivers;

pub use error::{Error, Result};
pub use film::Film;
pub use loader::{Loaded, Overrides, Speed};
pub use render::{render, render_into};
pub use shot::Shot;
pub use world::World;
