//! A scheduler's share of the work: task `index` of `count` (0-based), as a Slurm job array or
//! a Kubernetes Indexed Job hands it out, renders one contiguous chunk of the frames. The split
//! depends only on the range and the count, so every task of a job agrees on it, and the
//! chunks of all tasks are the whole range, each frame once.

use std::ops::Range;

/// Task `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Task {
    pub index: u32,
    pub count: u32,
}

/// Where the task comes from: the command line, or the scheduler's environment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskSpec {
    Given(Task),
    /// Slurm's array variables, or Kubernetes' `JOB_COMPLETION_INDEX` with
    /// `TERRELL_TASK_COUNT`.
    FromEnvironment,
}

impl TaskSpec {
    /// Parses `I/N` (0-based, I < N) or `env`.
    pub fn parse(s: &str) -> Result<Self, String> {
        if s == "env" {
            return Ok(TaskSpec::FromEnvironment);
        }
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("expected I/N (0-based task I of N) or env, found {s:?}"))?;
        let num = |t: &str| {
            t.trim()
                .parse::<u32>()
                .map_err(|_| format!("{t:?} in {s:?} is not a whole number"))
        };
        Task::new(num(i)?, num(n)?).map(TaskSpec::Given)
    }

    /// The task, reading the environment through `var` where it comes from there.
    pub fn resolve(self, var: &dyn Fn(&str) -> Option<String>) -> Result<Task, String> {
        match self {
            TaskSpec::Given(t) => Ok(t),
            TaskSpec::FromEnvironment => Task::from_environment(var),
        }
    }
}

impl Task {
    pub fn new(index: u32, count: u32) -> Result<Self, String> {
        if count == 0 || index >= count {
            return Err(format!(
                "task {index}/{count}: the index must be below the count (0-based), and the \
                 count at least 1"
            ));
        }
        Ok(Task { index, count })
    }

    /// The task Slurm's job array (`SLURM_ARRAY_TASK_ID`, `_MIN`, `_STEP`, `_COUNT`) or a
    /// Kubernetes Indexed Job (`JOB_COMPLETION_INDEX`, with the count in
    /// `TERRELL_TASK_COUNT`) gives this process.
    pub fn from_environment(var: &dyn Fn(&str) -> Option<String>) -> Result<Self, String> {
        let number = |name: &str| -> Result<Option<u32>, String> {
            var(name)
                .map(|v| {
                    v.trim()
                        .parse::<u32>()
                        .map_err(|_| format!("{name}={v:?} is not a whole number"))
                })
                .transpose()
        };
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            let count = number("SLURM_ARRAY_TASK_COUNT")?
                .ok_or("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not")?;
            if id < min || (id - min) % step != 0 {
                return Err(format!(
                    "SLURM_ARRAY_TASK_ID={id} is not on the array's grid (min {min}, step {step})"
                ));
            }
            return Task::new((id - min) / step, count);
        }
        if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = number("TERRELL_TASK_COUNT")?.ok_or(
                "JOB_COMPLETION_INDEX is set but TERRELL_TASK_COUNT is not (set it to the \
                 Job's completions)",
            )?;
            return Task::new(index, count);
        }
        Err(
            "--task env: neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor \
             JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set"
                .into(),
        )
    }

    /// This task's chunk of `range`: the `index`-th of `count` contiguous chunks whose sizes
    /// differ by at most one (empty when there are more tasks than frames).
    pub fn share(&self, range: Range<u32>) -> Range<u32> {
        let len = (range.end.saturating_sub(range.start)) as u64;
        let at = |i: u32| range.start + (len * i as u64 / self.count as u64) as u32;
        at(self.index)..at(self.index + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// For every count, the chunks are contiguous, in order, cover the range exactly once, and
    /// differ in size by at most one.
    #[test]
    fn the_shares_of_all_tasks_are_the_range_each_frame_once() {
        for len in [0u32, 1, 2, 7, 48, 1000] {
            for count in [1u32, 2, 3, 16, 64] {
                let range = 5..5 + len;
                let shares: Vec<Range<u32>> = (0..count)
                    .map(|i| Task::new(i, count).unwrap().share(range.clone()))
                    .collect();
                assert_eq!(shares[0].start, range.start);
                assert_eq!(shares.last().unwrap().end, range.end);
                for w in shares.windows(2) {
                    assert_eq!(w[0].end, w[1].start);
                }
                let sizes: Vec<u32> = shares.iter().map(|s| s.len() as u32).collect();
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1, "{len} frames, {count} tasks: {sizes:?}");
            }
        }
        assert_eq!(Task::new(1, 3).unwrap().share(0..10), 3..6);
    }

    #[test]
    fn tasks_parse_and_refuse_nonsense() {
        assert_eq!(
            TaskSpec::parse("3/16"),
            Ok(TaskSpec::Given(Task {
                index: 3,
                count: 16
            }))
        );
        assert_eq!(TaskSpec::parse("env"), Ok(TaskSpec::FromEnvironment));
        for (bad, expected) in [
            ("16/16", "the index must be below the count"),
            ("0/0", "the index must be below the count"),
            ("3", "expected I/N"),
            ("a/4", "\"a\" in \"a/4\" is not a whole number"),
        ] {
            let e = TaskSpec::parse(bad).unwrap_err();
            assert!(e.contains(expected), "{bad}: {e}");
        }
    }

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| m.get(k).cloned()
    }

    /// Slurm's `--array=10-40:10` numbers its tasks 10, 20, 30, 40: index (id − min) / step.
    #[test]
    fn slurm_and_kubernetes_indices() {
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "30"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_STEP", "10"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            Task::from_environment(&slurm),
            Ok(Task { index: 2, count: 4 })
        );
        let k8s = env(&[("JOB_COMPLETION_INDEX", "5"), ("TERRELL_TASK_COUNT", "8")]);
        assert_eq!(
            Task::from_environment(&k8s),
            Ok(Task { index: 5, count: 8 })
        );
        for (vars, expected) in [
            (vec![], "neither SLURM_ARRAY_TASK_ID"),
            (
                vec![("JOB_COMPLETION_INDEX", "1")],
                "TERRELL_TASK_COUNT is not",
            ),
            (
                vec![
                    ("SLURM_ARRAY_TASK_ID", "3"),
                    ("SLURM_ARRAY_TASK_COUNT", "x"),
                ],
                "SLURM_ARRAY_TASK_COUNT=\"x\" is not a whole number",
            ),
            (
                vec![
                    ("SLURM_ARRAY_TASK_ID", "15"),
                    ("SLURM_ARRAY_TASK_MIN", "10"),
                    ("SLURM_ARRAY_TASK_STEP", "10"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                ],
                "not on the array's grid",
            ),
        ] {
            let e = Task::from_environment(&env(&vars)).unwrap_err();
            assert!(e.contains(expected), "{vars:?}: {e}");
        }
    }
}
