//! The axial-load-controlled trial (`Element::set_trial_axial_load`): converged `P`,
//! the element's own trial and tangent at the solution, the finite-difference slope of
//! `w(P)`, two-node elements, and the failures (sticky, trial kept).

use std::sync::Arc;

use lead_rubber::element::{AXIAL_LOAD_TOLERANCE, Vector6};
use lead_rubber::{
    BasicElement2d, BasicElement3d, BearingElement, BearingParams, Element2d, Element2dConfig,
    Element3d, Element3dConfig, ElementError, StepError,
};
use nalgebra::{SVector, Vector2};

fn preset(name: &str) -> Arc<BearingParams> {
    Arc::new(BearingParams::preset(name).unwrap())
}

fn tol(p: &BearingParams, target: f64) -> f64 {
    AXIAL_LOAD_TOLERANCE * (target.abs() + p.force_scale())
}

#[test]
fn converged_axial_force_matches_the_target_within_the_stated_tolerance() {
    let p = preset("thesis-lrb");
    for (u, target) in [
        (0.0, 178.0),
        (40.0, 178.0),
        (80.0, 356.0),
        (60.0, 0.0),
        (20.0, -50.0),
    ] {
        let mut el = BasicElement2d::new(p.clone()).unwrap();
        let t = el
            .set_trial_axial_load(&Vector2::new(u, 0.0), 1, target)
            .unwrap();
        let got = el.trial().forces.axial;
        assert!(
            (got - target).abs() <= tol(&p, target),
            "u {u}: P {got} vs {target}"
        );
        assert_eq!(t.residual, got - target);
        assert_eq!(el.trial().state.w(), t.value);
        assert_eq!(el.trial().state.u(), u, "the lateral input is kept");
        assert!(t.iterations <= 10, "u {u}: {} iterations", t.iterations);
        assert!(el.status().is_none());
    }
}

#[test]
fn solved_trial_and_tangent_are_those_of_set_trial_at_the_solved_w() {
    let p = preset("thesis-lrb");
    let mut el = BasicElement2d::new(p.clone()).unwrap();
    let t = el
        .set_trial_axial_load(&Vector2::new(50.0, 0.0), 1, 268.0)
        .unwrap();
    let mut fresh = BasicElement2d::new(p).unwrap();
    fresh.set_trial_input(&Vector2::new(50.0, t.value)).unwrap();
    assert_eq!(el.force(), fresh.force());
    assert_eq!(el.stiffness(), fresh.stiffness());
    assert_eq!(el.trial_record(), fresh.trial_record());
}

#[test]
fn finite_difference_of_w_of_p_matches_the_inverse_axial_stiffness() {
    let p = preset("thesis-lrb");
    for u in [0.0, 30.0, 90.0] {
        let solve = |target: f64| {
            let mut el = BasicElement2d::new(p.clone()).unwrap();
            let t = el
                .set_trial_axial_load(&Vector2::new(u, 0.0), 1, target)
                .unwrap();
            (t.value, el.basic_tangent().k[(1, 1)])
        };
        let (p0, h) = (200.0, 1e-2);
        let (_, kww) = solve(p0);
        let fd = (solve(p0 + h).0 - solve(p0 - h).0) / (2.0 * h);
        let exact = 1.0 / kww;
        assert!(
            (fd - exact).abs() <= 1e-5 * exact.abs(),
            "u {u}: dw/dP fd {fd} vs 1/K_ww {exact}"
        );
    }
}

#[test]
fn holding_p_along_a_path_from_the_committed_state_converges_in_few_trials() {
    let p = preset("thesis-lrb");
    let mut el = BasicElement2d::new(p.clone()).unwrap();
    for k in 0..=40 {
        let u = 2.5 * k as f64;
        let t = el
            .set_trial_axial_load(&Vector2::new(u, f64::MAX), 1, 178.0)
            .unwrap();
        assert!(t.iterations <= 4, "u {u}: {} trials", t.iterations);
        el.commit().unwrap();
        assert!((el.trial().forces.axial - 178.0).abs() <= tol(&p, 178.0));
    }
}

