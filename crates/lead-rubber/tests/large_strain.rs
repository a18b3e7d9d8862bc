//! The large-strain rubber law (`docs/theory.md` §3.1): its consistent tangent against
//! finite differences on random states that reach 300–450 % shear strain, in 2-D and 3-D,
//! and what it changes in the force against the thesis law.

use std::sync::Arc;

use lead_rubber::params::LargeStrainSpec;
use lead_rubber::tangent_check::{RandomCheck, check_random_states_2d, check_random_states_3d};
use lead_rubber::{Bearing2d, BearingParams, Input2d, TangentKind, initial_step, integrate};

/// The full-scale bearing shipped as an example (Do = 900 mm, Tr = 200 mm, G = 0.4 MPa)
/// and the thesis LRB, both with the large-strain law at its defaults.
fn specimens() -> Vec<(&'static str, Arc<BearingParams>)> {
    let text = include_str!("../../../docs/examples/full-scale-lrb.toml");
    let with_law = |p: BearingParams| {
        Arc::new(
            p.with_spec(|s| s.rubber.large_strain = Some(LargeStrainSpec::default()))
                .unwrap(),
        )
    };
    vec![
        (
            "full-scale-lrb-900",
            with_law(BearingParams::from_toml_str(text).unwrap()),
        ),
        (
            "thesis-lrb",
            with_law(BearingParams::preset("thesis-lrb").unwrap()),
        ),
    ]
}

/// Prints `r` and asserts what both geometries must show: no failed sample, at least
/// 2 000 checked, the worst relative error below 1e-6, and on the full-scale bearing at
/// least 200 checked states at 300 % or more.
fn assert_tangent_check<S, I, C>(name: &str, r: &RandomCheck<S, I, C>) {
    println!(
        "{name}: checked {}, skipped near a kink {}, dropped {:?}, worst {:.3e}\n  {:?}",
        r.checked, r.skipped_near_kink, r.dropped, r.worst, r.coverage
    );
    assert_eq!(r.dropped.failures(), 0, "{name}: {:?}", r.dropped);
    assert!(r.checked >= 2000, "{name}: only {} checked", r.checked);
    assert!(r.worst < 1e-6, "{name}: worst relative error {}", r.worst);
    if name.starts_with("full-scale") {
        assert!(
            r.coverage.large_strain >= 200,
            "{name}: {} states at >= 300 %",
            r.coverage.large_strain
        );
    }
}

#[test]
fn large_strain_law_tangent_matches_finite_differences_in_2d_past_300_percent() {
    for (name, p) in specimens() {
        assert_tangent_check(name, &check_random_states_2d(&p, 2200, 19).unwrap());
    }
}

#[test]
fn large_strain_law_tangent_matches_finite_differences_in_3d_past_300_percent() {
    for (name, p) in specimens() {
        assert_tangent_check(name, &check_random_states_3d(&p, 2200, 23).unwrap());
    }
}

/// With the lead and P-Δ out of the way (no lead, `w` = 0 so P ≈ 0, small tilt), the
/// lateral force at strain `γ` is `G0·g(γ)·Ab/Tr·u` to within the column's geometry: the
/// law's stiffening past 250 % reaches the element's force, and `G0` is the modulus at 100 %.
#[test]
fn large_strain_law_reaches_the_force_nominal_at_100_percent_and_stiffening_at_400() {
    let base =
        BearingParams::from_toml_str(include_str!("../../../docs/examples/full-scale-lrb.toml"))
            .unwrap()
            .with_spec(|s| s.lead = None)
            .unwrap();
    let tr = base.derived().rubber_thickness;
    let k_nominal = base.spec().rubber.shear_modulus * base.derived().bonded_area / tr;
    let large = base
        .with_spec(|s| s.rubber.large_strain = Some(LargeStrainSpec::default()))
        .unwrap();
    let secant = |p: &BearingParams, gamma: f64| {
        let mut s = initial_step::<Bearing2d>(p).unwrap().state;
        let n = 200;
        let mut f = 0.0;
        for i in 1..=n {
            let u = gamma * tr * i as f64 / n as f64;
            let step = integrate(p, &s, &Input2d::new(u, 0.0), TangentKind::Consistent).unwrap();
            f = step.forces.shear;
            s = step.state;
        }
        f / (gamma * tr) / k_nominal
    };
    let law = LargeStrainSpec::default().law();
    for gamma in [1.0, 2.0, 3.5, 4.0] {
        let (thesis, large) = (secant(&base, gamma), secant(&large, gamma));
        let g = law.factor(gamma).0;
        println!(
            "gamma {gamma}: secant/nominal thesis {thesis:.4}, large-strain {large:.4}, g {g:.4}"
        );
        assert!(
            (large / g - 1.0).abs() < 0.02,
            "gamma {gamma}: {large} vs g = {g}"
        );
    }
    assert!(secant(&large, 4.0) > 1.3 * secant(&base, 4.0));
}

/// Bad coefficients are refused naming the field and its limit; a combination that could
/// take the modulus to zero is refused too.
#[test]
fn bad_large_strain_coefficients_are_refused_naming_the_field() {
    let base = include_str!("../../../docs/examples/full-scale-lrb.toml")
        .replace("shear_softening = 0.25\n", "");
    let with = |table: &str| {
        let text = base.replace(
            "\n[section]",
            &format!("\n[rubber.large_strain]\n{table}\n[section]"),
        );
        BearingParams::from_toml_str(&text)
    };
    assert!(with("").is_ok());
    for (table, field, limit) in [
        (
            "softening = -0.1",
            "rubber.large_strain.softening",
            "0 <= a <= 10",
        ),
        (
            "softening_strain = 0.0",
            "rubber.large_strain.softening_strain",
            "0.01 <= gamma_a",
        ),
        (
            "stiffening = 2.0",
            "rubber.large_strain.stiffening",
            "0 <= b <= 1",
        ),
        (
            "exponent = 1.0",
            "rubber.large_strain.exponent",
            "2 <= m <= 8",
        ),
        ("exponent = nan", "rubber.large_strain.exponent", ""),
        (
            "softening = 9.0\nsoftening_strain = 5.0",
            "rubber.large_strain.softening",
            "> 0.05",
        ),
    ] {
        let msg = with(table).unwrap_err().to_string();
        assert!(msg.contains(field) && msg.contains(limit), "{table}: {msg}");
    }
    let msg = with("stiffnes = 0.1").unwrap_err().to_string();
    assert!(msg.contains("stiffnes"), "{msg}");
}
