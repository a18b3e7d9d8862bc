//! Which intensity levels a record is run at.
//!
//! * [`Schedule::Levels`]: a fixed list, every record at every level (each run
//!   independent of the others, so they all run in parallel).
//! * [`Schedule::HuntFill`]: the hunt-and-fill tracing of Vamvatsikos & Cornell (2004,
//!   "Applied incremental dynamic analysis"), per record and sequential: **hunt** up in
//!   increasing steps `start`, `start + step`, then each step `increment` larger than
//!   the one before, until a run does not survive (collapse or no convergence);
//!   **bisect** between the highest survived level below the lowest failed one and that
//!   failed level until they are within `resolution`; **fill** the largest gap between
//!   survived levels below it (halving it) while the gap exceeds `resolution`; never more
//!   than `budget` runs. A record that reaches `max` (or the budget) while hunting
//!   without failing is right-censored for the fragility.
//!
//! The next level is a function of the *set* of finished runs of the record, never of
//! the order they finished in or of the thread that ran them: a resumed or sharded
//! campaign asks for the same levels as an uninterrupted one.

use serde::{Deserialize, Serialize};

/// Hunt-and-fill parameters (levels in the units of the intensity measure).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HuntFill {
    /// First level.
    pub start: f64,
    /// First step.
    pub step: f64,
    /// Growth of each further step.
    pub increment: f64,
    /// Bisection and filling stop when the bracket or the gap is at most this.
    pub resolution: f64,
    /// Runs per record at most.
    pub budget: usize,
    /// No hunting level above this.
    pub max: Option<f64>,
}

/// The levels of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Schedule {
    /// Every record at every level.
    Levels {
        /// The levels, increasing.
        levels: Vec<f64>,
    },
    /// Hunt-and-fill per record.
    HuntFill(HuntFill),
}

/// One finished run as a schedule sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Done {
    /// Its level.
    pub level: f64,
    /// Whether it survived (neither collapsed nor failed to converge).
    pub survived: bool,
}

/// A computed level rounded to 12 significant digits, so that sums of steps print as
/// written (0.45, not 0.45000000000000007); deterministic like the sum itself.
fn tidy(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// Whether two levels are the same (relative 1e-9: levels are computed, then stored).
pub fn same_level(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

impl Schedule {
    /// Every violated constraint of the parameters, naming the option.
    pub fn check(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} = {v}: must be a finite number > 0"))
            }
        };
        match self {
            Schedule::Levels { levels } => {
                if levels.is_empty() {
                    return Err("--levels: give at least one level".into());
                }
                for (i, &l) in levels.iter().enumerate() {
                    pos(&format!("--levels[{i}]"), l)?;
                }
                if levels.windows(2).any(|w| w[1] <= w[0]) {
                    return Err(format!("--levels {levels:?}: must be strictly increasing"));
                }
                Ok(())
            }
            Schedule::HuntFill(h) => {
                pos("--hunt-start", h.start)?;
                pos("--hunt-step", h.step)?;
                pos("--resolution", h.resolution)?;
                if !(h.increment.is_finite() && h.increment >= 0.0) {
                    return Err(format!("--hunt-increment = {}: must be >= 0", h.increment));
                }
                if h.budget < 2 {
                    return Err(format!("--budget = {}: must be >= 2", h.budget));
                }
                if let Some(m) = h.max {
                    pos("--max-level", m)?;
                }
                Ok(())
            }
        }
    }

    /// Runs per record at most.
    pub fn max_runs(&self) -> usize {
        match self {
            Schedule::Levels { levels } => levels.len(),
            Schedule::HuntFill(h) => h.budget,
        }
    }

    /// The next level to run for a record with the finished runs `done`, or `None` when
    /// the record is finished.
    pub fn next(&self, done: &[Done]) -> Option<f64> {
        match self {
            Schedule::Levels { levels } => levels
                .iter()
                .copied()
                .find(|&l| !done.iter().any(|d| same_level(d.level, l))),
            Schedule::HuntFill(h) => h.next(done),
        }
    }
}

impl HuntFill {
    /// See the module docs.
    pub fn next(&self, done: &[Done]) -> Option<f64> {
        if done.len() >= self.budget {
            return None;
        }
        self.hunt(done)
            .or_else(|| self.bisect(done))
            .or_else(|| self.fill(done))
            .map(tidy)
    }

    /// The first hunting level not run yet, unless a run already failed on the way.
    fn hunt(&self, done: &[Done]) -> Option<f64> {
        let mut level = self.start;
        let mut step = self.step;
        loop {
            if self.max.is_some_and(|m| level > m && !same_level(level, m)) {
                return None;
            }
            match done.iter().find(|d| same_level(d.level, level)) {
                None => return Some(level),
                Some(d) if !d.survived => return None,
                Some(_) => {
                    level += step;
                    step += self.increment;
                }
            }
        }
    }

    /// Lowest failed level and the highest survived level below it (0 if none).
    fn bracket(done: &[Done]) -> Option<(f64, f64)> {
        let failed = done
            .iter()
            .filter(|d| !d.survived)
            .map(|d| d.level)
            .fold(None, |m: Option<f64>, l| Some(m.map_or(l, |m| m.min(l))))?;
        let below = done
            .iter()
            .filter(|d| d.survived && d.level < failed)
            .map(|d| d.level)
            .fold(0.0, f64::max);
        Some((below, failed))
    }

