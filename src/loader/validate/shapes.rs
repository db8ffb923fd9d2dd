//! The procedural object kinds of the scene file, each placing itself through [`Shape`]: its
//! row of `procedural::KINDS` and how its mesh (and, for the clock, its material) comes from
//! the file's values, checked with file:line:column errors.

use super::{Procedural, Validator, v3};
use crate::error::Result;
use crate::format::{
    ClockFile, CuboidFile, GroundFile, HollowCubeFile, LatticeTowerFile, MaterialFile, MotionFile,
    SceneFile, SphereFile, TransformFile, TwistedTowerFile,
};
use crate::loader::procedural::{self, Kind};
use crate::world::geometry::MeshData;
use crate::world::material::{Albedo, Material};
use glam::Vec3;
use std::ops::Range;
use toml::Spanned;

impl Validator<'_> {
    /// Every procedural object of the file, kind by kind in the order of
    /// [`procedural::KINDS`], with its mesh and material built (defaults from that table),
    /// handed to `place` one after the other.
    pub(super) fn procedural<'f>(
        &self,
        f: &'f SceneFile,
        speed_of_light: f64,
        place: &mut dyn FnMut(Procedural<'f>) -> Result<()>,
    ) -> Result<()> {
        self.place_each(&f.ground, speed_of_light, place)?;
        self.place_each(&f.lattice_tower, speed_of_light, place)?;
        self.place_each(&f.twisted_tower, speed_of_light, place)?;
        self.place_each(&f.hollow_cube, speed_of_light, place)?;
        self.place_each(&f.sphere, speed_of_light, place)?;
        self.place_each(&f.cuboid, speed_of_light, place)?;
        self.place_each(&f.clock, speed_of_light, place)
    }

    /// The objects of one procedural kind, in file order: `name[i]`, mesh and material.
    fn place_each<'f, S: Shape>(
        &self,
        objects: &'f [Spanned<S>],
        speed_of_light: f64,
        place: &mut dyn FnMut(Procedural<'f>) -> Result<()>,
    ) -> Result<()> {
        let kind = procedural::kind(S::TABLE);
        for (i, o) in objects.iter().enumerate() {
            let (shape, span) = (o.get_ref(), o.span());
            let (transform, material, motion) = shape.common();
            let mesh = shape.mesh(self, kind, span.clone(), speed_of_light)?;
            let material = self.material(material, kind.albedo())?;
            place(Procedural {
                name: format!("{}[{i}]", kind.table),
                span,
                transform,
                motion,
                mesh,
                material: shape.material(self, material, speed_of_light)?,
            })?;
        }
        Ok(())
    }
}

/// One procedural object kind, as the file writes it.
pub(super) trait Shape {
    /// Its table in the file, and its row of `procedural::KINDS`.
    const TABLE: &'static str;

    /// Its transform, material and motion.
    fn common(&self) -> (&TransformFile, &MaterialFile, &Option<Spanned<MotionFile>>);

    /// Its mesh from the file's values (the defaults of `kind`); `span` is the object's, and
    /// `speed_of_light` turns seconds into light-travel units.
    fn mesh(
        &self,
        v: &Validator,
        kind: &Kind,
        span: Range<usize>,
        speed_of_light: f64,
    ) -> Result<MeshData>;

    /// Its material from the file's, for the kinds that add to it (the clock's face).
    fn material(&self, _v: &Validator, m: Material, _speed_of_light: f64) -> Result<Material> {
        Ok(m)
    }
}

/// `common` for the kinds whose only difference is the mesh.
macro_rules! common {
    () => {
        fn common(&self) -> (&TransformFile, &MaterialFile, &Option<Spanned<MotionFile>>) {
            Self::common(self)
        }
    };
}

impl Shape for GroundFile {
    const TABLE: &'static str = "ground";
    common!();

    fn mesh(&self, v: &Validator, k: &Kind, _: Range<usize>, _: f64) -> Result<MeshData> {
        let size = v.length(k, "size", &self.size, &[], "ground size")?;
        Ok(procedural::ground(size))
    }
}

impl Shape for LatticeTowerFile {
    const TABLE: &'static str = "lattice_tower";
    common!();

