//! A technique's handling of moving objects alone: the exact trace of the static scene, with
//! the moving objects drawn by the vertex morph where they are nearer. Not a technique of its
//! own but the error budget's movers part ([`Technique::movers_alone`]).

use super::vertex_morph::{self, EdgeLimit, MorphedWorld, MoverMorph};
use super::{Emulation, Kind, Technique};
use crate::error::Result;
use crate::render::{Film, TechniqueGeometry};
use crate::shot::Shot;
use crate::spacetime::{Mover, SpacetimeHit};
use crate::world::World;
use glam::DVec3;

/// The moving objects' tessellation (`None`: their own triangles) and placement.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Params {
    pub max_edge: Option<EdgeLimit>,
    pub movers: MoverMorph,
}

pub const KIND: Kind = Kind {
    name: "ground-truth:morphed-movers",
    grammar: "ground-truth:morphed-movers[:EDGE|:Ndeg][:thesis]",
    summary: "the exact static scene, moving objects by the vertex morph (error budget)",
    // The vertex morph's options.
    parse: |spec, options| {
        let p = vertex_morph::parse_options(spec, options)?;
        Ok(Technique::MorphedMovers(Params {
            max_edge: p.max_edge,
            movers: p.movers,
        }))
    },
    viewer: &[],
    cost_curve: None,
};

impl Emulation for Params {
    fn label(&self) -> String {
        format!(
            "ground-truth-morphed-movers{}",
            vertex_morph::label_suffix(self.max_edge, self.movers)
        )
    }

    fn check(&self, world: &World, shot: &Shot) -> std::result::Result<(), String> {
        vertex_morph::check_tessellation(&self.label(), None, world, shot, self.max_edge)
    }

    fn render(&self, world: &World, shot: &Shot) -> Result<Film> {
        let morph = vertex_morph::morph_of(world, shot, None, self.max_edge, self.movers)?;
        Ok(super::render_with_geometry(
            world,
            shot,
            &OverExactStatic(&morph),
        ))
    }
}

/// Morphed moving objects over the exact static scene, the nearer of the two winning (as the
/// cube map composites its movers).
struct OverExactStatic<'m>(&'m MorphedWorld);

impl TechniqueGeometry for OverExactStatic<'_> {
    fn trace(
        &self,
        dir_obs: DVec3,
        dir_world: DVec3,
        movers: &[Mover],
        exact_static: &dyn Fn(DVec3) -> Option<SpacetimeHit>,
    ) -> Option<SpacetimeHit> {
        let fixed = exact_static(dir_world);
        match (fixed, self.0.trace(dir_obs, movers)) {
            (Some(f), Some(m)) => Some(if m.mu < f.mu { m } else { f }),
            (f, m) => f.or(m),
        }
    }
}
