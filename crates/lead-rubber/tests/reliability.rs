//! The domain of validity and the fixed-point property (`docs/reliability.md`
//! §1–3) through the Rust API.

use lead_rubber::kernel::FIXED_POINT_TOLERANCE;
use lead_rubber::tools::rng::SplitMix64;
use lead_rubber::{
    Bearing2d, Bearing3d, BearingParams, DeformationRange, Input2d, Input3d, ParamError, State,
    StepError, TangentKind, initial_step, integrate, resolve_deviation,
};

fn thesis() -> BearingParams {
    BearingParams::preset("thesis-lrb").unwrap()
}

/// The fields named by a refusal.
fn refused_fields(e: ParamError) -> Vec<String> {
    match e {
        ParamError::Invalid(v) => v.into_iter().map(|x| x.field).collect(),
        other => panic!("not a validation error: {other}"),
    }
}

#[test]
fn the_presets_are_accepted_in_metres_micrometres_newtons_and_meganewtons() {
    for (l, f) in [(1e-3, 1e3), (1e3, 1.0), (1.0, 1e-3), (1e-3, 1.0)] {
        let p = thesis().with_spec(|s| {
            let g = &mut s.geometry;
            g.outer_diameter *= l;
            g.inner_diameter *= l;
            g.rubber_layer_thickness *= l;
            g.shim_thickness *= l;
            s.rubber.shear_modulus *= f / (l * l);
            if let Some(lead) = &mut s.lead {
                lead.stiffness *= f / l;
                lead.yield_displacement *= l;
            }
        });
        let p = p.unwrap_or_else(|e| panic!("length x{l}, force x{f}: {e}"));
        let d = p.derived();
        assert!(d.critical_load.is_finite() && d.critical_load > 0.0);
        assert!(initial_step::<Bearing2d>(&p).is_ok());
    }
}

/// A change to a parameter spec.
type SpecEdit = fn(&mut lead_rubber::params::BearingSpec);

#[test]
fn values_outside_the_domain_are_refused_naming_the_field() {
    let cases: [(&str, SpecEdit); 5] = [
        ("geometry.outer_diameter", |s| {
            s.geometry.outer_diameter = 1e200
        }),
        ("geometry.inner_diameter", |s| {
            s.geometry.inner_diameter = s.geometry.outer_diameter * 0.95
        }),
        ("rubber.shear_modulus", |s| s.rubber.shear_modulus = 1e-220),
        ("geometry.shim_thickness", |s| {
            s.geometry.shim_thickness = 1e300
        }),
        ("lead.yield_displacement", |s| {
            s.lead.as_mut().unwrap().yield_displacement = 1e-300
        }),
    ];
    for (field, set) in cases {
        let e = thesis().with_spec(set).unwrap_err();
        let fields = refused_fields(e.clone());
        assert!(fields.iter().any(|f| f == field), "{field}: {e}");
        assert!(e.to_string().contains("docs/reliability.md"), "{e}");
    }
}

#[test]
fn deformations_outside_the_range_fail_with_a_non_recoverable_out_of_range() {
    let p = thesis();
    let r = DeformationRange::of(&p);
    // thesis-lrb: Do = 152, H = 117, Tr = 60 mm.
    assert_eq!((r.lateral, r.w_min), (538.0, -234.0));
    assert_eq!(
        (r.w_max(0.0), r.w_max(-50.0), r.w_max(300.0)),
        (60.0, 110.0, 360.0)
    );
    let s0 = initial_step::<Bearing2d>(&p).unwrap().state;
    for (u, w, field) in [
        (538.1, 0.0, "u"),
        (-1e300, 0.0, "u"),
        (0.0, 60.1, "w"),
        (-50.0, 110.1, "w"),
        (0.0, -234.1, "w"),
    ] {
        let e = integrate(&p, &s0, &Input2d::new(u, w), TangentKind::Consistent).unwrap_err();
        assert!(
            matches!(e, StepError::OutOfRange { field: f, .. } if f == field),
            "{e}"
        );
        assert!(!e.is_recoverable());
        assert!(e.to_string().len() < 120, "{e}");
    }
}

/// The spatial bearing's lateral range is a circle, `|u| <= 2 (Do + H)`: along any
/// azimuth the same magnitude is accepted or refused alike, and a refusal names `|u|`
/// and the limit (a bound on each component accepted 1.06 times the range on the
/// diagonal).
#[test]
fn the_spatial_lateral_range_is_the_same_magnitude_along_every_azimuth() {
    let p = thesis();
    let r = DeformationRange::of(&p);
    let names = ["u_y", "u_z", "w"];
    let s0 = initial_step::<Bearing3d>(&p).unwrap().state;
    for i in 0..72 {
        let a = std::f64::consts::TAU * (i as f64 + 0.3) / 72.0;
        for (m, inside) in [(1.0 - 1e-12, true), (1.0 + 1e-12, false)] {
            let u = [m * r.lateral * a.cos(), m * r.lateral * a.sin()];
            let checked = r.check(&names, &[u[0], u[1], 0.0]);
            assert_eq!(checked.is_ok(), inside, "azimuth {a}: {checked:?}");
        }
        let u = [1.001 * r.lateral * a.cos(), 1.001 * r.lateral * a.sin()];
        let e = integrate(&p, &s0, &Input3d::new(u, 0.0), TangentKind::None).unwrap_err();
        assert!(
            matches!(e, StepError::OutOfRange { field: "|u|", max, .. } if max == r.lateral),
            "azimuth {a}: {e}"
        );
        assert!(e.to_string().contains("|u| <= 2 (Do + H)"), "{e}");
    }
    let diagonal = 0.75 * r.lateral;
    assert!(r.check(&names, &[diagonal, diagonal, 0.0]).is_err());
}

