//! The state record of one bearing, the same design for both geometries
//! (`docs/theory.md` §7): a flat array of `f64` in a documented order — the deformation
//! the record was solved for, the converged local unknowns, their sensitivities to the
//! deformation row by row, the lead core's temperature rise and heating time
//! (`docs/theory.md` §13; zero without heating), the largest tensile strain any spring
//! has reached — followed
//! by the **history block**, the largest tensile strain `ε_max` of every material fibre of
//! the section (the springs in 2-D, the grid cells in 3-D; its length depends on the
//! parameters). Every entry is named ([`Geometry::STATE_NAMES`], then `eps_max[k]`). It
//! *is* the checkpoint: no hidden fields. Serialised (serde) as a map from entry names to
//! values (`eps_max` as an array).
//!
//! The history that matters physically is the lead core's (`u`, `z`) and the fibres'
//! `ε_max` (tension damage). The other unknowns make the next Newton start exact to
//! repeat, and the sensitivities `dX/dd` (the consistent tangent at this state) give the
//! first-order predictor of the next trial and the exact committed tangent after a
//! restart. All-zero sensitivities are valid (no predictor).
//!
//! `State<G, S>` is generic over its storage: `State<G>` owns a `Vec<f64>`; `State<G,
//! &[f64]>` / `&mut [f64]` are views of a host's buffer (the C kernel reads and writes host
//! memory through them without allocating).

use std::fmt;
use std::marker::PhantomData;

use nalgebra::{SMatrix, SVector};
use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{Geometry, Quantity};
use crate::error::{StepError, first_non_finite};
use crate::params::BearingParams;

/// Name of the history block's entries (`eps_max[k]`) and of its serde array.
pub const HISTORY_NAME: &str = "eps_max";

/// Committed (or trial) state of one bearing of geometry `G` ([`super::State2d`],
/// [`super::State3d`]), stored in `S` (a `Vec<f64>` by default, or a view of a host
/// buffer). Made by the kernel, by [`State::zeroed`], or read back with
/// [`State::from_flat`] / serde, which check it.
#[derive(PartialEq)]
pub struct State<G: Geometry, S = Vec<f64>> {
    data: S,
    geometry: PhantomData<G>,
}

impl<G: Geometry> Clone for State<G> {
    fn clone(&self) -> Self {
        State {
            data: self.data.clone(),
            geometry: PhantomData,
        }
    }

    /// Reuses the allocation (commits and reverts copy records without allocating).
    fn clone_from(&mut self, source: &Self) {
        self.copy_from(source.as_flat());
    }
}

impl<G: Geometry> Clone for State<G, &[f64]> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<G: Geometry> Copy for State<G, &[f64]> {}

/// Index of the last fixed entry, the largest `ε_max` of the history block.
fn peak_index<G: Geometry>() -> usize {
    G::FIXED_LEN - 1
}

impl<G: Geometry> State<G> {
    /// The undeformed, unloaded state without sensitivities or history (every entry
    /// zero), with the history block of `p`. The virgin state of a bearing, with the
    /// initial tangent's sensitivities, is the kernel's [`super::initial_step`].
    pub fn zeroed(p: &BearingParams) -> Self {
        Self::with_history_len(G::history_len(p))
    }

    /// Makes this record a copy of the valid record `src` of the same geometry. A zero peak
    /// means an all-zero history block ([`State::check`]), so between two such records of
    /// one length only the fixed part is copied: the 3-D block (hundreds of entries) of a
    /// bearing whose springs never cavitated costs nothing per step.
    pub(crate) fn copy_from(&mut self, src: &[f64]) {
        let k = peak_index::<G>();
        let zero_block = |v: &[f64]| v.get(k) == Some(&0.0);
        if self.data.len() == src.len() && zero_block(&self.data) && zero_block(src) {
            self.data[..G::FIXED_LEN].copy_from_slice(&src[..G::FIXED_LEN]);
        } else {
            self.data.clear();
            self.data.extend_from_slice(src);
        }
    }

