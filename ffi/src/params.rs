//! Parameter handles: from TOML text, JSON text, a built-in preset or a flat array of
//! doubles (for UMAT/UEL-style `PROPS` hosts). All go through the core validation
//! (`BearingParams::new`), which names every violated limit.

use std::ffi::{CString, c_char};
use std::sync::{Arc, OnceLock};

use lead_rubber::BearingParams;
use lead_rubber::params::units::{FORCE_UNITS, LENGTH_UNITS};
use lead_rubber::params::{
    BearingSpec, GeometrySpec, LeadSpec, LimitsSpec, RubberSpec, SectionSpec, ShapeFactor,
    UnitSystem,
};

use crate::layout::{RECORDS, Variable};
use crate::ptr::{self, Out};
use crate::status::{
    Error, LRB_ERR_BAD_LENGTH, LRB_ERR_INVALID_PARAMS, guard, guard_value, lrb_status,
};

/// Immutable, validated bearing parameters (opaque). Shareable: any number of elements
/// and threads may use one `lrb_params` at the same time. Elements keep their own
/// reference, so it may be freed while elements made from it are still alive.
pub struct lrb_params {
    pub(crate) params: Arc<BearingParams>,
    /// The name tables of its four record layouts (`layout::Record`), built on first use
    /// and owned here: the strings `lrb_state_variable` & co. hand out live as long as
    /// the handle.
    pub(crate) tables: [OnceLock<Box<[Variable]>>; RECORDS],
    /// The flat array it was made from (`lrb_params_from_values`, padded with `+0.0` to
    /// 18 entries), which `lrb_params_to_values` gives back bit for bit: the parameter set
    /// cannot carry what it normalises (`-0.0` read as 0, entries 13 to 17 without a lead
    /// core).
    pub(crate) values: Option<[f64; LRB_PARAM_VALUES_LEN]>,
    /// Its plausibility warnings as NUL-terminated text (`lrb_params_warning`), built on
    /// first use and owned here.
    pub(crate) warnings: OnceLock<Box<[CString]>>,
}

impl lrb_params {
    pub(crate) fn new(params: BearingParams) -> Self {
        lrb_params {
            params: Arc::new(params),
            tables: [const { OnceLock::new() }; RECORDS],
            values: None,
            warnings: OnceLock::new(),
        }
    }

    /// Its plausibility warnings, one NUL-terminated line each (a NUL inside a field's
    /// text cannot occur: the texts are built from numbers and schema names).
    fn warning_texts(&self) -> &[CString] {
        self.warnings.get_or_init(|| {
            self.params
                .warnings()
                .iter()
                .filter_map(|w| CString::new(w.to_string()).ok())
                .collect()
        })
    }

    /// Its flat array: the one it was made from, else that of its parameter set.
    pub(crate) fn flat_values(&self) -> [f64; LRB_PARAM_VALUES_LEN] {
        self.values.unwrap_or_else(|| to_values(&self.params))
    }
}

/// Number of doubles of the flat parameter array with a lead core (`lrb_params_from_values`).
pub const LRB_PARAM_VALUES_LEN: usize = 18;
/// Number of doubles of the flat parameter array without a lead core (elastomeric bearing).
pub const LRB_PARAM_VALUES_LEN_NO_LEAD: usize = 12;
/// Flat parameter value 6 (shape factor) = -1: the rule `S = (Do - Di)/(4 tr)` (hole free
/// to bulge).
// Written as a subtraction so that the header's macro is parenthesised.
pub const LRB_SHAPE_FACTOR_HOLE_FREE: f64 = 0.0 - 1.0;
/// Flat parameter value 6 (shape factor) = -2: the rule `S = (Do^2 - Di^2)/(4 Do tr)`
/// (lead-filled hole).
pub const LRB_SHAPE_FACTOR_LEAD_FILLED: f64 = 0.0 - 2.0;

/// The flat parameter order: the TOML field each index maps to (units kN, mm).
pub(crate) const VALUE_FIELDS: [&str; LRB_PARAM_VALUES_LEN] = [
    "geometry.outer_diameter",
    "geometry.inner_diameter",
    "geometry.rubber_layer_thickness",
    "geometry.rubber_layers",
    "geometry.shim_thickness",
    "rubber.shear_modulus",
    "rubber.shape_factor",
    "rubber.bulk_modulus",
    "rubber.shear_softening",
    "rubber.cavitation_stress",
    "rubber.tension_post_yield_ratio",
    "section.springs",
    "lead.stiffness",
    "lead.alpha",
    "lead.yield_displacement",
    "lead.exponent",
    "lead.beta",
    "lead.gamma",
];

fn label(i: usize) -> String {
    format!("values[{i}] ({})", VALUE_FIELDS[i])
}

