//! # terrell — what an observer moving close to the speed of light really sees
//!
//! A CPU ray tracer for special relativity. Camera rays are generated in the observer's moving
//! frame, mapped to world-frame directions by the exact inverse aberration (in f64, in the
//! stable half-angle form of `physics.md`), and traced through an obvhs BVH.
//!
//! The data flow, module by module:
//!
//! ```text
//! scene (TOML) ──file──▶ validate ──▶ Scene { camera, observer: Boost, world: BVH, lights, sky }
//!                                                   │
//! render: bands of rows in parallel ─▶ sampler ─▶ camera (observer frame, f64)
//!         ─▶ relativity (observer → world direction, D) ─▶ accel (closest hit)
//!         ─▶ integrator (world-frame radiance, shadow rays) ─▶ film (colour, depth, D, direction)
//!                                                   │
//! output: PNG (sRGB, exposure) and EXR (linear, named layers, scene parameters in the header)
//! ```
//!
//! ```no_run
//! let scene = terrell::Scene::open("default")?;
//! let film = terrell::render(&scene, &|_, _| {})?;
//! terrell::output::write_png(&film, &scene.settings.display, "out.png".as_ref())?;
//! # Ok::<(), terrell::Error>(())
//! ```

pub mod accel;
pub mod camera;
pub mod color;
pub mod compare;
pub mod error;
pub mod gallery;
pub mod geometry;
pub mod journey;
pub mod memory;
pub mod metrics;
pub mod output;
pub mod overrides;
pub mod relativity;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod spacetime;
pub mod spectrum;
pub mod study;
pub mod techniques;

pub use error::{Error, Result};
pub use overrides::{Overrides, Speed};
pub use render::{Film, render, render_into};
pub use scene::Scene;

impl Scene {
    /// Triangles of the static world and of every moving object.
    pub fn triangle_count(&self) -> usize {
        self.world.accel.len()
            + self
                .movers
                .iter()
                .map(|m| m.world.accel.len())
                .sum::<usize>()
    }

    /// The parameters that reproduce this image, for the EXR header and reports.
    pub fn metadata(&self) -> Vec<(String, String)> {
        let b = &self.observer;
        let c = &self.camera;
        let e = &self.effects;
        [
            ("scene", self.name.clone()),
            ("renderer", format!("terrell {}", env!("CARGO_PKG_VERSION"))),
            ("width", c.width.to_string()),
            ("height", c.height.to_string()),
            ("spp", self.settings.spp.to_string()),
            ("seed", self.settings.seed.to_string()),
            (
                "fov_deg",
                format!("{}", 2.0 * c.tan_half_fov.atan().to_degrees()),
            ),
            ("camera.position", format!("{:?}", c.position.to_array())),
            ("observer.beta", format!("{:.17e}", b.beta())),
            (
                "observer.one_minus_beta",
                format!("{:.17e}", b.one_minus_beta()),
            ),
            ("observer.gamma", format!("{:.17e}", b.gamma())),
            ("observer.rapidity", format!("{:.17e}", b.rapidity())),
            ("observer.direction", format!("{:?}", b.axis().to_array())),
            ("speed_of_light", format!("{}", self.speed_of_light)),
            ("effects.aberration", e.aberration.to_string()),
            ("effects.headlight", e.headlight.to_string()),
            (
                "effects.headlight_model",
                format!("{:?}", e.headlight_model),
            ),
            ("effects.doppler", e.doppler.to_string()),
            ("wavelengths", self.settings.wavelengths.to_string()),
            ("shading", format!("{:?}", self.settings.shading)),
            ("sky_samples", self.settings.sky_samples.to_string()),
            ("max_bounces", self.settings.max_bounces.to_string()),
            ("filter", format!("{:?}", self.settings.filter)),
            ("clamp", format!("{:?}", self.settings.clamp)),
            ("effects.light_travel_time", e.light_travel_time.to_string()),
            (
                "colour",
                "linear sRGB primaries (D65), world-frame radiance unless headlight".into(),
            ),
            ("triangles", self.triangle_count().to_string()),
            (
                "camera.time",
                format!("{:.17e}", self.camera_time / self.speed_of_light),
            ),
            ("moving_objects", self.movers.len().to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_owned(), v))
        .collect()
    }
}
