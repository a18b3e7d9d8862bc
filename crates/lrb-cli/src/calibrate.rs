//! `lrb calibrate`: fits free parameters of a bearing to its tests (crate
//! `lrb-calibrate`, `docs/calibration.md`). Each test is a CSV with `t` (optional),
//! `u`, `P` or `w` (read as `lrb run` reads a history, [`crate::history`]) and the
//! measured lateral force `F`, in the parameter file's units; every evaluation replays
//! the test through the real element with `lrb run`'s loop ([`history::drive`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use lead_rubber::{BasicElement2d, BearingParams};
use lrb_calibrate::{Bounds, Fit, FitOptions, FreeParam, Problem, TestData};

use crate::history::{self, AxialControl, History};
use crate::params_source::ParamsSource;
use crate::plot::{COLORS, Panel, PanelOptions, Series, render_svg};
use crate::{CliResult, Progress, print_stdout};

/// Arguments of `lrb calibrate`.
#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Starting parameters (the fitted file keeps every other field).
    #[command(flatten)]
    pub params: ParamsSource,
    /// A test to fit: CSV with `u`, `P` or `w`, measured `F`, optionally `t`; append
    /// `:WEIGHT` for its weight in the objective (default 1). Repeatable.
    #[arg(long = "test", value_name = "FILE.csv[:WEIGHT]", required = true)]
    pub tests: Vec<String>,
    /// A test not fitted to, only evaluated at the optimum (same format). Repeatable.
    #[arg(long, value_name = "FILE.csv")]
    pub holdout: Vec<String>,
    /// A free parameter by its dotted schema path with its bounds, e.g.
    /// `lead.yield_displacement=5:15`. Repeatable.
    #[arg(long = "free", value_name = "PATH=LOWER:UPPER", required = true)]
    pub free: Vec<String>,
    /// Which column drives the axial direction when a test has both `w` and `P`.
    #[arg(long, value_enum, value_name = "w|P")]
    pub axial: Option<AxialControl>,
    /// Write the fitted parameter file here (TOML, the fit summary as comments).
    #[arg(long, value_name = "FILE.toml")]
    pub out: Option<PathBuf>,
    /// Write one SVG per test here (measured and fitted force against time or row).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// At most PATIENCE·(n+1) objective evaluations (n free parameters).
    #[arg(long, default_value_t = FitOptions::default().patience)]
    pub patience: usize,
}

/// A test file: its history and its measured force column.
struct TestFile {
    name: String,
    history: History,
    measured: Vec<f64>,
}

/// Splits `FILE[:WEIGHT]` (a trailing `:number`; anything else is part of the path).
fn split_weight(arg: &str) -> CliResult<(&str, f64)> {
    if let Some((path, w)) = arg.rsplit_once(':')
        && !Path::new(arg).exists()
    {
        let weight: f64 = w
            .parse()
            .map_err(|_| format!("--test `{arg}`: weight `{w}` is not a number"))?;
        return Ok((path, weight));
    }
    Ok((arg, 1.0))
}

/// Reads a test file: the history by [`history::parse`], the `F` column from the same
/// rows.
fn read_test(path: &str, axial: Option<AxialControl>) -> CliResult<TestFile> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read test file `{path}`: {e}"))?;
    let hist = history::parse(&text, path, axial)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut lines = text.lines().enumerate().filter(|(_, l)| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with('#')
    });
    let (_, header) = lines.next().ok_or_else(|| format!("{path}: empty"))?;
    let header = history::cells(header);
    let col = header.iter().position(|h| *h == "F").ok_or_else(|| {
        format!(
            "{path}: the header has no `F` column (measured lateral force, the parameter \
             file's units); columns: {}",
            header.join(", ")
        )
    })?;
    let mut measured = Vec::with_capacity(hist.rows.len());
    for (i, l) in lines {
        let cell = history::cells(l)
            .get(col)
            .copied()
            .unwrap_or("")
            .to_string();
        match cell.parse::<f64>() {
            Ok(v) if v.is_finite() => measured.push(v),
            _ => {
                return Err(format!(
                    "{path} line {}, column {} (`F`): `{cell}` is not a finite number",
                    i + 1,
                    col + 1
                ));
            }
        }
    }
    Ok(TestFile {
        name: path.to_string(),
        history: hist,
        measured,
    })
}

