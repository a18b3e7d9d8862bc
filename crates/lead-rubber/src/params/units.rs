//! Declared unit systems (`docs/theory.md` §1) and the conversion of a parameter set
//! between them. The bearing equations are unit-consistent: a parameter set in any of
//! these systems, driven with deformations in the same system, gives forces in it. What
//! depends on the units is (a) the dimensional defaults (Kumar's `kc` per metre) and (b)
//! moving a parameter set into a host model's units ([`BearingSpec::to_units`]), which
//! converts every field by its [`Dimension`] ([`FIELD_DIMENSIONS`]).

use super::spec::{BearingSpec, ShapeFactor};
use crate::error::{ParamError, ParamViolation};

/// A consistent unit system of a parameter file, `FORCE-LENGTH-s` (time is the second in
/// all of them): one of [`UNIT_SYSTEMS`] or any other pair of [`FORCE_UNITS`] and
/// [`LENGTH_UNITS`] (an explicit set such as `N-mm-s` or `kN-m-s`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitSystem {
    /// Its force unit, e.g. `kN`.
    pub force: &'static str,
    /// Its length unit, e.g. `mm`.
    pub length: &'static str,
    /// One model length unit in metres.
    pub length_m: f64,
    /// One model force unit in newtons.
    pub force_n: f64,
}

/// The force units of a unit system, in newtons.
pub const FORCE_UNITS: [(&str, f64); 5] = [
    ("N", 1.0),
    ("kN", 1e3),
    ("MN", 1e6),
    ("lbf", 4.448_221_615_260_5),
    ("kip", 4_448.221_615_260_5),
];

/// The length units of a unit system, in metres.
pub const LENGTH_UNITS: [(&str, f64); 5] = [
    ("mm", 1e-3),
    ("cm", 1e-2),
    ("m", 1.0),
    ("in", 0.0254),
    ("ft", 0.3048),
];

/// The named unit systems (any other `FORCE-LENGTH-s` pair is accepted too).
pub const UNIT_SYSTEMS: [UnitSystem; 3] = [
    UnitSystem {
        force: "kN",
        length: "mm",
        length_m: 1e-3,
        force_n: 1e3,
    },
    UnitSystem {
        force: "N",
        length: "m",
        length_m: 1.0,
        force_n: 1.0,
    },
    UnitSystem {
        force: "kip",
        length: "in",
        length_m: 0.0254,
        force_n: 4_448.221_615_260_5,
    },
];

/// What a unit label must look like (messages).
pub const UNIT_LABEL_RULE: &str = "must be FORCE-LENGTH-s with FORCE one of N, kN, MN, lbf, \
     kip and LENGTH one of mm, cm, m, in, ft (e.g. kN-mm-s, N-m-s, kip-in-s)";

/// The physical dimension of a quantity as powers of force and length (every unit system
/// here uses seconds, so time needs no exponent yet; a temperature or time dimension is
/// one more field when a parameter needs it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dimension {
    /// Power of force.
    pub force: i32,
    /// Power of length.
    pub length: i32,
}

impl Dimension {
    /// A ratio, count, strain or exponent.
    pub const NONE: Dimension = Dimension::new(0, 0);
    /// A length (diameters, thicknesses, displacements).
    pub const LENGTH: Dimension = Dimension::new(0, 1);
    /// A stress or modulus (force per area).
    pub const STRESS: Dimension = Dimension::new(1, -2);
    /// A translational stiffness (force per length).
    pub const STIFFNESS: Dimension = Dimension::new(1, -1);
    /// A constant per length (Kumar's `kc`).
    pub const PER_LENGTH: Dimension = Dimension::new(0, -1);
    /// A force (loads).
    pub const FORCE: Dimension = Dimension::new(1, 0);

    /// `force^f · length^l`.
    pub const fn new(force: i32, length: i32) -> Dimension {
        Dimension { force, length }
    }
}

