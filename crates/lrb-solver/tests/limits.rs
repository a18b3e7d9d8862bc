//! The `[collapse]` table, the criteria checks on recorded steps, and `run_until`: an
//! observer that stops a run at the first exceedance, and partial results on failure.

mod common;

use common::{model_from, record, run_for, sample_text};
use lrb_solver::{
    Control, Criterion, LimitMonitor, Model, ModelSpec, RunEnd, RunOptions, run_until,
};

const SAMPLE_2D: &str = "building-2d.toml";

fn build_err(text: &str) -> String {
    match ModelSpec::from_toml_str(text) {
        Err(e) => e.to_string(),
        Ok(s) => Model::build(&s, &common::examples())
            .unwrap_err()
            .to_string(),
    }
}

#[test]
fn collapse_table_is_read_and_bad_limits_name_the_field() {
    let base = sample_text(SAMPLE_2D);
    let with = |table: &str| format!("{base}\n[collapse]\n{table}\n");
    let m = model_from(&with(
        "storey_drift_ratio = 0.02\nisolator_displacement = 600.0\npast_critical = true",
    ));
    assert_eq!(
        m.collapse.criteria(),
        vec![
            Criterion::StoreyDrift { limit: 0.02 },
            Criterion::IsolatorDisplacement { limit: 600.0 },
            Criterion::PastCritical
        ]
    );
    assert!(model_from(&base).collapse.criteria().is_empty());
    let e = build_err(&with("storey_drift_ratio = -0.02"));
    assert!(e.contains("collapse.storey_drift_ratio = -0.02"), "{e}");
    let e = build_err(&with("isolator_displacement = 0.0"));
    assert!(e.contains("collapse.isolator_displacement = 0"), "{e}");
    let e = build_err(&with("rupture = 1.0"));
    assert!(e.contains("rupture"), "{e}");
}

/// Each criterion checks one recorded step: edited values of a real run's results meet
/// it exactly where they were put, and the untouched steps do not.
#[test]
fn criteria_check_the_step_they_are_given() {
    let mut m = model_from(&sample_text(SAMPLE_2D));
    let mut r = run_for(&mut m, &record("FF07a"), 0.2, 0.1);
    assert!(r.time.len() > 6);
    r.max_drift_ratio[3] = [0.001, -0.03];
    r.bearings[1].shear[4] = [-700.0, 0.0];
    r.bearings[2].past_critical[5] = true;
    let drift = Criterion::StoreyDrift { limit: 0.02 };
    let disp = Criterion::IsolatorDisplacement { limit: 600.0 };
    let past = Criterion::PastCritical;
    let hits = |c: Criterion| -> Vec<usize> {
        (0..r.time.len() + 1)
            .filter(|&i| c.check(&r, i).is_some())
            .collect()
    };
    assert_eq!(hits(drift), vec![3]);
    assert_eq!(hits(disp), vec![4]);
    assert_eq!(hits(past), vec![5]);
    let e = drift.check(&r, 3).unwrap();
    assert_eq!(
        (e.value, e.location.as_str(), e.time),
        (0.03, "Y", r.time[3])
    );
    let e = disp.check(&r, 4).unwrap();
    assert_eq!((e.value, e.location.as_str()), (700.0, "B2"));
    let e = past.check(&r, 5).unwrap();
    assert_eq!((e.value, e.location.as_str()), (1.0, "B3"));
    let mut mon = LimitMonitor::new(vec![past, disp, drift]);
    assert!(mon.update(&r));
    assert_eq!(mon.first().unwrap().criterion, drift);
    assert_eq!(mon.exceedances().count(), 3);
}

/// An observer stopping at the first step where a bearing's displacement reaches half
/// the peak of the full run: the run ends there (`Stopped`), and every recorded value up
/// to it equals the full run's.
#[test]
fn observer_stops_the_run_at_the_first_exceedance() {
    let text = sample_text(SAMPLE_2D);
    let rec = record("FF07a");
    let full = run_for(&mut model_from(&text), &rec, 1.0, 8.0);
    let umax = |i: usize| {
        full.bearings
            .iter()
            .map(|b| b.shear[i][0].abs())
            .fold(0.0, f64::max)
    };
    let peak = (0..full.time.len()).map(umax).fold(0.0, f64::max);
    let limit = 0.5 * peak;
    let first = (0..full.time.len()).find(|&i| umax(i) >= limit).unwrap();
    let mut mon = LimitMonitor::new(vec![Criterion::IsolatorDisplacement { limit }]);
    let out = run_until(
        &mut model_from(&text),
        &rec,
        &RunOptions {
            duration: Some(8.0),
            ..Default::default()
        },
        &mut |_, _| {},
        &mut |r| {
            if mon.update(r) {
                Control::Stop
            } else {
                Control::Continue
            }
        },
    )
    .unwrap();
    assert_eq!(out.end, RunEnd::Stopped);
    let r = &out.results;
    assert_eq!(mon.first().unwrap().time, full.time[first]);
    // No sub-steps in this run, so it stops exactly at the exceeding step.
    assert_eq!(r.time.len(), first + 1);
    assert_eq!(r.time[..], full.time[..=first]);
    assert_eq!(r.base[..], full.base[..=first]);
    assert_eq!(r.bearings[0].axial[..], full.bearings[0].axial[..=first]);
}

/// One Newton iteration per step and no step cuts: the first step that needs a second
/// iteration fails, and the results up to it are returned with the failure.
#[test]
fn a_failed_time_history_returns_the_steps_before_it() {
    let text = sample_text(SAMPLE_2D).replace(
        "[damping]",
        "[analysis]\nmax_iterations = 1\nmax_step_cuts = 0\n\n[damping]",
    );

    let out = run_until(
        &mut model_from(&text),
        &record("FF07a"),
        &RunOptions {
            duration: Some(2.0),
            ..Default::default()
        },
        &mut |_, _| {},
        &mut |_| Control::Continue,
    );
    let out = match out {
        Ok(o) => o,
        Err(e) => panic!("gravity should not need a second iteration here: {e}"),
    };
    let RunEnd::Failed(e) = &out.end else {
        panic!("expected a failure, got {:?}", out.end);
    };
    assert!(e.to_string().contains("did not converge"), "{e}");
    let n = out.results.time.len();
    assert!(n >= 1 && out.results.time[n - 1] < 2.0, "{n} steps");
    assert_eq!(out.results.steps.len(), n - 1);
    assert!(out.results.steps.iter().all(|s| s.iterations <= 1));
}
