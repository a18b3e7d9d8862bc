//! Property-modification bounds (ASCE 7-22 §17.2.8.4, `docs/calibration.md`): from a
//! nominal parameter set (e.g. a fitted one) and a factor pair `λ_min ≤ 1 ≤ λ_max` per
//! named field, the lower- and upper-bound sets that the bounding analyses need, each
//! named field multiplied by its factor and the result validated by the element's
//! parameter checks.

use lead_rubber::BearingParams;
use lead_rubber::params::{BearingSpec, numeric_fields_mut};

use crate::CalibrateError;

/// The factors of one field: `lower ≤ 1 ≤ upper`, both finite and positive.
#[derive(Debug, Clone, PartialEq)]
pub struct Lambda {
    /// Dotted schema path, e.g. `rubber.shear_modulus`.
    pub path: String,
    /// `λ_min`.
    pub lower: f64,
    /// `λ_max`.
    pub upper: f64,
}

/// The lower- and upper-bound sets of `nominal` (in that order).
pub fn bound_sets(
    nominal: &BearingSpec,
    lambdas: &[Lambda],
) -> Result<(BearingParams, BearingParams), CalibrateError> {
    check(nominal, lambdas)?;
    let scaled = |which: &'static str, pick: fn(&Lambda) -> f64| {
        let mut spec = nominal.clone();
        for (path, value) in numeric_fields_mut(&mut spec) {
            if let Some(l) = lambdas.iter().find(|l| l.path == path) {
                *value *= pick(l);
            }
        }
        BearingParams::new(spec).map_err(|e| CalibrateError::BoundSet {
            which,
            message: e.to_string(),
        })
    };
    Ok((scaled("lower", |l| l.lower)?, scaled("upper", |l| l.upper)?))
}

/// Each path a numeric field present in `nominal`, named once, with valid factors.
fn check(nominal: &BearingSpec, lambdas: &[Lambda]) -> Result<(), CalibrateError> {
    let mut walk = nominal.clone();
    let fields: Vec<&str> = numeric_fields_mut(&mut walk).iter().map(|f| f.0).collect();
    for (k, l) in lambdas.iter().enumerate() {
        if lambdas[..k].iter().any(|m| m.path == l.path) {
            return Err(CalibrateError::Duplicate(l.path.clone()));
        }
        if !fields.contains(&l.path.as_str()) {
            return Err(CalibrateError::UnknownBoundField {
                name: l.path.clone(),
                known: fields.join(", "),
            });
        }
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(l.lower) && ok(l.upper) && l.lower <= 1.0 && 1.0 <= l.upper) {
            return Err(CalibrateError::BadLambda {
                name: l.path.clone(),
                lower: l.lower,
                upper: l.upper,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use lead_rubber::params::thesis_lrb_spec;

    fn lambda(path: &str, lower: f64, upper: f64) -> Lambda {
        Lambda {
            path: path.into(),
            lower,
            upper,
        }
    }

    #[test]
    fn bound_sets_scale_the_named_fields_and_keep_the_others() {
        let nominal = thesis_lrb_spec();
        let (lo, hi) = bound_sets(
            &nominal,
            &[
                lambda("rubber.shear_modulus", 0.9, 1.3),
                lambda("lead.yield_displacement", 0.85, 1.25),
            ],
        )
        .unwrap();
        let g0 = nominal.rubber.shear_modulus;
        let uy = nominal.lead.as_ref().unwrap().yield_displacement;
        assert_eq!(lo.spec().rubber.shear_modulus, g0 * 0.9);
        assert_eq!(hi.spec().rubber.shear_modulus, g0 * 1.3);
        assert_eq!(
            lo.spec().lead.as_ref().unwrap().yield_displacement,
            uy * 0.85
        );
        assert_eq!(
            hi.spec().lead.as_ref().unwrap().yield_displacement,
            uy * 1.25
        );
        let mut rest = hi.spec().clone();
        rest.rubber.shear_modulus = g0;
        rest.lead.as_mut().unwrap().yield_displacement = uy;
        assert_eq!(rest, nominal);
    }

    #[test]
    fn bad_factors_and_fields_are_refused_by_name() {
        let nominal = thesis_lrb_spec();
        let err = |l: Vec<Lambda>| bound_sets(&nominal, &l).unwrap_err().to_string();
        assert!(err(vec![lambda("rubber.shear_modulu", 0.9, 1.1)]).contains("rubber.shear_modulu"));
        assert!(err(vec![lambda("lead.alpha", 1.1, 1.2)]).contains("lead.alpha"));
        assert!(err(vec![lambda("lead.alpha", 0.0, 1.2)]).contains("lambda"));
        let twice = vec![
            lambda("lead.alpha", 0.9, 1.1),
            lambda("lead.alpha", 0.8, 1.2),
        ];
        assert!(err(twice).contains("twice"));
        // alpha past its limit (< 1) in the upper set: the element's check names the field.
        let msg = err(vec![lambda("lead.alpha", 0.5, 200.0)]);
        assert!(msg.contains("upper") && msg.contains("lead.alpha"), "{msg}");
    }
}
