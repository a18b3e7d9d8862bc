//! End-to-end tests of the `lrb` binary: run it as a user would and check its files,
//! its output and its failure modes. The thesis reference values come from the same
//! table as the `lrb thesis` printout (`lrb_cli::reference`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{SystemTime, UNIX_EPOCH};

use lrb_cli::reference::{Specimen, thesis_critical_points};

/// The output columns promised by `lrb run` (the contract, written out here on purpose
/// rather than imported).
const REQUIRED: [&str; 14] = [
    "u",
    "w",
    "F",
    "P",
    "theta",
    "s",
    "v",
    "F_L",
    "z",
    "K_uu",
    "K_uw",
    "K_wu",
    "K_ww",
    "iterations",
];

const LOADS: [f64; 5] = [0.0, 89.0, 178.0, 268.0, 356.0];

fn lrb(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(args)
        .output()
        .expect("the lrb binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let nanos = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir().join(format!(
            "lrb-cli-test-{name}-{}-{nanos}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn file(&self, name: &str, contents: &str) -> String {
        let p = self.0.join(name);
        std::fs::write(&p, contents).unwrap();
        p.to_string_lossy().into_owned()
    }

    fn path(&self, name: &str) -> String {
        self.0.join(name).to_string_lossy().into_owned()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn assert_success(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what}: exit {:?}, stderr: {}",
        out.status.code(),
        text(&out.stderr)
    );
}

/// Exit code 1, exactly one stderr line starting with `error:` (further lines, a
/// parser's excerpt, indented under it), no panic; returns the message on one line.
fn assert_clean_error(out: &Output, what: &str) -> String {
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{what}: stderr: {err}");
    assert!(!err.contains("panicked"), "{what}: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines[0].starts_with("error: "), "{what}: {err}");
    assert!(
        lines[1..].iter().all(|l| l.starts_with("  ")),
        "{what}: one error, continuation lines indented: {err:?}"
    );
    lrb_cli::one_line(&err)
}

/// A parsed CSV: header and numeric rows (empty cells as NaN).
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn parse(s: &str) -> Csv {
        let mut lines = s.lines().filter(|l| !l.starts_with('#'));
        let header = lines
            .next()
            .expect("header")
            .split(',')
            .map(str::to_string)
            .collect::<Vec<_>>();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|c| {
                        if c.is_empty() {
                            f64::NAN
                        } else {
                            c.parse().unwrap()
                        }
                    })
                    .collect::<Vec<f64>>()
            })
            .collect::<Vec<_>>();
        for r in &rows {
            assert_eq!(r.len(), header.len(), "ragged CSV row");
        }
        Csv { header, rows }
    }

    fn read(path: &Path) -> Csv {
        Csv::parse(&std::fs::read_to_string(path).unwrap())
    }

    fn col(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[i]).collect()
    }

    fn assert_required_columns(&self) {
        for c in REQUIRED {
            assert!(self.header.iter().any(|h| h == c), "missing column {c}");
        }
    }
}

fn tag(p: f64) -> String {
    format!("P{p}")
}

