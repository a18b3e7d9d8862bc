//! Validation of a parameter file against the model's limits (`docs/theory.md` §1):
//! every violated limit is reported, each naming its field (the dotted path of the TOML
//! file) and the limit. Past the per-field limits, the domain of validity
//! (`docs/reliability.md` §1): magnitudes and ratios within generous bounds, and every
//! derived quantity finite and positive ([`derived_violations`]).

use super::Derived;
use super::spec::{BearingSpec, HeatingSpec, LargeStrainSpec, LeadSpec, LimitsSpec, ShapeFactor};
use super::units::{UNIT_LABEL_RULE, UnitSystem};
use crate::error::{ParamViolation, num};

/// Collects the violations of one parameter set.
pub(crate) struct Checker {
    pub(crate) out: Vec<ParamViolation>,
}

impl Checker {
    pub(crate) fn fail(
        &mut self,
        field: &str,
        value: impl std::fmt::Display,
        limit: impl Into<String>,
    ) {
        self.out.push(ParamViolation {
            field: field.to_string(),
            limit: limit.into(),
            value: crate::error::excerpt(&value.to_string()),
        });
    }
    /// Finite and satisfying `ok`, else a violation with `limit`.
    pub(crate) fn num(&mut self, field: &str, v: f64, ok: bool, limit: &str) -> bool {
        if !v.is_finite() {
            self.fail(field, num(v), "must be a finite number");
            false
        } else if !ok {
            self.fail(field, num(v), limit);
            false
        } else {
            true
        }
    }
}

/// The violated limits of `spec` (empty when it is valid).
pub(crate) fn violations(spec: &BearingSpec) -> Vec<ParamViolation> {
    let mut c = Checker { out: Vec::new() };
    units(&mut c, spec);
    geometry(&mut c, spec);
    rubber(&mut c, spec);
    section(&mut c, spec);
    if let Some(l) = &spec.lead {
        lead(&mut c, l);
        if let Some(h) = &l.heating {
            heating(&mut c, h, spec.geometry.inner_diameter);
        }
        if let Some(a) = &l.axial_load {
            c.num(
                "lead.axial_load.reference_load",
                a.reference_load,
                a.reference_load > 0.0,
                "must be > 0 (a compression)",
            );
            c.num(
                "lead.axial_load.floor",
                a.floor,
                a.floor >= 1e-4 && a.floor <= 1.0,
                "must be in 1e-4..=1",
            );
        }
    }
    limits(&mut c, &spec.limits);
    if c.out.is_empty() {
        domain(&mut c, spec);
    }
    c.out
}

/// `lo <= v <= hi`, else a violation naming the bound (`what` says what `v` is when it
/// is a ratio, e.g. `geometry.inner_diameter / geometry.outer_diameter`).
fn within(c: &mut Checker, field: &str, what: &str, v: f64, lo: f64, hi: f64) {
    if !(v >= lo && v <= hi) {
        c.fail(
            field,
            num(v),
            format!(
                "{what} must be in [{}, {}] (domain of validity, docs/reliability.md §1)",
                num(lo),
                num(hi)
            ),
        );
    }
}

/// `lo <= v·si <= hi` for a magnitude `v` whose SI value is `v·si` (bounds in SI, so the
/// same bearing is accepted or refused in every unit system), else a violation naming
/// the bound in SI.
fn within_si(
    c: &mut Checker,
    field: &str,
    (what, unit): (&str, &str),
    v: f64,
    si: f64,
    (lo, hi): (f64, f64),
) {
    let x = v * si;
    if !(x >= lo && x <= hi) {
        c.fail(
            field,
            num(v),
            format!(
                "{what} = {} {unit} must be in [{}, {}] {unit} (SI whatever the file's units; \
                 domain of validity, docs/reliability.md §1)",
                num(x),
                num(lo),
                num(hi)
            ),
        );
    }
}

