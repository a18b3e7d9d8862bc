//! Validation of a parameter file against the model's limits (`docs/theory.md` §1):
//! every violated limit is reported, each naming its field (the dotted path of the TOML
//! file) and the limit.

use super::spec::{BearingSpec, LeadSpec, LimitsSpec, ShapeFactor};
use super::units::{UNIT_SYSTEMS, UnitSystem};
use crate::error::ParamViolation;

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
            value: value.to_string(),
        });
    }
    /// Finite and satisfying `ok`, else a violation with `limit`.
    pub(crate) fn num(&mut self, field: &str, v: f64, ok: bool, limit: &str) -> bool {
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

/// The violated limits of `spec` (empty when it is valid).
pub(crate) fn violations(spec: &BearingSpec) -> Vec<ParamViolation> {
    let mut c = Checker { out: Vec::new() };
    units(&mut c, spec);
    geometry(&mut c, spec);
    rubber(&mut c, spec);
    section(&mut c, spec);
    if let Some(l) = &spec.lead {
        lead(&mut c, l);
    }
    limits(&mut c, &spec.limits);
    c.out
}

fn units(c: &mut Checker, spec: &BearingSpec) {
    if UnitSystem::parse(&spec.units).is_none() {
        let known: Vec<&str> = UNIT_SYSTEMS.iter().map(|u| u.label).collect();
        c.fail(
            "units",
            &spec.units,
            format!("must be one of {}", known.join(", ")),
        );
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
