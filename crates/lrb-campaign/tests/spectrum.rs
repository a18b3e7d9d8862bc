//! The response spectrum against closed-form SDOF solutions, and the intensity measures
//! built on it.

use std::f64::consts::PI;

use lrb_campaign::im::IntensityMeasure;
use lrb_campaign::records::Record;
use lrb_campaign::spectrum::{displacement_history, pseudo_acceleration};
use lrb_solver::GroundMotion;
use lrb_solver::ground_motion::G_MM_S2;

/// Exact response of `ü + 2ζωu̇ + ω²u = −A sin(Ωt)` from rest (steady state plus the
/// free vibration that meets the initial conditions).
fn harmonic_exact(t: f64, omega: f64, zeta: f64, a: f64, big: f64) -> f64 {
    let (w2, o2) = (omega * omega, big * big);
    let det = (w2 - o2).powi(2) + (2.0 * zeta * omega * big).powi(2);
    let c = -a * (w2 - o2) / det;
    let d = a * 2.0 * zeta * omega * big / det;
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let e = -d;
    let f = (zeta * omega * e - c * big) / wd;
    c * (big * t).sin()
        + d * (big * t).cos()
        + (-zeta * omega * t).exp() * (e * (wd * t).cos() + f * (wd * t).sin())
}

/// Harmonic input sampled at 2e-4 s: the piecewise-linear reading of the sine differs
/// from it by a relative (Ω·dt)²/12 ≈ 2e-7, so the response must match the closed form
/// to 1e-6 of its peak — and the spectral acceleration likewise.
#[test]
fn harmonic_response_matches_the_closed_form_to_1e_6() {
    let (period, zeta, a, dt): (f64, f64, f64, f64) = (1.0, 0.05, 1000.0, 2e-4);
    let (omega, big) = (2.0 * PI / period, 2.0 * PI / 1.6);
    let n = 50_001;
    let accel: Vec<f64> = (0..n).map(|i| a * (big * i as f64 * dt).sin()).collect();
    let u = displacement_history(&accel, dt, period, zeta);
    let exact: Vec<f64> = (0..n)
        .map(|i| harmonic_exact(i as f64 * dt, omega, zeta, a, big))
        .collect();
    let peak = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = u
        .iter()
        .zip(&exact)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(err / peak < 1e-6, "relative error {:.3e}", err / peak);
    let sa = pseudo_acceleration(&accel, dt, period, zeta);
    let sa_exact = omega * omega * peak;
    assert!(
        ((sa - sa_exact) / sa_exact).abs() < 1e-6,
        "Sa {sa} vs {sa_exact}"
    );
    eprintln!("harmonic: max error {:.2e} of the peak", err / peak);
}

/// A constant acceleration is linear between samples, so the recurrence is exact (to
/// round-off) even at a coarse step; with `dt > T/20` the peak is taken on the grid
/// subdivided to `dt/4` here, where the exact solution is evaluated too.
#[test]
fn constant_input_is_integrated_exactly_and_the_peak_sampled_finely() {
    let (period, zeta, c, dt): (f64, f64, f64, f64) = (0.5, 0.05, 2000.0, 0.1);
    let omega = 2.0 * PI / period;
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let exact = |t: f64| {
        -c / (omega * omega)
            * (1.0
                - (-zeta * omega * t).exp()
                    * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin()))
    };
    let accel = vec![c; 31];
    let u = displacement_history(&accel, dt, period, zeta);
    for (i, x) in u.iter().enumerate() {
        assert!(
            (x - exact(i as f64 * dt)).abs() < 1e-10 * c / (omega * omega),
            "step {i}"
        );
    }
    let fine = (0..=120)
        .map(|k| exact(k as f64 * dt / 4.0).abs())
        .fold(0.0, f64::max);
    let coarse = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let sa = pseudo_acceleration(&accel, dt, period, zeta);
    assert!((sa - omega * omega * fine).abs() < 1e-9 * sa, "{sa}");
    assert!(fine > coarse * 1.01, "the subdivision should matter here");
}

fn record(id: &str, comps: Vec<GroundMotion>) -> Record {
    Record {
        id: id.into(),
        components: comps,
    }
}

#[test]
fn pair_measures_are_geometric_means_and_scales_use_the_p695_factor() {
    let dt = 0.01;
    let wave = |amp: f64| -> Vec<f64> {
        (0..2000)
            .map(|i| amp * (2.0 * PI * i as f64 * dt / 0.7).sin())
            .collect()
    };
    let mut a = GroundMotion::from_samples("Xa", dt, wave(1000.0));
    let mut b = GroundMotion::from_samples("Xb", dt, wave(3000.0));
    let im = IntensityMeasure::Sa {
        period: 1.5,
        source: "test".into(),
    };
    let sa = |m: &GroundMotion| pseudo_acceleration(&m.accel, dt, 1.5, 0.05) / G_MM_S2;
    let pair = record("X", vec![a.clone(), b.clone()]);
    let gm = im.unit_value(&pair).unwrap();
    assert!((gm - (sa(&a) * sa(&b)).sqrt()).abs() < 1e-15 * gm);
    // Linear: three times the smaller component alone.
    assert!((sa(&b) / sa(&a) - 3.0).abs() < 1e-12);
    assert_eq!(IntensityMeasure::Scale.unit_value(&pair).unwrap(), 1.0);
    let e = IntensityMeasure::P695.unit_value(&pair).unwrap_err();
    assert!(e.to_string().contains("normalization factor"), "{e}");
    a.normalization_factor = Some(0.8);
    b.normalization_factor = Some(0.8);
    let u = IntensityMeasure::P695
        .unit_value(&record("X", vec![a, b]))
        .unwrap();
    assert!((u - 1.25).abs() < 1e-15);
}
