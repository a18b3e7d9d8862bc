//! Recorded ground motions in the CSV format of the project's record set: two `#`
//! comment lines (event and station; `dt = … s` and the FEMA P695 normalization factor),
//! a header `time_s,accel_g`, then one sample per line in units of g.
//!
//! Records are named as in the set (`FF01a_NORTHR_MUL009`, or a unique prefix such as
//! `FF01a`), or by record (`FF01`: both components, `a` then `b`), or by a path to a
//! `.csv` file. Names resolve against one directory, the first of (see
//! [`records_directory`]): the caller's (`--records-dir DIR`), `$LRB_GROUND_MOTIONS` if
//! set, `<exe>/../share/lead-rubber/ground-motions` (an installed `PREFIX/bin/lrb`), and
//! the checkout the binary was built from (`tests/data/ground-motions/`) if it still
//! exists; so tests and CI need nothing outside the repository, and an installed or moved
//! binary does not depend on its checkout.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use crate::error::SolverError;

/// Standard gravity in mm/s² (the records are in g; the solver works in kN, mm, s).
pub const G_MM_S2: f64 = 9806.65;

/// Environment variable naming the directory that record names resolve against.
pub const RECORDS_ENV: &str = "LRB_GROUND_MOTIONS";

/// One horizontal component.
#[derive(Debug, Clone, PartialEq)]
pub struct GroundMotion {
    /// File stem, e.g. `FF01a_NORTHR_MUL009`.
    pub name: String,
    /// The comment lines, without `#`.
    pub description: Vec<String>,
    /// Sampling interval (s).
    pub dt: f64,
    /// Accelerations (mm/s²), sample `i` at time `i·dt`.
    pub accel: Vec<f64>,
    /// FEMA P695 normalization factor, when the header gives it.
    pub normalization_factor: Option<f64>,
}

impl GroundMotion {
    /// Duration of the record, `(n − 1)·dt` (s).
    pub fn duration(&self) -> f64 {
        (self.accel.len().saturating_sub(1)) as f64 * self.dt
    }

    /// Acceleration at time `t` (mm/s²), linear between samples, zero after the end.
    pub fn at(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return self.accel.first().copied().unwrap_or(0.0);
        }
        let x = t / self.dt;
        let i = x.floor() as usize;
        if i + 1 >= self.accel.len() {
            return if i + 1 == self.accel.len() && (x - i as f64) < 1e-9 {
                self.accel[i]
            } else {
                0.0
            };
        }
        let f = x - i as f64;
        self.accel[i] * (1.0 - f) + self.accel[i + 1] * f
    }

    /// Peak absolute acceleration (mm/s²).
    pub fn pga(&self) -> f64 {
        self.accel.iter().fold(0.0_f64, |m, a| m.max(a.abs()))
    }

    /// A motion from samples in mm/s² (tests, synthetic pulses).
    pub fn from_samples(name: &str, dt: f64, accel: Vec<f64>) -> Self {
        GroundMotion {
            name: name.to_string(),
            description: Vec::new(),
            dt,
            accel,
            normalization_factor: None,
        }
    }

    /// Reads a record file.
    pub fn read(path: &Path) -> Result<Self, SolverError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            SolverError::Record(format!("cannot read record `{}`: {e}", path.display()))
        })?;
        let name = path.file_stem().map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into(),
        );
        Self::parse(&name, &text)
            .map_err(|m| SolverError::Record(format!("record `{}`: {m}", path.display())))
    }

    /// Parses the CSV text of a record named `name`.
    pub fn parse(name: &str, text: &str) -> Result<Self, String> {
        let mut description = Vec::new();
        let mut header_seen = false;
        let mut times = Vec::new();
        let mut accel = Vec::new();
        for (ln, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(c) = line.strip_prefix('#') {
                description.push(c.trim().to_string());
                continue;
            }
            if !header_seen {
                let cols: Vec<&str> = line.split(',').map(str::trim).collect();
                if cols != ["time_s", "accel_g"] {
                    return Err(format!(
                        "line {}: expected the header `time_s,accel_g`, found `{line}`",
                        ln + 1
                    ));
                }
                header_seen = true;
                continue;
            }
            let mut it = line.split(',').map(str::trim);
            let (Some(t), Some(a), None) = (it.next(), it.next(), it.next()) else {
                return Err(format!(
                    "line {}: expected two values, found `{line}`",
                    ln + 1
                ));
            };
            let t: f64 = t
                .parse()
                .map_err(|_| format!("line {}: bad time `{t}`", ln + 1))?;
            let a: f64 = a
                .parse()
                .map_err(|_| format!("line {}: bad acceleration `{a}`", ln + 1))?;
            if !(t.is_finite() && a.is_finite()) {
                return Err(format!("line {}: non-finite value", ln + 1));
            }
            times.push(t);
            accel.push(a * G_MM_S2);
        }
        if !header_seen {
            return Err("no `time_s,accel_g` header".into());
        }
        if times.len() < 2 {
            return Err("fewer than two samples".into());
        }
        let dt_header = description.iter().find_map(|d| number_after(d, "dt ="));
        let dt = dt_header.unwrap_or(times[1] - times[0]);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(format!("time step {dt} is not positive"));
        }
        for (i, t) in times.iter().enumerate() {
            let expected = times[0] + i as f64 * dt;
            if (t - expected).abs() > 1e-6 + 1e-6 * expected.abs() {
                return Err(format!(
                    "sample {} at t = {t} s is off the uniform grid dt = {dt} s",
                    i + 1
                ));
            }
        }
        let normalization_factor = description
            .iter()
            .find_map(|d| number_after(d, "normalization factor"));
        Ok(GroundMotion {
            name: name.to_string(),
            description,
            dt,
            accel,
            normalization_factor,
        })
    }
}