    /// An empty buffer with room for a record of `len` entries, for a kernel call to fill
    /// (`kernel::integrate_reusing` overwrites its target whole); not a record until then.
    pub(crate) fn buffer(len: usize) -> Self {
        State {
            data: Vec::with_capacity(len),
            geometry: PhantomData,
        }
    }

    /// An all-zero record with a history block of `m` entries.
    pub fn with_history_len(m: usize) -> Self {
        State {
            data: vec![0.0; G::FIXED_LEN + m],
            geometry: PhantomData,
        }
    }

    /// Reads a flat record, checking it ([`State::check`]). Its length must be at least
    /// the fixed part; whether the history block fits a parameter set is checked by the
    /// kernel against that set.
    pub fn from_flat(v: &[f64]) -> Result<Self, StepError> {
        let s = State {
            data: v.to_vec(),
            geometry: PhantomData,
        };
        s.check()?;
        Ok(s)
    }
}

impl<G: Geometry> State<G> {
    /// The flat record, mutable (crate only: a `State` is always a checked record).
    pub(crate) fn as_flat_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// The storage, for writing a new record into it.
    pub(crate) fn as_vec_mut(&mut self) -> &mut Vec<f64> {
        &mut self.data
    }
}

impl<'a, G: Geometry> State<G, &'a [f64]> {
    /// A view of a flat record (not checked: call [`State::check`]).
    pub fn view(v: &'a [f64]) -> Self {
        State {
            data: v,
            geometry: PhantomData,
        }
    }

    /// The history block, borrowed from the viewed buffer.
    pub(crate) fn history_slice(&self) -> &'a [f64] {
        &self.data[G::FIXED_LEN..]
    }
}

impl<'a, G: Geometry> State<G, &'a mut [f64]> {
    /// A mutable view of a flat record.
    pub fn view_mut(v: &'a mut [f64]) -> Self {
        State {
            data: v,
            geometry: PhantomData,
        }
    }
}

impl<G: Geometry, S: AsRef<[f64]>> State<G, S> {
    /// Number of `f64` in the fixed part of the record.
    pub const FIXED_LEN: usize = G::FIXED_LEN;

