//! `lrb plot`: one column of a CSV file against another as an SVG figure — by default
//! `F` against `u`, the hysteresis of an `lrb run` output. Any CSV with a header row of
//! names works (`lrb thesis`, `lrb building`, `lrb ida` tables); lines starting with `#`
//! are skipped, except the `# units: …` line, which labels the axes of the `lrb run`
//! columns with their units (`docs/outputs.md`). An empty cell breaks the curve.

use std::path::{Path, PathBuf};

use clap::Args;
use plotters::chart::SeriesLabelPosition;

use crate::history::cells;
use crate::plot::{COLORS, Panel, PanelOptions, Series, render_svg};
use crate::{CliResult, Progress};

/// Arguments of `lrb plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// CSV file with a header row naming its columns (e.g. the output of `lrb run`).
    #[arg(value_name = "FILE.csv")]
    pub csv: PathBuf,
    /// Column on the x axis.
    #[arg(long, value_name = "COLUMN", default_value = "u")]
    pub x: String,
    /// Column on the y axis.
    #[arg(long, value_name = "COLUMN", default_value = "F")]
    pub y: String,
    /// Output SVG (default: the CSV's path with the extension `.svg`).
    #[arg(long, value_name = "FILE.svg")]
    pub out: Option<PathBuf>,
    /// Figure title (default: the CSV's file name).
    #[arg(long)]
    pub title: Option<String>,
}

/// The columns a file's `# units: force=F length=L time=s` line gives units to: those of
/// `lrb run` and `lrb thesis` (`docs/outputs.md`), by dimension.
fn unit_of(column: &str, force: &str, length: &str) -> Option<String> {
    Some(match column {
        "u" | "w" | "s" | "v" | "z" => length.to_string(),
        "F" | "P" | "F_L" => force.to_string(),
        "K_uu" | "K_uw" | "K_wu" | "K_ww" | "dF_du_P" => format!("{force}/{length}"),
        "M" => format!("{force}·{length}"),
        "theta" => "rad".into(),
        "t" => "s".into(),
        "T_L" => "°C".into(),
        _ => return None,
    })
}

/// A parsed CSV: `(force, length)` of its units line, the header, the rows' cells.
struct Table {
    units: Option<(String, String)>,
    header: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

/// Parses CSV text (`name` labels errors).
fn parse(text: &str, name: &str) -> CliResult<Table> {
    let mut units = None;
    let mut lines = text
        .strip_prefix('\u{feff}')
        .unwrap_or(text)
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty())
        .filter(|(_, l)| match l.strip_prefix("# units:") {
            Some(rest) => {
                let field = |k: &str| {
                    rest.split_whitespace()
                        .find_map(|kv| kv.strip_prefix(k))
                        .map(String::from)
                };
                units = field("force=").zip(field("length="));
                false
            }
            None => !l.starts_with('#'),
        });
    let (_, header) = lines
        .next()
        .ok_or_else(|| format!("{name}: no header row (a CSV with named columns is expected)"))?;
    let header = cells(header).into_iter().map(String::from).collect();
    let rows = lines
        .map(|(n, l)| (n, cells(l).into_iter().map(String::from).collect()))
        .collect();
    Ok(Table {
        units,
        header,
        rows,
    })
}

impl Table {
    fn column(&self, name: &str, file: &str) -> CliResult<usize> {
        self.header.iter().position(|h| h == name).ok_or_else(|| {
            format!(
                "{file}: no column `{name}`; columns: {}",
                self.header.join(", ")
            )
        })
    }

    /// The axis label of a column: its name and, when known, its unit.
    fn label(&self, name: &str) -> String {
        match self.units.as_ref().and_then(|(f, l)| unit_of(name, f, l)) {
            Some(u) => format!("{name} [{u}]"),
            None => name.to_string(),
        }
    }
}

