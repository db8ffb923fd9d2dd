//! The cost of each effect on its own: the effects switched on one after the other, and the
//! parts of the scene each timed against the render without it.

use super::{Plan, study_error, timed, with_spp};
use crate::drivers::timing::Timing;
use crate::error::Result;
use crate::relativity::Boost;
use crate::shot::{Effects, Shot, Visible};
use crate::techniques::Technique;
use crate::world::World;

/// The cost of one effect.
#[derive(Clone, Debug, serde::Serialize)]
pub struct EffectCost {
    pub effect: String,
    #[serde(flatten)]
    pub timing: Timing,
    /// Over the previous line (the effects are switched on one after the other), or over the
    /// render without this part; `None` for the first line, the baseline.
    pub added_seconds: Option<f64>,
    /// What the two timings' spreads allow the difference to be off by: half the sum of their
    /// ranges (max − min). An `added_seconds` smaller than this is not a measured cost.
    pub added_noise_seconds: f64,
}

impl EffectCost {
    pub(super) fn new(effect: String, with: Timing, without: Option<Timing>) -> Self {
        let range = |t: &Timing| t.seconds_max - t.seconds_min;
        EffectCost {
            effect,
            timing: with,
            added_seconds: without.map(|w| with.seconds - w.seconds),
            added_noise_seconds: without.map_or(0.0, |w| 0.5 * (range(&with) + range(&w))),
        }
    }

    /// The added time as the report states it: a signed time, or "within noise".
    pub fn added_text(&self) -> String {
        match self.added_seconds {
            None => "(baseline)".into(),
            Some(a) if a.abs() <= self.added_noise_seconds => {
                format!("within noise (±{:.3} s)", self.added_noise_seconds)
            }
            Some(a) => format!("{a:+.3} s (±{:.3})", self.added_noise_seconds),
        }
    }
}

/// One change to a shot (switching an effect on).
type Step = Box<dyn Fn(&mut Shot) -> std::result::Result<(), String>>;

/// The time each effect adds, switched on one after the other at the base sample count.
pub(super) fn effect_costs(
    world: &World,
    shot: &Shot,
    plan: Plan,
    progress: &dyn Fn(&str),
) -> Result<Vec<EffectCost>> {
    let mut shot = with_spp(shot, plan.base_spp())?;
    let observer = shot.observer();
    let moving = if observer.is_identity() {
        Boost::from_beta(-shot.camera().observer_from_camera.z_axis, 0.9).unwrap_or(observer)
    } else {
        observer
    };
    let effects = |s: &mut Shot, change: fn(&mut Effects)| {
        let mut e = s.effects();
        change(&mut e);
        s.set_effects(e);
        Ok::<(), String>(())
    };
    let mut steps: Vec<(&str, Step)> = vec![
        (
            "classical (observer at rest)",
            Box::new(move |s: &mut Shot| {
                s.set_observer(Boost::IDENTITY);
                effects(s, |e| {
                    e.headlight = false;
                    e.doppler = false;
                })
            }),
        ),
        (
            "+ aberration",
            Box::new(move |s: &mut Shot| {
                s.set_observer(moving);
                Ok(())
            }),
        ),
        (
            "+ headlight (D⁴)",
            Box::new(move |s: &mut Shot| effects(s, |e| e.headlight = true)),
        ),
        (
            "+ Doppler (spectral, D⁵)",
            Box::new(move |s: &mut Shot| effects(s, |e| e.doppler = true)),
        ),
    ];
    if !world.stars.is_empty() {
        steps.insert(
            1,
            (
                "stars (all of them, at rest)",
                Box::new(|_: &mut Shot| Ok(())),
            ),
        );
    }
    let mut out: Vec<EffectCost> = Vec::new();
    for (name, step) in steps {
        progress(name);
        step(&mut shot).map_err(study_error)?;
        let (_, t) = timed(world, &shot, Technique::GROUND_TRUTH)?;
        out.push(EffectCost::new(
            name.into(),
            t,
            out.last().map(|l| l.timing),
        ));
    }
    // Parts of the scene, each timed against the render without it.
    let all = out.last().map(|l| l.timing);
    let without = |part: fn(&mut Visible)| -> Result<Timing> {
        let mut v = shot.visible();
        part(&mut v);
        let mut s = shot.clone();
        s.set_visible(v);
        Ok(timed(world, &s, Technique::GROUND_TRUTH)?.1)
    };
    if let (false, Some(all)) = (world.stars.is_empty(), all) {
        progress("without the star sky");
        let t = without(|v| v.stars = false)?;
        let name = format!("star sky ({} stars)", world.stars.len());
        out.push(EffectCost::new(name, all, Some(t)));
    }
    if let (false, Some(all)) = (world.movers.is_empty(), all) {
        progress("without moving objects");
        let t = without(|v| v.movers = false)?;
        let name = format!("moving objects ({} world lines)", world.movers.len());
        out.push(EffectCost::new(name, all, Some(t)));
    }
    Ok(out)
}
