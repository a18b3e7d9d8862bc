//! The parameter file as written (serde wire format, TOML for people, JSON for tools):
//! every field by name, unknown fields rejected, defaults filled in, nothing validated.
//! [`super::BearingParams`] is the validated form.

use serde::{Deserialize, Serialize};

use crate::physics::shear_spring::LargeStrain;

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
    /// Softening coefficient `c` of the thesis law `G(u) = G0·[1 − c·tanh(|u|/Tr)]`
    /// (thesis: 0.25); not used when `large_strain` is given.
    #[serde(default = "default_softening")]
    pub shear_softening: f64,
    /// The large-strain law `G = G0·g(|u|/Tr)` instead of the thesis's softening, with
    /// `G0` the nominal modulus at 100 % (`docs/theory.md` §3.1); absent = the thesis law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub large_strain: Option<LargeStrainSpec>,
    /// Cavitation stress `σy` of the vertical springs (kN/mm²); absent = `3·G0` (Gent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cavitation_stress: Option<f64>,
    /// Linear post-cavitation tail `a_t ≥ 0`, a ratio to `Ec` (thesis: 0).
    #[serde(default)]
    pub tension_post_yield_ratio: f64,
    /// Post-cavitation envelope: `"plateau"` (flat at the cavitation stress: the thesis's
    /// law, the default, the one `docs/validation.md` §1 validates) or `"kumar"` (the
    /// hardening envelope of Constantinou et al. 2007 / Kumar et al. 2015).
    #[serde(default)]
    pub tension_envelope: TensionEnvelope,
    /// Kumar's `kc` (1/length, in the model's length unit) of the envelope
    /// `σc·[1 + (1 − e^{−kc·Tr·(ε−εc)})/(kc·Tr)]`; absent = 10 per metre, converted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cavitation_hardening: Option<f64>,
    /// Largest loss of cavitation strength `φ_max` in `[0, 1)` (default 0: no memory, the
    /// thesis's nonlinear-elastic springs; Kumar et al. 2015 use 0.5).
    #[serde(default)]
    pub tension_damage: f64,
    /// Damage rate `a > 0` of `φ = φ_max·[1 − e^{−a(ε_max−εc)/εc}]` (default 1).
    #[serde(default = "default_damage_rate")]
    pub tension_damage_rate: f64,
}

fn default_softening() -> f64 {
    0.25
}

/// The large-strain rubber law `g(γ) = 1 + a·(e^{−γ/γa} − e^{−1/γa}) + b·(γ^m − 1)`
/// (`docs/theory.md` §3.1); every field defaults to the fit of Kikuchi et al. (2010).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LargeStrainSpec {
    /// Softening amplitude `a ≥ 0` (default 0.822).
    #[serde(default = "default_ls_softening")]
    pub softening: f64,
    /// Softening strain `γa > 0` (default 0.472).
    #[serde(default = "default_ls_softening_strain")]
    pub softening_strain: f64,
    /// Stiffening coefficient `b ≥ 0` (default 8.36e-4).
    #[serde(default = "default_ls_stiffening")]
    pub stiffening: f64,
    /// Stiffening exponent `m` in `[2, 8]` (default 4).
    #[serde(default = "default_ls_exponent")]
    pub exponent: f64,
}

impl Default for LargeStrainSpec {
    fn default() -> Self {
        LargeStrainSpec {
            softening: default_ls_softening(),
            softening_strain: default_ls_softening_strain(),
            stiffening: default_ls_stiffening(),
            exponent: default_ls_exponent(),
        }
    }
}

impl LargeStrainSpec {
    /// The law these fields describe.
    pub fn law(&self) -> LargeStrain {
        LargeStrain {
            softening: self.softening,
            softening_strain: self.softening_strain,
            stiffening: self.stiffening,
            exponent: self.exponent,
        }
    }
}

fn default_ls_softening() -> f64 {
    LargeStrain::KIKUCHI_2010.softening
}

fn default_ls_softening_strain() -> f64 {
    LargeStrain::KIKUCHI_2010.softening_strain
}

