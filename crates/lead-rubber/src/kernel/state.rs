//! The state record of one bearing, the same design for both geometries
//! (`docs/theory.md` §7): a flat array of `f64` in a documented order — the deformation
//! the record was solved for, the converged local unknowns, then their sensitivities to
//! the deformation row by row — with a name for every entry ([`Geometry::STATE_NAMES`]).
//! It *is* the checkpoint: no hidden fields. Serialised (serde) as a map from entry
//! names to values, so a checkpoint file says what each number is.
//!
//! The history that matters physically is the lead core's (`u`, `z`). The other unknowns
//! make the next Newton start exact to repeat, and the sensitivities `dX/dd` (the
//! consistent tangent at this state) give the first-order predictor `X0 + (dX/dd)·Δd`
//! of the next trial and the exact committed tangent after a restart. All-zero
//! sensitivities are valid (no predictor).

use std::fmt;
use std::marker::PhantomData;

use nalgebra::{SMatrix, SVector};
use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{Geometry, Quantity};
use crate::error::{StepError, first_non_finite};

/// Committed (or trial) state of one bearing of geometry `G` ([`super::State2d`],
/// [`super::State3d`]). Made by the kernel, by [`State::zeroed`], or read back with
/// [`State::from_flat`] / serde, which check it.
#[derive(Clone, Copy, PartialEq)]
pub struct State<G: Geometry> {
    flat: G::Flat,
    geometry: PhantomData<G>,
}

impl<G: Geometry> State<G> {
    /// Number of `f64` in the flat record.
    pub const LEN: usize = G::STATE_LEN;

    /// Names of the flat record's entries, in order.
    pub fn names() -> &'static [&'static str] {
        G::STATE_NAMES
    }

    /// The undeformed, unloaded state without sensitivities (every entry zero). The
    /// virgin state of a bearing, with the initial tangent's sensitivities, is the
    /// kernel's [`super::initial_step`].
    pub fn zeroed() -> Self {
        State {
            flat: G::zero_flat(),
            geometry: PhantomData,
        }
    }

    /// Reads a flat record in one pass, checking its length, that every entry is finite
    /// (naming the first that is not) and the geometry's range checks (tilt).
    pub fn from_flat(v: &[f64]) -> Result<Self, StepError> {
        if v.len() != G::STATE_LEN {
            return Err(StepError::InvalidState(G::STATE_LENGTH_MESSAGE));
        }
        let mut s = Self::zeroed();
        s.flat.as_mut().copy_from_slice(v);
        s.check()?;
        Ok(s)
    }

    /// The flat record.
    #[inline]
    pub fn as_flat(&self) -> &[f64] {
        self.flat.as_ref()
    }

    /// The flat record by value.
    #[inline]
    pub fn to_flat(&self) -> G::Flat {
        self.flat
    }

    /// The entry called `name` (see [`State::names`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        let i = G::STATE_NAMES.iter().position(|n| *n == name)?;
        Some(self.as_flat()[i])
    }

    /// Every entry finite, and the geometry's range checks (tilt below π/2).
    pub fn check(&self) -> Result<(), StepError> {
        if let Some((i, value)) = first_non_finite(self.as_flat()) {
            return Err(StepError::NonFiniteState {
                field: G::STATE_NAMES[i],
                value,
            });
        }
        G::admissible(self)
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

    /// Axial force `P` (compression positive).
    #[inline]
    pub fn axial_force(&self) -> f64 {
        self.quantity(Quantity::AxialForce)[0]
    }

    /// Geometric shortening `v` of the tilted column.
    #[inline]
    pub fn geometric_shortening(&self) -> f64 {
        self.quantity(Quantity::GeometricShortening)[0]
    }

    /// The sensitivities `dX/dd`, row by row (`NX` rows of `ND`).
    #[inline]
    pub fn sensitivities(&self) -> &[f64] {
        &self.as_flat()[G::ND + G::NX..]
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

    /// The record of a solution `x` at `d` with sensitivities `dx_dd`.
    #[inline]
    pub(crate) fn from_parts<const NX: usize, const ND: usize>(
        d: &SVector<f64, ND>,
        x: &SVector<f64, NX>,
        dx_dd: &SMatrix<f64, NX, ND>,
    ) -> Self {
        const { assert!(G::ND == ND && G::NX == NX && G::STATE_LEN == ND + NX * (1 + ND)) };
        let mut s = Self::zeroed();
        let (head, sens) = s.flat.as_mut().split_at_mut(ND + NX);
        head[..ND].copy_from_slice(d.as_slice());
        head[ND..].copy_from_slice(x.as_slice());
        for (i, row) in sens.chunks_exact_mut(ND).enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = dx_dd[(i, j)];
            }
        }
        s
    }
}

impl<G: Geometry> fmt::Debug for State<G> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_map()
            .entries(G::STATE_NAMES.iter().zip(self.as_flat()))
            .finish()
    }
}

impl<G: Geometry> Serialize for State<G> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(G::STATE_LEN))?;
        for (name, value) in G::STATE_NAMES.iter().zip(self.as_flat()) {
            m.serialize_entry(name, value)?;
        }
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
                    "a {} state record: a map with the entries {:?}",
                    G::NAME,
                    G::STATE_NAMES
                )
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<State<G>, A::Error> {
                let mut s = State::<G>::zeroed();
                let mut seen = vec![false; G::STATE_LEN];
                while let Some(key) = map.next_key::<String>()? {
                    let Some(i) = G::STATE_NAMES.iter().position(|n| *n == key) else {
                        return Err(de::Error::unknown_field(&key, G::STATE_NAMES));
                    };
                    if std::mem::replace(&mut seen[i], true) {
                        return Err(de::Error::duplicate_field(G::STATE_NAMES[i]));
                    }
                    s.flat.as_mut()[i] = map.next_value()?;
                }
                if let Some(i) = seen.iter().position(|x| !x) {
                    return Err(de::Error::missing_field(G::STATE_NAMES[i]));
                }
                s.check().map_err(de::Error::custom)?;
                Ok(s)
            }
        }
        d.deserialize_map(Entries(PhantomData))
    }
}
