//! The thesis's vertex-morph technique (thesis §7.4, eq. 2.3), emulated: every vertex moved
//! to its aberrated direction ([`morph`]), then an ordinary pinhole camera.

pub mod morph;

pub use morph::{EdgeLimit, MAX_TRIANGLES, MorphedWorld, MoverMorph, tessellated_triangles};

use super::cost::{GpuCost, eq_5_1};
use super::{Emulation, Kind, Technique};
use crate::error::{Error, Result};
use crate::render::Film;
use crate::shot::Shot;
use crate::world::{Geometry, GeometryBuilder, World};

/// The vertex morph's tessellation when none is named: 1° seen from the camera, fine enough
/// that its geometry error on the built-in scenes is below the cube map's at 1024² (the
/// untessellated morph, `vertex-morph:untessellated`, bends nothing between vertices: on a
/// two-triangle ground it is a strawman).
pub const DEFAULT_TESSELLATION: EdgeLimit = EdgeLimit::Degrees(1.0);

/// Tessellation to `max_edge` (`None`: the scene's own triangles), moving objects as
/// `movers` says.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Params {
    pub max_edge: Option<EdgeLimit>,
    pub movers: MoverMorph,
}

pub const KIND: Kind = Kind {
    name: "vertex-morph",
    grammar: "vertex-morph[:EDGE|:Ndeg|:untessellated][:thesis]",
    summary: "per-vertex aberration, then a pinhole camera (thesis §7.4)",
    parse: |spec, options| Ok(Technique::VertexMorph(parse_options(spec, options)?)),
    viewer: &["vertex-morph"],
    // The thesis's cost curves morph the scene's own vertices.
    cost_curve: Some(|_| {
        Technique::VertexMorph(Params {
            max_edge: None,
            movers: MoverMorph::LightCone,
        })
    }),
};

/// The options of `spec`, in any order: a tessellation (`EDGE` world units, `Ndeg` seen from
/// the camera, or `untessellated`) and a placement of moving objects (`thesis`, `light-cone`).
pub fn parse_options(spec: &str, options: &[&str]) -> std::result::Result<Params, String> {
    let number = |v: &str, what: &str| {
        v.parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && *x > 0.0)
            .ok_or_else(|| format!("{what} must be a positive number, found {v:?} in {spec:?}"))
    };
    let twice = |what: &str| Err(format!("{spec:?} names its {what} twice"));
    let (mut max_edge, mut movers) = (None, None);
    for &o in options {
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
    Ok(Params {
        max_edge: max_edge.unwrap_or(Some(DEFAULT_TESSELLATION)),
        movers: movers.unwrap_or_default(),
    })
}

/// The vertices a morph of the world's (or only the movers') triangles to `max_edge`
/// transforms.
pub fn morphed_vertices(
    world: &World,
    shot: &Shot,
    max_edge: Option<EdgeLimit>,
    with_static: bool,
) -> u64 {
    let event = crate::relativity::Event::new(shot.camera_time(), shot.camera().position);
    let none = crate::world::GeometryBuilder::default().build();
    let geometry = if with_static { &world.geometry } else { &none };
    let triangles = match max_edge {
        Some(limit) => tessellated_triangles(geometry, &world.movers, event, limit),
        None => {
            geometry.accel.len()
                + world
                    .movers
                    .iter()
                    .map(|m| m.geometry.accel.len())
                    .sum::<usize>()
        }
    };
    3 * triangles as u64
}

/// The part of a label that names a tessellation and a placement that is not the default.
pub fn label_suffix(max_edge: Option<EdgeLimit>, movers: MoverMorph) -> String {
    let edge = match max_edge {
        None => "-untessellated".to_string(),
        Some(EdgeLimit::World(e)) => format!("-edge-{e}"),
        Some(EdgeLimit::Degrees(e)) => format!("-{e}deg"),
    };
    format!("{edge}{}", placement_suffix(movers))
}

/// `-thesis` for the thesis's placement of moving objects, nothing for the default.
pub fn placement_suffix(movers: MoverMorph) -> &'static str {
    match movers {
        MoverMorph::LightCone => "",
        MoverMorph::Thesis => "-thesis",
    }
}

/// Refuses a tessellation to `max_edge` of the static geometry (`Some`) or of the moving
/// objects alone (`None`) beyond [`MAX_TRIANGLES`] or the memory budget.
pub fn check_tessellation(
    label: &str,
    geometry: Option<&Geometry>,
    world: &World,
    shot: &Shot,
    max_edge: Option<EdgeLimit>,
) -> std::result::Result<(), String> {
    let Some(limit) = max_edge else {
        return Ok(());
    };
    let event = crate::relativity::Event::new(shot.camera_time(), shot.camera().position);
    let none = GeometryBuilder::default().build();
    let n = tessellated_triangles(geometry.unwrap_or(&none), &world.movers, event, limit);
    if n > MAX_TRIANGLES {
        return Err(format!(
            "{label}: tessellating to {limit} would make more than {MAX_TRIANGLES} triangles; \
             use a larger edge length or angle"
        ));
    }
    crate::world::geometry::check_triangle_budget(n as u64).map_err(|e| format!("{label}: {e}"))
}

/// The vertex morph of `geometry` (`None`: no static geometry) and the world's moving
/// objects for `shot`'s camera event and velocity.
pub fn morph_of(
    world: &World,
    shot: &Shot,
    geometry: Option<&Geometry>,
    max_edge: Option<EdgeLimit>,
    movers: MoverMorph,
) -> Result<MorphedWorld> {
    let event = crate::relativity::Event::new(shot.camera_time(), shot.camera().position);
    let boost = if shot.effects().aberration {
        shot.observer()
    } else {
        crate::relativity::Boost::IDENTITY
    };
    let none = GeometryBuilder::default().build();
    MorphedWorld::new(
        geometry.unwrap_or(&none),
        &world.movers,
        event,
        boost,
        max_edge,
        movers,
    )
    .map_err(|message| Error::Option {
        option: "--technique",
        message,
    })
}

impl Emulation for Params {
    fn label(&self) -> String {
        format!("vertex-morph{}", label_suffix(self.max_edge, self.movers))
    }

    fn check(&self, world: &World, shot: &Shot) -> std::result::Result<(), String> {
        check_tessellation(
            &self.label(),
            Some(&world.geometry),
            world,
            shot,
            self.max_edge,
        )
    }

    fn render(&self, world: &World, shot: &Shot) -> Result<Film> {
        let morph = morph_of(
            world,
            shot,
            Some(&world.geometry),
            self.max_edge,
            self.movers,
        )?;
        Ok(super::render_with_geometry(world, shot, &morph))
    }

    fn movers_alone(&self, _world: &World) -> std::result::Result<Technique, &'static str> {
        Ok(Technique::morphed_movers(self.max_edge, self.movers))
    }

    /// Eq. 5.1 on the morphed vertices.
    fn gpu_cost(&self, world: &World, shot: &Shot, pixels: u64) -> Option<GpuCost> {
        let vertices = morphed_vertices(world, shot, self.max_edge, true);
        let (instructions, cycles) = eq_5_1(vertices, pixels);
        Some(GpuCost {
            instructions,
            cycles,
            vertices,
            table_bytes: 0,
            taps_per_pixel: 0,
        })
    }
}
