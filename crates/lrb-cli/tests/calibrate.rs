//! `lrb calibrate` and its library (`docs/calibration.md`): recovery of known parameters
//! from histories the element itself generated (with deterministic noise), and the
//! errors on bad input.

use std::path::PathBuf;

use lead_rubber::BearingParams;
use lead_rubber::params::numeric_fields_mut;
use lrb_calibrate::{Bounds, FitOptions, FreeParam, Problem, TestData};
use lrb_cli::calibrate::simulate;
use lrb_cli::history::{AxialControl, History, HistoryRow};
use lrb_cli::params_source::load_file;

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// Two cycles at each of the amplitudes `amps` (100 rows a cycle), constant `P`, 0.01 s
/// a row.
fn cyclic(amps: &[f64], p: f64) -> History {
    let mut rows = Vec::new();
    for &a in amps {
        for i in 0..200 {
            let n = rows.len();
            let phase = 2.0 * std::f64::consts::PI * f64::from(i + 1) / 100.0;
            rows.push(HistoryRow {
                line: n + 2,
                u: a * phase.sin(),
                axial: p,
                dt: 0.01,
                t: 0.01 * (n + 1) as f64,
            });
        }
    }
    History {
        control: AxialControl::Force,
        rows,
    }
}

/// Deterministic noise in [−1, 1] for sample `i` (a fixed hash, no random state).
fn noise(i: usize) -> f64 {
    let x = (i as f64 * 12.9898).sin() * 43_758.545_3;
    2.0 * (x - x.floor()) - 1.0
}

/// The value of the field `path` of `p`.
fn field(p: &BearingParams, path: &str) -> f64 {
    let mut spec = p.spec().clone();
    let v = numeric_fields_mut(&mut spec)
        .into_iter()
        .find(|f| f.0 == path)
        .map(|f| *f.1);
    v.unwrap_or_else(|| panic!("no field {path}"))
}

const FREE: [&str; 4] = [
    "rubber.shear_modulus",
    "rubber.shear_softening",
    "lead.stiffness",
    "lead.yield_displacement",
];

/// Generates the tests with `truth` (noise 2 % of each test's peak force), perturbs the
/// four free parameters by ±30 %, fits, and checks each is recovered within 2 %.
fn recovers(truth: &BearingParams, histories: &[History]) {
    let tests: Vec<TestData> = histories
        .iter()
        .enumerate()
        .map(|(j, h)| {
            let f = simulate(truth, h).unwrap();
            let peak = f.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            TestData {
                name: format!("test {j}"),
                measured: f
                    .iter()
                    .enumerate()
                    .map(|(i, v)| v + 0.02 * peak * noise(i + 1000 * j))
                    .collect(),
                weight: 1.0,
                holdout: false,
            }
        })
        .collect();
    let factors = [1.3, 0.7, 1.3, 0.7];
    let start = truth
        .with_spec(|s| {
            for (path, v) in numeric_fields_mut(s) {
                if let Some(k) = FREE.iter().position(|f| *f == path) {
                    *v *= factors[k];
                }
            }
        })
        .unwrap();
    let free = FREE
        .iter()
        .map(|p| {
            let t = field(truth, p);
            FreeParam {
                path: (*p).into(),
                bounds: Bounds::new(0.4 * t, 2.5 * t),
            }
        })
        .collect();
    let problem = Problem::new(start.spec().clone(), free, tests).unwrap();
    let sim = |p: &BearingParams, j: usize| simulate(p, &histories[j]);
    let fit = lrb_calibrate::fit(&problem, &sim, FitOptions::default(), &|_| {}).unwrap();
    for p in &fit.params {
        let t = field(truth, &p.path);
        let err = p.value / t - 1.0;
        eprintln!("{}: {} for {t} ({:+.3} %)", p.path, p.value, 100.0 * err);
        assert!(
            err.abs() < 0.02,
            "{}: fitted {} for {t} ({:+.2} %), start {}; {:?}",
            p.path,
            p.value,
            100.0 * err,
            p.start,
            fit.params
        );
        assert!(p.std_error.is_some(), "{} determined", p.path);
    }
    assert!(fit.undetermined.is_empty());
    assert!(fit.cost < fit.start_cost);
}

#[test]
fn recovers_four_parameters_of_the_thesis_lrb_within_two_percent() {
    let truth = BearingParams::preset("thesis-lrb").unwrap();
    recovers(
        &truth,
        &[
            cyclic(&[15.0, 30.0, 60.0], 89.0),
            cyclic(&[20.0, 45.0], 178.0),
        ],
    );
}

#[test]
fn recovers_four_parameters_of_the_full_scale_lrb_within_two_percent() {
    let truth = load_file(&repo("docs/examples/full-scale-lrb.toml")).unwrap();
    recovers(
        &truth,
        &[
            cyclic(&[50.0, 100.0, 200.0], 3000.0),
            cyclic(&[75.0, 150.0], 6000.0),
        ],
    );
}