/// Parses `PATH=A:B` of option `--{option}`; `form` (e.g. `PATH=LOWER:UPPER`) and
/// `example` show the form in the message.
pub fn parse_path_range(
    option: &str,
    form: &str,
    arg: &str,
    example: &str,
) -> CliResult<(String, f64, f64)> {
    let bad = || format!("--{option} `{arg}`: expected {form}, e.g. {example}");
    let (path, range) = arg.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
    Ok((path.trim().to_string(), num(lo)?, num(hi)?))
}

/// Parses `PATH=LOWER:UPPER`.
fn parse_free(arg: &str) -> CliResult<FreeParam> {
    let (path, lo, hi) = parse_path_range("free", "PATH=LOWER:UPPER", arg, "lead.alpha=0.01:0.2")?;
    Ok(FreeParam {
        path,
        bounds: Bounds::new(lo, hi),
    })
}

/// The element's force history of `hist` with `params` (`lrb run`'s loop).
pub fn simulate(params: &BearingParams, hist: &History) -> Result<Vec<f64>, String> {
    let mut el = BasicElement2d::new(Arc::new(params.clone())).map_err(|e| e.to_string())?;
    let mut f = Vec::with_capacity(hist.rows.len());
    history::drive(&mut el, hist, |_, el, _, _| {
        f.push(el.trial().forces.shear);
        Ok::<(), String>(())
    })
    .map_err(|e| match e {
        history::DriveStop::Step(i, msg) => format!("history row {}: {msg}", i + 1),
        history::DriveStop::Sink(e) => e,
    })?;
    Ok(f)
}

/// The fit's report (plain text; also the comment block of the fitted file).
pub fn report(fit: &Fit) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let num = crate::output::num;
    let sci = |x: f64| format!("{x:.6e}");
    let _ = writeln!(
        s,
        "fit: {} ({}), {} iterations, {} element runs, {} infeasible points",
        if fit.converged {
            "converged"
        } else {
            "not converged"
        },
        fit.termination,
        fit.iterations,
        fit.runs,
        fit.infeasible
    );
    if let Some(m) = &fit.last_infeasible {
        let _ = writeln!(s, "last infeasible point: {m}");
    }
    let _ = writeln!(
        s,
        "objective (weighted mean squared error / peak force squared): {} -> {}",
        sci(fit.start_cost),
        sci(fit.cost)
    );
    let _ = writeln!(s, "parameters (value ± standard error; start):");
    for p in &fit.params {
        let se = p
            .std_error
            .map_or_else(|| "undetermined".to_string(), |e| format!("{e:.3e}"));
        let bound = if p.at_bound { "  AT A BOUND" } else { "" };
        let _ = writeln!(
            s,
            "  {} = {} ± {}  (start {}){bound}",
            p.path,
            num(p.value),
            se,
            num(p.start)
        );
    }
    let _ = writeln!(
        s,
        "correlation matrix (rows and columns in the order above):"
    );
    for row in &fit.correlation {
        let cells: Vec<String> = row.iter().map(|c| format!("{c:+.3}")).collect();
        let _ = writeln!(s, "  {}", cells.join(" "));
    }
    if fit.undetermined.is_empty() {
        let _ = writeln!(s, "every free parameter is determined by the tests");
    } else {
        let _ = writeln!(
            s,
            "UNDETERMINED by the tests (near-singular JᵀJ): {}",
            fit.undetermined.join(", ")
        );
    }
    let _ = writeln!(s, "tests (RMS force error; RMS / peak |F|):");
    for t in &fit.tests {
        let kind = if t.holdout { "held out" } else { "fitted" };
        match (t.rms, &t.failure) {
            (Some(r), _) => {
                let _ = writeln!(
                    s,
                    "  {} ({kind}): rms {:.4} ({:.2} % of peak {})",
                    t.name,
                    r,
                    100.0 * r / t.peak,
                    num(t.peak)
                );
            }
            (None, f) => {
                let _ = writeln!(
                    s,
                    "  {} ({kind}): the element failed: {}",
                    t.name,
                    f.as_deref().unwrap_or("")
                );
            }
        }
    }
    s
}

