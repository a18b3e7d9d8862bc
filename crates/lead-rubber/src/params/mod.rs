//! Bearing parameters: the wire format ([`spec`]), its validation, the built-in presets
//! and the derived quantities of `docs/theory.md` §1, computed once when a parameter set
//! is accepted. Parameters are data: nothing here solves the bearing equations (the
//! initial tangent is the kernel's, [`crate::kernel::initial_step`]).
//!
//! Units: any consistent set; the presets, the docs and the CLI use **kN, mm, s**
//! (moduli in kN/mm²: 1.08 MPa = 1.08e-3 kN/mm²). The model has no dimensional
//! constants, so a consistent SI set works unchanged. `units` declares the set a spec is
//! written in (it converts the dimensional defaults); [`BearingSpec::to_units`] converts a
//! spec into another declared set, field by field ([`units::FIELD_DIMENSIONS`]).

mod parse_error;
pub mod plausibility;
pub mod spec;
pub mod units;
mod validate;

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::ParamError;
use crate::physics::geometry::Geometry;
use crate::physics::heating::{Conduction, Heating};
use crate::physics::lead_core::{AxialStrength, LeadCore};
use crate::physics::section::Section;
use crate::physics::shear_spring::{ShearLaw, ShearSpring};
use crate::physics::tension::TensionLaw;

pub use plausibility::{RANGES as PLAUSIBLE_RANGES, Range as PlausibleRange, Warning};
pub use spec::{
    AxialLoadSpec, BearingSpec, GeometrySpec, HeatingSpec, LargeStrainSpec, LeadSpec, LimitsSpec,
    RubberSpec, SectionSpec, ShapeFactor, TensionEnvelope, thesis_elastomeric_spec,
    thesis_lrb_spec,
};
pub use units::{
    COUNT_FIELDS, Dimension, FIELD_DIMENSIONS, SI_FIELDS, UNIT_SYSTEMS, UnitSystem,
    field_dimension, numeric_fields_mut,
};

/// Kumar et al.'s `kc` of the post-cavitation envelope, per metre (converted to the
/// model's length unit).
pub const DEFAULT_CAVITATION_HARDENING_PER_M: f64 = 10.0;

/// Names of the built-in presets.
pub const PRESETS: &[&str] = &["thesis-elastomeric", "thesis-lrb"];

/// Quantities derived once from a validated parameter set (`docs/theory.md` §1).
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// Geometry in model units.
    pub geometry: Geometry,
    /// `Tr = N·tr`.
    pub rubber_thickness: f64,
    /// Column height `H = N·tr + (N−1)·ts`.
    pub height: f64,
    /// `Ab = π(Do²−Di²)/4`.
    pub bonded_area: f64,
    /// `I = π(Do⁴−Di⁴)/64`.
    pub inertia: f64,
    /// Shape factor `S` used.
    pub shape_factor: f64,
    /// Annular geometry coefficient `F`.
    pub annular_factor: f64,
    /// Compression modulus `Ec = 6 G0 S² F` (with bulk compressibility if given).
    pub compression_modulus: f64,
    /// Bending modulus `Eb = Ec/3`.
    pub bending_modulus: f64,
    /// Elastic rotational stiffness `kθ = π² Eb I / Tr` (Eq. 3.19).
    pub rotational_stiffness: f64,
    /// Spring length `l_s` with `2 Ec Σ A_j y_j² / l_s = kθ`.
    pub spring_length: f64,
    /// Cavitation stress `σy`.
    pub cavitation_stress: f64,
    /// Axial flexibility of the rubber `c_p = Tr/(Ab·Ec)`, so `v_p = c_p·P`.
    pub axial_flexibility: f64,
    /// Shear stiffness at `u = 0`, `G0·Ab/Tr`.
    pub shear_stiffness: f64,
    /// Two-spring critical load `P_cr = [−k_s h + √(k_s² h² + 4 k_s kθ)]/2` at `h = H`
    /// (`docs/theory.md` §6), linear springs.
    pub critical_load: f64,
}

