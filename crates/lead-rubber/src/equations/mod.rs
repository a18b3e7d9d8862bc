//! The bearing equations `R(X; d) = 0` with their analytic Jacobians, written once per
//! geometry and used by both the local Newton solve and the static condensation:
//! the 2-D bearing ([`bearing2d`], 7 unknowns, `docs/theory.md` §4) and the 3-D bearing
//! ([`bearing3d`], 12 unknowns, §9). Each is a [`crate::solve::LocalSystem`].
//!
//! The unknowns include the centroidal strain `ε0` of the vertical springs (tension
//! positive), not the axial force: `P = −N(ε0, φ)` follows from the section explicitly, so
//! every axial deformation — compression, cavitation, post-cavitation tension — has a
//! solution (`docs/theory.md` §4).

pub mod bearing2d;
pub mod bearing3d;
pub(crate) mod lead;

pub use crate::physics::section::SpringHistory;

use crate::error::StepError;
use crate::params::BearingParams;
use crate::physics::heating::{Heating, heating_time};
use crate::physics::section::SectionResponse;

/// Committed history of a bearing: the lead core's `u0`, `z0` (`L`: `f64` in 2-D,
/// `Vector2<f64>` in 3-D), the springs' memory and the core's thermal state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct History<'h, L> {
    /// Committed lateral deformation.
    pub u0: L,
    /// Committed Bouc–Wen variable.
    pub z0: L,
    /// The springs' (2-D) or fibres' (3-D) largest tensile strains.
    pub springs: SpringHistory<'h>,
    /// The lead core's committed temperature and the step's time increment.
    pub thermal: ThermalHistory,
}

/// Model data of a linearization, the same for both geometries: the section response
/// and the lead core's branch (used by the outputs and to recognise kinks).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Extra {
    /// `N`, the moment(s) and their partials at `(ε0, tilt)`.
    pub section: SectionResponse,
    /// Bouc–Wen branch `sgn(z·Δu)` (0 without lead).
    pub lead_branch: i8,
    /// The pieces of the lead's strength law (kinks between them): `4·heating piece +
    /// axial piece` (axial 1: floored), 0 for a core of constant strength.
    pub lead_strength: i8,
}

impl Extra {
    /// The axial force `P = −N` (compression positive).
    pub fn axial_force(&self) -> f64 {
        -self.section.n
    }

    /// The smooth piece of the equations this point is on: the section's regime and the
    /// axial regime (the `P⁺` of R1, the pieces of `v_p`).
    pub fn kink(&self, p: &BearingParams) -> ((i32, i32), i8) {
        (self.section.regime, axial_regime(p, self.axial_force()))
    }
}

/// The committed thermal state of a lead core and the step's time increment
/// (`docs/theory.md` §13): all zero for a core without heating.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThermalHistory {
    /// Committed temperature rise above the initial temperature (°C).
    pub rise0: f64,
    /// Committed heating time (s).
    pub t0: f64,
    /// The step's time increment (s; 0: adiabatic).
    pub dt: f64,
}

/// The axial-load factor `π(P)` of a core's strength (`docs/theory.md` §14), `dπ/dP`,
/// and 1 where the factor is floored (a kink); `(1, 0, 0)` for a core independent of
/// `P`.
#[inline]
pub(crate) fn axial_factor(p: &BearingParams, axial: f64) -> (f64, f64, i8) {
    match p.lead_axial() {
        Some(a) => {
            let (f, df) = a.factor(axial);
            (f, df, i8::from(df == 0.0))
        }
        None => (1.0, 0.0, 0),
    }
}

/// The end of a heated step (`docs/theory.md` §13.2) for the step's heat `q`: the rise,
/// the heating time, the strength factor `φ` and `dφ/dq`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatedStep {
    /// Temperature rise at the end of the step (°C).
    pub rise: f64,
    /// Heating time at the end of the step (s).
    pub time: f64,
    /// Strength factor `φ(rise)`.
    pub factor: f64,
    /// `dφ/dq` through the rise.
    pub dfactor_dq: f64,
    /// The piece of the strength law (`Heating::strength_piece`).
    pub piece: i8,
}

impl HeatedStep {
    /// The step from `th` with heat `q`; `moved`: the lateral deformation changed.
    #[inline]
    pub fn of(h: &Heating, th: &ThermalHistory, q: f64, moved: bool) -> Self {
        let time = heating_time(th.t0, th.rise0, th.dt, moved);
        let s = h.step(th.rise0, q, th.dt, time);
        let (factor, dfactor) = h.strength_factor(s.rise);
        HeatedStep {
            rise: s.rise,
            time,
            factor,
            dfactor_dq: dfactor * s.drise_dq,
            piece: h.strength_piece(s.rise),
        }
    }
}