/// SVG of one test: measured and fitted force against time (or row number without `t`).
fn plot_test(test: &TestFile, fit: &lrb_calibrate::TestFit) -> CliResult<String> {
    let has_t = test.history.rows.iter().any(|r| r.t != 0.0);
    let x = |i: usize| {
        if has_t {
            test.history.rows[i].t
        } else {
            i as f64
        }
    };
    let line = |label: &str, color, f: &[f64]| Series {
        label: label.into(),
        color,
        points: f.iter().enumerate().map(|(i, &v)| (x(i), v)).collect(),
    };
    let panel = Panel {
        title: test.name.clone(),
        x_label: if has_t { "t [s]".into() } else { "row".into() },
        y_label: "F".into(),
        series: vec![
            line("measured", COLORS[0], &test.measured),
            line("fitted", COLORS[3], &fit.model),
        ],
        markers: Vec::new(),
        legend: plotters::chart::SeriesLabelPosition::UpperRight,
        options: PanelOptions::default(),
    };
    render_svg(None, &[panel], (1, 1), (900, 500))
}

/// Runs `lrb calibrate`.
pub fn run(args: &CalibrateArgs, progress: Progress) -> CliResult<()> {
    let (params, label) = args.params.load(progress)?;
    let mut files = Vec::new();
    let mut tests = Vec::new();
    for (arg, holdout) in args
        .tests
        .iter()
        .map(|a| (a, false))
        .chain(args.holdout.iter().map(|a| (a, true)))
    {
        let (path, weight) = if holdout {
            (arg.as_str(), 1.0)
        } else {
            split_weight(arg)?
        };
        let file = read_test(path, args.axial)?;
        tests.push(TestData {
            name: file.name.clone(),
            measured: file.measured.clone(),
            weight,
            holdout,
        });
        files.push(file);
    }
    let free = args
        .free
        .iter()
        .map(|a| parse_free(a))
        .collect::<CliResult<Vec<_>>>()?;
    let names: Vec<String> = free.iter().map(|p| p.path.clone()).collect();
    let problem = Problem::new(params.spec().clone(), free, tests).map_err(|e| e.to_string())?;
    progress.say(format!(
        "calibrate {label}: {} free parameters, {} tests ({} held out)",
        names.len(),
        files.len(),
        args.holdout.len()
    ));
    let sim = |p: &BearingParams, j: usize| simulate(p, &files[j].history);
    let on_iteration = |it: &lrb_calibrate::Iteration| {
        let values: Vec<String> = names
            .iter()
            .zip(&it.values)
            .map(|(n, v)| format!("{n} = {}", crate::output::num(*v)))
            .collect();
        progress.say(format!(
            "iteration {}: objective {:.6e}, {} ({} element runs)",
            it.number,
            it.cost,
            values.join(", "),
            it.runs
        ));
    };
    let options = FitOptions {
        patience: args.patience,
        ..FitOptions::default()
    };
    let fit =
        lrb_calibrate::fit(&problem, &sim, options, &on_iteration).map_err(|e| e.to_string())?;
    let text = report(&fit);
    if let Some(out) = &args.out {
        let fitted = BearingParams::new(fit.spec.clone()).map_err(|e| e.to_string())?;
        let mut file = format!("# lrb calibrate of {label}\n");
        for l in text.lines() {
            file.push_str(&format!("# {l}\n"));
        }
        file.push_str(&fitted.to_toml_string());
        std::fs::write(out, file).map_err(|e| format!("cannot write `{}`: {e}", out.display()))?;
        progress.say(format!(
            "calibrate: fitted parameters written to {}",
            out.display()
        ));
    }
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
        for (file, t) in files.iter().zip(&fit.tests) {
            if t.model.is_empty() {
                continue;
            }
            let stem = Path::new(&file.name)
                .file_stem()
                .map_or_else(|| "test".into(), |s| s.to_string_lossy().into_owned());
            let path = dir.join(format!("{stem}.svg"));
            std::fs::write(&path, plot_test(file, t)?)
                .map_err(|e| format!("cannot write `{}`: {e}", path.display()))?;
        }
    }
    print_stdout(&text)
}