fn integer(v: &[f64], i: usize) -> Result<i64, Error> {
    let x = v[i];
    if x.fract() != 0.0 || x.abs() > 9.0e15 {
        return Err(Error::new(
            LRB_ERR_INVALID_PARAMS,
            format!(
                "{} = {}: must be an integer",
                label(i),
                lead_rubber::error::num(x)
            ),
        ));
    }
    Ok(x as i64)
}

/// The smallest parameter text the schema accepts: every field that has a default is
/// left out, so the rubber it gives carries the schema's defaults of the fields that the
/// flat array has no entry for (the tension law).
const DEFAULTS_TOML: &str = "[geometry]\nouter_diameter = 152.0\ninner_diameter = 30.0\n\
    rubber_layer_thickness = 3.0\nrubber_layers = 20\nshim_thickness = 3.0\n[rubber]\n\
    shear_modulus = 0.00108\nshape_factor = \"hole-free\"\n";

/// A rubber spec whose fields without a flat entry (`tension_envelope`,
/// `cavitation_hardening`, `tension_damage`, `tension_damage_rate`) are the schema's
/// defaults; the flat entries are overwritten by the caller.
fn tension_defaults() -> Result<RubberSpec, Error> {
    let p = BearingParams::from_toml_str(DEFAULTS_TOML).map_err(|e| {
        Error::new(
            LRB_ERR_INVALID_PARAMS,
            format!("internal: the schema's defaults did not parse: {e}"),
        )
    })?;
    Ok(p.spec().rubber.clone())
}

fn length_error(len: usize) -> Error {
    Error::new(
        LRB_ERR_BAD_LENGTH,
        format!(
            "argument `values` has length {len}, expected {LRB_PARAM_VALUES_LEN} (with lead core) \
             or {LRB_PARAM_VALUES_LEN_NO_LEAD} (without)"
        ),
    )
}

/// Builds the parameter spec from the flat array (documented in `docs/ffi.md` and at
/// `lrb_params_from_values`), then validates it through `BearingParams::new`.
pub(crate) fn from_values(v: &[f64]) -> Result<BearingParams, Error> {
    if v.len() != LRB_PARAM_VALUES_LEN && v.len() != LRB_PARAM_VALUES_LEN_NO_LEAD {
        return Err(length_error(v.len()));
    }
    // Entries 13 to 17 are ignored (not even read) when entry 12, `lead.stiffness`, is 0.
    let read = if v.len() == LRB_PARAM_VALUES_LEN && v[12] == 0.0 {
        &v[..=12]
    } else {
        v
    };
    if let Some(i) = read.iter().position(|x| !x.is_finite()) {
        return Err(Error::non_finite(&label(i), v[i]));
    }
    let shape_factor = match v[6] {
        x if x > 0.0 => ShapeFactor::Value(x),
        LRB_SHAPE_FACTOR_HOLE_FREE => ShapeFactor::HoleFree,
        LRB_SHAPE_FACTOR_LEAD_FILLED => ShapeFactor::LeadFilled,
        x => {
            return Err(Error::new(
                LRB_ERR_INVALID_PARAMS,
                format!(
                    "{} = {}: must be > 0 (a value), -1 (hole-free rule) or -2 (lead-filled rule)",
                    label(6),
                    lead_rubber::error::num(x)
                ),
            ));
        }
    };
    let optional = |x: f64| if x == 0.0 { None } else { Some(x) };
    let lead = if v.len() == LRB_PARAM_VALUES_LEN && v[12] != 0.0 {
        Some(LeadSpec {
            stiffness: v[12],
            alpha: v[13],
            yield_displacement: v[14],
            exponent: v[15],
            beta: v[16],
            gamma: v[17],
            heating: None,
            axial_load: None,
        })
    } else {
        None
    };
    let defaults = tension_defaults()?;
    let spec = BearingSpec {
        name: None,
        units: "kN-mm-s".to_string(),
        strict: false,
        geometry: GeometrySpec {
            outer_diameter: v[0],
            inner_diameter: v[1],
            rubber_layer_thickness: v[2],
            rubber_layers: integer(v, 3)?,
            shim_thickness: v[4],
        },
        rubber: RubberSpec {
            shear_modulus: v[5],
            shape_factor,
            bulk_modulus: optional(v[7]),
            shear_softening: v[8],
            large_strain: None,
            cavitation_stress: optional(v[9]),
            tension_post_yield_ratio: v[10],
            ..defaults
        },
        section: SectionSpec {
            springs: integer(v, 11)?,
        },
        lead,
        limits: LimitsSpec::default(),
    };
    BearingParams::new(spec).map_err(|e| {
        let mut err = Error::params(&e);
        if let lead_rubber::ParamError::Invalid(list) = &e {
            // Name the array index next to the field.
            let parts: Vec<String> = list
                .iter()
                .map(|x| match VALUE_FIELDS.iter().position(|f| *f == x.field) {
                    Some(i) => format!("{} = {}: {}", label(i), x.value, x.limit),
                    None => x.to_string(),
                })
                .collect();
            err.msg = format!("invalid parameters: {}", parts.join("; "));
        }
        err
    })
}

