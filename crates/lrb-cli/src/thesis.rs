//! `lrb thesis`: the thesis simulations (docs/validation.md §1). Monotonic sweeps of both
//! specimens at every thesis axial load, the LRB cyclic runs of §5.3.3, one CSV per
//! curve, `critical_points.csv`, SVG figures, and a table of our critical points beside
//! the thesis model and the experiments ([`crate::reference`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use clap::Args;
use lead_rubber::BearingParams;
use lead_rubber::drivers::{
    AxialControl, CriticalPoint, Record, THESIS_AXIAL_LOADS, THESIS_CYCLIC_RUNS, cyclic_path,
    monotonic_sweep, run_at_axial_load,
};
use plotters::chart::SeriesLabelPosition;

use crate::output::{num, records_csv};
use crate::plot::{COLORS, Marker, Markers, Panel, PanelOptions, Series, render_svg};
use crate::reference::{Specimen, lookup};
use crate::{CliResult, Progress, print_stdout};

/// Arguments of `lrb thesis`.
#[derive(Debug, Args)]
pub struct ThesisArgs {
    /// Output directory (created if missing; existing files are overwritten).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// End of the monotonic sweeps (mm).
pub const U_MAX: f64 = 150.0;
/// Displacement step of all runs (mm).
pub const DU: f64 = 1.0;
/// Cycles per amplitude of the cyclic runs.
pub const CYCLES: u32 = 2;

/// Exact header of `critical_points.csv`.
pub const CRITICAL_POINTS_HEADER: &str = "model,P_kN,Fcr_kN,ucr_mm";

/// One monotonic sweep at constant axial load.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Axial load (kN).
    pub p: f64,
    /// Committed points, `u = 0 … U_MAX`.
    pub records: Vec<Record>,
    /// Where `dF/du|_P` changes sign, if it does.
    pub critical: Option<CriticalPoint>,
}

/// File-name tag of an axial load: `P178`, `P12.5`.
pub fn load_tag(p: f64) -> String {
    format!("P{}", num(p))
}

/// Legend label of an axial load.
pub fn load_label(p: f64) -> String {
    format!("P = {} kN", num(p))
}

fn write_file(dir: &Path, name: &str, text: &str, written: &mut Vec<String>) -> CliResult<()> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
    written.push(name.to_string());
    Ok(())
}

fn preset(s: Specimen) -> CliResult<Arc<BearingParams>> {
    BearingParams::preset(s.preset())
        .map(Arc::new)
        .map_err(|e| e.to_string())
}