    fn mesh(&self, v: &Validator, k: &Kind, _: Range<usize>, _: f64) -> Result<MeshData> {
        let height = v.length(k, "height", &self.height, &[], "height")?;
        let known = [("height", height as f64)];
        let base = v.length(k, "base", &self.base, &known, "base")?;
        let levels = v.segments(k, "levels", &self.levels, 2)?;
        Ok(procedural::lattice_tower(height, base, levels))
    }
}

impl Shape for TwistedTowerFile {
    const TABLE: &'static str = "twisted_tower";
    common!();

    fn mesh(&self, v: &Validator, k: &Kind, _: Range<usize>, _: f64) -> Result<MeshData> {
        let height = v.length(k, "height", &self.height, &[], "height")?;
        let known = [("height", height as f64)];
        let width = v.length(k, "width", &self.width, &known, "width")?;
        let segments = v.segments(k, "segments", &self.segments, 1)?;
        let twist = self
            .twist_deg
            .map_or_else(|| k.default_of("twist_deg", &[]).unwrap_or(0.0), |x| x.0)
            .to_radians() as f32;
        Ok(procedural::twisted_tower(height, width, segments, twist))
    }
}

impl Shape for HollowCubeFile {
    const TABLE: &'static str = "hollow_cube";
    common!();

    fn mesh(&self, v: &Validator, k: &Kind, span: Range<usize>, _: f64) -> Result<MeshData> {
        let size = v.length(k, "size", &self.size, &[], "size")?;
        let bar = v.length(k, "bar", &self.bar, &[("size", size as f64)], "bar")?;
        if bar >= 0.5 * size {
            let at = self.bar.as_ref().map_or(span, |b| b.span());
            return Err(v.err(at, "bar must be thinner than half the size"));
        }
        Ok(procedural::hollow_cube(size, bar))
    }
}

impl Shape for SphereFile {
    const TABLE: &'static str = "sphere";
    common!();

    fn mesh(&self, v: &Validator, k: &Kind, _: Range<usize>, _: f64) -> Result<MeshData> {
        let radius = v.positive_at(&self.radius, "radius")?;
        let bands = v.segments(k, "segments", &self.segments, 2)?;
        Ok(procedural::sphere(radius, bands))
    }
}

impl Shape for CuboidFile {
    const TABLE: &'static str = "cuboid";
    common!();

    fn mesh(&self, v: &Validator, _: &Kind, _: Range<usize>, _: f64) -> Result<MeshData> {
        let size = v3(self.size.get_ref());
        if !(size.cmpgt(Vec3::ZERO).all() && size.is_finite()) {
            return Err(v.err(
                self.size.span(),
                "cuboid size components must be positive and below 3.4e38",
            ));
        }
        Ok(procedural::cuboid(size))
    }
}

impl ClockFile {
    /// The hand's period in light-travel units and its colour.
    fn hand(&self, v: &Validator, k: &Kind, speed_of_light: f64) -> Result<(f64, Vec3)> {
        let period = v.length(k, "period", &self.period, &[], "period")? as f64 * speed_of_light;
        let hand = match &self.hand {
            None => Vec3::splat(0.03),
            Some(h) => v.unit_interval(h, "hand")?,
        };
        Ok((period, hand))
    }
}

impl Shape for ClockFile {
    const TABLE: &'static str = "clock";
    common!();

    /// A disc; its hand is checked here too, before the material, as the file reads.
    fn mesh(&self, v: &Validator, k: &Kind, span: Range<usize>, c: f64) -> Result<MeshData> {
        let radius = v.length(k, "radius", &self.radius, &[], "radius")?;
        self.hand(v, k, c)?;
        if self.material.pattern.is_some() {
            return Err(v.err(span, "a clock's face takes an albedo, not a pattern"));
        }
        Ok(procedural::disc(radius, 96))
    }

    /// The face's albedo with the hand turning once per period of the clock's own time.
    fn material(&self, v: &Validator, mut m: Material, c: f64) -> Result<Material> {
        let (period, hand) = self.hand(v, procedural::kind(Self::TABLE), c)?;
        if let Albedo::Constant(face) = m.albedo {
            m.albedo = Albedo::Clock { period, face, hand };
        }
        Ok(m)
    }
}
