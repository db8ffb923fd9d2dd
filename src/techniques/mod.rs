//! The real-time techniques of the thesis, emulated faithfully (artefacts included) so that
//! they can be measured against the ground truth: one file (or folder) per technique, one row
//! per technique in [`techniques!`] below.
//!
//! - [`ground_truth`]: terrell's exact trace, the reference;
//! - [`vertex_morph`]: move every vertex to its aberrated direction (thesis §7.4, eq. 2.3),
//!   then an ordinary pinhole camera;
//! - [`cubemap`]: render a cube map at rest, look every pixel's aberrated direction up in it
//!   (thesis §7.1/§7.5, eq. 2.4), headlight as a post-process;
//! - [`morphed_movers`]: the exact static scene with the moving objects morphed (a
//!   technique's handling of moving objects alone);
//! - [`combination`]: a technique's geometry with a colour model and a brightness law, so
//!   that each part's error can be measured alone;
//! - [`cost`]: what each would cost on a GPU, by the thesis's own shader counts.
//!
//! A technique is a `Params` type implementing [`Emulation`] and a [`Kind`] row (its name,
//! grammar, parser and the entries it offers the viewer and the study); everything that lists
//! techniques (the CLI grammar, `compare`, `study`, the viewer's cycle, the docs) iterates
//! [`KINDS`]. ARCHITECTURE.md, "How to add…", walks through adding one.

pub mod combination;
pub mod cost;
pub mod cubemap;
pub mod ground_truth;
pub mod morphed_movers;
pub mod thesis;
pub mod vertex_morph;

use crate::error::Result;
use crate::render::Film;
use crate::shot::Shot;
use crate::world::World;
pub use combination::{BrightnessLaw, ColourModel, Combination};
pub use cost::GpuCost;
pub use cubemap::{CubeMovers, Cubemap, Filter};
pub use vertex_morph::{DEFAULT_TESSELLATION, EdgeLimit, MorphedWorld, MoverMorph};

/// What every technique does; `Technique` dispatches to its variant's `Params`.
pub trait Emulation {
    /// A short label for files and plates, e.g. `cubemap-512-bilinear`; moving objects'
    /// handling is named when it is not the default.
    fn label(&self) -> String;

    /// Refuses, before anything renders, what could not be built for this world and shot
    /// (a tessellation beyond the triangle or memory budget).
    fn check(&self, _world: &World, _shot: &Shot) -> std::result::Result<(), String> {
        Ok(())
    }

    /// Renders `shot` of `world` this way; what the technique derives (morphed geometry, a
    /// cube map) it builds and owns for this render.
    fn render(&self, world: &World, shot: &Shot) -> Result<Film>;

    /// This technique's handling of moving objects alone, on otherwise exact geometry, for a
    /// world that has moving objects; or why there is none: `"exact"`, or where the handling
    /// cannot be separated, how the objects are drawn (the error budget's table says it).
    fn movers_alone(&self, _world: &World) -> std::result::Result<Technique, &'static str> {
        Err("exact")
    }

    /// The colour model that, applied on exact geometry, makes this technique's colour error:
    /// `colour` itself, unless the technique can only apply it to something else (the cube
    /// map's faces hold RGB, so its spectral model is the spectral shift of RGB).
    fn colour_on_exact_geometry(&self, colour: ColourModel) -> ColourModel {
        colour
    }

    /// The geometry's frame cost on a GPU by the thesis's counts for an image of `pixels`
    /// (the colour model's part is added by [`cost::gpu_cost`]); `None` for exact ones.
    fn gpu_cost(&self, _world: &World, _shot: &Shot, _pixels: u64) -> Option<GpuCost> {
        None
    }
}

/// The settings a study's cost curves give the techniques that take them.
#[derive(Clone, Copy, Debug)]
pub struct CurveSettings {
    pub cube_size: u32,
    pub cube_spp: u32,
}

/// One technique's row: how it is named, parsed, offered and documented.
pub struct Kind {
    /// The first words of its specification, e.g. `cubemap` or `ground-truth:morphed-movers`.
    pub name: &'static str,
    /// Its specification's grammar, for `--help`, errors and the docs.
    pub grammar: &'static str,
    /// One line for the docs' table.
    pub summary: &'static str,
    /// Parses the options after `name` (split at `:`); `spec` is the whole specification,
    /// for errors.
    pub parse: fn(spec: &str, options: &[&str]) -> std::result::Result<Technique, String>,
    /// The specifications the viewer's `T` key cycles through.
    pub viewer: &'static [&'static str],
    /// This technique as the study's cost curves (time against resolution and vertices) run it.
    pub cost_curve: Option<fn(&CurveSettings) -> Technique>,
}

