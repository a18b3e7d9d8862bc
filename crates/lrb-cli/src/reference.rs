//! The thesis's reference critical points (Lalwani 2017, Tables 5-1 and 5-2), in one
//! place: the data file `docs/data/thesis-critical-points.csv`, compiled in with
//! `include_str!`. The `lrb thesis` printout and the CLI tests read it here; the core's
//! thesis test and `ffi/opensees/compare.py` read the same file, so the numbers cannot
//! drift apart.

use std::sync::LazyLock;

/// The two thesis specimens.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Specimen {
    /// Elastomeric bearing of Table 3-1 (preset `thesis-elastomeric`).
    Elastomeric,
    /// Lead-rubber bearing of Table 4-1 (preset `thesis-lrb`).
    Lrb,
}

impl Specimen {
    /// Both specimens, in the order of the outputs.
    pub const ALL: [Specimen; 2] = [Specimen::Elastomeric, Specimen::Lrb];

    /// Short name used in file names and in the `model` column of `critical_points.csv`.
    pub fn key(self) -> &'static str {
        match self {
            Specimen::Elastomeric => "elastomeric",
            Specimen::Lrb => "lrb",
        }
    }

    /// The core preset that models this specimen.
    pub fn preset(self) -> &'static str {
        match self {
            Specimen::Elastomeric => "thesis-elastomeric",
            Specimen::Lrb => "thesis-lrb",
        }
    }

    /// The specimen modelled by a core preset, if any.
    pub fn from_preset(preset: &str) -> Option<Specimen> {
        Specimen::ALL.into_iter().find(|s| s.preset() == preset)
    }

    /// Human-readable title for plots.
    pub fn title(self) -> &'static str {
        match self {
            Specimen::Elastomeric => "Elastomeric bearing (thesis Table 3-1)",
            Specimen::Lrb => "Lead-rubber bearing (thesis Table 4-1)",
        }
    }
}

/// A critical point `(F_cr kN, u_cr mm)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Critical shear force (kN).
    pub force: f64,
    /// Critical lateral displacement (mm).
    pub u: f64,
}

/// One row of the reference table: a specimen at one axial load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Which specimen.
    pub specimen: Specimen,
    /// Constant axial compression (kN).
    pub p: f64,
    /// Experimental critical point, where the thesis reports one.
    pub experiment: Option<Point>,
    /// The thesis model's critical point (`None` at P = 0: none up to 150 mm).
    pub thesis_model: Option<Point>,
}

/// The thesis's critical-point tables as committed: comment lines (`#`), a header, then
/// one row per specimen (named by its core preset) and axial load.
pub const THESIS_TABLE_CSV: &str = include_str!("../../../docs/data/thesis-critical-points.csv");

/// The header line the table must have.
const HEADER: &str = "preset,P_kN,experiment_Fcr_kN,experiment_ucr_mm,model_Fcr_kN,model_ucr_mm";

/// Parses the table format of [`THESIS_TABLE_CSV`]. A point is either both cells empty (none
/// reported) or both numbers.
pub fn parse_table(text: &str) -> Result<Vec<Reference>, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    match lines.next() {
        Some((_, h)) if h.trim() == HEADER => {}
        other => return Err(format!("expected the header {HEADER:?}, found {other:?}")),
    }
    let mut out = Vec::new();
    for (i, line) in lines {
        let at = |msg: String| format!("line {}: {msg}: {line:?}", i + 1);
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != 6 {
            return Err(at(format!("{} cells instead of 6", cells.len())));
        }
        let specimen = Specimen::from_preset(cells[0])
            .ok_or_else(|| at(format!("unknown preset {:?}", cells[0])))?;
        let number = |c: &str| c.parse::<f64>().map_err(|e| at(format!("{c:?}: {e}")));
        let point = |f: &str, u: &str| -> Result<Option<Point>, String> {
            match (f.is_empty(), u.is_empty()) {
                (true, true) => Ok(None),
                (false, false) => Ok(Some(Point {
                    force: number(f)?,
                    u: number(u)?,
                })),
                _ => Err(at("a point needs both Fcr and ucr, or neither".into())),
            }
        };
        out.push(Reference {
            specimen,
            p: number(cells[1])?,
            experiment: point(cells[2], cells[3])?,
            thesis_model: point(cells[4], cells[5])?,
        });
    }
    Ok(out)
}

/// Thesis Tables 5-1 (elastomeric) and 5-2 (LRB) from [`THESIS_TABLE_CSV`]: one row per
/// specimen and axial load of [`lead_rubber::drivers::THESIS_AXIAL_LOADS`], in that order.
pub fn thesis_critical_points() -> &'static [Reference] {
    static TABLE: LazyLock<Vec<Reference>> = LazyLock::new(|| {
        parse_table(THESIS_TABLE_CSV)
            .unwrap_or_else(|e| panic!("docs/data/thesis-critical-points.csv: {e}"))
    });
    &TABLE
}

/// The reference row of `specimen` at axial load `p` (kN), if the thesis has one.
pub fn lookup(specimen: Specimen, p: f64) -> Option<&'static Reference> {
    thesis_critical_points()
        .iter()
        .find(|r| r.specimen == specimen && r.p == p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_has_one_row_per_specimen_and_thesis_load_in_order() {
        let table = thesis_critical_points();
        let expected: Vec<(Specimen, f64)> = Specimen::ALL
            .into_iter()
            .flat_map(|s| lead_rubber::drivers::THESIS_AXIAL_LOADS.map(|p| (s, p)))
            .collect();
        let got: Vec<(Specimen, f64)> = table.iter().map(|r| (r.specimen, r.p)).collect();
        assert_eq!(got, expected);
        // Spot checks against the printed tables.
        let pt = |force, u| Some(Point { force, u });
        let e268 = lookup(Specimen::Elastomeric, 268.0).unwrap();
        assert_eq!(
            (e268.experiment, e268.thesis_model),
            (pt(7.0, 74.0), pt(7.7, 70.0))
        );
        let l356 = lookup(Specimen::Lrb, 356.0).unwrap();
        assert_eq!(
            (l356.experiment, l356.thesis_model),
            (pt(12.0, 35.0), pt(10.8, 61.0))
        );
        assert_eq!(lookup(Specimen::Lrb, 89.0).unwrap().experiment, None);
    }

    #[test]
    fn malformed_tables_are_reported_with_their_line() {
        assert!(parse_table("a,b\n").unwrap_err().contains("header"));
        let bad = format!("# c\n{HEADER}\nthesis-lrb,89,,,31.2\n");
        assert!(parse_table(&bad).unwrap_err().contains("line 3"));
        let half = format!("{HEADER}\nthesis-lrb,89,1.0,,31.2,145\n");
        assert!(parse_table(&half).unwrap_err().contains("both"));
        let preset = format!("{HEADER}\nlrb,89,,,31.2,145\n");
        assert!(parse_table(&preset).unwrap_err().contains("unknown preset"));
    }

    #[test]
    fn table_covers_every_thesis_load_for_both_specimens() {
        for s in Specimen::ALL {
            for p in lead_rubber::drivers::THESIS_AXIAL_LOADS {
                let r = lookup(s, p).expect("row present");
                assert_eq!(r.thesis_model.is_none(), p == 0.0);
            }
        }
    }
}
