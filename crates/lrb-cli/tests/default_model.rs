//! The parameter files of the thesis specimens are the validated model: `lrb run` of
//! `docs/examples/thesis-lrb.toml` and `thesis-elastomeric.json` at every thesis axial
//! load gives the critical points that `lrb thesis` prints from the presets, to the digits
//! of `critical_points.csv` (`docs/validation.md` §1, `docs/theory.md` §4: the files take
//! the schema's default tension law).

use std::path::{Path, PathBuf};
use std::process::Command;

use lead_rubber::drivers::{THESIS_AXIAL_LOADS, critical_point_of, monotonic_path};
use lrb_cli::reference::Specimen;
use lrb_cli::thesis::{CRITICAL_POINTS_HEADER, DU, U_MAX};

fn lrb(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(args)
        .output()
        .expect("the lrb binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "lrb {args:?}: {stderr}");
    String::from_utf8(out.stdout).unwrap()
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples")
}

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> TempDir {
        let dir = std::env::temp_dir().join(format!("lrb-default-model-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The `critical_points.csv` cells `(Fcr, ucr)` of a critical point, empty without one.
fn cells(c: Option<lead_rubber::drivers::CriticalPoint>) -> (String, String) {
    c.map_or((String::new(), String::new()), |c| {
        (format!("{:.4}", c.force), format!("{:.4}", c.u))
    })
}

/// `lrb run` of `file` at constant `p` the way `lrb thesis` drives it (apply `p` at
/// `u = 0`, then `u = 0 … U_MAX` in steps of `DU`), and the critical point of its
/// `u`, `F`, `dF_du_P` columns.
fn run_file(tmp: &TempDir, file: &Path, p: f64) -> (String, String) {
    let mut history = format!("u,P\n0,{p}\n");
    for u in monotonic_path(U_MAX, DU) {
        history.push_str(&format!("{u},{p}\n"));
    }
    let h = tmp.0.join(format!("history-P{p}.csv"));
    std::fs::write(&h, history).unwrap();
    let params = file.to_str().unwrap();
    let csv = lrb(&[
        "run",
        "-q",
        "--params",
        params,
        "--history",
        h.to_str().unwrap(),
    ]);
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (iu, i_f, ik) = (col("u"), col("F"), col("dF_du_P"));
    // The first row applies P at u = 0 (committed, not part of the sweep).
    let points: Vec<(f64, f64, f64)> = lines
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect();
            (v[iu], v[i_f], v[ik])
        })
        .collect();
    assert_eq!(points.len(), monotonic_path(U_MAX, DU).len());
    cells(critical_point_of(points))
}

#[test]
fn thesis_parameter_files_give_the_presets_critical_points_to_the_printed_digits() {
    let tmp = TempDir::new();
    let out = tmp.0.join("thesis");
    lrb(&["thesis", "-q", "--out", out.to_str().unwrap()]);
    let table = std::fs::read_to_string(out.join("critical_points.csv")).unwrap();
    let mut lines = table.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some(CRITICAL_POINTS_HEADER));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let mut critical = 0;
    for (specimen, file) in [
        (Specimen::Elastomeric, "thesis-elastomeric.json"),
        (Specimen::Lrb, "thesis-lrb.toml"),
    ] {
        for p in THESIS_AXIAL_LOADS {
            let row = rows
                .iter()
                .find(|r| r[0] == specimen.key() && r[1].parse::<f64>().unwrap() == p)
                .unwrap_or_else(|| panic!("{} at {p} kN missing: {table}", specimen.key()));
            let from_file = run_file(&tmp, &examples().join(file), p);
            assert_eq!(
                (row[2], row[3]),
                (from_file.0.as_str(), from_file.1.as_str()),
                "{file} at P = {p} kN against the preset {}",
                specimen.preset()
            );
            critical += usize::from(!row[2].is_empty());
        }
    }
    // Every loaded sweep has a critical point (P = 0 has none), so the comparison is not
    // between two empty cells.
    assert_eq!(critical, 8, "{table}");
}