#[test]
fn thesis_reproduces_the_reference_table_and_writes_every_file() {
    let tmp = TempDir::new("thesis");
    let out = lrb(&["thesis", "--out", &tmp.path("out")]);
    assert_success(&out, "lrb thesis");
    let dir = tmp.0.join("out");
    let stdout = text(&out.stdout);
    assert!(stdout.contains("thesis model"), "{stdout}");

    // Critical points against the thesis model column.
    let cp = std::fs::read_to_string(dir.join("critical_points.csv")).unwrap();
    let mut lines = cp.lines();
    assert_eq!(lines.next(), Some("# units: force=kN length=mm time=s"));
    assert_eq!(lines.next(), Some("model,P_kN,Fcr_kN,ucr_mm"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 10, "{cp}");
    for reference in thesis_critical_points() {
        let key = reference.specimen.key();
        let matching: Vec<_> = rows
            .iter()
            .filter(|r| r[0] == key && r[1].parse::<f64>().unwrap() == reference.p)
            .collect();
        assert_eq!(matching.len(), 1, "{key} at {} kN: {cp}", reference.p);
        let r = matching[0];
        assert_eq!(r.len(), 4);
        match reference.thesis_model {
            None => assert_eq!((r[2], r[3]), ("", ""), "{key} at {} kN", reference.p),
            Some(m) => {
                let f: f64 = r[2].parse().unwrap();
                let u: f64 = r[3].parse().unwrap();
                let tol_f = (0.05 * m.force).max(0.15);
                assert!(
                    (f - m.force).abs() <= tol_f,
                    "{key} P = {}: Fcr {f} vs thesis {}",
                    reference.p,
                    m.force
                );
                assert!(
                    (u - m.u).abs() <= 5.0,
                    "{key} P = {}: ucr {u} vs thesis {}",
                    reference.p,
                    m.u
                );
            }
        }
    }

    // Figures: real SVG documents with their legends and axis labels.
    let load_labels: Vec<String> = LOADS.iter().map(|p| format!("P = {p} kN")).collect();
    for s in Specimen::ALL {
        for fig in ["monotonic", "shortening"] {
            let svg = std::fs::read_to_string(dir.join(format!("{fig}_{}.svg", s.key())))
                .unwrap_or_else(|e| panic!("{fig}_{}.svg: {e}", s.key()));
            assert!(svg.starts_with("<svg"), "{fig}_{}.svg", s.key());
            assert!(svg.contains("u [mm]"));
            for l in &load_labels {
                assert!(svg.contains(l.as_str()), "{fig}_{}.svg lacks {l}", s.key());
            }
        }
        let svg = std::fs::read_to_string(dir.join(format!("monotonic_{}.svg", s.key()))).unwrap();
        assert!(svg.contains("F [kN]"));
        assert!(svg.contains("critical point (this model)"));
        assert!(svg.contains("critical point (thesis model)"));
    }
    let svg = std::fs::read_to_string(dir.join("cyclic_lrb.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    for l in ["P = 178 kN", "P = 268 kN", "P = 356 kN", "u [mm]", "F [kN]"] {
        assert!(svg.contains(l), "cyclic_lrb.svg lacks {l}");
    }

    // Curve files: the `lrb run` columns, the whole path, P held constant.
    for s in Specimen::ALL {
        for p in LOADS {
            let csv = Csv::read(&dir.join(format!("monotonic_{}_{}.csv", s.key(), tag(p))));
            csv.assert_required_columns();
            assert_eq!(csv.rows.len(), 151);
            assert_eq!(*csv.col("u").last().unwrap(), 150.0);
            for got in csv.col("P") {
                assert!((got - p).abs() <= 1e-8 * (p + 1.0), "{got} vs {p}");
            }
        }
    }
    for (p, a) in [(178.0, 150.0), (268.0, 125.0), (356.0, 100.0)] {
        let csv = Csv::read(&dir.join(format!("cyclic_lrb_{}.csv", tag(p))));
        csv.assert_required_columns();
        assert_eq!(csv.rows.len(), 1 + 2 * 4 * a as usize);
        let u = csv.col("u");
        assert_eq!(u.iter().copied().fold(f64::MIN, f64::max), a);
        assert_eq!(u.iter().copied().fold(f64::MAX, f64::min), -a);
        // The lead dissipates energy: the loop encloses positive area (∮F du > 0).
        let f = csv.col("F");
        let work: f64 = (1..u.len())
            .map(|i| 0.5 * (f[i] + f[i - 1]) * (u[i] - u[i - 1]))
            .sum();
        assert!(work > 100.0, "dissipated {work} kN mm at P = {p}");
    }
}

#[test]
fn run_with_prescribed_shortening_and_axial_load() {
    let tmp = TempDir::new("run");
    let us: Vec<f64> = (0..=10).map(|i| 3.0 * f64::from(i)).collect();
    let mut hw = String::from("u,w\n");
    for u in &us {
        hw.push_str(&format!("{u},0.4\n"));
    }
    let hw = tmp.file("hw.csv", &hw);
    let out = lrb(&["run", "--preset", "thesis-lrb", "--history", &hw]);
    assert_success(&out, "run w-history to stdout");
    let csv = Csv::parse(&text(&out.stdout));
    csv.assert_required_columns();
    assert_eq!(csv.rows.len(), us.len());
    assert_eq!(csv.col("u"), us);
    assert!(csv.col("w").iter().all(|&w| w == 0.4));
    assert!(csv.col("P").iter().all(|&p| p > 0.0), "w > 0 compresses");

    // P prescribed, with comments, blank lines and an ignored extra column.
    let ps = [50.0, 100.0, 150.0, 178.0, 178.0, 120.0];
    let mut hp = String::from("# a history prescribing P\nstep,u,P\n\n");
    for (i, p) in ps.iter().enumerate() {
        hp.push_str(&format!("{i},{},{p}\n", 10.0 * i as f64));
    }
    let hp = tmp.file("hp.csv", &hp);
    let res = tmp.path("out_p.csv");
    let out = lrb(&[
        "run",
        "--preset",
        "thesis-lrb",
        "--history",
        &hp,
        "--out",
        &res,
    ]);
    assert_success(&out, "run P-history");
    assert!(out.stdout.is_empty(), "--out keeps stdout clean");
    let csv = Csv::read(Path::new(&res));
    csv.assert_required_columns();
    assert_eq!(csv.rows.len(), ps.len());
    for (got, want) in csv.col("P").iter().zip(ps) {
        assert!((got - want).abs() <= 1e-8 * want, "P {got} vs {want}");
    }
    assert!(csv.col("iterations").iter().skip(1).all(|&n| n >= 1.0));
}

#[test]
fn elastomeric_shear_force_is_odd_in_u() {
    let tmp = TempDir::new("odd");
    let mut results = Vec::new();
    for sign in [1.0, -1.0] {
        let mut h = String::from("u,w\n");
        for i in 0..=20 {
            h.push_str(&format!("{},0.3\n", sign * 4.0 * f64::from(i)));
        }
        let h = tmp.file(&format!("h{sign}.csv"), &h);
        let out = lrb(&["run", "--preset", "thesis-elastomeric", "--history", &h]);
        assert_success(&out, "run elastomeric");
        results.push(Csv::parse(&text(&out.stdout)));
    }
    let (fp, fm) = (results[0].col("F"), results[1].col("F"));
    let (pp, pm) = (results[0].col("P"), results[1].col("P"));
    assert!(fp.last().unwrap() > &1.0, "the push produces shear");
    for i in 0..fp.len() {
        assert!(
            (fp[i] + fm[i]).abs() <= 1e-9 * (1.0 + fp[i].abs()),
            "F odd at row {i}"
        );
        assert!(
            (pp[i] - pm[i]).abs() <= 1e-9 * (1.0 + pp[i].abs()),
            "P even at row {i}"
        );
    }
}

/// A JSON file stating the preset's bearing and its tension law (the thesis's plateau
/// without damage; a file's default law has memory) gives the preset's output digit for
/// digit.
#[test]
fn json_parameters_give_the_preset_results() {
    let tmp = TempDir::new("json");
    let params = tmp.file(
        "e.json",
        r#"{"geometry": {"outer_diameter": 152, "inner_diameter": 30,
             "rubber_layer_thickness": 3, "rubber_layers": 20, "shim_thickness": 3},
            "rubber": {"shear_modulus": 1.08e-3, "shape_factor": "hole-free",
                       "tension_envelope": "plateau", "tension_damage": 0}}"#,
    );
    // The preset's tension law written out: with the schema's default law (Kumar with
    // damage) the axial shortening is the springs' extension, equal to the preset's only
    // to round-off (docs/theory.md §4).
    let h = tmp.file("h.csv", "u,P\n0,100\n20,100\n40,100\n");
    let a = lrb(&["run", "--params", &params, "--history", &h]);
    let b = lrb(&["run", "--preset", "thesis-elastomeric", "--history", &h]);
    assert_success(&a, "json params");
    assert_success(&b, "preset");
    assert_eq!(text(&a.stdout), text(&b.stdout));
}

