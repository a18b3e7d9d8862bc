//! The consistent tangent against finite differences from fixed committed states, on a
//! thousand seeded random states per specimen (`docs/theory.md` §6).

use std::sync::Arc;

use lead_rubber::BearingParams;
use lead_rubber::tangent_check::check_random_states_2d;

fn run(preset: &str, lead: bool) {
    let p = Arc::new(BearingParams::preset(preset).unwrap());
    let r = check_random_states_2d(&p, 1000, 20261212).unwrap();
    assert_eq!(r.dropped.failures(), 0, "{:?}", r.dropped);
    let c = r.coverage;
    println!(
        "{preset}: checked {}, skipped near a kink {}, worst relative error {:.3e}\n  coverage {c:?}",
        r.checked, r.skipped_near_kink, r.worst
    );
    if let Some((s, i, chk)) = &r.worst_case {
        println!("  worst at {s:?}\n  trial {i:?}\n  {chk:?}");
    }
    assert!(r.checked >= 950, "too few states checked: {}", r.checked);
    assert!(r.worst < 1e-6, "worst relative error {}", r.worst);
    assert!(c.positive_u > 100 && c.negative_u > 100);
    assert!(c.tension > 50 && c.compression > 50);
    assert!(c.past_critical > 30, "past critical: {}", c.past_critical);
    if lead {
        assert!(
            c.loading > 50 && c.unloading > 50 && c.reloading > 50,
            "{c:?}"
        );
    }
}

#[test]
fn elastomeric_tangent_matches_finite_differences() {
    run("thesis-elastomeric", false);
}

#[test]
fn lrb_tangent_matches_finite_differences() {
    run("thesis-lrb", true);
}

/// A full-scale bearing (Do = 900 mm, within the ranges of docs/theory.md §1, "Sizes of
/// real bearings"): the scaled residual and step sizes must work at a very different size.
#[test]
fn full_scale_lrb_tangent_matches_finite_differences() {
    let p = BearingParams::preset("thesis-lrb")
        .unwrap()
        .with_spec(|s| {
            s.geometry.outer_diameter = 900.0;
            s.geometry.inner_diameter = 180.0;
            s.geometry.rubber_layer_thickness = 8.0;
            s.geometry.rubber_layers = 25;
            s.geometry.shim_thickness = 3.0;
            s.rubber.shear_modulus = 0.4e-3;
            let l = s.lead.as_mut().unwrap();
            l.stiffness = 25.0;
            l.alpha = 0.05;
            l.yield_displacement = 10.0;
        })
        .unwrap();
    let p = Arc::new(p);
    let r = check_random_states_2d(&p, 300, 7).unwrap();
    assert_eq!(r.dropped.failures(), 0, "{:?}", r.dropped);
    println!(
        "full scale: checked {}, skipped {}, worst {:.3e}, {:?}",
        r.checked, r.skipped_near_kink, r.worst, r.coverage
    );
    assert!(r.checked >= 280);
    assert!(r.worst < 1e-6, "worst relative error {}", r.worst);
}

/// Other Bouc–Wen shapes: a non-integer exponent (the `powf` path), `n = 1`, and the
/// Park–Wen symmetric choice β = γ = 0.5 (linear unloading).
#[test]
fn other_bouc_wen_shapes_have_consistent_tangents() {
    for (n, beta, gamma) in [
        (1.5, 0.1, 0.9),
        (1.0, 0.1, 0.9),
        (2.0, 0.5, 0.5),
        (3.0, 0.25, 0.75),
    ] {
        let p = BearingParams::preset("thesis-lrb")
            .unwrap()
            .with_spec(|s| {
                let l = s.lead.as_mut().unwrap();
                l.exponent = n;
                l.beta = beta;
                l.gamma = gamma;
            })
            .unwrap();
        let r = check_random_states_2d(&Arc::new(p), 200, 3).unwrap();
        assert_eq!(r.dropped.failures(), 0, "{:?}", r.dropped);
        println!(
            "n = {n}, beta = {beta}, gamma = {gamma}: checked {}, skipped {}, worst {:.3e}",
            r.checked, r.skipped_near_kink, r.worst
        );
        if let Some((s, i, c)) = &r.worst_case {
            println!("  worst at {s:?}\n  trial {i:?}\n  {c:?}");
        }
        assert!(r.checked >= 180);
        assert!(r.worst < 1e-6, "n = {n}: worst {}", r.worst);
    }
}

/// The springs with memory (the defaults: Kumar's envelope, damage 0.5) on states that
/// include cavitated, damaged, unloading and reloading springs and deep tension: the
/// random states pull the plates apart one sample in three.
#[test]
fn tangent_matches_finite_differences_with_cavitated_and_damaged_springs() {
    for name in ["thesis-lrb", "thesis-elastomeric"] {
        let p = BearingParams::preset(name)
            .unwrap()
            .with_spec(|s| {
                s.rubber.tension_envelope = lead_rubber::params::TensionEnvelope::Kumar;
                s.rubber.tension_damage = 0.5;
            })
            .unwrap();
        let p = Arc::new(p);
        let r = check_random_states_2d(&p, 2400, 11).unwrap();
        assert_eq!(r.dropped.failures(), 0, "{:?}", r.dropped);
        println!(
            "{name} 2-D with memory: checked {}, skipped {}, worst {:.3e}, {:?}",
            r.checked, r.skipped_near_kink, r.worst, r.coverage
        );
        let c = r.coverage;
        assert!(r.checked >= 2000, "{name}: only {} checked", r.checked);
        assert!(r.worst < 1e-6, "{name}: worst relative error {}", r.worst);
        assert!(
            c.cavitated > 300 && c.damaged > 100 && c.deep_tension > 50,
            "{name}: {c:?}"
        );
    }
}