/// The flat array of a parameter set (inverse of [`from_values`]).
pub(crate) fn to_values(p: &BearingParams) -> [f64; LRB_PARAM_VALUES_LEN] {
    let s = p.spec();
    let (g, r) = (&s.geometry, &s.rubber);
    let sf = match r.shape_factor {
        ShapeFactor::HoleFree => LRB_SHAPE_FACTOR_HOLE_FREE,
        ShapeFactor::LeadFilled => LRB_SHAPE_FACTOR_LEAD_FILLED,
        ShapeFactor::Value(x) => x,
    };
    let l = s.lead.as_ref();
    [
        g.outer_diameter,
        g.inner_diameter,
        g.rubber_layer_thickness,
        g.rubber_layers as f64,
        g.shim_thickness,
        r.shear_modulus,
        sf,
        r.bulk_modulus.unwrap_or(0.0),
        r.shear_softening,
        r.cavitation_stress.unwrap_or(0.0),
        r.tension_post_yield_ratio,
        s.section.springs as f64,
        l.map_or(0.0, |l| l.stiffness),
        l.map_or(0.0, |l| l.alpha),
        l.map_or(0.0, |l| l.yield_displacement),
        l.map_or(0.0, |l| l.exponent),
        l.map_or(0.0, |l| l.beta),
        l.map_or(0.0, |l| l.gamma),
    ]
}

fn hand_out(out: Out<*mut lrb_params>, p: BearingParams) {
    out.write(Box::into_raw(Box::new(lrb_params::new(p))));
}

/// Parses and validates TOML parameter text (the schema of the core's `BearingSpec`, see
/// docs/ffi.md; units kN, mm, moduli in kN/mm^2). Unknown fields are rejected. `text`
/// need not be NUL-terminated; `len` is its length in bytes. On success
/// `*out` receives a new handle, to be freed with `lrb_params_free`.
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_PARSE` (syntax, unknown field, not UTF-8),
/// `LRB_ERR_INVALID_PARAMS` (every violated limit listed in the message).
///
/// # Safety
/// `text` must be valid for reading `len` bytes; `out` must be valid for writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_from_toml(
    text: *const c_char,
    len: usize,
    out: *mut *mut lrb_params,
) -> lrb_status {
    guard("lrb_params_from_toml", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: caller contract of this function.
        let text = unsafe { ptr::text(text, len, "text") }?;
        let p = BearingParams::from_toml_str(text).map_err(|e| Error::params(&e))?;
        hand_out(out, p);
        Ok(())
    })
}

/// Parses and validates JSON parameter text (same schema as TOML). As
/// `lrb_params_from_toml`.
///
/// # Safety
/// `text` must be valid for reading `len` bytes; `out` must be valid for writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_from_json(
    text: *const c_char,
    len: usize,
    out: *mut *mut lrb_params,
) -> lrb_status {
    guard("lrb_params_from_json", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: caller contract of this function.
        let text = unsafe { ptr::text(text, len, "text") }?;
        let p = BearingParams::from_json_str(text).map_err(|e| Error::params(&e))?;
        hand_out(out, p);
        Ok(())
    })
}

/// A built-in parameter set by NUL-terminated name: `"thesis-lrb"` (Lalwani 2017 Table
/// 4-1 lead-rubber bearing) or `"thesis-elastomeric"` (Table 3-1 elastomeric bearing).
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_UNKNOWN_NAME` (also for a name that is not
/// UTF-8).
///
/// # Safety
/// `name` must be a NUL-terminated string; `out` must be valid for writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_preset(
    name: *const c_char,
    out: *mut *mut lrb_params,
) -> lrb_status {
    guard("lrb_params_preset", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: caller contract of this function.
        let name = unsafe { ptr::name(name, "name") }?;
        let p = BearingParams::preset(&name).map_err(|e| Error::params(&e))?;
        hand_out(out, p);
        Ok(())
    })
}