    fn bisect(&self, done: &[Done]) -> Option<f64> {
        let (s, c) = Self::bracket(done)?;
        (c - s > self.resolution).then_some(0.5 * (s + c))
    }

    /// Midpoint of the largest gap (the lowest of equal ones) between consecutive survived
    /// levels below the lowest failed one, while it exceeds the resolution.
    fn fill(&self, done: &[Done]) -> Option<f64> {
        let limit = Self::bracket(done).map_or(f64::INFINITY, |(_, c)| c);
        let mut ok: Vec<f64> = done
            .iter()
            .filter(|d| d.survived && d.level < limit)
            .map(|d| d.level)
            .collect();
        ok.sort_by(f64::total_cmp);
        let (a, b) = ok.windows(2).map(|w| (w[0], w[1])).fold(
            None,
            |best: Option<(f64, f64)>, (a, b)| match best {
                Some((x, y)) if y - x >= b - a => Some((x, y)),
                _ => Some((a, b)),
            },
        )?;
        (b - a > self.resolution).then_some(0.5 * (a + b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hf(budget: usize) -> HuntFill {
        HuntFill {
            start: 0.1,
            step: 0.1,
            increment: 0.05,
            resolution: 0.02,
            budget,
            max: None,
        }
    }

    /// Runs a schedule against a record that collapses at and above `capacity`.
    fn trace(s: &Schedule, capacity: f64) -> Vec<f64> {
        let mut done = Vec::new();
        while let Some(l) = s.next(&done) {
            done.push(Done {
                level: l,
                survived: l < capacity,
            });
            assert!(done.len() <= s.max_runs());
        }
        done.iter().map(|d| d.level).collect()
    }

    #[test]
    fn hunt_steps_grow_then_bisection_brackets_the_capacity() {
        let s = Schedule::HuntFill(hf(20));
        let levels = trace(&s, 0.9);
        // Hunt: 0.1, 0.2, 0.35, 0.55, 0.8, 1.1 (first failure).
        let hunt = [0.1, 0.2, 0.35, 0.55, 0.8, 1.1];
        for (a, b) in levels.iter().zip(hunt) {
            assert!(same_level(*a, b), "{levels:?}");
        }
        // Bisection between 0.8 and 1.1: 0.95 (fails), 0.875 (survives), 0.9125 (fails),
        // 0.89375 (survives): bracket 0.01875 <= 0.02.
        let bis = [0.95, 0.875, 0.9125, 0.89375];
        for (a, b) in levels[6..].iter().zip(bis) {
            assert!(same_level(*a, b), "{levels:?}");
        }
        // Fill: the largest gaps below, each halved while > 0.02.
        let fill = &levels[10..];
        assert!(
            !fill.is_empty() && fill.iter().all(|&l| l < 0.9),
            "{levels:?}"
        );
        assert_eq!(levels.len(), 20, "budget used up: {levels:?}");
    }

    #[test]
    fn the_next_level_depends_on_the_set_of_runs_not_their_order() {
        let s = Schedule::HuntFill(hf(12));
        let mut done: Vec<Done> = trace(&s, 0.7)
            .into_iter()
            .take(8)
            .map(|l| Done {
                level: l,
                survived: l < 0.7,
            })
            .collect();
        let next = s.next(&done);
        done.reverse();
        assert_eq!(s.next(&done), next);
    }

    #[test]
    fn levels_are_tidy_decimals() {
        let levels = trace(
            &Schedule::HuntFill(HuntFill {
                start: 0.05,
                step: 0.05,
                ..hf(6)
            }),
            9.0,
        );
        assert_eq!(levels, vec![0.05, 0.1, 0.2, 0.35, 0.55, 0.8]);
    }

    #[test]
    fn a_record_that_never_fails_stops_at_the_budget_or_the_cap() {
        let levels = trace(&Schedule::HuntFill(hf(5)), f64::INFINITY);
        assert_eq!(levels.len(), 5);
        let capped = HuntFill {
            max: Some(0.5),
            ..hf(30)
        };
        let levels = trace(&Schedule::HuntFill(capped), f64::INFINITY);
        assert!(levels.iter().all(|&l| l <= 0.5), "{levels:?}");
        // 0.1, 0.2, 0.35, then fills down to the resolution.
        assert!(levels.len() > 3 && levels.len() < 30, "{levels:?}");
    }

    #[test]
    fn fixed_levels_run_each_once_and_bad_parameters_are_named() {
        let s = Schedule::Levels {
            levels: vec![0.5, 1.0, 1.5],
        };
        assert_eq!(trace(&s, 1.0), vec![0.5, 1.0, 1.5]);
        let e = Schedule::Levels {
            levels: vec![1.0, 0.5],
        }
        .check()
        .unwrap_err();
        assert!(e.contains("increasing"), "{e}");
        let e = Schedule::HuntFill(HuntFill {
            resolution: 0.0,
            ..hf(10)
        })
        .check()
        .unwrap_err();
        assert!(e.contains("--resolution"), "{e}");
    }
}
