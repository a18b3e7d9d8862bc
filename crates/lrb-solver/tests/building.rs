//! The sample buildings on mechanistic bearings: gravity equilibrium, quadratic
//! convergence of the global Newton under recorded motions, dense = sparse, 3-D = 2-D
//! for a symmetric plan under one component, and the overloaded / past-critical cases.

mod common;

use common::{model_from, peak, record, run_for, sample, sample_text};
use lrb_solver::{Model, ModelSpec, RunOptions, SolverChoice, SolverError, run};

const SAMPLE_3D: &str = "building-3d.toml";
const SAMPLE_2D: &str = "building-2d.toml";

#[test]
fn gravity_axial_forces_sum_to_the_weight() {
    for name in [SAMPLE_2D, SAMPLE_3D] {
        let mut model = sample(name);
        let r = run(
            &mut model,
            &[],
            &RunOptions {
                gravity_only: true,
                ..Default::default()
            },
            &mut |_, _| {},
        )
        .unwrap();
        let g = &r.gravity;
        eprintln!(
            "{name}: W = {} kN, sum P = {} kN, P = {:?}",
            g.weight, g.sum_axial, g.axial
        );
        assert!((g.sum_axial - g.weight).abs() < 1e-9 * g.weight);
        // Pressure 5-12 MPa on the 900 mm bearings (Ab = 610 726 mm^2).
        let ab = std::f64::consts::PI / 4.0 * (900.0f64.powi(2) - 180.0f64.powi(2));
        for p in &g.axial {
            let mpa = p / ab * 1e3;
            assert!((4.0..12.0).contains(&mpa), "{name}: {mpa} MPa");
        }
        assert!(g.shortening.iter().all(|w| *w > 0.0 && w.is_finite()));
    }
    // Symmetric 2-D building: all four lines carry the same load.
    let mut m = sample(SAMPLE_2D);
    let r = run(
        &mut m,
        &[],
        &RunOptions {
            gravity_only: true,
            ..Default::default()
        },
        &mut |_, _| {},
    )
    .unwrap();
    let p0 = r.gravity.axial[0];
    assert!(r.gravity.axial.iter().all(|p| (p - p0).abs() < 1e-9 * p0));
}

/// The global Newton converges quadratically on the 3-D sample under two records at
/// design level (FEMA P695 normalized, both components): `r_{k+1}/r_k²` bounded over
/// every step with two or more iterations; results finite; few iterations per step.
#[test]
fn global_newton_converges_quadratically_under_recorded_motions() {
    for rec in ["FF01", "FF07"] {
        let motions = record(rec);
        assert_eq!(motions.len(), 2);
        let scale = motions[0].normalization_factor.unwrap();
        let mut model = sample(SAMPLE_3D);
        let r = run_for(&mut model, &motions, scale, 12.0);
        assert!(r.all_finite());
        let c = r.convergence();
        let (max_ratio, at) = c.max_ratio.expect("steps with two iterations");
        eprintln!(
            "{rec} x {scale}: {} steps, iterations per step {:?}, mean {:.2}; max r_k+1/r_k^2 = {max_ratio:.3e} at t = {at} s; \
             peak base displacement {:.1} mm",
            c.steps,
            c.histogram,
            c.mean_iterations,
            peak(r.base.iter().map(|b| b[0].hypot(b[1])))
        );
        assert!(max_ratio < 100.0, "{rec}: ratio {max_ratio} at t = {at}");
        assert!(
            c.max_iterations <= 5,
            "{rec}: {} iterations",
            c.max_iterations
        );
        assert!(c.mean_iterations < 3.5);
        assert_eq!(c.cut_steps, 0);
        // Every step with two or more iterations is in the quadratic regime somewhere.
        let with_two = r.steps.iter().filter(|s| s.iterations >= 2).count();
        assert!(with_two > c.steps / 2);
        // The isolation system yields: the lead cores carry the base shear beyond Qd.
        let v = peak(r.base_shear.iter().map(|b| b[0].hypot(b[1])));
        assert!(v > 0.063 * r.weight, "base shear {v}");
    }
}

