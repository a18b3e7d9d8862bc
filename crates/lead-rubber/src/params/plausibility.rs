//! Physical plausibility of a parameter set (`docs/reliability.md` §1, "Plausible
//! ranges"): every dimensional field converted to SI and compared with the generous range
//! real bearings and test specimens span. A value outside is not invalid (the model runs
//! it) but is most often a unit slip: `shear_modulus = 0.4` written in MPa in a file whose
//! units want kN/mm², or a kN-mm file declared `units = "N-m-s"`. Each finding is a
//! [`Warning`] naming the field, its SI value and, when a power of ten brings it into
//! range, the likely slip; `strict = true` makes them the typed errors of
//! [`super::BearingParams::new`].

use std::f64::consts::PI;
use std::fmt;

use super::spec::BearingSpec;
use super::units::{Dimension, FORCE_UNITS, LENGTH_UNITS, UnitSystem};
use crate::error::{ParamViolation, num};

/// One plausible range: the field (dotted schema path), what it is, its SI display unit
/// (and that unit in SI base units) and the bounds in the display unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Schema path, e.g. `rubber.shear_modulus`.
    pub field: &'static str,
    /// What the range is of, e.g. `rubber shear modulus G0`.
    pub what: &'static str,
    /// Display unit, e.g. `MPa`.
    pub unit: &'static str,
    /// One display unit in SI base units (1e6 for MPa).
    pub unit_si: f64,
    /// Smallest plausible value (display unit).
    pub min: f64,
    /// Largest plausible value (display unit).
    pub max: f64,
    /// For a quantity derived from the field (and others), its formula, e.g.
    /// `k·uy/(π·Di²/4)`; `None` when the range is of the field itself.
    pub derived: Option<&'static str>,
}

const fn range(
    field: &'static str,
    what: &'static str,
    unit: &'static str,
    unit_si: f64,
    min: f64,
    max: f64,
) -> Range {
    Range {
        field,
        what,
        unit,
        unit_si,
        min,
        max,
        derived: None,
    }
}

const fn derived(r: Range, formula: &'static str) -> Range {
    Range {
        derived: Some(formula),
        ..r
    }
}

/// The plausible ranges (`docs/reliability.md` §1 tabulates them with their sources).
/// Generous on purpose: the thesis's 152 mm specimens and every shipped example are well
/// inside, a slip by a power of ten is outside.
pub const RANGES: &[Range] = &[
    range(
        "geometry.outer_diameter",
        "outer diameter Do",
        "m",
        1.0,
        0.05,
        3.0,
    ),
    range(
        "geometry.inner_diameter",
        "inner diameter Di",
        "m",
        1.0,
        0.005,
        1.0,
    ),
    range(
        "geometry.rubber_layer_thickness",
        "rubber layer thickness tr",
        "mm",
        1e-3,
        1.0,
        30.0,
    ),
    range(
        "geometry.shim_thickness",
        "steel shim thickness ts",
        "mm",
        1e-3,
        0.5,
        20.0,
    ),
    range(
        "geometry.rubber_layers",
        "number of rubber layers N",
        "",
        1.0,
        2.0,
        200.0,
    ),
    range(
        "rubber.shear_modulus",
        "rubber shear modulus G0",
        "MPa",
        1e6,
        0.2,
        2.0,
    ),
    range(
        "rubber.bulk_modulus",
        "rubber bulk modulus K",
        "MPa",
        1e6,
        500.0,
        5000.0,
    ),
    range(
        "rubber.cavitation_stress",
        "cavitation stress",
        "MPa",
        1e6,
        0.1,
        20.0,
    ),
    range(
        "lead.yield_displacement",
        "lead yield displacement uy",
        "mm",
        1e-3,
        0.05,
        100.0,
    ),
    derived(
        range(
            "lead.stiffness",
            "effective lead yield stress",
            "MPa",
            1e6,
            3.0,
            40.0,
        ),
        "k*uy/(pi*Di^2/4)",
    ),
    derived(
        range(
            "lead.axial_load.reference_load",
            "reference pressure",
            "MPa",
            1e6,
            0.1,
            100.0,
        ),
        "P0/Ab",
    ),
    range(
        "lead.heating.initial_temperature",
        "initial temperature",
        "degC",
        1.0,
        -60.0,
        80.0,
    ),
    range(
        "lead.heating.strength_decay",
        "strength decay E2",
        "1/degC",
        1.0,
        1e-3,
        0.05,
    ),
    range(
        "lead.heating.cutoff_temperature",
        "cutoff temperature",
        "degC",
        1.0,
        100.0,
        400.0,
    ),
    range(
        "lead.heating.melting_temperature",
        "melting point of lead",
        "degC",
        1.0,
        250.0,
        400.0,
    ),
    range(
        "lead.heating.lead_density",
        "density of lead",
        "kg/m^3",
        1.0,
        5e3,
        2e4,
    ),
    range(
        "lead.heating.lead_specific_heat",
        "specific heat of lead",
        "J/(kg*degC)",
        1.0,
        50.0,
        500.0,
    ),
    range(
        "lead.heating.steel_conductivity",
        "conductivity of steel",
        "W/(m*degC)",
        1.0,
        5.0,
        200.0,
    ),
    range(
        "lead.heating.steel_diffusivity",
        "diffusivity of steel",
        "m^2/s",
        1.0,
        2e-6,
        1e-4,
    ),
];