    /// Names of the fixed part's entries, in order (the history block follows as
    /// `eps_max[0]`, `eps_max[1]`, …).
    pub fn names() -> &'static [&'static str] {
        G::STATE_NAMES
    }

    /// The name of entry `i` of a record.
    pub fn name(i: usize) -> String {
        match G::STATE_NAMES.get(i) {
            Some(n) => n.to_string(),
            None => format!("{HISTORY_NAME}[{}]", i - G::FIXED_LEN),
        }
    }

    /// The flat record.
    #[inline]
    pub fn as_flat(&self) -> &[f64] {
        self.data.as_ref()
    }

    /// An owned copy.
    pub fn to_owned(&self) -> State<G> {
        State {
            data: self.as_flat().to_vec(),
            geometry: PhantomData,
        }
    }

    /// Index of the entry called `name` (a fixed entry, or `eps_max[k]`; whether `k` is
    /// inside a given record is the caller's check).
    pub fn index(name: &str) -> Option<usize> {
        G::STATE_NAMES.iter().position(|n| *n == name).or_else(|| {
            let k: usize = name
                .strip_prefix(HISTORY_NAME)?
                .strip_prefix('[')?
                .strip_suffix(']')?
                .parse()
                .ok()?;
            G::FIXED_LEN.checked_add(k)
        })
    }

    /// The entry called `name` (see [`State::names`] and [`State::name`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        self.as_flat().get(Self::index(name)?).copied()
    }

    /// Every entry finite, the geometry's range checks (tilt below π/2), no negative
    /// history entry, and the peak entry equal to the largest value of the history block
    /// (floored at 0; so a zero peak means an all-zero block).
    pub fn check(&self) -> Result<(), StepError> {
        let v = self.as_flat();
        if v.len() < G::FIXED_LEN {
            return Err(StepError::RecordLength {
                geometry: G::NAME,
                len: v.len(),
                expected: G::FIXED_LEN,
            });
        }
        if let Some((i, value)) = first_non_finite(v) {
            return Err(StepError::NonFiniteState {
                field: G::STATE_NAMES.get(i).copied().unwrap_or(HISTORY_NAME),
                value,
            });
        }
        if self.history().iter().any(|&e| e < 0.0) {
            return Err(StepError::InvalidState(
                "state.eps_max entries are strains reached in tension: none may be negative",
            ));
        }
        if self.heating_time() < 0.0 {
            return Err(StepError::InvalidState(
                "state.t_heat is a time since the lead core first moved: it may not be negative",
            ));
        }
        if history_peak(self.history()) != self.peak() {
            return Err(StepError::InvalidState(
                "state.eps_max_peak is not the largest entry of the eps_max block",
            ));
        }
        G::admissible(self.unknowns())
    }

    /// The deformation the record was solved for (`(u, w)` or `(u_y, u_z, w)`).
    #[inline]
    pub fn deformation(&self) -> &[f64] {
        &self.as_flat()[..G::ND]
    }

    /// The vertical shortening `w` (compression positive), the last deformation.
    #[inline]
    pub fn w(&self) -> f64 {
        self.as_flat()[G::ND - 1]
    }

    /// The converged local unknowns, in the order of the geometry's `idx`.
    #[inline]
    pub fn unknowns(&self) -> &[f64] {
        &self.as_flat()[G::ND..G::ND + G::NX]
    }

    /// A named quantity among the unknowns: one value in 2-D, the `(y, z)` pair in 3-D
    /// for the vector ones.
    #[inline]
    pub fn quantity(&self, q: Quantity) -> &[f64] {
        let (offset, len) = G::quantity(q);
        &self.unknowns()[offset..offset + len]
    }

    /// Centroidal strain `ε0` of the spring sets (tension positive).
    #[inline]
    pub fn eps0(&self) -> f64 {
        self.quantity(Quantity::CentroidalStrain)[0]
    }

    /// Geometric shortening `v` of the tilted column.
    #[inline]
    pub fn geometric_shortening(&self) -> f64 {
        self.quantity(Quantity::GeometricShortening)[0]
    }

    /// The sensitivities `dX/dd`, row by row (`NX` rows of `ND`).
    #[inline]
    pub fn sensitivities(&self) -> &[f64] {
        &self.as_flat()[G::ND + G::NX..G::ND + G::NX * (1 + G::ND)]
    }

    /// The lead core's temperature rise above its initial temperature (°C; 0 without
    /// heating, `docs/theory.md` §13).
    #[inline]
    pub fn lead_temperature_rise(&self) -> f64 {
        self.as_flat()[G::FIXED_LEN - 3]
    }

    /// The lead core's heating time (s): the time since its first lateral motion
    /// (`docs/theory.md` §13).
    #[inline]
    pub fn heating_time(&self) -> f64 {
        self.as_flat()[G::FIXED_LEN - 2]
    }

    /// The largest tensile strain any fibre has reached (0 if none was in tension).
    #[inline]
    pub fn peak(&self) -> f64 {
        self.as_flat()[peak_index::<G>()]
    }

    /// The history block: the largest tensile strain of every material fibre.
    #[inline]
    pub fn history(&self) -> &[f64] {
        &self.as_flat()[G::FIXED_LEN..]
    }

    /// The deformation as a vector (`ND` must be the geometry's).
    #[inline]
    pub(crate) fn drive<const ND: usize>(&self) -> SVector<f64, ND> {
        SVector::from_column_slice(self.deformation())
    }

    /// The unknowns as a vector.
    #[inline]
    pub(crate) fn x<const NX: usize>(&self) -> SVector<f64, NX> {
        SVector::from_column_slice(self.unknowns())
    }

    /// First-order predictor of the unknowns at deformation `d`: `X0 + (dX/dd)·(d − d0)`.
    #[inline]
    pub(crate) fn predict<const NX: usize, const ND: usize>(
        &self,
        d: &SVector<f64, ND>,
    ) -> SVector<f64, NX> {
        let dd = d - self.drive::<ND>();
        let mut x = self.x::<NX>();
        for (xi, row) in x.iter_mut().zip(self.sensitivities().chunks_exact(ND)) {
            let mut s = 0.0;
            for (sij, ddj) in row.iter().zip(dd.iter()) {
                s += sij * ddj;
            }
            *xi += s;
        }
        x
    }
}