impl Derived {
    /// Every derived quantity with its field name, in the order the parameter check
    /// reports them (`docs/reliability.md` §1).
    pub fn named(&self) -> [(&'static str, f64); 14] {
        [
            ("height", self.height),
            ("rubber_thickness", self.rubber_thickness),
            ("bonded_area", self.bonded_area),
            ("inertia", self.inertia),
            ("shape_factor", self.shape_factor),
            ("annular_factor", self.annular_factor),
            ("compression_modulus", self.compression_modulus),
            ("bending_modulus", self.bending_modulus),
            ("rotational_stiffness", self.rotational_stiffness),
            ("spring_length", self.spring_length),
            ("cavitation_stress", self.cavitation_stress),
            ("axial_flexibility", self.axial_flexibility),
            ("shear_stiffness", self.shear_stiffness),
            ("critical_load", self.critical_load),
        ]
    }
}

/// A validated parameter set with its derived quantities and the physics pieces built
/// from them. Cannot hold invalid values: it is only made by [`BearingParams::new`]
/// (also through serde's `try_from`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BearingSpec", into = "BearingSpec")]
pub struct BearingParams {
    spec: BearingSpec,
    derived: Derived,
    section: Section,
    shear: ShearSpring,
    lead: Option<LeadCore>,
    heating: Option<Heating>,
    lead_axial: Option<AxialStrength>,
}

impl From<BearingParams> for BearingSpec {
    fn from(p: BearingParams) -> BearingSpec {
        p.spec
    }
}

impl TryFrom<BearingSpec> for BearingParams {
    type Error = ParamError;
    fn try_from(spec: BearingSpec) -> Result<Self, ParamError> {
        BearingParams::new(spec)
    }
}

impl BearingParams {
    /// Validates `spec` (every violated limit is reported, each naming its field) and
    /// computes the derived quantities. With `strict = true`, the plausibility warnings
    /// ([`BearingParams::warnings`]) are violations too.
    pub fn new(spec: BearingSpec) -> Result<Self, ParamError> {
        let violations = validate::violations(&spec);
        if !violations.is_empty() {
            return Err(ParamError::Invalid(plausibility::with_slip_hints(
                violations, &spec,
            )));
        }
        if spec.strict {
            let warnings = plausibility::check(&spec);
            if !warnings.is_empty() {
                return Err(ParamError::Invalid(
                    warnings.iter().map(Warning::to_violation).collect(),
                ));
            }
        }
        let params = Self::build(spec);
        let violations =
            validate::derived_violations(&params.derived, params.section.cavitation_capacity());
        if !violations.is_empty() {
            return Err(ParamError::Invalid(violations));
        }
        Ok(params)
    }

    fn build(spec: BearingSpec) -> Self {
        let gs = &spec.geometry;
        let r = &spec.rubber;
        let geometry = Geometry {
            outer_diameter: gs.outer_diameter,
            inner_diameter: gs.inner_diameter,
            layer_thickness: gs.rubber_layer_thickness,
            layers: gs.rubber_layers as u32,
            shim_thickness: gs.shim_thickness,
        };
        let tr = geometry.rubber_thickness();
        let height = geometry.height();
        let ab = geometry.bonded_area();
        let inertia = geometry.inertia();
        let shape_factor = match r.shape_factor {
            ShapeFactor::HoleFree => geometry.shape_factor_hole_free(),
            ShapeFactor::LeadFilled => geometry.shape_factor_lead_filled(),
            ShapeFactor::Value(s) => s,
        };
        let annular_factor = geometry.annular_factor();
        let ec_inc = 6.0 * r.shear_modulus * shape_factor * shape_factor * annular_factor;
        let ec = match r.bulk_modulus {
            Some(k) => 1.0 / (1.0 / ec_inc + 4.0 / (3.0 * k)),
            None => ec_inc,
        };
        let eb = ec / 3.0;
        let k_theta = PI * PI * eb * inertia / tr;
        let n = spec.section.springs as usize;
        let (areas, ys) = geometry.spring_strips(n);
        let sum_ay2: f64 = areas.iter().zip(&ys).map(|(a, y)| a * y * y).sum();
        let spring_length = 2.0 * ec * sum_ay2 / k_theta;
        let sigma_y = r.cavitation_stress.unwrap_or(3.0 * r.shear_modulus);
        let units = UnitSystem::parse(&spec.units).unwrap_or(UNIT_SYSTEMS[0]);
        let law = TensionLaw {
            ec,
            sigma_c: sigma_y,
            eps_c: sigma_y / ec,
            kappa: match r.tension_envelope {
                TensionEnvelope::Plateau => f64::INFINITY,
                TensionEnvelope::Kumar => {
                    r.cavitation_hardening
                        .unwrap_or_else(|| units.per_metre(DEFAULT_CAVITATION_HARDENING_PER_M))
                        * tr
                }
            },
            tail: r.tension_post_yield_ratio,
            damage_max: r.tension_damage,
            damage_rate: r.tension_damage_rate,
        };
        let section = Section::new(&geometry, n, spring_length, law);
        let ks0 = r.shear_modulus * ab / tr;
        let shear = ShearSpring {
            k0: ks0,
            law: match &r.large_strain {
                Some(ls) => ShearLaw::LargeStrain(ls.law()),
                None => ShearLaw::Thesis {
                    softening: r.shear_softening,
                },
            },
            rubber_thickness: tr,
        };
        let lead = spec.lead.as_ref().map(|l| LeadCore {
            stiffness: l.stiffness,
            alpha: l.alpha,
            yield_displacement: l.yield_displacement,
            exponent: l.exponent,
            beta: l.beta,
            gamma: l.gamma,
        });
        let heating = spec
            .lead
            .as_ref()
            .and_then(|l| l.heating.as_ref())
            .map(|h| heating_of(h, &geometry, &units));
        let lead_axial = spec
            .lead
            .as_ref()
            .and_then(|l| l.axial_load.as_ref())
            .map(|a| AxialStrength {
                reference_load: a.reference_load,
                floor: a.floor,
            });
        let kh = ks0 * height;
        let critical_load = 0.5 * (-kh + (kh * kh + 4.0 * ks0 * k_theta).sqrt());
        let derived = Derived {
            geometry,
            rubber_thickness: tr,
            height,
            bonded_area: ab,
            inertia,
            shape_factor,
            annular_factor,
            compression_modulus: ec,
            bending_modulus: eb,
            rotational_stiffness: k_theta,
            spring_length,
            cavitation_stress: sigma_y,
            axial_flexibility: tr / (ab * ec),
            shear_stiffness: ks0,
            critical_load,
        };
        BearingParams {
            spec,
            derived,
            section,
            shear,
            lead,
            heating,
            lead_axial,
        }
    }