/// The range of `field` (`None`: the field is not checked).
pub fn range_of(field: &str) -> Option<&'static Range> {
    RANGES.iter().find(|r| r.field == field)
}

/// A value outside its plausible range.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// Schema path of the field, e.g. `rubber.shear_modulus`.
    pub field: String,
    /// The value as written, with the file's unit (`0.4 kN/mm²`).
    pub written: String,
    /// The value in the range's SI display unit.
    pub value: f64,
    /// The range it is outside.
    pub range: Range,
    /// The likely slip, when a power of ten brings the value into range.
    pub hint: Option<String>,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = &self.range;
        write!(f, "{} = {}", self.field, self.written)?;
        let si = format!("{}{}", num(self.value), with_space(r.unit));
        match r.derived {
            Some(formula) => write!(f, " ({formula} = {si})")?,
            None if si != self.written => write!(f, " = {si}")?,
            None => {}
        }
        write!(
            f,
            " is outside the plausible {} to {}{} of the {}",
            num(r.min),
            num(r.max),
            with_space(r.unit),
            r.what
        )?;
        match &self.hint {
            Some(h) => write!(f, "; {h}"),
            None => Ok(()),
        }
    }
}

impl Warning {
    /// The warning as the typed error of strict mode (field, value as written, limit).
    pub fn to_violation(&self) -> ParamViolation {
        let r = &self.range;
        let mut limit = format!(
            "must be within the plausible {} to {}{} of the {} (strict mode)",
            num(r.min),
            num(r.max),
            with_space(r.unit),
            r.what
        );
        if let Some(h) = &self.hint {
            limit.push_str("; ");
            limit.push_str(h);
        }
        ParamViolation {
            field: self.field.clone(),
            limit,
            value: self.written.clone(),
        }
    }
}

fn with_space(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// The SI system the ranges are in.
const SI: UnitSystem = super::units::UNIT_SYSTEMS[1];

/// The stress units a slip is looked for in (a modulus written in MPa, say).
const STRESS_UNITS: [(&str, f64); 4] = [("Pa", 1.0), ("kPa", 1e3), ("MPa", 1e6), ("GPa", 1e9)];

/// The name of the unit of `dim` in the system `u` (`kN/mm²`).
fn unit_name(u: &UnitSystem, dim: Dimension) -> String {
    match dim {
        Dimension::LENGTH => u.length.to_string(),
        Dimension::FORCE => u.force.to_string(),
        Dimension::STRESS => format!("{}/{}^2", u.force, u.length),
        Dimension::STIFFNESS => format!("{}/{}", u.force, u.length),
        _ => String::new(),
    }
}

/// The units (name, in SI base units) of `dim` a value may have been written in.
fn slip_units(dim: Dimension) -> &'static [(&'static str, f64)] {
    match dim {
        Dimension::LENGTH => &LENGTH_UNITS,
        Dimension::FORCE => &FORCE_UNITS,
        Dimension::STRESS => &STRESS_UNITS,
        _ => &[],
    }
}

