//! What people look at: per-record collapse outcomes and the fitted fragility, per-level
//! statistics of the EDPs, the IDA curves, a one-page summary and CSV tables — all from
//! the database alone (a merged one too).
//!
//! * A record's **collapse intensity** is bracketed by its lowest non-surviving run:
//!   collapsed at `b`, surviving at the highest level `a` below it (0 if none), so
//!   `a < X ≤ b` (interval-censored). A record that never failed is right-censored at its
//!   highest level. A record whose lowest non-surviving run failed to converge is, by
//!   default, right-censored at `a` (the failure says nothing about collapse);
//!   [`NoConvergence::Exclude`] drops it, [`NoConvergence::Collapse`] counts it as
//!   collapsed there. A record whose lowest non-surviving run was truncated (a bearing
//!   left the model's range, far past its shear rupture, `docs/ida.md`) counts, by
//!   default, as collapsed there ([`Policy::truncated`]). The summary always says which.
//! * **Per-level statistics**: at each level, over the records that survived it, the
//!   median and the 16 % and 84 % fractiles (linear between order statistics, Hyndman &
//!   Fan type 7) of each EDP. A record at or above its lowest non-surviving run counts
//!   with that run's status (collapsed, no convergence or truncated: the first failure
//!   governs, a survival above it is ignored); below it, it counts with its run at the level or —
//!   for hunt-and-fill levels — with the EDPs interpolated linearly between the two
//!   surviving runs around the level (not counted outside them).

use std::fmt::Write as _;

use crate::edp::EDPS;
use crate::fragility::{Fit, Observation, fit_lognormal, normal_cdf};
use crate::schedule::{Schedule, same_level};
use crate::store::{Meta, RunRow, Status};

/// How a record whose lowest non-surviving run failed to converge enters the fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NoConvergence {
    /// Right-censored at its highest surviving level below the failure.
    #[default]
    Censor,
    /// Left out of the fit.
    Exclude,
    /// Counted as collapsed at the failed level.
    Collapse,
}

/// How the records whose lowest non-surviving run did not meet a criterion enter the
/// fit: failed to converge, or truncated where a bearing left the model's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Policy {
    /// Runs that failed to converge (default: right-censored).
    pub no_convergence: NoConvergence,
    /// Truncated runs (default: collapsed; a bearing beyond `2 (Do + H)` of shear, rolled
    /// over or pulled apart by twice its height is past its rupture, `docs/ida.md`).
    pub truncated: NoConvergence,
}

impl Default for Policy {
    fn default() -> Self {
        Policy {
            no_convergence: NoConvergence::Censor,
            truncated: NoConvergence::Collapse,
        }
    }
}

impl NoConvergence {
    /// What enters the fit for a record that survived to `a` and failed this way at `b`.
    fn observation(self, a: f64, b: f64) -> Option<Observation> {
        match self {
            NoConvergence::Censor => (a > 0.0).then_some(Observation::RightCensored(a)),
            NoConvergence::Exclude => None,
            NoConvergence::Collapse => Some(Observation::Interval(a, b)),
        }
    }

    /// As the summary says it.
    pub fn describe(self) -> &'static str {
        match self {
            NoConvergence::Censor => "right-censored at their highest survived level",
            NoConvergence::Exclude => "left out of the fit",
            NoConvergence::Collapse => "counted as collapsed",
        }
    }
}

/// One record's collapse outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOutcome {
    /// Record id.
    pub record: String,
    /// Runs.
    pub runs: usize,
    /// Its lowest non-surviving run: level, status, criterion.
    pub first_failure: Option<(f64, Status, Option<String>)>,
    /// Highest surviving level below that (or overall), 0 if none.
    pub survived_to: f64,
    /// What enters the fit (`None`: left out).
    pub observation: Option<Observation>,
}

fn by_record(rows: &[RunRow]) -> Vec<(String, Vec<&RunRow>)> {
    let mut out: Vec<(String, Vec<&RunRow>)> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|(id, _)| *id == r.record) {
            Some((_, v)) => v.push(r),
            None => out.push((r.record.clone(), vec![r])),
        }
    }
    for (_, v) in &mut out {
        v.sort_by(|a, b| a.im.total_cmp(&b.im));
    }
    out
}

/// The lowest non-surviving run of a record (runs sorted by level).
fn first_failure<'a>(runs: &[&'a RunRow]) -> Option<&'a RunRow> {
    runs.iter().copied().find(|r| r.status != Status::Survived)
}