/// The number following `key` in `text` (`dt = 0.0100 s` → 0.01).
fn number_after(text: &str, key: &str) -> Option<f64> {
    let rest = &text[text.find(key)? + key.len()..];
    let rest = rest.trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
        .unwrap_or(rest.len());
    rest[..end].parse().ok()
}

/// Where `PREFIX/bin/lrb` finds its records: `PREFIX/share/` + this.
pub const INSTALLED_RECORDS: &str = "lead-rubber/ground-motions";

/// The directories record names may resolve against when the caller names none, in
/// order, each with where it comes from: `$LRB_GROUND_MOTIONS` alone when `env` is set
/// (non-empty), else `<exe>/../share/lead-rubber/ground-motions` (from `exe`, the
/// running binary) and the build-time checkout's `tests/data/ground-motions`.
pub fn directory_candidates(env: Option<&OsStr>, exe: Option<&Path>) -> Vec<(PathBuf, String)> {
    if let Some(d) = env.filter(|d| !d.is_empty()) {
        return vec![(PathBuf::from(d), format!("${RECORDS_ENV}"))];
    }
    let mut dirs = Vec::new();
    if let Some(prefix) = exe.and_then(Path::parent).and_then(Path::parent) {
        dirs.push((
            prefix.join("share").join(INSTALLED_RECORDS),
            "next to the executable".to_string(),
        ));
    }
    let checkout = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/ground-motions");
    dirs.push((checkout, "the checkout lrb was built from".to_string()));
    dirs
}

/// The first of `candidates` that is a directory, else an error listing every place
/// looked in and how to name one.
pub fn first_directory(candidates: &[(PathBuf, String)]) -> Result<PathBuf, SolverError> {
    if let Some((d, _)) = candidates.iter().find(|(d, _)| d.is_dir()) {
        return Ok(d.clone());
    }
    let looked: Vec<String> = candidates
        .iter()
        .map(|(d, why)| format!("`{}` ({why})", d.display()))
        .collect();
    Err(SolverError::Record(format!(
        "no ground-motion record directory: looked in {}; pass --records-dir DIR, set \
         {RECORDS_ENV}=DIR, or copy tests/data/ground-motions to PREFIX/share/{INSTALLED_RECORDS}",
        looked.join(", ")
    )))
}

/// The directory record names resolve against: `dir` if given, else the first of
/// [`directory_candidates`] for this process's environment and executable.
pub fn records_directory(dir: Option<&Path>) -> Result<PathBuf, SolverError> {
    match dir {
        Some(d) => Ok(d.to_path_buf()),
        None => first_directory(&directory_candidates(
            std::env::var_os(RECORDS_ENV).as_deref(),
            std::env::current_exe().ok().as_deref(),
        )),
    }
}