/// The domain of validity (`docs/reliability.md` §1): magnitudes (in SI) and ratios
/// within bounds generous for any real bearing. Run only when every per-field limit
/// holds (all values finite, positive where required, the units known).
fn domain(c: &mut Checker, spec: &BearingSpec) {
    let g = &spec.geometry;
    let r = &spec.rubber;
    // Known: `units` is a per-field limit, checked before.
    let Some(units) = UnitSystem::parse(&spec.units) else {
        return;
    };
    let (d_o, t_r) = (g.outer_diameter, g.rubber_layer_thickness);
    let (metre, pascal) = (
        units.length_m,
        units.force_n / (units.length_m * units.length_m),
    );
    within_si(
        c,
        "geometry.outer_diameter",
        ("Do", "m"),
        d_o,
        metre,
        (1e-9, 1e9),
    );
    let ratio = "geometry.inner_diameter / geometry.outer_diameter";
    within(
        c,
        "geometry.inner_diameter",
        ratio,
        g.inner_diameter / d_o,
        0.0,
        0.9,
    );
    let ratio = "geometry.rubber_layer_thickness / geometry.outer_diameter";
    within(
        c,
        "geometry.rubber_layer_thickness",
        ratio,
        t_r / d_o,
        1e-5,
        10.0,
    );
    let ratio = "geometry.shim_thickness / geometry.rubber_layer_thickness";
    within(
        c,
        "geometry.shim_thickness",
        ratio,
        g.shim_thickness / t_r,
        1e-6,
        1e3,
    );
    let n = g.rubber_layers as f64;
    let h = n * t_r + (n - 1.0) * g.shim_thickness;
    within(
        c,
        "geometry.rubber_layers",
        "H / Do (slenderness)",
        h / d_o,
        0.0,
        100.0,
    );
    let g0 = r.shear_modulus;
    within_si(
        c,
        "rubber.shear_modulus",
        ("G0", "Pa"),
        g0,
        pascal,
        (1.0, 1e18),
    );
    // The shape factor, given or from its rule (a rule on a very thin layer gives an S
    // of thousands, whose axial stiffness the local solve cannot resolve).
    let (d_i, area) = (
        g.inner_diameter,
        d_o * d_o - g.inner_diameter * g.inner_diameter,
    );
    let s = match r.shape_factor {
        ShapeFactor::Value(s) => s,
        ShapeFactor::HoleFree => (d_o - d_i) / (4.0 * t_r),
        ShapeFactor::LeadFilled => area / (4.0 * d_o * t_r),
    };
    within(
        c,
        "rubber.shape_factor",
        "S (given or from its rule)",
        s,
        0.05,
        1e3,
    );
    if let Some(k) = r.bulk_modulus {
        within(c, "rubber.bulk_modulus", "K / G0", k / g0, 1e-3, 1e12);
    }
    if let Some(s) = r.cavitation_stress {
        within(
            c,
            "rubber.cavitation_stress",
            "sigma_c / G0",
            s / g0,
            1e-6,
            1e6,
        );
    }
    let tr = n * t_r;
    if let Some(k) = r.cavitation_hardening {
        within(
            c,
            "rubber.cavitation_hardening",
            "kc * Tr",
            k * tr,
            1e-6,
            1e6,
        );
    }
    within(
        c,
        "rubber.tension_damage_rate",
        "the rate",
        r.tension_damage_rate,
        0.0,
        1e6,
    );
    if let Some(l) = &spec.lead {
        lead_domain(c, l, g0 * std::f64::consts::PI * d_o * d_o / 4.0 / tr, tr);
    }
}

