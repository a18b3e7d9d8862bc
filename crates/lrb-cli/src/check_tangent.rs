//! `lrb check-tangent`: the consistent tangent against central finite differences at
//! seeded random states ([`lead_rubber::tangent_check::check_random_states`]). Fast
//! (about 0.2 ms per state), so it prints no progress.

use std::fmt::Write as _;

use clap::Args;
use lead_rubber::tangent_check::check_random_states;

use crate::params_source::ParamsSource;
use crate::{CliResult, Progress, print_stdout};

/// Arguments of `lrb check-tangent`.
#[derive(Debug, Args)]
pub struct CheckTangentArgs {
    /// Bearing parameters.
    #[command(flatten)]
    pub params: ParamsSource,
    /// Random states to draw (checked plus skipped near kinks).
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub samples: u64,
    /// Seed of the random states (same seed, same states).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Largest acceptable relative error; exit code 1 above it.
    #[arg(long, default_value = "1e-6", value_parser = positive_number)]
    pub max_error: f64,
}

/// A finite number > 0 (clap value parser).
pub fn positive_number(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}` is not a positive number")),
    }
}

fn matrix(k: &[[f64; 2]; 2]) -> String {
    format!(
        "[[{:.9e}, {:.9e}], [{:.9e}, {:.9e}]]",
        k[0][0], k[0][1], k[1][0], k[1][1]
    )
}

/// Runs `lrb check-tangent`.
pub fn run(args: &CheckTangentArgs, _progress: Progress) -> CliResult<()> {
    let (params, label) = args.params.load()?;
    let samples = usize::try_from(args.samples).map_err(|_| "--samples is too large")?;
    let r = check_random_states(&params, samples, args.seed).map_err(|e| e.to_string())?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{label}: worst relative error {:.3e} (max allowed {:e}) over {} checked states, {} skipped near kinks (seed {})",
        r.worst, args.max_error, r.checked, r.skipped_near_kink, args.seed
    );
    let c = &r.coverage;
    let _ = writeln!(
        out,
        "coverage: loading {}, unloading {}, reloading {}, u>0 {}, u<0 {}, compression {}, tension {}, past critical {}",
        c.loading,
        c.unloading,
        c.reloading,
        c.positive_u,
        c.negative_u,
        c.compression,
        c.tension,
        c.past_critical
    );
    if let Some((s0, input, check)) = &r.worst_case {
        let _ = writeln!(
            out,
            "worst case: committed u = {:.6} mm, w = {:.6} mm, P = {:.6} kN, z = {:.6} mm; trial u = {:.6} mm, w = {:.6} mm",
            s0.u, s0.w, s0.axial_force, s0.z, input.u, input.w
        );
        let a = check.analytic;
        let f = check.finite_difference;
        let _ = writeln!(
            out,
            "  K consistent  = {}",
            matrix(&[[a[(0, 0)], a[(0, 1)]], [a[(1, 0)], a[(1, 1)]]])
        );
        let _ = writeln!(
            out,
            "  K finite diff = {}",
            matrix(&[[f[(0, 0)], f[(0, 1)]], [f[(1, 0)], f[(1, 1)]]])
        );
    }
    print_stdout(&out)?;
    if r.checked == 0 {
        return Err(format!(
            "no state could be checked ({} drawn, {} near kinks)",
            samples, r.skipped_near_kink
        ));
    }
    if r.worst.is_nan() || r.worst > args.max_error {
        return Err(format!(
            "worst relative tangent error {:.3e} exceeds --max-error {:e}",
            r.worst, args.max_error
        ));
    }
    Ok(())
}
