//! Bearing parameters: the serde wire format (TOML for people, JSON for tools), its
//! validation, the built-in presets and the derived quantities of MODEL.md §1, computed
//! once when a parameter set is accepted.
//!
//! Units: any consistent set; the presets, the docs and the CLI use **kN, mm, s**
//! (moduli in kN/mm²: 1.08 MPa = 1.08e-3 kN/mm²). The model has no dimensional
//! constants, so a consistent SI set works unchanged; `units` is recorded, not converted.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use crate::bearing_equations::{Drive, LeadHistory, Unknowns, linearize};
use crate::error::{ParamError, ParamViolation};
use crate::geometry::Geometry;
use crate::kernel::{Tangent, tangent_from};
use crate::lead_core::LeadCore;
use crate::section::Section;
use crate::shear_spring::ShearSpring;

/// Names of the built-in presets.
pub const PRESETS: &[&str] = &["thesis-elastomeric", "thesis-lrb"];

/// Geometry as written in a parameter file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Outer diameter `Do` (mm).
    pub outer_diameter: f64,
    /// Inner diameter `Di` (mm): mandrel hole or lead core, 0 for a solid bearing.
    pub inner_diameter: f64,
    /// Single rubber layer thickness `tr` (mm).
    pub rubber_layer_thickness: f64,
    /// Number of rubber layers `N`.
    pub rubber_layers: i64,
    /// Steel shim thickness `ts` (mm).
    pub shim_thickness: f64,
}

/// How the shape factor is obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShapeFactor {
    /// `S = (Do−Di)/(4 tr)`: hole free to bulge (elastomeric bearing, Eq. 10.17 value).
    HoleFree,
    /// `S = (Do²−Di²)/(4 Do tr)`: lead-filled hole (LRB, 12.17).
    LeadFilled,
    /// Given directly.
    Value(f64),
}

impl Serialize for ShapeFactor {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ShapeFactor::HoleFree => s.serialize_str("hole-free"),
            ShapeFactor::LeadFilled => s.serialize_str("lead-filled"),
            ShapeFactor::Value(v) => s.serialize_f64(*v),
        }
    }
}

