//! `lrb run`: one element through a deformation history, committing after every row.
//! Rows prescribing `P` are held by the outer Newton on `w`
//! ([`lead_rubber::drivers::trial_at_axial_load`]).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;
use lead_rubber::{BasicElement2d, BearingParams};

use crate::history::{self, AxialControl, History};
use crate::params_source::ParamsSource;
use crate::{CliResult, Progress, output};

/// Arguments of `lrb run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Bearing parameters.
    #[command(flatten)]
    pub params: ParamsSource,
    /// History CSV: a header row, then rows with `u` and `w` (shortening) in the
    /// parameter file's length unit, or `P` (axial compression) in its force unit (mm
    /// and kN for the presets and `units = "kN-mm-s"`), optionally `t` (s: the steps'
    /// time, for a heated lead core's conduction); other columns are ignored, `#` lines
    /// skipped.
    #[arg(long, value_name = "FILE.csv")]
    pub history: PathBuf,
    /// Output CSV (default: standard output).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Which column drives the axial direction when the history has both `w` and `P`.
    #[arg(long, value_enum, value_name = "w|P")]
    pub axial: Option<AxialControl>,
}

/// Columns `lrb run` appends to the shared row: the row's time `t` (s, 0 without a `t`
/// column) and the lead core's absolute temperature `T_L` (°C: initial temperature plus
/// the rise, where the C ABI reports the rise alone, `docs/outputs.md`; empty without
/// heating).
pub const THERMAL_COLUMNS: [&str; 2] = ["t", "T_L"];

/// The lead core's absolute temperature `T_L` (°C) at `step`: the initial temperature
/// plus the record's rise; NaN (an empty cell) without heating.
pub fn lead_temperature(params: &BearingParams, step: &lead_rubber::Step2d) -> f64 {
    params.heating().map_or(f64::NAN, |h| {
        h.initial_temperature + step.state.lead_temperature_rise()
    })
}

/// Histories at least this long report progress on stderr.
const PROGRESS_ROWS: usize = 20_000;

/// Why driving stopped early.
enum Stop {
    /// Writing the output failed.
    Io(io::Error),
    /// A history row did not converge: `(0-based row, rows written, message)`.
    Step(usize, String),
}

impl From<io::Error> for Stop {
    fn from(e: io::Error) -> Self {
        Stop::Io(e)
    }
}

/// Drives the element row by row, writing one CSV row per committed step.
fn drive(
    params: Arc<BearingParams>,
    hist: &History,
    out: &mut impl Write,
    label: &str,
    progress: Progress,
) -> Result<(), Stop> {
    writeln!(out, "{}", output::units_line(&params))?;
    writeln!(out, "{},{}", output::header(), THERMAL_COLUMNS.join(","))?;
    let mut el = BasicElement2d::new(params).map_err(|e| Stop::Step(0, e.to_string()))?;
    let n = hist.rows.len();
    let long = n >= PROGRESS_ROWS;
    if long {
        progress.say(format!("run {label}: {n} history rows"));
    }
    history::drive(&mut el, hist, |i, el, local, outer| {
        let row = &hist.rows[i];
        let temperature = lead_temperature(el.params(), el.trial());
        writeln!(
            out,
            "{},{},{}",
            output::row(el.trial(), local, outer),
            output::num(row.t),
            output::num(temperature)
        )?;
        if long && (i + 1) % (n / 10).max(1) == 0 {
            progress.say(format!("run {label}: {}/{n} rows", i + 1));
        }
        Ok::<(), io::Error>(())
    })
    .map_err(|e| match e {
        history::DriveStop::Step(i, msg) => Stop::Step(i, msg),
        history::DriveStop::Sink(e) => Stop::Io(e),
    })?;
    Ok(())
}

/// Runs `lrb run`.
pub fn run(args: &RunArgs, progress: Progress) -> CliResult<()> {
    let (params, label) = args.params.load(progress)?;
    let hist = history::read(&args.history, args.axial)?;
    let target = args.out.as_ref().map_or_else(
        || "standard output".to_string(),
        |p| format!("`{}`", p.display()),
    );
    let sink: Box<dyn Write> = match &args.out {
        Some(p) => Box::new(
            File::create(p).map_err(|e| format!("cannot create output file {target}: {e}"))?,
        ),
        None => Box::new(io::stdout().lock()),
    };
    let mut out = BufWriter::new(sink);
    let result = drive(params, &hist, &mut out, &label, progress);
    // Rows done so far are kept even when a later row fails.
    let flushed = out.flush();
    // A closed pipe or a full disk truncates the output: a failure (exit 1), so that
    // a script does not take a truncated result for a whole one.
    let io_error = |e: io::Error| Err(format!("cannot write {target}: {e}"));
    match result {
        Ok(()) => flushed.or_else(io_error),
        Err(Stop::Io(e)) => io_error(e),
        Err(Stop::Step(i, msg)) => {
            let row = &hist.rows[i];
            let axial = match hist.control {
                AxialControl::Force => "P",
                AxialControl::Shortening => "w",
            };
            Err(format!(
                "history row {} ({} line {}, u = {}, {axial} = {}): {msg} ({i} {} written to {target})",
                i + 1,
                args.history.display(),
                row.line,
                row.u,
                row.axial,
                if i == 1 { "row" } else { "rows" },
            ))
        }
    }
}
