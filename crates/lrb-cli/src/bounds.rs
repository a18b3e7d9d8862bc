//! `lrb bounds`: the lower- and upper-bound parameter files of a nominal (e.g. fitted)
//! bearing from property-modification factors (ASCE 7-22 §17.2.8.4;
//! `docs/calibration.md`, "Property-modification bounds").

use std::path::{Path, PathBuf};

use clap::Args;
use lead_rubber::BearingParams;
use lrb_calibrate::{Lambda, bound_sets};

use crate::calibrate::parse_path_range;
use crate::params_source::ParamsSource;
use crate::{CliResult, Progress, print_stdout};

/// Arguments of `lrb bounds`.
#[derive(Debug, Args)]
pub struct BoundsArgs {
    /// The nominal parameters (every field without a factor is kept).
    #[command(flatten)]
    pub params: ParamsSource,
    /// A field's factors `PATH=LAMBDA_MIN:LAMBDA_MAX` (0 < min <= 1 <= max), e.g.
    /// `rubber.shear_modulus=0.85:1.3`. Repeatable.
    #[arg(long = "lambda", value_name = "PATH=MIN:MAX", required = true)]
    pub lambdas: Vec<String>,
    /// The lower-bound parameter file (TOML).
    #[arg(long, value_name = "FILE.toml")]
    pub out_lower: PathBuf,
    /// The upper-bound parameter file (TOML).
    #[arg(long, value_name = "FILE.toml")]
    pub out_upper: PathBuf,
}

/// Runs `lrb bounds`.
pub fn run(args: &BoundsArgs, progress: Progress) -> CliResult<()> {
    let (nominal, label) = args.params.load(progress)?;
    let lambdas = args
        .lambdas
        .iter()
        .map(|a| {
            let (path, lower, upper) =
                parse_path_range("lambda", "PATH=MIN:MAX", a, "rubber.shear_modulus=0.85:1.3")?;
            Ok(Lambda { path, lower, upper })
        })
        .collect::<CliResult<Vec<_>>>()?;
    let (lower, upper) = bound_sets(nominal.spec(), &lambdas).map_err(|e| e.to_string())?;
    write(&args.out_lower, "lower", &label, &lambdas, &lower)?;
    write(&args.out_upper, "upper", &label, &lambdas, &upper)?;
    print_stdout(&format!(
        "bounds of {label}: {} field(s) scaled; wrote `{}` and `{}`\n",
        lambdas.len(),
        args.out_lower.display(),
        args.out_upper.display()
    ))
}

/// Writes one bound set with a header naming its source and factors.
fn write(
    path: &Path,
    which: &str,
    label: &str,
    lambdas: &[Lambda],
    params: &BearingParams,
) -> CliResult<()> {
    let mut text = format!("# {which}-bound parameters of {label} (lrb bounds):\n");
    for l in lambdas {
        let f = if which == "lower" { l.lower } else { l.upper };
        text.push_str(&format!("#   {} x {f}\n", l.path));
    }
    text.push_str(&params.to_toml_string());
    std::fs::write(path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}