/// Parameters from a flat array of `len` doubles, for hosts that pass material
/// properties as numbers (Abaqus `PROPS`, OpenSees `-params`). `len` is
/// `LRB_PARAM_VALUES_LEN` (18, with lead core) or `LRB_PARAM_VALUES_LEN_NO_LEAD` (12).
/// Units kN, mm. Order (field of the TOML schema):
///  0 geometry.outer_diameter Do (mm)
///  1 geometry.inner_diameter Di (mm; lead core or hole, 0 = solid)
///  2 geometry.rubber_layer_thickness tr (mm)
///  3 geometry.rubber_layers N (an integer)
///  4 geometry.shim_thickness ts (mm)
///  5 rubber.shear_modulus G0 (kN/mm^2; 1 MPa = 1e-3)
///  6 rubber.shape_factor S: > 0 a value, `LRB_SHAPE_FACTOR_HOLE_FREE` (-1) or
///    `LRB_SHAPE_FACTOR_LEAD_FILLED` (-2) for the rules
///  7 rubber.bulk_modulus K (kN/mm^2; 0 = incompressible)
///  8 rubber.shear_softening c (thesis 0.25)
///  9 rubber.cavitation_stress sigma_y (kN/mm^2; 0 = 3 G0)
/// 10 rubber.tension_post_yield_ratio a_t (thesis 0)
/// 11 section.springs n (an even integer, thesis 20)
/// 12 lead.stiffness k (kN/mm; 0 = no lead core, entries 13 to 17 then ignored: not
///    read, any value accepted there)
/// 13 lead.alpha (post/pre-yield ratio)
/// 14 lead.yield_displacement uy (mm)
/// 15 lead.exponent n (thesis 2)
/// 16 lead.beta (thesis 0.1)
/// 17 lead.gamma (thesis 0.9)
///
/// The fields of the TOML schema that have no entry here take the schema's defaults:
/// the tension law `rubber.tension_envelope = "plateau"` (the thesis presets' law),
/// `rubber.cavitation_hardening` absent (10 per metre, used by the opt-in `"kumar"`
/// envelope), `rubber.tension_damage = 0`, `rubber.tension_damage_rate = 1`, and the
/// limit states `limits.rupture_shear_strain = 4`, no `limits.displacement_capacity`,
/// `limits.tensile_rupture_strain = 1`, with `units = "kN-mm-s"`. (So a flat array of a
/// thesis preset's values is that preset. Use TOML or JSON text to set these fields.)
///
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_BAD_LENGTH`, `LRB_ERR_NON_FINITE` (names the
/// index), `LRB_ERR_INVALID_PARAMS` (names index and field of every violation).
///
/// # Safety
/// `values` must be valid for reading `len` doubles; `out` must be valid for writing one
/// pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_from_values(
    values: *const f64,
    len: usize,
    out: *mut *mut lrb_params,
) -> lrb_status {
    guard("lrb_params_from_values", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        let mut flat = [0.0; LRB_PARAM_VALUES_LEN];
        match len {
            LRB_PARAM_VALUES_LEN => {
                // SAFETY: caller contract of this function.
                flat = unsafe { ptr::read_array::<LRB_PARAM_VALUES_LEN>(values, len, "values") }?;
            }
            LRB_PARAM_VALUES_LEN_NO_LEAD => {
                // SAFETY: caller contract of this function.
                let v = unsafe {
                    ptr::read_array::<LRB_PARAM_VALUES_LEN_NO_LEAD>(values, len, "values")
                }?;
                flat[..LRB_PARAM_VALUES_LEN_NO_LEAD].copy_from_slice(&v);
            }
            _ if values.is_null() => return Err(Error::null("values")),
            _ => return Err(length_error(len)),
        }
        let p = from_values(&flat[..len])?;
        let handle = lrb_params {
            values: Some(flat),
            ..lrb_params::new(p)
        };
        out.write(Box::into_raw(Box::new(handle)));
        Ok(())
    })
}

/// Writes the flat array of `p` (the order of `lrb_params_from_values`) into `values`,
/// which must have exactly `LRB_PARAM_VALUES_LEN` (18) entries. A handle made by
/// `lrb_params_from_values` gives back the array it was made from, bit for bit, for every
/// accepted array (`-0.0` and whatever entries 13 to 17 held without a lead core
/// included; a 12-entry array comes back followed by six `+0.0`). Any other handle gives
/// the array of its parameter set: absent optional fields and, without a lead core,
/// entries 12 to 17 are `+0.0`; that array round-trips bit-exactly too. The parameter set
/// round-trips only when its tension-law and limit-state fields are the defaults, which
/// the array cannot carry (see `lrb_params_from_values`).
///
/// # Safety
/// `p` must be a live parameter handle; `values` must be valid for writing `len` doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_to_values(
    p: *const lrb_params,
    values: *mut f64,
    len: usize,
) -> lrb_status {
    guard("lrb_params_to_values", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(p, "p") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::<[f64; LRB_PARAM_VALUES_LEN]>::array(values, len, "values") }?;
        out.write(p.flat_values());
        Ok(())
    })
}

/// A new parameter handle: `p` converted into the unit system named by the NUL-terminated
/// `units` (`"kN-mm-s"`, `"N-m-s"`, `"kip-in-s"` or an explicit set FORCE-LENGTH-s such
/// as `"N-mm-s"`), for a host model in those units.
/// Every dimensional parameter is multiplied by the factor of its dimension (lengths,
/// stresses and moduli, stiffnesses, constants per length; ratios, exponents, strains and
/// counts are unchanged; the table is in docs/ffi.md); absent fields keep their defaults,
/// which are physical quantities (`3 G0`, Kumar's `kc` of 10 per metre). An element made
/// from it takes deformations and gives forces in `units`; `lrb_params_to_values` and
/// `lrb_params_info` of it are in `units` too. Converting into the units `p` is already
/// in gives an equal copy.
/// Errors: `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_INVALID_PARAMS` (an unknown name, also one
/// that is not UTF-8; the message names the argument `units` and the known systems).
///
/// # Safety
/// `p` must be a live parameter handle; `units` a NUL-terminated string; `out` valid for
/// writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_to_units(
    p: *const lrb_params,
    units: *const c_char,
    out: *mut *mut lrb_params,
) -> lrb_status {
    guard("lrb_params_to_units", || {
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(out, "out") }?;
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(p, "p") }?;
        // SAFETY: caller contract of this function.
        let units = unsafe { ptr::name(units, "units") }?;
        let to = UnitSystem::named("units", &units).map_err(|e| Error::params(&e))?;
        let spec = p
            .params
            .spec()
            .to_units(&to)
            .map_err(|e| Error::params(&e))?;
        let q = BearingParams::new(spec).map_err(|e| Error::params(&e))?;
        hand_out(out, q);
        Ok(())
    })
}

/// Every unit system's label `FORCE-LENGTH-s`, NUL-terminated, built once: the 25 pairs
/// of the core's `FORCE_UNITS` and `LENGTH_UNITS`, so `lrb_params_units` hands out
/// static strings.
fn unit_labels() -> &'static [CString] {
    static LABELS: OnceLock<Vec<CString>> = OnceLock::new();
    LABELS.get_or_init(|| {
        let systems = FORCE_UNITS.iter().flat_map(|&(force, force_n)| {
            LENGTH_UNITS
                .iter()
                .map(move |&(length, length_m)| UnitSystem {
                    force,
                    length,
                    length_m,
                    force_n,
                })
        });
        systems
            .filter_map(|u| CString::new(u.label()).ok())
            .collect()
    })
}

/// Writes to `*units` the unit system `p` is written in, a static NUL-terminated label
/// `FORCE-LENGTH-s` (e.g. `"kN-mm-s"`, `"N-m-s"`, `"kip-in-s"`, `"N-mm-s"`; the presets
/// and flat arrays are `kN-mm-s`).
///
/// # Safety
/// `p` must be a live parameter handle; `units` valid for writing one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_units(
    p: *const lrb_params,
    units: *mut *const c_char,
) -> lrb_status {
    guard("lrb_params_units", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(p, "p") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(units, "units") }?;
        let label = &p.params.spec().units;
        // A validated parameter set holds one of the labels.
        let known = unit_labels()
            .iter()
            .find(|l| l.as_bytes() == label.as_bytes())
            .ok_or_else(|| Error::invalid("p", format!("unknown unit system {label}")))?;
        out.write(known.as_ptr());
        Ok(())
    })
}

/// Derived quantities of a parameter set (units kN, mm, rad).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct lrb_bearing_info {
    /// Column height `H = N tr + (N - 1) ts` (mm).
    pub height: f64,
    /// Total rubber thickness `Tr = N tr` (mm).
    pub rubber_thickness: f64,
    /// Bonded area `Ab` (mm^2).
    pub bonded_area: f64,
    /// Rubber shear stiffness at zero displacement `G0 Ab / Tr` (kN/mm).
    pub shear_stiffness: f64,
    /// Elastic rotational stiffness `k_theta = pi^2 Eb I / Tr` (kN mm/rad).
    pub rotational_stiffness: f64,
    /// Two-spring critical load at zero displacement (kN).
    pub critical_load: f64,
    /// Characteristic strength of the lead core `(1 - alpha) k uy` (kN; 0 without lead).
    pub characteristic_strength: f64,
}

/// Fills `*info` with the derived quantities of `p`.
///
/// # Safety
/// `p` must be a live parameter handle; `info` must be valid for writing one
/// `lrb_bearing_info`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_info(
    p: *const lrb_params,
    info: *mut lrb_bearing_info,
) -> lrb_status {
    guard("lrb_params_info", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(p, "p") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(info, "info") }?;
        let d = p.params.derived();
        out.write(lrb_bearing_info {
            height: d.height,
            rubber_thickness: d.rubber_thickness,
            bonded_area: d.bonded_area,
            shear_stiffness: d.shear_stiffness,
            rotational_stiffness: d.rotational_stiffness,
            critical_load: d.critical_load,
            characteristic_strength: p.params.lead().map_or(0.0, |l| l.characteristic_strength()),
        });
        Ok(())
    })
}

/// Writes to `*count` the number of plausibility warnings of `p`: values outside the
/// range real bearings and test specimens span once converted to SI, each a likely unit
/// slip (a modulus written in MPa where the units want kN/mm^2, a kN-mm file declared
/// `units = "N-m-s"`; docs/reliability.md section 1). 0 for every preset and shipped example.
/// A parameter text with `strict = true` is refused instead (`LRB_ERR_INVALID_PARAMS`).
/// Errors: `LRB_ERR_NULL_ARGUMENT`; `*count` is written only on success.
///
/// # Safety
/// `p` must be a live parameter handle; `count` valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_warning_count(
    p: *const lrb_params,
    count: *mut usize,
) -> lrb_status {
    guard("lrb_params_warning_count", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(p, "p") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(count, "count") }?;
        out.write(p.warning_texts().len());
        Ok(())
    })
}

/// Writes to `*text` plausibility warning `index` (0 to `lrb_params_warning_count - 1`)
/// of `p`: one line naming the field (dotted schema path), its value as written and in
/// SI, the plausible range and, when a power of ten brings it into range, the likely slip
/// (e.g. `rubber.shear_modulus = 0.4 kN/mm^2 = 400 MPa is outside the plausible 0.2 to 2 MPa
/// of the rubber shear modulus G0; did you write MPa? ...`). A NUL-terminated UTF-8
/// string owned by `p` (valid until `lrb_params_free(p)`; never free it). Errors:
/// `LRB_ERR_NULL_ARGUMENT`, `LRB_ERR_INVALID_ARGUMENT` (index out of range); `*text` is
/// written only on success.
///
/// # Safety
/// `p` must be a live parameter handle; `text` valid for one write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_warning(
    p: *const lrb_params,
    index: usize,
    text: *mut *const c_char,
) -> lrb_status {
    guard("lrb_params_warning", || {
        // SAFETY: caller contract of this function.
        let p = unsafe { ptr::handle(p, "p") }?;
        // SAFETY: caller contract of this function.
        let out = unsafe { Out::new(text, "text") }?;
        let texts = p.warning_texts();
        let line = texts.get(index).ok_or_else(|| {
            Error::invalid(
                "index",
                match texts.len() {
                    1 => format!("= {index} is out of range: the parameters have 1 warning"),
                    n => format!("= {index} is out of range: the parameters have {n} warnings"),
                },
            )
        })?;
        out.write(line.as_ptr());
        Ok(())
    })
}

