//! Reproduction of the thesis (Lalwani 2017, Tables 5-1 and 5-2; docs/validation.md §1) and
//! the two-spring small-displacement oracle (docs/theory.md §6, docs/validation.md §2).

use std::sync::Arc;

use lead_rubber::BearingParams;
use lead_rubber::drivers::{
    AxialControl, THESIS_AXIAL_LOADS, monotonic_sweep, trial_at_axial_load,
};
use lead_rubber::element::BasicElement2d;

/// The thesis's critical-point tables, the one copy in the repository.
const THESIS_TABLE: &str = include_str!("../../../docs/data/thesis-critical-points.csv");

/// `(P kN, Fcr kN, ucr mm)` of the thesis model's column for `preset`, for the loads where
/// the thesis reports a critical point (all but P = 0).
fn thesis_model(preset: &str) -> Vec<(f64, f64, f64)> {
    let mut rows = THESIS_TABLE
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'));
    assert_eq!(
        rows.next(),
        Some("preset,P_kN,experiment_Fcr_kN,experiment_ucr_mm,model_Fcr_kN,model_ucr_mm")
    );
    let table: Vec<(f64, f64, f64)> = rows
        .map(|l| l.split(',').map(str::trim).collect::<Vec<_>>())
        .filter(|c| c[0] == preset && !c[4].is_empty())
        .map(|c| {
            let num = |s: &str| s.parse::<f64>().unwrap_or_else(|e| panic!("{s:?}: {e}"));
            (num(c[1]), num(c[4]), num(c[5]))
        })
        .collect();
    assert_eq!(table.len(), 4, "{preset}: {table:?}");
    table
}

fn check_critical_points(preset: &str, table: &[(f64, f64, f64)]) {
    let p = Arc::new(BearingParams::preset(preset).unwrap());
    for &(load, fcr, ucr) in table {
        let (_, cp) = monotonic_sweep(&p, load, 150.0, 1.0).unwrap();
        let cp = cp.unwrap_or_else(|| panic!("{preset}: no critical point at P = {load}"));
        let f_tol = (0.05 * fcr).max(0.15);
        println!(
            "{preset} P = {load}: Fcr {:.3} (thesis {fcr}), ucr {:.2} (thesis {ucr})",
            cp.force, cp.u
        );
        assert!(
            (cp.force - fcr).abs() <= f_tol,
            "{preset} P = {load}: Fcr {} vs thesis {fcr} (tolerance {f_tol})",
            cp.force
        );
        assert!(
            (cp.u - ucr).abs() <= 5.0,
            "{preset} P = {load}: ucr {} vs thesis {ucr}",
            cp.u
        );
    }
    let (recs, cp) = monotonic_sweep(&p, 0.0, 150.0, 1.0).unwrap();
    assert!(cp.is_none(), "{preset}: critical point at P = 0: {cp:?}");
    assert!(recs.iter().all(|r| r.lateral_stiffness() > 0.0));
}

#[test]
fn elastomeric_critical_points_match_table_5_1() {
    check_critical_points("thesis-elastomeric", &thesis_model("thesis-elastomeric"));
}

#[test]
fn lrb_critical_points_match_table_5_2() {
    check_critical_points("thesis-lrb", &thesis_model("thesis-lrb"));
}

/// Lateral stiffness at constant axial load at `u = 0`, from the condensed tangent.
fn small_u_stiffness(p: &Arc<BearingParams>, load: f64) -> (f64, f64) {
    let mut el = BasicElement2d::new(p.clone()).unwrap();
    trial_at_axial_load(&mut el, 0.0, load, &AxialControl::default()).unwrap();
    let t = el.basic_tangent();
    let vp = load * p.derived().axial_flexibility;
    (
        t.lateral_stiffness_at_constant_axial_load(),
        p.derived().height - vp,
    )
}

/// Koh–Kelly two-spring lateral stiffness (docs/theory.md §6), with a lead core of initial
/// stiffness `k` in parallel (linearising R1–R3 with `F_L = k·u` adds `k·kθ` to the
/// numerator; `k = 0` is the formula as printed).
fn two_spring(ks: f64, kt: f64, h: f64, load: f64, k_lead: f64) -> f64 {
    (ks * kt + k_lead * kt - load * ks * h - load * load) / (kt + ks * h * h + load * h)
}

#[test]
fn small_displacement_stiffness_matches_two_spring_model() {
    let mut worst = 0.0f64;
    for preset in ["thesis-elastomeric", "thesis-lrb"] {
        let base = BearingParams::preset(preset).unwrap();
        // Linear shear spring (c = 0); with and without the lead core.
        let with_lead = Arc::new(base.with_spec(|s| s.rubber.shear_softening = 0.0).unwrap());
        let rubber_only = Arc::new(
            base.with_spec(|s| {
                s.rubber.shear_softening = 0.0;
                s.lead = None;
            })
            .unwrap(),
        );
        for params in [&with_lead, &rubber_only] {
            let d = params.derived();
            let k_lead = params.lead().map_or(0.0, |l| l.stiffness);
            for &load in &THESIS_AXIAL_LOADS {
                let (k, h) = small_u_stiffness(params, load);
                let expected =
                    two_spring(d.shear_stiffness, d.rotational_stiffness, h, load, k_lead);
                let rel = (k - expected).abs() / expected.abs();
                println!(
                    "{preset} lead={} P={load}: K {k:.6} two-spring {expected:.6} ({rel:.1e})",
                    k_lead > 0.0
                );
                // Measured agreement: 8.5e-16 at worst (round-off: at u = 0 the local
                // equations are linear in the lateral perturbation); 1e-13 leaves a
                // margin of about 100 for other platforms' round-off.
                worst = worst.max(rel);
                assert!(
                    rel < 1e-13,
                    "{preset} P = {load}: {k} vs {expected} ({rel:.2e})"
                );
            }
            // And the critical load where K_H vanishes (≈ 439 kN elastomeric at h = H; a
            // little higher with h = h'(P)): root of the formula by bisection.
            if k_lead == 0.0 {
                let kh = |load: f64| {
                    let h = d.height - load * d.axial_flexibility;
                    two_spring(d.shear_stiffness, d.rotational_stiffness, h, load, 0.0)
                };
                let (mut lo, mut hi) = (0.5 * d.critical_load, 1.5 * d.critical_load);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if kh(mid) > 0.0 { lo = mid } else { hi = mid }
                }
                let pcr = 0.5 * (lo + hi);
                println!("{preset}: P_cr {pcr:.2} kN (h = H: {:.2})", d.critical_load);
                let (k, _) = small_u_stiffness(params, 0.999 * pcr);
                let (k2, _) = small_u_stiffness(params, 1.001 * pcr);
                assert!(
                    k > 0.0 && k2 < 0.0,
                    "{preset}: K_H does not vanish at P_cr = {pcr}"
                );
            }
        }
    }
    println!("worst relative difference from the two-spring formula: {worst:.1e}");
}
