//! `lrb`: the command line of the lead-rubber bearing element (crate `lead-rubber`).
//!
//! * `lrb thesis` reproduces the thesis simulations (monotonic sweeps and cyclic loops at
//!   constant axial load), writes CSV curves, SVG figures and the critical points, and
//!   compares them with the thesis's table ([`mod@reference`]);
//! * `lrb run` drives one element through a deformation history read from CSV;
//! * `lrb check-tangent` compares the consistent tangent with finite differences;
//! * `lrb bench` times the state determination on the thesis's cyclic protocol;
//! * `lrb building` runs a base-isolated building model under a recorded ground motion
//!   (crate `lrb-solver`);
//! * `lrb calibrate` fits parameters to measured force histories (crate `lrb-calibrate`);
//! * `lrb ida` runs an incremental dynamic analysis over a record set (crate
//!   `lrb-campaign`): SQLite store, shards, collapse fragility.
//!
//! The binary is a thin `main` over [`execute`]; the library exists so that the
//! integration tests can read the same reference table as the printout. Units: kN, mm, s.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bench;
pub mod building;
pub mod calibrate;
pub mod check_tangent;
pub mod csv_plot;
pub mod history;
pub mod ida;
pub mod ida_plot;
pub mod output;
pub mod params_source;
pub mod plot;
pub mod reference;
pub mod run;
pub mod thesis;

use std::io::Write as _;

use clap::{Parser, Subcommand};

/// Every fallible CLI operation reports one human-readable message (printed as
/// `error: …` by `main`).
pub type CliResult<T> = Result<T, String>;

/// Command-line arguments.
#[derive(Debug, Parser)]
#[command(
    name = "lrb",
    version,
    about = "Mechanistic lead-rubber bearing element (Lalwani 2017): thesis runs, histories, tangent checks, benchmarks",
    long_about = "Mechanistic lead-rubber bearing element (Lalwani 2017; Han & Warn 2014).\n\
                  Units: kN, mm, s. Compression and shortening are positive."
)]
pub struct Cli {
    /// Suppress progress messages on stderr.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Reproduce the thesis simulations: CSV curves, SVG plots, critical points.
    ///
    /// Monotonic sweeps u = 0 -> 150 mm of both specimens at P = 0, 89, 178, 268, 356 kN
    /// and the LRB cyclic runs of thesis 5.3.3, all at constant P; prints our critical
    /// points beside the thesis model's and the experiments'.
    Thesis(thesis::ThesisArgs),
    /// Drive one element through a deformation history (CSV with `u` and `w` or `P`).
    ///
    /// Writes one CSV row per history row (forces, local unknowns, consistent tangent,
    /// iterations), committing after each.
    Run(run::RunArgs),
    /// Compare the consistent tangent with central finite differences at random states.
    ///
    /// Exit code 1 when the worst relative error exceeds --max-error.
    CheckTangent(check_tangent::CheckTangentArgs),
    /// Time the state determination (median ns per converged trial).
    ///
    /// Protocol: constant P = 178 kN, amplitudes 25, 50, 100, 150 mm, two cycles each,
    /// 1 mm steps; one warm-up, then the timed repeats.
    Bench(bench::BenchArgs),
    /// Time-history analysis of a base-isolated building on mechanistic bearings.
    ///
    /// Gravity first, then the ground motion (Newmark average acceleration, full
    /// Newton with the bearings' consistent tangents). Writes CSV histories (building,
    /// each bearing), gravity state, peaks, convergence records, a summary, and SVG
    /// figures (hysteresis, orbits in 3-D, axial forces, displacements) to --out.
    Building(building::BuildingArgs),
    /// Incremental dynamic analysis of a building model over a record set.
    ///
    /// Every record scaled to a list of intensity levels, or traced by hunt-and-fill up
    /// to collapse (the model file's [collapse] criteria), on every core; results go to
    /// an SQLite database (re-running resumes it), then a summary, CSV tables, IDA curves
    /// and the collapse fragility. `lrb ida report | export | merge` work on databases.
    Ida(Box<ida::IdaArgs>),
    /// Plot one column of a CSV file against another as SVG (default F vs u: hysteresis).
    Plot(csv_plot::PlotArgs),
    /// Fit free parameters of a bearing to its tests (measured force histories).
    ///
    /// Bounded Levenberg-Marquardt on the force residual normalised by each test's peak
    /// force; prints each parameter with its standard error, the correlations, the
    /// RMS error per test and the parameters the tests cannot determine.
    Calibrate(calibrate::CalibrateArgs),
}

/// Progress messages on stderr, unless `--quiet`.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    quiet: bool,
}

impl Progress {
    /// A reporter that prints unless `quiet`.
    pub fn new(quiet: bool) -> Self {
        Progress { quiet }
    }

    /// Whether messages are suppressed.
    pub fn is_quiet(&self) -> bool {
        self.quiet
    }

    /// Prints one progress line on stderr (a closed stderr is not worth failing for).
    pub fn say(&self, msg: impl std::fmt::Display) {
        if !self.quiet {
            let _ = writeln!(std::io::stderr(), "{msg}");
        }
    }
}

/// Writes `text` to stdout. Any write error, a closed pipe (`lrb … | head`) or a full
/// disk included, is an error (exit 1): the output is truncated, and a script must not
/// take it for a whole one. Unlike `println!`, never panics.
pub fn print_stdout(text: &str) -> CliResult<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| format!("cannot write to standard output: {e}"))
}

/// Runs a parsed command line.
pub fn execute(cli: &Cli) -> CliResult<()> {
    let progress = Progress::new(cli.quiet);
    match &cli.command {
        Command::Thesis(a) => thesis::run(a, progress),
        Command::Run(a) => run::run(a, progress),
        Command::CheckTangent(a) => check_tangent::run(a, progress),
        Command::Bench(a) => bench::run(a, progress),
        Command::Building(a) => building::run(a, progress),
        Command::Ida(a) => ida::run(a, progress),
        Command::Plot(a) => csv_plot::run(a, progress),
        Command::Calibrate(a) => calibrate::run(a, progress),
    }
}

/// Collapses a message onto one line (parser messages may contain newlines), so every
/// error is exactly one `error: …` line.
pub fn one_line(msg: &str) -> String {
    msg.split_whitespace().collect::<Vec<_>>().join(" ")
}