/// The largest column tilt of the model's range, `|θ|` (2-D) or `|φ|` (3-D) below
/// 0.49π (`docs/reliability.md` §2, `docs/theory.md` §5). Towards π/2 the shear spring
/// lies flat: `F cos θ` leaves the shear equilibrium and the shear force is no longer
/// determined. The local Newton's iterates stay below it (`LocalSystem::admissible`), a
/// record beyond it is invalid (`kernel::Geometry::admissible`) and a solution beyond it (a
/// final correction across it) is out of range (`kernel::check_tilt`): no success leaves a
/// record from which no iterate is admissible.
pub const TILT_LIMIT: f64 = 0.49 * std::f64::consts::PI;

/// How close to [`TILT_LIMIT`] (rad) the best iterate of a failed solve counts as
/// at the range's edge ([`tilt_at_edge`]).
const TILT_EDGE: f64 = 1e-3;

/// `Some(OutOfRange)` on `field` for a tilt magnitude within [`TILT_EDGE`] of the range's
/// limit: the `LocalSystem::at_range_edge` of both geometries (`docs/reliability.md` §2).
pub(crate) fn tilt_at_edge(field: &'static str, tilt: f64) -> Option<StepError> {
    let limit = TILT_LIMIT;
    (tilt.is_finite() && tilt >= limit - TILT_EDGE).then_some(StepError::OutOfRange {
        field,
        value: tilt,
        min: -limit,
        max: limit,
        basis: "|tilt| < 0.49 pi: the equilibrium of the step lies past it (the column rolls over)",
    })
}

/// `Some(OutOfRange)` on `field` for a centroidal strain `ε0 < −1`: the rubber shortened
/// by more than its own thickness (`v = −Tr·ε0`), a root outside the model's range
/// (`docs/reliability.md` §2), whatever the step.
pub(crate) fn shortened_past_thickness(field: &'static str, eps0: f64) -> Option<StepError> {
    (eps0 < -1.0).then_some(StepError::OutOfRange {
        field,
        value: eps0,
        min: -1.0,
        max: f64::INFINITY,
        basis: "eps0 >= -1: the rubber shortened by at most its thickness",
    })
}

/// Whether a shortening `w` exceeds the rubber's thickness `Tr`: only then can a root
/// with the rubber shortened past its thickness be the step's answer rather than an
/// artefact of a long step (`docs/reliability.md` §2).
pub(crate) fn shortening_past_thickness(p: &BearingParams, w: f64) -> bool {
    w > p.derived().rubber_thickness
}

/// The rubber's axial shortening `v_p` at centroidal strain `ε0` and axial force `P`
/// (`docs/theory.md` §4), with its total partials through `P(ε0, φ)`: the thesis's
/// `c_p·P` in compression past the springs' cavitation capacity `Ab·σc` and the springs'
/// own extension `−Tr·ε0` in tension, for every tension law, joined `C¹` by a smoothstep
/// `χ` — over the tension side, `χ = smoothstep(−P/(Ab·σc))`, for the memoryless springs
/// (the thesis presets: a spring is elastic until the section's tension reaches its
/// capacity), over the compression side, `1 − χ = smoothstep(P/(Ab·σc))`, for springs
/// with memory (a damaged spring reloads along its unloading line below the virgin
/// capacity, so in tension only its own extension is its law). The two agree wherever no
/// spring has cavitated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxialShortening {
    /// `v_p`.
    pub v: f64,
    /// `dv_p/dε0` (through `P` too).
    pub d_e: f64,
    /// `dv_p/dφ` per unit `∂P/∂φ` (multiply by `∂P/∂φ`).
    pub d_p: f64,
}

impl AxialShortening {
    /// `v_p` at `ε0` with `P` and `∂P/∂ε0`.
    #[inline]
    pub(crate) fn of(p: &BearingParams, e0: f64, pp: f64, pp_e: f64) -> Self {
        let cp = p.derived().axial_flexibility;
        if p.section().law().has_memory() {
            return Self::with_memory(p, e0, pp, pp_e);
        }
        if pp >= 0.0 {
            return AxialShortening {
                v: cp * pp,
                d_e: cp * pp_e,
                d_p: cp,
            };
        }
        Self::blend(p, e0, pp, pp_e, -pp / p.section().cavitation_capacity())
    }

    /// [`AxialShortening::of`] for springs with memory: the blend over the compression
    /// side (out of line: the presets' hot path keeps its size).
    #[inline(never)]
    fn with_memory(p: &BearingParams, e0: f64, pp: f64, pp_e: f64) -> Self {
        Self::blend(
            p,
            e0,
            pp,
            pp_e,
            1.0 - pp / p.section().cavitation_capacity(),
        )
    }