    /// Parses and validates TOML text. A parse error keeps the parser's excerpt on its
    /// lines and names the field by its dotted path (`rubber.shear_modulu: ...`).
    pub fn from_toml_str(text: &str) -> Result<Self, ParamError> {
        let spec: BearingSpec = toml::from_str(text).map_err(|e| {
            let path = toml::from_str::<toml::Table>(text)
                .ok()
                .and_then(|t| serde_json::to_value(t).ok())
                .and_then(|v| parse_error::culprit::<BearingSpec>(&v));
            let message = parse_error::multiline(&parse_error::plain(&e.to_string()));
            ParamError::Parse {
                format: "TOML",
                message: match path {
                    Some(p) => format!("{p}: {message}"),
                    None => message,
                },
            }
        })?;
        Self::new(spec)
    }

    /// Parses and validates JSON text. A syntax error gives its line and column; a
    /// schema error (unknown field, wrong type) names the field by its dotted path
    /// instead: JSON a tool generated from a dictionary has no lines to point at.
    pub fn from_json_str(text: &str) -> Result<Self, ParamError> {
        if !text.trim_start().starts_with('{') {
            return Err(ParamError::Parse {
                format: "JSON",
                message: "the text must be a JSON object (`{...}`, the parameter tables) at \
                          the top level"
                    .into(),
            });
        }
        let spec: BearingSpec = serde_json::from_str(text).map_err(|e| {
            let message = plain_json(text, &e);
            ParamError::Parse {
                format: "JSON",
                message: crate::error::excerpt(&message),
            }
        })?;
        Self::new(spec)
    }

    /// Serialises to TOML (round-trips through [`BearingParams::from_toml_str`]). A
    /// validated spec (finite numbers) always serialises; were it ever not to, the text is
    /// a TOML comment with the reason, which does not parse back (never a panic).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.spec).unwrap_or_else(|e| format!("# cannot serialise: {e}\n"))
    }