/// Whether `ratio` is a power of ten other than 1 (to round-off).
fn power_of_ten(ratio: f64) -> bool {
    let e = ratio.log10();
    e.is_finite() && e.round() != 0.0 && (e - e.round()).abs() < 1e-9
}

/// How far `x` is from the middle of `r` (decades), for choosing among slips.
fn off_centre(r: &Range, x: f64) -> f64 {
    (x.log10() - 0.5 * (r.min.abs().log10() + r.max.abs().log10())).abs()
}

fn inside(r: &Range, x: f64) -> bool {
    x >= r.min && x <= r.max
}

/// The smallest power of ten `k` (by 1e3 steps) with `v·10^k` in `r`, and that value.
fn power_of_ten_slip(r: &Range, v: f64) -> Option<(i32, f64)> {
    if v <= 0.0 {
        return None;
    }
    [3, -3, 6, -6, 9, -9]
        .into_iter()
        .map(|k| (k, v * 10f64.powi(k)))
        .find(|&(_, x)| inside(r, x))
}

/// The checks of one parameter set.
struct Checks {
    units: UnitSystem,
    out: Vec<Warning>,
}

impl Checks {
    /// A field of the file's unit system, of dimension `dim`, value `v`; `display` maps
    /// its SI value to the range's display value (the identity up to the unit, or a
    /// derived quantity).
    fn field(&mut self, field: &str, v: f64, dim: Dimension, display: impl Fn(f64) -> f64) {
        let Some(r) = range_of(field) else { return };
        let file_si = self.units.factor_to(&SI, dim);
        let value = display(v * file_si) / r.unit_si;
        if !value.is_finite() || inside(r, value) {
            return;
        }
        let file_unit = unit_name(&self.units, dim);
        let slip = slip_units(dim)
            .iter()
            .filter(|(_, si)| power_of_ten(si / file_si))
            .map(|&(name, si)| (name, si, display(v * si) / r.unit_si))
            .filter(|&(_, _, x)| inside(r, x))
            .min_by(|a, b| off_centre(r, a.2).total_cmp(&off_centre(r, b.2)));
        let hint = slip.map(|(name, si, _)| {
            let as_file = num(v * si / file_si);
            let mut h = format!(
                "did you write {name}? {} {name} = {as_file} {file_unit}",
                num(v)
            );
            if dim == Dimension::LENGTH && name != self.units.length {
                h.push_str(&format!(
                    " (the file declares units = \"{}\")",
                    self.units.label()
                ));
            }
            h
        });
        let hint = hint.or_else(|| {
            let formula = r.derived?;
            power_of_ten_slip(r, value).map(|(k, x)| {
                format!(
                    "{} {} (a factor of 1e{k}) would be in range: check the units of the \
                     fields of {formula}",
                    num(x),
                    r.unit
                )
            })
        });
        self.out.push(Warning {
            field: field.to_string(),
            written: format!("{}{}", num(v), with_space(&file_unit)),
            value,
            range: *r,
            hint,
        });
    }

    /// A field written in SI (or °C, a count) whatever the file's units; `slip` says
    /// whether a power of ten may be looked for.
    fn si_field(&mut self, field: &str, v: f64, slip: bool) {
        let Some(r) = range_of(field) else { return };
        if !v.is_finite() || inside(r, v) {
            return;
        }
        let hint = slip
            .then(|| power_of_ten_slip(r, v))
            .flatten()
            .map(|(k, x)| {
                format!(
                    "{} {} (a factor of 1e{k}) would be in range: a unit prefix slipped? \
                     these constants are SI whatever the file's units",
                    num(x),
                    r.unit
                )
            });
        self.out.push(Warning {
            field: field.to_string(),
            written: format!("{}{}", num(v), with_space(r.unit)),
            value: v,
            range: *r,
            hint,
        });
    }
}