/// A random walk over the range: 70 % small steps, 30 % jumps anywhere in it,
/// committing 60 % of the successes; every success is re-solved.
fn walk(p: &BearingParams, seed: u64, steps: usize) -> (usize, f64) {
    let r = DeformationRange::of(p);
    let h = p.derived().height;
    let mut rng = SplitMix64::new(seed);
    let mut s0 = initial_step::<Bearing2d>(p).unwrap().state;
    let (mut checked, mut worst) = (0, 0.0f64);
    for _ in 0..steps {
        let input = if rng.unit() < 0.7 {
            Input2d::new(
                (s0.u() + rng.uniform(-0.1, 0.1) * h).clamp(-r.lateral, r.lateral),
                s0.w() + rng.uniform(-0.003, 0.003) * h,
            )
        } else {
            Input2d::new(
                rng.uniform(-r.lateral, r.lateral),
                rng.uniform(r.w_min, r.w_max(0.0)),
            )
        };
        let input = Input2d {
            w: input.w.clamp(r.w_min, r.w_max(input.u)),
            ..input
        };
        let Ok(step) = integrate(p, &s0, &input, TangentKind::Consistent) else {
            continue;
        };
        let dev = resolve_deviation(p, &step.state, &input)
            .unwrap_or_else(|e| panic!("{input:?}: the re-solve failed: {e}"));
        assert!(dev <= FIXED_POINT_TOLERANCE, "{input:?}: deviation {dev:e}");
        worst = worst.max(dev);
        checked += 1;
        if rng.unit() < 0.6 {
            s0 = step.state;
        }
    }
    (checked, worst)
}

#[test]
fn every_success_of_a_random_walk_re_solves_to_itself() {
    for name in ["thesis-lrb", "thesis-elastomeric"] {
        let p = BearingParams::preset(name).unwrap();
        let (checked, worst) = walk(&p, 11, 3000);
        println!("{name}: {checked} successes re-solved, largest state deviation {worst:.3e}");
        assert!(checked > 1000, "{name}: only {checked} successes");
    }
}

/// A parameter file and a record (input `u, w`, then the 2-D record) from
/// `tests/data/fixed-point/` (found by the in-project fuzzer).
fn fixed_point_case(name: &str) -> (BearingParams, State<Bearing2d>, Input2d) {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/fixed-point/");
    let read = |ext: &str| std::fs::read_to_string(format!("{dir}{name}.{ext}")).unwrap();
    let p = BearingParams::from_toml_str(&read("toml")).unwrap();
    let v: Vec<f64> = read("record")
        .trim()
        .trim_matches(['[', ']'])
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect();
    let input = Input2d::new(v[0], v[1]);
    (p, State::from_flat(&v).unwrap(), input)
}

#[test]
fn a_record_at_the_round_off_floor_of_its_residual_re_solves_to_itself() {
    // The shear force is 1e5 force scales: the scaled residual cannot fall below ~1e-10.
    let (p, s1, input) = fixed_point_case("large-bearing-pulled-apart");
    let step = integrate(&p, &s1, &input, TangentKind::Consistent).unwrap();
    let dev = resolve_deviation(&p, &s1, &input).unwrap();
    assert!(dev <= 1e-12, "deviation {dev:e}");
    assert!(step.report.residual > 1e-10, "{:e}", step.report.residual);
    let f = s1.shear_force();
    assert!((step.state.shear_force() - f).abs() <= 1e-14 * f.abs());
}

#[test]
fn a_solution_shortening_the_rubber_past_its_thickness_is_out_of_range() {
    // thesis-lrb, Tr = 60 mm: at u = 10 mm the input range reaches w = 70 mm, but the
    // tilt can shorten the bearing by well under a millimetre there, so beyond w = 60 mm
    // the rubber itself would shorten by more than its thickness (the fuzzer found
    // such successes, eps0 = -5.4 at a tilt of 1.5 rad, that did not re-solve).
    let p = thesis();
    let s0 = initial_step::<Bearing2d>(&p).unwrap().state;
    let ok = integrate(&p, &s0, &Input2d::new(10.0, 59.0), TangentKind::Consistent);
    assert!(ok.unwrap().state.unknowns()[4] > -1.0);
    let e = integrate(&p, &s0, &Input2d::new(10.0, 61.0), TangentKind::Consistent).unwrap_err();
    println!("{e}");
    assert!(
        matches!(
            e,
            StepError::OutOfRange {
                field: "eps0",
                min: -1.0,
                ..
            }
        ),
        "{e}"
    );
    assert!(!e.is_recoverable());
}
