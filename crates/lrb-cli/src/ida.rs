//! `lrb ida`: incremental dynamic analysis of a building model over a record set
//! (crate `lrb-campaign`), resumable from its SQLite database, split into shards for
//! batch jobs; `lrb ida report | export | merge` work on the databases.

use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Args, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use lrb_campaign::im::PeriodSource;
use lrb_campaign::merge::merge;
use lrb_campaign::report::{
    NoConvergence, Policy, collapse_csv, fragility, fragility_csv, level_stats, record_outcomes,
    runs_csv, stat_levels, stats_csv,
};
use lrb_campaign::runner::{Campaign, Event, ImChoice, Setup, execute};
use lrb_campaign::schedule::{HuntFill, Schedule};
use lrb_campaign::shard::Shard;
use lrb_campaign::store::{Meta, RunRow, Settings, Status, Store};
use lrb_campaign::summary::summary_text;

use crate::{CliResult, Progress, print_stdout};

/// Intensity measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ImArg {
    /// 5 %-damped pseudo-spectral acceleration Sa(T) in g (geometric mean of a pair).
    Sa,
    /// The scale factor on the recorded accelerations.
    Scale,
    /// The scale factor on the FEMA P695-normalized record.
    P695,
}

/// How a record whose first failure met no criterion (no convergence, truncated) enters
/// the fragility fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum NoConvergenceArg {
    /// Right-censored at its highest survived level below the failure.
    #[default]
    Censor,
    /// Left out of the fit.
    Exclude,
    /// Counted as collapsed at the failed level.
    Collapse,
}

impl From<NoConvergenceArg> for NoConvergence {
    fn from(a: NoConvergenceArg) -> Self {
        match a {
            NoConvergenceArg::Censor => NoConvergence::Censor,
            NoConvergenceArg::Exclude => NoConvergence::Exclude,
            NoConvergenceArg::Collapse => NoConvergence::Collapse,
        }
    }
}

/// How the fit counts records whose first failure met no criterion.
#[derive(Debug, Clone, Copy, Args)]
pub struct PolicyArgs {
    /// How a record whose first failure did not converge enters the fragility fit.
    #[arg(long, value_enum, default_value = "censor")]
    pub no_convergence: NoConvergenceArg,
    /// How a record whose first failure was truncated (a bearing left the model's range,
    /// far past its shear rupture: `docs/ida.md`) enters the fragility fit.
    #[arg(long, value_enum, default_value = "collapse")]
    pub truncated: NoConvergenceArg,
}

impl From<PolicyArgs> for Policy {
    fn from(a: PolicyArgs) -> Self {
        Policy {
            no_convergence: a.no_convergence.into(),
            truncated: a.truncated.into(),
        }
    }
}

/// Arguments of `lrb ida`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct IdaArgs {
    /// Work on campaign databases instead of running one.
    #[command(subcommand)]
    pub command: Option<IdaCommand>,
    /// The campaign to run.
    #[command(flatten)]
    pub run: IdaRunArgs,
}

/// `lrb ida report | export | merge`.
#[derive(Debug, Subcommand)]
pub enum IdaCommand {
    /// Write the summary, CSV tables and figures of a database (e.g. a merged one).
    Report(ReportArgs),
    /// Write every run of a database as CSV (to stdout, or --out).
    Export(ExportArgs),
    /// Combine the databases of the shards of one campaign, checked for missing and
    /// duplicated runs.
    Merge(MergeArgs),
}

