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
    eprintln!("{} iterations, {} element runs", fit.iterations, fit.runs);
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

/// A scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lrb-calibrate-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes the thesis LRB's response to `hist` (G0 scaled by `g`) as a test file
/// `t,u,P,F`.
fn write_test(path: &std::path::Path, hist: &History, g: f64) {
    let p = BearingParams::preset("thesis-lrb")
        .unwrap()
        .with_spec(|s| s.rubber.shear_modulus *= g)
        .unwrap();
    let f = simulate(&p, hist).unwrap();
    let mut text = String::from("# synthetic\nt,u,P,F\n");
    for (r, f) in hist.rows.iter().zip(f) {
        text.push_str(&format!("{},{},{},{f}\n", r.t, r.u, r.axial));
    }
    std::fs::write(path, text).unwrap();
}

fn lrb(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_command_fits_writes_the_file_the_report_and_the_plots() {
    let d = scratch("cli");
    let (fit_csv, held_csv) = (d.join("fit.csv"), d.join("held.csv"));
    write_test(&fit_csv, &cyclic(&[15.0, 30.0], 89.0), 1.2);
    write_test(&held_csv, &cyclic(&[40.0], 178.0), 1.2);
    let out = d.join("fitted.toml");
    let o = lrb(&[
        "calibrate",
        "--preset",
        "thesis-lrb",
        "--test",
        &format!("{}:2", fit_csv.display()),
        "--holdout",
        held_csv.to_str().unwrap(),
        "--free",
        "rubber.shear_modulus=0.5e-3:2e-3",
        "--out",
        out.to_str().unwrap(),
        "--plot",
        d.to_str().unwrap(),
    ]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "{stderr}");
    assert!(stderr.contains("iteration 1: objective"), "{stderr}");
    assert!(
        stdout.contains("rubber.shear_modulus = 0.001296"),
        "{stdout}"
    );
    assert!(stdout.contains("(held out): rms"), "{stdout}");
    let fitted = load_file(&out).unwrap();
    assert!((fitted.spec().rubber.shear_modulus / 1.296e-3 - 1.0).abs() < 1e-6);
    assert!(
        std::fs::read_to_string(&out)
            .unwrap()
            .starts_with("# lrb calibrate of thesis-lrb")
    );
    assert!(
        std::fs::read_to_string(d.join("held.svg"))
            .unwrap()
            .contains("<svg")
    );
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn bad_input_is_one_error_line_naming_the_thing() {
    let d = scratch("bad");
    let good = d.join("good.csv");
    write_test(&good, &cyclic(&[15.0], 89.0), 1.0);
    let no_f = d.join("no-f.csv");
    std::fs::write(&no_f, "t,u,P\n0.01,1,89\n").unwrap();
    let run = |test: &str, free: &str| {
        let o = lrb(&[
            "calibrate",
            "--preset",
            "thesis-lrb",
            "--test",
            test,
            "--free",
            free,
        ]);
        assert!(!o.status.success());
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(e.lines().count(), 1, "{e}");
        e
    };
    let g = good.to_str().unwrap();
    let e = run(g, "rubber.shear_modulu=1e-3:2e-3");
    assert!(
        e.contains("unknown free parameter `rubber.shear_modulu`"),
        "{e}"
    );
    let e = run(g, "lead.yield_displacement=20:30");
    assert!(
        e.contains("`lead.yield_displacement`") && e.contains("12.5"),
        "{e}"
    );
    let e = run(no_f.to_str().unwrap(), "lead.stiffness=0.1:1");
    assert!(e.contains("no `F` column") && e.contains("no-f.csv"), "{e}");
    let e = run(g, "lead.stiffness");
    assert!(e.contains("PATH=LOWER:UPPER"), "{e}");
    let e = run(&format!("{g}:heavy"), "lead.stiffness=0.1:1");
    assert!(e.contains("weight `heavy`"), "{e}");
    let _ = std::fs::remove_dir_all(d);
}

/// The Kalpakidis et al. (2010) test (`docs/validation.md` §7) with the lead's yield
/// displacement free from a start 25 % low (σ_L0 12.2 MPa): the fit ends at a whole-
/// history RMS no larger than the hand sweep's 16.3 MPa gives (`docs/calibration.md`).
#[test]
fn the_kalpakidis_fit_matches_or_beats_the_hand_sweep() {
    let hist =
        lrb_cli::history::read(&repo("docs/data/kalpakidis-2010/history.csv"), None).unwrap();
    let text = std::fs::read_to_string(repo("docs/data/kalpakidis-2010/test.csv")).unwrap();
    let measured: Vec<f64> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().trim().parse().unwrap())
        .collect();
    assert_eq!(measured.len(), hist.rows.len());
    let hand = load_file(&repo("docs/examples/kalpakidis-2010-lrb.toml")).unwrap();
    let rms = |p: &BearingParams| {
        let f = simulate(p, &hist).unwrap();
        let ss: f64 = f.iter().zip(&measured).map(|(a, b)| (a - b).powi(2)).sum();
        (ss / f.len() as f64).sqrt()
    };
    let hand_rms = rms(&hand);
    let start = hand
        .with_spec(|s| s.lead.as_mut().unwrap().yield_displacement *= 0.75)
        .unwrap();
    let problem = Problem::new(
        start.spec().clone(),
        vec![FreeParam {
            path: "lead.yield_displacement".into(),
            bounds: Bounds::new(5.0, 13.0),
        }],
        vec![TestData {
            name: "kalpakidis".into(),
            measured: measured.clone(),
            weight: 1.0,
            holdout: false,
        }],
    )
    .unwrap();
    let sim = |p: &BearingParams, _: usize| simulate(p, &hist);
    let fit = lrb_calibrate::fit(&problem, &sim, FitOptions::default(), &|_| {}).unwrap();
    let fitted_rms = fit.tests[0].rms.unwrap();
    let core = std::f64::consts::PI / 4.0 * 139.7_f64.powi(2);
    let sigma = 27.0 * fit.params[0].value / core * 1e3;
    eprintln!("σ_L0 = {sigma} MPa, rms {fitted_rms} kN (hand sweep {hand_rms} kN)");
    assert!(fit.converged, "{}", fit.termination);
    assert!(fitted_rms <= hand_rms, "{fitted_rms} > {hand_rms}");
    assert!((16.0..17.0).contains(&sigma), "{sigma}");
}

/// `lrb bounds` writes the lower- and upper-bound files, each named field scaled by its
/// factor and the rest as in the nominal file; a bad factor is one error line naming it.
#[test]
fn bounds_write_scaled_lower_and_upper_files_and_refuse_bad_factors() {
    let dir = std::env::temp_dir().join(format!("lrb-bounds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (lo, hi) = (dir.join("lo.toml"), dir.join("hi.toml"));
    let run = |lambda: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_lrb"))
            .args(["-q", "bounds", "--preset", "thesis-lrb", "--lambda", lambda])
            .args(["--lambda", "lead.yield_displacement=0.8:1.35"])
            .arg("--out-lower")
            .arg(&lo)
            .arg("--out-upper")
            .arg(&hi)
            .output()
            .unwrap()
    };
    let out = run("rubber.shear_modulus=0.85:1.3");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |p: &std::path::Path| {
        lead_rubber::BearingParams::from_toml_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let nominal = lead_rubber::BearingParams::preset("thesis-lrb").unwrap();
    let (l, h) = (read(&lo), read(&hi));
    let g0 = nominal.spec().rubber.shear_modulus;
    assert_eq!(l.spec().rubber.shear_modulus, g0 * 0.85);
    assert_eq!(h.spec().rubber.shear_modulus, g0 * 1.3);
    let uy = |p: &lead_rubber::BearingParams| p.spec().lead.as_ref().unwrap().yield_displacement;
    assert_eq!(uy(&h), uy(&nominal) * 1.35);
    assert_eq!(l.spec().geometry, nominal.spec().geometry);
    let bad = run("lead.alpha=1.1:1.2");
    let e = String::from_utf8_lossy(&bad.stderr);
    assert!(
        !bad.status.success() && e.contains("lead.alpha") && e.contains("lambda_min"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