/// Every record's outcome (see the module docs).
pub fn record_outcomes(rows: &[RunRow], policy: Policy) -> Vec<RecordOutcome> {
    by_record(rows)
        .into_iter()
        .map(|(record, runs)| {
            let first = first_failure(&runs);
            let limit = first.map_or(f64::INFINITY, |f| f.im);
            let survived_to = runs
                .iter()
                .filter(|r| r.status == Status::Survived && r.im < limit)
                .map(|r| r.im)
                .fold(0.0, f64::max);
            let observation = match first.map(|f| (f.status, f.im)) {
                None => Some(Observation::RightCensored(survived_to)),
                Some((Status::NoConvergence, b)) => {
                    policy.no_convergence.observation(survived_to, b)
                }
                Some((Status::Truncated, b)) => policy.truncated.observation(survived_to, b),
                Some((_, b)) => Some(Observation::Interval(survived_to, b)),
            };
            RecordOutcome {
                record,
                runs: runs.len(),
                first_failure: first.map(|f| (f.im, f.status, f.ended_by.clone())),
                survived_to,
                observation,
            }
        })
        .collect()
}

/// The fragility fit of the outcomes that enter it.
pub fn fragility(outcomes: &[RecordOutcome]) -> Result<Fit, String> {
    let obs: Vec<Observation> = outcomes.iter().filter_map(|o| o.observation).collect();
    if obs.is_empty() {
        return Err("no record enters the fit".into());
    }
    fit_lognormal(&obs)
}

/// The `p`-quantile of sorted values (type 7); NaN for none.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        n => {
            let h = (n - 1) as f64 * p;
            let (i, f) = (h.floor() as usize, h - h.floor());
            let next = sorted[(i + 1).min(n - 1)];
            sorted[i] + f * (next - sorted[i])
        }
    }
}

/// Statistics of the records at one level.
#[derive(Debug, Clone, PartialEq)]
pub struct LevelStats {
    /// The level.
    pub level: f64,
    /// Records that survived it.
    pub survived: usize,
    /// Records collapsed at or below it.
    pub collapsed: usize,
    /// Records whose lowest failure at or below it did not converge.
    pub no_convergence: usize,
    /// Records whose lowest failure at or below it was truncated.
    pub truncated: usize,
    /// Per EDP of [`EDPS`]: median, 16 %, 84 % over the survivors.
    pub edp: [[f64; 3]; 5],
}

/// Where one record stands at level `x`: its EDPs if it survived, else the status of its
/// failure; `None` if unknown there.
fn at_level(runs: &[&RunRow], x: f64) -> Option<Result<[f64; 5], Status>> {
    let first = first_failure(runs);
    if let Some(f) = first.filter(|f| x >= f.im) {
        return Some(Err(f.status));
    }
    if let Some(r) = runs.iter().find(|r| same_level(r.im, x)) {
        return Some(Ok(r.peaks.reported()));
    }
    let ok: Vec<&RunRow> = runs
        .iter()
        .copied()
        .filter(|r| r.status == Status::Survived && first.is_none_or(|f| r.im < f.im))
        .collect();
    let hi = ok.iter().position(|r| r.im > x)?;
    let (a, b) = (ok.get(hi.checked_sub(1)?)?, ok[hi]);
    let t = (x - a.im) / (b.im - a.im);
    let (pa, pb) = (a.peaks.reported(), b.peaks.reported());
    Some(Ok(std::array::from_fn(|k| pa[k] + t * (pb[k] - pa[k]))))
}

/// Statistics at each of `levels`.
pub fn level_stats(rows: &[RunRow], levels: &[f64]) -> Vec<LevelStats> {
    let groups = by_record(rows);
    levels
        .iter()
        .map(|&x| {
            let mut edps: Vec<[f64; 5]> = Vec::new();
            let (mut collapsed, mut nc, mut truncated) = (0, 0, 0);
            for (_, runs) in &groups {
                match at_level(runs, x) {
                    Some(Ok(e)) => edps.push(e),
                    Some(Err(Status::NoConvergence)) => nc += 1,
                    Some(Err(Status::Truncated)) => truncated += 1,
                    Some(Err(_)) => collapsed += 1,
                    None => {}
                }
            }
            let edp = std::array::from_fn(|k| {
                let mut v: Vec<f64> = edps.iter().map(|e| e[k]).collect();
                v.sort_by(f64::total_cmp);
                [quantile(&v, 0.5), quantile(&v, 0.16), quantile(&v, 0.84)]
            });
            LevelStats {
                level: x,
                survived: edps.len(),
                collapsed,
                no_convergence: nc,
                truncated,
                edp,
            }
        })
        .collect()
}

/// The levels statistics are given at: the fixed levels, or ten levels evenly from the
/// first hunting level to the highest level run.
pub fn stat_levels(meta: &Meta, rows: &[RunRow]) -> Vec<f64> {
    match &meta.schedule {
        Schedule::Levels { levels } => levels.clone(),
        Schedule::HuntFill(h) => {
            let top = rows.iter().map(|r| r.im).fold(h.start, f64::max);
            (0..10)
                .map(|i| h.start + (top - h.start) * f64::from(i) / 9.0)
                .collect()
        }
    }
}