    /// `(1 − χ)·c_p·P + χ·(−Tr·ε0)` with `χ = smoothstep(t)`, `dt/dP = −1/(Ab·σc)`.
    fn blend(p: &BearingParams, e0: f64, pp: f64, pp_e: f64, t: f64) -> Self {
        let der = p.derived();
        let (cp, tr) = (der.axial_flexibility, der.rubber_thickness);
        let thesis = cp * pp;
        if t <= 0.0 {
            return AxialShortening {
                v: thesis,
                d_e: cp * pp_e,
                d_p: cp,
            };
        }
        let springs = -tr * e0;
        if t >= 1.0 {
            return AxialShortening {
                v: springs,
                d_e: -tr,
                d_p: 0.0,
            };
        }
        let capacity = p.section().cavitation_capacity();
        // χ = 3t² − 2t³, dχ/dP = −6t(1 − t)/capacity.
        let chi = t * t * (3.0 - 2.0 * t);
        let dchi = -6.0 * t * (1.0 - t) / capacity;
        let d_p = (1.0 - chi) * cp + dchi * (springs - thesis);
        AxialShortening {
            v: (1.0 - chi) * thesis + chi * springs,
            d_e: d_p * pp_e - chi * tr,
            d_p,
        }
    }
}

/// The axial regime of a point (the kernel's `Regime::tension`): the pieces of `P⁺` (a
/// kink at `P = 0`) and of the [`AxialShortening`] blend (`docs/theory.md` §4), which
/// joins at `P = −Ab·σc` and `0` for memoryless springs and at `0` and `+Ab·σc` for
/// springs with memory: 0 for the thesis's `c_p·P` alone, 1 for tension, 2 for tension
/// beyond the capacity (memoryless), 3 for the compression side of the blend (memory).
pub(crate) fn axial_regime(p: &BearingParams, axial: f64) -> i8 {
    let memory = p.section().law().has_memory();
    if axial >= 0.0 && !memory {
        return 0;
    }
    let capacity = p.section().cavitation_capacity();
    if memory {
        if axial >= capacity {
            0
        } else if axial >= 0.0 {
            3
        } else {
            1
        }
    } else if axial >= 0.0 {
        0
    } else if axial > -capacity {
        1
    } else {
        2
    }
}

/// The magnitude of the terms of the section's moment `M = −2 Σ A σ y` (each component),
/// for the round-off estimate (`LocalSystem::hidden_terms`, `docs/theory.md` §5):
/// `2·ȳ·(|N| + |∂N/∂ε0·ε0|)`, `ȳ = Σ A|y| / Σ A` the strips' mean lever arm. The
/// partials of `M` cancel over springs symmetric about the axis, so `|J|·|X|` misses the
/// rounding of these terms: in a bearing pulled far into tension (every spring on the
/// plateau or its post-yield slope) they are `10⁴` times the moment row's scale and more.
/// Evaluated on the rare stagnated path only (a sum over the strips).
#[inline(never)]
pub(crate) fn moment_terms(p: &BearingParams, sec: &SectionResponse, e0: f64) -> f64 {
    let strips = p.section().fibres(false);
    let (area, lever) = strips.iter().fold((0.0, 0.0), |(a, l), f| {
        (a + f.area, l + f.area * f.r.x.abs())
    });
    let mean = if area > 0.0 { lever / area } else { 0.0 };
    2.0 * mean * (sec.n.abs() + (sec.dn_de * e0).abs())
}

/// The axial force that loads the shear spring through the column's tilt: `P⁺ = max(P, 0)`
/// with `dP⁺/dP` (`docs/theory.md` §4: in tension the rigid column is not pulled
/// sideways by `P`; the tension still enters the moment equilibrium).
#[inline]
pub(crate) fn compressive_part(p: f64) -> (f64, f64) {
    if p > 0.0 { (p, 1.0) } else { (0.0, 0.0) }
}

/// Test support: parameter sets, spring histories and the finite-difference check of the
/// Jacobians.
#[cfg(test)]
pub(crate) mod test_support {
    use crate::params::{BearingParams, PRESETS, TensionEnvelope};

    /// The presets (plateau, no memory) and both with Kumar's envelope, a tail and
    /// damage memory.
    pub(crate) fn parameter_sets() -> Vec<(String, BearingParams)> {
        let mut out = Vec::new();
        for &name in PRESETS {
            let p = BearingParams::preset(name).unwrap();
            let mut spec = p.spec().clone();
            spec.rubber.tension_envelope = TensionEnvelope::Kumar;
            spec.rubber.tension_post_yield_ratio = 0.002;
            spec.rubber.tension_damage = 0.5;
            out.push((name.to_string(), p));
            out.push((
                format!("{name} kumar"),
                BearingParams::new(spec.clone()).unwrap(),
            ));
            if let Some(lead) = spec.lead.as_mut() {
                lead.heating = Some(Default::default());
                out.push((
                    format!("{name} heated"),
                    BearingParams::new(spec.clone()).unwrap(),
                ));
                let lead = spec.lead.as_mut().unwrap();
                lead.axial_load = Some(crate::params::AxialLoadSpec {
                    reference_load: 60.0,
                    floor: 0.01,
                });
                out.push((
                    format!("{name} heated, P-dependent"),
                    BearingParams::new(spec).unwrap(),
                ));
            }
        }
        out
    }

