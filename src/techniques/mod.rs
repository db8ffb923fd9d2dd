//! The real-time techniques of the thesis, emulated faithfully (artefacts included) so that
//! they can be measured against the ground truth: one file per technique, one enum to pick.
//!
//! - [`vertex_morph`]: move every vertex to its aberrated direction (thesis §7.4, eq. 2.3),
//!   then an ordinary pinhole camera;
//! - [`cubemap`]: render a cube map at rest, look every pixel's aberrated direction up in it
//!   (thesis §7.1/§7.5, eq. 2.4), headlight as a post-process.

pub mod cubemap;
pub mod thesis;
pub mod vertex_morph;

use crate::error::{Error, Result};
use crate::render::{Film, Integrator};
use crate::shot::Shot;
use crate::world::World;
pub use cubemap::{Cubemap, Filter};
pub use vertex_morph::{EdgeLimit, MorphedWorld, MoverMorph};

/// A way of making the observer's image.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "technique", rename_all = "kebab-case")]
pub enum Technique {
    /// terrell's exact per-pixel spacetime ray tracing.
    GroundTruth,
    /// Per-vertex aberration, optionally after tessellating to `max_edge`; moving objects
    /// as `movers` says.
    VertexMorph {
        max_edge: Option<EdgeLimit>,
        movers: MoverMorph,
    },
    /// A cube map of `size`² per face with `spp` samples per texel (default: the scene's
    /// samples per pixel), sampled with `filter`.
    Cubemap {
        size: u32,
        filter: Filter,
        spp: Option<u32>,
    },
}

impl Technique {
    /// A short label for files and plates, e.g. `cubemap-512-bilinear`.
    pub fn label(&self) -> String {
        match self {
            Technique::GroundTruth => "ground-truth".into(),
            Technique::VertexMorph { max_edge, movers } => {
                let edge = match max_edge {
                    None => String::new(),
                    Some(EdgeLimit::World(e)) => format!("-edge-{e}"),
                    Some(EdgeLimit::Degrees(e)) => format!("-{e}deg"),
                };
                let thesis = match movers {
                    MoverMorph::LightCone => "",
                    MoverMorph::Thesis => "-thesis",
                };
                format!("vertex-morph{edge}{thesis}")
            }
            Technique::Cubemap { size, filter, .. } => {
                format!("cubemap-{size}-{}", format!("{filter:?}").to_lowercase())
            }
        }
    }

    /// Parses `ground-truth`, `vertex-morph[:EDGE|:Ndeg][:thesis]` or
    /// `cubemap[:SIZE[:nearest|bilinear|trilinear]]`.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let mut parts = s.split(':');
        let kind = parts.next().unwrap_or("");
        let rest: Vec<&str> = parts.collect();
        let number = |v: &str, what: &str| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| format!("{what} must be a positive number, found {v:?}"))
        };
        match (kind, rest.as_slice()) {
            ("ground-truth", []) => Ok(Technique::GroundTruth),
            ("vertex-morph", rest) if rest.len() <= 2 => {
                let mut max_edge = None;
                let mut movers = MoverMorph::LightCone;
                for part in rest {
                    if *part == "thesis" {
                        movers = MoverMorph::Thesis;
                    } else if let Some(d) = part.strip_suffix("deg") {
                        max_edge = Some(EdgeLimit::Degrees(number(d, "the tessellation angle")?));
                    } else {
                        max_edge = Some(EdgeLimit::World(number(
                            part,
                            "the tessellation edge length",
                        )?));
                    }
                }
                Ok(Technique::VertexMorph { max_edge, movers })
            }
            ("cubemap", rest) if rest.len() <= 2 => {
                let size = match rest.first() {
                    None => 1024,
                    Some(v) => v
                        .parse::<u32>()
                        .ok()
                        .filter(|n| (1..=8192).contains(n))
                        .ok_or_else(|| format!("cube face size must be 1..8192, found {v:?}"))?,
                };
                let filter = match rest.get(1) {
                    None | Some(&"bilinear") => Filter::Bilinear,
                    Some(&"nearest") => Filter::Nearest,
                    Some(&"trilinear") => Filter::Trilinear,
                    Some(f) => {
                        return Err(format!(
                            "filter must be nearest, bilinear or trilinear, found {f:?}"
                        ));
                    }
                };
                Ok(Technique::Cubemap {
                    size,
                    filter,
                    spp: None,
                })
            }
            _ => Err(format!(
                "expected ground-truth, vertex-morph[:EDGE|:Ndeg][:thesis] or cubemap[:SIZE[:nearest|bilinear|trilinear]], found {s:?}"
            )),
        }
    }

    /// Renders `shot` of `world` this way; what the technique derives (morphed geometry, a
    /// cube map) it builds and owns for this render.
    pub fn render(&self, world: &World, shot: &Shot) -> Result<Film> {
        let technique_error = |message| Error::Option {
            option: "--technique",
            message,
        };
        let event = crate::relativity::Event::new(shot.camera_time(), shot.camera().position);
        match *self {
            Technique::GroundTruth => crate::render::render(world, shot, &|_, _| {}),
            Technique::VertexMorph { max_edge, movers } => {
                let boost = if shot.effects().aberration {
                    shot.observer()
                } else {
                    crate::relativity::Boost::IDENTITY
                };
                let morph = MorphedWorld::new(
                    &world.geometry,
                    &world.movers,
                    event,
                    boost,
                    max_edge,
                    movers,
                )
                .map_err(technique_error)?;
                let cam = shot.camera();
                let mut film = Film::new(cam.width, cam.height);
                crate::render::render_with(
                    &Integrator::with_morph(world, shot, &morph),
                    &mut film,
                    &|_, _| {},
                );
                Ok(film)
            }
            Technique::Cubemap { size, filter, spp } => {
                // The thesis's combination: the static scene from the cube, moving objects by
                // its vertex morph (relative velocity) composited over it.
                let combine = !world.movers.is_empty();
                let spp = spp.unwrap_or(shot.settings().spp);
                let cube = Cubemap::render(world, shot, size, spp, combine)?;
                let movers = if combine {
                    Some(
                        MorphedWorld::new(
                            &crate::world::GeometryBuilder::default().build(),
                            &world.movers,
                            event,
                            shot.observer(),
                            Some(vertex_morph::EdgeLimit::Degrees(1.0)),
                            MoverMorph::Thesis,
                        )
                        .map_err(technique_error)?,
                    )
                } else {
                    None
                };
                Ok(cube.image(world, shot, filter, movers.as_ref()))
            }
        }
    }
}
