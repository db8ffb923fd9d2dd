//! The real-time techniques of the thesis, emulated faithfully (artefacts included) so that
//! they can be measured against the ground truth: one file per technique, one enum to pick.
//!
//! - [`vertex_morph`]: move every vertex to its aberrated direction (thesis §7.4, eq. 2.3),
//!   then an ordinary pinhole camera;
//! - [`cubemap`]: render a cube map at rest, look every pixel's aberrated direction up in it
//!   (thesis §7.1/§7.5, eq. 2.4), headlight as a post-process;
//! - [`combination`]: a technique's geometry with a colour model and a brightness law, so
//!   that each part's error can be measured alone;
//! - [`cost`]: what each would cost on a GPU, by the thesis's own shader counts.

pub mod combination;
pub mod cost;
pub mod cubemap;
pub mod thesis;
pub mod vertex_morph;

use crate::error::{Error, Result};
use crate::render::{Film, Integrator};
use crate::shot::Shot;
use crate::world::World;
pub use combination::{BrightnessLaw, ColourModel, Combination};
pub use cubemap::{Cubemap, Filter};
pub use vertex_morph::{EdgeLimit, MorphedWorld, MoverMorph};

/// Where a cube map's moving objects come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CubeMovers {
    /// Drawn by the vertex morph (tessellated to 1°, placed as `MoverMorph` says) and
    /// composited over the static cube where they are nearer: the thesis's combination.
    Composited(MoverMorph),
    /// Rendered into the cube's faces with the rest of the scene, at rest: what a cube map
    /// alone can do (their motion is then lost).
    InFaces,
}

/// By default the cube map's moving objects are placed exactly (on the light cone), as the
/// vertex morph's are: every technique starts from the same defaults.
impl Default for CubeMovers {
    fn default() -> Self {
        CubeMovers::Composited(MoverMorph::LightCone)
    }
}

/// How an emulated technique makes the image's geometry: which surface each pixel sees.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "technique", rename_all = "kebab-case")]
pub enum Technique {
    /// terrell's exact per-pixel spacetime ray tracing.
    GroundTruth,
    /// Per-vertex aberration, after tessellating to `max_edge` (`None`: the scene's own
    /// triangles, untessellated); moving objects as `movers` says.
    VertexMorph {
        max_edge: Option<EdgeLimit>,
        movers: MoverMorph,
    },
    /// A cube map of `size`² per face with `spp` samples per texel (default: the scene's
    /// samples per pixel), sampled with `filter`; moving objects as `movers` says.
    Cubemap {
        size: u32,
        filter: Filter,
        spp: Option<u32>,
        movers: CubeMovers,
    },
    /// The exact trace of the static scene, with the moving objects drawn by the vertex morph
    /// (tessellated to `max_edge`, placed as `movers` says) where they are nearer: a
    /// technique's handling of moving objects alone, on otherwise exact geometry (the error
    /// budget's movers part, [`Technique::movers_alone`]).
    MorphedMovers {
        max_edge: Option<EdgeLimit>,
        movers: MoverMorph,
    },
}

/// The vertex morph's tessellation when none is named: 1° seen from the camera, fine enough
/// that its geometry error on the built-in scenes is below the cube map's at 1024² (the
/// untessellated morph, `vertex-morph:untessellated`, bends nothing between vertices: on a
/// two-triangle ground it is a strawman).
pub const DEFAULT_TESSELLATION: EdgeLimit = EdgeLimit::Degrees(1.0);

/// The grammar of a technique, for `--help` and errors.
pub const TECHNIQUE_GRAMMAR: &str = "ground-truth[:morphed-movers[:EDGE|:Ndeg][:thesis]], \
     vertex-morph[:EDGE|:Ndeg|:untessellated][:thesis] \
     or cubemap[:SIZE][:nearest|bilinear|trilinear][:thesis|:in-faces]";

impl Technique {
    /// A short label for files and plates, e.g. `cubemap-512-bilinear`; moving objects'
    /// handling is named when it is not the default.
    pub fn label(&self) -> String {
        let movers = |m: MoverMorph| match m {
            MoverMorph::LightCone => "",
            MoverMorph::Thesis => "-thesis",
        };
        let edge = |max_edge: &Option<EdgeLimit>| match max_edge {
            None => "-untessellated".to_string(),
            Some(EdgeLimit::World(e)) => format!("-edge-{e}"),
            Some(EdgeLimit::Degrees(e)) => format!("-{e}deg"),
        };
        match self {
            Technique::GroundTruth => "ground-truth".into(),
            Technique::VertexMorph {
                max_edge,
                movers: m,
            } => format!("vertex-morph{}{}", edge(max_edge), movers(*m)),
            Technique::MorphedMovers {
                max_edge,
                movers: m,
            } => format!(
                "ground-truth-morphed-movers{}{}",
                edge(max_edge),
                movers(*m)
            ),
            Technique::Cubemap {
                size,
                filter,
                movers: m,
                ..
            } => {
                let m = match m {
                    CubeMovers::Composited(m) => movers(*m),
                    CubeMovers::InFaces => "-in-faces",
                };
                format!("cubemap-{size}-{}{m}", format!("{filter:?}").to_lowercase())
            }
        }
    }