#[test]
fn a_failed_step_names_the_row_and_keeps_the_rows_done() {
    let tmp = TempDir::new("fail");
    // 1000 kN of tension exceeds the cavitation capacity (about 56 kN).
    let h = tmp.file("h.csv", "u,P\n0,100\n5,100\n10,-1000\n15,100\n");
    let res = tmp.path("out.csv");
    let out = lrb(&[
        "run",
        "--preset",
        "thesis-lrb",
        "--history",
        &h,
        "--out",
        &res,
    ]);
    let err = assert_clean_error(&out, "tension beyond capacity");
    assert!(err.contains("history row 3"), "{err}");
    assert!(err.contains("line 4"), "{err}");
    assert_eq!(Csv::read(Path::new(&res)).rows.len(), 2);
}

#[test]
fn bad_inputs_give_one_clean_error_line() {
    let tmp = TempDir::new("bad");
    let good = tmp.file("good.csv", "u,w\n0,0\n1,0.1\n");
    let geometry = |inner: &str, extra: &str| {
        format!(
            "[geometry]\nouter_diameter = 152\ninner_diameter = {inner}\n\
             rubber_layer_thickness = 3\nrubber_layers = 20\nshim_thickness = 3\n{extra}\n\
             [rubber]\nshear_modulus = 1.08e-3\nshape_factor = \"hole-free\"\n"
        )
    };
    let unknown_field = tmp.file("unknown.toml", &geometry("30", "hole_depth = 4"));
    let invalid = tmp.file("invalid.toml", &geometry("200", ""));
    let no_u = tmp.file("no_u.csv", "x,w\n0,0\n");
    let no_axial = tmp.file("no_axial.csv", "u,t\n0,0\n");
    let non_numeric = tmp.file("nn.csv", "u,w\n0,0\n1,abc\n");
    let missing = tmp.path("missing.csv");
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (
            vec!["run", "--preset", "no-such-preset", "--history", &good],
            &["no-such-preset", "thesis-lrb"],
        ),
        (
            vec!["bench", "--preset", "no-such-preset"],
            &["no-such-preset"],
        ),
        (
            vec!["run", "--preset", "thesis-lrb", "--history", &missing],
            &["missing.csv"],
        ),
        (
            vec!["check-tangent", "--params", &missing],
            &["missing.csv"],
        ),
        (
            vec!["run", "--preset", "thesis-lrb", "--history", &no_u],
            &["`u`"],
        ),
        (
            vec!["run", "--preset", "thesis-lrb", "--history", &no_axial],
            &["`w`", "`P`"],
        ),
        (
            vec!["run", "--params", &unknown_field, "--history", &good],
            &["hole_depth"],
        ),
        (
            vec!["run", "--params", &invalid, "--history", &good],
            &["geometry.inner_diameter"],
        ),
        (
            vec!["run", "--preset", "thesis-lrb", "--history", &non_numeric],
            &["nn.csv", "line 3", "column 2", "abc"],
        ),
    ];
    for (args, needles) in cases {
        let out = lrb(&args);
        let what = args.join(" ");
        let err = assert_clean_error(&out, &what);
        for n in needles {
            assert!(err.contains(n), "{what}: `{err}` lacks `{n}`");
        }
    }
}