/// The lead core's part of [`domain`]; `ks` is the rubber's shear stiffness scale
/// `G0·π Do²/4 / Tr`, `tr` the rubber thickness.
fn lead_domain(c: &mut Checker, l: &LeadSpec, ks: f64, tr: f64) {
    within(
        c,
        "lead.stiffness",
        "k / (G0 Ab / Tr)",
        l.stiffness / ks,
        1e-6,
        1e6,
    );
    let ratio = "lead.yield_displacement / Tr";
    within(
        c,
        "lead.yield_displacement",
        ratio,
        l.yield_displacement / tr,
        1e-6,
        10.0,
    );
    within(c, "lead.exponent", "n", l.exponent, 0.1, 100.0);
    within(c, "lead.beta", "beta", l.beta, -1e3, 1e3);
    within(c, "lead.gamma", "gamma", l.gamma, -1e3, 1e3);
    let sum = l.beta + l.gamma;
    within(c, "lead.beta + lead.gamma", "beta + gamma", sum, 1e-3, 2e3);
}

/// Every derived quantity of an accepted parameter set must be a finite, positive,
/// normal number (`docs/reliability.md` §1); a violation names `derived.<quantity>`.
pub(crate) fn derived_violations(d: &Derived, cavitation_capacity: f64) -> Vec<ParamViolation> {
    let mut c = Checker { out: Vec::new() };
    let quantities = d
        .named()
        .into_iter()
        .chain([("cavitation_capacity", cavitation_capacity)]);
    for (name, v) in quantities {
        if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
            c.fail(
                &format!("derived.{name}"),
                num(v),
                "must be finite and > 0 (it follows from geometry.* and rubber.*; \
                 docs/reliability.md §1)",
            );
        }
    }
    c.out
}

fn units(c: &mut Checker, spec: &BearingSpec) {
    if UnitSystem::parse(&spec.units).is_none() {
        c.fail("units", &spec.units, UNIT_LABEL_RULE);
    }
}

fn limits(c: &mut Checker, l: &LimitsSpec) {
    c.num(
        "limits.rupture_shear_strain",
        l.rupture_shear_strain,
        l.rupture_shear_strain > 0.0,
        "must be > 0 (a strain: 4.0 = 400 %)",
    );
    if let Some(d) = l.displacement_capacity {
        c.num(
            "limits.displacement_capacity",
            d,
            d > 0.0,
            "must be > 0 (omit for none)",
        );
    }
    c.num(
        "limits.tensile_rupture_strain",
        l.tensile_rupture_strain,
        l.tensile_rupture_strain > 0.0,
        "must be > 0 (a strain: 1.0 = 100 %)",
    );
}

fn geometry(c: &mut Checker, spec: &BearingSpec) {
    let g = &spec.geometry;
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
            format!(
                "must be < geometry.outer_diameter = {}",
                num(g.outer_diameter)
            ),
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
}

fn rubber(c: &mut Checker, spec: &BearingSpec) {
    let r = &spec.rubber;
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
    if let Some(ls) = &r.large_strain {
        large_strain(c, ls);
    }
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
    if let Some(k) = r.cavitation_hardening {
        c.num(
            "rubber.cavitation_hardening",
            k,
            k > 0.0,
            "must be > 0 (Kumar's kc, 1/length; omit for 10 per metre)",
        );
    }
    c.num(
        "rubber.tension_damage",
        r.tension_damage,
        (0.0..1.0).contains(&r.tension_damage),
        "must satisfy 0 <= phi_max < 1",
    );
    c.num(
        "rubber.tension_damage_rate",
        r.tension_damage_rate,
        r.tension_damage_rate > 0.0,
        "must be > 0",
    );
}