    /// Parses [`TECHNIQUE_GRAMMAR`]: a kind, then its options in any order.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let mut parts = s.split(':');
        let kind = parts.next().unwrap_or("");
        let options: Vec<&str> = parts.collect();
        let number = |v: &str, what: &str| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| format!("{what} must be a positive number, found {v:?} in {s:?}"))
        };
        let twice = |what: &str| Err(format!("{s:?} names its {what} twice"));
        match kind {
            "ground-truth" if options.is_empty() => Ok(Technique::GroundTruth),
            "ground-truth" if options[0] == "morphed-movers" => {
                let rest = options[1..]
                    .iter()
                    .map(|o| format!(":{o}"))
                    .collect::<String>();
                match Technique::parse(&format!("vertex-morph{rest}")) {
                    Ok(Technique::VertexMorph { max_edge, movers }) => {
                        Ok(Technique::MorphedMovers { max_edge, movers })
                    }
                    Ok(_) => unreachable!("a vertex-morph parses as a vertex morph"),
                    Err(e) => Err(e.replace("vertex-morph", "ground-truth:morphed-movers")),
                }
            }
            "vertex-morph" => {
                let (mut max_edge, mut movers) = (None, None);
                for o in options {
                    let edge = match o {
                        "thesis" | "light-cone" if movers.is_some() => return twice("movers"),
                        "thesis" => {
                            movers = Some(MoverMorph::Thesis);
                            continue;
                        }
                        "light-cone" => {
                            movers = Some(MoverMorph::LightCone);
                            continue;
                        }
                        "untessellated" => None,
                        o => Some(match o.strip_suffix("deg") {
                            Some(d) => EdgeLimit::Degrees(number(d, "the tessellation angle")?),
                            None => EdgeLimit::World(number(o, "the tessellation edge length")?),
                        }),
                    };
                    if max_edge.is_some() {
                        return twice("tessellation");
                    }
                    max_edge = Some(edge);
                }
                Ok(Technique::VertexMorph {
                    max_edge: max_edge.unwrap_or(Some(DEFAULT_TESSELLATION)),
                    movers: movers.unwrap_or_default(),
                })
            }
            "cubemap" => {
                let (mut size, mut filter, mut movers) = (None, None, None);
                for o in options {
                    match o {
                        "nearest" | "bilinear" | "trilinear" if filter.is_some() => {
                            return twice("filter");
                        }
                        "nearest" => filter = Some(Filter::Nearest),
                        "bilinear" => filter = Some(Filter::Bilinear),
                        "trilinear" => filter = Some(Filter::Trilinear),
                        "thesis" | "light-cone" | "in-faces" if movers.is_some() => {
                            return twice("movers");
                        }
                        "thesis" => movers = Some(CubeMovers::Composited(MoverMorph::Thesis)),
                        "light-cone" => {
                            movers = Some(CubeMovers::Composited(MoverMorph::LightCone))
                        }
                        "in-faces" => movers = Some(CubeMovers::InFaces),
                        v if size.is_some() => {
                            return Err(format!(
                                "{s:?}: {v:?} is not a filter (nearest, bilinear, trilinear) or \
                                 a way of drawing moving objects (thesis, light-cone, in-faces)"
                            ));
                        }
                        v => {
                            size = Some(
                                v.parse::<u32>()
                                    .ok()
                                    .filter(|n| (1..=8192).contains(n))
                                    .ok_or_else(|| {
                                        format!(
                                            "cube face size must be 1..8192, found {v:?} in {s:?}"
                                        )
                                    })?,
                            )
                        }
                    }
                }
                Ok(Technique::Cubemap {
                    size: size.unwrap_or(1024),
                    filter: filter.unwrap_or(Filter::Bilinear),
                    spp: None,
                    movers: movers.unwrap_or_default(),
                })
            }
            _ => Err(format!("expected {TECHNIQUE_GRAMMAR}, found {s:?}")),
        }
    }

    /// Refuses, before anything renders, a technique that could not be built for this world
    /// and shot: a tessellation beyond [`vertex_morph::MAX_TRIANGLES`] or the memory budget.
    pub fn check(&self, world: &World, shot: &Shot) -> std::result::Result<(), String> {
        let (limit, static_geometry) = match *self {
            Technique::VertexMorph {
                max_edge: Some(limit),
                ..
            } => (Some(limit), true),
            Technique::MorphedMovers {
                max_edge: Some(limit),
                ..
            } => (Some(limit), false),
            _ => (None, false),
        };
        if let Some(limit) = limit {
            let event = crate::relativity::Event::new(shot.camera_time(), shot.camera().position);
            let none = crate::world::GeometryBuilder::default().build();
            let geometry = if static_geometry {
                &world.geometry
            } else {
                &none
            };
            let n = vertex_morph::tessellated_triangles(geometry, &world.movers, event, limit);
            if n > vertex_morph::MAX_TRIANGLES {
                return Err(format!(
                    "{}: tessellating to {limit} would make more than {} triangles; use a \
                     larger edge length or angle",
                    self.label(),
                    vertex_morph::MAX_TRIANGLES
                ));
            }
            crate::world::geometry::check_triangle_budget(n as u64)
                .map_err(|e| format!("{}: {e}", self.label()))?;
        }
        Ok(())
    }

    /// The vertex morph of `geometry` and the world's moving objects, rendered: alone (the
    /// vertex-morph technique), or over the exact static scene when `geometry` is empty
    /// ([`Technique::MorphedMovers`]).
    fn morphed(
        &self,
        world: &World,
        shot: &Shot,
        geometry: &crate::world::Geometry,
        max_edge: Option<EdgeLimit>,
        movers: MoverMorph,
    ) -> Result<Film> {
        let event = crate::relativity::Event::new(shot.camera_time(), shot.camera().position);
        let boost = if shot.effects().aberration {
            shot.observer()
        } else {
            crate::relativity::Boost::IDENTITY
        };
        let morph = MorphedWorld::new(geometry, &world.movers, event, boost, max_edge, movers)
            .map_err(|message| Error::Option {
                option: "--technique",
                message,
            })?;
        let cam = shot.camera();
        let mut film = Film::new(cam.width, cam.height);
        let integrator = match self {
            Technique::MorphedMovers { .. } => Integrator::with_morphed_movers(world, shot, &morph),
            _ => Integrator::with_morph(world, shot, &morph),
        };
        crate::render::render_with(&integrator, &mut film, &|_, _| {});
        Ok(film)
    }

    /// This technique's handling of moving objects alone, on otherwise exact geometry: the
    /// exact static scene with the movers drawn as this technique draws them. `None` where
    /// the world has no moving objects, where the technique is exact, or where the handling
    /// cannot be separated (the cube map's `in-faces` movers are resampled with the rest).
    pub fn movers_alone(&self, world: &World) -> Option<Technique> {
        if world.movers.is_empty() {
            return None;
        }
        match *self {
            Technique::VertexMorph { max_edge, movers } => {
                Some(Technique::MorphedMovers { max_edge, movers })
            }
            Technique::Cubemap {
                movers: CubeMovers::Composited(movers),
                ..
            } => Some(Technique::MorphedMovers {
                max_edge: Some(DEFAULT_TESSELLATION),
                movers,
            }),
            _ => None,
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
                self.morphed(world, shot, &world.geometry, max_edge, movers)
            }
            Technique::MorphedMovers { max_edge, movers } => {
                let none = crate::world::GeometryBuilder::default().build();
                self.morphed(world, shot, &none, max_edge, movers)
            }
            Technique::Cubemap {
                size,
                filter,
                spp,
                movers: cube_movers,
            } => {
                // The thesis's combination: the static scene from the cube, moving objects by
                // the vertex morph composited over it; or everything in the faces.
                let morph = match cube_movers {
                    CubeMovers::Composited(m) if !world.movers.is_empty() => Some(m),
                    _ => None,
                };
                let combine = morph.is_some();
                let spp = spp.unwrap_or(shot.settings().spp);
                let cube = Cubemap::render(world, shot, size, spp, combine)?;
                let movers = if combine {
                    Some(
                        MorphedWorld::new(
                            &crate::world::GeometryBuilder::default().build(),
                            &world.movers,
                            event,
                            shot.observer(),
                            Some(DEFAULT_TESSELLATION),
                            morph.unwrap_or_default(),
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