/// The curves of `y` against `x`: one per run of rows with both cells numeric (an empty
/// cell, e.g. a non-finite value, ends a curve); an unreadable cell is an error.
fn curves(t: &Table, ix: usize, iy: usize, file: &str) -> CliResult<Vec<Vec<(f64, f64)>>> {
    let mut out = vec![Vec::new()];
    for (line, row) in &t.rows {
        let value = |i: usize| -> CliResult<Option<f64>> {
            let cell = row.get(i).map_or("", String::as_str);
            if cell.is_empty() {
                return Ok(None);
            }
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(format!(
                    "{file} line {line}, column {} (`{}`): `{cell}` is not a finite number",
                    i + 1,
                    t.header[i]
                )),
            }
        };
        match (value(ix)?, value(iy)?) {
            (Some(x), Some(y)) => out.last_mut().map_or((), |c| c.push((x, y))),
            _ => out.push(Vec::new()),
        }
    }
    out.retain(|c| !c.is_empty());
    if out.is_empty() {
        return Err(format!(
            "{file}: no row has numbers in both `{}` and `{}`",
            t.header[ix], t.header[iy]
        ));
    }
    Ok(out)
}

/// The SVG of column `y` against column `x` of CSV `text` (`file` labels errors).
pub fn figure(text: &str, file: &str, x: &str, y: &str, title: &str) -> CliResult<String> {
    let t = parse(text, file)?;
    let (ix, iy) = (t.column(x, file)?, t.column(y, file)?);
    let series = curves(&t, ix, iy, file)?
        .into_iter()
        .map(|points| Series {
            label: String::new(),
            color: COLORS[1],
            points,
        })
        .collect();
    let panel = Panel {
        title: title.to_string(),
        x_label: t.label(x),
        y_label: t.label(y),
        series,
        markers: Vec::new(),
        legend: SeriesLabelPosition::UpperLeft,
        options: PanelOptions::default(),
    };
    render_svg(None, &[panel], (1, 1), (900, 650))
}

/// Runs `lrb plot`.
pub fn run(args: &PlotArgs, progress: Progress) -> CliResult<()> {
    let file = args.csv.display().to_string();
    let text =
        std::fs::read_to_string(&args.csv).map_err(|e| format!("cannot read `{file}`: {e}"))?;
    let title = args.title.clone().unwrap_or_else(|| {
        args.csv
            .file_name()
            .map_or(file.clone(), |n| n.to_string_lossy().into())
    });
    let svg = figure(&text, &file, &args.x, &args.y, &title)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new(&args.csv).with_extension("svg"));
    std::fs::write(&out, svg).map_err(|e| format!("cannot write `{}`: {e}", out.display()))?;
    progress.say(format!(
        "plot: {} against {} of `{file}` to `{}`",
        args.y,
        args.x,
        out.display()
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const RUN: &str =
        "# units: force=N length=m time=s\nu,w,F,T_L\n0,0,0,\n0.5,0,10,\n,0,,\n1,0,20,\n";

    #[test]
    fn units_line_labels_the_axes() {
        let t = parse(RUN, "r.csv").unwrap();
        assert_eq!(t.label("u"), "u [m]");
        assert_eq!(t.label("F"), "F [N]");
        assert_eq!(t.label("other"), "other");
    }

    #[test]
    fn an_empty_cell_breaks_the_curve() {
        let t = parse(RUN, "r.csv").unwrap();
        let c = curves(&t, 0, 2, "r.csv").unwrap();
        assert_eq!(c, vec![vec![(0.0, 0.0), (0.5, 10.0)], vec![(1.0, 20.0)]]);
    }

    #[test]
    fn errors_name_the_column_and_line() {
        let e = figure(RUN, "r.csv", "u", "nope", "t").unwrap_err();
        assert!(
            e.contains("no column `nope`") && e.contains("u, w, F, T_L"),
            "{e}"
        );
        let e = figure("u,F\n0,x\n", "r.csv", "u", "F", "t").unwrap_err();
        assert!(e.contains("r.csv line 2, column 2 (`F`)"), "{e}");
        let e = figure(RUN, "r.csv", "u", "T_L", "t").unwrap_err();
        assert!(e.contains("no row has numbers"), "{e}");
    }
}