/// Frees a parameter handle. NULL is a no-op. Elements made from it stay valid (they
/// hold their own reference). Free each handle exactly once.
///
/// # Safety
/// `p` must be NULL or a handle from `lrb_params_from_*`/`lrb_params_preset` that was
/// not freed yet.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn lrb_params_free(p: *mut lrb_params) {
    guard_value("lrb_params_free", (), || {
        if !p.is_null() {
            // SAFETY: `p` came from `Box::into_raw` in `hand_out` and is freed once
            // (caller contract).
            drop(unsafe { Box::from_raw(p) });
        }
    })
}

#[cfg(test)]
mod tests {
    use std::ffi::CStr;

    use super::*;

    #[test]
    fn flat_values_round_trip_the_presets() {
        for name in lead_rubber::params::PRESETS {
            let p = BearingParams::preset(name).unwrap();
            let v = to_values(&p);
            let q = from_values(&v).unwrap();
            assert_eq!(q.derived(), p.derived(), "{name}");
            assert_eq!(to_values(&q), v);
            if p.lead().is_none() {
                let q = from_values(&v[..LRB_PARAM_VALUES_LEN_NO_LEAD]).unwrap();
                assert_eq!(q.derived(), p.derived());
            }
        }
    }

    #[test]
    fn flat_values_give_the_documented_defaults_of_the_tension_law_and_the_limits() {
        let v = to_values(&BearingParams::preset("thesis-lrb").unwrap());
        let p = from_values(&v).unwrap();
        let (r, l) = (&p.spec().rubber, &p.spec().limits);
        assert_eq!(
            r.tension_envelope,
            lead_rubber::params::TensionEnvelope::Plateau
        );
        assert_eq!(r.cavitation_hardening, None);
        assert_eq!((r.tension_damage, r.tension_damage_rate), (0.0, 1.0));
        assert_eq!(l.rupture_shear_strain, 4.0);
        assert_eq!(l.displacement_capacity, None);
        assert_eq!(l.tensile_rupture_strain, 1.0);
        assert_eq!(p.spec().units, "kN-mm-s");
        // Every flat entry is the array's, not the defaults text's.
        assert_eq!(to_values(&p), v);
    }

