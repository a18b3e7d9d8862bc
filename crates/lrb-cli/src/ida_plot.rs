//! The figures of `lrb ida`: IDA curves (intensity vs peak isolator displacement and vs
//! peak storey drift, one line per record, collapses and numerical failures marked) and
//! the collapse fragility (fitted lognormal and the records' collapse intensities).
//! Each curve carries its record's name: in the legend for up to [`LEGEND_RECORDS`]
//! records, else at the curve's end.

use lrb_campaign::fragility::normal_cdf;
use lrb_campaign::report::{Policy, fragility, record_outcomes};
use lrb_campaign::store::{Meta, RunRow, Status};
use plotters::chart::SeriesLabelPosition;

use crate::CliResult;
use crate::plot::{COLORS, Marker, Markers, Panel, PanelOptions, Series, render_svg};

/// Up to this many records the IDA curves are named in a legend: one colour each (the
/// colours then repeat, and a legend would name two curves alike); beyond it each name
/// is written at its curve's end instead.
pub const LEGEND_RECORDS: usize = COLORS.len();

/// One record's runs, sorted by level.
fn records(rows: &[RunRow]) -> Vec<Vec<&RunRow>> {
    let mut out: Vec<Vec<&RunRow>> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|v| v[0].record == r.record) {
            Some(v) => v.push(r),
            None => out.push(vec![r]),
        }
    }
    for v in &mut out {
        v.sort_by(|a, b| a.im.total_cmp(&b.im));
    }
    out
}

/// One IDA panel: `edp(run)` on x, the level on y.
fn ida_panel(
    im_label: &str,
    rows: &[RunRow],
    x_label: &str,
    edp: &dyn Fn(&RunRow) -> f64,
) -> Panel {
    let mut series = Vec::new();
    let mut collapsed = Vec::new();
    let mut failed = Vec::new();
    let mut truncated = Vec::new();
    let records = records(rows);
    for (i, runs) in records.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        // The curve: survived runs up to the first non-surviving one, which ends it.
        let mut points = Vec::new();
        for r in runs {
            points.push((edp(r), r.im));
            match r.status {
                Status::Survived => continue,
                Status::Collapsed => collapsed.push((edp(r), r.im, color)),
                Status::NoConvergence => failed.push((edp(r), r.im, color)),
                Status::Truncated => truncated.push((edp(r), r.im, color)),
            }
            break;
        }
        series.push(Series {
            label: runs[0].record.clone(),
            color,
            points,
        });
    }
    Panel {
        title: format!("IDA curves ({} records)", records.len()),
        x_label: x_label.into(),
        y_label: im_label.into(),
        series,
        markers: vec![
            Markers {
                label: "collapse".into(),
                marker: Marker::Cross,
                points: collapsed,
            },
            Markers {
                label: "no convergence".into(),
                marker: Marker::Triangle,
                points: failed,
            },
            Markers {
                label: "truncated (left the model's range)".into(),
                marker: Marker::Circle,
                points: truncated,
            },
        ],
        legend: SeriesLabelPosition::LowerRight,
        options: PanelOptions {
            end_labels: records.len() > LEGEND_RECORDS,
            ..PanelOptions::default()
        },
    }
}

/// The fragility panel: fitted CDF and the fraction of records collapsed at or below
/// each record's collapse level, on axes from 0 (x: to the highest level run, or twice
/// the fitted median; y: the probability, 0 to 1).
fn fragility_panel(im_label: &str, rows: &[RunRow], policy: Policy) -> Panel {
    let outcomes = record_outcomes(rows, policy);
    let mut levels: Vec<f64> = outcomes
        .iter()
        .filter_map(|o| match o.first_failure {
            Some((im, Status::Collapsed, _)) => Some(im),
            _ => None,
        })
        .collect();
    levels.sort_by(f64::total_cmp);
    let n = outcomes.len().max(1) as f64;
    // One point per distinct level: the fraction of all records collapsed at or below.
    let empirical: Vec<(f64, f64, _)> = levels
        .iter()
        .enumerate()
        .filter(|&(i, x)| levels.get(i + 1) != Some(x))
        .map(|(i, &x)| (x, (i + 1) as f64 / n, COLORS[3]))
        .collect();
    let mut top = rows.iter().map(|r| r.im).fold(0.0, f64::max);
    let mut series = Vec::new();
    let mut title = "collapse fragility: not fitted (fragility.csv says why)".to_string();
    if let Ok(fit) = fragility(&outcomes) {
        top = top.max(2.0 * fit.median);
        title = format!(
            "collapse fragility: median {:.3}, beta {:.3}{}",
            fit.median,
            fit.beta,
            if fit.poorly_determined().is_some() {
                " (poorly determined)"
            } else {
                ""
            }
        );
        series.push(Series {
            label: "lognormal (maximum likelihood)".into(),
            color: COLORS[1],
            points: (1..=200)
                .map(|i| {
                    let x = top * f64::from(i) / 200.0;
                    (x, normal_cdf((x / fit.median).ln() / fit.beta))
                })
                .collect(),
        });
    }
    Panel {
        title,
        x_label: im_label.into(),
        y_label: "P(collapse)".into(),
        series,
        markers: vec![Markers {
            label: "records collapsed at or below (fraction of all)".into(),
            marker: Marker::Circle,
            points: empirical,
        }],
        legend: SeriesLabelPosition::LowerRight,
        options: PanelOptions {
            x_range: Some((0.0, if top > 0.0 { 1.05 * top } else { 1.0 })),
            y_range: Some((0.0, 1.0)),
            end_labels: false,
        },
    }
}

