//! Element semantics: symmetry, trial/commit/revert, checkpoints, errors, and the
//! two-node 2-D element's kinematics (self-equilibrium, finite-difference stiffness).

use std::sync::Arc;

use lead_rubber::drivers::{AxialControl, cyclic_path, run_displacements, trial_at_axial_load};
use lead_rubber::element::Vector6;
use lead_rubber::{
    BasicElement2d, BasicElement3d, Bearing2d, BearingElement, BearingParams, Element2d,
    Element2dConfig, Element3d, Element3dConfig, ElementError, Input2d, Input3d, LimitState,
    NewtonOptions, ParamError, Response, State2d, StepError, TangentKind, initial_step, integrate,
    integrate_with,
};

fn virgin(p: &BearingParams) -> State2d {
    initial_step::<Bearing2d>(p).unwrap().state
}

fn uw(u: f64, w: f64) -> Input2d {
    Input2d::new(u, w)
}

fn nodal<T: Into<Vector6>>(ug: T) -> Vector6 {
    ug.into()
}

fn response(el: &dyn BearingElement, r: Response) -> Vec<f64> {
    let mut out = Vec::new();
    el.response(r, &mut out).unwrap();
    out
}

fn preset(name: &str) -> Arc<BearingParams> {
    Arc::new(BearingParams::preset(name).unwrap())
}

/// An element at axial load `p` pushed to `u` in 1 mm steps, committed.
fn loaded(params: &Arc<BearingParams>, p: f64, u: f64) -> BasicElement2d {
    let ctl = AxialControl::default();
    let mut el = BasicElement2d::new(params.clone()).unwrap();
    trial_at_axial_load(&mut el, 0.0, p, &ctl).unwrap();
    el.commit().unwrap();
    let n = u.abs().ceil() as usize;
    for i in 1..=n {
        trial_at_axial_load(&mut el, u * i as f64 / n as f64, p, &ctl).unwrap();
        el.commit().unwrap();
    }
    el
}

#[test]
fn elastomeric_response_is_odd_in_u() {
    let p = preset("thesis-elastomeric");
    for &w in &[0.0, 5.0, 20.0, 40.0] {
        for &u in &[0.5, 10.0, 60.0, 120.0, 150.0] {
            let a = integrate(&p, &virgin(&p), &uw(u, w), TangentKind::Consistent).unwrap();
            let b = integrate(&p, &virgin(&p), &uw(-u, w), TangentKind::Consistent).unwrap();
            let scale = a.forces.shear.abs() + 1e-9 * p.force_scale();
            assert!((a.forces.shear + b.forces.shear).abs() <= 1e-12 * scale.max(1.0));
            assert!(
                (a.forces.axial - b.forces.axial).abs() <= 1e-12 * a.forces.axial.abs().max(1.0)
            );
            assert!(
                (a.forces.moment + b.forces.moment).abs() <= 1e-11 * a.forces.moment.abs().max(1.0)
            );
            let (ka, kb) = (a.tangent.unwrap().k, b.tangent.unwrap().k);
            // K_uu, K_ww even; K_uw, K_wu odd.
            assert!((ka[(0, 0)] - kb[(0, 0)]).abs() <= 1e-9 * ka[(0, 0)].abs().max(1e-3));
            assert!((ka[(1, 1)] - kb[(1, 1)]).abs() <= 1e-9 * ka[(1, 1)].abs());
            assert!((ka[(0, 1)] + kb[(0, 1)]).abs() <= 1e-9 * ka[(1, 1)].abs());
            assert!((ka[(1, 0)] + kb[(1, 0)]).abs() <= 1e-9 * ka[(1, 1)].abs());
        }
    }
}

