//! `lrb building`: a base-isolated building (model TOML, `lrb-solver`) under a recorded
//! ground motion. Writes the solver's CSV histories, peaks, convergence records and
//! summary, plus SVG figures: bearing hysteresis, orbits (3-D), axial-force histories
//! and base/roof displacement histories. `--repeat N` times the run (median wall time
//! and cost per bearing state determination) for benchmarks.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use lead_rubber::{LimitState, Limits};
use lrb_solver::analysis::Results;
use lrb_solver::ground_motion::{self, G_MM_S2};
use lrb_solver::{Control, Model, RunEnd, RunOptions, SolverChoice, output};
use plotters::chart::SeriesLabelPosition;

use crate::bench::median;
use crate::plot::{COLORS, Panel, PanelOptions, Series, render_svg};
use crate::{CliResult, Progress, print_stdout};

/// Global linear solver (overrides the model file's `analysis.solver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverArg {
    /// Dense up to 40 DOFs, sparse above.
    Auto,
    /// Dense LU.
    Dense,
    /// Sparse LU with the symbolic factorisation reused.
    Sparse,
}

/// Arguments of `lrb building`.
#[derive(Debug, Args)]
pub struct BuildingArgs {
    /// Model file (TOML; bearing parameter files are relative to it).
    #[arg(long, value_name = "FILE.toml")]
    pub model: PathBuf,
    /// Ground motion: a record (`FF01`: components a along X, b along Y), one component
    /// (`FF01a` or `FF01a_NORTHR_MUL009`: along X), or a path to a record CSV. A 2-D
    /// model takes the first component.
    #[arg(long, value_name = "NAME")]
    pub record: String,
    /// Factor on the accelerations, or `p695` for the record's FEMA P695 normalization
    /// factor.
    #[arg(long, value_name = "S", default_value = "1")]
    pub scale: String,
    /// Output directory (created if missing; files are overwritten).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Analyse only the first seconds of the record.
    #[arg(long, allow_negative_numbers = true, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Time step (s); default the model file's, else the record's.
    #[arg(long, allow_negative_numbers = true, value_name = "SECONDS")]
    pub dt: Option<f64>,
    /// Directory record names resolve against. Default: $LRB_GROUND_MOTIONS if set,
    /// else <exe>/../share/lead-rubber/ground-motions (an installed PREFIX/bin/lrb), else
    /// tests/data/ground-motions of the checkout lrb was built from, if it still exists.
    #[arg(long, value_name = "DIR")]
    pub records_dir: Option<PathBuf>,
    /// Global linear solver.
    #[arg(long, value_enum)]
    pub solver: Option<SolverArg>,
    /// Run this many times and report the median wall time and the cost per bearing
    /// state determination (outputs are written once).
    #[arg(long, allow_negative_numbers = true, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeat: u32,
    /// Skip the SVG figures.
    #[arg(long)]
    pub no_plots: bool,
    /// Stop the time history at the first step where any bearing reaches one of these
    /// limit states (comma-separated: `tension`, `cavitation`, `past_critical`,
    /// `shear_rupture`, `displacement_capacity`, `tensile_rupture`, or `any`); the run
    /// then ends normally (exit 0) with the results up to that step.
    #[arg(long, value_name = "STATES", value_parser = limit_states_arg)]
    pub stop_at_limit: Option<Limits>,
}

/// `--stop-at-limit`: a comma-separated list of limit-state names, or `any`.
fn limit_states_arg(s: &str) -> Result<Limits, String> {
    let mut set = Limits::default();
    for name in s.split(',').map(str::trim) {
        if name == "any" {
            LimitState::ALL.iter().for_each(|l| set.set(*l, true));
            continue;
        }
        let l = LimitState::ALL
            .iter()
            .find(|l| l.name() == name)
            .ok_or_else(|| {
                let known: Vec<&str> = LimitState::ALL.iter().map(|l| l.name()).collect();
                format!(
                    "`{name}` is not a limit state (known: {}, or any)",
                    known.join(", ")
                )
            })?;
        set.set(*l, true);
    }
    Ok(set)
}

