//! The one-page text summary of a campaign database.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::report::{Policy, fragility, level_stats, record_outcomes, stat_levels};
use crate::schedule::Schedule;
use crate::store::{Meta, RunRow, Status};

fn schedule_text(s: &Schedule) -> String {
    match s {
        Schedule::Levels { levels } => format!(
            "fixed levels {}",
            levels
                .iter()
                .map(|l| format!("{l}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Schedule::HuntFill(h) => format!(
            "hunt-and-fill: start {}, step {} growing by {}, resolution {}, budget {} runs per \
             record{}",
            h.start,
            h.step,
            h.increment,
            h.resolution,
            h.budget,
            h.max.map_or(String::new(), |m| format!(", max level {m}"))
        ),
    }
}

/// Counts of runs by status and, for collapses, by criterion.
fn run_counts(rows: &[RunRow]) -> String {
    let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
    let mut by: BTreeMap<&str, usize> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.status == Status::Collapsed) {
        *by.entry(r.ended_by.as_deref().unwrap_or("?")).or_default() += 1;
    }
    let by: Vec<String> = by.iter().map(|(k, v)| format!("{k}: {v}")).collect();
    format!(
        "{} runs: {} survived, {} collapsed ({}), {} no convergence, {} truncated",
        rows.len(),
        count(Status::Survived),
        count(Status::Collapsed),
        if by.is_empty() {
            "-".into()
        } else {
            by.join(", ")
        },
        count(Status::NoConvergence),
        count(Status::Truncated)
    )
}

fn cost_text(rows: &[RunRow]) -> String {
    let wall: f64 = rows.iter().map(|r| r.wall_time).sum();
    let sd: u64 = rows.iter().map(|r| r.state_determinations).sum();
    let sd_t: f64 = rows.iter().map(|r| r.state_determination_time).sum();
    let steps: u64 = rows.iter().map(|r| r.steps).sum();
    let its: u64 = rows.iter().map(|r| r.iterations).sum();
    format!(
        "cost: {wall:.1} s of run wall time in total ({:.2} s per run), {steps} steps, {:.2} \
         Newton iterations per step, {sd} bearing state determinations at {:.2} us each",
        wall / rows.len().max(1) as f64,
        its as f64 / steps.max(1) as f64,
        1e6 * sd_t / sd.max(1) as f64
    )
}

fn fragility_text(s: &mut String, rows: &[RunRow], policy: Policy) {
    let outcomes = record_outcomes(rows, policy);
    let n = |st: Option<Status>| {
        outcomes
            .iter()
            .filter(|o| o.first_failure.as_ref().map(|f| f.1) == st)
            .count()
    };
    let collapsed = n(Some(Status::Collapsed));
    let nc = n(Some(Status::NoConvergence));
    let truncated = n(Some(Status::Truncated));
    let censored = n(None);
    let _ = writeln!(
        s,
        "collapse: {} records: {collapsed} collapsed (interval-censored between the highest \
         survived and the lowest collapsed level), {censored} never collapsed (right-censored at \
         their highest level), {nc} first failed to converge ({}), {truncated} first truncated \
         where a bearing left the model's range ({})",
        outcomes.len(),
        policy.no_convergence.describe(),
        policy.truncated.describe()
    );
    match fragility(&outcomes) {
        Ok(f) => {
            let se = |x: Option<f64>| x.map_or("-".into(), |v| format!("{v:.3}"));
            let _ = writeln!(
                s,
                "fragility (lognormal, maximum likelihood): median {:.4}, beta {:.3} \
                 (standard errors: ln median {}, beta {}; log-likelihood {:.3})",
                f.median,
                f.beta,
                se(f.se_ln_median),
                se(f.se_beta),
                f.log_likelihood
            );
            if let Some(why) = f.poorly_determined() {
                let _ = writeln!(
                    s,
                    "warning: the fragility is poorly determined ({why}); more records or \
                     finer levels are needed before its median and beta are used"
                );
            }
        }
        Err(e) => {
            let _ = writeln!(s, "fragility: not fitted: {e}");
        }
    }
}

fn levels_text(s: &mut String, meta: &Meta, rows: &[RunRow]) {
    let stats = level_stats(rows, &stat_levels(meta, rows));
    let _ = writeln!(
        s,
        "per level: survivors' median [16%, 84%]\n  {:>9} {:>4} {:>4} {:>4} {:>4}  {:<26} {:<32} {:<26}",
        "level",
        "surv",
        "coll",
        "nc",
        "trun",
        "isolator displacement mm",
        "storey drift ratio",
        "base shear kN"
    );
    for l in &stats {
        let f = |k: usize, p: usize| {
            let e = l.edp[k];
            if e[0].is_nan() {
                "-".to_string()
            } else {
                format!("{:.p$} [{:.p$}, {:.p$}]", e[0], e[1], e[2])
            }
        };
        let _ = writeln!(
            s,
            "  {:>9.4} {:>4} {:>4} {:>4} {:>4}  {:<26} {:<32} {:<26}",
            l.level,
            l.survived,
            l.collapsed,
            l.no_convergence,
            l.truncated,
            f(0, 1),
            f(1, 5),
            f(2, 0)
        );
    }
}

/// The runs of `status`, with their messages (the first 12).
fn failures_text(s: &mut String, rows: &[RunRow], status: Status) {
    let nc: Vec<&RunRow> = rows.iter().filter(|r| r.status == status).collect();
    if nc.is_empty() {
        return;
    }
    let _ = writeln!(s, "{} runs ({}):", status.as_str(), nc.len());
    for r in nc.iter().take(12) {
        let msg = r.message.as_deref().unwrap_or("");
        let short: String = msg.chars().take(150).collect();
        let _ = writeln!(
            s,
            "  {} at {}: {short}{}",
            r.record,
            r.im,
            if msg.len() > 150 { "..." } else { "" }
        );
    }
    if nc.len() > 12 {
        let _ = writeln!(s, "  ... and {} more (runs.csv)", nc.len() - 12);
    }
}

/// The summary (see `docs/ida.md` for what each line means).
pub fn summary_text(meta: &Meta, rows: &[RunRow], policy: Policy) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "lrb ida: model {} (`{}`, sha256 {}), {}-D; program {}{}",
        meta.model_name,
        meta.model_path,
        &meta.model_sha256[..meta.model_sha256.len().min(16)],
        meta.dimension,
        meta.program_version,
        meta.shard
            .map_or(String::new(), |sh| format!("; shard {sh}"))
    );
    let _ = writeln!(
        s,
        "records: {} ({}){}",
        meta.records.len(),
        meta.records
            .iter()
            .map(|r| r.id.as_str())
            .collect::<Vec<_>>()
            .join(" "),
        match (meta.settings.duration, meta.settings.dt) {
            (None, None) => String::new(),
            (d, dt) => format!("; settings: duration {d:?} s, dt {dt:?} s"),
        }
    );
    let _ = writeln!(s, "intensity measure: {}", meta.im.definition());
    let _ = writeln!(s, "schedule: {}", schedule_text(&meta.schedule));
    let _ = writeln!(
        s,
        "collapse criteria: {}; a numerical failure is counted as no convergence, a bearing \
         leaving the model's range as truncated",
        if meta.criteria.is_empty() {
            "none (add a [collapse] table to the model)".into()
        } else {
            meta.criteria.join(", ")
        }
    );
    let _ = writeln!(s, "{}", run_counts(rows));
    let _ = writeln!(s, "{}", cost_text(rows));
    fragility_text(&mut s, rows, policy);
    levels_text(&mut s, meta, rows);
    failures_text(&mut s, rows, Status::NoConvergence);
    failures_text(&mut s, rows, Status::Truncated);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::tests::row;

    /// The summary warns when the fit rests on too few collapses, and not otherwise.
    #[test]
    fn summary_warns_of_a_poorly_determined_fragility() {
        let mut rows = vec![
            row("A", 0.2, Status::Survived),
            row("A", 0.3, Status::Collapsed),
            row("B", 0.3, Status::Survived),
            row("B", 0.4, Status::Collapsed),
            row("C", 0.4, Status::Survived),
            row("C", 0.6, Status::Collapsed),
        ];
        let text = |rows: &[RunRow]| {
            let mut s = String::new();
            fragility_text(&mut s, rows, Policy::default());
            s
        };
        let few = text(&rows);
        assert!(
            few.contains("warning: the fragility is poorly determined (collapsed records: 3"),
            "{few}"
        );
        // 40 records with collapse brackets spread over 0.2..0.6: well determined.
        rows.clear();
        for i in 0..40 {
            let id = format!("R{i}");
            let b = 0.2 + 0.01 * f64::from(i);
            rows.push(row(&id, b - 0.01, Status::Survived));
            rows.push(row(&id, b, Status::Collapsed));
        }
        let many = text(&rows);
        assert!(many.contains("fragility (lognormal"), "{many}");
        assert!(!many.contains("warning"), "{many}");
    }
}
