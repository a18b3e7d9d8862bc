//! `lrb building` end to end: the sample models on short records write the promised
//! files; bad inputs give one `error:` line.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lrb(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(args)
        .output()
        .expect("the lrb binary runs")
}

fn examples(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/examples")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lrb-building-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect();
    for r in &rows {
        assert_eq!(r.len(), header.len());
        assert!(r.iter().all(|x| x.is_finite()));
    }
    (header, rows)
}

#[test]
fn building_3d_writes_histories_peaks_convergence_and_figures() {
    let out = temp("3d");
    let o = lrb(&[
        "building",
        "--model",
        &examples("building-3d.toml"),
        "--record",
        "FF01",
        "--scale",
        "p695",
        "--duration",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("building: t = "), "progress on stderr: {err}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("convergence:") && stdout.contains("peaks:"),
        "{stdout}"
    );
    // The sample's damping is stiffness-proportional only: a0 is printed `0`; the count of
    // bearing-steps past the critical point is a count (or `none`), without a time.
    assert!(stdout.contains("damping a0 = 0 1/s, a1 = "), "{stdout}");
    assert!(!stdout.contains("0.0000e0"), "{stdout}");
    let past = stdout
        .lines()
        .find(|l| l.contains("bearing steps past the critical point"))
        .expect("the past-critical line");
    let count = past.split_whitespace().last().unwrap();
    assert!(
        count == "none" || count.parse::<u64>().is_ok_and(|n| n > 0),
        "{past}"
    );
    for f in [
        "history.csv",
        "displacements.csv",
        "gravity.csv",
        "peaks.csv",
        "convergence.csv",
        "summary.txt",
        "hysteresis.svg",
        "orbit.svg",
        "axial.svg",
        "displacement.svg",
        "bearings/B1.csv",
        "bearings/B16.csv",
    ] {
        let p = out.join(f);
        assert!(p.is_file(), "missing {f}");
        assert!(std::fs::metadata(&p).unwrap().len() > 100, "{f} is empty");
    }
    let (h, rows) = csv_rows(&out.join("history.csv"));
    assert_eq!(
        h,
        [
            "time_s",
            "ag_x_g",
            "ag_y_g",
            "base_ux_mm",
            "base_uy_mm",
            "roof_ux_mm",
            "roof_uy_mm",
            "roof_abs_acc_x_g",
            "roof_abs_acc_y_g",
            "base_shear_x_kN",
            "base_shear_y_kN",
            "max_drift_ratio_x",
            "max_drift_ratio_y"
        ]
    );
    assert_eq!(rows.len(), 301);
    let (bh, brows) = csv_rows(&out.join("bearings/B1.csv"));
    assert_eq!(
        bh,
        [
            "time_s",
            "ux_mm",
            "uy_mm",
            "w_mm",
            "Fx_kN",
            "Fy_kN",
            "P_kN",
            "past_critical",
            "limits"
        ]
    );
    assert!(brows[0][6] > 1000.0, "gravity load on B1");
    let svg = std::fs::read_to_string(out.join("hysteresis.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("base shear vs base displacement"));
    let peaks = std::fs::read_to_string(out.join("peaks.csv")).unwrap();
    assert!(
        peaks.starts_with("# units: force=kN length=mm time=s\nquantity,value,unit,time_s,where\n")
    );
    assert!(peaks.contains("bearing axial force P min (negative = uplift)"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn building_2d_runs_one_component() {
    let out = temp("2d");
    let o = lrb(&[
        "-q",
        "building",
        "--model",
        &examples("building-2d.toml"),
        "--record",
        "FF07",
        "--duration",
        "2",
        "--solver",
        "sparse",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stderr.is_empty(), "quiet");
    let (h, _) = csv_rows(&out.join("history.csv"));
    assert_eq!(h.len(), 7);
    assert!(!out.join("orbit.svg").exists());
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(summary.contains("sparse LU") && summary.contains("FF07a_KOBE_NIS000"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn building_errors_are_one_line() {
    let out = temp("err");
    let cases: [(&[&str], &str); 4] = [
        (
            &["--model", "/nonexistent/model.toml", "--record", "FF01"],
            "cannot read model file",
        ),
        (
            &["--model", &examples("building-3d.toml"), "--record", "FF99"],
            "no record `FF99`",
        ),
        (
            &[
                "--model",
                &examples("building-3d.toml"),
                "--record",
                "FF01",
                "--scale",
                "big",
            ],
            "--scale `big`",
        ),
        (
            &[
                "--model",
                &examples("full-scale-lrb.toml"),
                "--record",
                "FF01",
            ],
            "model file",
        ),
    ];
    for (args, expect) in cases {
        let mut all = vec!["building", "--out", out.to_str().unwrap()];
        all.extend_from_slice(args);
        let o = lrb(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("building")).collect();
        assert_eq!(lines.len(), 1, "{err}");
        assert!(
            lines[0].starts_with("error: ") && lines[0].contains(expect),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// The first exceedance time of limit state `name` in a summary, if listed.
fn first_exceedance(summary: &str, name: &str) -> Option<f64> {
    summary
        .lines()
        .find(|l| l.split_whitespace().next() == Some(name) && l.contains("first at t ="))
        .and_then(|l| l.split("first at t =").nth(1))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|t| t.parse().ok())
}

/// Every limit state a summary lists with its first exceedance time, in the order listed.
fn listed_exceedances(summary: &str) -> Vec<(String, f64)> {
    summary
        .lines()
        .filter_map(|l| {
            let name = l.split_whitespace().next()?;
            first_exceedance(l, name).map(|t| (name.to_string(), t))
        })
        .collect()
}

/// `lrb building` on the 3-D sample building under `record` × `scale` for its first
/// `duration` s; returns (exit status, summary.txt, whether `failure.json` was written).
fn sample_building(
    name: &str,
    record: &str,
    scale: &str,
    duration: &str,
    extra: &[&str],
) -> (Output, String, bool) {
    let out = temp(name);
    let model = examples("building-3d.toml");
    let mut args = vec![
        "building",
        "-q",
        "--model",
        &model,
        "--record",
        record,
        "--scale",
        scale,
        "--duration",
        duration,
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = lrb(&args);
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap_or_default();
    let reproducer = out.join("failure.json").exists();
    let _ = std::fs::remove_dir_all(&out);
    (o, summary, reproducer)
}

/// FF01 × 4 for its first 10.5 s; returns (exit status, summary.txt).
fn ff01_times_four(name: &str, extra: &[&str]) -> (Output, String) {
    let (o, summary, _) = sample_building(name, "FF01", "4", "10.5", extra);
    (o, summary)
}

/// Before the tension work this run stopped at t = 9.99 s with "local Newton did not
/// converge" in corner bearing B4 in uplift (docs/validation.md §5). Now it runs through
/// the uplift and the summary lists the limit states in the order they were first reached.
#[test]
fn building_3d_at_four_times_ff01_runs_through_uplift_and_reports_limit_states() {
    let (o, summary) = ff01_times_four("x4", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(summary.contains("10.50 s analysed"), "{summary}");
    let cavitation = first_exceedance(&summary, "cavitation").expect("cavitation listed");
    let tension = first_exceedance(&summary, "tension").expect("net tension listed");
    let rupture = first_exceedance(&summary, "shear_rupture").expect("shear rupture listed");
    let tensile = first_exceedance(&summary, "tensile_rupture").expect("tensile rupture");
    assert!(cavitation < tension && tension < tensile, "{summary}");
    assert!(rupture < 10.5 && tensile < 10.5, "{summary}");
    // Listed in the order first reached: the listed times do not decrease.
    let listed = listed_exceedances(&summary);
    assert!(listed.len() >= 4, "{listed:?}");
    assert!(
        listed.windows(2).all(|w| w[0].1 <= w[1].1),
        "not in the order first reached: {listed:?}"
    );
    assert!(
        summary.contains("bearing rubber shear strain |u|/Tr")
            && summary.contains("bearing peak tensile strain of the springs"),
        "{summary}"
    );
}

/// `--stop-at-limit` ends the same run cleanly (exit 0) at the first shear rupture and the
/// summary says which bearing, which limit state and when, matching the time the full
/// run lists for it.
#[test]
fn building_stop_at_limit_ends_at_the_first_shear_rupture_with_exit_zero() {
    let (full, full_summary) = ff01_times_four("x4-full", &[]);
    assert!(full.status.success());
    let rupture = first_exceedance(&full_summary, "shear_rupture").unwrap();
    let (o, summary) = ff01_times_four("x4-stop", &["--stop-at-limit", "shear_rupture"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let first = summary.lines().next().unwrap_or_default();
    assert!(
        first.starts_with(&format!("stopped at t = {rupture:.3} s: bearing B"))
            && first.contains("reached shear_rupture"),
        "{first}"
    );
    assert!(
        summary.contains(&format!("{rupture:.2} s analysed")),
        "{summary}"
    );
    assert_eq!(first_exceedance(&summary, "tensile_rupture"), None);
}

/// FF19 at three times its recorded intensity: past shear rupture the building runs away
/// and corner bearing B4 reaches 2.34 m of resultant shear, the model's lateral range
/// `|u| <= 2 (Do + H)` (docs/reliability.md §2). The run cuts the step down to the edge of
/// the range, then ends there cleanly (exit code 0), with the results up to the last step
/// inside it, the summary saying that the run is truncated, which bearing left the range
/// and when, and the reproducer written.
#[test]
fn building_run_ends_cleanly_where_a_bearing_leaves_the_models_range() {
    let (o, summary, reproducer) = sample_building("ff19-x3", "FF19", "3", "43", &[]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let first = summary.lines().next().unwrap_or_default();
    assert!(
        first.starts_with("stopped at t = 41.2")
            && first.contains("run truncated: bearing B4 left the model's range")
            && first.contains("|u| <= 2 (Do + H)"),
        "{first}"
    );
    assert!(reproducer);
    // The results reach the stop: the record is analysed up to the stop time.
    let stop: f64 = first["stopped at t = ".len()..]
        .split(' ')
        .next()
        .and_then(|t| t.parse().ok())
        .unwrap_or(f64::NAN);
    let analysed = format!("{stop:.2} s analysed");
    assert!(summary.contains(&analysed), "{analysed}: {summary}");
    assert!(first_exceedance(&summary, "shear_rupture").is_some_and(|t| t < 41.0));
}
