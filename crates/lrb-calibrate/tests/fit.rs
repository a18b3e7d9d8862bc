//! The fit on models cheap enough to reason about (the element's real histories are
//! fitted in `crates/lrb-cli/tests/calibrate.rs`): exact recovery, undetermined
//! parameters named, infeasible points reported, bad problems refused by name.

use lead_rubber::BearingParams;
use lrb_calibrate::{Bounds, CalibrateError, FitOptions, FreeParam, Problem, TestData, fit};

fn start() -> lead_rubber::params::BearingSpec {
    BearingParams::preset("thesis-lrb").unwrap().spec().clone()
}

fn free(path: &str, lower: f64, upper: f64) -> FreeParam {
    FreeParam {
        path: path.into(),
        bounds: Bounds::new(lower, upper),
    }
}

/// `F = G·1e3·u + k·u³/100` on a grid of `u`: linear in the two parameters.
fn model(p: &BearingParams) -> Vec<f64> {
    let s = p.spec();
    let k = s.lead.as_ref().unwrap().stiffness;
    (0..50)
        .map(|i| {
            let u = f64::from(i) / 10.0 - 2.5;
            s.rubber.shear_modulus * 1e3 * u + k * u.powi(3) / 100.0
        })
        .collect()
}

fn measured(g: f64, k: f64) -> TestData {
    let truth = BearingParams::preset("thesis-lrb")
        .unwrap()
        .with_spec(|s| {
            s.rubber.shear_modulus = g;
            s.lead.as_mut().unwrap().stiffness = k;
        })
        .unwrap();
    TestData {
        name: "synthetic".into(),
        measured: model(&truth),
        weight: 1.0,
        holdout: false,
    }
}

#[test]
fn recovers_exact_data_and_names_a_parameter_the_model_ignores() {
    let problem = Problem::new(
        start(),
        vec![
            free("rubber.shear_modulus", 0.5e-3, 3e-3),
            free("lead.stiffness", 0.1, 2.0),
            free("lead.beta", 0.01, 0.5),
        ],
        vec![measured(1.5e-3, 0.7)],
    )
    .unwrap();
    let sim = |p: &BearingParams, _: usize| Ok(model(p));
    let iterations = std::sync::atomic::AtomicUsize::new(0);
    let f = fit(&problem, &sim, FitOptions::default(), &|_| {
        iterations.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert!(
        (f.params[0].value / 1.5e-3 - 1.0).abs() < 1e-6,
        "{:?}",
        f.params
    );
    assert!(
        (f.params[1].value / 0.7 - 1.0).abs() < 1e-6,
        "{:?}",
        f.params
    );
    assert_eq!(f.undetermined, ["lead.beta"]);
    assert!(f.params[2].std_error.is_none());
    assert_eq!(iterations.into_inner(), f.iterations);
    assert!(f.iterations > 0);
    assert_eq!(f.tests[0].rms.map(|r| r < 1e-6), Some(true));
    assert_eq!(f.spec.rubber.shear_modulus, f.params[0].value);
}

#[test]
fn infeasible_points_are_stepped_back_from_and_reported() {
    let problem = Problem::new(
        start(),
        vec![free("rubber.shear_modulus", 0.5e-3, 3e-3)],
        vec![measured(1.5e-3, 0.4)],
    )
    .unwrap();
    // The "element" rejects G above 1.2 MPa: the best feasible fit is just below it.
    let sim = |p: &BearingParams, _: usize| {
        let g = p.spec().rubber.shear_modulus;
        if g > 1.2e-3 {
            Err(format!("rubber.shear_modulus = {g} rejected"))
        } else {
            Ok(model(p))
        }
    };
    let f = fit(&problem, &sim, FitOptions::default(), &|_| {}).unwrap();
    assert!(f.infeasible > 0);
    assert!(f.last_infeasible.as_deref().unwrap().contains("rejected"));
    assert!(
        f.params[0].value <= 1.2e-3 && f.params[0].value > 1.1e-3,
        "{:?}",
        f.params
    );
}

#[test]
fn bad_problems_are_refused_naming_the_field_or_test() {
    let t = || vec![measured(1.5e-3, 0.4)];
    let e = Problem::new(start(), vec![free("rubber.shear_modulu", 1e-3, 2e-3)], t()).unwrap_err();
    assert!(
        matches!(&e, CalibrateError::UnknownField { name, .. } if name == "rubber.shear_modulu")
    );
    assert!(
        e.to_string().contains("rubber.shear_modulus"),
        "lists the fields: {e}"
    );
    let e = Problem::new(start(), vec![free("lead.stiffness", 1.0, 2.0)], t()).unwrap_err();
    assert!(
        e.to_string().contains("lead.stiffness") && e.to_string().contains("0.4"),
        "{e}"
    );
    let twice = vec![
        free("lead.stiffness", 0.1, 1.0),
        free("lead.stiffness", 0.1, 1.0),
    ];
    assert!(matches!(
        Problem::new(start(), twice, t()),
        Err(CalibrateError::Duplicate(_))
    ));
    let mut zero = t();
    zero[0].measured.iter_mut().for_each(|f| *f = 0.0);
    let e = Problem::new(start(), vec![free("lead.stiffness", 0.1, 1.0)], zero).unwrap_err();
    assert!(e.to_string().contains("synthetic"), "{e}");
    let mut held = t();
    held[0].holdout = true;
    assert_eq!(
        Problem::new(start(), vec![free("lead.stiffness", 0.1, 1.0)], held).unwrap_err(),
        CalibrateError::NoTests
    );
    // The heating constants are free only in a set with heating (thesis-lrb has none).
    let e = Problem::new(
        start(),
        vec![free("lead.heating.strength_decay", 0.0, 1.0)],
        t(),
    )
    .unwrap_err();
    assert!(matches!(e, CalibrateError::UnknownField { .. }));
}

#[test]
fn a_start_the_element_rejects_is_an_error() {
    let problem = Problem::new(
        start(),
        vec![free("rubber.shear_modulus", 0.5e-3, 3e-3)],
        vec![measured(1.5e-3, 0.4)],
    )
    .unwrap();
    let sim = |_: &BearingParams, _: usize| Err::<Vec<f64>, _>("diverged at row 3".to_string());
    let e = fit(&problem, &sim, FitOptions::default(), &|_| {}).unwrap_err();
    assert!(
        e.to_string().contains("starting parameters") && e.to_string().contains("row 3"),
        "{e}"
    );
}

/// The same fit on one thread and on four gives the same result to the bit: every
/// evaluation is independent and collected in order.
#[test]
fn the_fit_does_not_depend_on_the_number_of_threads() {
    let problem = Problem::new(
        start(),
        vec![
            free("rubber.shear_modulus", 0.5e-3, 3e-3),
            free("lead.stiffness", 0.1, 2.0),
        ],
        vec![measured(1.5e-3, 0.7), {
            let mut t = measured(1.4e-3, 0.8);
            t.name = "second".into();
            t.weight = 2.0;
            t
        }],
    )
    .unwrap();
    let sim = |p: &BearingParams, j: usize| {
        Ok(model(p)
            .into_iter()
            .map(|f| f + 0.01 * (f * (j as f64 + 3.0)).sin())
            .collect())
    };
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| fit(&problem, &sim, FitOptions::default(), &|_| {}).unwrap())
    };
    let (one, four) = (on(1), on(4));
    assert!(one.cost > 0.0 && one.iterations > 1);
    assert_eq!(one, four);
}
