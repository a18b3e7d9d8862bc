//! Lead-core heating (`docs/theory.md` §13): the lead's temperature rise over a step,
//! from the heat its hysteresis dissipates and the heat conducted into the steel shims
//! and end plates (Kalpakidis & Constantinou 2009), and the lead's strength at that
//! temperature.
//!
//! Over a step from `(z0, rise0, t0)` by `Δu` in time `Δt`, backward Euler in the
//! temperature (`docs/theory.md` §13.2):
//! `rise1 = (rise0 + q/C_v) / (1 + Δt·c(t1))`, with the heat of the step
//! `q = (1−α)·k·z̄·(Δu − Δz)`, `z̄ = (z0 + z1)/2` (the hysteretic spring's trapezoidal work
//! minus the change of its stored energy: the energy the lead dissipates, exactly),
//! `C_v = ρ_L·c_L·V_L`, and the conduction rate `c(t)` of the closed form (§13.3) at the
//! heating time `t1 = t0 + Δt`. `Δt = 0` is an adiabatic step (no conduction).
//!
//! The strength law `σ_L(T) = σ_L0·φ(T)`: `φ = exp(−E2·(T − T0))` up to the cut-off
//! temperature, then linear to the floor at the melting point (LeadRubberX2's shape).
//! The lead's yield displacement scales with `φ` (its elastic stiffness does not), so its
//! characteristic strength `Qd = (1−α)·k·uy` does.

/// Heating constants of one lead core, in the model's units (converted from the SI
/// constants of the parameter file by [`crate::params`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heating {
    /// Heat capacity of the core `C_v = ρ_L·c_L·V_L` (model energy per °C).
    pub heat_capacity: f64,
    /// Initial (and ambient) temperature `T0` (°C).
    pub initial_temperature: f64,
    /// Strength decay `E2` (1/°C).
    pub decay: f64,
    /// End of the exponential law (°C).
    pub cutoff_temperature: f64,
    /// Melting point (°C): the strength factor reaches its floor there.
    pub melting_temperature: f64,
    /// The strength factor's floor (molten lead).
    pub floor: f64,
    /// Conduction into the steel, `None` for an adiabatic core.
    pub conduction: Option<Conduction>,
}

/// Constants of the Kalpakidis–Constantinou conduction term (`docs/theory.md` §13.3):
/// `c(t) = rate·[1/F(τ) + shim·τ^(−1/3)]`, `τ = diffusivity·t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conduction {
    /// `k_s/(a·ρ_L·c_L·h_L)` (1/s).
    pub rate: f64,
    /// `α_s/a²` (1/s).
    pub diffusivity: f64,
    /// `1.274·t_s/a` (total shim thickness over the core radius).
    pub shim: f64,
}

impl Conduction {
    /// `Δt·c(t1)` (dimensionless); 0 for `Δt = 0`.
    pub fn loss(&self, dt: f64, t1: f64) -> f64 {
        if dt <= 0.0 || t1 <= 0.0 {
            return 0.0;
        }
        let tau = self.diffusivity * t1;
        dt * self.rate * (1.0 / plate_function(tau) + self.shim * tau.powf(-1.0 / 3.0))
    }
}

/// The Kalpakidis–Constantinou `F(τ)` (`docs/theory.md` §13.3), positive for `τ > 0`.
pub fn plate_function(tau: f64) -> f64 {
    use std::f64::consts::PI;
    if tau < 0.6 {
        let q = tau / 4.0;
        2.0 * (tau / PI).sqrt() - tau / PI * (2.0 - q - q * q - 3.75 * q * q * q)
    } else {
        let f = 4.0 * tau;
        8.0 / (3.0 * PI)
            - 1.0 / (2.0 * (PI * tau).sqrt())
                * (1.0 - 1.0 / (12.0 * tau) + 1.0 / (6.0 * f * f) - 1.0 / (12.0 * f * f * f))
    }
}

/// The temperature rise at the end of a step and its partials with respect to the step's
/// heat `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalStep {
    /// `rise1` (°C above `T0`).
    pub rise: f64,
    /// `∂rise1/∂q` (°C per energy unit).
    pub drise_dq: f64,
}

impl Heating {
    /// The rise at the end of a step from `rise0` with heat `q` over `dt` ending at
    /// heating time `t1` (module docs).
    #[inline]
    pub fn step(&self, rise0: f64, q: f64, dt: f64, t1: f64) -> ThermalStep {
        let loss = self.conduction.map_or(0.0, |c| c.loss(dt, t1));
        let keep = 1.0 / (1.0 + loss);
        ThermalStep {
            rise: (rise0 + q / self.heat_capacity) * keep,
            drise_dq: keep / self.heat_capacity,
        }
    }

    /// Which piece of the strength law a rise is on: 0 exponential, 1 linear toward the
    /// melting point, 2 molten (the floor). Kinks lie between the pieces.
    #[inline]
    pub fn strength_piece(&self, rise: f64) -> i8 {
        let t = self.initial_temperature + rise;
        if t <= self.cutoff_temperature {
            0
        } else if t < self.melting_temperature {
            1
        } else {
            2
        }
    }

