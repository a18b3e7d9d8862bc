//! Declared unit systems (`docs/theory.md` §1). The bearing equations are
//! unit-consistent; what depends on the units is the conversion of dimensional defaults
//! (Kumar's `kc` per metre, the thermal constants in SI) into the model's units.

/// A consistent unit system of a parameter file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitSystem {
    /// Its label, e.g. `kN-mm-s`.
    pub label: &'static str,
    /// One model length unit in metres.
    pub length_m: f64,
    /// One model force unit in newtons.
    pub force_n: f64,
}

/// The unit systems a parameter file may declare.
pub const UNIT_SYSTEMS: [UnitSystem; 3] = [
    UnitSystem {
        label: "kN-mm-s",
        length_m: 1e-3,
        force_n: 1e3,
    },
    UnitSystem {
        label: "N-m-s",
        length_m: 1.0,
        force_n: 1.0,
    },
    UnitSystem {
        label: "kip-in-s",
        length_m: 0.0254,
        force_n: 4_448.221_615_260_5,
    },
];

impl UnitSystem {
    /// The system labelled `label`.
    pub fn parse(label: &str) -> Option<UnitSystem> {
        UNIT_SYSTEMS.iter().copied().find(|u| u.label == label)
    }

    /// A quantity given per metre, in the model's length unit (`x / m` → `x·length_m`).
    pub fn per_metre(&self, x: f64) -> f64 {
        x * self.length_m
    }
}