#[test]
fn dense_and_sparse_paths_agree() {
    let motions = record("FF07");
    let mut out = Vec::new();
    for choice in [SolverChoice::Dense, SolverChoice::Sparse] {
        let mut model = sample(SAMPLE_3D);
        let r = run(
            &mut model,
            &motions,
            &RunOptions {
                scale: 1.0,
                duration: Some(6.0),
                solver: Some(choice),
                ..Default::default()
            },
            &mut |_, _| {},
        )
        .unwrap();
        assert_eq!(r.sparse, choice == SolverChoice::Sparse);
        out.push(r);
    }
    let (d, s) = (&out[0], &out[1]);
    assert_eq!(d.displacement.len(), s.displacement.len());
    let scale = peak(d.displacement.iter().copied());
    let diff = peak(
        d.displacement
            .iter()
            .zip(&s.displacement)
            .map(|(a, b)| a - b),
    );
    eprintln!("dense vs sparse: max difference {diff:.3e} mm of {scale:.3} mm");
    assert!(diff <= 1e-10 * scale, "{diff} vs {scale}");
    for (bd, bs) in d.bearings.iter().zip(&s.bearings) {
        let pk = peak(bd.axial.iter().copied());
        let dp = peak(bd.axial.iter().zip(&bs.axial).map(|(a, b)| a - b));
        assert!(dp <= 1e-10 * pk);
    }
}

/// A symmetric 3-D building (no eccentricity) under one component along X is the 2-D
/// model of one frame line with multiplicity 4.
#[test]
fn symmetric_3d_under_one_component_matches_2d() {
    let text = sample_text(SAMPLE_3D).replace("eccentricity = [1500.0, 1500.0]", "");
    let mut m3 = model_from(&text);
    let mut m2 = sample(SAMPLE_2D);
    let rec = record("FF07a");
    let r3 = run_for(&mut m3, &rec, 1.0, 10.0);
    let r2 = run_for(&mut m2, &rec, 1.0, 10.0);
    assert_eq!(r3.time.len(), r2.time.len());
    let n = r2.time.len();
    let rel = |a: &dyn Fn(usize) -> f64, b: &dyn Fn(usize) -> f64| {
        let pk = peak((0..n).map(b));
        peak((0..n).map(|i| a(i) - b(i))) / pk
    };
    let base = rel(&|i| r3.base[i][0], &|i| r2.base[i][0]);
    let roof = rel(&|i| r3.roof[i][0], &|i| r2.roof[i][0]);
    let shear = rel(&|i| r3.base_shear[i][0], &|i| r2.base_shear[i][0]);
    let cross = peak(r3.base.iter().map(|b| b[1])) / peak(r2.base.iter().map(|b| b[0]));
    // Bearing at (x_i, y_j) in 3-D is line i of the 2-D model.
    let mut axial = 0.0f64;
    for b3 in &r3.bearings {
        let k: usize = b3.label[1..].parse::<usize>().unwrap() - 1;
        let b2 = &r2.bearings[k % 4];
        let e = rel(&|i| b3.axial[i], &|i| b2.axial[i]);
        axial = axial.max(e);
    }
    eprintln!(
        "3-D vs 2-D (FF07a along X, 10 s): base {base:.2e}, roof {roof:.2e}, base shear {shear:.2e}, \
         axial {axial:.2e} (relative to peaks); Y/X base displacement {cross:.1e}"
    );
    for (what, e) in [
        ("base", base),
        ("roof", roof),
        ("shear", shear),
        ("axial", axial),
    ] {
        assert!(e < 1e-9, "{what}: {e}");
    }
    assert!(cross < 1e-9);
}

fn assert_clear_failure(e: &SolverError) {
    let msg = e.to_string();
    let b = e
        .bearing_failure()
        .unwrap_or_else(|| panic!("not a bearing failure: {msg}"));
    assert!(
        msg.starts_with(&format!("bearing {} (", b.bearing)),
        "{msg}"
    );
    assert!(msg.contains(&format!("t = {:.4} s", b.time)), "{msg}");
    assert!(msg.contains("shear displacement ux = "), "{msg}");
    assert!(!msg.contains("NaN") && !msg.contains("inf"), "{msg}");
    assert!(b.shear_displacement.iter().all(|u| u.is_finite()));
    assert!(b.time.is_finite() && b.time > 0.0);
    assert!(
        b.reproducer
            .as_ref()
            .is_some_and(|j| j.contains("committed_state"))
    );
    assert!(!msg.contains('\n'));
}

