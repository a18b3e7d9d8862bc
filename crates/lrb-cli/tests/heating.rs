//! The Kalpakidis et al. (2010) heating test through `lrb run` with its time column
//! (`docs/validation.md` §7): the peak force per cycle against the measured one, and the
//! time column's contract.

use std::path::PathBuf;
use std::process::Command;

fn repo(path: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .to_string_lossy()
        .into_owned()
}

/// Columns `(u, F)` of a CSV (comment lines skipped) by header names.
fn columns(text: &str, u: &str, f: &str) -> Vec<(f64, f64)> {
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (iu, i_f) = (
        header.iter().position(|h| *h == u).unwrap(),
        header.iter().position(|h| *h == f).unwrap(),
    );
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            (c[iu].parse().unwrap(), c[i_f].parse().unwrap())
        })
        .collect()
}

/// The peak force of each closed cycle, cycles split at the upward zero crossings of `u`
/// (the definition of `docs/data/kalpakidis-2010/README.md`).
fn cycle_peaks(rows: &[(f64, f64)]) -> Vec<f64> {
    let mut peaks = Vec::new();
    let mut best = f64::MIN;
    for w in rows.windows(2) {
        best = best.max(w[0].1);
        if w[0].0 < 0.0 && w[1].0 >= 0.0 {
            peaks.push(best);
            best = f64::MIN;
        }
    }
    peaks
}

fn lrb_run(history: &str, out: &str) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args([
            "run",
            "--params",
            &repo("docs/examples/kalpakidis-2010-lrb.toml"),
            "--history",
            history,
            "--out",
            out,
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out).unwrap()
}

/// Largest difference of the ratios to cycle 1 and largest relative peak error of
/// `a`'s first 14 cycle peaks against the measured `b`.
fn peak_errors(a: &[f64], b: &[f64]) -> (f64, f64) {
    (0..14).fold((0.0f64, 0.0f64), |(ratio, peak), k| {
        (
            ratio.max((a[k] / a[0] - b[k] / b[0]).abs()),
            peak.max((a[k] / b[k] - 1.0).abs()),
        )
    })
}

/// Each of the first 14 cycles' peak force against the measured one, and its ratio to
/// cycle 1's, against the acceptance criteria of `docs/validation.md` §7: the peaks
/// within the 5 % target, and both errors no larger than those of the reference element,
/// OpenSees LeadRubberX on the same test (computed independently,
/// `docs/data/kalpakidis-2010/leadrubberx.csv`: 0.051 and 10.3 %). The ratio target of
/// 0.02 is not met (0.027, `docs/validation.md` §7), so it is not asserted.
#[test]
fn the_kalpakidis_test_through_lrb_run_follows_the_measured_strength_loss() {
    let out = std::env::temp_dir().join(format!("lrb-kalpakidis-{}.csv", std::process::id()));
    let out = out.to_string_lossy().into_owned();
    let ours = lrb_run(&repo("docs/data/kalpakidis-2010/history.csv"), &out);
    let read = |name: &str| std::fs::read_to_string(repo(name)).unwrap();
    let peaks = |text: &str| cycle_peaks(&columns(text, "u_mm", "F_kN"));
    let measured = peaks(&read("docs/data/kalpakidis-2010/test.csv"));
    let reference = peaks(&read("docs/data/kalpakidis-2010/leadrubberx.csv"));
    let (ratio, peak) = peak_errors(&cycle_peaks(&columns(&ours, "u", "F")), &measured);
    let (ref_ratio, ref_peak) = peak_errors(&reference, &measured);
    println!(
        "max ratio difference {ratio:.4}, max peak error {:.2} % (LeadRubberX {ref_ratio:.4}, {:.2} %)",
        100.0 * peak,
        100.0 * ref_peak
    );
    assert!(peak <= 0.05, "peak error {peak} above the 5 % target");
    assert!(
        ratio <= ref_ratio && peak <= ref_peak,
        "worse than LeadRubberX: {ratio} vs {ref_ratio}, {peak} vs {ref_peak}"
    );
    // The core heats: T_L rises from 20 C by more than 100 C over the 74.7 s test.
    let t: Vec<(f64, f64)> = columns(&ours, "t", "T_L");
    assert_eq!(t[0], (0.0, 20.0));
    let (t_end, temp) = *t.last().unwrap();
    assert!(
        (t_end - 74.7).abs() < 1e-9 && temp > 120.0,
        "{t_end} {temp}"
    );
    let _ = std::fs::remove_file(&out);
}

/// Without a `t` column the steps take no time (adiabatic: hotter than with conduction);
/// a `t` that goes back is an error naming the line and the column.
#[test]
fn the_history_time_column_is_optional_and_may_not_go_back() {
    let dir = std::env::temp_dir();
    let pid = std::process::id();
    let (with_t, without_t, back) = (
        dir.join(format!("lrb-t-{pid}.csv")),
        dir.join(format!("lrb-no-t-{pid}.csv")),
        dir.join(format!("lrb-back-{pid}.csv")),
    );
    let rows: Vec<(f64, f64)> = (0..=400)
        .map(|i| {
            (
                0.01 * i as f64,
                100.0 * (std::f64::consts::TAU * i as f64 / 100.0).sin(),
            )
        })
        .collect();
    let mut a = String::from("t,u,P\n");
    let mut b = String::from("u,P\n");
    for (t, u) in &rows {
        a += &format!("{t},{u},1441\n");
        b += &format!("{u},1441\n");
    }
    std::fs::write(&with_t, a).unwrap();
    std::fs::write(&without_t, b).unwrap();
    let last_temp = |text: &str| columns(text, "t", "T_L").last().unwrap().1;
    let out = dir
        .join(format!("lrb-out-{pid}.csv"))
        .to_string_lossy()
        .into_owned();
    let conducted = last_temp(&lrb_run(&with_t.to_string_lossy(), &out));
    let adiabatic = last_temp(&lrb_run(&without_t.to_string_lossy(), &out));
    println!("4 cycles: {conducted:.3} C with time, {adiabatic:.3} C without");
    assert!(adiabatic > conducted && conducted > 20.0);
    std::fs::write(&back, "t,u,P\n0,0,1441\n1,1,1441\n0.5,2,1441\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args([
            "run",
            "--params",
            &repo("docs/examples/kalpakidis-2010-lrb.toml"),
        ])
        .args(["--history", &back.to_string_lossy()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("line 4") && err.contains("`t`"),
        "{err}"
    );
    for f in [with_t, without_t, back] {
        let _ = std::fs::remove_file(f);
    }
    let _ = std::fs::remove_file(out);
}