/// Runs `lrb thesis`.
pub fn run(args: &ThesisArgs, progress: Progress) -> CliResult<()> {
    let t0 = Instant::now();
    let dir = &args.out;
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create output directory `{}`: {e}", dir.display()))?;
    let mut written = Vec::new();

    let mut sweeps: Vec<(Specimen, Vec<Sweep>)> = Vec::new();
    for specimen in Specimen::ALL {
        let params = preset(specimen)?;
        write_file(
            dir,
            &format!("params_{}.toml", specimen.preset()),
            &params.to_toml_string(),
            &mut written,
        )?;
        let mut runs = Vec::new();
        for p in THESIS_AXIAL_LOADS {
            let (records, critical) = monotonic_sweep(&params, p, U_MAX, DU)
                .map_err(|e| format!("monotonic {} run at P = {p} kN: {e}", specimen.key()))?;
            write_file(
                dir,
                &format!("monotonic_{}_{}.csv", specimen.key(), load_tag(p)),
                &records_csv(&params, &records),
                &mut written,
            )?;
            progress.say(format!(
                "thesis: monotonic {:<11} P = {p:>3} kN: {} points, {}",
                specimen.key(),
                records.len(),
                critical.map_or("no critical point".to_string(), |c| format!(
                    "critical point F = {:.3} kN at u = {:.2} mm",
                    c.force, c.u
                ))
            ));
            runs.push(Sweep {
                p,
                records,
                critical,
            });
        }
        sweeps.push((specimen, runs));
    }

    let lrb = preset(Specimen::Lrb)?;
    let mut cyclic = Vec::new();
    for (p, amplitude) in THESIS_CYCLIC_RUNS {
        let path = cyclic_path(&[amplitude], CYCLES, DU);
        let records = run_at_axial_load(&lrb, p, &path, &AxialControl::default())
            .map_err(|e| format!("cyclic lrb run at P = {p} kN, amplitude {amplitude} mm: {e}"))?;
        write_file(
            dir,
            &format!("cyclic_lrb_{}.csv", load_tag(p)),
            &records_csv(&lrb, &records),
            &mut written,
        )?;
        progress.say(format!(
            "thesis: cyclic lrb P = {p} kN, +/-{amplitude} mm: {} points",
            records.len()
        ));
        cyclic.push((p, amplitude, records));
    }

    write_file(
        dir,
        "critical_points.csv",
        &critical_points_csv(&sweeps),
        &mut written,
    )?;
    for (specimen, runs) in &sweeps {
        write_file(
            dir,
            &format!("monotonic_{}.svg", specimen.key()),
            &force_figure(*specimen, runs)?,
            &mut written,
        )?;
        write_file(
            dir,
            &format!("shortening_{}.svg", specimen.key()),
            &shortening_figure(*specimen, runs)?,
            &mut written,
        )?;
    }
    write_file(
        dir,
        "cyclic_lrb.svg",
        &cyclic_figure(&cyclic)?,
        &mut written,
    )?;

    print_stdout(&comparison_table(&sweeps))?;
    progress.say(format!(
        "thesis: wrote {} files to {} in {:.2} s",
        written.len(),
        dir.display(),
        t0.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// `critical_points.csv`: one row per specimen and load, empty cells where there is no
/// critical point.
pub fn critical_points_csv(sweeps: &[(Specimen, Vec<Sweep>)]) -> String {
    let units = lrb_solver::output::units_line("kN", "mm");
    let mut s = format!("{units}\n{CRITICAL_POINTS_HEADER}\n");
    for (specimen, runs) in sweeps {
        for r in runs {
            let (f, u) = r.critical.map_or((String::new(), String::new()), |c| {
                (format!("{:.4}", c.force), format!("{:.4}", c.u))
            });
            let _ = writeln!(s, "{},{},{f},{u}", specimen.key(), num(r.p));
        }
    }
    s
}

fn cell(v: Option<f64>, width: usize, prec: usize) -> String {
    match v {
        Some(v) => format!("{v:>width$.prec$}"),
        None => format!("{:>width$}", "-"),
    }
}

fn percent(ours: Option<f64>, reference: Option<f64>) -> Option<f64> {
    Some(100.0 * (ours? - reference?) / reference?)
}

/// The stdout table: ours, the thesis model (with our % difference) and the experiment.
pub fn comparison_table(sweeps: &[(Specimen, Vec<Sweep>)]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Critical points at constant P, u = 0 -> {U_MAX} mm in {DU} mm steps \
         (ours: sign change of dF/du|P, interpolated; thesis: Tables 5-1, 5-2)"
    );
    let groups = format!(
        "{:<12} {:>6} | {:^18} | {:^18} | {:^15} | {:^18}",
        "", "", "ours", "thesis model", "ours vs model", "experiment"
    );
    let _ = writeln!(s, "{}", groups.trim_end());
    let _ = writeln!(
        s,
        "{:<12} {:>6} | {:>9} {:>8} | {:>9} {:>8} | {:>7} {:>7} | {:>9} {:>8}",
        "model",
        "P [kN]",
        "Fcr [kN]",
        "ucr [mm]",
        "Fcr [kN]",
        "ucr [mm]",
        "dF [%]",
        "du [%]",
        "Fcr [kN]",
        "ucr [mm]"
    );
    let _ = writeln!(s, "{}", "-".repeat(105));
    for (specimen, runs) in sweeps {
        for r in runs {
            let reference = lookup(*specimen, r.p);
            let model = reference.and_then(|x| x.thesis_model);
            let exp = reference.and_then(|x| x.experiment);
            let (of, ou) = (r.critical.map(|c| c.force), r.critical.map(|c| c.u));
            let (mf, mu) = (model.map(|c| c.force), model.map(|c| c.u));
            let _ = writeln!(
                s,
                "{:<12} {:>6} | {} {} | {} {} | {} {} | {} {}",
                specimen.key(),
                num(r.p),
                cell(of, 9, 3),
                cell(ou, 8, 2),
                cell(mf, 9, 1),
                cell(mu, 8, 0),
                cell(percent(of, mf), 7, 1),
                cell(percent(ou, mu), 7, 1),
                cell(exp.map(|c| c.force), 9, 1),
                cell(exp.map(|c| c.u), 8, 0),
            );
        }
    }
    s
}

fn curve(records: &[Record], y: impl Fn(&Record) -> f64) -> Vec<(f64, f64)> {
    records.iter().map(|r| (r.step.state.u(), y(r))).collect()
}

/// Force–displacement figure of one specimen: every load level, our critical points
/// (circles), the thesis model's (crosses) and the experiments' (triangles).
pub fn force_figure(specimen: Specimen, runs: &[Sweep]) -> CliResult<String> {
    let mut ours = Vec::new();
    let mut model = Vec::new();
    let mut exp = Vec::new();
    let mut series = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        series.push(Series {
            label: load_label(r.p),
            color,
            points: curve(&r.records, |x| x.step.forces.shear),
        });
        if let Some(c) = r.critical {
            ours.push((c.u, c.force, color));
        }
        if let Some(reference) = lookup(specimen, r.p) {
            if let Some(c) = reference.thesis_model {
                model.push((c.u, c.force, color));
            }
            if let Some(c) = reference.experiment {
                exp.push((c.u, c.force, color));
            }
        }
    }
    let panel = Panel {
        title: format!("{}: monotonic push at constant P", specimen.title()),
        x_label: "u [mm]".into(),
        y_label: "F [kN]".into(),
        series,
        markers: vec![
            Markers {
                label: "critical point (this model)".into(),
                marker: Marker::Circle,
                points: ours,
            },
            Markers {
                label: "critical point (thesis model)".into(),
                marker: Marker::Cross,
                points: model,
            },
            Markers {
                label: "critical point (experiment)".into(),
                marker: Marker::Triangle,
                points: exp,
            },
        ],
        legend: SeriesLabelPosition::LowerLeft,
        options: PanelOptions::default(),
    };
    render_svg(None, &[panel], (1, 1), (900, 620))
}

/// Vertical shortening `w` against `u` of the monotonic sweeps of one specimen.
pub fn shortening_figure(specimen: Specimen, runs: &[Sweep]) -> CliResult<String> {
    let series = runs
        .iter()
        .enumerate()
        .map(|(i, r)| Series {
            label: load_label(r.p),
            color: COLORS[i % COLORS.len()],
            points: curve(&r.records, |x| x.step.state.w()),
        })
        .collect();
    let panel = Panel {
        title: format!("{}: vertical shortening at constant P", specimen.title()),
        x_label: "u [mm]".into(),
        y_label: "w [mm] (shortening)".into(),
        series,
        markers: Vec::new(),
        legend: SeriesLabelPosition::UpperLeft,
        options: PanelOptions::default(),
    };
    render_svg(None, &[panel], (1, 1), (900, 620))
}

/// The LRB cyclic loops of thesis §5.3.3, one panel per axial load.
pub fn cyclic_figure(runs: &[(f64, f64, Vec<Record>)]) -> CliResult<String> {
    let panels: Vec<Panel> = runs
        .iter()
        .enumerate()
        .map(|(i, (p, a, records))| Panel {
            title: format!("P = {} kN, amplitude {} mm", num(*p), num(*a)),
            x_label: "u [mm]".into(),
            y_label: "F [kN]".into(),
            series: vec![Series {
                label: load_label(*p),
                color: COLORS[(i + 2) % COLORS.len()],
                points: curve(records, |x| x.step.forces.shear),
            }],
            markers: Vec::new(),
            legend: SeriesLabelPosition::UpperLeft,
            options: PanelOptions::default(),
        })
        .collect();
    render_svg(
        Some("Lead-rubber bearing: cyclic loops at constant P (2 cycles, thesis 5.3.3)"),
        &panels,
        (1, panels.len().max(1)),
        (1500, 540),
    )
}