    #[test]
    fn warnings_are_counted_and_handed_out_only_on_success() {
        let quiet = lrb_params::new(BearingParams::preset("thesis-lrb").unwrap());
        let slip = lrb_params::new(
            BearingParams::preset("thesis-lrb")
                .unwrap()
                .with_spec(|s| s.rubber.shear_modulus = 0.4)
                .unwrap(),
        );
        let mut count = usize::MAX;
        // SAFETY: live handle, valid out pointer.
        assert_eq!(unsafe { lrb_params_warning_count(&quiet, &mut count) }, 0);
        assert_eq!(count, 0);
        // SAFETY: as above.
        assert_eq!(unsafe { lrb_params_warning_count(&slip, &mut count) }, 0);
        assert_eq!(count, 1);
        let mut text: *const c_char = std::ptr::null();
        // SAFETY: live handle, valid out pointer.
        assert_eq!(unsafe { lrb_params_warning(&slip, 0, &mut text) }, 0);
        // SAFETY: a NUL-terminated string owned by `slip`, alive.
        let line = unsafe { CStr::from_ptr(text) }.to_str().unwrap();
        assert!(
            line.starts_with("rubber.shear_modulus = 0.4 kN/mm^2 = 400 MPa"),
            "{line}"
        );
        assert!(line.contains("did you write MPa?"), "{line}");
        let before = text;
        // SAFETY: live handle, valid out pointer.
        let rc = unsafe { lrb_params_warning(&slip, 1, &mut text) };
        assert_eq!(rc, crate::status::LRB_ERR_INVALID_ARGUMENT);
        assert_eq!(text, before, "no output on failure");
        // SAFETY: NULL handle and NULL output are refused, nothing written.
        let rc = unsafe { lrb_params_warning_count(std::ptr::null(), &mut count) };
        assert_eq!(rc, crate::status::LRB_ERR_NULL_ARGUMENT);
        // SAFETY: as above.
        let rc = unsafe { lrb_params_warning_count(&slip, std::ptr::null_mut()) };
        assert_eq!(rc, crate::status::LRB_ERR_NULL_ARGUMENT);
        assert_eq!(count, 1);
    }

