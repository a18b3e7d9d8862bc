//! Tools built on the elements: the tangent check as a library feature
//! ([`tangent_check`], also `lrb check-tangent`), the thesis drivers ([`drivers`]: the
//! bearing at constant axial load, as the thesis's experiments ran it) and a seeded
//! random generator ([`rng`]) that keeps the random checks reproducible.

pub mod drivers;
pub mod rng;
pub mod tangent_check;
