//! The ground truth as a technique: terrell's exact per-pixel spacetime ray tracing, the
//! reference every emulated technique is measured against.

use super::{Emulation, Kind, Technique};
use crate::error::Result;
use crate::render::Film;
use crate::shot::Shot;
use crate::world::World;

/// The ground truth takes no options.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Params;

pub const KIND: Kind = Kind {
    name: "ground-truth",
    grammar: "ground-truth",
    summary: "exact per-pixel spacetime ray tracing (the reference)",
    parse: |spec, options| match options {
        [] => Ok(Technique::GroundTruth(Params)),
        _ => Err(super::unknown(spec)),
    },
    viewer: &["ground-truth"],
    cost_curve: Some(|_| Technique::GroundTruth(Params)),
};

impl Emulation for Params {
    fn label(&self) -> String {
        "ground-truth".into()
    }

    fn render(&self, world: &World, shot: &Shot) -> Result<Film> {
        crate::render::render(world, shot, &|_, _| {})
    }
}
