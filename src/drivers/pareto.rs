//! The study's bookkeeping, kept free of rendering so that it can be tested on synthetic data:
//! the Pareto front of (time, error), and the cheapest setting that reaches an error target.

/// One measured setting: its wall time (s) and its error (lower is better for both).
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    pub label: String,
    pub seconds: f64,
    pub error: f64,
}

/// The Pareto front: candidates that no other is at least as fast and as accurate as (and
/// strictly better in one), sorted by time. Candidates with a NaN are left out.
pub fn pareto_front(candidates: &[Candidate]) -> Vec<Candidate> {
    let valid: Vec<&Candidate> = candidates
        .iter()
        .filter(|c| c.seconds.is_finite() && c.error.is_finite())
        .collect();
    let mut front: Vec<Candidate> = valid
        .iter()
        .filter(|c| {
            !valid.iter().any(|o| {
                o.seconds <= c.seconds
                    && o.error <= c.error
                    && (o.seconds < c.seconds || o.error < c.error)
            })
        })
        .map(|c| (*c).clone())
        .collect();
    front.sort_by(|a, b| a.seconds.total_cmp(&b.seconds));
    front.dedup_by(|a, b| a.seconds == b.seconds && a.error == b.error);
    front
}

/// The fastest candidate whose error is below `target`, if any.
pub fn cheapest_below(candidates: &[Candidate], target: f64) -> Option<Candidate> {
    candidates
        .iter()
        .filter(|c| c.error < target && c.seconds.is_finite())
        .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
        .cloned()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(label: &str, seconds: f64, error: f64) -> Candidate {
        Candidate {
            label: label.into(),
            seconds,
            error,
        }
    }

    #[test]
    fn pareto_front_drops_dominated_points() {
        let pts = [
            c("a", 1.0, 0.5),
            c("b", 2.0, 0.2),
            c("c", 2.5, 0.3), // dominated by b
            c("d", 4.0, 0.05),
            c("e", 4.0, 0.06), // dominated by d (same time, worse)
            c("f", 0.5, f64::NAN),
        ];
        let front: Vec<String> = pareto_front(&pts).into_iter().map(|c| c.label).collect();
        assert_eq!(front, ["a", "b", "d"]);
    }

    #[test]
    fn cheapest_setting_reaching_a_target() {
        let pts = [c("a", 1.0, 0.5), c("b", 2.0, 0.04), c("d", 4.0, 0.01)];
        assert_eq!(cheapest_below(&pts, 0.05).unwrap().label, "b");
        assert_eq!(cheapest_below(&pts, 0.02).unwrap().label, "d");
        assert!(cheapest_below(&pts, 0.001).is_none());
    }
}
