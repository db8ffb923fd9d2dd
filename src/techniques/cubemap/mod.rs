//! The thesis's cube-map pixel-morph technique (thesis §7.1, §7.5, eq. 2.4), emulated: a cube
//! map rendered at rest ([`cube`]), every pixel's aberrated direction looked up in it.

pub mod cube;

pub use cube::{Cubemap, Filter};

use super::cost::{CUBE_TEXEL_BYTES, GpuCost, eq_5_1, eq_5_2};
use super::vertex_morph::{DEFAULT_TESSELLATION, MorphedWorld, MoverMorph};
use super::vertex_morph::{morphed_vertices, placement_suffix};
use super::{ColourModel, Emulation, Kind, Technique};
use crate::error::{Error, Result};
use crate::render::Film;
use crate::shot::Shot;
use crate::world::{GeometryBuilder, World};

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

/// A cube map of `size`² per face with `spp` samples per texel (default: the scene's samples
/// per pixel), sampled with `filter`; moving objects as `movers` says.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Params {
    pub size: u32,
    pub filter: Filter,
    pub spp: Option<u32>,
    pub movers: CubeMovers,
}

/// The face size when none is named.
pub const DEFAULT_SIZE: u32 = 1024;

pub const KIND: Kind = Kind {
    name: "cubemap",
    grammar: "cubemap[:SIZE][:nearest|bilinear|trilinear][:thesis|:in-faces]",
    summary: "a cube map rendered at rest, looked up per pixel (thesis §7.1, §7.5)",
    parse,
    viewer: &["cubemap:256", "cubemap:512", "cubemap:1024"],
    cost_curve: Some(|c| {
        Technique::Cubemap(Params {
            size: c.cube_size,
            filter: Filter::Bilinear,
            spp: Some(c.cube_spp),
            movers: CubeMovers::default(),
        })
    }),
};

/// `spec`'s options in any order: a face size, a filter and a way of drawing moving objects.
fn parse(spec: &str, options: &[&str]) -> std::result::Result<Technique, String> {
    let twice = |what: &str| Err(format!("{spec:?} names its {what} twice"));
    let (mut size, mut filter, mut movers) = (None, None, None);
    for &o in options {
        match o {
            "nearest" | "bilinear" | "trilinear" if filter.is_some() => return twice("filter"),
            "nearest" => filter = Some(Filter::Nearest),
            "bilinear" => filter = Some(Filter::Bilinear),
            "trilinear" => filter = Some(Filter::Trilinear),
            "thesis" | "light-cone" | "in-faces" if movers.is_some() => return twice("movers"),
            "thesis" => movers = Some(CubeMovers::Composited(MoverMorph::Thesis)),
            "light-cone" => movers = Some(CubeMovers::Composited(MoverMorph::LightCone)),
            "in-faces" => movers = Some(CubeMovers::InFaces),
            v if size.is_some() => {
                return Err(format!(
                    "{spec:?}: {v:?} is not a filter (nearest, bilinear, trilinear) or a way of \
                     drawing moving objects (thesis, light-cone, in-faces)"
                ));
            }
            v => {
                let n = v.parse::<u32>().ok().filter(|n| (1..=8192).contains(n));
                size = Some(n.ok_or_else(|| {
                    format!("cube face size must be 1..8192, found {v:?} in {spec:?}")
                })?)
            }
        }
    }
    Ok(Technique::Cubemap(Params {
        size: size.unwrap_or(DEFAULT_SIZE),
        filter: filter.unwrap_or(Filter::Bilinear),
        spp: None,
        movers: movers.unwrap_or_default(),
    }))
}

impl Params {
    /// Whether moving objects are drawn by the vertex morph over the cube in `world`.
    fn composited(&self, world: &World) -> Option<MoverMorph> {
        match self.movers {
            CubeMovers::Composited(m) if !world.movers.is_empty() => Some(m),
            _ => None,
        }
    }
}

impl Emulation for Params {
    fn label(&self) -> String {
        let m = match self.movers {
            CubeMovers::Composited(m) => placement_suffix(m),
            CubeMovers::InFaces => "-in-faces",
        };
        let filter = format!("{:?}", self.filter).to_lowercase();
        format!("cubemap-{}-{filter}{m}", self.size)
    }

    fn render(&self, world: &World, shot: &Shot) -> Result<Film> {
        // The thesis's combination: the static scene from the cube, moving objects by the
        // vertex morph composited over it; or everything in the faces.
        let morph = self.composited(world);
        let spp = self.spp.unwrap_or(shot.settings().spp);
        let cube = Cubemap::render(world, shot, self.size, spp, morph.is_some())?;
        let movers = match morph {
            Some(placement) => {
                let event =
                    crate::relativity::Event::new(shot.camera_time(), shot.camera().position);
                let morphed = MorphedWorld::new(
                    &GeometryBuilder::default().build(),
                    &world.movers,
                    event,
                    shot.observer(),
                    Some(DEFAULT_TESSELLATION),
                    placement,
                )
                .map_err(|message| Error::Option {
                    option: "--technique",
                    message,
                })?;
                Some(morphed)
            }
            None => None,
        };
        Ok(cube.image(world, shot, self.filter, movers.as_ref()))
    }

    /// The composited movers are the vertex morph's, at its default tessellation.
    fn movers_alone(&self, _world: &World) -> std::result::Result<Technique, &'static str> {
        match self.movers {
            CubeMovers::Composited(movers) => Ok(Technique::morphed_movers(
                Some(DEFAULT_TESSELLATION),
                movers,
            )),
            CubeMovers::InFaces => Err("in the faces"),
        }
    }

    /// The faces hold RGB: the spectral model shifts the looked-up colour.
    fn colour_on_exact_geometry(&self, colour: ColourModel) -> ColourModel {
        match colour {
            ColourModel::Spectral => ColourModel::SpectralOfRgb,
            c => c,
        }
    }

    /// Eq. 5.2 on the faces' vertices, plus eq. 5.1 on composited movers; the faces' texels
    /// (and their mip chain) as the table.
    fn gpu_cost(&self, world: &World, shot: &Shot, pixels: u64) -> Option<GpuCost> {
        let composited = self.composited(world).is_some();
        let movers: u64 = world
            .movers
            .iter()
            .map(|m| m.geometry.accel.len() as u64)
            .sum();
        let in_faces =
            3 * world.geometry.accel.len() as u64 + if composited { 0 } else { 3 * movers };
        let (mut instructions, mut cycles) = eq_5_2(in_faces, self.size as u64, pixels);
        let mut vertices = 6 * in_faces;
        if composited {
            let v = morphed_vertices(world, shot, Some(DEFAULT_TESSELLATION), false);
            let (i, c) = eq_5_1(v, pixels);
            (instructions, cycles, vertices) = (instructions + i, cycles + c, vertices + v);
        }
        let face = self.size as u64 * self.size as u64;
        let (mips, taps) = match self.filter {
            Filter::Nearest => (face, 1),
            Filter::Bilinear => (face, 4),
            // A full mip chain adds a third; two bilinear levels per lookup.
            Filter::Trilinear => (face * 4 / 3, 8),
        };
        Some(GpuCost {
            instructions,
            cycles,
            vertices,
            table_bytes: 6 * mips * CUBE_TEXEL_BYTES,
            taps_per_pixel: taps,
        })
    }
}