/// The first bearing of the last recorded step at one of the limit states in `set`.
fn limit_reached(r: &Results, set: Limits) -> Option<(LimitState, String)> {
    let i = r.time.len().checked_sub(1)?;
    r.bearings.iter().find_map(|b| {
        let at = Limits(b.limits.get(i)? & set.0);
        at.iter().next().map(|l| (l, b.label.clone()))
    })
}

fn solver_err(e: lrb_solver::SolverError) -> String {
    e.to_string()
}

/// The run's error; a bearing failure also leaves its reproducer (committed state,
/// trial, parameters) in `DIR/failure.json`.
fn failure(e: lrb_solver::SolverError, dir: &Path) -> String {
    let msg = e.to_string();
    if let Some(json) = e.bearing_failure().and_then(|b| b.reproducer.as_ref()) {
        let path = dir.join("failure.json");
        if std::fs::create_dir_all(dir).is_ok() && std::fs::write(&path, json).is_ok() {
            return format!("{msg} (state written to `{}`)", path.display());
        }
    }
    msg
}

/// The end of a run whose bearing left the model's range (`docs/reliability.md` §2): no
/// analysis can go on, so the run ends there, truncated, like a stop at a limit state
/// (exit code 0, the results up to the last step inside the range, the summary's first
/// line saying that the run is truncated, which bearing, when and why; the reproducer in
/// `DIR/failure.json`; `lrb ida` stores such a run as `truncated`). `None` for any
/// other failure.
fn left_the_range(e: &lrb_solver::SolverError, dir: &Path) -> Option<String> {
    let b = e.bearing_failure().filter(|b| b.out_of_range)?;
    let message = failure(e.clone(), dir);
    Some(format!(
        "stopped at t = {:.3} s, run truncated: bearing {} left the model's range ({message})\n",
        b.time, b.bearing
    ))
}

/// Runs `lrb building`.
pub fn run(args: &BuildingArgs, progress: Progress) -> CliResult<()> {
    crate::params_source::check_model_params(&args.model, progress)?;
    let mut model = Model::from_file(&args.model).map_err(solver_err)?;
    let mut motions =
        ground_motion::load(&args.record, args.records_dir.as_deref()).map_err(solver_err)?;
    let nh = model.dimension - 1;
    if motions.len() > nh {
        progress.say(format!(
            "building: 2-D model, using the first component {} only",
            motions[0].name
        ));
        motions.truncate(nh);
    }
    let scale = match args.scale.as_str() {
        "p695" => motions[0].normalization_factor.ok_or_else(|| {
            format!(
                "--scale p695: record `{}` gives no FEMA P695 normalization factor",
                motions[0].name
            )
        })?,
        s => s
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("--scale `{s}`: expected a number or `p695`"))?,
    };
    let opts = RunOptions {
        scale,
        duration: args.duration,
        dt: args.dt,
        solver: args.solver.map(|s| match s {
            SolverArg::Auto => SolverChoice::Auto,
            SolverArg::Dense => SolverChoice::Dense,
            SolverArg::Sparse => SolverChoice::Sparse,
        }),
        gravity_only: false,
    };
    let names: Vec<&str> = motions.iter().map(|m| m.name.as_str()).collect();
    progress.say(format!(
        "building {}: {}-D, {} DOFs, {} bearings; record {} x {scale}",
        model.name,
        model.dimension,
        model.ndof,
        model.bearings.len(),
        names.join(" + ")
    ));
    let mut walls = Vec::new();
    let mut per_sd = Vec::new();
    let mut results = None;
    let mut stopped = None;
    for rep in 0..args.repeat {
        let mut report = |t: f64, end: f64| {
            if rep == 0 {
                progress.say(format!("building: t = {t:.2} / {end:.2} s"));
            }
        };
        let stop = args.stop_at_limit.unwrap_or_default();
        let mut observer = |r: &Results| match limit_reached(r, stop) {
            Some(_) if !stop.is_empty() => Control::Stop,
            _ => Control::Continue,
        };
        let out = lrb_solver::run_until(&mut model, &motions, &opts, &mut report, &mut observer)
            .map_err(|e| failure(e, &args.out))?;
        let r = match out.end {
            RunEnd::Failed(e) => match left_the_range(&e, &args.out) {
                Some(why) => {
                    stopped = Some(why);
                    out.results
                }
                None => return Err(failure(e, &args.out)),
            },
            RunEnd::Completed => out.results,
            RunEnd::Stopped => {
                if let Some((l, label)) = limit_reached(&out.results, stop) {
                    let t = out.results.time.last().copied().unwrap_or(0.0);
                    stopped = Some(format!(
                        "stopped at t = {t:.3} s: bearing {label} reached {} (--stop-at-limit)\n",
                        l.name()
                    ));
                }
                out.results
            }
        };
        walls.push(r.timing.wall);
        per_sd
            .push(r.timing.state_determination_time / r.timing.state_determinations.max(1) as f64);
        results = Some(r);
    }
    let r = results.expect("at least one repeat");
    let stopped = stopped.unwrap_or_default();
    let mut written = output::write_all(&r, &args.out, &stopped).map_err(solver_err)?;
    if !args.no_plots {
        for (name, svg) in figures(&r)? {
            let path = args.out.join(&name);
            std::fs::write(&path, svg)
                .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
            written.push(name);
        }
    }
    let c = r.convergence();
    progress.say(format!(
        "building: {} steps, {:.2} Newton iterations per step (max {}), max r_k+1/r_k^2 = {}; wrote {} files to `{}`",
        c.steps,
        c.mean_iterations,
        c.max_iterations,
        c.max_ratio.map_or("-".into(), |(m, _)| format!("{m:.3e}")),
        written.len(),
        args.out.display()
    ));
    let mut text = stopped;
    text.push_str(&output::summary_text(&r));
    if args.repeat > 1 {
        text.push_str(&format!(
            "bench: {} repeats, median wall {:.4} s per record, median {:.3} us per bearing state determination\n",
            args.repeat,
            median(&mut walls),
            1e6 * median(&mut per_sd)
        ));
    }
    print_stdout(&text)
}