#[test]
fn revert_then_same_trial_is_bit_identical() {
    let p = preset("thesis-lrb");
    let mut el = loaded(&p, 178.0, 40.0);
    let (u, w) = (el.committed().u() + 1.3, el.committed().w() + 0.01);
    let first = el.set_trial_basic(&uw(u, w)).unwrap().clone();
    // Some unrelated trials, then revert, then the same trial again.
    el.set_trial_basic(&uw(u + 20.0, w - 0.5)).unwrap();
    el.set_trial_basic(&uw(u - 3.0, w)).unwrap();
    el.revert_to_last_commit();
    let committed_forces = *el.forces();
    let again = el.set_trial_basic(&uw(u, w)).unwrap().clone();
    assert_eq!(first, again);
    assert_eq!(bits(first.state.as_flat()), bits(again.state.as_flat()));
    // A revert restores the committed forces exactly.
    el.revert_to_last_commit();
    assert_eq!(*el.forces(), committed_forces);
    // Revert to start: virgin again, and the same first step gives the same result.
    el.revert_to_start();
    assert_eq!(*el.committed(), virgin(&p));
    let fresh = BasicElement2d::new(p.clone())
        .unwrap()
        .set_trial_basic(&uw(3.0, 1.0))
        .unwrap()
        .state
        .clone();
    assert_eq!(el.set_trial_basic(&uw(3.0, 1.0)).unwrap().state, fresh);
}

#[test]
fn checkpoint_restore_continues_bit_identically() {
    let p = preset("thesis-lrb");
    let path: Vec<(f64, f64)> = cyclic_path(&[30.0, 80.0], 1, 2.0)
        .into_iter()
        .map(|u| (u, 20.0 + 0.01 * u))
        .collect();
    let full = run_displacements(&p, &path).unwrap();
    let cut = path.len() / 2;
    let mut el = BasicElement2d::new(p.clone()).unwrap();
    for &(u, w) in &path[..cut] {
        el.set_trial_basic(&uw(u, w)).unwrap();
        el.commit().unwrap();
    }
    // JSON checkpoint (serde_json with float_roundtrip) and the flat host record.
    let json = serde_json::to_string(el.committed()).unwrap();
    let from_json: State2d = serde_json::from_str(&json).unwrap();
    let from_flat = State2d::from_flat(el.committed().as_flat()).unwrap();
    for restored in [from_json, from_flat] {
        assert_eq!(bits(restored.as_flat()), bits(el.committed().as_flat()));
        let mut again = BasicElement2d::from_committed(p.clone(), restored).unwrap();
        for (k, &(u, w)) in path[cut..].iter().enumerate() {
            let step = again.set_trial_basic(&uw(u, w)).unwrap().clone();
            again.commit().unwrap();
            assert_eq!(step.state, full[cut + k].step.state, "row {}", cut + k);
            assert_eq!(step.forces, full[cut + k].step.forces);
            assert_eq!(step.tangent, full[cut + k].step.tangent);
        }
    }
}

#[test]
fn non_finite_inputs_and_states_are_typed_errors_and_leave_the_commit() {
    let p = preset("thesis-lrb");
    let mut el = loaded(&p, 178.0, 10.0);
    let before = el.committed().clone();
    for (u, w, field) in [
        (f64::NAN, 1.0, "u"),
        (1.0, f64::INFINITY, "w"),
        (f64::NEG_INFINITY, 0.0, "u"),
    ] {
        match el.set_trial_basic(&uw(u, w)) {
            Err(StepError::NonFinite { field: f, .. }) => assert_eq!(f, field),
            other => panic!("expected NonFinite for {field}, got {other:?}"),
        }
        assert!(el.status().is_some());
        assert_eq!(*el.committed(), before);
    }
    let mut flat = before.as_flat().to_vec();
    flat[8] = f64::NAN;
    assert!(matches!(
        State2d::from_flat(&flat),
        Err(StepError::NonFiniteState { field: "z", .. })
    ));
    assert!(matches!(
        State2d::from_flat(&flat[..5]),
        Err(StepError::RecordLength { len: 5, .. })
    ));
    flat[8] = 0.0;
    flat[4] = 2.0; // tilt beyond π/2
    assert!(matches!(
        State2d::from_flat(&flat),
        Err(StepError::InvalidState(_))
    ));
}