/// The dimension of every numeric field of the parameter schema, by its path (the order
/// of the schema). Counts (`geometry.rubber_layers`, `section.springs`) are integers and
/// not converted. A field added to the schema must be added here (a test walks the
/// schema's numeric fields and fails on one without a dimension).
pub const FIELD_DIMENSIONS: &[(&str, Dimension)] = &[
    ("geometry.outer_diameter", Dimension::LENGTH),
    ("geometry.inner_diameter", Dimension::LENGTH),
    ("geometry.rubber_layer_thickness", Dimension::LENGTH),
    ("geometry.shim_thickness", Dimension::LENGTH),
    ("rubber.shear_modulus", Dimension::STRESS),
    ("rubber.shape_factor", Dimension::NONE),
    ("rubber.bulk_modulus", Dimension::STRESS),
    ("rubber.shear_softening", Dimension::NONE),
    ("rubber.large_strain.softening", Dimension::NONE),
    ("rubber.large_strain.softening_strain", Dimension::NONE),
    ("rubber.large_strain.stiffening", Dimension::NONE),
    ("rubber.large_strain.exponent", Dimension::NONE),
    ("rubber.cavitation_stress", Dimension::STRESS),
    ("rubber.tension_post_yield_ratio", Dimension::NONE),
    ("rubber.cavitation_hardening", Dimension::PER_LENGTH),
    ("rubber.tension_damage", Dimension::NONE),
    ("rubber.tension_damage_rate", Dimension::NONE),
    ("lead.stiffness", Dimension::STIFFNESS),
    ("lead.alpha", Dimension::NONE),
    ("lead.yield_displacement", Dimension::LENGTH),
    ("lead.exponent", Dimension::NONE),
    ("lead.beta", Dimension::NONE),
    ("lead.gamma", Dimension::NONE),
    ("lead.axial_load.reference_load", Dimension::FORCE),
    ("lead.axial_load.floor", Dimension::NONE),
    ("limits.rupture_shear_strain", Dimension::NONE),
    ("limits.displacement_capacity", Dimension::LENGTH),
    ("limits.tensile_rupture_strain", Dimension::NONE),
];

/// The integer fields of the schema (counts: never converted).
pub const COUNT_FIELDS: &[&str] = &["geometry.rubber_layers", "section.springs"];

/// The physical constants of the schema that are written in SI (or °C) whatever the
/// file's `units` (the lead-core heating, `docs/theory.md` §13): never converted by
/// [`BearingSpec::to_units`]; the library converts what it derives from them.
pub const SI_FIELDS: &[&str] = &[
    "lead.heating.initial_temperature",
    "lead.heating.strength_decay",
    "lead.heating.cutoff_temperature",
    "lead.heating.melting_temperature",
    "lead.heating.molten_strength",
    "lead.heating.lead_density",
    "lead.heating.lead_specific_heat",
    "lead.heating.steel_conductivity",
    "lead.heating.steel_diffusivity",
];

/// The dimension of the schema field `path` (`None`: not a numeric field).
pub fn field_dimension(path: &str) -> Option<Dimension> {
    FIELD_DIMENSIONS
        .iter()
        .find(|(name, _)| *name == path)
        .map(|&(_, d)| d)
}

impl UnitSystem {
    /// Its label, `FORCE-LENGTH-s` (e.g. `kN-mm-s`).
    pub fn label(&self) -> String {
        format!("{}-{}-s", self.force, self.length)
    }

    /// The system labelled `label` (`FORCE-LENGTH-s`).
    pub fn parse(label: &str) -> Option<UnitSystem> {
        let mut parts = label.split('-');
        let (f, l, t) = (parts.next()?, parts.next()?, parts.next()?);
        if t != "s" || parts.next().is_some() {
            return None;
        }
        let (force, force_n) = FORCE_UNITS.iter().copied().find(|u| u.0 == f)?;
        let (length, length_m) = LENGTH_UNITS.iter().copied().find(|u| u.0 == l)?;
        Some(UnitSystem {
            force,
            length,
            length_m,
            force_n,
        })
    }

    /// The system labelled `label`, or a typed error naming `field` (the argument or
    /// schema field the label came from) and the rule of the labels.
    pub fn named(field: &str, label: &str) -> Result<UnitSystem, ParamError> {
        UnitSystem::parse(label).ok_or_else(|| {
            ParamError::Invalid(vec![ParamViolation {
                field: field.to_string(),
                limit: UNIT_LABEL_RULE.to_string(),
                value: label.to_string(),
            }])
        })
    }

    /// A quantity given per metre, in the model's length unit (`x / m` → `x·length_m`).
    pub fn per_metre(&self, x: f64) -> f64 {
        x * self.length_m
    }

    /// The factor that converts a quantity of dimension `dim` from this system to `to`:
    /// `(force ratio)^f · (length ratio)^l`.
    pub fn factor_to(&self, to: &UnitSystem, dim: Dimension) -> f64 {
        (self.force_n / to.force_n).powi(dim.force) * (self.length_m / to.length_m).powi(dim.length)
    }
}

