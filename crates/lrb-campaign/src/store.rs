//! The campaign database (SQLite, one file): what was run, with what, and how it ended.
//!
//! Tables:
//! * `meta(key, value)`: the campaign's identity, one JSON value per key — the model
//!   file and the SHA-256 of its bytes (`sha256sum` shows the same) and of its bearing
//!   parameter files, the intensity measure, the analysis settings, the schedule, the
//!   criteria, the record set, the shard, the program version;
//! * `runs`: one row per finished run, keyed by `(record, im)`;
//! * `limit_states`: every criterion a run met, with its first time, value and place.
//!
//! Each run is written in its own transaction the moment it finishes, so an interrupted
//! (even killed) campaign keeps every finished run. A database from another model (or
//! intensity measure, settings, dimension, shard) is refused before anything is
//! written.

use std::path::Path;

use rusqlite::{Connection, OpenFlags, params};
use serde::{Deserialize, Serialize};

use crate::CampaignError;
use crate::edp::Peaks;
use crate::im::IntensityMeasure;
use crate::schedule::Schedule;
use crate::shard::Shard;

/// Version of the tables below.
pub const SCHEMA: u32 = 2;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// The whole record was analysed and no criterion was met.
    Survived,
    /// A collapse criterion was met (`ended_by` names it).
    Collapsed,
    /// The analysis failed numerically (a bearing or the global Newton iteration, even
    /// after step cuts) before any criterion was met.
    NoConvergence,
    /// The run ended, before any criterion was met, where a bearing left the model's
    /// range (`docs/reliability.md` §2: sheared past `2 (Do + H)`, rolled over or pulled
    /// apart, long past its rupture): the results up to there are kept.
    Truncated,
}

impl Status {
    /// As stored.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Survived => "survived",
            Status::Collapsed => "collapsed",
            Status::NoConvergence => "no-convergence",
            Status::Truncated => "truncated",
        }
    }

    fn parse(s: &str) -> Result<Self, CampaignError> {
        match s {
            "survived" => Ok(Status::Survived),
            "collapsed" => Ok(Status::Collapsed),
            "no-convergence" => Ok(Status::NoConvergence),
            "truncated" => Ok(Status::Truncated),
            _ => Err(CampaignError::Store(format!("unknown run status `{s}`"))),
        }
    }
}

/// A criterion met during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitHit {
    /// Criterion id (`storey_drift_ratio`, …).
    pub criterion: String,
    /// First time it was met (s).
    pub time: f64,
    /// The value then.
    pub value: f64,
    /// Where (direction or bearing).
    pub location: String,
}

/// One finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// Record id (`FF01`).
    pub record: String,
    /// Component names, `+`-joined.
    pub components: String,
    /// Position in the record's schedule (0-based).
    pub seq: u32,
    /// Intensity (the value of the intensity measure).
    pub im: f64,
    /// Factor on the recorded accelerations.
    pub scale: f64,
    /// How it ended.
    pub status: Status,
    /// The criterion that ended it (collapsed runs).
    pub ended_by: Option<String>,
    /// Time analysed (s): the record's end, the stop, or the failure.
    pub end_time: f64,
    /// The solver's message (no-convergence and truncated runs, or a failure after a
    /// collapse).
    pub message: Option<String>,
    /// Peak EDPs up to `end_time`.
    pub peaks: Peaks,
    /// Accepted time steps (sub-steps included).
    pub steps: u64,
    /// Newton iterations over them.
    pub iterations: u64,
    /// Accepted steps that needed step cuts.
    pub cut_steps: u64,
    /// Bearing state determinations.
    pub state_determinations: u64,
    /// Time in them (s).
    pub state_determination_time: f64,
    /// Wall time of the run (s).
    pub wall_time: f64,
    /// SHA-256 of the model file.
    pub model_sha256: String,
    /// Version of the program that ran it.
    pub program_version: String,
    /// Criteria met.
    pub limits: Vec<LimitHit>,
}

/// One record of the set, as the database remembers it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordMeta {
    /// Record id.
    pub id: String,
    /// Component names, `+`-joined.
    pub components: String,
    /// Time steps (the shard split weighs records by them).
    pub steps: usize,
}

/// Analysis settings that change results.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Settings {
    /// Analysed duration (s); `None` = the whole record.
    pub duration: Option<f64>,
    /// Time step (s); `None` = the model file's, else the record's.
    pub dt: Option<f64>,
}