fn default_ls_stiffening() -> f64 {
    LargeStrain::KIKUCHI_2010.stiffening
}

fn default_ls_exponent() -> f64 {
    LargeStrain::KIKUCHI_2010.exponent
}

fn default_damage_rate() -> f64 {
    1.0
}

/// The post-cavitation envelope of the vertical springs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TensionEnvelope {
    /// Flat at the cavitation stress (the thesis, the default; a linear tail `a_t` may be
    /// added).
    #[default]
    Plateau,
    /// Kumar et al. (2015): hardening with decaying slope to `σc·(1 + 1/(kc·Tr))`.
    Kumar,
}

/// Limit states of the bearing, reported when first exceeded (`docs/theory.md` §12).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSpec {
    /// Rubber shear strain `|u|/Tr` at rupture (default 4.0 = 400 %: the middle of the
    /// 300–450 % ultimate strains of tested bearings).
    #[serde(default = "default_rupture_shear_strain")]
    pub rupture_shear_strain: f64,
    /// Lateral displacement capacity (length), e.g. a moat gap or the roll-out of a
    /// doweled bearing; absent = none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub displacement_capacity: Option<f64>,
    /// Tensile strain of the rubber at rupture, the largest spring strain (default 1.0 =
    /// 100 %).
    #[serde(default = "default_tensile_rupture_strain")]
    pub tensile_rupture_strain: f64,
}

fn default_rupture_shear_strain() -> f64 {
    4.0
}

fn default_tensile_rupture_strain() -> f64 {
    1.0
}

impl Default for LimitsSpec {
    fn default() -> Self {
        LimitsSpec {
            rupture_shear_strain: default_rupture_shear_strain(),
            displacement_capacity: None,
            tensile_rupture_strain: default_tensile_rupture_strain(),
        }
    }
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
/// [`crate::physics::lead_core`]).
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
    /// Lead-core heating (`docs/theory.md` §13); absent: the lead keeps its strength.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heating: Option<HeatingSpec>,
    /// Axial-load-dependent strength (`docs/theory.md` §14); absent: independent of `P`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial_load: Option<AxialLoadSpec>,
}

/// Axial-load-dependent lead strength (Ryan, Kelly & Chopra 2005): the characteristic
/// strength times `max(1 − exp(−P/P0), floor)`, `P` the bearing's own axial compression.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxialLoadSpec {
    /// `P0` (kN): the compression at which the strength is `1 − 1/e` of nominal.
    pub reference_load: f64,
    /// Floor of the factor (tension, small compression), `0 < floor <= 1`.
    #[serde(default = "default_axial_floor")]
    pub floor: f64,
}

fn default_axial_floor() -> f64 {
    0.01
}

/// Lead-core heating as written in a parameter file. The constants are physical
/// constants **in SI units whatever the file's `units`** (their defaults are those of
/// Kalpakidis & Constantinou 2009); the library converts them into the model's units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatingSpec {
    /// Initial (and ambient) temperature of the bearing, °C.
    #[serde(default = "default_initial_temperature")]
    pub initial_temperature: f64,
    /// Strength decay `E2` of `σ_L = σ_L0·exp(−E2·ΔT)`, 1/°C.
    #[serde(default = "default_strength_decay")]
    pub strength_decay: f64,
    /// End of the exponential strength law, °C (LeadRubberX2: 250).
    #[serde(default = "default_cutoff_temperature")]
    pub cutoff_temperature: f64,
    /// Melting point of lead, °C: the strength is down to `molten_strength` there.
    #[serde(default = "default_melting_temperature")]
    pub melting_temperature: f64,
    /// Strength factor of molten lead (a floor that keeps the core's law defined).
    #[serde(default = "default_molten_strength")]
    pub molten_strength: f64,
    /// Density of lead `ρ_L`, kg/m³.
    #[serde(default = "default_lead_density")]
    pub lead_density: f64,
    /// Specific heat of lead `c_L`, J/(kg·°C).
    #[serde(default = "default_lead_specific_heat")]
    pub lead_specific_heat: f64,
    /// Thermal conductivity of steel `k_s`, W/(m·°C).
    #[serde(default = "default_steel_conductivity")]
    pub steel_conductivity: f64,
    /// Thermal diffusivity of steel `α_s`, m²/s.
    #[serde(default = "default_steel_diffusivity")]
    pub steel_diffusivity: f64,
    /// Heat conduction into the shims and end plates (needs the step's time increment);
    /// `false`: an adiabatic core.
    #[serde(default = "default_true")]
    pub conduction: bool,
}