/// Every numeric field of `spec` that is present, by schema path (optional fields only
/// when set, the shape factor only when given as a value); counts excluded. The heating
/// constants ([`SI_FIELDS`], in SI whatever the units) come right after the lead's axial
/// fields. The one walk of the schema: unit conversion and calibration (`lrb calibrate`,
/// which frees fields by these paths) both use it.
pub fn numeric_fields_mut(spec: &mut BearingSpec) -> Vec<(&'static str, &mut f64)> {
    let g = &mut spec.geometry;
    let mut out: Vec<(&'static str, &mut f64)> = vec![
        ("geometry.outer_diameter", &mut g.outer_diameter),
        ("geometry.inner_diameter", &mut g.inner_diameter),
        (
            "geometry.rubber_layer_thickness",
            &mut g.rubber_layer_thickness,
        ),
        ("geometry.shim_thickness", &mut g.shim_thickness),
    ];
    let r = &mut spec.rubber;
    out.push(("rubber.shear_modulus", &mut r.shear_modulus));
    if let ShapeFactor::Value(s) = &mut r.shape_factor {
        out.push(("rubber.shape_factor", s));
    }
    if let Some(k) = &mut r.bulk_modulus {
        out.push(("rubber.bulk_modulus", k));
    }
    out.push(("rubber.shear_softening", &mut r.shear_softening));
    if let Some(ls) = &mut r.large_strain {
        out.push(("rubber.large_strain.softening", &mut ls.softening));
        out.push((
            "rubber.large_strain.softening_strain",
            &mut ls.softening_strain,
        ));
        out.push(("rubber.large_strain.stiffening", &mut ls.stiffening));
        out.push(("rubber.large_strain.exponent", &mut ls.exponent));
    }
    if let Some(s) = &mut r.cavitation_stress {
        out.push(("rubber.cavitation_stress", s));
    }
    out.push((
        "rubber.tension_post_yield_ratio",
        &mut r.tension_post_yield_ratio,
    ));
    if let Some(k) = &mut r.cavitation_hardening {
        out.push(("rubber.cavitation_hardening", k));
    }
    out.push(("rubber.tension_damage", &mut r.tension_damage));
    out.push(("rubber.tension_damage_rate", &mut r.tension_damage_rate));
    if let Some(l) = &mut spec.lead {
        out.push(("lead.stiffness", &mut l.stiffness));
        out.push(("lead.alpha", &mut l.alpha));
        out.push(("lead.yield_displacement", &mut l.yield_displacement));
        out.push(("lead.exponent", &mut l.exponent));
        out.push(("lead.beta", &mut l.beta));
        out.push(("lead.gamma", &mut l.gamma));
        if let Some(a) = &mut l.axial_load {
            out.push(("lead.axial_load.reference_load", &mut a.reference_load));
            out.push(("lead.axial_load.floor", &mut a.floor));
        }
        if let Some(h) = &mut l.heating {
            out.push((
                "lead.heating.initial_temperature",
                &mut h.initial_temperature,
            ));
            out.push(("lead.heating.strength_decay", &mut h.strength_decay));
            out.push(("lead.heating.cutoff_temperature", &mut h.cutoff_temperature));
            out.push((
                "lead.heating.melting_temperature",
                &mut h.melting_temperature,
            ));
            out.push(("lead.heating.molten_strength", &mut h.molten_strength));
            out.push(("lead.heating.lead_density", &mut h.lead_density));
            out.push(("lead.heating.lead_specific_heat", &mut h.lead_specific_heat));
            out.push(("lead.heating.steel_conductivity", &mut h.steel_conductivity));
            out.push(("lead.heating.steel_diffusivity", &mut h.steel_diffusivity));
        }
    }
    let l = &mut spec.limits;
    out.push(("limits.rupture_shear_strain", &mut l.rupture_shear_strain));
    if let Some(d) = &mut l.displacement_capacity {
        out.push(("limits.displacement_capacity", d));
    }
    out.push((
        "limits.tensile_rupture_strain",
        &mut l.tensile_rupture_strain,
    ));
    out
}