/// The identity of a campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// [`SCHEMA`].
    pub schema: u32,
    /// Program version.
    pub program_version: String,
    /// Model file as given.
    pub model_path: String,
    /// Model name.
    pub model_name: String,
    /// SHA-256 of the model file's bytes.
    pub model_sha256: String,
    /// SHA-256 over the bearing parameter files the model names (name, then bytes).
    pub params_sha256: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Intensity measure.
    pub im: IntensityMeasure,
    /// Analysis settings.
    pub settings: Settings,
    /// Schedule.
    pub schedule: Schedule,
    /// The collapse criteria, described.
    pub criteria: Vec<String>,
    /// Every record of the campaign (all shards).
    pub records: Vec<RecordMeta>,
    /// The shard this database holds, if split.
    pub shard: Option<Shard>,
}

fn db_err(path: &Path) -> impl Fn(rusqlite::Error) -> CampaignError + '_ {
    move |e| CampaignError::Store(format!("database `{}`: {e}", path.display()))
}

const TABLES: &str = "
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE runs (
  record TEXT NOT NULL, components TEXT NOT NULL, seq INTEGER NOT NULL,
  im REAL NOT NULL, scale REAL NOT NULL,
  status TEXT NOT NULL CHECK (status IN ('survived', 'collapsed', 'no-convergence', 'truncated')),
  ended_by TEXT, end_time_s REAL NOT NULL, message TEXT,
  peak_isolator_displacement_mm REAL NOT NULL, peak_base_displacement_mm REAL NOT NULL,
  peak_storey_drift_ratio REAL NOT NULL, peak_base_shear_kN REAL NOT NULL,
  peak_roof_acceleration_g REAL NOT NULL, min_axial_force_kN REAL NOT NULL,
  max_axial_force_kN REAL NOT NULL, past_critical_steps INTEGER NOT NULL,
  steps INTEGER NOT NULL, iterations INTEGER NOT NULL, cut_steps INTEGER NOT NULL,
  state_determinations INTEGER NOT NULL, state_determination_time_s REAL NOT NULL,
  wall_time_s REAL NOT NULL, model_sha256 TEXT NOT NULL, program_version TEXT NOT NULL,
  PRIMARY KEY (record, im));
CREATE TABLE limit_states (
  record TEXT NOT NULL, im REAL NOT NULL, criterion TEXT NOT NULL,
  time_s REAL NOT NULL, value REAL NOT NULL, location TEXT NOT NULL,
  PRIMARY KEY (record, im, criterion));
";

/// An open campaign database.
#[derive(Debug)]
pub struct Store {
    conn: Connection,
    path: std::path::PathBuf,
}

/// What opening a database for a run found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Opened {
    /// Whether the file was created.
    pub created: bool,
    /// Runs already there (kept).
    pub existing: usize,
    /// Runs of a changed model discarded (`--force-model-change`).
    pub discarded: usize,
}

impl Store {
    /// Opens an existing database read-only (reports, export, merge).
    pub fn open(path: &Path) -> Result<Self, CampaignError> {
        if !path.is_file() {
            return Err(CampaignError::Store(format!(
                "database `{}` does not exist",
                path.display()
            )));
        }
        let conn = Connection::open_with_flags(path, OpenFlags::SQLITE_OPEN_READ_ONLY)
            .map_err(db_err(path))?;
        let s = Store {
            conn,
            path: path.to_path_buf(),
        };
        s.meta()?;
        Ok(s)
    }

