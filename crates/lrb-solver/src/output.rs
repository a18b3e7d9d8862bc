//! Result files: CSV time histories (building and one file per bearing), the gravity
//! state, peak values, per-step convergence records and a text summary. Numbers are
//! written in their shortest round-trip form. SVG plots are drawn by the CLI.

use std::fmt::Write as _;
use std::path::Path;

use lead_rubber::LimitState;

use crate::analysis::{BearingHistory, RATIO_FLOOR, Results};
use crate::error::SolverError;
use crate::ground_motion::G_MM_S2;

/// Formats a number losslessly; non-finite values become empty cells.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        String::new()
    } else if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The first line of every CSV file the tools write: the unit system of its numbers
/// (`docs/outputs.md`). Readers skip lines starting with `#`.
pub fn units_line(force: &str, length: &str) -> String {
    format!("# units: force={force} length={length} time=s")
}

/// The units of a building model and of everything derived from it (kN, mm, s).
pub const MODEL_FORCE: &str = "kN";
/// The length unit of a building model.
pub const MODEL_LENGTH: &str = "mm";

/// The peak entry counting bearing-steps past the critical point (a count over the run,
/// timed at 0).
const PAST_CRITICAL_STEPS: &str = "bearing steps past the critical point";

/// One peak value.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// What, e.g. `base displacement X`.
    pub quantity: String,
    /// Signed value at the peak (largest magnitude; for `P` min/max as named).
    pub value: f64,
    /// Unit.
    pub unit: &'static str,
    /// Time of the peak (s).
    pub time: f64,
    /// Where (bearing label), if it applies.
    pub location: String,
}

/// Index and value of the largest `|f(i)|`.
fn argmax_abs(n: usize, f: impl Fn(usize) -> f64) -> (usize, f64) {
    (0..n).fold((0, 0.0), |(bi, bv), i| {
        let v = f(i);
        if v.abs() > bv.abs() { (i, v) } else { (bi, bv) }
    })
}

/// Peaks collected in order, each timed by its step index.
struct Peaks<'a> {
    time: &'a [f64],
    out: Vec<Peak>,
}

impl Peaks<'_> {
    fn push(&mut self, quantity: String, (i, v): (usize, f64), unit: &'static str, loc: String) {
        self.out.push(Peak {
            quantity,
            value: v,
            unit,
            time: self.time.get(i).copied().unwrap_or(0.0),
            location: loc,
        })
    }
}

/// Extremes over every bearing and step: `(bearing, step, value)` of the largest
/// resultant shear displacement and of the largest and smallest axial force, and the
/// number of bearing-steps past the critical point.
struct BearingExtremes {
    shear: (usize, usize, f64),
    max_p: (usize, usize, f64),
    min_p: (usize, usize, f64),
    past_critical: usize,
}

impl Results {
    /// Peak values of the time history (the gravity state at t = 0 included).
    pub fn peaks(&self) -> Vec<Peak> {
        let mut peaks = Peaks {
            time: &self.time,
            out: Vec::new(),
        };
        self.building_peaks(&mut peaks);
        self.bearing_peaks(&mut peaks);
        peaks.out
    }