    /// Histories of `n` fibres: virgin, and two with the fibres on the `y < 0` half (the
    /// first half) pulled to 5 to 40 times the cavitation strain.
    pub(crate) fn spring_histories(p: &BearingParams, n: usize) -> Vec<(Vec<f64>, f64)> {
        let ec = p.section().law().eps_c;
        let mut out = vec![(vec![0.0; n], 0.0)];
        for scale in [5.0, 40.0] {
            let h: Vec<f64> = (0..n)
                .map(|k| {
                    if 2 * k < n {
                        scale * ec * (1.0 + (k % 3) as f64)
                    } else {
                        0.0
                    }
                })
                .collect();
            let peak = h.iter().cloned().fold(0.0, f64::max);
            out.push((h, peak));
        }
        out
    }

    /// Test support: scales of [`assert_jacobians_match_fd`]. Every entry of `∂R/∂X` and `∂R/∂d` against central differences of `R`
    /// at a point that need not be a solution (the Jacobians must be right everywhere, not
    /// only at `R = 0`). Columns whose stencil changes the cavitated-spring count (a kink)
    /// are skipped (`kink` names the smooth piece). Tolerance: relative 1e-6 with a floor at 1e-3 of the entry's natural
    /// size `row_scale/column_scale`.
    pub(crate) struct FdScales<'a, const NX: usize> {
        /// Nominal magnitudes of the residual rows.
        pub rows: &'a nalgebra::SVector<f64, NX>,
        /// Nominal magnitudes of the unknowns.
        pub cols: &'a [f64; NX],
        /// Length scale of the deformations.
        pub length: f64,
    }

    /// See [`FdScales`]; `lin` evaluates the linearization, `kink` names its smooth piece.
    pub(crate) fn assert_jacobians_match_fd<const NX: usize, const ND: usize, E, K: PartialEq>(
        label: &str,
        x: &nalgebra::SVector<f64, NX>,
        d: &nalgebra::SVector<f64, ND>,
        scales: &FdScales<'_, NX>,
        lin: impl Fn(
            &nalgebra::SVector<f64, NX>,
            &nalgebra::SVector<f64, ND>,
        ) -> crate::solve::Linearization<NX, ND, E>,
        kink: impl Fn(&E) -> K,
    ) -> usize {
        let (row_scales, col_scales, length_scale) = (scales.rows, scales.cols, scales.length);
        let centre = lin(x, d);
        let mut skipped = 0;
        for c in 0..NX {
            let step = 1e-6 * x[c].abs().max(col_scales[c]);
            let (mut xp, mut xm) = (*x, *x);
            xp[c] += step;
            xm[c] -= step;
            let (rp, rm) = (lin(&xp, d), lin(&xm, d));
            if kink(&rp.extra) != kink(&centre.extra) || kink(&rm.extra) != kink(&centre.extra) {
                skipped += 1;
                continue;
            }
            for row in 0..NX {
                let fd = (rp.residual[row] - rm.residual[row]) / (2.0 * step);
                let an = centre.jacobian[(row, c)];
                let tol = 1e-6 * an.abs().max(1e-3 * row_scales[row] / col_scales[c]);
                assert!(
                    (fd - an).abs() < tol,
                    "{label}: dR[{row}]/dX[{c}]: fd {fd} vs {an}"
                );
            }
        }
        for c in 0..ND {
            let step = 1e-6 * length_scale;
            let (mut dp, mut dm) = (*d, *d);
            dp[c] += step;
            dm[c] -= step;
            let (rp, rm) = (lin(x, &dp), lin(x, &dm));
            if kink(&rp.extra) != kink(&centre.extra) || kink(&rm.extra) != kink(&centre.extra) {
                skipped += 1;
                continue;
            }
            for row in 0..NX {
                let fd = (rp.residual[row] - rm.residual[row]) / (2.0 * step);
                let an = centre.drive_jacobian[(row, c)];
                let tol = 1e-6 * an.abs().max(1e-3 * row_scales[row] / length_scale);
                assert!(
                    (fd - an).abs() < tol,
                    "{label}: dR[{row}]/dd[{c}]: fd {fd} vs {an}"
                );
            }
        }
        skipped
    }
}
