//! Elastic response spectra: the pseudo-spectral acceleration `Sa(T, ζ) = ω²·max|u|`
//! of a linear SDOF oscillator `ü + 2ζωu̇ + ω²u = −a_g(t)` at rest at `t = 0`.
//!
//! The ground acceleration is taken as linear between samples — the same reading the
//! structural solver uses (`GroundMotion::at`) — and the oscillator is integrated
//! exactly for such an input (the piecewise-exact recurrence of Nigam & Jennings,
//! 1969, in the form of Chopra, *Dynamics of Structures*, §5.2). The peak is taken over
//! the sample times, each interval divided so that the step is at most `T/20` (the
//! subdivision is exact too: the input stays linear in each part), over the record's
//! duration only (what the building analysis covers).

/// Default damping ratio of the intensity measure: 5 %.
pub const DAMPING: f64 = 0.05;

/// Sub-steps per period at least (the peak is sampled at `dt ≤ T/20`).
const STEPS_PER_PERIOD: f64 = 20.0;

/// Coefficients of the exact step `[u, v]_{i+1} = A·[u, v]_i + b_i·p_i + b_{i+1}·p_{i+1}`
/// for an input `p = −a_g` linear over the step.
#[derive(Debug, Clone, Copy)]
struct Step {
    a: [[f64; 2]; 2],
    c: [f64; 2],
    d: [f64; 2],
}

impl Step {
    /// The recurrence of Chopra (Table 5.2.1) for unit mass, stiffness `ω²`.
    fn new(omega: f64, zeta: f64, h: f64) -> Self {
        let k = omega * omega;
        let s = (1.0 - zeta * zeta).sqrt();
        let wd = omega * s;
        let e = (-zeta * omega * h).exp();
        let (sn, cs) = (wd * h).sin_cos();
        let r = zeta / s;
        let zw = 2.0 * zeta / (omega * h);
        Step {
            a: [
                [e * (r * sn + cs), e * sn / wd],
                [-e * omega / s * sn, e * (cs - r * sn)],
            ],
            c: [
                (zw + e * (((1.0 - 2.0 * zeta * zeta) / (wd * h) - r) * sn - (1.0 + zw) * cs)) / k,
                (-1.0 / h + e * ((omega / s + zeta / (h * s)) * sn + cs / h)) / k,
            ],
            d: [
                (1.0 - zw + e * ((2.0 * zeta * zeta - 1.0) / (wd * h) * sn + zw * cs)) / k,
                (1.0 - e * (r * sn + cs)) / (k * h),
            ],
        }
    }

    fn apply(&self, x: [f64; 2], p0: f64, p1: f64) -> [f64; 2] {
        let a = &self.a;
        [
            a[0][0] * x[0] + a[0][1] * x[1] + self.c[0] * p0 + self.d[0] * p1,
            a[1][0] * x[0] + a[1][1] * x[1] + self.c[1] * p0 + self.d[1] * p1,
        ]
    }
}

/// Relative displacement history `u(t_i)` of the oscillator of period `period` and
/// damping `zeta` under `accel` (samples at `i·dt`), one value per sample.
pub fn displacement_history(accel: &[f64], dt: f64, period: f64, zeta: f64) -> Vec<f64> {
    let omega = 2.0 * std::f64::consts::PI / period;
    let step = Step::new(omega, zeta, dt);
    let mut x = [0.0, 0.0];
    let mut out = Vec::with_capacity(accel.len());
    out.push(0.0);
    for w in accel.windows(2) {
        x = step.apply(x, -w[0], -w[1]);
        out.push(x[0]);
    }
    out
}

/// Peak `|u|` of the oscillator over the record, sampled at steps `≤ T/20`.
pub fn peak_displacement(accel: &[f64], dt: f64, period: f64, zeta: f64) -> f64 {
    let omega = 2.0 * std::f64::consts::PI / period;
    let m = (dt * STEPS_PER_PERIOD / period).ceil().max(1.0);
    let h = dt / m;
    let step = Step::new(omega, zeta, h);
    let mut x = [0.0, 0.0];
    let mut peak = 0.0f64;
    for w in accel.windows(2) {
        for j in 0..m as usize {
            let f0 = j as f64 / m;
            let f1 = (j + 1) as f64 / m;
            let p0 = -(w[0] + (w[1] - w[0]) * f0);
            let p1 = -(w[0] + (w[1] - w[0]) * f1);
            x = step.apply(x, p0, p1);
            peak = peak.max(x[0].abs());
        }
    }
    peak
}

/// Pseudo-spectral acceleration `ω²·max|u|`, in the units of `accel`.
pub fn pseudo_acceleration(accel: &[f64], dt: f64, period: f64, zeta: f64) -> f64 {
    let omega = 2.0 * std::f64::consts::PI / period;
    omega * omega * peak_displacement(accel, dt, period, zeta)
}
