//! Running a campaign: every run of the schedule not yet in the store, on a rayon pool,
//! written to the store as it finishes.
//!
//! Determinism: each run builds its own model from the parsed model file and is a
//! deterministic function of (model, record, scale, settings); a hunt-and-fill record
//! runs its schedule in sequence on one worker, the next level a function of its
//! finished runs. So the rows do not depend on the number of threads, the order runs
//! finish in, interruptions or shards — only the timing columns do.
//!
//! Work order: the longest pieces of work first (record length × runs left), so the
//! last runs of a campaign are short ones. A stop request (Ctrl-C) ends the runs in
//! progress at their next step and discards them; every finished run is already stored.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;

use lrb_solver::{
    Control, Criterion, LimitMonitor, Model, ModelSpec, Outcome, RunEnd, RunOptions, run, run_until,
};
use sha2::{Digest, Sha256};

use crate::CampaignError;
use crate::edp::Peaks;
use crate::im::{IntensityMeasure, PeriodSource, period};
use crate::records::{Record, load_set};
use crate::schedule::{Done, Schedule, same_level};
use crate::shard::{Shard, assign};
use crate::store::{LimitHit, Meta, RecordMeta, RunRow, SCHEMA, Settings, Status, Store};

/// Program version stored with every run.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Which intensity measure to use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ImChoice {
    /// `Sa(T)`, the period from this source.
    Sa(PeriodSource),
    /// Plain scale factor.
    Scale,
    /// Factor on the FEMA P695-normalized record.
    P695,
}

/// What a campaign is made of, as the user gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// The model file.
    pub model: PathBuf,
    /// Record set items (see [`crate::records`]).
    pub records: Vec<String>,
    /// Directory record names resolve against.
    pub records_dir: Option<PathBuf>,
    /// Intensity measure.
    pub im: ImChoice,
    /// Levels.
    pub schedule: Schedule,
    /// Duration and step.
    pub settings: Settings,
    /// This job's part, if split.
    pub shard: Option<Shard>,
}

/// A prepared campaign: the model parsed, the records read and measured, the identity
/// for the store.
#[derive(Debug)]
pub struct Campaign {
    /// Identity (what the store keeps).
    pub meta: Meta,
    /// This shard's records and the measure of each at scale 1.
    pub records: Vec<(Record, f64)>,
    spec: ModelSpec,
    dir: PathBuf,
    criteria: Vec<Criterion>,
    continue_after: bool,
}