/// Resolves a record name (see the module docs) to its component files, in order
/// (`a` first), in `dir` or, if `None`, the [`records_directory`].
pub fn resolve(name: &str, dir: Option<&Path>) -> Result<Vec<PathBuf>, SolverError> {
    let as_path = Path::new(name);
    if name.ends_with(".csv") || as_path.components().count() > 1 {
        return if as_path.is_file() {
            Ok(vec![as_path.to_path_buf()])
        } else {
            Err(SolverError::Record(format!(
                "record file `{name}` does not exist"
            )))
        };
    }
    let dir = records_directory(dir)?;
    let entries = std::fs::read_dir(&dir).map_err(|e| {
        SolverError::Record(format!(
            "cannot list the record directory `{}` ({e}); pass --records-dir DIR or set {RECORDS_ENV}",
            dir.display()
        ))
    })?;
    let mut stems: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    stems.sort();
    let path = |s: &String| dir.join(format!("{s}.csv"));
    if let Some(s) = stems.iter().find(|s| *s == name) {
        return Ok(vec![path(s)]);
    }
    let matches: Vec<&String> = stems.iter().filter(|s| s.starts_with(name)).collect();
    // A record prefix (`FF01`) names its two components, `FF01a…` and `FF01b…`.
    let comp = |c: char| -> Vec<&String> {
        matches
            .iter()
            .copied()
            .filter(|s| s[name.len()..].starts_with(c))
            .collect()
    };
    match matches.len() {
        0 => Err(SolverError::Record(format!(
            "no record `{name}` in `{}` (have: {})",
            dir.display(),
            if stems.is_empty() {
                "none".to_string()
            } else {
                stems.join(", ")
            }
        ))),
        1 => Ok(vec![path(matches[0])]),
        _ => match (comp('a').as_slice(), comp('b').as_slice()) {
            ([a], [b]) if matches.len() == 2 => Ok(vec![path(a), path(b)]),
            _ => Err(SolverError::Record(format!(
                "record name `{name}` is ambiguous in `{}`: {}",
                dir.display(),
                matches
                    .iter()
                    .map(|s| s.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        },
    }
}

/// Resolves and reads a record: one or two components.
pub fn load(name: &str, dir: Option<&Path>) -> Result<Vec<GroundMotion>, SolverError> {
    resolve(name, dir)?
        .iter()
        .map(|p| GroundMotion::read(p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "# event\n# in g; dt = 0.0100 s; FEMA P695 normalization factor 0.65\n\
                        time_s,accel_g\n0.0000,0.1\n0.0100,-0.2\n0.0200,0.0\n";

    #[test]
    fn parses_header_dt_and_factor() {
        let m = GroundMotion::parse("x", TEXT).unwrap();
        assert_eq!(m.dt, 0.01);
        assert_eq!(m.normalization_factor, Some(0.65));
        assert_eq!(m.accel.len(), 3);
        assert!((m.accel[1] + 0.2 * G_MM_S2).abs() < 1e-12);
        assert!((m.at(0.005) - (-0.05 * G_MM_S2)).abs() < 1e-9);
        assert_eq!(m.at(0.02), 0.0);
        assert_eq!(m.at(1.0), 0.0);
        assert!((m.duration() - 0.02).abs() < 1e-15);
    }

    #[test]
    fn rejects_bad_files() {
        assert!(GroundMotion::parse("x", "time,acc\n0,1\n").is_err());
        assert!(GroundMotion::parse("x", "time_s,accel_g\n0,1\n").is_err());
        assert!(GroundMotion::parse("x", "time_s,accel_g\n0,1\n0.01,nan\n").is_err());
        assert!(GroundMotion::parse("x", "time_s,accel_g\n0,1\n0.01,1\n0.5,1\n").is_err());
    }

    /// A fresh scratch directory `name` under the system temp directory.
    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("lrb-gm-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn installed_binary_finds_share_records_before_the_checkout() {
        let prefix = scratch("installed");
        let share = prefix.join("share").join(INSTALLED_RECORDS);
        std::fs::create_dir_all(&share).unwrap();
        std::fs::write(share.join("ZZ01a_TEST.csv"), TEXT).unwrap();
        let exe = prefix.join("bin/lrb");
        let dirs = directory_candidates(None, Some(&exe));
        assert_eq!(dirs.len(), 2, "{dirs:?}");
        assert_eq!(first_directory(&dirs).unwrap(), share);
        let found = resolve("ZZ01", Some(&first_directory(&dirs).unwrap())).unwrap();
        assert_eq!(found, vec![share.join("ZZ01a_TEST.csv")]);
        std::fs::remove_dir_all(&prefix).unwrap();
    }

    #[test]
    fn a_binary_without_share_records_falls_back_to_the_existing_checkout() {
        let prefix = scratch("bare");
        let dirs = directory_candidates(None, Some(&prefix.join("bin/lrb")));
        let checkout =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/ground-motions");
        assert_eq!(first_directory(&dirs).unwrap(), checkout);
        std::fs::remove_dir_all(&prefix).unwrap();
    }

    #[test]
    fn env_variable_is_the_only_place_when_set() {
        let missing = scratch("env").join("nowhere");
        let dirs = directory_candidates(Some(missing.as_os_str()), Some(Path::new("/x/bin/lrb")));
        assert_eq!(dirs, vec![(missing.clone(), format!("${RECORDS_ENV}"))]);
        let e = first_directory(&dirs).unwrap_err().to_string();
        assert!(
            e.contains(&missing.display().to_string()) && e.contains(RECORDS_ENV),
            "{e}"
        );
        // An empty variable counts as unset.
        assert_eq!(directory_candidates(Some(OsStr::new("")), None).len(), 1);
    }

    #[test]
    fn no_directory_anywhere_lists_every_place_looked_in() {
        let prefix = scratch("moved");
        let mut dirs = directory_candidates(None, Some(&prefix.join("bin/lrb")));
        // The checkout moved away: its path no longer exists.
        dirs.last_mut().unwrap().0 = prefix.join("old-checkout/tests/data/ground-motions");
        let e = first_directory(&dirs).unwrap_err().to_string();
        for (d, why) in &dirs {
            assert!(
                e.contains(&d.display().to_string()) && e.contains(why.as_str()),
                "{e}"
            );
        }
        assert!(
            e.contains("--records-dir") && e.contains(RECORDS_ENV),
            "{e}"
        );
        std::fs::remove_dir_all(&prefix).unwrap();
    }
}