    #[test]
    fn to_units_converts_and_names_an_unknown_system() {
        let p = lrb_params::new(BearingParams::preset("thesis-lrb").unwrap());
        let mut q: *mut lrb_params = std::ptr::null_mut();
        // SAFETY: live handle, NUL-terminated name, valid out pointer.
        let rc = unsafe { lrb_params_to_units(&p, c"N-m-s".as_ptr(), &mut q) };
        assert_eq!(rc, crate::status::LRB_OK);
        // SAFETY: `q` was just handed out.
        let qp = unsafe { &*q };
        assert_eq!(qp.params.spec().units, "N-m-s");
        assert!((qp.params.derived().height - 0.117).abs() < 1e-15);
        let mut label: *const c_char = std::ptr::null();
        // SAFETY: live handle, valid out pointer.
        let rc = unsafe { lrb_params_units(q, &mut label) };
        assert_eq!(rc, crate::status::LRB_OK);
        // SAFETY: `q` from lrb_params_to_units, freed once.
        unsafe { lrb_params_free(q) };
        // SAFETY: a static NUL-terminated label: it outlives the handle.
        assert_eq!(unsafe { CStr::from_ptr(label) }, c"N-m-s");
        // An explicit set converts and reports its label, static as well.
        // SAFETY: live handle, NUL-terminated name, valid out pointer.
        let rc = unsafe { lrb_params_to_units(&p, c"N-mm-s".as_ptr(), &mut q) };
        assert_eq!(rc, crate::status::LRB_OK);
        // SAFETY: live handle, valid out pointer.
        let rc = unsafe { lrb_params_units(q, &mut label) };
        // SAFETY: `q` from lrb_params_to_units, freed once.
        unsafe { lrb_params_free(q) };
        assert_eq!(rc, crate::status::LRB_OK);
        // SAFETY: a static NUL-terminated label.
        assert_eq!(unsafe { CStr::from_ptr(label) }, c"N-mm-s");
        let mut r: *mut lrb_params = std::ptr::null_mut();
        // SAFETY: as above.
        let rc = unsafe { lrb_params_to_units(&p, c"furlong".as_ptr(), &mut r) };
        assert_eq!(rc, LRB_ERR_INVALID_PARAMS);
        assert!(r.is_null());
        let mut buf = [0 as c_char; 512];
        // SAFETY: `buf` has 512 writable bytes.
        unsafe { crate::status::lrb_last_error_message(buf.as_mut_ptr(), buf.len()) };
        // SAFETY: NUL-terminated by lrb_last_error_message.
        let msg = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy();
        assert!(
            msg.contains("units = furlong") && msg.contains("N-m-s"),
            "{msg}"
        );
    }