    /// Serialises to JSON (round-trips through [`BearingParams::from_json_str`]); as
    /// [`BearingParams::to_toml_string`], never a panic.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(&self.spec).unwrap_or_else(|e| {
            format!(
                "\"cannot serialise: {}\"",
                crate::error::excerpt(&e.to_string())
            )
        })
    }

    /// A built-in preset by name (see [`PRESETS`]).
    pub fn preset(name: &str) -> Result<Self, ParamError> {
        let spec = match name {
            "thesis-elastomeric" => thesis_elastomeric_spec(),
            "thesis-lrb" => thesis_lrb_spec(),
            other => {
                return Err(ParamError::UnknownPreset {
                    name: other.to_string(),
                    known: PRESETS,
                });
            }
        };
        Self::new(spec)
    }

    /// The values outside their plausible physical range, each a likely unit slip
    /// ([`plausibility::check`], `docs/reliability.md` §1): empty for every preset and
    /// shipped example. Callers show them (the CLI on stderr, the C ABI through
    /// `lrb_params_warning`).
    pub fn warnings(&self) -> Vec<Warning> {
        plausibility::check(&self.spec)
    }

    /// The parameters as written (after defaults).
    pub fn spec(&self) -> &BearingSpec {
        &self.spec
    }

    /// Derived quantities.
    pub fn derived(&self) -> &Derived {
        &self.derived
    }

    /// The vertical-spring section.
    pub fn section(&self) -> &Section {
        &self.section
    }

    /// The shear spring.
    pub fn shear_spring(&self) -> &ShearSpring {
        &self.shear
    }

    /// The lead core, if any.
    pub fn lead(&self) -> Option<&LeadCore> {
        self.lead.as_ref()
    }

    /// The lead core's heating, if it is on.
    pub fn heating(&self) -> Option<&Heating> {
        self.heating.as_ref()
    }

    /// The lead core's axial-load dependence, if it is on (`docs/theory.md` §14).
    pub fn lead_axial(&self) -> Option<&AxialStrength> {
        self.lead_axial.as_ref()
    }

    /// A copy with other values, revalidated (for parameter studies and tests).
    pub fn with_spec(&self, f: impl FnOnce(&mut BearingSpec)) -> Result<Self, ParamError> {
        let mut spec = self.spec.clone();
        f(&mut spec);
        Self::new(spec)
    }

    /// Force scale of the residual: `G0·Ab` (shear force at 100 % strain), or the lead's
    /// characteristic strength if larger.
    pub fn force_scale(&self) -> f64 {
        let fs = self.spec.rubber.shear_modulus * self.derived.bonded_area;
        match &self.lead {
            Some(l) => fs.max(l.characteristic_strength()),
            None => fs,
        }
    }

    /// Length scale of the residual: the total rubber thickness `Tr`.
    pub fn length_scale(&self) -> f64 {
        self.derived.rubber_thickness
    }
}

/// A JSON error in words: a syntax error with its position, a schema error (the data
/// parsed, a field is unknown or mistyped) by the field's path instead.
fn plain_json(text: &str, e: &serde_json::Error) -> String {
    let value = match e.classify() {
        serde_json::error::Category::Data => serde_json::from_str::<serde_json::Value>(text).ok(),
        _ => None,
    };
    match value {
        Some(v) => parse_error::schema_message::<BearingSpec>(&v, &e.to_string()),
        None => parse_error::plain(&e.to_string()),
    }
}

/// The heating constants of a core (`docs/theory.md` §13) in the model's units: the SI
/// constants of the file with the core's geometry converted to metres (the core's
/// diameter is `Di`, its height the bearing's `H`, the steel in it `(N−1)·ts`).
fn heating_of(h: &HeatingSpec, g: &Geometry, units: &UnitSystem) -> Heating {
    let radius = 0.5 * g.inner_diameter * units.length_m;
    let height = g.height() * units.length_m;
    let shims = f64::from(g.layers.saturating_sub(1)) * g.shim_thickness * units.length_m;
    let rho_c = h.lead_density * h.lead_specific_heat;
    // J/°C, then in model energy (force·length) per °C.
    let capacity_j = rho_c * PI * radius * radius * height;
    Heating {
        heat_capacity: capacity_j / (units.force_n * units.length_m),
        initial_temperature: h.initial_temperature,
        decay: h.strength_decay,
        cutoff_temperature: h.cutoff_temperature,
        melting_temperature: h.melting_temperature,
        floor: h.molten_strength,
        conduction: h.conduction.then(|| Conduction {
            rate: h.steel_conductivity / (radius * rho_c * height),
            diffusivity: h.steel_diffusivity / (radius * radius),
            shim: 1.274 * shims / radius,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_have_the_thesis_derived_values() {
        let e = BearingParams::preset("thesis-elastomeric").unwrap();
        let d = e.derived();
        assert!((d.shape_factor - 10.1667).abs() < 1e-3);
        assert!((d.compression_modulus - 0.4644).abs() < 1e-3);
        assert_eq!(d.height, 117.0);
        assert!((d.critical_load - 439.0).abs() < 2.0, "{}", d.critical_load);
        let l = BearingParams::preset("thesis-lrb").unwrap();
        assert!((l.derived().shape_factor - 12.173).abs() < 1e-3);
        assert!((l.lead().unwrap().characteristic_strength() - 4.95).abs() < 1e-12);
        assert!(matches!(
            BearingParams::preset("nope"),
            Err(ParamError::UnknownPreset { .. })
        ));
    }

    #[test]
    fn toml_and_json_round_trip() {
        for name in PRESETS {
            let p = BearingParams::preset(name).unwrap();
            let t = BearingParams::from_toml_str(&p.to_toml_string()).unwrap();
            assert_eq!(t, p);
            let j = BearingParams::from_json_str(&p.to_json_string()).unwrap();
            assert_eq!(j, p);
        }
    }
}