#[test]
fn tension_beyond_cavitation_is_solved_and_flagged() {
    let p = preset("thesis-elastomeric");
    let mut el = BasicElement2d::new(p.clone()).unwrap();
    el.set_trial_basic(&uw(5.0, 2.0)).unwrap();
    el.commit().unwrap();
    // Pulling the plates 3 mm apart without tilt: every spring is far past cavitation
    // (ε0 = 3/60 ≫ εc), so on the thesis's flat plateau the bearing carries exactly
    // −Ab·σc; tilted (u = 5 mm) the springs on one side are less stretched and it
    // carries less.
    let capacity = p.section().cavitation_capacity();
    let straight = el.set_trial_basic(&uw(0.0, -3.0)).unwrap().forces;
    assert!(
        (straight.axial + capacity).abs() < 1e-9 * capacity,
        "{straight:?} vs {capacity}"
    );
    let step = el.set_trial_basic(&uw(5.0, -3.0)).unwrap().clone();
    assert!(
        step.forces.axial >= -capacity && step.forces.axial < -0.9 * capacity,
        "{:?}",
        step.forces
    );
    for l in [LimitState::Tension, LimitState::Cavitation] {
        assert!(step.report.limits.contains(l), "{:?}", step.report.limits);
    }
    assert!(step.state.peak() > 0.04, "{}", step.state.peak());
    // A post-cavitation tail carries more, and Kumar's hardening envelope more still.
    let tail = Arc::new(
        p.with_spec(|s| s.rubber.tension_post_yield_ratio = 0.05)
            .unwrap(),
    );
    let kumar = Arc::new(
        p.with_spec(|s| s.rubber.tension_envelope = lead_rubber::params::TensionEnvelope::Kumar)
            .unwrap(),
    );
    for q in [tail, kumar] {
        let mut el = BasicElement2d::new(q).unwrap();
        let step = el.set_trial_basic(&uw(5.0, -3.0)).unwrap();
        assert!(step.forces.axial < -1.01 * capacity, "{:?}", step.forces);
    }
}

#[test]
fn large_increments_are_sub_stepped_and_path_independent_without_lead() {
    let p = preset("thesis-elastomeric");
    // One jump vs. 1 mm steps to the same (u, w): the rubber has no memory, so the
    // answers agree to the solver tolerance. With the default options the jump converges
    // directly; with a budget of 4 Newton iterations per attempt it has to be cut into
    // sub-steps, and the answer is the same.
    let (u, w) = (130.0, 40.0);
    let jump = integrate(&p, &virgin(&p), &uw(u, w), TangentKind::Consistent).unwrap();
    let tight = NewtonOptions {
        max_iterations: 4,
        ..NewtonOptions::default()
    };
    let cut = integrate_with(&p, &virgin(&p), &uw(u, w), TangentKind::Consistent, &tight).unwrap();
    assert!(jump.report.substeps == 1, "{:?}", jump.report);
    assert!(cut.report.substeps > 1, "{:?}", cut.report);
    let path: Vec<(f64, f64)> = (1..=130)
        .map(|i| (i as f64, w * i as f64 / 130.0))
        .collect();
    let steps = run_displacements(&p, &path).unwrap();
    let last = &steps.last().unwrap().step;
    for s in [&jump, &cut] {
        assert!((s.forces.shear - last.forces.shear).abs() < 1e-9 * p.force_scale());
        assert!((s.forces.axial - last.forces.axial).abs() < 1e-9 * p.force_scale());
    }
    println!(
        "jump: {} iterations; with 4 per attempt: {} iterations, {} sub-steps",
        jump.report.iterations, cut.report.iterations, cut.report.substeps
    );
}