/// Bearings worth plotting: largest displacement, largest and smallest axial force, and
/// the first one (at most four, distinct).
fn selected(r: &Results) -> Vec<usize> {
    let n = r.bearings.len();
    let by = |f: &dyn Fn(usize) -> f64| (0..n).max_by(|&a, &b| f(a).total_cmp(&f(b))).unwrap_or(0);
    let umax = by(&|i| {
        r.bearings[i]
            .shear
            .iter()
            .fold(0.0, |m: f64, u| m.max(u[0].hypot(u[1])))
    });
    let pmax = by(&|i| r.bearings[i].axial.iter().fold(f64::MIN, |m, &p| m.max(p)));
    let pmin = by(&|i| -r.bearings[i].axial.iter().fold(f64::MAX, |m, &p| m.min(p)));
    let mut out = Vec::new();
    for i in [umax, pmax, pmin, 0] {
        if !out.contains(&i) && i < n {
            out.push(i);
        }
    }
    out
}

fn series(label: String, i: usize, points: Vec<(f64, f64)>) -> Series {
    Series {
        label,
        color: COLORS[i % COLORS.len()],
        points,
    }
}

fn panel(title: String, x: &str, y: &str, series: Vec<Series>) -> Panel {
    Panel {
        title,
        x_label: x.into(),
        y_label: y.into(),
        series,
        markers: Vec::new(),
        legend: SeriesLabelPosition::UpperLeft,
        options: PanelOptions::default(),
    }
}

/// The SVG figures: `(file name, SVG text)`.
pub fn figures(r: &Results) -> CliResult<Vec<(String, String)>> {
    let three = r.dimension == 3;
    let dirs: &[(usize, &str)] = if three {
        &[(0, "x"), (1, "y")]
    } else {
        &[(0, "x")]
    };
    let sel = selected(r);
    let title = format!(
        "{}: {} x {}",
        r.model,
        r.records.join(" + "),
        output::num(r.scale)
    );
    let mut out = Vec::new();
    out.push((
        "hysteresis.svg".to_string(),
        hysteresis_svg(r, dirs, &sel, &title)?,
    ));
    if three {
        out.push(("orbit.svg".to_string(), orbit_svg(r, &sel, &title)?));
    }
    out.push(("axial.svg".to_string(), axial_svg(r, &sel, &title)?));
    out.push((
        "displacement.svg".to_string(),
        displacement_svg(r, dirs, &title)?,
    ));
    Ok(out)
}

