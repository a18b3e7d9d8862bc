//! `lrb check-tangent`: the consistent tangent against central finite differences at
//! seeded random states ([`lead_rubber::tangent_check::check_random_states`], or
//! [`lead_rubber::tangent_check::check_random_states_3d`] for the spatial bearing with
//! `--spatial`). Fast (about 0.2 ms per state), so it prints no progress.

use std::fmt::Write as _;

use clap::Args;
use lead_rubber::tangent_check::{
    Coverage, Dropped, check_random_states_2d, check_random_states_3d,
};

use crate::params_source::ParamsSource;
use crate::{CliResult, Progress, print_stdout};

/// Arguments of `lrb check-tangent`.
#[derive(Debug, Args)]
pub struct CheckTangentArgs {
    /// Bearing parameters.
    #[command(flatten)]
    pub params: ParamsSource,
    /// Random states to draw (checked, skipped near kinks or dropped: a sample that fails
    /// to solve inside the model's range is a failure, exit code 1).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub samples: u64,
    /// Seed of the random states (same seed, same states).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub seed: u64,
    /// Largest acceptable relative error; exit code 1 above it.
    #[arg(long, allow_negative_numbers = true, default_value = "1e-6", value_parser = positive_number)]
    pub max_error: f64,
    /// Check the spatial (bidirectional) bearing's 3×3 tangent on random orbits instead
    /// of the planar 2×2 one.
    #[arg(long)]
    pub spatial: bool,
}

/// A finite number > 0 (clap value parser).
pub fn positive_number(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("`{s}` is not a positive number")),
    }
}

/// A small matrix as `[[a, b], [c, d]]`.
fn matrix<const R: usize, const C: usize>(k: &nalgebra::SMatrix<f64, R, C>) -> String {
    let rows: Vec<String> = (0..R)
        .map(|i| {
            let row: Vec<String> = (0..C).map(|j| format!("{:.9e}", k[(i, j)])).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

fn coverage_line(c: &Coverage, side: &str) -> String {
    format!(
        "coverage: loading {}, unloading {}, reloading {}, {side}>0 {}, {side}<0 {}, compression {}, tension {}, past critical {}, cavitated springs {}, damaged springs {}, deep tension {}",
        c.loading,
        c.unloading,
        c.reloading,
        c.positive_u,
        c.negative_u,
        c.compression,
        c.tension,
        c.past_critical,
        c.cavitated,
        c.damaged,
        c.deep_tension
    )
}

/// The dropped samples by reason, and the first failure.
fn dropped_line(d: &Dropped) -> String {
    let mut line = format!(
        "dropped: {} ({} failures: no convergence {}, lead core {}, other {}; not failures: out of range {}, tilted past {} rad {})",
        d.total(),
        d.failures(),
        d.no_convergence,
        d.lead_core,
        d.other,
        d.out_of_range,
        lead_rubber::tangent_check::MAX_TILT,
        d.tilted
    );
    if let Some((stage, e)) = &d.first_failure {
        let _ = write!(line, "\nfirst failure ({stage}): {e}");
    }
    line
}

/// Runs `lrb check-tangent`.
pub fn run(args: &CheckTangentArgs, progress: Progress) -> CliResult<()> {
    let (params, label) = args.params.load(progress)?;
    let samples = usize::try_from(args.samples).map_err(|_| "--samples is too large")?;
    let mut out = String::new();
    let (worst, checked, skipped, failures) = if args.spatial {
        let r = check_random_states_3d(&params, samples, args.seed).map_err(|e| e.to_string())?;
        let _ = writeln!(
            out,
            "{label} (spatial): worst relative error {:.3e} (max allowed {:e}) over {} checked states, {} skipped near kinks (seed {})",
            r.worst, args.max_error, r.checked, r.skipped_near_kink, args.seed
        );
        let _ = writeln!(out, "{}", coverage_line(&r.coverage, "u_y"));
        let _ = writeln!(out, "{}", dropped_line(&r.dropped));
        if let Some((s0, input, check)) = &r.worst_case {
            let _ = writeln!(
                out,
                "worst case: committed u = {:?} mm, w = {:.6} mm, eps0 = {:.6e}, z = {:?} mm; trial u = {:?} mm, w = {:.6} mm",
                s0.u(),
                s0.w(),
                s0.eps0(),
                s0.z(),
                input.u,
                input.w
            );
            let _ = writeln!(out, "  K consistent  = {}", matrix(&check.analytic));
            let _ = writeln!(
                out,
                "  K finite diff = {}",
                matrix(&check.finite_difference)
            );
        }
        (
            r.worst,
            r.checked,
            r.skipped_near_kink,
            r.dropped.failures(),
        )
    } else {
        let r = check_random_states_2d(&params, samples, args.seed).map_err(|e| e.to_string())?;
        let _ = writeln!(
            out,
            "{label}: worst relative error {:.3e} (max allowed {:e}) over {} checked states, {} skipped near kinks (seed {})",
            r.worst, args.max_error, r.checked, r.skipped_near_kink, args.seed
        );
        let _ = writeln!(out, "{}", coverage_line(&r.coverage, "u"));
        let _ = writeln!(out, "{}", dropped_line(&r.dropped));
        if let Some((s0, input, check)) = &r.worst_case {
            let _ = writeln!(
                out,
                "worst case: committed u = {:.6} mm, w = {:.6} mm, eps0 = {:.6e}, z = {:.6} mm; trial u = {:.6} mm, w = {:.6} mm",
                s0.u(),
                s0.w(),
                s0.eps0(),
                s0.z(),
                input.u,
                input.w
            );
            let _ = writeln!(out, "  K consistent  = {}", matrix(&check.analytic));
            let _ = writeln!(
                out,
                "  K finite diff = {}",
                matrix(&check.finite_difference)
            );
        }
        (
            r.worst,
            r.checked,
            r.skipped_near_kink,
            r.dropped.failures(),
        )
    };
    print_stdout(&out)?;
    if checked == 0 {
        return Err(format!(
            "no state could be checked ({samples} drawn, {skipped} near kinks)"
        ));
    }
    if failures > 0 {
        return Err(format!(
            "{failures} of {samples} samples failed to solve (see `dropped:`)"
        ));
    }
    if worst.is_nan() || worst > args.max_error {
        return Err(format!(
            "worst relative tangent error {worst:.3e} exceeds --max-error {:e}",
            args.max_error
        ));
    }
    Ok(())
}