#[test]
fn two_node_2d_element_solves_the_vertical_displacement_of_node_j() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    let mut el =
        Element2d::new(p.clone(), [0.0, 0.0], [0.0, h], Element2dConfig::default()).unwrap();
    // Lateral motion of node J along global x; node J's uy (entry 4) is solved.
    let input = Vector6::from([0.0, 0.0, 0.0, 40.0, 0.0, 0.0]);
    let t = el.set_trial_axial_load(&input, 4, 178.0).unwrap();
    let pa = BearingElement::axial_force(&el);
    assert!((pa - 178.0).abs() <= tol(&p, 178.0), "P {pa}");
    assert!(t.value < 0.0, "compression moves node J down: {}", t.value);
    assert_eq!(el.trial().state.w(), -t.value);
}

#[test]
fn three_d_elements_use_the_same_iteration() {
    let p = preset("thesis-lrb");
    let mut basic = BasicElement3d::new(p.clone()).unwrap();
    basic
        .set_trial_axial_load(&SVector::<f64, 3>::new(30.0, -20.0, 0.0), 2, 178.0)
        .unwrap();
    assert!((BearingElement::axial_force(&basic) - 178.0).abs() <= tol(&p, 178.0));
    let h = p.derived().height;
    let mut el = Element3d::new(
        p.clone(),
        [0.0, 0.0, 0.0],
        [0.0, 0.0, h],
        Element3dConfig::default(),
    )
    .unwrap();
    let mut input = [0.0; 12];
    input[6] = 30.0;
    input[7] = -20.0;
    let t = BearingElement::set_trial_axial_load(&mut el, &input, 8, 178.0).unwrap();
    assert!((BearingElement::axial_force(&el) - 178.0).abs() <= tol(&p, 178.0));
    assert!(t.value < 0.0);
}

#[test]
fn more_tension_than_the_cavitation_plateau_is_refused_and_the_trial_kept() {
    let p = preset("thesis-lrb");
    let mut el = BasicElement2d::new(p.clone()).unwrap();
    el.set_trial_axial_load(&Vector2::new(10.0, 0.0), 1, 100.0)
        .unwrap();
    let before = (el.force().to_owned(), el.trial_record());
    let d = p.derived();
    let target = -10.0 * d.cavitation_stress * d.bonded_area;
    let e = el
        .set_trial_axial_load(&Vector2::new(10.0, 0.0), 1, target)
        .unwrap_err();
    assert!(
        matches!(&e, ElementError::AxialLoad { recoverable: false, reason, .. }
            if reason.contains("cavitation plateau")),
        "{e}"
    );
    assert!(!e.is_recoverable());
    assert_eq!((el.force().to_owned(), el.trial_record()), before);
    assert_eq!(el.status(), Some(&e));
    assert!(matches!(el.commit(), Err(ElementError::TrialFailed(_))));
}

#[test]
fn bad_arguments_are_named() {
    let p = preset("thesis-lrb");
    let mut el = BasicElement2d::new(p).unwrap();
    let e = el
        .set_trial_axial_load(&Vector2::new(0.0, 0.0), 2, 100.0)
        .unwrap_err();
    assert!(
        matches!(e, ElementError::Config { field: "dof", .. }),
        "{e}"
    );
    let e = el
        .set_trial_axial_load(&Vector2::new(0.0, 0.0), 1, f64::NAN)
        .unwrap_err();
    assert!(
        matches!(
            e,
            ElementError::Step(StepError::NonFinite {
                field: "axial_force",
                ..
            })
        ),
        "{e}"
    );
    let e = el
        .set_trial_axial_load(&Vector2::new(f64::INFINITY, 0.0), 1, 100.0)
        .unwrap_err();
    assert!(
        matches!(
            e,
            ElementError::Step(StepError::NonFinite { field: "u", .. })
        ),
        "{e}"
    );
    // The lateral deformation does not change P of the virgin bearing (symmetry).
    let e = el
        .set_trial_axial_load(&Vector2::new(0.0, 0.0), 0, 100.0)
        .unwrap_err();
    assert!(
        e.to_string().contains("does not change the axial force"),
        "{e}"
    );
}