/// The registry: one row per technique, `Variant(module)`, where `module` has `Params`
/// (implementing [`Emulation`]) and `KIND`. Makes the `Technique` enum, its dispatch and
/// [`KINDS`], in this order.
macro_rules! techniques {
    ($($(#[$doc:meta])* $variant:ident($module:ident),)*) => {
        /// How an emulated technique makes the image's geometry: which surface each pixel sees.
        #[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
        #[serde(tag = "technique", rename_all = "kebab-case")]
        pub enum Technique {
            $($(#[$doc])* $variant($module::Params),)*
        }

        impl Technique {
            fn emulation(&self) -> &dyn Emulation {
                match self {
                    $(Technique::$variant(p) => p,)*
                }
            }
        }

        /// Every technique's row, in the registry's order.
        pub const KINDS: &[Kind] = &[$($module::KIND,)*];
    };
}

techniques! {
    /// terrell's exact per-pixel spacetime ray tracing.
    GroundTruth(ground_truth),
    /// The exact static scene, moving objects by the vertex morph.
    MorphedMovers(morphed_movers),
    /// Per-vertex aberration after tessellation.
    VertexMorph(vertex_morph),
    /// A cube map at rest, looked up per pixel.
    Cubemap(cubemap),
}

/// `shot` of `world` rendered with `geometry` traced instead of the exact trace (surfaces
/// shaded as the ground truth shades them).
fn render_with_geometry(
    world: &World,
    shot: &Shot,
    geometry: &dyn crate::render::TechniqueGeometry,
) -> Film {
    let cam = shot.camera();
    let mut film = Film::new(cam.width, cam.height);
    let integrator = crate::render::Integrator::with_technique_geometry(world, shot, geometry);
    crate::render::render_with(&integrator, &mut film, &|_, _| {});
    film
}

/// The grammar of a technique, for `--help` and errors: every kind's, in the registry's order.
pub fn grammar() -> String {
    let all: Vec<&str> = KINDS.iter().map(|k| k.grammar).collect();
    match all.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// The error for a specification no kind takes.
fn unknown(spec: &str) -> String {
    format!("expected {}, found {spec:?}", grammar())
}

/// The specifications the viewer's `T` key cycles through, in the registry's order.
pub fn viewer_cycle() -> impl Iterator<Item = &'static str> {
    KINDS.iter().flat_map(|k| k.viewer.iter().copied())
}

/// How many entries [`viewer_cycle`] has.
pub const fn viewer_cycle_len() -> usize {
    let (mut n, mut i) = (0, 0);
    while i < KINDS.len() {
        n += KINDS[i].viewer.len();
        i += 1;
    }
    n
}

impl Technique {
    /// The exact trace.
    pub const GROUND_TRUTH: Technique = Technique::GroundTruth(ground_truth::Params);

    /// The exact static scene with the moving objects drawn by the vertex morph (tessellated
    /// to `max_edge`, placed as `movers` says): a technique's handling of moving objects alone.
    pub fn morphed_movers(max_edge: Option<EdgeLimit>, movers: MoverMorph) -> Technique {
        Technique::MorphedMovers(morphed_movers::Params { max_edge, movers })
    }

    /// See [`Emulation::label`].
    pub fn label(&self) -> String {
        self.emulation().label()
    }

    /// Parses [`grammar`]: the kind with the longest name that `s` starts with, then its
    /// options in any order.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let kind = KINDS
            .iter()
            .filter(|k| s == k.name || s.starts_with(&format!("{}:", k.name)))
            .max_by_key(|k| k.name.len())
            .ok_or_else(|| unknown(s))?;
        let options: Vec<&str> = s[kind.name.len()..].split(':').skip(1).collect();
        (kind.parse)(s, &options)
    }

    /// See [`Emulation::check`].
    pub fn check(&self, world: &World, shot: &Shot) -> std::result::Result<(), String> {
        self.emulation().check(world, shot)
    }

    /// See [`Emulation::movers_alone`]; `None` where the world has no moving objects.
    pub fn movers_alone(&self, world: &World) -> Option<Technique> {
        if world.movers.is_empty() {
            return None;
        }
        self.emulation().movers_alone(world).ok()
    }

    /// Why [`Technique::movers_alone`] is `None`, for the error budget's table.
    pub fn movers_none(&self, world: &World) -> &'static str {
        if world.movers.is_empty() {
            return "no movers";
        }
        self.emulation()
            .movers_alone(world)
            .err()
            .unwrap_or("exact")
    }

    /// See [`Emulation::colour_on_exact_geometry`].
    pub fn colour_on_exact_geometry(&self, colour: ColourModel) -> ColourModel {
        self.emulation().colour_on_exact_geometry(colour)
    }

    /// See [`Emulation::render`].
    pub fn render(&self, world: &World, shot: &Shot) -> Result<Film> {
        self.emulation().render(world, shot)
    }

    /// See [`Emulation::gpu_cost`].
    pub fn gpu_cost(&self, world: &World, shot: &Shot, pixels: u64) -> Option<GpuCost> {
        self.emulation().gpu_cost(world, shot, pixels)
    }
}
