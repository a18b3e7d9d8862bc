//! The limit states of a bearing (`docs/theory.md` §12), flagged on every trial the
//! bearing is past them. The model keeps running past every one of them (an analysis
//! that must go on, e.g. to collapse, is not stopped by the element); hosts read the
//! flags to stop, to count exceedances or to record the first one.

use std::fmt;

use crate::params::BearingParams;

/// One limit state. The discriminants are the bits of [`Limits`] (and of the C ABI's
/// `LRB_LIMIT_*` flags).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum LimitState {
    /// The bearing carries tension (`P < 0`): uplift of the superstructure.
    Tension = 1,
    /// Some vertical spring is past its cavitation strain (the rubber cavitates).
    Cavitation = 2,
    /// Past the critical point: the lateral stiffness at constant axial load is
    /// negative (along the displacement in 3-D).
    PastCritical = 4,
    /// The rubber shear strain `|u|/Tr` is at or beyond `limits.rupture_shear_strain`.
    ShearRupture = 8,
    /// The lateral displacement `|u|` is at or beyond `limits.displacement_capacity`.
    DisplacementCapacity = 16,
    /// The largest tensile strain any spring has reached is at or beyond
    /// `limits.tensile_rupture_strain`.
    TensileRupture = 32,
}

impl LimitState {
    /// Every limit state, in bit order.
    pub const ALL: [LimitState; 6] = [
        LimitState::Tension,
        LimitState::Cavitation,
        LimitState::PastCritical,
        LimitState::ShearRupture,
        LimitState::DisplacementCapacity,
        LimitState::TensileRupture,
    ];

    /// Its name in outputs and response tables (`snake_case`).
    pub fn name(self) -> &'static str {
        match self {
            LimitState::Tension => "tension",
            LimitState::Cavitation => "cavitation",
            LimitState::PastCritical => "past_critical",
            LimitState::ShearRupture => "shear_rupture",
            LimitState::DisplacementCapacity => "displacement_capacity",
            LimitState::TensileRupture => "tensile_rupture",
        }
    }

    /// Its bit in [`Limits`].
    pub fn bit(self) -> u32 {
        self as u32
    }
}

/// A set of limit states (a bit set over [`LimitState`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Limits(pub u32);

impl Limits {
    /// Whether `l` is in the set.
    pub fn contains(self, l: LimitState) -> bool {
        self.0 & l.bit() != 0
    }

    /// Adds `l` if `on`.
    pub fn set(&mut self, l: LimitState, on: bool) {
        if on {
            self.0 |= l.bit();
        }
    }

    /// The limit states in the set, in bit order.
    pub fn iter(self) -> impl Iterator<Item = LimitState> {
        LimitState::ALL
            .into_iter()
            .filter(move |l| self.contains(*l))
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The limit states of a trial at lateral displacement `|u|` and axial force `P`,
    /// with the largest spring strain now and ever reached.
    pub(crate) fn of_trial(p: &BearingParams, trial: &TrialMeasures) -> Limits {
        let spec = &p.spec().limits;
        let tr = p.derived().rubber_thickness;
        let mut l = Limits::default();
        l.set(LimitState::Tension, trial.axial < 0.0);
        l.set(LimitState::Cavitation, trial.cavitated);
        l.set(LimitState::PastCritical, trial.past_critical);
        l.set(
            LimitState::ShearRupture,
            trial.lateral >= spec.rupture_shear_strain * tr,
        );
        l.set(
            LimitState::DisplacementCapacity,
            spec.displacement_capacity
                .is_some_and(|c| trial.lateral >= c),
        );
        l.set(
            LimitState::TensileRupture,
            trial.peak_strain >= spec.tensile_rupture_strain,
        );
        l
    }
}

/// What the limit states are judged on, for one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TrialMeasures {
    /// `|u|`.
    pub lateral: f64,
    /// `P` (compression positive).
    pub axial: f64,
    /// Some spring is past cavitation now.
    pub cavitated: bool,
    /// Past the critical point.
    pub past_critical: bool,
    /// The largest spring strain now or in the committed history.
    pub peak_strain: f64,
}

impl fmt::Display for Limits {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.iter().map(LimitState::name).collect();
        if names.is_empty() {
            f.write_str("none")
        } else {
            f.write_str(&names.join(","))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limit_bits_are_distinct_and_named_once() {
        let mut all = 0u32;
        for l in LimitState::ALL {
            assert_eq!(all & l.bit(), 0, "{l:?} reuses a bit");
            all |= l.bit();
        }
        let names: std::collections::HashSet<_> =
            LimitState::ALL.iter().map(|l| l.name()).collect();
        assert_eq!(names.len(), LimitState::ALL.len());
        let mut s = Limits::default();
        s.set(LimitState::Tension, true);
        s.set(LimitState::TensileRupture, true);
        s.set(LimitState::ShearRupture, false);
        assert_eq!(s.to_string(), "tension,tensile_rupture");
        assert_eq!(s.iter().count(), 2);
    }
}