impl<G: Geometry, S: AsRef<[f64]> + AsMut<[f64]>> State<G, S> {
    /// Writes the fixed part of the record: the solution `x` at `d`, its sensitivities
    /// `dx_dd`, the lead core's thermal state `(rise, heating time)` and the peak of the
    /// history block (which the caller has written).
    #[inline]
    pub(crate) fn set_fixed<const NX: usize, const ND: usize>(
        &mut self,
        d: &SVector<f64, ND>,
        x: &SVector<f64, NX>,
        dx_dd: &SMatrix<f64, NX, ND>,
        thermal: (f64, f64),
        peak: f64,
    ) {
        const { assert!(G::ND == ND && G::NX == NX && G::FIXED_LEN == ND + NX * (1 + ND) + 3) };
        let v = self.data.as_mut();
        let (head, rest) = v.split_at_mut(ND + NX);
        head[..ND].copy_from_slice(d.as_slice());
        head[ND..].copy_from_slice(x.as_slice());
        for (i, row) in rest[..NX * ND].chunks_exact_mut(ND).enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = dx_dd[(i, j)];
            }
        }
        rest[NX * ND] = thermal.0;
        rest[NX * ND + 1] = thermal.1;
        rest[NX * ND + 2] = peak;
    }
}

/// The peak entry for a history block: its largest value, floored at 0.
pub(crate) fn history_peak(h: &[f64]) -> f64 {
    h.iter().fold(0.0f64, |m, &v| m.max(v))
}

impl<G: Geometry, S: AsRef<[f64]>> fmt::Debug for State<G, S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut m = f.debug_map();
        m.entries(G::STATE_NAMES.iter().zip(self.as_flat()));
        m.entry(&HISTORY_NAME, &self.history());
        m.finish()
    }
}

impl<G: Geometry, S: AsRef<[f64]>> Serialize for State<G, S> {
    fn serialize<Z: Serializer>(&self, s: Z) -> Result<Z::Ok, Z::Error> {
        let mut m = s.serialize_map(Some(G::FIXED_LEN + 1))?;
        for (name, value) in G::STATE_NAMES.iter().zip(self.as_flat()) {
            m.serialize_entry(name, value)?;
        }
        m.serialize_entry(HISTORY_NAME, self.history())?;
        m.end()
    }
}

impl<'de, G: Geometry> Deserialize<'de> for State<G> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Entries<G>(PhantomData<G>);
        impl<'de, G: Geometry> Visitor<'de> for Entries<G> {
            type Value = State<G>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(
                    f,
                    "a {} state record: a map with the entries {:?} and `{HISTORY_NAME}`",
                    G::NAME,
                    G::STATE_NAMES
                )
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<State<G>, A::Error> {
                let mut fixed = vec![f64::NAN; G::FIXED_LEN];
                let mut seen = vec![false; G::FIXED_LEN];
                let mut history: Option<Vec<f64>> = None;
                while let Some(key) = map.next_key::<String>()? {
                    if key == HISTORY_NAME {
                        if history.is_some() {
                            return Err(de::Error::duplicate_field(HISTORY_NAME));
                        }
                        history = Some(map.next_value()?);
                        continue;
                    }
                    let Some(i) = G::STATE_NAMES.iter().position(|n| *n == key) else {
                        return Err(de::Error::unknown_field(&key, G::STATE_NAMES));
                    };
                    if std::mem::replace(&mut seen[i], true) {
                        return Err(de::Error::duplicate_field(G::STATE_NAMES[i]));
                    }
                    fixed[i] = map.next_value()?;
                }
                if let Some(i) = seen.iter().position(|x| !x) {
                    return Err(de::Error::missing_field(G::STATE_NAMES[i]));
                }
                let history = history.ok_or_else(|| de::Error::missing_field(HISTORY_NAME))?;
                fixed.extend(history);
                State::from_flat(&fixed).map_err(de::Error::custom)
            }
        }
        d.deserialize_map(Entries(PhantomData))
    }
}