impl Default for HeatingSpec {
    fn default() -> Self {
        HeatingSpec {
            initial_temperature: default_initial_temperature(),
            strength_decay: default_strength_decay(),
            cutoff_temperature: default_cutoff_temperature(),
            melting_temperature: default_melting_temperature(),
            molten_strength: default_molten_strength(),
            lead_density: default_lead_density(),
            lead_specific_heat: default_lead_specific_heat(),
            steel_conductivity: default_steel_conductivity(),
            steel_diffusivity: default_steel_diffusivity(),
            conduction: true,
        }
    }
}

fn default_initial_temperature() -> f64 {
    20.0
}
fn default_strength_decay() -> f64 {
    0.0069
}
fn default_cutoff_temperature() -> f64 {
    250.0
}
fn default_melting_temperature() -> f64 {
    327.0
}
fn default_molten_strength() -> f64 {
    0.01
}
fn default_lead_density() -> f64 {
    11_200.0
}
fn default_lead_specific_heat() -> f64 {
    130.0
}
fn default_steel_conductivity() -> f64 {
    50.0
}
fn default_steel_diffusivity() -> f64 {
    1.41e-5
}
fn default_true() -> bool {
    true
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
/// validated yet. [`super::BearingParams`] is the validated form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingSpec {
    /// Free-form name (shown in outputs).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Unit system: `"kN-mm-s"` (default), `"N-m-s"` or `"kip-in-s"`; sets the
    /// conversion of the dimensional defaults (the model equations are unit-consistent).
    #[serde(default = "default_units")]
    pub units: String,
    /// Strict mode: a value outside its plausible physical range (a likely unit slip,
    /// [`super::plausibility`]) is an error instead of a warning. Default `false`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub strict: bool,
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
    /// Limit states.
    #[serde(default)]
    pub limits: LimitsSpec,
}

pub(crate) fn default_units() -> String {
    "kN-mm-s".to_string()
}

/// Thesis Table 3-1 elastomeric specimen (Sanchez et al. type 1): `G0 = 1.08 MPa`,
/// `Do = 152`, `Di = 30`, `tr = ts = 3`, `N = 20`, hole-free `S = 10.17`, `c = 0.25`,
/// 20 springs per set, the thesis's springs in tension: flat at the cavitation stress, no
/// tail, no damage memory.
pub fn thesis_elastomeric_spec() -> BearingSpec {
    BearingSpec {
        name: Some("thesis-elastomeric".into()),
        units: default_units(),
        strict: false,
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
            large_strain: None,
            cavitation_stress: None,
            tension_post_yield_ratio: 0.0,
            tension_envelope: TensionEnvelope::Plateau,
            cavitation_hardening: None,
            tension_damage: 0.0,
            tension_damage_rate: default_damage_rate(),
        },
        section: SectionSpec { springs: 20 },
        lead: None,
        limits: LimitsSpec::default(),
    }
}

/// Thesis Table 4-1 LRB as the thesis ran it (code A.2): the same rubber with
/// `G0 = 1.08 MPa` (Table 4-1 prints 1.11; `docs/theory.md` §1 "The thesis specimens"),
/// lead-filled `S = 12.17`, and the lead core `k = 0.4 kN/mm`, `α = 0.01`, `uy = 12.5 mm`, `n = 2`, `β = 0.1`, `γ = 0.9`.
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
        heating: None,
        axial_load: None,
    });
    s
}