/// `violations` of `spec` with the likely unit slip of each field that has one appended
/// to its limit: a kN-mm file declared `units = "N-m-s"` is refused for its 1e-3 Pa rubber,
/// and the message says "did you write mm?" at its lengths too.
pub(crate) fn with_slip_hints(
    mut violations: Vec<ParamViolation>,
    spec: &BearingSpec,
) -> Vec<ParamViolation> {
    let warnings = check(spec);
    for v in &mut violations {
        let hint = warnings
            .iter()
            .find(|w| w.field == v.field)
            .and_then(|w| w.hint.as_ref());
        if let Some(h) = hint {
            v.limit.push_str("; ");
            v.limit.push_str(h);
        }
    }
    violations
}

/// The plausibility warnings of `spec` (empty when every checked value is in its range);
/// a spec whose `units` are not a known system has none (validation refuses it).
pub fn check(spec: &BearingSpec) -> Vec<Warning> {
    let Some(units) = UnitSystem::parse(&spec.units) else {
        return Vec::new();
    };
    let mut c = Checks {
        units,
        out: Vec::new(),
    };
    let id = |x: f64| x;
    let g = &spec.geometry;
    let len = units.length_m;
    c.field(
        "geometry.outer_diameter",
        g.outer_diameter,
        Dimension::LENGTH,
        id,
    );
    if g.inner_diameter > 0.0 {
        c.field(
            "geometry.inner_diameter",
            g.inner_diameter,
            Dimension::LENGTH,
            id,
        );
    }
    c.field(
        "geometry.rubber_layer_thickness",
        g.rubber_layer_thickness,
        Dimension::LENGTH,
        id,
    );
    if g.rubber_layers > 1 {
        c.field(
            "geometry.shim_thickness",
            g.shim_thickness,
            Dimension::LENGTH,
            id,
        );
    }
    c.si_field("geometry.rubber_layers", g.rubber_layers as f64, false);
    let r = &spec.rubber;
    c.field(
        "rubber.shear_modulus",
        r.shear_modulus,
        Dimension::STRESS,
        id,
    );
    if let Some(k) = r.bulk_modulus {
        c.field("rubber.bulk_modulus", k, Dimension::STRESS, id);
    }
    if let Some(s) = r.cavitation_stress {
        c.field("rubber.cavitation_stress", s, Dimension::STRESS, id);
    }
    let Some(l) = &spec.lead else { return c.out };
    c.field(
        "lead.yield_displacement",
        l.yield_displacement,
        Dimension::LENGTH,
        id,
    );
    if g.inner_diameter > 0.0 {
        let core = PI * (g.inner_diameter * len).powi(2) / 4.0;
        let uy = l.yield_displacement * len;
        c.field("lead.stiffness", l.stiffness, Dimension::STIFFNESS, |k| {
            k * uy / core
        });
    }
    if let Some(a) = &l.axial_load {
        let (d_o, d_i) = (g.outer_diameter * len, g.inner_diameter * len);
        let bonded = PI * (d_o * d_o - d_i * d_i) / 4.0;
        c.field(
            "lead.axial_load.reference_load",
            a.reference_load,
            Dimension::FORCE,
            |p| p / bonded,
        );
    }
    if let Some(h) = &l.heating {
        c.si_field(
            "lead.heating.initial_temperature",
            h.initial_temperature,
            false,
        );
        c.si_field("lead.heating.strength_decay", h.strength_decay, true);
        c.si_field(
            "lead.heating.cutoff_temperature",
            h.cutoff_temperature,
            false,
        );
        c.si_field(
            "lead.heating.melting_temperature",
            h.melting_temperature,
            false,
        );
        c.si_field("lead.heating.lead_density", h.lead_density, true);
        c.si_field(
            "lead.heating.lead_specific_heat",
            h.lead_specific_heat,
            true,
        );
        c.si_field(
            "lead.heating.steel_conductivity",
            h.steel_conductivity,
            true,
        );
        c.si_field("lead.heating.steel_diffusivity", h.steel_diffusivity, true);
    }
    c.out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ParamError;
    use crate::params::{BearingParams, PRESETS, thesis_lrb_spec};

    fn example(name: &str) -> String {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/examples/");
        std::fs::read_to_string(format!("{dir}{name}")).unwrap()
    }

    fn fields(w: &[Warning]) -> Vec<&str> {
        w.iter().map(|w| w.field.as_str()).collect()
    }

    #[test]
    fn every_preset_and_shipped_parameter_file_is_silent() {
        for name in PRESETS {
            let w = BearingParams::preset(name).unwrap().warnings();
            assert!(w.is_empty(), "{name}: {w:?}");
        }
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/examples");
        let mut checked = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            let text = std::fs::read_to_string(&path).unwrap();
            // Model files (`lrb building`) and the Tcl script are not parameter sets.
            let p = if name.starts_with("building") {
                continue;
            } else if name.ends_with(".toml") {
                BearingParams::from_toml_str(&text).unwrap()
            } else if name.ends_with(".json") {
                BearingParams::from_json_str(&text).unwrap()
            } else {
                continue;
            };
            let w = p.warnings();
            assert!(w.is_empty(), "{name}: {:?}", fields(&w));
            checked += 1;
        }
        assert!(checked >= 7, "only {checked} example parameter files");
    }

    #[test]
    fn a_shear_modulus_in_mpa_in_a_kn_mm_file_is_caught_with_the_slip() {
        let p = BearingParams::new({
            let mut s = thesis_lrb_spec();
            s.rubber.shear_modulus = 0.4;
            s
        })
        .unwrap();
        let w = p.warnings();
        assert_eq!(fields(&w), ["rubber.shear_modulus"]);
        assert!((w[0].value - 400.0).abs() < 1e-9, "{}", w[0].value);
        let text = w[0].to_string();
        assert!(text.contains("0.4 kN/mm^2 = 400 MPa"), "{text}");
        assert!(
            text.contains("did you write MPa? 0.4 MPa = 0.0004 kN/mm^2"),
            "{text}"
        );
    }

    /// `units = "N-m-s"` on a kN-mm file: validation refuses the 1e-3 Pa rubber, and the
    /// check (which needs no validation) names every length with the slip; declared
    /// `kN-m-s` the file is accepted (the rubber is 0.4 Pa) and the warnings remain.
    #[test]
    fn a_kn_mm_file_declared_in_metres_is_caught_at_its_lengths() {
        let text = example("full-scale-lrb-heated.toml");
        let ok = BearingParams::from_toml_str(&text).unwrap();
        assert!(ok.warnings().is_empty());
        let declared = |units: &str| format!("units = \"{units}\"\n{text}");
        let spec: BearingSpec = toml::from_str(&declared("N-m-s")).unwrap();
        let refused = BearingParams::new(spec.clone()).unwrap_err().to_string();
        assert!(
            refused.contains("rubber.shear_modulus = 0.0004")
                && refused.contains("did you write GPa? 0.0004 GPa = 400000 N/m^2"),
            "the domain's refusal carries the slip: {refused}"
        );
        let w = check(&spec);
        let f = fields(&w);
        for field in [
            "geometry.outer_diameter",
            "geometry.inner_diameter",
            "geometry.rubber_layer_thickness",
            "geometry.shim_thickness",
            "rubber.shear_modulus",
            "rubber.bulk_modulus",
        ] {
            assert!(f.contains(&field), "{field} not in {f:?}");
        }
        let d = w
            .iter()
            .find(|w| w.field == "geometry.outer_diameter")
            .unwrap();
        assert_eq!(d.value, 900.0);
        let msg = d.to_string();
        assert!(msg.contains("did you write mm? 900 mm = 0.9 m"), "{msg}");
        assert!(msg.contains("units = \"N-m-s\""), "{msg}");
        let thesis =
            example("thesis-lrb-heated.toml").replace("units = \"kN-mm-s\"", "units = \"kN-m-s\"");
        let accepted = BearingParams::from_toml_str(&thesis).unwrap();
        let f2: Vec<String> = accepted
            .warnings()
            .iter()
            .map(|w| w.field.clone())
            .collect();
        assert!(
            f2.contains(&"geometry.outer_diameter".to_string()),
            "{f2:?}"
        );
        assert!(f2.contains(&"lead.stiffness".to_string()), "{f2:?}");
    }

    #[test]
    fn strict_mode_makes_the_warnings_typed_errors_naming_field_and_limit() {
        let mut s = thesis_lrb_spec();
        s.rubber.shear_modulus = 0.4;
        s.strict = true;
        let e = BearingParams::new(s.clone()).unwrap_err();
        let ParamError::Invalid(v) = &e else {
            panic!("{e}")
        };
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].field, "rubber.shear_modulus");
        assert_eq!(v[0].value, "0.4 kN/mm^2");
        assert!(v[0].limit.contains("0.2 to 2 MPa"), "{}", v[0].limit);
        s.rubber.shear_modulus = 0.4e-3;
        assert!(
            BearingParams::new(s.clone()).is_ok(),
            "strict and plausible"
        );
        let toml = "strict = true\n".to_string() + &example("thesis-lrb.toml");
        assert!(BearingParams::from_toml_str(&toml).is_ok());
        let bad = toml.replace("shear_modulus = 1.08e-3", "shear_modulus = 1.08");
        assert_ne!(bad, toml);
        let e = BearingParams::from_toml_str(&bad).unwrap_err().to_string();
        assert!(e.contains("rubber.shear_modulus = 1.08 kN/mm^2"), "{e}");
    }

    #[test]
    fn heating_constants_and_derived_lead_and_load_quantities_are_checked() {
        let mut s = thesis_lrb_spec();
        let lead = s.lead.as_mut().unwrap();
        lead.stiffness = 400.0; // N/mm written in a kN/mm file: 7 GPa of lead
        lead.heating = Some(crate::params::HeatingSpec {
            lead_density: 11.2,       // g/cm³
            steel_conductivity: 0.05, // kW/(m*degC)
            ..Default::default()
        });
        lead.axial_load = Some(crate::params::AxialLoadSpec {
            reference_load: 89_000.0, // N in a kN file
            floor: 0.01,
        });
        let w = BearingParams::new(s).unwrap().warnings();
        assert_eq!(
            fields(&w),
            [
                "lead.stiffness",
                "lead.axial_load.reference_load",
                "lead.heating.lead_density",
                "lead.heating.steel_conductivity",
            ]
        );
        let text: Vec<String> = w.iter().map(|w| w.to_string()).collect();
        assert!(
            text[0].contains("k*uy/(pi*Di^2/4) = 7073.553"),
            "{}",
            text[0]
        );
        assert!(text[0].contains("(a factor of 1e-3)"), "{}", text[0]);
        assert!(
            text[1].contains("did you write N? 89000 N = 89 kN"),
            "{}",
            text[1]
        );
        assert!(
            text[2].contains("11200 kg/m^3 (a factor of 1e3)"),
            "{}",
            text[2]
        );
        assert!(
            text[3].contains("50 W/(m*degC) (a factor of 1e3)"),
            "{}",
            text[3]
        );
    }

    #[test]
    fn every_range_is_of_a_schema_field_and_well_ordered() {
        use crate::params::{COUNT_FIELDS, SI_FIELDS, field_dimension};
        for r in RANGES {
            assert!(
                field_dimension(r.field).is_some()
                    || COUNT_FIELDS.contains(&r.field)
                    || SI_FIELDS.contains(&r.field),
                "{}",
                r.field
            );
            assert!(r.min < r.max && r.unit_si > 0.0, "{}", r.field);
        }
    }
}