/// A building four times as heavy (about 25 MPa on the bearings, P/Pcr ~ 0.9 at the
/// displacement peaks) under three times FF01a: the run completes with finite results
/// and drives bearings past their critical point (93 bearing-steps when measured).
#[test]
fn heavy_building_completes_with_bearing_steps_past_critical() {
    let heavy = sample_text(SAMPLE_2D)
        .replace("weight = 9900.0", "weight = 39600.0")
        .replace("weight = 8500.0", "weight = 34000.0")
        .replace("weight = 12000.0", "weight = 48000.0");
    let mut model = model_from(&heavy);
    let rec = record("FF01a");
    let r = run(
        &mut model,
        &rec,
        &RunOptions {
            scale: 3.0,
            duration: Some(11.0),
            ..Default::default()
        },
        &mut |_, _| {},
    )
    .unwrap_or_else(|e| panic!("heavy x 3: expected the run to complete: {e}"));
    assert!(r.all_finite());
    let past: usize = r
        .bearings
        .iter()
        .map(|b| b.past_critical.iter().filter(|&&p| p).count())
        .sum();
    eprintln!(
        "heavy x 3: completed, {past} bearing-steps past the critical point, peak {:.1} mm",
        peak(r.base.iter().map(|b| b[0]))
    );
    assert!(past > 0, "expected bearing-steps past the critical point");
}

/// Uplift, the samples under four times the record: the run either completes with
/// finite results or stops with a message naming the bearing, the time and its
/// displacement.
#[test]
fn uplift_runs_complete_or_fail_clearly() {
    for (name, rec) in [(SAMPLE_2D, "FF07a"), (SAMPLE_3D, "FF01")] {
        let mut model = sample(name);
        let rec = record(rec);
        match run(
            &mut model,
            &rec,
            &RunOptions {
                scale: 4.0,
                duration: Some(12.0),
                ..Default::default()
            },
            &mut |_, _| {},
        ) {
            Ok(r) => {
                assert!(r.all_finite());
                eprintln!(
                    "{name} x 4: completed, min P = {:.1} kN",
                    r.bearings
                        .iter()
                        .flat_map(|b| b.axial.iter())
                        .fold(f64::MAX, |m, &p| m.min(p))
                );
            }
            Err(e) => {
                eprintln!("{name} x 4: {e}");
                assert_clear_failure(&e);
            }
        }
    }
}

#[test]
fn model_errors_name_the_field() {
    let bad = |text: &str| -> String {
        let spec = ModelSpec::from_toml_str(text);
        match spec {
            Err(e) => e.to_string(),
            Ok(s) => Model::build(&s, &common::examples())
                .unwrap_err()
                .to_string(),
        }
    };
    let base = sample_text(SAMPLE_3D);
    let e = bad(&base.replace("rocking = true", "rocking = true\ncolour = 1"));
    assert!(e.contains("colour"), "{e}");
    let e = bad(&base.replacen("stiffness = [2600.0, 2600.0]", "stiffness = 2600.0", 1));
    assert!(e.contains("storeys[0].stiffness"), "{e}");
    let e = bad(&base.replace("weight = 12000.0", "weight = -1.0"));
    assert!(e.contains("base.weight = -1"), "{e}");
    let e = bad(&base.replace(
        "params = \"full-scale-lrb.toml\"",
        "params = \"missing.toml\"",
    ));
    assert!(
        e.contains("bearings[0].params") && e.contains("missing.toml"),
        "{e}"
    );
    let e = bad(&base.replace("params = \"full-scale-lrb.toml\"", "preset = \"nope\""));
    assert!(e.contains("bearings[0].preset"), "{e}");
    let e = bad(&base.replace("dimension = 3", "dimension = 2"));
    assert!(e.contains("plan") && e.contains("stiffness"), "{e}");
    let e = bad(&base.replace("tolerance = 1e-10", "tolerance = 0.5"));
    assert!(e.contains("analysis.tolerance"), "{e}");
}

#[test]
fn record_names_resolve() {
    use lrb_solver::ground_motion::resolve;
    assert_eq!(resolve("FF01", None).unwrap().len(), 2);
    let one = resolve("FF07b", None).unwrap();
    assert!(one[0].ends_with("FF07b_KOBE_NIS090.csv"));
    assert_eq!(resolve("FF01a_NORTHR_MUL009", None).unwrap().len(), 1);
    let e = resolve("FF0", None).unwrap_err().to_string();
    assert!(e.contains("ambiguous"), "{e}");
    let e = resolve("FF99", None).unwrap_err().to_string();
    assert!(
        e.contains("no record `FF99`") && e.contains("FF01a_NORTHR_MUL009"),
        "{e}"
    );
    let m = &record("FF01")[0];
    assert_eq!(m.dt, 0.01);
    assert_eq!(m.accel.len(), 2999);
    assert_eq!(m.normalization_factor, Some(0.65));
    assert!((m.pga() / lrb_solver::ground_motion::G_MM_S2 - 0.4158).abs() < 1e-3);
}
