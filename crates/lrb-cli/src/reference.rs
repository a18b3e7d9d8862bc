//! The thesis's reference critical points (Lalwani 2017, Tables 5-1 and 5-2, restated in
//! MODEL.md §4), in one place: the `lrb thesis` printout and the CLI tests both read
//! this table, so the numbers cannot drift apart.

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

const fn pt(force: f64, u: f64) -> Option<Point> {
    Some(Point { force, u })
}

const fn row(
    specimen: Specimen,
    p: f64,
    experiment: Option<Point>,
    thesis_model: Option<Point>,
) -> Reference {
    Reference {
        specimen,
        p,
        experiment,
        thesis_model,
    }
}

/// Thesis Tables 5-1 (elastomeric) and 5-2 (LRB): one row per specimen and axial load of
/// [`lead_rubber::drivers::THESIS_AXIAL_LOADS`], in that order.
pub const THESIS_CRITICAL_POINTS: [Reference; 10] = {
    use Specimen::{Elastomeric as E, Lrb as L};
    [
        row(E, 0.0, None, None),
        row(E, 89.0, None, pt(25.0, 140.0)),
        row(E, 178.0, pt(14.1, 90.0), pt(14.4, 95.0)),
        row(E, 268.0, pt(7.0, 74.0), pt(7.7, 70.0)),
        row(E, 356.0, pt(2.5, 50.0), pt(2.4, 50.0)),
        row(L, 0.0, None, None),
        row(L, 89.0, None, pt(31.2, 145.0)),
        row(L, 178.0, pt(21.0, 106.0), pt(21.7, 102.0)),
        row(L, 268.0, pt(15.3, 70.0), pt(15.6, 79.0)),
        row(L, 356.0, pt(12.0, 35.0), pt(10.8, 61.0)),
    ]
};

/// The reference row of `specimen` at axial load `p` (kN), if the thesis has one.
pub fn lookup(specimen: Specimen, p: f64) -> Option<&'static Reference> {
    THESIS_CRITICAL_POINTS
        .iter()
        .find(|r| r.specimen == specimen && r.p == p)
}

#[cfg(test)]
mod tests {
    use super::*;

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