    /// Horizontal directions with their names.
    fn directions(&self) -> &'static [(usize, &'static str)] {
        if self.dimension == 3 {
            &[(0, "X"), (1, "Y")]
        } else {
            &[(0, "X")]
        }
    }

    /// `what X` (and `what Y`): the largest `|f(step, direction)|` per direction.
    fn per_direction(
        &self,
        peaks: &mut Peaks<'_>,
        what: &str,
        unit: &'static str,
        f: impl Fn(usize, usize) -> f64,
    ) {
        let n = self.time.len();
        for &(d, name) in self.directions() {
            peaks.push(
                format!("{what} {name}"),
                argmax_abs(n, |i| f(i, d)),
                unit,
                String::new(),
            );
        }
    }

    /// Ground, base, roof, drift and base-shear peaks.
    fn building_peaks(&self, peaks: &mut Peaks<'_>) {
        let n = self.time.len();
        self.per_direction(peaks, "ground acceleration", "g", |i, d| {
            self.ground[i][d] / G_MM_S2
        });
        self.per_direction(peaks, "base displacement", "mm", |i, d| self.base[i][d]);
        if self.dimension == 3 {
            peaks.push(
                "base displacement resultant".into(),
                argmax_abs(n, |i| self.base[i][0].hypot(self.base[i][1])),
                "mm",
                String::new(),
            );
        }
        self.per_direction(peaks, "roof displacement", "mm", |i, d| self.roof[i][d]);
        self.per_direction(peaks, "roof absolute acceleration", "g", |i, d| {
            self.roof_acceleration[i][d] / G_MM_S2
        });
        self.per_direction(peaks, "storey drift ratio", "-", |i, d| {
            self.max_drift_ratio[i][d]
        });
        for &(d, name) in self.directions() {
            peaks.push(
                format!("base shear {name}"),
                argmax_abs(n, |i| self.base_shear[i][d]),
                "kN",
                String::new(),
            );
            peaks.push(
                format!("base shear coefficient {name}"),
                argmax_abs(n, |i| self.base_shear[i][d] / self.weight),
                "W",
                String::new(),
            );
        }
    }

    /// Bearings: largest resultant shear displacement, the axial extremes and the
    /// bearing-steps past the critical point.
    fn bearing_peaks(&self, peaks: &mut Peaks<'_>) {
        if self.bearings.is_empty() {
            return;
        }
        let x = self.bearing_extremes();
        let label = |bi: usize| self.bearings[bi].label.clone();
        peaks.push(
            "bearing shear displacement (resultant)".into(),
            (x.shear.1, x.shear.2),
            "mm",
            label(x.shear.0),
        );
        let (bi, i, g) = self
            .bearings
            .iter()
            .enumerate()
            .filter(|(_, b)| b.rubber_thickness > 0.0)
            .flat_map(|(bi, b)| {
                b.shear
                    .iter()
                    .enumerate()
                    .map(move |(i, s)| (bi, i, s[0].hypot(s[1]) / b.rubber_thickness))
            })
            .fold((0, 0, 0.0f64), |a, b| if b.2 > a.2 { b } else { a });
        peaks.push(
            "bearing rubber shear strain |u|/Tr".into(),
            (i, g),
            "-",
            if g > 0.0 { label(bi) } else { String::new() },
        );
        peaks.push(
            "bearing axial force P max (compression)".into(),
            (x.max_p.1, x.max_p.2),
            "kN",
            label(x.max_p.0),
        );
        peaks.push(
            "bearing axial force P min (negative = uplift)".into(),
            (x.min_p.1, x.min_p.2),
            "kN",
            label(x.min_p.0),
        );
        peaks.push(
            PAST_CRITICAL_STEPS.into(),
            (0, x.past_critical as f64),
            "-",
            String::new(),
        );
        let (bi, i, e) = self
            .bearings
            .iter()
            .enumerate()
            .filter_map(|(bi, b)| {
                let (i, e) = b
                    .peak_tensile_strain
                    .iter()
                    .enumerate()
                    .fold((0, 0.0f64), |a, (i, &e)| if e > a.1 { (i, e) } else { a });
                (e > 0.0).then_some((bi, i, e))
            })
            .fold((0, 0, 0.0f64), |a, b| if b.2 > a.2 { b } else { a });
        peaks.push(
            "bearing peak tensile strain of the springs".into(),
            (i, e),
            "-",
            if e > 0.0 { label(bi) } else { String::new() },
        );
        self.lead_peaks(peaks);
    }

    /// Heated lead cores (only when some core heated): the largest temperature rise and
    /// the smallest strength factor, with their bearing and time.
    fn lead_peaks(&self, peaks: &mut Peaks<'_>) {
        let Some((bi, i, rise)) = self.lead_extreme(|b| &b.lead_temperature_rise, 1.0) else {
            return;
        };
        peaks.push(
            "bearing lead-core temperature rise".into(),
            (i, rise),
            "C",
            self.bearings[bi].label.clone(),
        );
        if let Some((bi, i, f)) = self.lead_extreme(|b| &b.lead_heating_factor, -1.0) {
            peaks.push(
                "bearing lead strength left after heating".into(),
                (i, f),
                "-",
                self.bearings[bi].label.clone(),
            );
        }
    }

    /// `(bearing, step, value)` of the largest `sign·value` of a lead history, if some
    /// core heated (a rise above 0).
    fn lead_extreme(
        &self,
        of: impl Fn(&BearingHistory) -> &Vec<f64>,
        sign: f64,
    ) -> Option<(usize, usize, f64)> {
        let heated = self
            .bearings
            .iter()
            .any(|b| b.lead_temperature_rise.iter().any(|&r| r > 0.0));
        if !heated {
            return None;
        }
        self.bearings
            .iter()
            .enumerate()
            .flat_map(|(bi, b)| of(b).iter().enumerate().map(move |(i, &v)| (bi, i, v)))
            .fold(None, |best: Option<(usize, usize, f64)>, c| match best {
                Some(b) if sign * b.2 >= sign * c.2 => Some(b),
                _ => Some(c),
            })
    }

    /// Per bearing with a heated core: the peak temperature rise and the smallest
    /// strength factor over the run.
    pub fn lead_heating_by_bearing(&self) -> Vec<(String, f64, f64)> {
        self.bearings
            .iter()
            .filter(|b| b.lead_temperature_rise.iter().any(|&r| r > 0.0))
            .map(|b| {
                let rise = b
                    .lead_temperature_rise
                    .iter()
                    .fold(0.0f64, |m, &v| m.max(v));
                let left = b.lead_heating_factor.iter().fold(1.0f64, |m, &v| m.min(v));
                (b.label.clone(), rise, left)
            })
            .collect()
    }

    /// Scans every bearing and step (first occurrence wins ties).
    fn bearing_extremes(&self) -> BearingExtremes {
        let n = self.time.len();
        let mut best_u = (0usize, 0usize, 0.0f64);
        let mut max_p = (0usize, 0usize, f64::MIN);
        let mut min_p = (0usize, 0usize, f64::MAX);
        let mut past = 0usize;
        for (bi, b) in self.bearings.iter().enumerate() {
            for i in 0..n {
                let u = b.shear[i][0].hypot(b.shear[i][1]);
                if u > best_u.2 {
                    best_u = (bi, i, u);
                }
                if b.axial[i] > max_p.2 {
                    max_p = (bi, i, b.axial[i]);
                }
                if b.axial[i] < min_p.2 {
                    min_p = (bi, i, b.axial[i]);
                }
                past += usize::from(b.past_critical[i]);
            }
        }
        BearingExtremes {
            shear: best_u,
            max_p,
            min_p,
            past_critical: past,
        }
    }
}

