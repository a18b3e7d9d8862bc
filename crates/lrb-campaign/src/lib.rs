//! # lrb-campaign
//!
//! Incremental dynamic analysis (Vamvatsikos & Cornell 2002) of an `lrb-solver`
//! building model over a set of ground motions: the campaign behind `lrb ida`.
//!
//! * [`records`]: record sets (directories, lists, patterns; pairs for 3-D models);
//! * [`spectrum`], [`im`]: `Sa(T)` and the other intensity measures, and the scale
//!   factor that reaches a level;
//! * [`schedule`]: fixed levels or hunt-and-fill, a function of the finished runs;
//! * [`edp`]: the peak engineering demand parameters of one run;
//! * [`store`]: the SQLite database (one row per run, resumable, shards merged);
//! * [`runner`]: the campaign itself (rayon, deterministic, interruptible);
//! * [`fragility`], [`report`]: the lognormal collapse fragility by maximum likelihood
//!   with censoring, per-level statistics, the text summary and CSV tables.
//!
//! Units: kN, mm, s; accelerations in g.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod edp;
pub mod fragility;
pub mod im;
pub mod merge;
pub mod records;
pub mod report;
pub mod runner;
pub mod schedule;
pub mod shard;
pub mod spectrum;
pub mod store;
pub mod summary;

/// Why a campaign could not be set up, run, stored or reported; every message names
/// the problem (the file, the record, the option).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CampaignError {
    /// Bad input: a model, a record, an option.
    #[error("{0}")]
    Input(String),
    /// The database: unreadable, from another model or campaign, or failing.
    #[error("{0}")]
    Store(String),
    /// The solver failed where a campaign cannot go on (gravity, options).
    #[error("{0}")]
    Solver(String),
}