fn sha256_hex(parts: &[&[u8]]) -> String {
    let mut h = Sha256::new();
    for p in parts {
        h.update(p);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 over the parameter files the model names, each as its name then its bytes.
fn params_hash(spec: &ModelSpec, dir: &Path) -> Result<String, CampaignError> {
    let mut parts: Vec<Vec<u8>> = Vec::new();
    for p in spec.bearings.iter().filter_map(|b| b.params.as_ref()) {
        let bytes = std::fs::read(dir.join(p))
            .map_err(|e| CampaignError::Input(format!("cannot read parameter file `{p}`: {e}")))?;
        parts.push(p.as_bytes().to_vec());
        parts.push(bytes);
    }
    let refs: Vec<&[u8]> = parts.iter().map(Vec::as_slice).collect();
    Ok(sha256_hex(&refs))
}

impl Campaign {
    /// Reads the model and the records, resolves the intensity measure, measures every
    /// record and keeps this shard's.
    pub fn prepare(setup: &Setup) -> Result<Self, CampaignError> {
        setup.schedule.check().map_err(CampaignError::Input)?;
        let path = &setup.model;
        let bytes = std::fs::read(path).map_err(|e| {
            CampaignError::Input(format!("cannot read model file `{}`: {e}", path.display()))
        })?;
        let model = Model::from_file(path).map_err(|e| CampaignError::Input(e.to_string()))?;
        let text = String::from_utf8_lossy(&bytes);
        let spec =
            ModelSpec::from_toml_str(&text).map_err(|e| CampaignError::Input(e.to_string()))?;
        let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let im = match setup.im {
            ImChoice::Sa(source) => {
                let (period, source) = period(&model, source)?;
                IntensityMeasure::Sa { period, source }
            }
            ImChoice::Scale => IntensityMeasure::Scale,
            ImChoice::P695 => IntensityMeasure::P695,
        };
        let all = load_set(
            &setup.records,
            setup.records_dir.as_deref(),
            model.dimension,
        )?;
        let metas: Vec<RecordMeta> = all
            .iter()
            .map(|r| RecordMeta {
                id: r.id.clone(),
                components: r.component_names(),
                steps: r.steps(),
            })
            .collect();
        let mine = shard_filter(&metas, setup.shard);
        let mut records = Vec::new();
        for (r, keep) in all.into_iter().zip(mine) {
            if keep {
                let unit = im.unit_value(&r)?;
                records.push((r, unit));
            }
        }
        let meta = Meta {
            schema: SCHEMA,
            program_version: VERSION.into(),
            model_path: path.display().to_string(),
            model_name: model.name.clone(),
            model_sha256: sha256_hex(&[&bytes]),
            params_sha256: params_hash(&spec, &dir)?,
            dimension: model.dimension,
            im,
            settings: setup.settings,
            schedule: setup.schedule.clone(),
            criteria: model
                .collapse
                .criteria()
                .iter()
                .map(|c| c.describe())
                .collect(),
            records: metas,
            shard: setup.shard,
        };
        Ok(Campaign {
            meta,
            records,
            criteria: model.collapse.criteria(),
            continue_after: model.collapse.continue_after_collapse,
            spec,
            dir,
        })
    }

    /// Checks the settings and the gravity analysis once (they do not depend on the
    /// record or the level), so a broken model fails before the campaign starts.
    pub fn preflight(&self) -> Result<(), CampaignError> {
        let Some((rec, _)) = self.records.first() else {
            return Ok(());
        };
        let mut model = self.model()?;
        let opts = RunOptions {
            gravity_only: true,
            ..self.options(1.0)
        };
        run(&mut model, &rec.components, &opts, &mut |_, _| {})
            .map(|_| ())
            .map_err(|e| CampaignError::Solver(format!("the model cannot be analysed: {e}")))
    }

    fn model(&self) -> Result<Model, CampaignError> {
        Model::build(&self.spec, &self.dir).map_err(|e| CampaignError::Input(e.to_string()))
    }

    fn options(&self, scale: f64) -> RunOptions {
        RunOptions {
            scale,
            duration: self.meta.settings.duration,
            dt: self.meta.settings.dt,
            ..Default::default()
        }
    }

    /// The criteria checked on every run.
    pub fn criteria(&self) -> &[Criterion] {
        &self.criteria
    }
}

/// Which records of `metas` belong to `shard` (all without one).
pub fn shard_filter(metas: &[RecordMeta], shard: Option<Shard>) -> Vec<bool> {
    match shard {
        None => vec![true; metas.len()],
        Some(s) => {
            let keyed: Vec<(String, usize)> =
                metas.iter().map(|m| (m.id.clone(), m.steps)).collect();
            assign(&keyed, s.count)
                .into_iter()
                .map(|k| k == s.index)
                .collect()
        }
    }
}

/// A piece of work for one worker.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Chain {
    /// One fixed level of a record.
    One { rec: usize, level: f64, seq: u32 },
    /// A record's whole adaptive schedule.
    Trace { rec: usize },
}

/// What happens during [`execute`], for progress displays.
#[derive(Debug)]
pub enum Event<'a> {
    /// Before the first run: runs already stored and the most runs still to do.
    Start {
        /// Runs of this campaign found in the store.
        done: usize,
        /// Upper bound of the runs left (hunt-and-fill records may finish early).
        todo: usize,
    },
    /// A run finished and was stored.
    Run(&'a RunRow),
    /// A hunt-and-fill record finished with `unused` runs of its budget left.
    RecordDone {
        /// Record id.
        record: &'a str,
        /// Budget left over.
        unused: usize,
    },
}

/// How [`execute`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Execution {
    /// Runs made (and stored) now.
    pub ran: usize,
    /// Runs found already stored.
    pub skipped: usize,
    /// Whether a stop request ended it early.
    pub interrupted: bool,
}

enum Msg {
    Run(Box<RunRow>),
    RecordDone(usize, usize),
    Failed(CampaignError),
}

