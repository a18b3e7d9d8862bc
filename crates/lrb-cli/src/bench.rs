//! `lrb bench`: median wall time of one converged state determination (trial solve and
//! consistent tangent) on the thesis's cyclic protocol at constant axial load.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use clap::Args;
use lead_rubber::drivers::{AxialControl, cyclic_path, trial_at_axial_load};
use lead_rubber::{BasicElement2d, BearingParams};

use crate::params_source::ParamsSource;
use crate::{CliResult, Progress, print_stdout};

/// Axial load of the protocol (kN).
pub const BENCH_AXIAL_LOAD: f64 = 178.0;
/// Amplitudes of the protocol (mm), two cycles each at 1 mm steps.
pub const BENCH_AMPLITUDES: [f64; 4] = [25.0, 50.0, 100.0, 150.0];

/// Seconds after which the repeats report progress on stderr.
const PROGRESS_AFTER_S: f64 = 2.0;

/// Arguments of `lrb bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Bearing parameters.
    #[command(flatten)]
    pub params: ParamsSource,
    /// Timed repeats of the whole protocol (after one warm-up).
    #[arg(long, allow_negative_numbers = true, default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub repeats: u32,
}

/// One pass of the protocol on a fresh element: `(elapsed ns, converged set_trial calls)`.
fn one_repeat(params: &Arc<BearingParams>, path: &[f64]) -> CliResult<(f64, u64)> {
    let ctl = AxialControl::default();
    let mut el = BasicElement2d::new(params.clone()).map_err(|e| e.to_string())?;
    let mut calls = 0u64;
    let start = Instant::now();
    for &u in path {
        let (outer, _) = trial_at_axial_load(&mut el, u, BENCH_AXIAL_LOAD, &ctl)
            .map_err(|e| format!("protocol step at u = {u} mm failed: {e}"))?;
        el.commit().map_err(|e| e.to_string())?;
        calls += u64::from(outer);
    }
    let ns = start.elapsed().as_nanos() as f64;
    black_box(el.committed());
    Ok((ns, calls))
}

/// Median of a non-empty slice.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Runs `lrb bench`.
pub fn run(args: &BenchArgs, progress: Progress) -> CliResult<()> {
    let (params, label) = args.params.load(progress)?;
    // Starts at u = 0, where the first trial applies P.
    let path = cyclic_path(&BENCH_AMPLITUDES, 2, 1.0);
    one_repeat(&params, &path)?; // warm-up
    let mut per_call = Vec::with_capacity(args.repeats as usize);
    let mut calls = 0;
    let start = Instant::now();
    for i in 0..args.repeats {
        let (ns, n) = one_repeat(&params, &path)?;
        // Only slow benchmarks (big parameter sets, many repeats) report progress.
        if start.elapsed().as_secs_f64() > PROGRESS_AFTER_S {
            progress.say(format!("bench {label}: repeat {}/{}", i + 1, args.repeats));
        }
        calls = n;
        per_call.push(ns / n.max(1) as f64);
    }
    print_stdout(&format!(
        "{label}: median {:.0} ns per state determination ({} repeats x {calls} calls)\n",
        median(&mut per_call),
        args.repeats
    ))
}

#[cfg(test)]
mod tests {
    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(super::median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(super::median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