/// A CSV field: quoted when it holds a comma, a quote or a newline.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The `# units: …` first line of every table (the building model's kN, mm, s).
fn units_line() -> String {
    use lrb_solver::output::{MODEL_FORCE, MODEL_LENGTH, units_line};
    format!("{}\n", units_line(MODEL_FORCE, MODEL_LENGTH))
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// Every run, one line each, with the first time of each criterion met (`t_<id>_s`).
pub fn runs_csv(rows: &[RunRow]) -> String {
    let mut ids: Vec<&str> = rows
        .iter()
        .flat_map(|r| r.limits.iter().map(|l| l.criterion.as_str()))
        .collect();
    ids.sort_unstable();
    ids.dedup();
    let mut s = units_line();
    s.push_str(
        "record,components,seq,im,scale,status,ended_by,end_time_s,\
         peak_isolator_displacement_mm,peak_base_displacement_mm,peak_storey_drift_ratio,\
         peak_base_shear_kN,peak_roof_acceleration_g,min_axial_force_kN,max_axial_force_kN,\
         past_critical_steps,steps,iterations,cut_steps,state_determinations,\
         state_determination_time_s,wall_time_s,model_sha256,program_version",
    );
    for id in &ids {
        let _ = write!(s, ",t_{id}_s");
    }
    s.push_str(",message\n");
    for r in rows {
        let p = &r.peaks;
        let cells = [
            field(&r.record),
            field(&r.components),
            r.seq.to_string(),
            num(r.im),
            num(r.scale),
            r.status.as_str().into(),
            r.ended_by.clone().unwrap_or_default(),
            num(r.end_time),
            num(p.isolator_displacement),
            num(p.base_displacement),
            num(p.storey_drift),
            num(p.base_shear),
            num(p.roof_acceleration),
            num(p.min_axial),
            num(p.max_axial),
            p.past_critical_steps.to_string(),
            r.steps.to_string(),
            r.iterations.to_string(),
            r.cut_steps.to_string(),
            r.state_determinations.to_string(),
            num(r.state_determination_time),
            num(r.wall_time),
            r.model_sha256.clone(),
            r.program_version.clone(),
        ];
        s.push_str(&cells.join(","));
        for id in &ids {
            let t = r.limits.iter().find(|l| l.criterion == *id);
            let _ = write!(s, ",{}", t.map_or(String::new(), |l| num(l.time)));
        }
        let _ = writeln!(s, ",{}", field(r.message.as_deref().unwrap_or("")));
    }
    s
}

/// Per record: its outcome and what entered the fit.
pub fn collapse_csv(outcomes: &[RecordOutcome]) -> String {
    let mut s = units_line();
    s.push_str(
        "record,runs,first_failure_im,first_failure_status,ended_by,survived_to_im,fit_entry,lower,upper\n",
    );
    for o in outcomes {
        let (fim, fst, by) = match &o.first_failure {
            Some((im, st, by)) => (num(*im), st.as_str(), by.clone().unwrap_or_default()),
            None => (String::new(), "", String::new()),
        };
        let (kind, lo, hi) = match o.observation {
            Some(Observation::Exact(x)) => ("exact", num(x), num(x)),
            Some(Observation::Interval(a, b)) => ("interval", num(a), num(b)),
            Some(Observation::RightCensored(a)) => ("right-censored", num(a), String::new()),
            None => ("excluded", String::new(), String::new()),
        };
        let _ = writeln!(
            s,
            "{},{},{fim},{fst},{by},{},{kind},{lo},{hi}",
            field(&o.record),
            o.runs,
            num(o.survived_to)
        );
    }
    s
}

/// Per level: counts and the EDP fractiles.
pub fn stats_csv(stats: &[LevelStats]) -> String {
    let mut s = units_line();
    s.push_str("level,survived,collapsed,no_convergence,truncated");
    for (name, _) in EDPS {
        let _ = write!(s, ",{name}_median,{name}_p16,{name}_p84");
    }
    s.push('\n');
    for l in stats {
        let _ = write!(
            s,
            "{},{},{},{},{}",
            num(l.level),
            l.survived,
            l.collapsed,
            l.no_convergence,
            l.truncated
        );
        for e in &l.edp {
            let _ = write!(s, ",{},{},{}", num(e[0]), num(e[1]), num(e[2]));
        }
        s.push('\n');
    }
    s
}

/// The fitted fragility on a grid of 101 intensities from 0 to `top`, after comment
/// lines with the fit (and why it is poorly determined, [`Fit::poorly_determined`]);
/// without a fit, the header alone after a `# not fitted: <reason>` line.
pub fn fragility_csv(fit: &Result<Fit, String>, top: f64) -> String {
    let mut s = units_line();
    let fit = match fit {
        Ok(f) => f,
        Err(why) => {
            let _ = writeln!(s, "# not fitted: {}", why.replace('\n', " "));
            s.push_str("im,p_collapse\n");
            return s;
        }
    };
    let se = |x: Option<f64>| x.map_or(String::new(), num);
    let _ = writeln!(
        s,
        "# lognormal (maximum likelihood): median={} beta={} se_ln_median={} se_beta={} collapses={}",
        num(fit.median),
        num(fit.beta),
        se(fit.se_ln_median),
        se(fit.se_beta),
        fit.collapses
    );
    if let Some(why) = fit.poorly_determined() {
        let _ = writeln!(s, "# warning: poorly determined: {why}");
    }
    s.push_str("im,p_collapse\n");
    for i in 0..=100 {
        let x = top * f64::from(i) / 100.0;
        let p = if x > 0.0 {
            normal_cdf((x / fit.median).ln() / fit.beta)
        } else {
            0.0
        };
        let _ = writeln!(s, "{},{}", num(x), num(p));
    }
    s
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::edp::Peaks;

    /// A run of `record` at `im` with `status` (the other fields minimal).
    pub(crate) fn row(record: &str, im: f64, status: Status) -> RunRow {
        RunRow {
            record: record.into(),
            components: "x".into(),
            seq: 0,
            im,
            scale: im,
            status,
            ended_by: None,
            end_time: 1.0,
            message: None,
            peaks: Peaks::default(),
            steps: 1,
            iterations: 1,
            cut_steps: 0,
            state_determinations: 1,
            state_determination_time: 0.0,
            wall_time: 0.0,
            model_sha256: String::new(),
            program_version: String::new(),
            limits: Vec::new(),
        }
    }

    /// `fragility.csv` is written with and without a fit: a fit on three collapses carries
    /// the poorly-determined warning before its header, no fit the reason and no rows.
    #[test]
    fn fragility_csv_states_the_fit_its_warning_or_why_there_is_none() {
        let rows = [
            row("A", 0.2, Status::Survived),
            row("A", 0.3, Status::Collapsed),
            row("B", 0.3, Status::Survived),
            row("B", 0.4, Status::Collapsed),
            row("C", 0.4, Status::Survived),
            row("C", 0.6, Status::Collapsed),
            row("D", 0.5, Status::Survived),
        ];
        let fit = fragility(&record_outcomes(&rows, Policy::default()));
        assert_eq!(fit.as_ref().map(|f| f.collapses), Ok(3));
        let csv = fragility_csv(&fit, 1.0);
        let lines: Vec<&str> = csv.lines().collect();
        assert!(lines[0].starts_with("# units: "), "{csv}");
        assert!(
            lines[1].starts_with("# lognormal (maximum likelihood): median="),
            "{csv}"
        );
        assert!(
            lines[2].starts_with("# warning: poorly determined: collapsed records: 3"),
            "{csv}"
        );
        assert_eq!((lines[3], lines.len()), ("im,p_collapse", 4 + 101), "{csv}");

        let none = [row("A", 0.2, Status::Survived)];
        let csv = fragility_csv(&fragility(&record_outcomes(&none, Policy::default())), 1.0);
        let lines: Vec<&str> = csv.lines().collect();
        assert!(
            lines[1].starts_with("# not fitted: no record collapsed"),
            "{csv}"
        );
        assert_eq!(&lines[2..], ["im,p_collapse"], "{csv}");
    }

    /// A record truncated at 0.3 after surviving 0.2 counts as collapsed in (0.2, 0.3] by
    /// default, and as each policy says otherwise; a no-convergence record keeps its own
    /// policy; the per-level counts keep them apart.
    #[test]
    fn truncated_runs_enter_the_fit_as_their_policy_says() {
        let rows = [
            row("A", 0.2, Status::Survived),
            row("A", 0.3, Status::Truncated),
            row("B", 0.2, Status::Survived),
            row("B", 0.3, Status::NoConvergence),
        ];
        let fit = |truncated| {
            let policy = Policy {
                truncated,
                ..Policy::default()
            };
            record_outcomes(&rows, policy)
                .into_iter()
                .map(|o| o.observation)
                .collect::<Vec<_>>()
        };
        let censored = Some(Observation::RightCensored(0.2));
        assert_eq!(
            fit(Policy::default().truncated),
            [Some(Observation::Interval(0.2, 0.3)), censored]
        );
        assert_eq!(fit(NoConvergence::Censor), [censored, censored]);
        assert_eq!(fit(NoConvergence::Exclude), [None, censored]);
        let at = level_stats(&rows, &[0.3]);
        assert_eq!(
            (at[0].collapsed, at[0].no_convergence, at[0].truncated),
            (0, 1, 1)
        );
    }
}