impl BearingSpec {
    /// The same bearing in the unit system `to`: every dimensional field multiplied by
    /// the factor of its [`Dimension`] ([`FIELD_DIMENSIONS`]), `units` set to `to`'s
    /// label. Absent fields stay absent: their defaults (`3·G0`, Kumar's 10 per metre)
    /// are physical quantities that the declared units convert. Fails, naming the field
    /// `units`, when this spec's own units are not a known system.
    pub fn to_units(&self, to: &UnitSystem) -> Result<BearingSpec, ParamError> {
        let from = UnitSystem::named("units", &self.units)?;
        let mut out = self.clone();
        out.units = to.label();
        for (path, value) in numeric_fields_mut(&mut out) {
            if SI_FIELDS.contains(&path) {
                continue;
            }
            // Every numeric field declares one (tested); a field without is refused by
            // name rather than converted wrongly.
            let Some(dim) = field_dimension(path) else {
                return Err(ParamError::Invalid(vec![ParamViolation {
                    field: path.to_string(),
                    limit: "has no declared dimension, so it cannot be converted".into(),
                    value: value.to_string(),
                }]));
            };
            if dim != Dimension::NONE {
                *value *= from.factor_to(to, dim);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::params::{BearingParams, TensionEnvelope, thesis_lrb_spec};

    /// An explicit set converts like the named ones: `N-mm-s` is the SI force with the
    /// millimetre, and a spec written in it converts to `kN-mm-s` by the force factor only.
    #[test]
    fn an_explicit_unit_set_parses_and_converts() {
        let u = UnitSystem::parse("N-mm-s").unwrap();
        assert_eq!((u.force_n, u.length_m), (1.0, 1e-3));
        assert_eq!(u.label(), "N-mm-s");
        assert_eq!(u.factor_to(&UNIT_SYSTEMS[0], Dimension::FORCE), 1e-3);
        assert_eq!(u.factor_to(&UNIT_SYSTEMS[0], Dimension::LENGTH), 1.0);
        for bad in ["N-mm", "N-mm-min", "kg-mm-s", "N-yd-s", "N-mm-s-s", ""] {
            assert!(UnitSystem::parse(bad).is_none(), "{bad}");
        }
        for named in UNIT_SYSTEMS {
            assert_eq!(UnitSystem::parse(&named.label()), Some(named));
        }
    }

    /// Numeric leaves of a JSON value by dotted path.
    fn numeric_leaves(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    let path = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    numeric_leaves(x, &path, out);
                }
            }
            serde_json::Value::Number(_) => out.push(prefix.to_string()),
            _ => {}
        }
    }

    /// A spec with every optional numeric field set (shape factor as a value).
    fn full_spec() -> BearingSpec {
        let mut s = thesis_lrb_spec();
        s.rubber.shape_factor = ShapeFactor::Value(12.0);
        s.rubber.bulk_modulus = Some(2.0);
        s.rubber.cavitation_stress = Some(3.5e-3);
        s.rubber.large_strain = Some(Default::default());
        s.rubber.cavitation_hardening = Some(0.02);
        s.limits.displacement_capacity = Some(150.0);
        s.lead.as_mut().unwrap().heating = Some(Default::default());
        s.lead.as_mut().unwrap().axial_load = Some(crate::params::AxialLoadSpec {
            reference_load: 100.0,
            floor: 0.01,
        });
        s
    }

    #[test]
    fn every_numeric_field_of_the_schema_has_a_dimension_or_is_a_count() {
        let mut leaves = Vec::new();
        numeric_leaves(&serde_json::to_value(full_spec()).unwrap(), "", &mut leaves);
        for path in &leaves {
            assert!(
                field_dimension(path).is_some()
                    || COUNT_FIELDS.contains(&path.as_str())
                    || SI_FIELDS.contains(&path.as_str()),
                "schema field {path} has no dimension in FIELD_DIMENSIONS"
            );
        }
        let mut spec = full_spec();
        let (si, visited): (Vec<&str>, Vec<&str>) = numeric_fields_mut(&mut spec)
            .iter()
            .map(|f| f.0)
            .partition(|p| SI_FIELDS.contains(p));
        let table: Vec<&str> = FIELD_DIMENSIONS.iter().map(|f| f.0).collect();
        assert_eq!(
            visited, table,
            "numeric_fields_mut visits the table's fields in order"
        );
        assert_eq!(si, SI_FIELDS, "and the heating constants in order");
        assert_eq!(
            leaves.len(),
            table.len() + COUNT_FIELDS.len() + SI_FIELDS.len()
        );
    }