#[test]
fn invalid_parameters_name_field_and_limit() {
    let good = BearingParams::preset("thesis-lrb")
        .unwrap()
        .to_toml_string();
    let cases: &[(&str, &str, &str)] = &[
        (
            "inner_diameter = 30.0",
            "inner_diameter = 200.0",
            "geometry.inner_diameter",
        ),
        (
            "outer_diameter = 152.0",
            "outer_diameter = -1.0",
            "geometry.outer_diameter",
        ),
        (
            "rubber_layers = 20",
            "rubber_layers = 0",
            "geometry.rubber_layers",
        ),
        (
            "rubber_layer_thickness = 3.0",
            "rubber_layer_thickness = 0.0",
            "geometry.rubber_layer_thickness",
        ),
        (
            "shim_thickness = 3.0",
            "shim_thickness = -3.0",
            "geometry.shim_thickness",
        ),
        ("springs = 20", "springs = 7", "section.springs"),
        ("springs = 20", "springs = 2", "section.springs"),
        ("alpha = 0.01", "alpha = 1.0", "lead.alpha"),
        (
            "yield_displacement = 12.5",
            "yield_displacement = 0.0",
            "lead.yield_displacement",
        ),
        ("gamma = 0.9", "gamma = 0.05", "lead.gamma"),
        ("beta = 0.1", "beta = -0.95", "lead.beta + lead.gamma"),
        ("exponent = 2.0", "exponent = 0.0", "lead.exponent"),
        (
            "shear_softening = 0.25",
            "shear_softening = 1.5",
            "rubber.shear_softening",
        ),
        (
            "shear_modulus = 0.00108",
            "shear_modulus = nan",
            "rubber.shear_modulus",
        ),
        ("stiffness = 0.4", "stiffness = inf", "lead.stiffness"),
    ];
    for (from, to, field) in cases {
        assert!(good.contains(from), "preset TOML lacks `{from}`:\n{good}");
        let text = good.replace(from, to);
        match BearingParams::from_toml_str(&text) {
            Err(ParamError::Invalid(v)) => {
                assert!(
                    v.iter().any(|x| x.field == *field),
                    "{to}: violations {v:?} do not name {field}"
                );
                let msg = ParamError::Invalid(v).to_string();
                assert!(msg.contains(field), "{msg}");
            }
            other => panic!("{to}: expected Invalid naming {field}, got {other:?}"),
        }
    }
    // Unknown fields and wrong types are parse errors naming the key.
    let unknown = good.replace("alpha = 0.01", "alpha = 0.01\nalfa = 0.02");
    match BearingParams::from_toml_str(&unknown) {
        Err(ParamError::Parse { message, .. }) => assert!(message.contains("alfa"), "{message}"),
        other => panic!("{other:?}"),
    }
    let json = BearingParams::preset("thesis-elastomeric")
        .unwrap()
        .to_json_string();
    let bad = json.replace("\"shim_thickness\"", "\"shim_thicknes\"");
    assert!(matches!(
        BearingParams::from_json_str(&bad),
        Err(ParamError::Parse { .. })
    ));
    let bad = good.replace("shape_factor = \"lead-filled\"", "shape_factor = \"round\"");
    assert!(matches!(
        BearingParams::from_toml_str(&bad),
        Err(ParamError::Parse { .. })
    ));
    // Several violations are all reported.
    let two = good
        .replace("alpha = 0.01", "alpha = 2.0")
        .replace("springs = 20", "springs = 3");
    match BearingParams::from_toml_str(&two) {
        Err(ParamError::Invalid(v)) => assert!(v.len() >= 2, "{v:?}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn shipped_example_parameter_files_load() {
    let docs = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/examples/");
    let read = |name: &str| std::fs::read_to_string(format!("{docs}{name}")).unwrap();
    let lrb = BearingParams::from_toml_str(&read("thesis-lrb.toml")).unwrap();
    let elastomeric = BearingParams::from_json_str(&read("thesis-elastomeric.json")).unwrap();
    let full = BearingParams::from_toml_str(&read("full-scale-lrb.toml")).unwrap();
    // The thesis files are the presets written out.
    assert_eq!(
        lrb.derived(),
        BearingParams::preset("thesis-lrb").unwrap().derived()
    );
    assert_eq!(
        elastomeric.derived(),
        BearingParams::preset("thesis-elastomeric")
            .unwrap()
            .derived()
    );
    assert!(full.derived().bonded_area > 5e5 && full.lead().is_some());
}

// ---------------------------------------------------------------- two-node element

fn element(params: &Arc<BearingParams>, length: f64, angle: f64, sd: f64) -> Element2d {
    let (c, s) = (angle.cos(), angle.sin());
    let xi = [10.0, -4.0];
    let xj = [xi[0] + length * c, xi[1] + length * s];
    let cfg = Element2dConfig {
        shear_distance: sd,
        orientation: if length == 0.0 { Some([c, s]) } else { None },
        ..Element2dConfig::default()
    };
    Element2d::new(params.clone(), xi, xj, cfg).unwrap()
}

/// Global displacements with the given local (axial, lateral) relative motion and end
/// rotations, for an element at `angle`.
fn global(angle: f64, base: [f64; 3], top: [f64; 3]) -> [f64; 6] {
    let (c, s) = (angle.cos(), angle.sin());
    let g = |l: [f64; 3]| [c * l[0] - s * l[1], s * l[0] + c * l[1], l[2]];
    let (a, b) = (g(base), g(top));
    [a[0], a[1], a[2], b[0], b[1], b[2]]
}

#[test]
fn two_node_forces_are_self_equilibrated_in_the_deformed_configuration() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    for &(length, sd) in &[(h, 0.5), (h, 0.3), (0.0, 0.5), (0.0, 0.8)] {
        for &angle in &[std::f64::consts::FRAC_PI_2, 0.3] {
            let mut el = element(&p, length, angle, sd);
            // Compression 20 mm, lateral 60 mm, small end rotations.
            let ug = global(angle, [0.5, -1.0, 0.002], [0.5 - 20.0, 59.0, -0.001]);
            el.set_trial_input(&nodal(ug)).unwrap();
            let f = *el.force();
            assert!((f[0] + f[3]).abs() < 1e-9 && (f[1] + f[4]).abs() < 1e-9);
            // Moment about node I in the deformed configuration (global axes).
            let (c, s) = (angle.cos(), angle.sin());
            let dx = length * c + ug[3] - ug[0];
            let dy = length * s + ug[4] - ug[1];
            let m = f[2] + f[5] + dx * f[4] - dy * f[3];
            assert!(
                m.abs() < 1e-8 * f[2].abs().max(1.0),
                "L={length} sD={sd}: {m}"
            );
            if length == h && sd == 0.5 {
                // No nodal rotation: each end carries M2/2 of the model itself.
                let ug0 = global(angle, [0.0; 3], [-20.0, 60.0, 0.0]);
                el.set_trial_input(&nodal(ug0)).unwrap();
                let fm = el.trial().forces.moment;
                let f0 = response(&el, Response::LocalForce);
                assert!(
                    (f0[2] + fm).abs() < 1e-9 * fm.abs() && (f0[5] + fm).abs() < 1e-9 * fm.abs()
                );
            }
        }
    }
}

#[test]
fn two_node_stiffness_matches_finite_differences() {
    for name in ["thesis-elastomeric", "thesis-lrb"] {
        let p = preset(name);
        let h = p.derived().height;
        for &(length, angle, sd) in &[
            (h, 1.2, 0.5),
            (0.0, 0.0, 0.4),
            (h, std::f64::consts::FRAC_PI_2, 0.2),
        ] {
            let mut el = element(&p, length, angle, sd);
            // Commit a loaded state, then check a trial from it.
            el.set_trial_input(&nodal(global(angle, [0.0; 3], [-15.0, 30.0, 0.0])))
                .unwrap();
            el.commit().unwrap();
            let ug = global(angle, [0.2, 0.1, 0.003], [-15.5, 34.0, -0.002]);
            el.set_trial_input(&nodal(ug)).unwrap();
            let k = *el.stiffness();
            let scale = k.abs().max();
            for j in 0..6 {
                let step = if j % 3 == 2 { 1e-6 } else { 1e-4 };
                let mut up = ug;
                up[j] += step;
                let mut dn = ug;
                dn[j] -= step;
                let mut probe = el.clone();
                probe.revert_to_last_commit();
                probe.set_trial_input(&nodal(up)).unwrap();
                let fp: Vector6 = *probe.force();
                probe.set_trial_input(&nodal(dn)).unwrap();
                let fm: Vector6 = *probe.force();
                let col = (fp - fm) / (2.0 * step);
                for i in 0..6 {
                    let err = (col[i] - k[(i, j)]).abs();
                    assert!(
                        err <= 1e-6 * k[(i, j)].abs().max(1e-4 * scale),
                        "{name} L={length}: K[{i}][{j}] = {} vs FD {}",
                        k[(i, j)],
                        col[i]
                    );
                }
            }
        }
    }
}

#[test]
fn two_node_element_is_invariant_under_rotation_of_the_model() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    let mut a = element(&p, h, std::f64::consts::FRAC_PI_2, 0.5);
    let mut b = element(&p, h, 0.7, 0.5);
    let local = ([0.1, -0.3, 0.001], [-12.0, 45.0, 0.0005]);
    a.set_trial_input(&nodal(global(
        std::f64::consts::FRAC_PI_2,
        local.0,
        local.1,
    )))
    .unwrap();
    b.set_trial_input(&nodal(global(0.7, local.0, local.1)))
        .unwrap();
    let (fa, fb) = (
        Vector6::from_column_slice(&response(&a, Response::LocalForce)),
        Vector6::from_column_slice(&response(&b, Response::LocalForce)),
    );
    assert!((fa - fb).abs().max() < 1e-9 * fa.abs().max());
    let (qa, qb) = (
        response(&a, Response::BasicForce),
        response(&b, Response::BasicForce),
    );
    for i in 0..3 {
        assert!(
            (qa[i] - qb[i]).abs() <= 1e-12 * qa[i].abs().max(1.0),
            "{qa:?} vs {qb:?}"
        );
    }
}

