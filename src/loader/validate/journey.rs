//! The scene file's `[journey]`: the path, its speeds (keyed, or a constant proper
//! acceleration), where the traveller looks, and the views of multi-view journeys.

use super::{Validator, dv3};
use crate::error::Result;
use crate::format::{self as file, Num};
use crate::relativity::Boost;
use crate::shot::limits::*;
use glam::DVec3;
use toml::Spanned;

impl Validator<'_> {
    pub(super) fn journey(&self, j: &file::JourneyFile, c: f64) -> Result<crate::journey::Journey> {
        use crate::journey::{Journey, Spacing, kinematics::Kinematics, path::Path};
        let keys: Vec<DVec3> = j.path.get_ref().iter().map(dv3).collect();
        let path = Path::through(&keys).ok_or_else(|| {
            self.err(
                j.path.span(),
                "the path needs at least two key positions, consecutive ones distinct",
            )
        })?;
        let given = [
            j.acceleration.as_ref().map(|a| a.span()),
            j.speeds.as_ref().map(|a| a.span()),
            j.velocities.as_ref().map(|a| a.span()),
        ];
        if let Some(second) = given.iter().flatten().nth(1) {
            return Err(self.err(
                second.clone(),
                "give one of acceleration, speeds or velocities for a journey",
            ));
        }
        let profile = match (&j.acceleration, &j.speeds, &j.velocities) {
            (Some(a), ..) => Kinematics::Accelerate(self.acceleration(j, a, c)?),
            (_, Some(k), _) => Kinematics::Keyed(self.speed_keys(k, c)?),
            (.., Some(v)) => {
                let pairs = |k: &Spanned<Vec<[Num; 2]>>| -> Vec<(f64, f64)> {
                    k.get_ref().iter().map(|[t, x]| (t.0, x.0)).collect()
                };
                let light = match &j.speed_of_light_keys {
                    Some(l) => pairs(l),
                    None => vec![(0.0, c)],
                };
                Kinematics::SlowLight(
                    crate::journey::kinematics::SlowLight::new(pairs(v), light).ok_or_else(
                        || {
                            self.err(
                            v.span(),
                            "journey.velocities and speed_of_light_keys need increasing times from \
                             t >= 0, speeds >= 0 and below the speed of light at every key",
                        )
                        },
                    )?,
                )
            }
            _ => {
                return Err(self.err(
                    j.path.span(),
                    "a journey needs acceleration = … (proper, from rest), speeds = [[t, beta], …] \
                     or velocities = [[t, v], …]",
                ));
            }
        };
        if let (Some(l), None) = (&j.speed_of_light_keys, &j.velocities) {
            return Err(self.err(
                l.span(),
                "speed_of_light_keys go with velocities = [[t, v], …] (speeds in scene units)",
            ));
        }
        let duration = self.num_in(&j.duration, |x| x > 0.0, "duration must be positive")?;
        Ok(Journey {
            path,
            profile,
            frames: self.count(&j.frames, 48, FRAMES, "journey.frames")? as u32,
            spacing: match j.spacing {
                None | Some(file::Spacing::WorldTime) => Spacing::WorldTime,
                Some(file::Spacing::ProperTime) => Spacing::ProperTime,
            },
            duration,
            look_at: j.look_at.as_ref().map(dv3),
            look_keys: self.look_keys(j)?,
            start_time: 0.0,
            views: self.views(&j.view)?,
            layout: match j.layout.unwrap_or_default() {
                file::Layout::Separate => crate::journey::views::Layout::Separate,
                file::Layout::SideBySide => crate::journey::views::Layout::SideBySide,
            },
        })
    }

    /// Constant proper acceleration `a` up to the journey's top speed.
    pub(super) fn acceleration(
        &self,
        j: &file::JourneyFile,
        a: &Spanned<Num>,
        c: f64,
    ) -> Result<crate::journey::kinematics::Profile> {
        let acceleration = self.num_in(a, |x| x > 0.0, "acceleration must be positive")?;
        let tops = [
            ("max_beta", &j.max_beta),
            ("max_gamma", &j.max_gamma),
            ("max_rapidity", &j.max_rapidity),
        ];
        let given: Vec<_> = tops
            .iter()
            .filter_map(|(k, v)| v.as_ref().map(|v| (*k, v)))
            .collect();
        let max_rapidity = match given.as_slice() {
            [] => 0.99f64.atanh(),
            [(key, v)] => {
                let x = v.get_ref().0;
                let b = match *key {
                    "max_beta" => Boost::from_beta(DVec3::X, x),
                    "max_gamma" => Boost::from_gamma(DVec3::X, x),
                    _ => Boost::from_rapidity(DVec3::X, x),
                };
                let b = b.map_err(|e| self.err(v.span(), format!("journey.{key}: {e}")))?;
                if b.rapidity() == 0.0 {
                    return Err(self.err(v.span(), "the top speed must be above zero"));
                }
                b.rapidity()
            }
            [_, (b, v), ..] => {
                return Err(self.err(
                    v.span(),
                    format!("give at most one top speed, found {b} too"),
                ));
            }
        };
        Ok(crate::journey::kinematics::Profile {
            acceleration,
            max_rapidity,
            speed_of_light: c,
        })
    }

    /// Keyed look-at points `[[t, x, y, z], ...]`, times increasing.
    pub(super) fn look_keys(&self, j: &file::JourneyFile) -> Result<Vec<(f64, DVec3)>> {
        let Some(k) = &j.look_at_keys else {
            return Ok(Vec::new());
        };
        if j.look_at.is_some() {
            return Err(self.err(k.span(), "give look_at or look_at_keys, not both"));
        }
        let keys: Vec<(f64, DVec3)> = k
            .get_ref()
            .iter()
            .map(|[t, x, y, z]| (t.0, DVec3::new(x.0, y.0, z.0)))
            .collect();
        if keys.is_empty() || keys.windows(2).any(|w| w[1].0 <= w[0].0) {
            return Err(self.err(
                k.span(),
                "look_at_keys needs [t, x, y, z] entries with increasing times",
            ));
        }
        Ok(keys)
    }

    /// Keyed speeds `[[t, beta], ...]`.
    pub(super) fn speed_keys(
        &self,
        k: &Spanned<Vec<[Num; 2]>>,
        c: f64,
    ) -> Result<crate::journey::kinematics::SpeedKeys> {
        let keys = k
            .get_ref()
            .iter()
            .map(|[t, beta]| {
                Boost::from_beta(DVec3::X, beta.0)
                    .map(|b| (t.0, b.rapidity()))
                    .map_err(|e| self.err(k.span(), format!("journey.speeds: {e}")))
            })
            .collect::<Result<Vec<_>>>()?;
        crate::journey::kinematics::SpeedKeys::new(keys, c).ok_or_else(|| {
            self.err(
                k.span(),
                "journey.speeds needs [t, beta] pairs with times increasing from t >= 0",
            )
        })
    }

    pub(super) fn views(
        &self,
        views: &[Spanned<file::ViewFile>],
    ) -> Result<Vec<crate::journey::views::View>> {
        use crate::journey::views::View;
        views
            .iter()
            .map(|v| {
                let (f, span) = (v.get_ref(), v.span());
                let fov_deg = match &f.fov_deg {
                    None => None,
                    Some(x) => Some(self.num_in(
                        x,
                        |x| x > 0.0 && x < 180.0,
                        "fov_deg must lie strictly between 0 and 180",
                    )?),
                };
                Ok(match f.kind {
                    file::ViewKind::Traveller => View::Traveller,
                    file::ViewKind::Rear => View::Rear,
                    file::ViewKind::Observer => View::Observer {
                        position: f.position.as_ref().map(dv3).ok_or_else(|| {
                            self.err(span, "an observer view needs a position = [x, y, z]")
                        })?,
                        look_at: f.look_at.as_ref().map(dv3),
                        fov_deg,
                    },
                })
            })
            .collect()
    }
}