    /// Creates `path` with `meta`, refusing an existing file (merge output).
    pub fn create(path: &Path, meta: &Meta) -> Result<Self, CampaignError> {
        if path.exists() {
            return Err(CampaignError::Store(format!(
                "`{}` exists; nothing was overwritten (give a new file)",
                path.display()
            )));
        }
        if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(d).map_err(|e| {
                CampaignError::Store(format!("cannot create `{}`: {e}", d.display()))
            })?;
        }
        let conn = Connection::open(path).map_err(db_err(path))?;
        conn.execute_batch(TABLES).map_err(db_err(path))?;
        let mut s = Store {
            conn,
            path: path.to_path_buf(),
        };
        s.write_meta(meta)?;
        Ok(s)
    }

    /// Opens (or creates) the database of a run of the campaign `meta`. An existing one
    /// must be of the same campaign: a changed model file is refused unless
    /// `force_model_change` (then its runs are discarded); a different intensity
    /// measure, settings, dimension or shard always. The schedule, record set and
    /// program version may change (the meta is updated).
    pub fn open_for_run(
        path: &Path,
        meta: &Meta,
        force_model_change: bool,
    ) -> Result<(Self, Opened), CampaignError> {
        if !path.exists() {
            let s = Self::create(path, meta)?;
            return Ok((
                s,
                Opened {
                    created: true,
                    existing: 0,
                    discarded: 0,
                },
            ));
        }
        let conn = Connection::open(path).map_err(db_err(path))?;
        let mut s = Store {
            conn,
            path: path.to_path_buf(),
        };
        let old = s.meta()?;
        let existing = s.count()?;
        same_campaign(&old, meta, path)?;
        let changed =
            old.model_sha256 != meta.model_sha256 || old.params_sha256 != meta.params_sha256;
        let mut discarded = 0;
        if changed {
            if !force_model_change {
                return Err(CampaignError::Store(format!(
                    "database `{}` holds {existing} runs of model file `{}` (sha256 {}, \
                     parameter files {}); `{}` now has sha256 {} (parameter files {}): the \
                     model changed. Nothing was written; re-run with --force-model-change to \
                     discard those runs, or use another --db",
                    path.display(),
                    old.model_path,
                    short(&old.model_sha256),
                    short(&old.params_sha256),
                    meta.model_path,
                    short(&meta.model_sha256),
                    short(&meta.params_sha256)
                )));
            }
            let tx = s.conn.transaction().map_err(db_err(path))?;
            tx.execute_batch("DELETE FROM limit_states; DELETE FROM runs;")
                .map_err(db_err(path))?;
            tx.commit().map_err(db_err(path))?;
            discarded = existing;
        }
        s.write_meta(meta)?;
        Ok((
            s,
            Opened {
                created: false,
                existing: existing - discarded,
                discarded,
            },
        ))
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn write_meta(&mut self, meta: &Meta) -> Result<(), CampaignError> {
        let value = serde_json::to_value(meta)
            .map_err(|e| CampaignError::Store(format!("cannot encode the campaign: {e}")))?;
        let path = self.path.clone();
        let tx = self.conn.transaction().map_err(db_err(&path))?;
        if let serde_json::Value::Object(map) = value {
            for (k, v) in map {
                tx.execute(
                    "INSERT OR REPLACE INTO meta (key, value) VALUES (?1, ?2)",
                    params![k, v.to_string()],
                )
                .map_err(db_err(&path))?;
            }
        }
        tx.commit().map_err(db_err(&path))
    }

    /// The campaign's identity.
    pub fn meta(&self) -> Result<Meta, CampaignError> {
        let not_ours = |e: String| {
            CampaignError::Store(format!(
                "`{}` is not an lrb ida database ({e})",
                self.path.display()
            ))
        };
        let mut stmt = self
            .conn
            .prepare("SELECT key, value FROM meta")
            .map_err(|e| not_ours(e.to_string()))?;
        let rows = stmt
            .query_map([], |r| Ok((r.get::<_, String>(0)?, r.get::<_, String>(1)?)))
            .map_err(|e| not_ours(e.to_string()))?;
        let mut map = serde_json::Map::new();
        for row in rows {
            let (k, v) = row.map_err(|e| not_ours(e.to_string()))?;
            let v = serde_json::from_str(&v).map_err(|e| not_ours(format!("meta `{k}`: {e}")))?;
            map.insert(k, v);
        }
        let schema = map.get("schema").and_then(|v| v.as_u64());
        if schema != Some(u64::from(SCHEMA)) {
            return Err(not_ours(format!(
                "schema {schema:?}, this program reads schema {SCHEMA}"
            )));
        }
        serde_json::from_value(serde_json::Value::Object(map)).map_err(|e| not_ours(e.to_string()))
    }

    /// Number of runs stored.
    pub fn count(&self) -> Result<usize, CampaignError> {
        self.conn
            .query_row("SELECT COUNT(*) FROM runs", [], |r| r.get::<_, i64>(0))
            .map(|n| n as usize)
            .map_err(db_err(&self.path))
    }

    /// Stores one finished run (and its limit states) in one transaction.
    pub fn insert(&mut self, r: &RunRow) -> Result<(), CampaignError> {
        let path = self.path.clone();
        let e = db_err(&path);
        let tx = self.conn.transaction().map_err(&e)?;
        let p = &r.peaks;
        tx.execute(
            "INSERT INTO runs VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, \
             ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25)",
            params![
                r.record,
                r.components,
                r.seq,
                r.im,
                r.scale,
                r.status.as_str(),
                r.ended_by,
                r.end_time,
                r.message,
                p.isolator_displacement,
                p.base_displacement,
                p.storey_drift,
                p.base_shear,
                p.roof_acceleration,
                p.min_axial,
                p.max_axial,
                p.past_critical_steps as i64,
                r.steps as i64,
                r.iterations as i64,
                r.cut_steps as i64,
                r.state_determinations as i64,
                r.state_determination_time,
                r.wall_time,
                r.model_sha256,
                r.program_version,
            ],
        )
        .map_err(&e)?;
        for l in &r.limits {
            tx.execute(
                "INSERT INTO limit_states VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                params![r.record, r.im, l.criterion, l.time, l.value, l.location],
            )
            .map_err(&e)?;
        }
        tx.commit().map_err(&e)
    }

    /// Every run, ordered by record and intensity.
    pub fn runs(&self) -> Result<Vec<RunRow>, CampaignError> {
        let e = db_err(&self.path);
        let mut stmt = self
            .conn
            .prepare("SELECT * FROM runs ORDER BY record, im")
            .map_err(&e)?;
        let rows = stmt.query_map([], row_from_sql).map_err(&e)?;
        let mut out = Vec::new();
        for row in rows {
            let (mut run, status) = row.map_err(&e)?;
            run.status = Status::parse(&status)?;
            out.push(run);
        }
        let mut stmt = self
            .conn
            .prepare("SELECT * FROM limit_states ORDER BY record, im, criterion")
            .map_err(&e)?;
        let limits = stmt
            .query_map([], |r| {
                Ok((
                    r.get::<_, String>(0)?,
                    r.get::<_, f64>(1)?,
                    LimitHit {
                        criterion: r.get(2)?,
                        time: r.get(3)?,
                        value: r.get(4)?,
                        location: r.get(5)?,
                    },
                ))
            })
            .map_err(&e)?;
        for l in limits {
            let (rec, im, hit) = l.map_err(&e)?;
            if let Some(run) = out.iter_mut().find(|r| r.record == rec && r.im == im) {
                run.limits.push(hit);
            }
        }
        Ok(out)
    }

    /// A text dump of every run, ordered, numbers in round-trip form; without the
    /// timing columns when `!timing` (what two runs of one campaign must share).
    pub fn dump(&self, timing: bool) -> Result<String, CampaignError> {
        let mut s = String::new();
        for mut r in self.runs()? {
            if !timing {
                r.wall_time = 0.0;
                r.state_determination_time = 0.0;
            }
            s.push_str(&format!("{r:?}\n"));
        }
        Ok(s)
    }
}