    #[test]
    fn factors_of_the_dimensions() {
        let [kn_mm, n_m, kip_in] = UNIT_SYSTEMS;
        assert_eq!(kn_mm.factor_to(&n_m, Dimension::LENGTH), 1e-3);
        assert_eq!(kn_mm.factor_to(&n_m, Dimension::STIFFNESS), 1e6);
        assert!((kn_mm.factor_to(&n_m, Dimension::STRESS) / 1e9 - 1.0).abs() < 1e-15);
        assert!((kn_mm.factor_to(&n_m, Dimension::PER_LENGTH) / 1e3 - 1.0).abs() < 1e-15);
        // 1 ksi = 6.894757 MPa
        let ksi = kip_in.factor_to(&n_m, Dimension::STRESS);
        assert!((ksi / 6.894_757_293_168e6 - 1.0).abs() < 1e-12, "{ksi}");
        assert_eq!(n_m.factor_to(&n_m, Dimension::STRESS), 1.0);
    }

    #[test]
    fn conversion_round_trips_to_round_off_and_keeps_counts_and_ratios() {
        let s = full_spec();
        for to in UNIT_SYSTEMS {
            for via in UNIT_SYSTEMS {
                let back = s.to_units(&via).unwrap().to_units(&to).unwrap();
                let direct = s.to_units(&to).unwrap();
                assert_eq!(back.units, to.label());
                let mut a = back.clone();
                let mut b = direct.clone();
                for ((name, x), (_, y)) in numeric_fields_mut(&mut a)
                    .into_iter()
                    .zip(numeric_fields_mut(&mut b))
                {
                    assert!((*x - *y).abs() <= 4.0 * f64::EPSILON * y.abs(), "{name}");
                }
                assert_eq!(a.geometry.rubber_layers, s.geometry.rubber_layers);
                assert_eq!(a.section.springs, s.section.springs);
                assert_eq!(a.rubber.tension_damage, s.rubber.tension_damage);
                assert_eq!(a.lead.as_ref().unwrap().alpha, 0.01);
            }
        }
        let si = s.to_units(&UNIT_SYSTEMS[1]).unwrap();
        assert!((si.rubber.shear_modulus / 1.08e6 - 1.0).abs() < 1e-15);
        assert!((si.geometry.outer_diameter - 0.152).abs() < 1e-17);
        assert!((si.lead.as_ref().unwrap().stiffness - 4e5).abs() < 1e-9);
        assert!((si.rubber.cavitation_hardening.unwrap() - 20.0).abs() < 1e-13);
    }

    #[test]
    fn derived_quantities_convert_with_their_dimensions() {
        let mut spec = thesis_lrb_spec();
        spec.rubber.tension_envelope = TensionEnvelope::Kumar;
        let kn_mm = BearingParams::new(spec.clone()).unwrap();
        for to in UNIT_SYSTEMS {
            let p = BearingParams::new(spec.to_units(&to).unwrap()).unwrap();
            let f = |d| UNIT_SYSTEMS[0].factor_to(&to, d);
            let (a, b) = (kn_mm.derived(), p.derived());
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-14 * y.abs();
            assert!(close(a.height * f(Dimension::LENGTH), b.height));
            assert!(close(
                a.compression_modulus * f(Dimension::STRESS),
                b.compression_modulus
            ));
            assert!(close(
                a.shear_stiffness * f(Dimension::STIFFNESS),
                b.shear_stiffness
            ));
            let moment = f(Dimension::new(1, 1));
            assert!(close(
                a.rotational_stiffness * moment,
                b.rotational_stiffness
            ));
            assert!(close(
                a.critical_load * f(Dimension::new(1, 0)),
                b.critical_load
            ));
            assert!(close(a.shape_factor, b.shape_factor));
            // The default kc (10 per metre) is the same physical constant: kc·Tr agrees.
            let (ka, kb) = (kn_mm.section().law().kappa, p.section().law().kappa);
            assert!((ka - 0.6).abs() < 1e-15 && close(ka, kb), "{ka} {kb}");
        }
    }

    #[test]
    fn an_unknown_unit_system_is_a_typed_error_naming_the_field() {
        let e = UnitSystem::named("units", "lbf-yd-s").unwrap_err();
        let ParamError::Invalid(v) = &e else {
            panic!("{e}")
        };
        assert_eq!(v[0].field, "units");
        assert_eq!(v[0].value, "lbf-yd-s");
        assert!(e.to_string().contains("kN-mm-s, N-m-s, kip-in-s"), "{e}");
        assert!(e.to_string().contains("FORCE-LENGTH-s"), "{e}");
        let mut s = thesis_lrb_spec();
        s.units = "cm".into();
        assert!(
            s.to_units(&UNIT_SYSTEMS[1])
                .unwrap_err()
                .to_string()
                .contains("units = cm")
        );
    }
}
