//! Record sets: which ground motions a campaign runs, read once and shared by every run.
//!
//! A set is given as items, each one of: a directory (every `.csv` record in it), a
//! pattern with `*` or `?` (matched against the file stems of the records directory,
//! their short names `FF01a` and their record names `FF01`), or a name or path as
//! `lrb building --record` takes it (`FF01`, `FF01a`, `FF01a_NORTHR_MUL009`, a `.csv`).
//!
//! A 3-D model takes pairs: the components `FFnna…` and `FFnnb…` of one record, applied
//! along X and Y; every component must have its partner. A 2-D model takes single
//! components, each its own record.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lrb_solver::GroundMotion;
use lrb_solver::ground_motion;

use crate::CampaignError;

/// One record of a set: the components applied along X (and Y).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Short name: `FF01` for a pair, `FF01a` for one component.
    pub id: String,
    /// The components (X, then Y).
    pub components: Vec<GroundMotion>,
}

impl Record {
    /// Component names joined with `+` (what the database stores).
    pub fn component_names(&self) -> String {
        self.components
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join("+")
    }

    /// Time steps of the record at its own sampling (a cost estimate).
    pub fn steps(&self) -> usize {
        self.components
            .iter()
            .map(|c| c.accel.len())
            .max()
            .unwrap_or(0)
    }

    /// The FEMA P695 normalization factor, the same for every component.
    pub fn normalization_factor(&self) -> Result<f64, CampaignError> {
        let factors: Vec<Option<f64>> = self
            .components
            .iter()
            .map(|c| c.normalization_factor)
            .collect();
        match factors.as_slice() {
            [Some(f), rest @ ..] if rest.iter().all(|g| *g == Some(*f)) => Ok(*f),
            _ => Err(CampaignError::Input(format!(
                "record {}: the IM needs the FEMA P695 normalization factor, but its \
                 components give {:?}",
                self.id, factors
            ))),
        }
    }
}