/// One `runs` row; the status is returned as text (checked by the caller).
fn row_from_sql(r: &rusqlite::Row<'_>) -> rusqlite::Result<(RunRow, String)> {
    let int = |i: usize| -> rusqlite::Result<u64> { r.get::<_, i64>(i).map(|v| v as u64) };
    Ok((
        RunRow {
            record: r.get(0)?,
            components: r.get(1)?,
            seq: r.get(2)?,
            im: r.get(3)?,
            scale: r.get(4)?,
            status: Status::Survived,
            ended_by: r.get(6)?,
            end_time: r.get(7)?,
            message: r.get(8)?,
            peaks: Peaks {
                isolator_displacement: r.get(9)?,
                base_displacement: r.get(10)?,
                storey_drift: r.get(11)?,
                base_shear: r.get(12)?,
                roof_acceleration: r.get(13)?,
                min_axial: r.get(14)?,
                max_axial: r.get(15)?,
                past_critical_steps: int(16)?,
            },
            steps: int(17)?,
            iterations: int(18)?,
            cut_steps: int(19)?,
            state_determinations: int(20)?,
            state_determination_time: r.get(21)?,
            wall_time: r.get(22)?,
            model_sha256: r.get(23)?,
            program_version: r.get(24)?,
            limits: Vec::new(),
        },
        r.get(5)?,
    ))
}

fn short(h: &str) -> &str {
    &h[..h.len().min(12)]
}

/// Refuses a database of another campaign: a field that changes what the levels or the
/// results mean.
fn same_campaign(old: &Meta, new: &Meta, path: &Path) -> Result<(), CampaignError> {
    let mismatch = |what: &str, a: String, b: String| {
        Err(CampaignError::Store(format!(
            "database `{}` was made with {what} {a}; this command asks for {b}. Nothing was \
             written; use another --db",
            path.display()
        )))
    };
    if old.dimension != new.dimension {
        return mismatch(
            "a model of dimension",
            old.dimension.to_string(),
            new.dimension.to_string(),
        );
    }
    if old.im != new.im {
        return mismatch(
            "the intensity measure",
            old.im.definition(),
            new.im.definition(),
        );
    }
    if old.settings != new.settings {
        return mismatch(
            "the settings",
            format!("{:?}", old.settings),
            format!("{:?}", new.settings),
        );
    }
    if old.shard != new.shard {
        let s = |x: Option<Shard>| x.map_or("no shard".into(), |s| format!("shard {s}"));
        return mismatch("", s(old.shard), s(new.shard));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every status reads back as itself, and the table accepts each.
    #[test]
    fn every_status_round_trips_through_its_stored_name() {
        for s in [
            Status::Survived,
            Status::Collapsed,
            Status::NoConvergence,
            Status::Truncated,
        ] {
            assert_eq!(Status::parse(s.as_str()), Ok(s));
            assert!(TABLES.contains(&format!("'{}'", s.as_str())), "{s:?}");
        }
    }
}
