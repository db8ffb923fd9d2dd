//! Moving objects in the scene file: `motion` tables → world lines, and the builders that keep
//! each world line's geometry in its own rest frame.

use super::Validator;
use crate::error::Result;
use crate::format::{MotionFile, Num, TransformFile};
use crate::spacetime::{Keyframe, Mover, WorldLine};
use crate::world::geometry::GeometryBuilder;
use glam::DVec3;
use toml::Spanned;

/// The static world's builder and one builder per distinct world line: objects that share a
/// world line (and anchor) share one rest frame, one BVH and one intersection per ray.
#[derive(Default)]
pub(in crate::loader) struct Builders {
    pub world: GeometryBuilder,
    movers: Vec<(String, WorldLine, DVec3, GeometryBuilder, bool)>,
}

/// An object's motion: its world line and its anchor (rest-frame coordinates).
pub(in crate::loader) type Motion = (WorldLine, DVec3, bool);

/// What motions are read against: the speed of light (seconds → light-travel units) and the
/// scene's journey (for the traveller's model).
pub(in crate::loader) struct Context<'a> {
    pub speed_of_light: f64,
    pub journey: Option<&'a crate::journey::Journey>,
}

impl Builders {
    /// The builder for objects with `motion` (`None`: the static world). `name` names a new
    /// moving object.
    pub fn get(&mut self, motion: Option<Motion>, name: &str) -> &mut GeometryBuilder {
        let Some((line, anchor, model)) = motion else {
            return &mut self.world;
        };
        let found = self
            .movers
            .iter()
            .position(|(_, l, a, _, m)| *l == line && *a == anchor && *m == model);
        let i = found.unwrap_or_else(|| {
            self.movers.push((
                name.to_owned(),
                line,
                anchor,
                GeometryBuilder::default(),
                model,
            ));
            self.movers.len() - 1
        });
        &mut self.movers[i].3
    }

    /// Builds the static world and every mover's rest-frame BVH.
    pub fn build(self) -> (crate::world::Geometry, Vec<Mover>) {
        let movers = self
            .movers
            .into_iter()
            .filter(|(.., b, _)| b.triangle_count() > 0)
            .map(|(name, line, anchor, b, traveller_model)| {
                let radius = b.bounding_radius(anchor);
                Mover {
                    name,
                    geometry: b.build(),
                    line,
                    anchor,
                    radius,
                    traveller_model,
                }
            })
            .collect();
        (self.world.build(), movers)
    }
}

impl Validator<'_> {
    /// The world line of an object with `motion`, anchored at its transform's position; `c`
    /// converts seconds to light-travel units.
    pub(in crate::loader) fn motion(
        &self,
        motion: &Option<Spanned<MotionFile>>,
        transform: &TransformFile,
        ctx: &Context,
    ) -> Result<Option<Motion>> {
        let c = ctx.speed_of_light;
        let Some(m) = motion else {
            return Ok(None);
        };
        let (f, span) = (m.get_ref(), m.span());
        let anchor = transform
            .position
            .as_ref()
            .map_or(DVec3::ZERO, |p| super::dv3(p.get_ref()));
        let speeds = [
            ("beta", &f.beta),
            ("gamma", &f.gamma),
            ("rapidity", &f.rapidity),
            ("one_minus_beta", &f.one_minus_beta),
            ("speed", &f.speed),
        ];
        let axis = f
            .direction
            .as_ref()
            .map_or(DVec3::ZERO, |d| super::dv3(d.get_ref()));
        let speed_given = speeds.iter().find(|(_, v)| v.is_some());
        if let (Some((key, _)), None) = (speed_given, &f.direction) {
            return Err(self.err(
                span,
                format!(
                    "a motion with a speed ({key}) needs its direction: add direction = [x, y, z] \
                     (world frame) to the motion"
                ),
            ));
        }
        let boost = self.speed("motion", &speeds, axis, f.direction.as_ref(), c)?;
        if f.journey == Some(true) {
            if boost.is_some() || f.keyframes.is_some() {
                return Err(self.err(
                    span,
                    "a motion follows the journey, or a speed, or keyframes: give one",
                ));
            }
            let j = ctx.journey.ok_or_else(|| {
                self.err(
                    span.clone(),
                    "motion.journey = true needs a [journey] in the scene",
                )
            })?;
            let line = crate::journey::views::model_world_line(j, j.end_time(), 512)
                .ok_or_else(|| self.err(span, "the journey's path cannot be followed"))?;
            return Ok(Some((line, anchor, true)));
        }
        let line = match (&f.keyframes, boost) {
            (Some(k), Some(_)) => {
                return Err(self.err(
                    k.span(),
                    "give either keyframes or a speed for a motion, not both",
                ));
            }
            (Some(k), None) => self.keyframes(k, c)?,
            (None, Some(boost)) => {
                let start = self.light_time(f.start.map_or(0.0, |s| s.0), c, span.clone())?;
                WorldLine::inertial(boost, start, anchor)
            }
            (None, None) => {
                return Err(self.err(
                    span,
                    "a motion needs a speed (beta, gamma, rapidity, one_minus_beta or speed) with \
                     a direction, or keyframes",
                ));
            }
        };
        Ok(Some((line, anchor, false)))
    }

    fn keyframes(&self, k: &Spanned<Vec<[Num; 4]>>, c: f64) -> Result<WorldLine> {
        let keys = k
            .get_ref()
            .iter()
            .map(|[t, x, y, z]| {
                Ok(Keyframe {
                    t: self.light_time(t.0, c, k.span())?,
                    position: DVec3::new(x.0, y.0, z.0),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        if keys.is_empty() {
            return Err(self.err(k.span(), "keyframes must list at least one [t, x, y, z]"));
        }
        // Which pair is wrong, and how: the times' order, or the speed between them.
        for (i, w) in keys.windows(2).enumerate() {
            let (dt, dx) = (w[1].t - w[0].t, (w[1].position - w[0].position).length());
            let pair = format!("keyframes[{i}] and keyframes[{}]", i + 1);
            if dt.is_nan() || dt <= 0.0 {
                return Err(self.err(
                    k.span(),
                    format!(
                        "{pair}: times must increase, found {} s then {} s",
                        k.get_ref()[i][0].0,
                        k.get_ref()[i + 1][0].0
                    ),
                ));
            }
            if dx >= dt {
                return Err(self.err(
                    k.span(),
                    format!(
                        "{pair}: the object would travel {dx} units in {} s, {:.6} times the \
                         speed of light; it must move slower than light (space the times further \
                         apart or the positions closer)",
                        dt / c,
                        dx / dt
                    ),
                ));
            }
        }
        WorldLine::keyframed(&keys).ok_or_else(|| {
            self.err(
                k.span(),
                "keyframe times must increase, and the object must travel less than light \
                 would between consecutive keyframes (speed below c)",
            )
        })
    }
}