/// Arguments of a campaign run.
#[derive(Debug, Args)]
pub struct IdaRunArgs {
    /// Model file (the `lrb building` TOML, in kN, mm, s; its [collapse] table gives the
    /// criteria). Required to run a campaign.
    #[arg(long, value_name = "FILE.toml", required = true)]
    pub model: Option<PathBuf>,
    /// Record set: names (`FF01`: a pair for a 3-D model), patterns (`FF1?`, `*`),
    /// directories or record files; comma-separated or repeated. Required to run a
    /// campaign.
    #[arg(long, value_name = "SET", value_delimiter = ',', num_args = 1.., required = true)]
    pub records: Vec<String>,
    /// Directory record names and patterns resolve against. Default: $LRB_GROUND_MOTIONS if set,
    /// else <exe>/../share/lead-rubber/ground-motions (an installed PREFIX/bin/lrb), else
    /// tests/data/ground-motions of the checkout lrb was built from, if it still exists.
    #[arg(long, value_name = "DIR")]
    pub records_dir: Option<PathBuf>,
    /// Output directory: database (unless --db), summary, CSV tables, figures. Required
    /// to run a campaign.
    #[arg(long, value_name = "DIR", required = true)]
    pub out: Option<PathBuf>,
    /// Database (default OUT/ida.sqlite, or OUT/ida-shard-K-of-N.sqlite with --shard).
    #[arg(long, value_name = "FILE")]
    pub db: Option<PathBuf>,
    /// Intensity measure.
    #[arg(long, value_enum, default_value = "sa")]
    pub im: ImArg,
    /// Period of Sa(T) (s); default the model's isolated period from the post-yield
    /// stiffness, 2*pi*sqrt(M/sum Kd).
    #[arg(
        long,
        allow_negative_numbers = true,
        value_name = "SECONDS",
        conflicts_with = "design_displacement"
    )]
    pub period: Option<f64>,
    /// Use the effective isolated period at this design displacement (mm: the model
    /// file's length unit) for Sa(T).
    #[arg(long, allow_negative_numbers = true, value_name = "MM")]
    pub design_displacement: Option<f64>,
    /// Fixed intensity levels (comma-separated, increasing); without it, hunt-and-fill.
    #[arg(long, allow_negative_numbers = true, value_name = "L1,L2,...", value_delimiter = ',', num_args = 1..)]
    pub levels: Vec<f64>,
    /// Hunt-and-fill: runs per record at most.
    #[arg(long, allow_negative_numbers = true, default_value_t = 12)]
    pub budget: usize,
    /// Hunt-and-fill: first level.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub hunt_start: f64,
    /// Hunt-and-fill: first step.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub hunt_step: f64,
    /// Hunt-and-fill: growth of each further step.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.05)]
    pub hunt_increment: f64,
    /// Hunt-and-fill: bisection and gap-filling resolution (level units).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.05)]
    pub resolution: f64,
    /// Hunt-and-fill: no level above this.
    #[arg(long, allow_negative_numbers = true, value_name = "LEVEL")]
    pub max_level: Option<f64>,
    /// Analyse only the first seconds of each record.
    #[arg(long, allow_negative_numbers = true, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Time step (s); default the model file's, else the record's.
    #[arg(long, allow_negative_numbers = true, value_name = "SECONDS")]
    pub dt: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long, allow_negative_numbers = true, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub jobs: Option<u32>,
    /// Run only part k of N of the records (batch job arrays; merge the databases).
    #[arg(long, value_name = "k/N")]
    pub shard: Option<Shard>,
    /// Accept a database made from an earlier version of the model file: its runs are
    /// discarded.
    #[arg(long)]
    pub force_model_change: bool,
    /// How records whose first failure met no criterion enter the fragility fit.
    #[command(flatten)]
    pub policy: PolicyArgs,
    /// Skip the SVG figures.
    #[arg(long)]
    pub no_plots: bool,
}

/// Arguments of `lrb ida report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The database.
    #[arg(long, value_name = "FILE")]
    pub db: PathBuf,
    /// Output directory.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// How records whose first failure met no criterion enter the fragility fit.
    #[command(flatten)]
    pub policy: PolicyArgs,
    /// Skip the SVG figures.
    #[arg(long)]
    pub no_plots: bool,
}

/// Arguments of `lrb ida export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The database.
    #[arg(long, value_name = "FILE")]
    pub db: PathBuf,
    /// CSV file (default: standard output).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
}

/// Arguments of `lrb ida merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The merged database (must not exist).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Merge even if some records' schedules are not finished.
    #[arg(long)]
    pub allow_incomplete: bool,
    /// The shard databases.
    #[arg(required = true, value_name = "SHARD.sqlite")]
    pub inputs: Vec<PathBuf>,
}

/// Runs `lrb ida …`.
pub fn run(args: &IdaArgs, progress: Progress) -> CliResult<()> {
    match &args.command {
        Some(IdaCommand::Report(a)) => report_command(a, progress),
        Some(IdaCommand::Export(a)) => export_command(a),
        Some(IdaCommand::Merge(a)) => merge_command(a, progress),
        None => run_campaign(&args.run, progress),
    }
}

fn required<'a, T>(v: &'a Option<T>, flag: &str) -> CliResult<&'a T> {
    v.as_ref()
        .ok_or_else(|| format!("lrb ida: {flag} is required (see lrb ida --help)"))
}