#[test]
fn two_node_configuration_errors_name_the_field() {
    let p = preset("thesis-lrb");
    let cfg = Element2dConfig::default();
    let e = Element2d::new(p.clone(), [0.0, 0.0], [0.0, 0.0], cfg).unwrap_err();
    assert!(e.to_string().contains("orientation"), "{e}");
    let bad = Element2dConfig {
        shear_distance: 1.5,
        ..cfg
    };
    let e = Element2d::new(p.clone(), [0.0, 0.0], [0.0, 117.0], bad).unwrap_err();
    assert!(e.to_string().contains("shear_distance"), "{e}");
    let skew = Element2dConfig {
        orientation: Some([1.0, 0.0]),
        ..cfg
    };
    let e = Element2d::new(p.clone(), [0.0, 0.0], [0.0, 117.0], skew).unwrap_err();
    assert!(e.to_string().contains("orientation"), "{e}");
    let mut el = Element2d::new(p, [0.0, 0.0], [0.0, 117.0], cfg).unwrap();
    assert!(matches!(
        el.set_trial_input(&nodal([0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0])),
        Err(StepError::NonFinite { .. })
    ));
}

#[test]
fn two_node_element_restarts_from_a_checkpoint() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    let (xi, xj) = ([0.0, 0.0], [0.0, h]);
    let cfg = Element2dConfig::default();
    let mut a = Element2d::new(p.clone(), xi, xj, cfg).unwrap();
    let ug = |k: usize| {
        let t = k as f64 / 10.0;
        [
            0.0,
            0.0,
            0.0,
            30.0 * t.sin(),
            -1.0 - 0.1 * t.cos(),
            0.0001 * t,
        ]
    };
    for k in 0..25 {
        a.set_trial_input(&nodal(ug(k))).unwrap();
        a.commit().unwrap();
    }
    let mut b = Element2d::from_committed(
        p.clone(),
        xi,
        xj,
        cfg,
        a.committed().clone(),
        &nodal(ug(24)),
    )
    .unwrap();
    assert_eq!(*a.force(), *b.force());
    for k in 25..40 {
        a.set_trial_input(&nodal(ug(k))).unwrap();
        b.set_trial_input(&nodal(ug(k))).unwrap();
        assert_eq!(*a.force(), *b.force());
        assert_eq!(a.stiffness(), b.stiffness());
        a.commit().unwrap();
        b.commit().unwrap();
    }
    // Displacements that do not match the record are refused, naming the argument.
    let e = Element2d::from_committed(p, xi, xj, cfg, a.committed().clone(), &nodal(ug(3)))
        .unwrap_err();
    assert!(matches!(e, ElementError::Record(_)), "{e}");
    assert!(e.to_string().contains("input"), "{e}");
}