#[test]
fn usage_errors_exit_2() {
    for args in [
        vec!["run"],
        vec!["run", "--preset", "thesis-lrb"],
        vec!["bench", "--preset", "thesis-lrb", "--params", "x.toml"],
        vec!["check-tangent", "--preset", "thesis-lrb", "--samples", "0"],
        vec!["frobnicate"],
    ] {
        let out = lrb(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!text(&out.stderr).contains("panicked"));
    }
}

#[test]
fn check_tangent_passes_and_fails_on_its_threshold() {
    let out = lrb(&[
        "check-tangent",
        "--preset",
        "thesis-lrb",
        "--samples",
        "200",
    ]);
    assert_success(&out, "check-tangent");
    let s = text(&out.stdout);
    let worst: f64 = s
        .split("worst relative error ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no worst error in {s}"));
    assert!((0.0..=1e-6).contains(&worst), "{worst}");
    assert!(
        s.contains("skipped near kinks") && s.contains("coverage:"),
        "{s}"
    );
    assert!(s.contains("\ndropped: 0 (0 failures"), "{s}");

    let out = lrb(&[
        "check-tangent",
        "--preset",
        "thesis-lrb",
        "--samples",
        "20",
        "--max-error",
        "1e-300",
    ]);
    let err = assert_clean_error(&out, "impossible threshold");
    assert!(err.contains("exceeds"), "{err}");
}