/// The campaign as the arguments describe it.
fn setup(a: &IdaRunArgs) -> CliResult<Setup> {
    if a.records.is_empty() {
        return Err("lrb ida: --records is required (see lrb ida --help)".into());
    }
    let source = match (a.period, a.design_displacement) {
        (Some(t), _) => PeriodSource::Given(t),
        (None, Some(d)) => PeriodSource::Effective { displacement: d },
        (None, None) => PeriodSource::PostYield,
    };
    if a.im != ImArg::Sa && (a.period.is_some() || a.design_displacement.is_some()) {
        return Err("--period and --design-displacement apply to --im sa only".into());
    }
    let schedule = if a.levels.is_empty() {
        Schedule::HuntFill(HuntFill {
            start: a.hunt_start,
            step: a.hunt_step,
            increment: a.hunt_increment,
            resolution: a.resolution,
            budget: a.budget,
            max: a.max_level,
        })
    } else {
        Schedule::Levels {
            levels: a.levels.clone(),
        }
    };
    Ok(Setup {
        model: required(&a.model, "--model")?.clone(),
        records: a.records.clone(),
        records_dir: a.records_dir.clone(),
        im: match a.im {
            ImArg::Sa => ImChoice::Sa(source),
            ImArg::Scale => ImChoice::Scale,
            ImArg::P695 => ImChoice::P695,
        },
        schedule,
        settings: Settings {
            duration: a.duration,
            dt: a.dt,
        },
        shard: a.shard,
    })
}

/// The stop flag set by Ctrl-C (the handler is installed once per process).
fn stop_flag() -> CliResult<&'static AtomicBool> {
    static STOP: AtomicBool = AtomicBool::new(false);
    static HANDLER: OnceLock<Result<(), String>> = OnceLock::new();
    HANDLER
        .get_or_init(|| {
            ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst))
                .map_err(|e| format!("cannot install the Ctrl-C handler: {e}"))
        })
        .clone()?;
    Ok(&STOP)
}

fn default_db(out: &Path, shard: Option<Shard>) -> PathBuf {
    out.join(match shard {
        None => "ida.sqlite".to_string(),
        Some(s) => format!("ida-shard-{}-of-{}.sqlite", s.index, s.count),
    })
}

fn run_campaign(a: &IdaRunArgs, progress: Progress) -> CliResult<()> {
    let setup = setup(a)?;
    let out = required(&a.out, "--out")?;
    crate::params_source::check_model_params(&setup.model, progress)?;
    let campaign = Campaign::prepare(&setup).map_err(|e| e.to_string())?;
    describe(&campaign, progress);
    campaign.preflight().map_err(|e| e.to_string())?;
    let db = a.db.clone().unwrap_or_else(|| default_db(out, a.shard));
    let (mut store, opened) = Store::open_for_run(&db, &campaign.meta, a.force_model_change)
        .map_err(|e| e.to_string())?;
    if opened.discarded > 0 {
        progress.say(format!(
            "ida: the model changed: discarded {} runs of the earlier model from `{}`",
            opened.discarded,
            db.display()
        ));
    }
    let stop = stop_flag()?;
    let jobs = a.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    let mut display = Display::new(progress, jobs);
    let started = std::time::Instant::now();
    let done = execute(&campaign, &mut store, jobs, stop, &mut |e| display.event(e))
        .map_err(|e| e.to_string())?;
    display.finish();
    let elapsed = started.elapsed().as_secs_f64();
    if done.interrupted {
        return Err(format!(
            "interrupted: {} runs made now, {} stored in all in `{}`; run the same command \
             again to do the rest",
            done.ran,
            done.ran + done.skipped,
            db.display()
        ));
    }
    progress.say(format!(
        "ida: {} runs made in {elapsed:.1} s on {jobs} thread(s), {} found done; database `{}`",
        done.ran,
        done.skipped,
        db.display()
    ));
    write_report(&store, out, a.policy.into(), !a.no_plots, progress)
}

/// Prints what the campaign is (the intensity measure and how its period was found).
fn describe(c: &Campaign, progress: Progress) {
    let m = &c.meta;
    progress.say(format!(
        "ida: model {} ({}-D), {} records{}, {} criteria",
        m.model_name,
        m.dimension,
        c.records.len(),
        m.shard.map_or(String::new(), |s| format!(
            " in shard {s} of {}",
            m.records.len()
        )),
        c.criteria().len()
    ));
    progress.say(format!("ida: intensity measure: {}", m.im.definition()));
    if c.criteria().is_empty() {
        progress.say(
            "ida: warning: the model has no [collapse] table; runs end as survived or no \
             convergence only",
        );
    }
}

/// The progress bar on a terminal, one line per run otherwise (batch logs).
struct Display {
    progress: Progress,
    bar: Option<ProgressBar>,
    counts: [usize; 4],
    n: usize,
    total: usize,
}