/// The bit patterns of a record, for exact comparisons.
fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The tension law's and the limit states' parameters (`docs/theory.md` §1, §12): each
/// out-of-range value is `ParamError::Invalid` naming its field; an unknown envelope is a
/// parse error naming the value.
#[test]
fn invalid_tension_and_limit_parameters_name_field_and_limit() {
    let good = BearingParams::preset("thesis-lrb")
        .unwrap()
        .to_toml_string();
    // (table, key, bad value, field named): the line is replaced, or added to its table.
    let cases: &[(&str, &str, &str, &str)] = &[
        ("rubber", "tension_damage", "1.0", "rubber.tension_damage"),
        ("rubber", "tension_damage", "-0.1", "rubber.tension_damage"),
        (
            "rubber",
            "tension_damage_rate",
            "0.0",
            "rubber.tension_damage_rate",
        ),
        (
            "rubber",
            "tension_post_yield_ratio",
            "1.5",
            "rubber.tension_post_yield_ratio",
        ),
        (
            "rubber",
            "cavitation_hardening",
            "-10.0",
            "rubber.cavitation_hardening",
        ),
        (
            "rubber",
            "cavitation_stress",
            "0.0",
            "rubber.cavitation_stress",
        ),
        (
            "limits",
            "rupture_shear_strain",
            "0.0",
            "limits.rupture_shear_strain",
        ),
        (
            "limits",
            "tensile_rupture_strain",
            "-1.0",
            "limits.tensile_rupture_strain",
        ),
        (
            "limits",
            "tensile_rupture_strain",
            "nan",
            "limits.tensile_rupture_strain",
        ),
        (
            "limits",
            "displacement_capacity",
            "0.0",
            "limits.displacement_capacity",
        ),
    ];
    for (table, key, value, field) in cases {
        let text = with_line(&good, table, key, value);
        match BearingParams::from_toml_str(&text) {
            Err(ParamError::Invalid(v)) => {
                assert!(
                    v.iter().any(|x| x.field == *field),
                    "{key} = {value}: violations {v:?} do not name {field}"
                );
                assert!(ParamError::Invalid(v).to_string().contains(field));
            }
            other => panic!("{key} = {value}: expected Invalid naming {field}, got {other:?}"),
        }
    }
    let text = with_line(&good, "rubber", "tension_envelope", "\"cone\"");
    match BearingParams::from_toml_str(&text) {
        Err(ParamError::Parse { message, .. }) => assert!(message.contains("cone"), "{message}"),
        other => panic!("tension_envelope = cone: {other:?}"),
    }
}