/// Hysteresis: base shear and the selected bearings, per direction.
fn hysteresis_svg(
    r: &Results,
    dirs: &[(usize, &str)],
    sel: &[usize],
    title: &str,
) -> CliResult<String> {
    let n = r.time.len();
    let mut panels = Vec::new();
    for &(d, dn) in dirs {
        panels.push(panel(
            format!("base shear vs base displacement ({dn})"),
            &format!("u{dn} base [mm]"),
            &format!("V{dn} [kN]"),
            vec![series(
                "isolation system".into(),
                0,
                (0..n).map(|i| (r.base[i][d], r.base_shear[i][d])).collect(),
            )],
        ));
        panels.push(panel(
            format!("bearing force vs displacement ({dn})"),
            &format!("u{dn} [mm]"),
            &format!("F{dn} [kN]"),
            sel.iter()
                .enumerate()
                .map(|(k, &b)| {
                    let h = &r.bearings[b];
                    series(
                        format!("{} ({})", h.label, h.location),
                        k + 1,
                        (0..n).map(|i| (h.shear[i][d], h.force[i][d])).collect(),
                    )
                })
                .collect(),
        ));
    }
    let layout = (dirs.len(), 2);
    render_svg(
        Some(title),
        &panels,
        layout,
        (1400, 560 * dirs.len() as u32),
    )
}

/// Plan orbits (3-D): the base slab and the selected bearings.
fn orbit_svg(r: &Results, sel: &[usize], title: &str) -> CliResult<String> {
    let orbit = vec![
        panel(
            "base slab orbit".into(),
            "ux [mm]",
            "uy [mm]",
            vec![series(
                "base slab".into(),
                0,
                r.base.iter().map(|u| (u[0], u[1])).collect(),
            )],
        ),
        panel(
            "bearing orbits".into(),
            "ux [mm]",
            "uy [mm]",
            sel.iter()
                .enumerate()
                .map(|(k, &b)| {
                    let h = &r.bearings[b];
                    series(
                        h.label.clone(),
                        k + 1,
                        h.shear.iter().map(|u| (u[0], u[1])).collect(),
                    )
                })
                .collect(),
        ),
    ];
    render_svg(Some(title), &orbit, (1, 2), (1400, 680))
}

/// Axial forces: every bearing when few, else the selected ones.
fn axial_svg(r: &Results, sel: &[usize], title: &str) -> CliResult<String> {
    let n = r.time.len();
    let shown: Vec<usize> = if r.bearings.len() <= COLORS.len() {
        (0..r.bearings.len()).collect()
    } else {
        sel.to_vec()
    };
    let axial = panel(
        "bearing axial force (compression +, uplift -)".into(),
        "t [s]",
        "P [kN]",
        shown
            .iter()
            .enumerate()
            .map(|(k, &b)| {
                let h = &r.bearings[b];
                series(
                    format!("{} ({})", h.label, h.location),
                    k,
                    (0..n).map(|i| (r.time[i], h.axial[i])).collect(),
                )
            })
            .collect(),
    );
    render_svg(Some(title), &[axial], (1, 1), (1200, 560))
}

/// Displacement histories of the base slab and the roof, with the ground acceleration.
fn displacement_svg(r: &Results, dirs: &[(usize, &str)], title: &str) -> CliResult<String> {
    let n = r.time.len();
    let disp: Vec<Panel> = dirs
        .iter()
        .map(|&(d, dn)| {
            panel(
                format!("displacement relative to the ground ({dn})"),
                "t [s]",
                &format!("u{dn} [mm]"),
                vec![
                    series(
                        "base slab".into(),
                        1,
                        (0..n).map(|i| (r.time[i], r.base[i][d])).collect(),
                    ),
                    series(
                        "roof".into(),
                        3,
                        (0..n).map(|i| (r.time[i], r.roof[i][d])).collect(),
                    ),
                    series(
                        "ground acceleration [g] x 100".into(),
                        0,
                        (0..n)
                            .map(|i| (r.time[i], 100.0 * r.ground[i][d] / G_MM_S2))
                            .collect(),
                    ),
                ],
            )
        })
        .collect();
    render_svg(
        Some(title),
        &disp,
        (dirs.len(), 1),
        (1200, 480 * dirs.len() as u32),
    )
}