/// The large-strain law's coefficients (`docs/theory.md` §3.1): each in its range, and
/// `g` positive at every strain.
fn large_strain(c: &mut Checker, ls: &LargeStrainSpec) {
    let a = c.num(
        "rubber.large_strain.softening",
        ls.softening,
        (0.0..=10.0).contains(&ls.softening),
        "must satisfy 0 <= a <= 10",
    );
    let ga = c.num(
        "rubber.large_strain.softening_strain",
        ls.softening_strain,
        (0.01..=10.0).contains(&ls.softening_strain),
        "must satisfy 0.01 <= gamma_a <= 10",
    );
    let b = c.num(
        "rubber.large_strain.stiffening",
        ls.stiffening,
        (0.0..=1.0).contains(&ls.stiffening),
        "must satisfy 0 <= b <= 1",
    );
    c.num(
        "rubber.large_strain.exponent",
        ls.exponent,
        (2.0..=8.0).contains(&ls.exponent),
        "must satisfy 2 <= m <= 8",
    );
    if a && ga && b {
        let low = ls.law().lower_bound();
        if low <= 0.05 {
            c.fail(
                "rubber.large_strain.softening",
                ls.softening,
                format!(
                    "with softening_strain and stiffening gives a modulus that may fall to \
                     {} G0 or less (the bound 1 - a e^(-1/gamma_a) - b must be > 0.05)",
                    num(low)
                ),
            );
        }
    }
}

fn section(c: &mut Checker, spec: &BearingSpec) {
    let n = spec.section.springs;
    if !(4..=10_000).contains(&n) || n % 2 != 0 {
        c.fail("section.springs", n, "must be an even integer in 4..=10000");
    }
}

fn lead(c: &mut Checker, l: &LeadSpec) {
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
                num(l.beta + l.gamma),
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
                    num(l.beta)
                ),
            );
        }
    }
}

/// The heating constants (SI, `docs/theory.md` §13): physical ranges, and a lead core to
/// heat (`geometry.inner_diameter` is its diameter).
fn heating(c: &mut Checker, h: &HeatingSpec, core_diameter: f64) {
    if core_diameter.is_finite() && core_diameter <= 0.0 {
        c.fail(
            "lead.heating",
            "on",
            "needs a lead core: geometry.inner_diameter (the core's diameter) must be > 0",
        );
    }
    let t0 = h.initial_temperature;
    c.num(
        "lead.heating.initial_temperature",
        t0,
        (-100.0..200.0).contains(&t0),
        "must be in -100..200 (degrees C)",
    );
    c.num(
        "lead.heating.strength_decay",
        h.strength_decay,
        (0.0..=0.1).contains(&h.strength_decay),
        "must be in 0..=0.1 (1/degree C; Kalpakidis: 0.0069)",
    );
    let (tc, tm) = (h.cutoff_temperature, h.melting_temperature);
    if c.num(
        "lead.heating.cutoff_temperature",
        tc,
        tc > t0,
        "must be above lead.heating.initial_temperature",
    ) {
        c.num(
            "lead.heating.melting_temperature",
            tm,
            tm > tc && tm <= 1000.0,
            "must be above lead.heating.cutoff_temperature and at most 1000",
        );
    }
    c.num(
        "lead.heating.molten_strength",
        h.molten_strength,
        h.molten_strength >= 1e-4 && h.molten_strength <= (-h.strength_decay * (tc - t0)).exp(),
        "must be at least 1e-4 and at most the strength factor at the cut-off",
    );
    for (field, v, lo, hi, unit) in [
        (
            "lead.heating.lead_density",
            h.lead_density,
            1.0,
            1e5,
            "kg/m3",
        ),
        (
            "lead.heating.lead_specific_heat",
            h.lead_specific_heat,
            1.0,
            1e5,
            "J/(kg C)",
        ),
        (
            "lead.heating.steel_conductivity",
            h.steel_conductivity,
            0.0,
            1e4,
            "W/(m C)",
        ),
        (
            "lead.heating.steel_diffusivity",
            h.steel_diffusivity,
            1e-9,
            1e-2,
            "m2/s",
        ),
    ] {
        c.num(
            field,
            v,
            v >= lo && v <= hi && (lo == 0.0 || v > 0.0),
            &format!("must be in {lo}..={hi} ({unit}, SI whatever the file's units)"),
        );
    }
}
