//! Reading a deformation history CSV for `lrb run`: a header row naming the columns,
//! then one row per step. Needs `u` and `w` (prescribed shortening, mm) or `P`
//! (prescribed axial compression, kN), and optionally `t` (time, s, non-decreasing: each
//! row's step then takes the time since the row before, which a heated lead core
//! conducts heat over; without it the steps take no time). Other columns are ignored
//! (and not parsed); blank lines and lines starting with `#` are skipped. Errors name the
//! file, line and column.

use std::path::Path;

use clap::ValueEnum;

use crate::CliResult;

/// Which axial quantity a history prescribes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AxialControl {
    /// Vertical shortening `w` (mm, compression positive).
    #[value(name = "w")]
    Shortening,
    /// Axial compression `P` (kN), held by Newton on `w`.
    #[value(name = "P")]
    Force,
}

/// One history row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryRow {
    /// 1-based line number in the file (for error messages).
    pub line: usize,
    /// Lateral deformation `u` (mm).
    pub u: f64,
    /// The prescribed `w` (mm) or `P` (kN), according to [`History::control`].
    pub axial: f64,
    /// The step's time increment (s): the `t` column's increase from the row before
    /// (from `t = 0` for the first row), 0 without a `t` column.
    pub dt: f64,
    /// The row's time (s; 0 without a `t` column).
    pub t: f64,
}

/// A parsed history.
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    /// What the second value of each row prescribes.
    pub control: AxialControl,
    /// The rows, in file order.
    pub rows: Vec<HistoryRow>,
}

/// Splits a CSV line into trimmed cells (surrounding double quotes removed; no quoted
/// commas, which a numeric history never needs).
pub(crate) fn cells(line: &str) -> Vec<&str> {
    line.split(',')
        .map(|c| {
            let c = c.trim();
            c.strip_prefix('"')
                .and_then(|c| c.strip_suffix('"'))
                .unwrap_or(c)
                .trim()
        })
        .collect()
}

/// Reads and parses a history file.
pub fn read(path: &Path, prefer: Option<AxialControl>) -> CliResult<History> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read history file `{}`: {e}", path.display()))?;
    parse(&text, &path.display().to_string(), prefer)
}

