//! Timings a comparison can state: a render is repeated until the median of its wall times is
//! stable, and the spread of the runs is reported beside it (one run of a few milliseconds on a
//! busy machine says little). Renders are deterministic, so every run gives the same image.

/// The wall times of one render's runs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Timing {
    /// Median wall time, s.
    pub seconds: f64,
    /// Fastest and slowest run, s.
    pub seconds_min: f64,
    pub seconds_max: f64,
    pub runs: u32,
}

/// At least this many runs before the median may be called stable…
pub const MIN_RUNS: usize = 3;
/// …and at most this many.
pub const MAX_RUNS: usize = 9;
/// Stable: a further run moves the median by at most this fraction.
pub const STABLE: f64 = 0.02;

impl Timing {
    /// The timing of `samples` (seconds, at least one).
    pub fn of(samples: &[f64]) -> Timing {
        let mut sorted = samples.to_vec();
        sorted.sort_by(f64::total_cmp);
        Timing {
            seconds: median(&sorted),
            seconds_min: sorted.first().copied().unwrap_or(0.0),
            seconds_max: sorted.last().copied().unwrap_or(0.0),
            runs: sorted.len() as u32,
        }
    }

    /// The spread as a fraction of the median: (max − min) / median.
    pub fn spread(&self) -> f64 {
        if self.seconds > 0.0 {
            (self.seconds_max - self.seconds_min) / self.seconds
        } else {
            0.0
        }
    }
}

/// Median of sorted values (the mean of the middle two for an even count).
fn median(sorted: &[f64]) -> f64 {
    match sorted.len() {
        0 => 0.0,
        n if n % 2 == 1 => sorted[n / 2],
        n => 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]),
    }
}

/// Whether the median of `samples` has settled: [`MIN_RUNS`] reached and the last run moved
/// it by at most [`STABLE`], or [`MAX_RUNS`] reached.
pub fn settled(samples: &[f64]) -> bool {
    let n = samples.len();
    if n >= MAX_RUNS {
        return true;
    }
    if n < MIN_RUNS {
        return false;
    }
    let now = Timing::of(samples).seconds;
    let before = Timing::of(&samples[..n - 1]).seconds;
    (now - before).abs() <= STABLE * now.max(f64::MIN_POSITIVE)
}

/// Runs `run` until its median wall time settles ([`settled`]); the first run's result and
/// the timing of all runs.
pub fn timed<T, E>(mut run: impl FnMut() -> Result<T, E>) -> Result<(T, Timing), E> {
    let start = std::time::Instant::now();
    let first = run()?;
    let mut samples = vec![start.elapsed().as_secs_f64()];
    while !settled(&samples) {
        let start = std::time::Instant::now();
        run()?;
        samples.push(start.elapsed().as_secs_f64());
    }
    Ok((first, Timing::of(&samples)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_and_spread_of_runs() {
        let t = Timing::of(&[0.30, 0.10, 0.20, 0.40]);
        assert_eq!((t.seconds_min, t.seconds_max, t.runs), (0.10, 0.40, 4));
        assert!((t.seconds - 0.25).abs() < 1e-12);
        assert!((t.spread() - 1.2).abs() < 1e-12);
        assert_eq!(Timing::of(&[0.5, 0.1, 0.3]).seconds, 0.3);
    }

    #[test]
    fn runs_stop_once_the_median_settles_or_at_the_cap() {
        assert!(!settled(&[1.0, 1.0]));
        assert!(settled(&[1.0, 1.0, 1.0]));
        // 1.0, 2.0 → median 1.5; then 1.01 → median 1.01: moved by a third, not settled.
        assert!(!settled(&[1.0, 2.0, 1.01]));
        assert!(settled(&[1.0, 2.0, 1.01, 1.0, 1.0]));
        let noisy: Vec<f64> = (0..MAX_RUNS).map(|i| (i % 2) as f64 + 1.0).collect();
        assert!(settled(&noisy));
        let mut calls = 0;
        let (first, t) = timed(|| -> Result<u32, ()> {
            calls += 1;
            Ok(calls)
        })
        .unwrap();
        assert_eq!(first, 1);
        assert!((MIN_RUNS..=MAX_RUNS).contains(&(t.runs as usize)));
        assert_eq!(calls, t.runs);
    }
}