/// The finished runs of each record of the campaign found in `existing`.
fn done_by_record(c: &Campaign, existing: &[RunRow]) -> Vec<Vec<Done>> {
    c.records
        .iter()
        .map(|(r, _)| {
            existing
                .iter()
                .filter(|row| row.record == r.id)
                .map(|row| Done {
                    level: row.im,
                    survived: row.status == Status::Survived,
                })
                .collect()
        })
        .collect()
}

/// The work left, longest first.
fn chains(c: &Campaign, done: &[Vec<Done>]) -> Vec<Chain> {
    let mut out: Vec<(usize, Chain)> = Vec::new();
    for (rec, (r, _)) in c.records.iter().enumerate() {
        let d = &done[rec];
        match &c.meta.schedule {
            Schedule::Levels { levels } => {
                for (seq, &level) in levels.iter().enumerate() {
                    if !d.iter().any(|x| same_level(x.level, level)) {
                        let seq = seq as u32;
                        out.push((r.steps(), Chain::One { rec, level, seq }));
                    }
                }
            }
            s @ Schedule::HuntFill(h) => {
                if s.next(d).is_some() {
                    let left = h.budget.saturating_sub(d.len());
                    out.push((r.steps() * left, Chain::Trace { rec }));
                }
            }
        }
    }
    // Stable: equal costs keep record and level order.
    out.sort_by_key(|(cost, _)| std::cmp::Reverse(*cost));
    out.into_iter().map(|(_, c)| c).collect()
}