/// `text` with `key = value` in `[table]`: the existing line replaced, else added under
/// the table's header.
fn with_line(text: &str, table: &str, key: &str, value: &str) -> String {
    let line = format!("{key} = {value}");
    let prefix = format!("{key} = ");
    if text.lines().any(|l| l.starts_with(&prefix)) {
        text.lines()
            .map(|l| {
                if l.starts_with(&prefix) {
                    line.as_str()
                } else {
                    l
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    } else {
        let header = format!("[{table}]");
        assert!(text.contains(&header), "no [{table}] in:\n{text}");
        text.replacen(&header, &format!("{header}\n{line}"), 1)
    }
}

/// On the cavitation plateau (every spring at `σc`) `P` depends on neither `u` nor `w`:
/// the tangent's `P` row is zero and `dF/du|_P = K_uu − K_uw·K_wu/K_ww` would be `0/0`.
/// Holding `P` needs no vertical motion there, so the lateral stiffness is `K_uu`
/// (`docs/theory.md` §6), finite, in 2-D and 3-D (the 2×2 `K_ss`), and the basic step's
/// `past_critical` flag agrees with its sign; off the plateau it is the condensation.
#[test]
fn lateral_stiffness_on_the_cavitation_plateau_is_the_shear_stiffness_at_fixed_w() {
    let p = preset("thesis-lrb");
    for u in [0.0, 5.0, 50.0] {
        let mut el = BasicElement2d::new(p.clone()).unwrap();
        let step = el.set_trial_basic(&uw(u, -100.0)).unwrap();
        let past_critical = step.report.past_critical;
        let k = el.basic_tangent().k;
        assert_eq!((k[(1, 0)], k[(1, 1)]), (0.0, 0.0), "u = {u}: P row {k}");
        let lat = response(&el, Response::LateralStiffness);
        assert_eq!(lat, vec![k[(0, 0)]], "u = {u}");
        assert!(lat[0].is_finite() && lat[0] > 0.0, "u = {u}: {lat:?}");
        assert_eq!(past_critical, lat[0] < 0.0);
        assert!(!el.trial().report.limits.contains(LimitState::PastCritical));

        let mut e3 = BasicElement3d::new(p.clone()).unwrap();
        e3.set_trial_basic(&Input3d::new([u, 0.5 * u], -100.0))
            .unwrap();
        let k3 = e3.basic_tangent().k;
        assert_eq!(
            (k3[(2, 0)], k3[(2, 1)], k3[(2, 2)]),
            (0.0, 0.0, 0.0),
            "{k3}"
        );
        let lat3 = response(&e3, Response::LateralStiffness);
        let kss = [k3[(0, 0)], k3[(1, 0)], k3[(0, 1)], k3[(1, 1)]];
        assert_eq!(lat3, kss.to_vec(), "u = {u}");
    }
    // Off the plateau (partial cavitation) the same response is the condensation.
    let mut el = BasicElement2d::new(p.clone()).unwrap();
    el.set_trial_basic(&uw(50.0, -1.0)).unwrap();
    let k = el.basic_tangent().k;
    assert_ne!(k[(1, 1)], 0.0);
    let lat = response(&el, Response::LateralStiffness);
    assert_eq!(lat, vec![k[(0, 0)] - k[(0, 1)] * k[(1, 0)] / k[(1, 1)]]);
}

/// Every response of every element kind is finite on and off the plateau, at the
/// virgin state and under compression (a response never hands out NaN with success).
#[test]
fn every_response_of_every_kind_is_finite_on_and_off_the_cavitation_plateau() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    type Driven = (Box<dyn BearingElement>, Vec<Vec<f64>>);
    let mut kinds: Vec<Driven> = Vec::new();
    let basic = |u: f64, w: f64| vec![u, w];
    kinds.push((
        Box::new(BasicElement2d::new(p.clone()).unwrap()),
        vec![
            basic(0.0, -100.0),
            basic(30.0, -100.0),
            basic(30.0, 2.0),
            basic(0.0, 0.0),
        ],
    ));
    kinds.push((
        Box::new(BasicElement3d::new(p.clone()).unwrap()),
        vec![
            vec![0.0, 0.0, -100.0],
            vec![30.0, 10.0, -100.0],
            vec![30.0, 10.0, 2.0],
        ],
    ));
    let ug2 = |u: f64, w: f64| vec![0.0, 0.0, 0.0, -w, u, 0.0];
    kinds.push((
        Box::new(element(&p, h, 0.0, 0.5)),
        vec![ug2(0.0, -100.0), ug2(30.0, -100.0), ug2(30.0, 2.0)],
    ));
    let ug3 = |u: f64, w: f64| {
        let mut v = vec![0.0; 12];
        v[7] = u;
        v[8] = -w;
        v
    };
    let e3 = Element3d::new(
        p.clone(),
        [0.0; 3],
        [0.0, 0.0, h],
        Element3dConfig::default(),
    );
    kinds.push((
        Box::new(e3.unwrap()),
        vec![ug3(0.0, -100.0), ug3(30.0, -100.0), ug3(30.0, 2.0)],
    ));
    for (mut el, inputs) in kinds {
        for input in inputs {
            el.set_trial(&input).unwrap();
            for &(name, r) in Response::NAMES {
                let mut out = Vec::new();
                match el.response(r, &mut out) {
                    Ok(()) => assert!(
                        out.iter().all(|v| v.is_finite()),
                        "{} {input:?}: {name} = {out:?}",
                        el.kind()
                    ),
                    Err(e) => assert!(
                        matches!(e, ElementError::ResponseUnavailable { .. }),
                        "{} {input:?}: {name}: {e}",
                        el.kind()
                    ),
                }
            }
        }
    }
}

/// An imported two-node record holds only what a committed state can: a stored nodal
/// displacement beyond the range every trial is held to (translations within 1e9
/// bearing sizes, rotations within ±π/2) is refused as an invalid record naming the
/// entry (a rotation of −f64::MAX was accepted and gave non-finite nodal forces), and the
/// element is unchanged.
#[test]
fn imported_nodal_entries_beyond_the_models_range_are_refused_naming_the_entry() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    let e2 = element(&p, h, 0.3, 0.5);
    let e3 = Element3d::new(
        p.clone(),
        [0.0; 3],
        [0.0, 0.0, h],
        Element3dConfig::default(),
    );
    let mut kinds: Vec<Box<dyn BearingElement>> = vec![Box::new(e2), Box::new(e3.unwrap())];
    for el in &mut kinds {
        let mut input = vec![0.0; el.input_len()];
        input[el.input_len() / 2] = 1.0;
        el.set_trial(&input).unwrap();
        el.commit().unwrap();
        let good = el.committed_record();
        let force = el.resisting_force().to_vec();
        let stored = el.record_len() - el.input_len();
        for i in stored..el.record_len() {
            let name = el.record_name(i).unwrap();
            for bad in [-f64::MAX, 1e300] {
                let mut rec = good.clone();
                rec[i] = bad;
                let e = el.restart(&rec).unwrap_err();
                assert!(matches!(e, ElementError::Record(_)), "{name}: {e}");
                assert!(e.to_string().contains(&format!("{name} = ")), "{name}: {e}");
                assert_eq!(bits(&el.committed_record()), bits(&good), "{name}");
                assert_eq!(el.resisting_force(), &force[..], "{name}");
            }
        }
        // The record as exported imports as it is, with finite forces.
        el.restart(&good).unwrap();
        assert_eq!(bits(&el.committed_record()), bits(&good));
        assert!(el.resisting_force().iter().all(|f| f.is_finite()));
    }
}
