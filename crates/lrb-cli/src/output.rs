//! The per-step CSV row shared by `lrb run` and the curve files of `lrb thesis`.
//! Numbers are written in their shortest round-trip form (lossless), switching to
//! exponent notation for very small or very large magnitudes. Every file opens with a
//! `# units: …` line (the parameter file's declared units, `docs/outputs.md`).

use lead_rubber::drivers::Record;
use lead_rubber::params::{UNIT_SYSTEMS, UnitSystem};
use lead_rubber::{BearingParams, Step2d};

/// Columns every output row has, in order (the `lrb run` contract).
pub const REQUIRED_COLUMNS: [&str; 14] = [
    "u",
    "w",
    "F",
    "P",
    "theta",
    "s",
    "v",
    "F_L",
    "z",
    "K_uu",
    "K_uw",
    "K_wu",
    "K_ww",
    "iterations",
];

/// Appended diagnostics: end moment `M2/2` (kN·mm), `dF/du|_P` (kN/mm), past the
/// critical point (0/1), local sub-steps, outer (axial-load) iterations (0 when `w` is
/// prescribed), final scaled local residual.
pub const EXTRA_COLUMNS: [&str; 6] = [
    "M",
    "dF_du_P",
    "past_critical",
    "substeps",
    "outer_iterations",
    "residual",
];

/// The `# units: …` line (no newline) of the outputs of `params`: its declared `units`
/// (validated when the parameters were read; kN-mm-s by default).
pub fn units_line(params: &BearingParams) -> String {
    let u = UnitSystem::parse(&params.spec().units).unwrap_or(UNIT_SYSTEMS[0]);
    lrb_solver::output::units_line(u.force, u.length)
}

/// The header line (no newline).
pub fn header() -> String {
    REQUIRED_COLUMNS
        .iter()
        .chain(EXTRA_COLUMNS.iter())
        .copied()
        .collect::<Vec<_>>()
        .join(",")
}

/// Formats a number losslessly and readably; non-finite values become empty cells (the
/// solver's CSV format, shared).
pub use lrb_solver::output::num;

/// Number of columns of a row: [`REQUIRED_COLUMNS`] then [`EXTRA_COLUMNS`].
pub const ROW_LEN: usize = REQUIRED_COLUMNS.len() + EXTRA_COLUMNS.len();

/// The values of one row for a committed step, in column order (counts as exact
/// floats; NaN where there is no tangent): what [`row`] writes, for hosts that want
/// numbers rather than text (the Python package).
pub fn row_values(step: &Step2d, iterations: u32, outer: u32) -> [f64; ROW_LEN] {
    let s = &step.state;
    let (k, kp) = match &step.tangent {
        Some(t) => (
            [t.k[(0, 0)], t.k[(0, 1)], t.k[(1, 0)], t.k[(1, 1)]],
            t.lateral_stiffness_at_constant_axial_load(),
        ),
        None => ([f64::NAN; 4], f64::NAN),
    };
    [
        s.u(),
        s.w(),
        step.forces.shear,
        step.forces.axial,
        s.rotation(),
        s.shear_deformation(),
        s.geometric_shortening(),
        s.lead_force(),
        s.z(),
        k[0],
        k[1],
        k[2],
        k[3],
        f64::from(iterations),
        step.forces.moment,
        kp,
        f64::from(u8::from(step.report.past_critical)),
        f64::from(step.report.substeps),
        f64::from(outer),
        step.report.residual,
    ]
}

/// Columns of [`row_values`] that hold counts (written as integers).
pub const COUNT_COLUMNS: [&str; 4] = [
    "iterations",
    "past_critical",
    "substeps",
    "outer_iterations",
];

/// One row (no newline) for a committed step: `iterations` local Newton iterations in
/// total, `outer` axial-load iterations.
pub fn row(step: &Step2d, iterations: u32, outer: u32) -> String {
    let names = REQUIRED_COLUMNS.iter().chain(EXTRA_COLUMNS.iter());
    let out: Vec<String> = row_values(step, iterations, outer)
        .iter()
        .zip(names)
        .map(|(&v, name)| {
            if COUNT_COLUMNS.contains(name) {
                // Exact: the counts are small integers.
                format!("{}", v as u64)
            } else {
                num(v)
            }
        })
        .collect();
    out.join(",")
}

/// A whole driver record of `params` as CSV text (units line, header and rows).
pub fn records_csv(params: &BearingParams, records: &[Record]) -> String {
    let mut s = units_line(params);
    s.push('\n');
    s.push_str(&header());
    s.push('\n');
    for r in records {
        s.push_str(&row(&r.step, r.local_iterations, r.axial_iterations));
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            1.0,
            -2.5,
            0.1 + 0.2,
            1e-12,
            -3.3e-300,
            1e20,
            123456.789,
        ] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x, "{}", num(x));
        }
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1e-12), "1e-12");
        assert_eq!(num(f64::NAN), "");
    }

    #[test]
    fn header_has_the_required_columns_first() {
        assert!(header().starts_with("u,w,F,P,theta,s,v,F_L,z,K_uu,K_uw,K_wu,K_ww,iterations,"));
    }
}