/// Whether `pattern` (`*` any run of characters, `?` one character) matches all of
/// `text`.
pub fn glob_match(pattern: &str, text: &str) -> bool {
    let (p, t): (Vec<char>, Vec<char>) = (pattern.chars().collect(), text.chars().collect());
    // Classic two-pointer wildcard match with backtracking to the last `*`.
    let (mut i, mut j, mut star, mut mark) = (0, 0, None, 0);
    while j < t.len() {
        if i < p.len() && (p[i] == '?' || p[i] == t[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some(i);
            mark = j;
            i += 1;
        } else if let Some(s) = star {
            i = s + 1;
            mark += 1;
            j = mark;
        } else {
            return false;
        }
    }
    p[i..].iter().all(|&c| c == '*')
}

/// `FF01a_NORTHR_MUL009` → `FF01a` (the part before the first `_`).
pub fn short_name(stem: &str) -> &str {
    stem.split('_').next().unwrap_or(stem)
}

/// `FF01a…` → `("FF01", 'a')`; `None` when the short name does not end in `a` or `b`
/// after at least one character.
pub fn pair_key(stem: &str) -> Option<(&str, char)> {
    let s = short_name(stem);
    let c = s.chars().last()?;
    (s.len() > 1 && (c == 'a' || c == 'b')).then(|| (&s[..s.len() - 1], c))
}

/// The `.csv` files of `dir`, sorted by stem.
fn csv_files(dir: &Path) -> Result<Vec<PathBuf>, CampaignError> {
    let entries = std::fs::read_dir(dir).map_err(|e| {
        CampaignError::Input(format!(
            "cannot list the record directory `{}`: {e}",
            dir.display()
        ))
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort_by_key(|p| stem(p));
    Ok(files)
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}

/// The component files one item of a set names (see the module docs).
fn item_files(item: &str, dir: Option<&Path>) -> Result<Vec<PathBuf>, CampaignError> {
    let as_path = Path::new(item);
    if as_path.is_dir() {
        let files = csv_files(as_path)?;
        if files.is_empty() {
            return Err(CampaignError::Input(format!(
                "record directory `{item}` has no .csv records"
            )));
        }
        return Ok(files);
    }
    if item.contains(['*', '?']) {
        let d = ground_motion::records_directory(dir)
            .map_err(|e| CampaignError::Input(e.to_string()))?;
        let files: Vec<PathBuf> = csv_files(&d)?
            .into_iter()
            .filter(|p| {
                let s = stem(p);
                glob_match(item, &s)
                    || glob_match(item, short_name(&s))
                    || pair_key(&s).is_some_and(|(id, _)| glob_match(item, id))
            })
            .collect();
        if files.is_empty() {
            return Err(CampaignError::Input(format!(
                "no record matches `{item}` in `{}`",
                d.display()
            )));
        }
        return Ok(files);
    }
    ground_motion::resolve(item, dir).map_err(|e| CampaignError::Input(e.to_string()))
}

/// Resolves the items of a set into component files (each once, in stem order) and
/// groups them into records for a `dimension`-D model.
pub fn resolve_set(
    items: &[String],
    dir: Option<&Path>,
    dimension: usize,
) -> Result<Vec<(String, Vec<PathBuf>)>, CampaignError> {
    if items.is_empty() {
        return Err(CampaignError::Input("the record set is empty".into()));
    }
    let mut files: BTreeMap<String, PathBuf> = BTreeMap::new();
    for item in items {
        for f in item_files(item, dir)? {
            files.entry(stem(&f)).or_insert(f);
        }
    }
    if dimension == 2 {
        return singles(files);
    }
    pairs(files)
}

/// 2-D: every component is a record, named by its short name (the stem if two share
/// one).
fn singles(files: BTreeMap<String, PathBuf>) -> Result<Vec<(String, Vec<PathBuf>)>, CampaignError> {
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for s in files.keys() {
        *seen.entry(short_name(s)).or_default() += 1;
    }
    Ok(files
        .iter()
        .map(|(s, p)| {
            let id = if seen[short_name(s)] == 1 {
                short_name(s)
            } else {
                s
            };
            (id.to_string(), vec![p.clone()])
        })
        .collect())
}

/// 3-D: components grouped into pairs `a` + `b`; an unpaired or unnamed component is an
/// error that names it.
fn pairs(files: BTreeMap<String, PathBuf>) -> Result<Vec<(String, Vec<PathBuf>)>, CampaignError> {
    let mut groups: BTreeMap<String, [Option<PathBuf>; 2]> = BTreeMap::new();
    for (s, p) in &files {
        let Some((id, c)) = pair_key(s) else {
            return Err(CampaignError::Input(format!(
                "record `{s}`: a 3-D model takes pairs of components named `<record>a…` and \
                 `<record>b…` (as FF01a_NORTHR_MUL009, FF01b_NORTHR_MUL279); this name \
                 does not end its first part in `a` or `b`"
            )));
        };
        let slot = &mut groups.entry(id.to_string()).or_default()[usize::from(c == 'b')];
        if let Some(old) = slot {
            return Err(CampaignError::Input(format!(
                "record {id}: two `{c}` components, `{}` and `{s}`",
                stem(old)
            )));
        }
        *slot = Some(p.clone());
    }
    let unpaired: Vec<String> = groups
        .iter()
        .filter(|(_, g)| g.iter().any(Option::is_none))
        .map(|(id, g)| {
            let have = g.iter().flatten().map(|p| stem(p)).collect::<String>();
            let missing = if g[0].is_none() { 'a' } else { 'b' };
            format!("{id} (have `{have}`, component {missing} missing)")
        })
        .collect();
    if !unpaired.is_empty() {
        return Err(CampaignError::Input(format!(
            "a 3-D model takes both horizontal components of each record; unpaired: {}",
            unpaired.join(", ")
        )));
    }
    Ok(groups
        .into_iter()
        .map(|(id, g)| (id, g.into_iter().flatten().collect()))
        .collect())
}

/// Resolves and reads a set (see [`resolve_set`]).
pub fn load_set(
    items: &[String],
    dir: Option<&Path>,
    dimension: usize,
) -> Result<Vec<Record>, CampaignError> {
    resolve_set(items, dir, dimension)?
        .into_iter()
        .map(|(id, paths)| {
            let components = paths
                .iter()
                .map(|p| GroundMotion::read(p).map_err(|e| CampaignError::Input(e.to_string())))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(Record { id, components })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_matches_whole_names_only() {
        assert!(glob_match("FF0*", "FF01"));
        assert!(glob_match("FF1?", "FF12"));
        assert!(!glob_match("FF1?", "FF123"));
        assert!(glob_match("*a", "FF01a"));
        assert!(!glob_match("*a", "FF01b"));
        assert!(glob_match("F*1*b", "FF01b"));
        assert!(glob_match("*", ""));
        assert!(!glob_match("?", ""));
    }

    #[test]
    fn pair_keys_split_the_component_letter() {
        assert_eq!(pair_key("FF01a_NORTHR_MUL009"), Some(("FF01", 'a')));
        assert_eq!(pair_key("FF22b_FRIULI_A-TMZ270"), Some(("FF22", 'b')));
        assert_eq!(pair_key("elcentro_ns"), None);
        assert_eq!(pair_key("b"), None);
    }

    #[test]
    fn sets_resolve_into_pairs_or_singles() {
        let items = ["FF01".to_string(), "FF02".into()];
        let p = resolve_set(&items, None, 3).unwrap();
        let ids: Vec<&str> = p.iter().map(|(i, _)| i.as_str()).collect();
        assert_eq!(ids, ["FF01", "FF02"]);
        assert!(p.iter().all(|(_, f)| f.len() == 2));
        let s = resolve_set(&["FF1?".into()], None, 2).unwrap();
        assert_eq!(s.len(), 20);
        assert_eq!(s[0].0, "FF10a");
        assert_eq!(resolve_set(&["*".into()], None, 3).unwrap().len(), 22);
    }

    #[test]
    fn bad_sets_name_the_problem() {
        let e = resolve_set(&["FF01a".into(), "FF02".into()], None, 3)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unpaired: FF01") && e.contains("component b missing"),
            "{e}"
        );
        let e = resolve_set(&["FF99".into()], None, 3)
            .unwrap_err()
            .to_string();
        assert!(e.contains("FF99"), "{e}");
        let e = resolve_set(&["XX*".into()], None, 2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no record matches `XX*`"), "{e}");
        let e = resolve_set(&[], None, 2).unwrap_err().to_string();
        assert!(e.contains("empty"), "{e}");
    }
}