impl Display {
    fn new(progress: Progress, jobs: usize) -> Self {
        let bar = (!progress.is_quiet() && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::new(0);
            let style = ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} runs, ETA {eta} {msg}",
            )
            .map(|s| s.progress_chars("=> "));
            if let Ok(s) = style {
                b.set_style(s);
            }
            b.set_message(format!("({jobs} threads)"));
            b
        });
        Display {
            progress,
            bar,
            counts: [0; 4],
            n: 0,
            total: 0,
        }
    }

    fn event(&mut self, e: Event<'_>) {
        match e {
            Event::Start { done, todo } => {
                self.total = todo;
                self.progress.say(format!(
                    "ida: {done} runs already in the database, at most {todo} to run"
                ));
                if let Some(b) = &self.bar {
                    b.set_length(todo as u64);
                }
            }
            Event::Run(r) => self.run(r),
            Event::RecordDone { unused, .. } => {
                self.total -= unused.min(self.total - self.n);
                if let Some(b) = &self.bar {
                    b.set_length(self.total as u64);
                }
            }
        }
    }

    fn run(&mut self, r: &RunRow) {
        self.n += 1;
        self.counts[match r.status {
            Status::Survived => 0,
            Status::Collapsed => 1,
            Status::NoConvergence => 2,
            Status::Truncated => 3,
        }] += 1;
        let [s, c, nc, t] = self.counts;
        let msg = format!("survived {s}, collapsed {c}, no convergence {nc}, truncated {t}");
        match &self.bar {
            Some(b) => {
                b.set_message(msg);
                b.inc(1);
            }
            None => self.progress.say(format!(
                "ida: run {}/{}: {} at {}: {}{} ({:.1} s); {msg}",
                self.n,
                self.total,
                r.record,
                r.im,
                r.status.as_str(),
                r.ended_by
                    .as_ref()
                    .map_or(String::new(), |b| format!(" ({b})")),
                r.wall_time
            )),
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("cannot write `{}`: {e}", path.display())
}

/// Writes the summary, CSV tables and figures of `store` into `out`, and prints the
/// summary.
fn write_report(
    store: &Store,
    out: &Path,
    policy: Policy,
    plots: bool,
    progress: Progress,
) -> CliResult<()> {
    let meta = store.meta().map_err(|e| e.to_string())?;
    let rows = store.runs().map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out).map_err(io_err(out))?;
    let mut files = tables(&meta, &rows, policy);
    if plots {
        files.extend(crate::ida_plot::figures(&meta, &rows, policy)?);
    }
    for (name, text) in &files {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(io_err(&p))?;
    }
    progress.say(format!(
        "ida: wrote {} to `{}`",
        files
            .iter()
            .map(|(n, _)| n.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        out.display()
    ));
    print_stdout(&files[0].1)
}

/// The text outputs `(file name, content)`, the summary first.
fn tables(meta: &Meta, rows: &[RunRow], policy: Policy) -> Vec<(String, String)> {
    let outcomes = record_outcomes(rows, policy);
    let stats = level_stats(rows, &stat_levels(meta, rows));
    let mut files = vec![
        ("summary.txt".to_string(), summary_text(meta, rows, policy)),
        ("runs.csv".to_string(), runs_csv(rows)),
        ("collapse.csv".to_string(), collapse_csv(&outcomes)),
        ("stats.csv".to_string(), stats_csv(&stats)),
    ];
    let fit = fragility(&outcomes);
    let top = rows
        .iter()
        .map(|r| r.im)
        .fold(fit.as_ref().map_or(0.0, |f| 2.0 * f.median), f64::max);
    files.push(("fragility.csv".to_string(), fragility_csv(&fit, top)));
    files
}

fn report_command(a: &ReportArgs, progress: Progress) -> CliResult<()> {
    let store = Store::open(&a.db).map_err(|e| e.to_string())?;
    write_report(&store, &a.out, a.policy.into(), !a.no_plots, progress)
}

fn export_command(a: &ExportArgs) -> CliResult<()> {
    let store = Store::open(&a.db).map_err(|e| e.to_string())?;
    let csv = runs_csv(&store.runs().map_err(|e| e.to_string())?);
    match &a.out {
        Some(p) => std::fs::write(p, csv).map_err(io_err(p)),
        None => print_stdout(&csv),
    }
}

fn merge_command(a: &MergeArgs, progress: Progress) -> CliResult<()> {
    let m = merge(&a.inputs, &a.out, a.allow_incomplete).map_err(|e| e.to_string())?;
    progress.say(format!(
        "ida merge: {} shards, {} records, {} runs into `{}`",
        m.shards,
        m.records,
        m.runs,
        a.out.display()
    ));
    Ok(())
}
