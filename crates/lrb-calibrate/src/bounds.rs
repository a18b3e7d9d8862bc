//! Bounds by a change of variable: the search runs on an unbounded `θ` and the parameter
//! is `x = lo + (hi − lo)·(1 + sin θ)/2` (the MINUIT map, James & Roos 1975), which stays
//! in `[lo, hi]` for every `θ`, so an unconstrained Levenberg–Marquardt step can never
//! leave the bounds.

use crate::CalibrateError;

/// Lower and upper bound of a free parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl Bounds {
    /// `[lower, upper]`.
    pub fn new(lower: f64, upper: f64) -> Bounds {
        Bounds { lower, upper }
    }

    /// Checks that the bounds are finite and increasing and hold `start` strictly inside
    /// (at a bound the map's derivative is zero and the search could not move it).
    pub fn check(&self, name: &str, start: f64) -> Result<(), CalibrateError> {
        let Bounds { lower, upper } = *self;
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(CalibrateError::BadBounds {
                name: name.into(),
                lower,
                upper,
            });
        }
        if !(start > lower && start < upper) {
            return Err(CalibrateError::StartOutsideBounds {
                name: name.into(),
                start,
                lower,
                upper,
            });
        }
        Ok(())
    }

    /// The parameter at `θ`.
    pub fn to_param(&self, theta: f64) -> f64 {
        let x = self.lower + 0.5 * (self.upper - self.lower) * (1.0 + theta.sin());
        x.clamp(self.lower, self.upper)
    }

    /// The `θ` of `x` (in `[−π/2, π/2]`).
    pub fn to_theta(&self, x: f64) -> f64 {
        let s = 2.0 * (x - self.lower) / (self.upper - self.lower) - 1.0;
        s.clamp(-1.0, 1.0).asin()
    }

    /// Whether `x` is within `rel` of the bound range from a bound (a fit that ends there
    /// is held by the bound, not by the tests).
    pub fn at_bound(&self, x: f64, rel: f64) -> bool {
        let tol = rel * (self.upper - self.lower);
        x - self.lower <= tol || self.upper - x <= tol
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_round_trips_and_never_leaves_the_bounds() {
        let b = Bounds::new(2.0, 5.0);
        for x in [2.1, 3.0, 4.99] {
            assert!((b.to_param(b.to_theta(x)) - x).abs() < 1e-12, "{x}");
        }
        for theta in [-100.0, -1.0, 0.0, 2.0, 1e6] {
            let x = b.to_param(theta);
            assert!((2.0..=5.0).contains(&x), "{theta} -> {x}");
        }
    }

    #[test]
    fn bounds_that_exclude_the_start_are_refused_by_name() {
        let e = Bounds::new(1.0, 2.0).check("lead.alpha", 3.0).unwrap_err();
        assert!(e.to_string().contains("lead.alpha"), "{e}");
        assert!(e.to_string().contains("3"), "{e}");
        assert!(Bounds::new(2.0, 1.0).check("x", 1.5).is_err());
        assert!(Bounds::new(1.0, f64::INFINITY).check("x", 1.5).is_err());
        assert!(Bounds::new(1.0, 2.0).check("x", 1.0).is_err());
        assert!(Bounds::new(1.0, 2.0).check("x", 1.5).is_ok());
    }
}