    /// The flat array through the C functions (from, then to).
    fn through_handle(v: &[f64]) -> Result<[f64; LRB_PARAM_VALUES_LEN], lrb_status> {
        let mut p: *mut lrb_params = std::ptr::null_mut();
        // SAFETY: `v` readable for its length, valid out pointer.
        let rc = unsafe { lrb_params_from_values(v.as_ptr(), v.len(), &mut p) };
        if rc != crate::status::LRB_OK {
            return Err(rc);
        }
        let mut w = [1.0; LRB_PARAM_VALUES_LEN];
        // SAFETY: `p` just handed out, `w` writable for 18 doubles.
        let rc = unsafe { lrb_params_to_values(p, w.as_mut_ptr(), w.len()) };
        // SAFETY: `p` freed once.
        unsafe { lrb_params_free(p) };
        assert_eq!(rc, crate::status::LRB_OK);
        Ok(w)
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Every accepted array comes back bit for bit: `-0.0` wherever it is accepted (it
    /// was read as 0 and came back `+0.0` in entries 7, 9 and 12), whatever entries 13 to
    /// 17 hold without a lead core (NaN included), a 12-entry array followed by `+0.0`.
    #[test]
    fn every_accepted_flat_array_round_trips_bit_for_bit() {
        let lrb = to_values(&BearingParams::preset("thesis-lrb").unwrap());
        let mut accepted = 0;
        for i in 0..LRB_PARAM_VALUES_LEN {
            let mut v = lrb;
            v[i] = -0.0;
            if let Ok(w) = through_handle(&v) {
                assert_eq!(bits(&w), bits(&v), "-0.0 at {i}");
                accepted += 1;
            }
        }
        // Entries 1, 7, 8, 9, 10 and 12 accept a zero.
        assert!(accepted >= 6, "{accepted}");
        let mut v = lrb;
        v[12] = -0.0;
        v[13..].copy_from_slice(&[f64::NAN, -0.0, 1e300, -7.0, f64::INFINITY]);
        assert_eq!(bits(&through_handle(&v).unwrap()), bits(&v));
        let short = &v[..LRB_PARAM_VALUES_LEN_NO_LEAD];
        let w = through_handle(short).unwrap();
        assert_eq!(bits(&w[..LRB_PARAM_VALUES_LEN_NO_LEAD]), bits(short));
        assert_eq!(bits(&w[LRB_PARAM_VALUES_LEN_NO_LEAD..]), bits(&[0.0; 6]));
        // A handle made otherwise gives its parameter set's array.
        let p = lrb_params::new(BearingParams::preset("thesis-lrb").unwrap());
        assert_eq!(bits(&p.flat_values()), bits(&lrb));
    }

    /// A name with bytes that are not UTF-8 is an unknown name, with the lookup's own
    /// documented status (it was `LRB_ERR_PARSE`, which neither function lists).
    #[test]
    fn names_that_are_not_utf8_get_the_documented_unknown_name_status() {
        let p = lrb_params::new(BearingParams::preset("thesis-lrb").unwrap());
        let mut q: *mut lrb_params = std::ptr::null_mut();
        let units = c"\xff-mm-s";
        // SAFETY: live handle, NUL-terminated name, valid out pointer.
        let rc = unsafe { lrb_params_to_units(&p, units.as_ptr(), &mut q) };
        assert_eq!(rc, LRB_ERR_INVALID_PARAMS);
        assert!(q.is_null());
        let mut buf = [0 as c_char; 512];
        // SAFETY: `buf` has 512 writable bytes.
        unsafe { crate::status::lrb_last_error_message(buf.as_mut_ptr(), buf.len()) };
        // SAFETY: NUL-terminated by lrb_last_error_message.
        let msg = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy();
        assert!(msg.contains("units = ") && msg.contains("kN-mm-s"), "{msg}");
        // SAFETY: NUL-terminated name, valid out pointer.
        let rc = unsafe { lrb_params_preset(c"thesis-\xff".as_ptr(), &mut q) };
        assert_eq!(rc, crate::status::LRB_ERR_UNKNOWN_NAME);
        assert!(q.is_null());
    }

    #[test]
    fn flat_values_errors_name_the_index() {
        let mut v = to_values(&BearingParams::preset("thesis-lrb").unwrap());
        v[13] = 1.5;
        let e = from_values(&v).unwrap_err();
        assert_eq!(e.code, LRB_ERR_INVALID_PARAMS);
        assert!(e.msg.contains("values[13] (lead.alpha)"), "{}", e.msg);
        v[13] = f64::NAN;
        let e = from_values(&v).unwrap_err();
        assert_eq!(e.code, crate::status::LRB_ERR_NON_FINITE);
        assert!(e.msg.contains("values[13]"), "{}", e.msg);
        v[13] = 0.01;
        v[3] = 20.5;
        assert!(from_values(&v).unwrap_err().msg.contains("values[3]"));
        v[3] = 20.0;
        v[6] = 0.0;
        assert!(from_values(&v).unwrap_err().msg.contains("values[6]"));
        assert_eq!(from_values(&v[..5]).unwrap_err().code, LRB_ERR_BAD_LENGTH);
    }
}