/// Parses history text; `name` labels error messages. When the header has both `w` and
/// `P`, `prefer` must say which one drives the element.
pub fn parse(text: &str, name: &str, prefer: Option<AxialControl>) -> CliResult<History> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        });
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| format!("{name}: empty history (expected a header row such as `u,w`)"))?;
    let header = cells(header);
    for (i, h) in header.iter().enumerate() {
        if header[..i].contains(h) {
            return Err(format!(
                "{name} line {header_line}: duplicate column `{h}` in the header"
            ));
        }
    }
    let find = |col: &str| header.iter().position(|h| *h == col);
    let columns = || header.join(", ");
    let iu = find("u").ok_or_else(|| {
        format!(
            "{name} line {header_line}: the header has no `u` column (lateral deformation, mm); columns: {}",
            columns()
        )
    })?;
    let (control, ia) = match (find("w"), find("P"), prefer) {
        (Some(iw), None, None | Some(AxialControl::Shortening)) => (AxialControl::Shortening, iw),
        (None, Some(ip), None | Some(AxialControl::Force)) => (AxialControl::Force, ip),
        (Some(iw), Some(_), Some(AxialControl::Shortening)) => (AxialControl::Shortening, iw),
        (Some(_), Some(ip), Some(AxialControl::Force)) => (AxialControl::Force, ip),
        (Some(_), Some(_), None) => {
            return Err(format!(
                "{name} line {header_line}: the header has both `w` and `P`; choose one with --axial w or --axial P"
            ));
        }
        (None, None, _) => {
            return Err(format!(
                "{name} line {header_line}: the header needs a `w` column (shortening, mm) or a `P` column (axial compression, kN); columns: {}",
                columns()
            ));
        }
        (_, _, Some(c)) => {
            let col = if c == AxialControl::Force { "P" } else { "w" };
            return Err(format!(
                "{name} line {header_line}: --axial {col} given but the header has no `{col}` column; columns: {}",
                columns()
            ));
        }
    };
    let axial_name = header[ia];
    let it = find("t");
    let mut rows: Vec<HistoryRow> = Vec::new();
    for (line, l) in lines {
        let c = cells(l);
        let value = |i: usize, col: &str| -> CliResult<f64> {
            let cell = c.get(i).copied().unwrap_or("");
            if cell.is_empty() {
                return Err(format!(
                    "{name} line {line}, column {} (`{col}`): missing value",
                    i + 1
                ));
            }
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format!(
                    "{name} line {line}, column {} (`{col}`): `{cell}` is not a finite number",
                    i + 1
                )),
            }
        };
        let t = match it {
            Some(i) => value(i, "t")?,
            None => 0.0,
        };
        let t0 = rows.last().map_or(0.0, |r| r.t);
        if t < t0 || (rows.is_empty() && t < 0.0) {
            return Err(format!(
                "{name} line {line}, column {} (`t`): {t} is before the row before ({t0}); \
                 time must start at 0 or later and not decrease",
                it.map_or(0, |i| i + 1)
            ));
        }
        rows.push(HistoryRow {
            line,
            u: value(iu, "u")?,
            axial: value(ia, axial_name)?,
            dt: t - t0,
            t,
        });
    }
    if rows.is_empty() {
        return Err(format!("{name}: the history has a header but no data rows"));
    }
    Ok(History { control, rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_comments_extra_columns_and_quotes() {
        let h = parse(
            "# comment\n\"t\", \"u\",P\n\n0, 1.5, 100\n# x\n1,-2,1e2\n",
            "h",
            None,
        )
        .unwrap();
        assert_eq!(h.control, AxialControl::Force);
        assert_eq!(h.rows.len(), 2);
        assert_eq!(
            (h.rows[1].line, h.rows[1].u, h.rows[1].axial),
            (6, -2.0, 100.0)
        );
    }

    #[test]
    fn reports_line_and_column() {
        let e = parse("u,w\n0,0\n1,abc\n", "h.csv", None).unwrap_err();
        assert!(e.contains("h.csv line 3, column 2 (`w`)"), "{e}");
        let e = parse("u,w\n0\n", "h.csv", None).unwrap_err();
        assert!(e.contains("line 2, column 2"), "{e}");
        let e = parse("u,w\nnan,0\n", "h.csv", None).unwrap_err();
        assert!(e.contains("not a finite number"), "{e}");
    }

    #[test]
    fn header_problems() {
        assert!(
            parse("x,w\n0,0\n", "h", None)
                .unwrap_err()
                .contains("no `u`")
        );
        assert!(
            parse("u,x\n0,0\n", "h", None)
                .unwrap_err()
                .contains("`w` column")
        );
        assert!(
            parse("u,w,P\n0,0,0\n", "h", None)
                .unwrap_err()
                .contains("--axial")
        );
        let h = parse("u,w,P\n0,1,2\n", "h", Some(AxialControl::Force)).unwrap();
        assert_eq!(h.rows[0].axial, 2.0);
        assert!(
            parse("u,w\n", "h", None)
                .unwrap_err()
                .contains("no data rows")
        );
        assert!(
            parse("u,u\n0,0\n", "h", None)
                .unwrap_err()
                .contains("duplicate")
        );
    }
}

/// Where [`drive`] stopped early.
#[derive(Debug)]
pub enum DriveStop<E> {
    /// Row `i` (0-based) did not converge or commit: the element's message.
    Step(usize, String),
    /// The per-row callback failed.
    Sink(E),
}

/// The history loop of `lrb run` (and of every tool that replays a history): drives `el`
/// row by row, rows prescribing `P` held by the outer Newton on `w`
/// ([`lead_rubber::drivers::trial_at_axial_load`]), commits after each row, then calls
/// `on_row(i, el, local_iterations, outer_iterations)`.
pub fn drive<E>(
    el: &mut lead_rubber::BasicElement2d,
    hist: &History,
    mut on_row: impl FnMut(usize, &lead_rubber::BasicElement2d, u32, u32) -> Result<(), E>,
) -> Result<(), DriveStop<E>> {
    let ctl = lead_rubber::drivers::AxialControl::default();
    for (i, row) in hist.rows.iter().enumerate() {
        el.set_time_increment(row.dt);
        let solved = match hist.control {
            AxialControl::Shortening => el
                .set_trial_basic(&lead_rubber::Input2d::new(row.u, row.axial).with_dt(row.dt))
                .map(|s| (s.report.iterations, 0)),
            AxialControl::Force => {
                lead_rubber::drivers::trial_at_axial_load(el, row.u, row.axial, &ctl)
                    .map(|(outer, local)| (local, outer))
            }
        };
        let (local, outer) = solved.map_err(|e| DriveStop::Step(i, e.to_string()))?;
        el.commit().map_err(|e| DriveStop::Step(i, e.to_string()))?;
        on_row(i, el, local, outer).map_err(DriveStop::Sink)?;
    }
    Ok(())
}
