//! Time integration against closed-form solutions, with the linear elastic stand-in
//! bearing: the Newmark (average acceleration) period of free vibration, an
//! independent scalar Newmark recurrence, and the exact response to a piecewise-linear
//! ground acceleration.

mod common;

use common::{model_from, peak, record, run_for};
use lrb_solver::GroundMotion;
use lrb_solver::ground_motion::G_MM_S2;

/// A rigid mass on `n` linear bearings, rocking restrained: one horizontal DOF per
/// direction, `T = 2π·√(m/(n·kh))`.
fn rigid_on_linear(dim: u32, kh: f64) -> String {
    let (plan, pos) = if dim == 2 {
        ("plan = 20000.0", "x = [-8000.0, -2000.0, 2000.0, 8000.0]")
    } else {
        (
            "plan = [20000.0, 20000.0]",
            "x = [-8000.0, 8000.0]\ny = [-8000.0, 8000.0]",
        )
    };
    format!(
        r#"
dimension = {dim}
{plan}
[base]
weight = 4000.0
rocking = false
[rigid_superstructure]
weight = 16000.0
height = 10000.0
[[bearings]]
linear = {{ horizontal_stiffness = {kh}, vertical_stiffness = 2000.0 }}
{pos}
[damping]
kind = "none"
"#
    )
}

/// A half-sine acceleration pulse, then silence.
fn pulse(dt: f64, n: usize) -> GroundMotion {
    let np = 20;
    let accel = (0..n)
        .map(|i| {
            if i <= np {
                0.1 * G_MM_S2 * (std::f64::consts::PI * i as f64 / np as f64).sin()
            } else {
                0.0
            }
        })
        .collect();
    GroundMotion::from_samples("pulse", dt, accel)
}

/// Mean period from the upward zero crossings after `t0`.
fn period(t: &[f64], u: &[f64], t0: f64) -> f64 {
    let mut crossings = Vec::new();
    for i in 1..u.len() {
        if t[i] > t0 && u[i - 1] < 0.0 && u[i] >= 0.0 {
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * (-u[i - 1]) / (u[i] - u[i - 1]));
        }
    }
    assert!(crossings.len() >= 4, "too few cycles");
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

#[test]
fn free_vibration_period_is_newmarks() {
    let kh = 2.5;
    let dt = 0.01;
    for dim in [2, 3] {
        let mut model = model_from(&rigid_on_linear(dim, kh));
        let n_b = model.bearings.len() as f64;
        let m = model.total_mass();
        let omega = (n_b * kh / m).sqrt();
        let exact = 2.0 * std::f64::consts::PI / omega;
        // Average acceleration: tan(Ω/2) = ω·dt/2, so the discrete period is 2π·dt/Ω.
        let newmark = 2.0 * std::f64::consts::PI * dt / (2.0 * (omega * dt / 2.0).atan());
        let motions: Vec<GroundMotion> = (0..dim - 1).map(|_| pulse(dt, 3001)).collect();
        let r = run_for(&mut model, &motions, 1.0, 30.0);
        let t = &r.time;
        for d in 0..(dim as usize - 1) {
            let u: Vec<f64> = r.base.iter().map(|b| b[d]).collect();
            let tp = period(t, &u, 1.0);
            eprintln!(
                "{dim}-D dir {d}: exact T = {exact:.6} s, Newmark T = {newmark:.6} s, measured {tp:.6} s"
            );
            assert!(
                (tp - newmark).abs() < 2e-5 * newmark,
                "{dim}-D: period {tp} vs Newmark {newmark}"
            );
            assert!((tp - exact).abs() < 1e-3 * exact, "{tp} vs {exact}");
            // Undamped: the amplitude neither grows nor decays (average acceleration).
            let late = peak(u.iter().copied().skip(2000));
            let early = peak(u.iter().copied().skip(300).take(700));
            assert!((late - early).abs() < 2e-3 * early, "{early} vs {late}");
        }
    }
}

/// Scalar Newmark average acceleration for `u'' + ω²u = −a_g`, from rest.
fn scalar_newmark(omega: f64, dt: f64, ag: &[f64]) -> Vec<f64> {
    let (mut u, mut v, mut a) = (0.0, 0.0, -ag[0]);
    let mut out = vec![0.0];
    let keff = omega * omega + 4.0 / (dt * dt);
    for &g in &ag[1..] {
        let rhs = -g + 4.0 / (dt * dt) * u + 4.0 / dt * v + a;
        let un = rhs / keff;
        let an = 4.0 / (dt * dt) * (un - u) - 4.0 / dt * v - a;
        v += 0.5 * dt * (a + an);
        u = un;
        a = an;
        out.push(u);
    }
    out
}

/// Exact response of `u'' + ω²u = −a_g` with `a_g` linear between samples (from rest).
fn exact_piecewise_linear(omega: f64, dt: f64, ag: &[f64]) -> Vec<f64> {
    let (mut u, mut v) = (0.0f64, 0.0f64);
    let mut out = vec![0.0];
    let w2 = omega * omega;
    let (c, s) = ((omega * dt).cos(), (omega * dt).sin());
    for k in 1..ag.len() {
        let (p0, p1) = (-ag[k - 1], -ag[k]);
        let slope = (p1 - p0) / dt;
        let a = u - p0 / w2;
        let b = (v - slope / w2) / omega;
        u = a * c + b * s + p1 / w2;
        v = omega * (-a * s + b * c) + slope / w2;
        out.push(u);
    }
    out
}

#[test]
fn linear_sdof_under_a_record_matches_independent_solutions() {
    let kh = 2.5;
    let mut model = model_from(&rigid_on_linear(2, kh));
    let omega = (model.bearings.len() as f64 * kh / model.total_mass()).sqrt();
    let rec = record("FF01a");
    let duration = 12.0;
    let r = run_for(&mut model, &rec[..1], 1.0, duration);
    let n = r.time.len();
    let ag: Vec<f64> = r.ground.iter().map(|g| g[0]).collect();
    let u: Vec<f64> = r.base.iter().map(|b| b[0]).collect();
    let dt = rec[0].dt;
    let nm = scalar_newmark(omega, dt, &ag);
    let ex = exact_piecewise_linear(omega, dt, &ag);
    let pk = peak(u.iter().copied());
    let err_nm = peak((0..n).map(|i| u[i] - nm[i]));
    let err_ex = peak((0..n).map(|i| u[i] - ex[i]));
    eprintln!(
        "linear SDOF, T = {:.3} s, FF01a 12 s: peak {pk:.3} mm; max |solver - scalar Newmark| = {err_nm:.3e} mm, \
         max |solver - exact| = {err_ex:.3e} mm",
        2.0 * std::f64::consts::PI / omega
    );
    assert!(err_nm < 1e-9 * pk, "vs scalar Newmark: {err_nm}");
    // Average acceleration's period error is (ω·dt)²/12 ≈ 8e-5 here; the phase drift over
    // a few cycles keeps the difference well under 1 % of the peak.
    assert!(err_ex < 5e-3 * pk, "vs exact: {err_ex} of {pk}");
}