/// `(file name, SVG)` of the figures.
pub fn figures(meta: &Meta, rows: &[RunRow], policy: Policy) -> CliResult<Vec<(String, String)>> {
    let im = meta.im.label();
    let title = format!("{}: {im}", meta.model_name);
    let curves = [
        ida_panel(&im, rows, "peak isolator displacement [mm]", &|r| {
            r.peaks.isolator_displacement
        }),
        ida_panel(&im, rows, "peak storey drift ratio [-]", &|r| {
            r.peaks.storey_drift
        }),
    ];
    Ok(vec![
        (
            "ida-curves.svg".into(),
            render_svg(Some(&title), &curves, (1, 2), (1400, 620))?,
        ),
        (
            "fragility.svg".into(),
            render_svg(
                Some(&title),
                &[fragility_panel(&im, rows, policy)],
                (1, 1),
                (900, 620),
            )?,
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use lrb_campaign::edp::Peaks;

    fn run(record: &str, im: f64, status: Status) -> RunRow {
        RunRow {
            record: record.into(),
            components: record.into(),
            seq: 0,
            im,
            scale: im,
            status,
            ended_by: None,
            end_time: 1.0,
            message: None,
            peaks: Peaks::default(),
            steps: 1,
            iterations: 1,
            cut_steps: 0,
            state_determinations: 1,
            state_determination_time: 0.0,
            wall_time: 0.0,
            model_sha256: String::new(),
            program_version: String::new(),
            limits: Vec::new(),
        }
    }

    /// `n` records, each surviving 0.2 and collapsing at 0.3 + 0.01 i.
    fn campaign(n: usize) -> Vec<RunRow> {
        (0..n)
            .flat_map(|i| {
                let id = format!("FF{:02}", i + 1);
                [
                    run(&id, 0.2, Status::Survived),
                    run(&id, 0.3 + 0.01 * i as f64, Status::Collapsed),
                ]
            })
            .collect()
    }

    /// Each IDA curve is named by its record: in the legend for a few records, at the
    /// curve's end beyond [`LEGEND_RECORDS`].
    #[test]
    fn ida_curves_are_named_by_record() {
        let few = ida_panel("IM", &campaign(3), "x", &|r| r.im);
        let names: Vec<&str> = few.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(names, ["FF01", "FF02", "FF03"]);
        assert!(!few.options.end_labels);
        let many = ida_panel("IM", &campaign(LEGEND_RECORDS + 1), "x", &|r| r.im);
        assert!(many.options.end_labels);
        assert!(many.series.iter().all(|s| !s.label.is_empty()));
    }

    /// The fragility axes start at 0 and hold probabilities 0..1, fitted or not; the
    /// empirical points share one colour (so the legend marker takes it).
    #[test]
    fn fragility_axes_are_clamped_to_probabilities_from_zero() {
        for rows in [campaign(8), vec![run("FF01", 0.2, Status::Survived)]] {
            let p = fragility_panel("IM", &rows, Policy::default());
            let (x0, x1) = p.options.x_range.expect("x range");
            assert_eq!((x0, p.options.y_range), (0.0, Some((0.0, 1.0))));
            let top = rows.iter().map(|r| r.im).fold(0.0, f64::max);
            assert!(x1 >= top, "{x1} < {top}");
            let colors: Vec<_> = p.markers[0].points.iter().map(|m| m.2).collect();
            assert!(colors.iter().all(|&c| c == COLORS[3]));
        }
    }
}