    /// The strength factor `φ` at a rise above `T0` and `dφ/d rise` (module docs).
    #[inline]
    pub fn strength_factor(&self, rise: f64) -> (f64, f64) {
        let t = self.initial_temperature + rise;
        let expo = |r: f64| (-self.decay * r).exp();
        if t <= self.cutoff_temperature {
            let f = expo(rise);
            return (f, -self.decay * f);
        }
        if t >= self.melting_temperature {
            return (self.floor, 0.0);
        }
        // Linear from φ(T_cut) to the floor at the melting point.
        let f_cut = expo(self.cutoff_temperature - self.initial_temperature);
        let slope = (self.floor - f_cut) / (self.melting_temperature - self.cutoff_temperature);
        (f_cut + slope * (t - self.cutoff_temperature), slope)
    }
}

/// The heat a lead core dissipates over a step, `q = c·z̄·(Δu − Δz)` with
/// `c = (1−α)·k`, and its partials `∂q/∂z1 = c·[(Δu − Δz)/2 − z̄]`, `∂q/∂Δu = c·z̄`, for one
/// component (the 3-D heat is the sum over both).
#[inline]
pub fn step_heat(c: f64, z0: f64, z1: f64, du: f64) -> (f64, f64, f64) {
    let zbar = 0.5 * (z0 + z1);
    let slip = du - (z1 - z0);
    (c * zbar * slip, c * (0.5 * slip - zbar), c * zbar)
}

/// Heating time at the end of a step: the clock starts with the core's first lateral
/// motion (a gravity stage does not start it) and runs with the step's time increment.
#[inline]
pub fn heating_time(t0: f64, rise0: f64, dt: f64, moved: bool) -> f64 {
    if t0 > 0.0 || rise0 != 0.0 || moved {
        t0 + dt
    } else {
        t0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lrb20() -> Heating {
        Heating {
            heat_capacity: 11_200.0 * 130.0 * 1e-3,
            initial_temperature: 20.0,
            decay: 0.0069,
            cutoff_temperature: 250.0,
            melting_temperature: 327.0,
            floor: 0.01,
            conduction: Some(Conduction {
                rate: 50.0 / (0.07 * 11_200.0 * 130.0 * 0.2),
                diffusivity: 1.41e-5 / (0.07 * 0.07),
                shim: 1.274 * 0.07 / 0.07,
            }),
        }
    }

    #[test]
    fn plate_function_is_continuous_at_the_switch_and_grows_like_sqrt_tau() {
        let (a, b) = (plate_function(0.6 - 1e-12), plate_function(0.6 + 1e-12));
        // The two published series differ by ~1e-3 at the switch (their truncations).
        assert!((a - b).abs() < 2e-3, "{a} {b}");
        let t = 1e-6;
        let f = plate_function(t);
        assert!((f / (2.0 * (t / std::f64::consts::PI).sqrt()) - 1.0).abs() < 1e-3);
        assert!(plate_function(100.0) < 8.0 / (3.0 * std::f64::consts::PI));
    }

    #[test]
    fn adiabatic_step_is_heat_over_capacity_and_conduction_only_cools() {
        let h = lrb20();
        let s = h.step(3.0, 100.0, 0.0, 5.0);
        assert_eq!(s.rise, 3.0 + 100.0 / h.heat_capacity);
        let c = h.step(3.0, 0.0, 0.01, 5.0);
        assert!(c.rise < 3.0 && c.rise > 0.0);
        assert_eq!(h.step(0.0, 0.0, 0.01, 0.01).rise, 0.0);
    }

    #[test]
    fn strength_factor_is_continuous_and_its_slope_matches_differences() {
        let h = lrb20();
        for rise in [0.0, 50.0, 229.0, 231.0, 280.0, 306.0, 400.0] {
            let (f, df) = h.strength_factor(rise);
            let e = 1e-6;
            let fd = (h.strength_factor(rise + e).0 - h.strength_factor(rise - e).0) / (2.0 * e);
            assert!((fd - df).abs() < 1e-8, "rise {rise}: {fd} vs {df}");
            assert!(f >= h.floor && f <= 1.0);
        }
        let below = h.strength_factor(230.0 - 1e-9).0;
        let above = h.strength_factor(230.0 + 1e-9).0;
        assert!((below - above).abs() < 1e-9);
        assert_eq!(h.strength_factor(307.0).0, h.floor);
    }

    #[test]
    fn step_heat_partials_match_differences() {
        let (c, z0, z1, du) = (0.4, 3.0, 7.0, 5.0);
        let (_, dz, du_) = step_heat(c, z0, z1, du);
        let e = 1e-6;
        let fz = (step_heat(c, z0, z1 + e, du).0 - step_heat(c, z0, z1 - e, du).0) / (2.0 * e);
        let fu = (step_heat(c, z0, z1, du + e).0 - step_heat(c, z0, z1, du - e).0) / (2.0 * e);
        assert!((fz - dz).abs() < 1e-9 && (fu - du_).abs() < 1e-9);
    }
}
