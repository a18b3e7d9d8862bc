//! Regression tests from the findings of the 20-minute fuzz (`docs/reliability.md` §5):
//! records deep in tension whose re-solve stagnated at a round-off the estimate did not
//! see (the section's moment terms, `docs/theory.md` §5), a shear force determined only to
//! the rounding of that moment, and a heated core whose step converged in one unit
//! system only (a local extremum of the lead's residual trapped Newton).

mod round_off_data;

use lead_rubber::kernel::FIXED_POINT_TOLERANCE;
use lead_rubber::params::{Dimension, UnitSystem};
use lead_rubber::{
    Bearing2d, Bearing3d, BearingParams, Input2d, Input3d, State, StepError, TangentKind,
    initial_step, integrate, resolve_deviation,
};
use round_off_data::*;

fn params(text: &str) -> BearingParams {
    BearingParams::from_toml_str(text).unwrap()
}

/// The 3-D record of the bearing `p` at `(u, 0, w)`, reached from the virgin state in
/// `n` equal steps.
fn walk_3d(p: &BearingParams, u: f64, w: f64, n: u32) -> (State<Bearing3d>, Input3d) {
    let mut s = initial_step::<Bearing3d>(p).unwrap().state;
    let mut input = Input3d::new([0.0, 0.0], 0.0);
    for i in 1..=n {
        let t = f64::from(i) / f64::from(n);
        input = Input3d::new([u * t, 0.0], w * t);
        s = integrate(p, &s, &input, TangentKind::Consistent)
            .unwrap_or_else(|e| panic!("3-D step {i}/{n} to ({u}, {w}): {e}"))
            .state;
    }
    (s, input)
}

#[test]
fn a_record_pulled_far_into_tension_re_solves_to_itself_in_2d_and_3d() {
    let p = params(TENSION_TEXT);
    let s1 = State::<Bearing2d>::from_flat(&TENSION_RECORD).unwrap();
    let input = Input2d::new(TENSION_D[0], TENSION_D[1]);
    let dev = resolve_deviation(&p, &s1, &input)
        .unwrap_or_else(|e| panic!("2-D: the re-solve of the returned record failed: {e}"));
    assert!(dev <= FIXED_POINT_TOLERANCE, "2-D: deviation {dev:e}");
    for n in [1, 4, 16] {
        let (s, input) = walk_3d(&p, TENSION_D[0], TENSION_D[1], n);
        let dev = resolve_deviation(&p, &s, &input)
            .unwrap_or_else(|e| panic!("3-D ({n} steps): the re-solve failed: {e}"));
        assert!(
            dev <= FIXED_POINT_TOLERANCE,
            "3-D ({n} steps): deviation {dev:e}"
        );
    }
}

#[test]
fn a_shear_force_at_the_rounding_of_the_section_moment_re_solves_within_the_tolerance() {
    let p = params(STRAIGHT_TEXT);
    let s1 = State::<Bearing2d>::from_flat(&STRAIGHT_RECORD).unwrap();
    let input = Input2d::new(STRAIGHT_D[0], STRAIGHT_D[1]);
    let dev = resolve_deviation(&p, &s1, &input)
        .unwrap_or_else(|e| panic!("2-D: the re-solve failed: {e}"));
    assert!(dev <= FIXED_POINT_TOLERANCE, "2-D: deviation {dev:e}");
    for n in [1, 8] {
        let (s, input) = walk_3d(&p, 0.0, STRAIGHT_D[1], n);
        let dev = resolve_deviation(&p, &s, &input)
            .unwrap_or_else(|e| panic!("3-D ({n} steps): the re-solve failed: {e}"));
        assert!(
            dev <= FIXED_POINT_TOLERANCE,
            "3-D ({n} steps): deviation {dev:e}"
        );
    }
}

#[test]
fn a_steeply_softening_heated_step_converges_alike_in_three_unit_systems() {
    let base = params(HEATED_TEXT);
    let from = UnitSystem::parse("kN-mm-s").unwrap();
    let mut forces = vec![];
    for (label, record) in ["kN-mm-s", "N-m-s", "kip-in-s"].iter().zip(&HEATED_RECORDS) {
        let to = UnitSystem::parse(label).unwrap();
        let p = BearingParams::new(base.spec().to_units(&to).unwrap()).unwrap();
        let (lf, ff) = (
            from.factor_to(&to, Dimension::LENGTH),
            from.factor_to(&to, Dimension::FORCE),
        );
        let s0 = State::<Bearing2d>::from_flat(record).unwrap();
        let input = Input2d::new(HEATED_D[0] * lf, HEATED_D[1] * lf).with_dt(HEATED_DT);
        let step = integrate(&p, &s0, &input, TangentKind::Consistent)
            .unwrap_or_else(|e| panic!("{label}: {e}"));
        // Re-solved without time (the record's heat is committed; `docs/reliability.md` §3).
        let again = Input2d::new(input.u, input.w);
        let dev = resolve_deviation(&p, &step.state, &again)
            .unwrap_or_else(|e| panic!("{label}: the re-solve failed: {e}"));
        assert!(dev <= FIXED_POINT_TOLERANCE, "{label}: deviation {dev:e}");
        forces.push([step.forces.shear / ff, step.forces.axial / ff]);
    }
    // The fuzzer's agreement (`UNITS_TOLERANCE`): 1e-9 of the larger of the force and
    // the bearing's force scale.
    let scale = base.derived().shear_stiffness * base.derived().height;
    for f in &forces[1..] {
        for (a, b) in f.iter().zip(&forces[0]) {
            let rel = (a - b).abs() / b.abs().max(scale);
            assert!(rel <= 1e-9, "forces {f:?} vs {:?}: {rel:e}", forces[0]);
        }
    }
}

/// Open (`docs/reliability.md` §5): the fix that made this pass (excluding roots past the
/// rubber's thickness from the range-edge test) made the cuts of the extreme-parameters
/// reproducer (`tests/c/repro/solver.c`, `extreme_params_first_step`) non-recoverable
/// `OUT_OF_RANGE`, so it was taken back; both must hold together.
#[test]
#[ignore = "open finding: kip-in-s gives NO_CONVERGENCE where N-m-s and kN-mm-s give OUT_OF_RANGE past the roll-over (docs/reliability.md §5)"]
fn a_step_past_the_roll_over_is_out_of_range_in_every_unit_system() {
    let base = params(ROLLOVER_TEXT);
    let from = UnitSystem::parse("kN-mm-s").unwrap();
    for (label, record) in ["kN-mm-s", "N-m-s", "kip-in-s"]
        .iter()
        .zip(&ROLLOVER_RECORDS)
    {
        let to = UnitSystem::parse(label).unwrap();
        let p = BearingParams::new(base.spec().to_units(&to).unwrap()).unwrap();
        let lf = from.factor_to(&to, Dimension::LENGTH);
        let s0 = State::<Bearing2d>::from_flat(record).unwrap();
        let input = Input2d::new(ROLLOVER_D[0] * lf, ROLLOVER_D[1] * lf).with_dt(ROLLOVER_DT);
        match integrate(&p, &s0, &input, TangentKind::Consistent) {
            Err(StepError::OutOfRange { field, .. }) => assert_eq!(field, "theta", "{label}"),
            other => panic!("{label}: {:?}", other.map(|s| s.forces)),
        }
    }
}
