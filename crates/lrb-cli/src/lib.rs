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
//! integration tests can read the same reference table as the printout.
//!
//! Units: `run` and `check-tangent` work in the parameter file's declared units (`u`, `w`
//! in its length unit, `P` in its force unit); `thesis`, `bench` and the building model
//! files of `building` and `ida` are in kN, mm, s (`docs/theory.md` §1).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bench;
pub mod bounds;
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
    about = "Mechanistic lead-rubber bearing element (Lalwani 2017): thesis runs, histories, \
             tangent checks, benchmarks, base-isolated buildings, incremental dynamic analysis",
    long_about = "Mechanistic lead-rubber bearing element (Lalwani 2017; Han & Warn 2014): thesis \
                  runs, histories, tangent checks, benchmarks, base-isolated buildings (building) \
                  and incremental dynamic analysis (ida).\n\n\
                  Units: run and check-tangent work in the parameter file's declared units \
                  (its `units`, default kN-mm-s): u and w in its length unit, P in its force \
                  unit, forces and tangents out in them. thesis and bench use the thesis's kN, \
                  mm, s; the model files of building and ida are in kN, mm, s, and so must be \
                  their bearings' parameter files. Compression and shortening are positive.\n\n\
                  Every command that reads a parameter file warns (stderr) about values outside \
                  the plausible range of real bearings, a likely unit slip (docs/reliability.md \
                  §1); --strict makes them errors."
)]
pub struct Cli {
    /// Suppress progress messages on stderr (warnings are still shown).
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// Treat the parameter files' plausibility warnings (likely unit slips) as errors.
    #[arg(long, global = true)]
    pub strict: bool,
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
    /// iterations), committing after each. Works in the parameter file's declared units:
    /// `u`, `w` in its length unit, `P` and the forces in its force unit (kN and mm for
    /// the presets and the default `units = "kN-mm-s"`).
    Run(run::RunArgs),
    /// Compare the consistent tangent with central finite differences at random states.
    ///
    /// Exit code 1 when the worst relative error exceeds --max-error. The states are
    /// drawn relative to the bearing (its rubber thickness, its cavitation strain), in
    /// the parameter file's declared units.
    CheckTangent(check_tangent::CheckTangentArgs),
    /// Time the state determination (median ns per converged trial).
    ///
    /// Protocol: constant P = 178 kN, amplitudes 25, 50, 100, 150 mm, two cycles each,
    /// 1 mm steps; one warm-up, then the timed repeats. The protocol's numbers are kN
    /// and mm: give a kN-mm-s parameter set.
    Bench(bench::BenchArgs),
    /// Time-history analysis of a base-isolated building on mechanistic bearings.
    ///
    /// Gravity first, then the ground motion (Newmark average acceleration, full
    /// Newton with the bearings' consistent tangents). Writes CSV histories (building,
    /// each bearing), gravity state, peaks, convergence records, a summary, and SVG
    /// figures (hysteresis, orbits in 3-D, axial forces, displacements) to --out. The
    /// model file is in kN, mm, s, and its bearings' parameter files must be too.
    Building(building::BuildingArgs),
    /// Incremental dynamic analysis of a building model over a record set.
    ///
    /// Every record scaled to a list of intensity levels, or traced by hunt-and-fill up
    /// to collapse (the model file's [collapse] criteria), on every core; results go to
    /// an SQLite database (re-running resumes it), then a summary, CSV tables, IDA curves
    /// and the collapse fragility. `lrb ida report | export | merge` work on databases.
    /// The model file is in kN, mm, s, and its bearings' parameter files must be too.
    Ida(Box<ida::IdaArgs>),
    /// Plot one column of a CSV file against another as SVG (default F vs u: hysteresis).
    Plot(csv_plot::PlotArgs),
    /// Fit free parameters of a bearing to its tests (measured force histories).
    ///
    /// Bounded Levenberg-Marquardt on the force residual normalised by each test's peak
    /// force; prints each parameter with its standard error, the correlations, the
    /// RMS error per test and the parameters the tests cannot determine.
    Calibrate(calibrate::CalibrateArgs),
    /// Lower- and upper-bound parameter files from property-modification factors.
    ///
    /// Each `--lambda PATH=MIN:MAX` multiplies one numeric field by its factor (ASCE 7
    /// property-modification bounds, e.g. `rubber.shear_modulus` for Kd and
    /// `lead.yield_displacement` for Qd); both sets are validated.
    Bounds(bounds::BoundsArgs),
}

/// How a command reports: progress messages on stderr unless `--quiet`, warnings always,
/// and whether warnings about the parameters are errors (`--strict`).
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    quiet: bool,
    strict: bool,
}

impl Progress {
    /// A reporter that prints unless `quiet` (not strict).
    pub fn new(quiet: bool) -> Self {
        Progress {
            quiet,
            strict: false,
        }
    }

    /// The same reporter, with parameter warnings as errors when `strict`.
    pub fn with_strict(self, strict: bool) -> Self {
        Progress { strict, ..self }
    }

    /// Whether messages are suppressed.
    pub fn is_quiet(&self) -> bool {
        self.quiet
    }

    /// Whether parameter warnings are errors (`--strict`).
    pub fn is_strict(&self) -> bool {
        self.strict
    }

    /// Prints one warning line on stderr, `warning: …`, even when quiet.
    pub fn warn(&self, msg: impl std::fmt::Display) {
        let _ = writeln!(std::io::stderr(), "warning: {msg}");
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
    let progress = Progress::new(cli.quiet).with_strict(cli.strict);
    match &cli.command {
        Command::Thesis(a) => thesis::run(a, progress),
        Command::Run(a) => run::run(a, progress),
        Command::CheckTangent(a) => check_tangent::run(a, progress),
        Command::Bench(a) => bench::run(a, progress),
        Command::Building(a) => building::run(a, progress),
        Command::Ida(a) => ida::run(a, progress),
        Command::Plot(a) => csv_plot::run(a, progress),
        Command::Calibrate(a) => calibrate::run(a, progress),
        Command::Bounds(a) => bounds::run(a, progress),
    }
}

/// Collapses a message onto one line (every run of white space, line breaks included, one
/// space).
pub fn one_line(msg: &str) -> String {
    msg.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// An error as printed: `error: ` and the message's first line, its further lines (a
/// parser's excerpt with its `^^^` marker) indented by two spaces, blank lines dropped;
/// so there is exactly one `error:` line, and an excerpt stays readable.
pub fn error_text(msg: &str) -> String {
    let mut lines = msg
        .lines()
        .map(str::trim_end)
        .filter(|l| !l.trim().is_empty());
    let mut out = format!("error: {}", lines.next().unwrap_or("").trim_start());
    for l in lines {
        out.push_str("\n  ");
        out.push_str(l);
    }
    out
}
