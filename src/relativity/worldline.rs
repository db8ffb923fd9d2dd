//! World lines of moving objects: piecewise inertial motion, and the rest frame of each piece.
//!
//! An object's geometry is written in its own rest frame, placed as the scene file places it.
//! Its *anchor* (the object's position in the file) follows a world line made of inertial
//! pieces. On piece i the rest frame is the boost by the piece's velocity about the event
//! (tᵢ, pᵢ) at which the anchor is at pᵢ, translated so that the anchor keeps its file
//! coordinates: x_rest = anchor + [Λᵢ (E − (tᵢ, pᵢ))]ₓ. So in the world the shape is
//! Lorentz-contracted about its anchor, and it has its file shape in its own frame.

use crate::relativity::{Boost, Event, Lorentz};
use glam::DVec3;

/// One inertial piece of a world line, valid for world times in [`from`, `to`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// The velocity of the rest frame relative to the world (stable directions, D).
    pub boost: Boost,
    /// The same boost as a matrix (for events).
    lorentz: Lorentz,
    /// The event at which the anchor is at `origin.x`, in world coordinates.
    origin: Event,
    /// The object's proper time at `origin` (its clocks read this there).
    proper_time: f64,
    /// β·n, the anchor's world-frame velocity.
    pub velocity: DVec3,
    /// World-time interval of the piece.
    pub from: f64,
    pub to: f64,
}

impl Piece {
    /// The anchor's world position at world time `t` (on this piece's straight line).
    #[inline]
    pub fn anchor_at(&self, t: f64) -> DVec3 {
        self.origin.x + self.velocity * (t - self.origin.t)
    }

    /// The rest-frame coordinates of world event `e`: time is the object's proper time, and
    /// space the object's file coordinates (see the module comment).
    #[inline]
    pub fn to_rest(&self, e: Event, anchor: DVec3) -> Event {
        let r = self.lorentz.apply(e - self.origin);
        Event::new(r.t + self.proper_time, r.x + anchor)
    }

    /// True when world time `t` lies on this piece.
    #[inline]
    pub fn covers(&self, t: f64) -> bool {
        t >= self.from && t < self.to
    }
}

/// A piecewise inertial world line of an object's anchor.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldLine {
    pub pieces: Vec<Piece>,
}

/// A point the anchor passes: world time (length units, c = 1) and position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keyframe {
    pub t: f64,
    pub position: DVec3,
}

impl WorldLine {
    /// Constant velocity `boost` forever; the anchor is at `position` at world time `t`, and the
    /// object's clocks read zero there.
    pub fn inertial(boost: Boost, t: f64, position: DVec3) -> Self {
        WorldLine {
            pieces: vec![piece(
                boost,
                Event::new(t, position),
                0.0,
                f64::MIN,
                f64::MAX,
            )],
        }
    }

    /// Straight pieces between keyframes (sorted by time, each step slower than light, which
    /// the caller checks: `None` otherwise); at rest at the first keyframe before it and at the
    /// last one after it. Clocks read zero at the first keyframe.
    pub fn keyframed(keys: &[Keyframe]) -> Option<Self> {
        let first = keys.first()?;
        let mut pieces = vec![piece(
            Boost::IDENTITY,
            Event::new(first.t, first.position),
            0.0,
            f64::MIN,
            first.t,
        )];
        let mut proper = 0.0;
        for w in keys.windows(2) {
            let (a, b) = (w[0], w[1]);
            let dt = b.t - a.t;
            let dx = b.position - a.position;
            if dt.is_nan() || dt <= 0.0 || dx.length() >= dt {
                return None;
            }
            let boost = if dx == DVec3::ZERO {
                Boost::IDENTITY
            } else {
                Boost::from_beta(dx, dx.length() / dt).ok()?
            };
            pieces.push(piece(boost, Event::new(a.t, a.position), proper, a.t, b.t));
            // Proper time elapsed on the piece: Δτ = Δt/γ.
            proper += dt / boost.gamma();
        }
        let last = keys.last()?;
        pieces.push(piece(
            Boost::IDENTITY,
            Event::new(last.t, last.position),
            proper,
            last.t,
            f64::MAX,
        ));
        Some(WorldLine { pieces })
    }

    /// The index of the piece on which world time `t` lies (the pieces cover all times).
    pub fn piece_index(&self, t: f64) -> usize {
        self.pieces
            .iter()
            .position(|p| p.covers(t))
            .unwrap_or(self.pieces.len() - 1)
    }

    /// The piece on which world time `t` lies.
    pub fn piece_at(&self, t: f64) -> &Piece {
        &self.pieces[self.piece_index(t)]
    }
}

fn piece(boost: Boost, origin: Event, proper_time: f64, from: f64, to: f64) -> Piece {
    Piece {
        boost,
        lorentz: Lorentz::boost(&boost),
        origin,
        proper_time,
        velocity: boost.axis() * boost.beta(),
        from,
        to,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_anchor_is_at_rest_at_its_file_position_in_its_own_frame() {
        let boost = Boost::from_beta(DVec3::X, 0.9).unwrap();
        let anchor = DVec3::new(1.0, 2.0, 3.0);
        let line = WorldLine::inertial(boost, 10.0, DVec3::new(-5.0, 2.0, 3.0));
        let p = &line.pieces[0];
        for t in [-100.0, 0.0, 10.0, 50.0] {
            let e = Event::new(t, p.anchor_at(t));
            let r = p.to_rest(e, anchor);
            assert!((r.x - anchor).length() < 1e-12, "{t}: {}", r.x);
            // Proper time: (t − 10)/γ.
            assert!((r.t - (t - 10.0) / boost.gamma()).abs() < 1e-12);
        }
    }

    #[test]
    fn keyframes_give_continuous_positions_and_proper_time() {
        let keys = [
            Keyframe {
                t: 0.0,
                position: DVec3::ZERO,
            },
            Keyframe {
                t: 10.0,
                position: DVec3::new(6.0, 0.0, 0.0),
            },
            Keyframe {
                t: 20.0,
                position: DVec3::new(6.0, 8.0, 0.0),
            },
        ];
        let line = WorldLine::keyframed(&keys).unwrap();
        assert_eq!(line.pieces.len(), 4);
        let anchor = DVec3::ZERO;
        let at = |t: f64| {
            let p = line.piece_at(t);
            (
                p.anchor_at(t),
                p.to_rest(Event::new(t, p.anchor_at(t)), anchor).t,
            )
        };
        assert_eq!(at(-5.0).0, DVec3::ZERO);
        assert!((at(10.0).0 - DVec3::new(6.0, 0.0, 0.0)).length() < 1e-12);
        // 10 s at β = 0.6 (γ = 1.25), then 10 s at β = 0.8 (γ = 5/3).
        assert!((at(10.0).1 - 8.0).abs() < 1e-12);
        assert!((at(20.0).1 - 14.0).abs() < 1e-12);
        assert!((at(30.0).1 - 24.0).abs() < 1e-12);
        // Faster than light between keyframes is refused.
        let bad = [
            keys[0],
            Keyframe {
                t: 1.0,
                position: DVec3::X * 2.0,
            },
        ];
        assert!(WorldLine::keyframed(&bad).is_none());
    }
}