#[test]
fn bench_prints_one_line_with_a_number() {
    let out = lrb(&["bench", "--preset", "thesis-lrb", "--repeats", "3"]);
    assert_success(&out, "bench");
    let s = text(&out.stdout);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines.len(), 1, "{s}");
    assert!(lines[0].contains("ns per state determination"), "{s}");
    let ns: f64 = lines[0]
        .split("median ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no number in {s}"));
    assert!(ns > 0.0 && ns < 1e8, "{ns}");
}

#[test]
fn every_subcommand_has_help() {
    for args in [
        vec!["--help"],
        vec!["thesis", "--help"],
        vec!["run", "--help"],
        vec!["check-tangent", "--help"],
        vec!["bench", "--help"],
        vec!["help", "run"],
    ] {
        let out = lrb(&args);
        assert_success(&out, &args.join(" "));
        assert!(text(&out.stdout).contains("Usage: lrb"), "{args:?}");
    }
}

#[test]
fn check_tangent_of_the_spatial_bearing() {
    let out = lrb(&[
        "check-tangent",
        "--preset",
        "thesis-lrb",
        "--samples",
        "100",
        "--spatial",
    ]);
    assert_success(&out, "check-tangent --spatial");
    let s = text(&out.stdout);
    assert!(s.contains("(spatial)") && s.contains("coverage:"), "{s}");
    assert!(s.contains("\ndropped: 0 (0 failures"), "{s}");
    let worst: f64 = s
        .split("worst relative error ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no worst error in {s}"));
    assert!((0.0..=1e-6).contains(&worst), "{worst}");
}

/// `lrb plot` draws `F` against `u` of an `lrb run` output, its axes labelled with the
/// units of the file's `# units:` line; a missing column is one error line.
#[test]
fn plot_draws_the_hysteresis_of_a_run_with_the_files_units() {
    let tmp = TempDir::new("plot");
    let h = tmp.file("h.csv", "u,P\n0,178\n20,178\n40,178\n20,178\n0,178\n");
    let res = tmp.path("out.csv");
    let run = lrb(&[
        "run",
        "--preset",
        "thesis-lrb",
        "--history",
        &h,
        "--out",
        &res,
    ]);
    assert_success(&run, "run");
    let svg = tmp.path("out.svg");
    assert_success(&lrb(&["plot", &res, "--out", &svg]), "plot");
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(
        svg.starts_with("<svg width=\"900\" height=\"650\""),
        "{}",
        &svg[..80]
    );
    assert!(svg.contains("u [mm]") && svg.contains("F [kN]"), "{svg}");
    let bad = lrb(&["plot", &res, "--y", "nope"]);
    let err = assert_clean_error(&bad, "missing column");
    assert!(err.contains("no column `nope`"), "{err}");
}

/// `lrb run`'s units line is the parameter file's declared units (here the preset
/// converted to N-m-s), and `lrb plot` labels the axes with them.
#[test]
fn run_output_states_the_parameter_files_units() {
    use lead_rubber::BearingParams;
    use lead_rubber::params::UnitSystem;
    let tmp = TempDir::new("units");
    let kn_mm = BearingParams::preset("thesis-lrb").unwrap();
    let si = kn_mm
        .spec()
        .to_units(&UnitSystem::parse("N-m-s").unwrap())
        .unwrap();
    let params = tmp.file("si.toml", &BearingParams::new(si).unwrap().to_toml_string());
    let h = tmp.file("h.csv", "u,P\n0,178000\n0.02,178000\n");
    let res = tmp.path("out.csv");
    let run = lrb(&["run", "--params", &params, "--history", &h, "--out", &res]);
    assert_success(&run, "run");
    let csv = std::fs::read_to_string(&res).unwrap();
    assert_eq!(
        csv.lines().next(),
        Some("# units: force=N length=m time=s"),
        "{csv}"
    );
    let svg = tmp.path("out.svg");
    assert_success(&lrb(&["plot", &res, "--out", &svg]), "plot");
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.contains("u [m]") && svg.contains("F [N]"), "{svg}");
}
