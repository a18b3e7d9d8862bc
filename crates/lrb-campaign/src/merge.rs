//! `lrb ida merge`: the databases of the shards of one campaign combined into one,
//! checked: the same campaign (model and parameter hashes, intensity measure, settings,
//! schedule, record set), every shard `1..N` exactly once, every run in the shard its
//! record belongs to, no run twice, and every record's schedule finished.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::CampaignError;
use crate::runner::shard_filter;
use crate::schedule::Done;
use crate::store::{Meta, RunRow, Status, Store};

/// What a merge combined.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Merged {
    /// Shards merged.
    pub shards: usize,
    /// Records.
    pub records: usize,
    /// Runs.
    pub runs: usize,
}

fn err(msg: String) -> CampaignError {
    CampaignError::Store(msg)
}

/// Checks that `m` is the same campaign as `first` (shard aside).
fn same(first: &Meta, m: &Meta, a: &Path, b: &Path) -> Result<(), CampaignError> {
    let fields: [(&str, bool); 7] = [
        ("model file hash", first.model_sha256 == m.model_sha256),
        (
            "parameter files hash",
            first.params_sha256 == m.params_sha256,
        ),
        ("intensity measure", first.im == m.im),
        ("settings", first.settings == m.settings),
        ("schedule", first.schedule == m.schedule),
        ("record set", first.records == m.records),
        ("dimension", first.dimension == m.dimension),
    ];
    match fields.iter().find(|(_, ok)| !ok) {
        Some((what, _)) => Err(err(format!(
            "`{}` and `{}` are not shards of one campaign: their {what} differs",
            a.display(),
            b.display()
        ))),
        None => Ok(()),
    }
}

/// Every shard's meta, checked: the same campaign, shards `1..N` each exactly once.
fn check_shards(inputs: &[(PathBuf, Meta)]) -> Result<usize, CampaignError> {
    let (p0, m0) = &inputs[0];
    let count = m0
        .shard
        .ok_or_else(|| err(format!("`{}` is not a shard (no --shard)", p0.display())))?
        .count;
    let mut seen: BTreeMap<usize, &Path> = BTreeMap::new();
    for (p, m) in inputs {
        same(m0, m, p0, p)?;
        let s = m
            .shard
            .ok_or_else(|| err(format!("`{}` is not a shard (no --shard)", p.display())))?;
        if s.count != count {
            return Err(err(format!(
                "`{}` is shard {s}, `{}` one of {count}",
                p.display(),
                p0.display()
            )));
        }
        if let Some(other) = seen.insert(s.index, p) {
            return Err(err(format!(
                "shard {s} given twice: `{}` and `{}`",
                other.display(),
                p.display()
            )));
        }
    }
    let missing: Vec<String> = (1..=count)
        .filter(|k| !seen.contains_key(k))
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(err(format!("missing shard(s): {}", missing.join(", "))));
    }
    Ok(count)
}

/// Records whose schedule is not finished, with what is missing.
fn unfinished(meta: &Meta, runs: &[RunRow]) -> Vec<String> {
    meta.records
        .iter()
        .filter_map(|r| {
            let done: Vec<Done> = runs
                .iter()
                .filter(|x| x.record == r.id)
                .map(|x| Done {
                    level: x.im,
                    survived: x.status == Status::Survived,
                })
                .collect();
            meta.schedule
                .next(&done)
                .map(|next| format!("{} ({} runs, next level {next})", r.id, done.len()))
        })
        .collect()
}

/// Merges the shard databases `inputs` into a new database `out` (never overwritten).
pub fn merge(
    inputs: &[PathBuf],
    out: &Path,
    allow_incomplete: bool,
) -> Result<Merged, CampaignError> {
    if inputs.is_empty() {
        return Err(err("merge: give the shard databases".into()));
    }
    if out.exists() {
        return Err(err(format!(
            "`{}` exists; nothing was overwritten (give a new file)",
            out.display()
        )));
    }
    let stores: Vec<(PathBuf, Store)> = inputs
        .iter()
        .map(|p| Store::open(p).map(|s| (p.clone(), s)))
        .collect::<Result<_, _>>()?;
    let metas: Vec<(PathBuf, Meta)> = stores
        .iter()
        .map(|(p, s)| s.meta().map(|m| (p.clone(), m)))
        .collect::<Result<_, _>>()?;
    let shards = check_shards(&metas)?;
    let mut runs: Vec<RunRow> = Vec::new();
    let mut keys: BTreeSet<(String, u64)> = BTreeSet::new();
    for ((p, s), (_, m)) in stores.iter().zip(&metas) {
        let mine = shard_filter(&m.records, m.shard);
        for r in s.runs()? {
            let owner = m.records.iter().position(|x| x.id == r.record);
            if !owner.is_some_and(|i| mine[i]) {
                return Err(err(format!(
                    "`{}` (shard {}) holds a run of record {} that is not in that shard",
                    p.display(),
                    m.shard.map_or("-".into(), |s| s.to_string()),
                    r.record
                )));
            }
            if !keys.insert((r.record.clone(), r.im.to_bits())) {
                return Err(err(format!(
                    "record {} at {} is in two shards",
                    r.record, r.im
                )));
            }
            runs.push(r);
        }
    }
    let meta = Meta {
        shard: None,
        ..metas[0].1.clone()
    };
    let missing = unfinished(&meta, &runs);
    if !missing.is_empty() && !allow_incomplete {
        return Err(err(format!(
            "{} record(s) not finished: {}; finish the shards (re-run them) or pass \
             --allow-incomplete",
            missing.len(),
            missing.join(", ")
        )));
    }
    let mut store = Store::create(out, &meta)?;
    for r in &runs {
        store.insert(r)?;
    }
    Ok(Merged {
        shards,
        records: meta.records.len(),
        runs: runs.len(),
    })
}