impl<'de> Deserialize<'de> for ShapeFactor {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = ShapeFactor;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("\"hole-free\", \"lead-filled\" or a positive number")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<ShapeFactor, E> {
                Ok(ShapeFactor::Value(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<ShapeFactor, E> {
                Ok(ShapeFactor::Value(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ShapeFactor, E> {
                Ok(ShapeFactor::Value(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<ShapeFactor, E> {
                match v {
                    "hole-free" => Ok(ShapeFactor::HoleFree),
                    "lead-filled" => Ok(ShapeFactor::LeadFilled),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// Rubber as written in a parameter file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RubberSpec {
    /// Initial shear modulus `G0` (kN/mm²; 1.08 MPa = 1.08e-3).
    pub shear_modulus: f64,
    /// Shape factor rule or value.
    pub shape_factor: ShapeFactor,
    /// Bulk modulus `K` (kN/mm²); absent = incompressible rubber.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bulk_modulus: Option<f64>,
    /// Softening coefficient `c` of `G(u) = G0·[1 − c·tanh(|u|/Tr)]` (thesis: 0.25).
    #[serde(default = "default_softening")]
    pub shear_softening: f64,
    /// Cavitation stress `σy` of the vertical springs (kN/mm²); absent = `3·G0` (Gent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cavitation_stress: Option<f64>,
    /// Post-cavitation stiffness ratio `a_t ≥ 0` (thesis: 0).
    #[serde(default)]
    pub tension_post_yield_ratio: f64,
}

fn default_softening() -> f64 {
    0.25
}

/// Vertical-spring discretisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// Springs per set `n` (even, ≥ 4; thesis: 20).
    #[serde(default = "default_springs")]
    pub springs: i64,
}

fn default_springs() -> i64 {
    20
}

impl Default for SectionSpec {
    fn default() -> Self {
        SectionSpec { springs: 20 }
    }
}

/// Bouc–Wen lead core as written in a parameter file (Nagarajaiah convention; see
/// [`crate::lead_core`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeadSpec {
    /// Elastic stiffness `k` (kN/mm).
    pub stiffness: f64,
    /// Post/pre-yield stiffness ratio `α`, `0 ≤ α < 1`.
    pub alpha: f64,
    /// Yield displacement `uy` (mm), > 0.
    pub yield_displacement: f64,
    /// Exponent `n_bw` > 0.
    #[serde(default = "default_exponent")]
    pub exponent: f64,
    /// `β` (multiplies `u̇·|z|^n`).
    #[serde(default = "default_beta")]
    pub beta: f64,
    /// `γ` (multiplies `|u̇|·z·|z|^(n−1)`).
    #[serde(default = "default_gamma")]
    pub gamma: f64,
}

fn default_exponent() -> f64 {
    2.0
}
fn default_beta() -> f64 {
    0.1
}
fn default_gamma() -> f64 {
    0.9
}

/// A parameter file as written: every field by name, unknown fields rejected, nothing
/// validated yet. [`BearingParams`] is the validated form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingSpec {
    /// Free-form name (shown in outputs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Unit system label; the model is unit-consistent, this is recorded, not converted.
    #[serde(default = "default_units")]
    pub units: String,
    /// Geometry.
    pub geometry: GeometrySpec,
    /// Rubber.
    pub rubber: RubberSpec,
    /// Vertical-spring discretisation.
    #[serde(default)]
    pub section: SectionSpec,
    /// Lead core; absent for an elastomeric bearing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lead: Option<LeadSpec>,
}

fn default_units() -> String {
    "kN-mm-s".to_string()
}

/// Quantities derived once from a validated parameter set (MODEL.md §1).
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
    /// (MODEL.md §4), linear springs.
    pub critical_load: f64,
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
    initial_tangent: Tangent,
    initial_sensitivities_3d: crate::bearing_equations_3d::DriveJacobian,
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

struct Checker {
    out: Vec<ParamViolation>,
}

impl Checker {
    fn fail(&mut self, field: &str, value: impl std::fmt::Display, limit: impl Into<String>) {
        self.out.push(ParamViolation {
            field: field.to_string(),
            limit: limit.into(),
            value: value.to_string(),
        });
    }
    /// Finite and satisfying `ok`, else a violation with `limit`.
    fn num(&mut self, field: &str, v: f64, ok: bool, limit: &str) -> bool {
        if !v.is_finite() {
            self.fail(field, v, "must be a finite number");
            false
        } else if !ok {
            self.fail(field, v, limit);
            false
        } else {
            true
        }
    }
}

impl BearingParams {
    /// Validates `spec` (every violated limit is reported, each naming its field) and
    /// computes the derived quantities.
    pub fn new(spec: BearingSpec) -> Result<Self, ParamError> {
        let mut c = Checker { out: Vec::new() };
        let g = &spec.geometry;
        let r = &spec.rubber;
        c.num(
            "geometry.outer_diameter",
            g.outer_diameter,
            g.outer_diameter > 0.0,
            "must be > 0",
        );
        if c.num(
            "geometry.inner_diameter",
            g.inner_diameter,
            g.inner_diameter >= 0.0,
            "must be >= 0",
        ) && g.outer_diameter.is_finite()
            && g.inner_diameter >= g.outer_diameter
        {
            c.fail(
                "geometry.inner_diameter",
                g.inner_diameter,
                format!("must be < geometry.outer_diameter = {}", g.outer_diameter),
            );
        }
        c.num(
            "geometry.rubber_layer_thickness",
            g.rubber_layer_thickness,
            g.rubber_layer_thickness > 0.0,
            "must be > 0",
        );
        if !(1..=100_000).contains(&g.rubber_layers) {
            c.fail(
                "geometry.rubber_layers",
                g.rubber_layers,
                "must be an integer in 1..=100000",
            );
        }
        c.num(
            "geometry.shim_thickness",
            g.shim_thickness,
            g.shim_thickness > 0.0,
            "must be > 0",
        );
        c.num(
            "rubber.shear_modulus",
            r.shear_modulus,
            r.shear_modulus > 0.0,
            "must be > 0 (kN/mm^2: 1 MPa = 1e-3)",
        );
        if let ShapeFactor::Value(s) = r.shape_factor {
            c.num("rubber.shape_factor", s, s > 0.0, "must be > 0");
        }
        if let Some(k) = r.bulk_modulus {
            c.num(
                "rubber.bulk_modulus",
                k,
                k > 0.0,
                "must be > 0 (omit for incompressible)",
            );
        }
        c.num(
            "rubber.shear_softening",
            r.shear_softening,
            (0.0..1.0).contains(&r.shear_softening),
            "must satisfy 0 <= c < 1",
        );
        if let Some(s) = r.cavitation_stress {
            c.num(
                "rubber.cavitation_stress",
                s,
                s > 0.0,
                "must be > 0 (omit for 3*G0)",
            );
        }
        c.num(
            "rubber.tension_post_yield_ratio",
            r.tension_post_yield_ratio,
            (0.0..=1.0).contains(&r.tension_post_yield_ratio),
            "must satisfy 0 <= a_t <= 1",
        );
        let n = spec.section.springs;
        if !(4..=10_000).contains(&n) || n % 2 != 0 {
            c.fail("section.springs", n, "must be an even integer in 4..=10000");
        }
        if let Some(l) = &spec.lead {
            c.num(
                "lead.stiffness",
                l.stiffness,
                l.stiffness > 0.0,
                "must be > 0",
            );
            c.num(
                "lead.alpha",
                l.alpha,
                (0.0..1.0).contains(&l.alpha),
                "must satisfy 0 <= alpha < 1",
            );
            c.num(
                "lead.yield_displacement",
                l.yield_displacement,
                l.yield_displacement > 0.0,
                "must be > 0",
            );
            c.num("lead.exponent", l.exponent, l.exponent > 0.0, "must be > 0");
            let b = c.num("lead.beta", l.beta, true, "");
            let gm = c.num("lead.gamma", l.gamma, true, "");
            if b && gm {
                if l.beta + l.gamma <= 0.0 {
                    c.fail(
                        "lead.beta + lead.gamma",
                        l.beta + l.gamma,
                        "must be > 0 (otherwise z is unbounded)",
                    );
                }
                if l.gamma < l.beta {
                    c.fail(
                        "lead.gamma",
                        l.gamma,
                        format!(
                            "must be >= lead.beta = {} (keeps z bounded and the backward-Euler \
                             step unique; Nagarajaiah convention, OpenSees/Park-Wen swap the names)",
                            l.beta
                        ),
                    );
                }
            }
        }
        if !c.out.is_empty() {
            return Err(ParamError::Invalid(c.out));
        }
        Ok(Self::build(spec))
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
        let section = Section::new(
            &areas,
            &ys,
            ec,
            sigma_y,
            r.tension_post_yield_ratio,
            spring_length,
        );
        let ks0 = r.shear_modulus * ab / tr;
        let shear = ShearSpring {
            k0: ks0,
            softening: r.shear_softening,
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
        let mut params = BearingParams {
            spec,
            derived,
            section,
            shear,
            lead,
            initial_tangent: Tangent {
                k: nalgebra::Matrix2::zeros(),
                moment: nalgebra::RowVector2::zeros(),
                sensitivities: nalgebra::SMatrix::zeros(),
            },
            initial_sensitivities_3d: nalgebra::SMatrix::zeros(),
        };
        // The virgin state X = 0 solves R(X; 0) = 0 exactly; its condensed tangent is the
        // initial (elastic) tangent.
        let zero = Unknowns::zeros();
        let lin = linearize(
            &params,
            &zero,
            Drive { u: 0.0, w: 0.0 },
            LeadHistory { u0: 0.0, z0: 0.0 },
        )
        .expect("the unloaded section always has equilibrium");
        params.initial_tangent =
            tangent_from(&params, &lin).expect("the virgin Jacobian is regular");
        let mut lin3 = crate::bearing_equations_3d::Linearization::default();
        crate::bearing_equations_3d::linearize_into(
            &params,
            &nalgebra::SVector::zeros(),
            &nalgebra::Vector3::zeros(),
            &crate::bearing_equations_3d::LeadHistory3 {
                u0: nalgebra::Vector2::zeros(),
                z0: nalgebra::Vector2::zeros(),
            },
            &mut lin3,
        )
        .expect("the unloaded section always has equilibrium");
        params.initial_sensitivities_3d = crate::local_newton::condense(
            &crate::bearing_equations_3d::SpatialBearing(&params),
            &lin3,
        )
        .expect("the virgin Jacobian is regular");
        params
    }

    /// Sensitivities `dX/dd` of the spatial bearing at the virgin state (its initial
    /// tangent).
    pub fn initial_tangent_3d(&self) -> &crate::bearing_equations_3d::DriveJacobian {
        &self.initial_sensitivities_3d
    }

    /// The initial (elastic) tangent at the virgin state.
    pub fn initial_tangent(&self) -> &Tangent {
        &self.initial_tangent
    }

    /// Parses and validates TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, ParamError> {
        let spec: BearingSpec = toml::from_str(text).map_err(|e| ParamError::Parse {
            format: "TOML",
            message: e.to_string().trim().replace('\n', " "),
        })?;
        Self::new(spec)
    }

    /// Parses and validates JSON text.
    pub fn from_json_str(text: &str) -> Result<Self, ParamError> {
        let spec: BearingSpec = serde_json::from_str(text).map_err(|e| ParamError::Parse {
            format: "JSON",
            message: e.to_string(),
        })?;
        Self::new(spec)
    }

    /// Serialises to TOML (round-trips through [`BearingParams::from_toml_str`]).
    pub fn to_toml_string(&self) -> String {
        toml::to_string(&self.spec).expect("a validated spec always serialises")
    }

    /// Serialises to JSON (round-trips through [`BearingParams::from_json_str`]).
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(&self.spec).expect("a validated spec always serialises")
    }

    /// A built-in preset by name (see [`PRESETS`]).
    pub fn preset(name: &str) -> Result<Self, ParamError> {
        let spec = match name {
            "thesis-elastomeric" => thesis_elastomeric_spec(),
            "thesis-lrb" => thesis_lrb_spec(),
            other => return Err(ParamError::UnknownPreset(other.to_string())),
        };
        Self::new(spec)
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

/// Thesis Table 3-1 elastomeric specimen (Sanchez et al. type 1): `G0 = 1.08 MPa`,
/// `Do = 152`, `Di = 30`, `tr = ts = 3`, `N = 20`, hole-free `S = 10.17`, `c = 0.25`,
/// 20 springs per set, no tension stiffness after cavitation.
pub fn thesis_elastomeric_spec() -> BearingSpec {
    BearingSpec {
        name: Some("thesis-elastomeric".into()),
        units: default_units(),
        geometry: GeometrySpec {
            outer_diameter: 152.0,
            inner_diameter: 30.0,
            rubber_layer_thickness: 3.0,
            rubber_layers: 20,
            shim_thickness: 3.0,
        },
        rubber: RubberSpec {
            shear_modulus: 1.08e-3,
            shape_factor: ShapeFactor::HoleFree,
            bulk_modulus: None,
            shear_softening: 0.25,
            cavitation_stress: None,
            tension_post_yield_ratio: 0.0,
        },
        section: SectionSpec { springs: 20 },
        lead: None,
    }
}

/// Thesis Table 4-1 LRB as the thesis ran it (code A.2): the same rubber with
/// `G0 = 1.08 MPa` (Table 4-1 prints 1.11, MODEL.md §1), lead-filled `S = 12.17`, and the
/// lead core `k = 0.4 kN/mm`, `α = 0.01`, `uy = 12.5 mm`, `n = 2`, `β = 0.1`, `γ = 0.9`.
pub fn thesis_lrb_spec() -> BearingSpec {
    let mut s = thesis_elastomeric_spec();
    s.name = Some("thesis-lrb".into());
    s.rubber.shape_factor = ShapeFactor::LeadFilled;
    s.lead = Some(LeadSpec {
        stiffness: 0.4,
        alpha: 0.01,
        yield_displacement: 12.5,
        exponent: 2.0,
        beta: 0.1,
        gamma: 0.9,
    });
    s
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
            Err(ParamError::UnknownPreset(_))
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