/// Runs everything of `c` not in `store` on `jobs` threads, storing each run as it
/// finishes; `stop` (set by a signal handler) ends it early, keeping the finished runs.
pub fn execute(
    c: &Campaign,
    store: &mut Store,
    jobs: usize,
    stop: &AtomicBool,
    on_event: &mut dyn FnMut(Event<'_>),
) -> Result<Execution, CampaignError> {
    let existing = store.runs()?;
    let done = done_by_record(c, &existing);
    let skipped: usize = done.iter().map(Vec::len).sum();
    let work = chains(c, &done);
    let todo = work
        .iter()
        .map(|ch| match ch {
            Chain::One { .. } => 1,
            Chain::Trace { rec } => c.meta.schedule.max_runs().saturating_sub(done[*rec].len()),
        })
        .sum();
    on_event(Event::Start {
        done: skipped,
        todo,
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| CampaignError::Input(format!("cannot start {jobs} worker threads: {e}")))?;
    let (tx, rx) = mpsc::channel::<Msg>();
    let (mut ran, mut failure) = (0, None);
    std::thread::scope(|s| {
        let (work, done) = (&work, &done);
        s.spawn(move || {
            pool.scope_fifo(|sc| {
                for ch in work {
                    let tx = tx.clone();
                    sc.spawn_fifo(move |_| work_on(c, *ch, done, stop, &tx));
                }
            })
        });
        (ran, failure) = receive(rx, c, store, stop, on_event);
    });
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(Execution {
        ran,
        skipped,
        interrupted: stop.load(Ordering::SeqCst),
    })
}

/// The writer: stores each finished run as it arrives and reports it; the first failure
/// (of the store or of a run) stops the campaign. Returns the runs stored and that
/// failure.
fn receive(
    rx: mpsc::Receiver<Msg>,
    c: &Campaign,
    store: &mut Store,
    stop: &AtomicBool,
    on_event: &mut dyn FnMut(Event<'_>),
) -> (usize, Option<CampaignError>) {
    let mut ran = 0;
    let mut failure = None;
    for msg in rx {
        let failed = match msg {
            Msg::Run(row) => match store.insert(&row) {
                Ok(()) => {
                    ran += 1;
                    on_event(Event::Run(&row));
                    None
                }
                Err(e) => Some(e),
            },
            Msg::RecordDone(rec, unused) => {
                on_event(Event::RecordDone {
                    record: &c.records[rec].0.id,
                    unused,
                });
                None
            }
            Msg::Failed(e) => Some(e),
        };
        if let Some(e) = failed {
            stop.store(true, Ordering::SeqCst);
            failure.get_or_insert(e);
        }
    }
    (ran, failure)
}

/// One piece of work; results and failures go to `tx` (a closed channel only means the
/// campaign is over).
fn work_on(c: &Campaign, ch: Chain, done: &[Vec<Done>], stop: &AtomicBool, tx: &mpsc::Sender<Msg>) {
    if stop.load(Ordering::SeqCst) {
        return;
    }
    match ch {
        Chain::One { rec, level, seq } => match run_one(c, rec, level, seq, stop) {
            Ok(Some(row)) => drop(tx.send(Msg::Run(Box::new(row)))),
            Ok(None) => {}
            Err(e) => drop(tx.send(Msg::Failed(e))),
        },
        Chain::Trace { rec } => {
            let mut d = done[rec].clone();
            while let Some(level) = c.meta.schedule.next(&d) {
                if stop.load(Ordering::SeqCst) {
                    return;
                }
                match run_one(c, rec, level, d.len() as u32, stop) {
                    Ok(Some(row)) => {
                        d.push(Done {
                            level,
                            survived: row.status == Status::Survived,
                        });
                        drop(tx.send(Msg::Run(Box::new(row))));
                    }
                    Ok(None) => return,
                    Err(e) => return drop(tx.send(Msg::Failed(e))),
                }
            }
            let unused = c.meta.schedule.max_runs().saturating_sub(d.len());
            drop(tx.send(Msg::RecordDone(rec, unused)));
        }
    }
}

/// Runs record `rec` at `level`; `None` if stopped by a stop request.
fn run_one(
    c: &Campaign,
    rec: usize,
    level: f64,
    seq: u32,
    stop: &AtomicBool,
) -> Result<Option<RunRow>, CampaignError> {
    let (record, unit) = &c.records[rec];
    let scale = level / unit;
    let mut model = c.model()?;
    let mut monitor = LimitMonitor::new(c.criteria.clone());
    let mut interrupted = false;
    let out = run_until(
        &mut model,
        &record.components,
        &c.options(scale),
        &mut |_, _| {},
        &mut |r| {
            if stop.load(Ordering::Relaxed) {
                interrupted = true;
                return Control::Stop;
            }
            if monitor.update(r) && !c.continue_after {
                Control::Stop
            } else {
                Control::Continue
            }
        },
    )
    .map_err(|e| CampaignError::Solver(format!("record {} at {level}: {e}", record.id)))?;
    if interrupted {
        return Ok(None);
    }
    Ok(Some(row_of(c, record, (seq, level, scale), &out, &monitor)))
}

/// The stored row of a finished run.
fn row_of(
    c: &Campaign,
    record: &Record,
    (seq, im, scale): (u32, f64, f64),
    out: &Outcome,
    monitor: &LimitMonitor,
) -> RunRow {
    let r = &out.results;
    let (failure, left_the_range) = match &out.end {
        RunEnd::Failed(e) => (
            Some(e.to_string()),
            e.bearing_failure().is_some_and(|b| b.out_of_range),
        ),
        _ => (None, false),
    };
    let (status, ended_by) = match (monitor.first(), &failure) {
        (Some(e), _) => (Status::Collapsed, Some(e.criterion.id().to_string())),
        (None, Some(_)) if left_the_range => (Status::Truncated, None),
        (None, Some(_)) => (Status::NoConvergence, None),
        (None, None) => (Status::Survived, None),
    };
    RunRow {
        record: record.id.clone(),
        components: record.component_names(),
        seq,
        im,
        scale,
        status,
        ended_by,
        end_time: r.time.last().copied().unwrap_or(0.0),
        message: failure,
        peaks: Peaks::of(r),
        steps: r.steps.len() as u64,
        iterations: r.steps.iter().map(|s| u64::from(s.iterations)).sum(),
        cut_steps: r.steps.iter().filter(|s| s.cuts > 0).count() as u64,
        state_determinations: r.timing.state_determinations,
        state_determination_time: r.timing.state_determination_time,
        wall_time: r.timing.wall,
        model_sha256: c.meta.model_sha256.clone(),
        program_version: VERSION.into(),
        limits: monitor
            .exceedances()
            .map(|e| LimitHit {
                criterion: e.criterion.id().into(),
                time: e.time,
                value: e.value,
                location: e.location.clone(),
            })
            .collect(),
    }
}
