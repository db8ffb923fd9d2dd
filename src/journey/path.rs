//! A journey's path: a Catmull–Rom spline through the key positions (Catmull & Rom 1974; the
//! centripetal parameterisation of Yuksel, Schaefer & Keyser 2011, which never cusps or
//! overshoots between keys), re-parameterised by arc length so that the kinematics can place
//! the traveller by the distance travelled. Beyond the last key it continues straight.

use glam::DVec3;

/// Arc-length samples per spline segment.
const SAMPLES: usize = 256;

/// A smooth path through key positions, by arc length.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// (arc length, position) along the spline, increasing.
    table: Vec<(f64, DVec3)>,
}

impl Path {
    /// The spline through `keys` (at least two distinct consecutive points).
    pub fn through(keys: &[DVec3]) -> Option<Path> {
        if keys.len() < 2 || keys.windows(2).any(|w| (w[1] - w[0]).length() == 0.0) {
            return None;
        }
        // Phantom end points continue the first and last segments.
        let mut p = Vec::with_capacity(keys.len() + 2);
        p.push(2.0 * keys[0] - keys[1]);
        p.extend_from_slice(keys);
        p.push(2.0 * keys[keys.len() - 1] - keys[keys.len() - 2]);
        let mut table = vec![(0.0, keys[0])];
        for seg in 0..keys.len() - 1 {
            let [p0, p1, p2, p3] = [p[seg], p[seg + 1], p[seg + 2], p[seg + 3]];
            for k in 1..=SAMPLES {
                let x = centripetal(p0, p1, p2, p3, k as f64 / SAMPLES as f64);
                let (s, last) = *table.last().expect("starts non-empty");
                table.push((s + (x - last).length(), x));
            }
        }
        Some(Path { table })
    }

    /// Total length through the keys.
    pub fn length(&self) -> f64 {
        self.table.last().map_or(0.0, |e| e.0)
    }

    /// Position and unit tangent at arc length `s` (clamped at 0; straight on past the end).
    pub fn at(&self, s: f64) -> (DVec3, DVec3) {
        let s = s.max(0.0);
        let n = self.table.len();
        let i = self.table.partition_point(|e| e.0 <= s).clamp(1, n - 1);
        let (s0, x0) = self.table[i - 1];
        let (s1, x1) = self.table[i];
        let tangent = (x1 - x0).normalize();
        let position = if s >= self.length() {
            x1 + tangent * (s - s1)
        } else {
            x0.lerp(x1, (s - s0) / (s1 - s0).max(f64::MIN_POSITIVE))
        };
        (position, tangent)
    }
}

/// Centripetal Catmull–Rom between p1 and p2 at u ∈ [0, 1] (Barry–Goldman pyramid).
fn centripetal(p0: DVec3, p1: DVec3, p2: DVec3, p3: DVec3, u: f64) -> DVec3 {
    let knot = |a: DVec3, b: DVec3| (b - a).length().sqrt().max(1e-12);
    let t0 = 0.0;
    let t1 = t0 + knot(p0, p1);
    let t2 = t1 + knot(p1, p2);
    let t3 = t2 + knot(p2, p3);
    let t = t1 + u * (t2 - t1);
    let lerp = |a: DVec3, b: DVec3, ta: f64, tb: f64| {
        a * ((tb - t) / (tb - ta)) + b * ((t - ta) / (tb - ta))
    };
    let a1 = lerp(p0, p1, t0, t1);
    let a2 = lerp(p1, p2, t1, t2);
    let a3 = lerp(p2, p3, t2, t3);
    let b1 = lerp(a1, a2, t0, t2);
    let b2 = lerp(a2, a3, t1, t3);
    lerp(b1, b2, t1, t2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_keys_and_is_parameterised_by_length() {
        let keys = [
            DVec3::ZERO,
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::new(10.0, 0.0, -10.0),
        ];
        let p = Path::through(&keys).unwrap();
        // Arc length of the first segment lies between the chord and a generous bound.
        assert!(p.length() > 20.0 && p.length() < 25.0, "{}", p.length());
        assert!((p.at(0.0).0 - keys[0]).length() < 1e-12);
        assert!((p.at(p.length()).0 - keys[2]).length() < 1e-9);
        // Somewhere along it passes through the middle key.
        let closest = (0..2000)
            .map(|i| (p.at(p.length() * i as f64 / 2000.0).0 - keys[1]).length())
            .fold(f64::INFINITY, f64::min);
        assert!(closest < 0.02, "{closest}");
        // Straight on beyond the end, along the last tangent.
        let (end, t) = p.at(p.length());
        assert!((p.at(p.length() + 5.0).0 - (end + t * 5.0)).length() < 1e-9);
        // A straight line stays straight.
        let line = Path::through(&[DVec3::ZERO, DVec3::X * 3.0, DVec3::X * 7.0]).unwrap();
        assert!((line.length() - 7.0).abs() < 1e-9);
        assert!((line.at(4.5).0 - DVec3::X * 4.5).length() < 1e-9);
        assert!(Path::through(&[DVec3::ZERO]).is_none());
    }
}