/// Writes `text` to `dir/name`; a CSV file is opened by the model's [`units_line`].
fn write(dir: &Path, name: &str, text: &str, written: &mut Vec<String>) -> Result<(), SolverError> {
    let path = dir.join(name);
    let text = if name.ends_with(".csv") {
        format!("{}\n{text}", units_line(MODEL_FORCE, MODEL_LENGTH))
    } else {
        text.to_string()
    };
    std::fs::write(&path, text)
        .map_err(|e| SolverError::Io(format!("cannot write `{}`: {e}", path.display())))?;
    written.push(name.to_string());
    Ok(())
}

/// `history.csv`: building response per recorded step.
pub fn history_csv(r: &Results) -> String {
    let three = r.dimension == 3;
    let mut s = String::from("time_s,ag_x_g");
    if three {
        s.push_str(",ag_y_g");
    }
    s.push_str(",base_ux_mm");
    if three {
        s.push_str(",base_uy_mm");
    }
    s.push_str(",roof_ux_mm");
    if three {
        s.push_str(",roof_uy_mm");
    }
    s.push_str(",roof_abs_acc_x_g");
    if three {
        s.push_str(",roof_abs_acc_y_g");
    }
    s.push_str(",base_shear_x_kN");
    if three {
        s.push_str(",base_shear_y_kN");
    }
    s.push_str(",max_drift_ratio_x");
    if three {
        s.push_str(",max_drift_ratio_y");
    }
    s.push('\n');
    let nh = if three { 2 } else { 1 };
    for i in 0..r.time.len() {
        let mut row = vec![num(r.time[i])];
        let mut add = |v: [f64; 2], f: f64| {
            for x in v.iter().take(nh) {
                row.push(num(x * f));
            }
        };
        add(r.ground[i], 1.0 / G_MM_S2);
        add(r.base[i], 1.0);
        add(r.roof[i], 1.0);
        add(r.roof_acceleration[i], 1.0 / G_MM_S2);
        add(r.base_shear[i], 1.0);
        add(r.max_drift_ratio[i], 1.0);
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// `displacements.csv`: every global DOF per recorded step.
pub fn dofs_csv(r: &Results) -> String {
    let n = r.ndof();
    let mut s = format!("time_s,{}\n", r.dof_names.join(","));
    for (i, t) in r.time.iter().enumerate() {
        let row: Vec<String> = r.displacement[i * n..(i + 1) * n]
            .iter()
            .map(|&x| num(x))
            .collect();
        let _ = writeln!(s, "{},{}", num(*t), row.join(","));
    }
    s
}

/// One bearing's history.
/// The first time each bearing reached each limit state (`docs/theory.md` §12), one row
/// per bearing and limit state reached: `bearing,limit_state,first_time_s,steps`
/// (`steps`: recorded steps at or past it).
pub fn limit_states_csv(r: &Results) -> String {
    let mut s = String::from("bearing,limit_state,first_time_s,steps\n");
    for b in &r.bearings {
        for l in LimitState::ALL {
            let mut at = b
                .limits
                .iter()
                .enumerate()
                .filter(|(_, v)| **v & l.bit() != 0);
            if let Some((first, _)) = at.next() {
                let steps = 1 + at.count();
                let _ = writeln!(s, "{},{},{},{steps}", b.label, l.name(), num(r.time[first]));
            }
        }
    }
    s
}

/// Per limit state: the bearings that reached it, and the first of them with its time
/// (in time order of first exceedance).
pub fn limit_state_summary(r: &Results) -> Vec<(LimitState, usize, f64, String)> {
    let mut out = Vec::new();
    for l in LimitState::ALL {
        let mut count = 0;
        let mut first: Option<(usize, &str)> = None;
        for b in &r.bearings {
            if let Some(i) = b.limits.iter().position(|v| v & l.bit() != 0) {
                count += 1;
                if first.is_none_or(|(j, _)| i < j) {
                    first = Some((i, &b.label));
                }
            }
        }
        if let Some((i, label)) = first {
            out.push((l, count, r.time[i], label.to_string()));
        }
    }
    out.sort_by(|a, b| a.2.total_cmp(&b.2));
    out
}

/// One CSV file per bearing: its history.
pub fn bearing_csv(r: &Results, bi: usize) -> String {
    let b = &r.bearings[bi];
    let three = r.dimension == 3;
    let mut s = String::from(if three {
        "time_s,ux_mm,uy_mm,w_mm,Fx_kN,Fy_kN,P_kN,past_critical,limits\n"
    } else {
        "time_s,ux_mm,w_mm,Fx_kN,P_kN,past_critical,limits\n"
    });
    for i in 0..r.time.len() {
        let row = if three {
            vec![
                num(r.time[i]),
                num(b.shear[i][0]),
                num(b.shear[i][1]),
                num(b.shortening[i]),
                num(b.force[i][0]),
                num(b.force[i][1]),
                num(b.axial[i]),
                u8::from(b.past_critical[i]).to_string(),
                b.limits[i].to_string(),
            ]
        } else {
            vec![
                num(r.time[i]),
                num(b.shear[i][0]),
                num(b.shortening[i]),
                num(b.force[i][0]),
                num(b.axial[i]),
                u8::from(b.past_critical[i]).to_string(),
                b.limits[i].to_string(),
            ]
        };
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// `gravity.csv`: the state after the gravity analysis.
pub fn gravity_csv(r: &Results) -> String {
    let mut s = String::from("bearing,location,multiplicity,P_kN,w_mm\n");
    for (i, b) in r.bearings.iter().enumerate() {
        let _ = writeln!(
            s,
            "{},\"{}\",{},{},{}",
            b.label,
            b.location,
            num(b.multiplicity),
            num(r.gravity.axial[i]),
            num(r.gravity.shortening[i])
        );
    }
    s
}

/// `peaks.csv`.
pub fn peaks_csv(r: &Results) -> String {
    let mut s = String::from("quantity,value,unit,time_s,where\n");
    for p in r.peaks() {
        // A count over the whole run has no time: printed as a count, or `none`.
        if p.quantity == PAST_CRITICAL_STEPS {
            let count = if p.value == 0.0 {
                "none".to_string()
            } else {
                num(p.value)
            };
            let _ = writeln!(s, "  {:<45} {count:>12}", p.quantity);
            continue;
        }
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            p.quantity,
            num(p.value),
            p.unit,
            num(p.time),
            p.location
        );
    }
    s
}

/// `convergence.csv`: per accepted step, iterations and the scaled residual sequence.
pub fn convergence_csv(r: &Results) -> String {
    let mut s = String::from("time_s,dt_s,cuts,iterations,max_ratio,residuals\n");
    for st in &r.steps {
        let ratio = st.ratios().into_iter().fold(f64::NAN, f64::max);
        let res: Vec<String> = st.residuals.iter().map(|&x| format!("{x:.3e}")).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            num(st.time),
            num(st.dt),
            st.cuts,
            st.iterations,
            if st.iterations >= 2 {
                num(ratio)
            } else {
                String::new()
            },
            res.join(" ")
        );
    }
    s
}

/// Human-readable summary.
pub fn summary_text(r: &Results) -> String {
    let mut s = String::new();
    let i = &r.info;
    let c = r.convergence();
    let _ = writeln!(
        s,
        "model: {} ({}-D, {} DOFs, {} storeys, {} bearing elements = {} bearings, {} solver)",
        r.model,
        r.dimension,
        i.ndof,
        i.storeys,
        i.bearings.0,
        num(i.bearings.1),
        if r.sparse { "sparse LU" } else { "dense LU" }
    );
    let periods: Vec<String> = i
        .fixed_base_periods
        .iter()
        .take(6)
        .map(|t| format!("{t:.3}"))
        .collect();
    let _ = writeln!(
        s,
        "fixed-base periods (s): {}",
        if periods.is_empty() {
            "rigid superstructure".into()
        } else {
            periods.join(", ")
        }
    );
    // A coefficient that is exactly zero (no mass- or no stiffness-proportional damping)
    // is printed as `0`, not `0.0000e0`.
    let coefficient = |x: f64| {
        if x == 0.0 {
            "0".to_string()
        } else {
            format!("{x:.4e}")
        }
    };
    let _ = writeln!(
        s,
        "isolation: T_d = 2*pi*sqrt(M/sum Kd) = {:.2} s, sum Qd / W = {:.3}; damping a0 = {} 1/s, a1 = {} s",
        i.isolation.0,
        i.isolation.1,
        coefficient(i.damping.0),
        coefficient(i.damping.1)
    );
    let _ = writeln!(
        s,
        "record: {} x {} (dt = {} s, {:.2} s analysed)",
        r.records.join(" (X) + ") + if r.records.len() > 1 { " (Y)" } else { "" },
        r.scale,
        r.dt,
        r.time.last().copied().unwrap_or(0.0)
    );
    let g = &r.gravity;
    let (pmin, pmax) = g
        .axial
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &p| (a.min(p), b.max(p)));
    let _ = writeln!(
        s,
        "gravity: W = {:.1} kN, sum P = {:.6} kN (relative difference {:.2e}), P = {:.1} .. {:.1} kN per bearing, {} load steps",
        g.weight,
        g.sum_axial,
        (g.sum_axial - g.weight) / g.weight,
        pmin,
        pmax,
        g.steps.len()
    );
    let _ = writeln!(s, "peaks:");
    for p in r.peaks() {
        // A count over the whole run has no time: printed as a count, or `none`.
        if p.quantity == PAST_CRITICAL_STEPS {
            let count = if p.value == 0.0 {
                "none".to_string()
            } else {
                num(p.value)
            };
            let _ = writeln!(s, "  {:<45} {count:>12}", p.quantity);
            continue;
        }
        let _ = writeln!(
            s,
            "  {:<45} {:>12} {:<3} at t = {:>7.3} s {}",
            p.quantity,
            format!("{:.4}", p.value),
            p.unit,
            p.time,
            p.location
        );
    }
    let heated = r.lead_heating_by_bearing();
    if !heated.is_empty() {
        let _ = writeln!(
            s,
            "lead cores (peak temperature rise, strength left after heating):"
        );
        for (label, rise, left) in heated {
            let _ = writeln!(s, "  {label:<22} {rise:>8.2} C  x{left:.3}");
        }
    }
    let limits = limit_state_summary(r);
    if limits.is_empty() {
        let _ = writeln!(s, "bearing limit states: none reached");
    } else {
        let _ = writeln!(s, "bearing limit states (first exceedance):");
        for (l, count, t, label) in limits {
            let _ = writeln!(
                s,
                "  {:<22} first at t = {t:>7.3} s by {label} ({count} of {} bearing elements)",
                l.name(),
                r.bearings.len()
            );
        }
    }
    let hist: Vec<String> = c
        .histogram
        .iter()
        .map(|(k, v)| format!("{k}: {v}"))
        .collect();
    let _ = writeln!(
        s,
        "convergence: {} steps ({} after step cuts), iterations per step: mean {:.2}, max {}; histogram {{{}}}",
        c.steps,
        c.cut_steps,
        c.mean_iterations,
        c.max_iterations,
        hist.join(", ")
    );
    match c.max_ratio {
        Some((m, t)) => {
            let _ = writeln!(
                s,
                "  max r_(k+1)/r_k^2 over steps with >= 2 iterations = {m:.3e} (at t = {t:.3} s; pairs with r_(k+1) > {RATIO_FLOOR:e})"
            );
        }
        None => {
            let _ = writeln!(
                s,
                "  no step needed two iterations above the round-off floor"
            );
        }
    }
    let t = &r.timing;
    let _ = writeln!(
        s,
        "timing: wall {:.3} s (gravity {:.3} s, time history {:.3} s); {} bearing state determinations, {:.3} s = {:.2} us each; linear solves {:.3} s",
        t.wall,
        t.gravity,
        t.earthquake,
        t.state_determinations,
        t.state_determination_time,
        1e6 * t.state_determination_time / (t.state_determinations.max(1) as f64),
        t.linear_solve_time
    );
    s
}

/// Writes every CSV and the summary into `dir` (created if missing), the summary opened by
/// `note` (e.g. why the run stopped; may be empty); returns the file names written,
/// relative to `dir`.
pub fn write_all(r: &Results, dir: &Path, note: &str) -> Result<Vec<String>, SolverError> {
    let io = |e: std::io::Error, p: &Path| {
        SolverError::Io(format!("cannot create directory `{}`: {e}", p.display()))
    };
    std::fs::create_dir_all(dir).map_err(|e| io(e, dir))?;
    let bdir = dir.join("bearings");
    std::fs::create_dir_all(&bdir).map_err(|e| io(e, &bdir))?;
    let mut written = Vec::new();
    write(dir, "history.csv", &history_csv(r), &mut written)?;
    write(dir, "displacements.csv", &dofs_csv(r), &mut written)?;
    write(dir, "gravity.csv", &gravity_csv(r), &mut written)?;
    write(dir, "peaks.csv", &peaks_csv(r), &mut written)?;
    write(dir, "convergence.csv", &convergence_csv(r), &mut written)?;
    let summary = format!("{note}{}", summary_text(r));
    write(dir, "summary.txt", &summary, &mut written)?;
    write(dir, "limit_states.csv", &limit_states_csv(r), &mut written)?;
    for (bi, b) in r.bearings.iter().enumerate() {
        write(
            dir,
            &format!("bearings/{}.csv", b.label),
            &bearing_csv(r, bi),
            &mut written,
        )?;
    }
    Ok(written)
}
