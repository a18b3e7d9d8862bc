//! What `lrb` says: help that matches the behaviour (the parameter file's units, every
//! subcommand listed), usage errors that list every missing option (exit 2), parser
//! errors that keep their excerpt and name the field, and the plausibility warnings
//! (likely unit slips) of every command that reads a parameter file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lrb(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(args)
        .output()
        .unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn example(name: &str) -> String {
    format!("{}/../../docs/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A scratch file of this process and `tag` (the tests run in parallel).
fn scratch(tag: &str, text: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("lrb-messages-{}-{tag}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The thesis LRB file with `from` replaced by `to` (which must occur).
fn thesis_with(tag: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(example("thesis-lrb.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    scratch(tag, &text.replacen(from, to, 1))
}

fn history(tag: &str) -> PathBuf {
    scratch(&format!("{tag}.csv"), "u,w\n0,0\n1,0\n")
}

#[test]
fn short_help_lists_every_subcommand_and_the_about_line_names_them() {
    let o = lrb(&["-h"]);
    assert!(o.status.success());
    let h = stdout(&o);
    for cmd in ["thesis", "run", "check-tangent", "bench", "building", "ida"] {
        assert!(h.contains(&format!("\n  {cmd} ")), "{cmd} missing: {h}");
    }
    let about = h.lines().next().unwrap();
    assert!(
        about.contains("buildings") && about.contains("incremental dynamic analysis"),
        "{about}"
    );
}

#[test]
fn help_says_the_tools_work_in_the_parameter_files_units() {
    let long = stdout(&lrb(&["--help"]));
    assert!(!long.contains("Units: kN, mm, s."), "{long}");
    assert!(long.contains("parameter file's declared units"), "{long}");
    let run = stdout(&lrb(&["run", "--help"]));
    assert!(run.contains("parameter file's declared units"), "{run}");
    assert!(run.contains("parameter file's length unit"), "{run}");
    assert!(!run.contains("`u` (mm)"), "{run}");
    let tangent = stdout(&lrb(&["check-tangent", "--help"]));
    assert!(
        tangent.contains("parameter file's declared units"),
        "{tangent}"
    );
    for cmd in ["building", "ida"] {
        let h = stdout(&lrb(&[cmd, "--help"]));
        assert!(h.contains("kN, mm, s"), "{cmd}: {h}");
    }
    assert!(long.contains("--strict"), "{long}");
}

/// An N-m-s file (u in m, P in N) runs in its own units: the same forces as the kN-mm-s
/// preset, times 1000 (kN → N), at the same deformation (mm → m).
#[test]
fn run_works_in_the_files_units() {
    let mm = scratch("mm.csv", "u,P\n0,0\n50,178\n");
    let m = scratch("m.csv", "u,P\n0,0\n0.05,178000\n");
    let si = scratch(
        "si.toml",
        &lead_rubber::BearingParams::preset("thesis-lrb")
            .unwrap()
            .spec()
            .to_units(&lead_rubber::params::UNIT_SYSTEMS[1])
            .map(|spec| toml::to_string(&spec).unwrap())
            .unwrap(),
    );
    let a = lrb(&["run", "--preset", "thesis-lrb", "--history", s(&mm)]);
    let b = lrb(&["run", "--params", s(&si), "--history", s(&m)]);
    assert!(a.status.success() && b.status.success(), "{}", stderr(&b));
    assert!(
        stderr(&b).is_empty(),
        "an N-m-s thesis bearing is plausible: {}",
        stderr(&b)
    );
    let col = |o: &Output, name: &str| -> f64 {
        let t = stdout(o);
        let mut lines = t.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let last: Vec<&str> = lines.next_back().unwrap().split(',').collect();
        let i = header.iter().position(|h| *h == name).unwrap();
        last[i].parse().unwrap()
    };
    let (fa, fb) = (col(&a, "F"), col(&b, "F"));
    assert!(fa > 1.0, "{fa}");
    assert!(
        (fb / (1000.0 * fa) - 1.0).abs() < 1e-9,
        "F {fa} kN vs {fb} N"
    );
}

#[test]
fn ida_lists_every_missing_required_option_at_once_and_exits_2() {
    let o = lrb(&["ida"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    for opt in ["--model <FILE.toml>", "--records <SET>...", "--out <DIR>"] {
        assert!(e.contains(&format!("\n  {opt}")), "{opt} not listed: {e}");
    }
    let help = stdout(&lrb(&["ida", "--help"]));
    let usage = help
        .lines()
        .find(|l| l.starts_with("Usage: lrb ida"))
        .unwrap();
    assert!(
        usage.contains("--model <FILE.toml>")
            && usage.contains("--records")
            && usage.contains("--out"),
        "{usage}"
    );
    // The database subcommands do not need the campaign's options.
    let o = lrb(&["ida", "export", "--db", "/nonexistent/ida.sqlite"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(!stderr(&o).contains("--records"), "{}", stderr(&o));
}

#[test]
fn a_toml_error_keeps_its_excerpt_lines_and_speaks_plainly() {
    let h = history("toml");
    let p = thesis_with("count.toml", "rubber_layers = 20", "rubber_layers = 20.5");
    let o = lrb(&["run", "--params", s(&p), "--history", s(&h)]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    let lines: Vec<&str> = e.lines().collect();
    assert!(lines[0].starts_with("error: ") && lines.len() > 2, "{e}");
    assert!(lines[0].contains("geometry.rubber_layers"), "{e}");
    assert!(lines[1..].iter().all(|l| l.starts_with("  ")), "{e}");
    assert!(
        lines.iter().any(|l| l.contains("| rubber_layers = 20.5")),
        "{e}"
    );
    assert!(
        lines
            .iter()
            .any(|l| l.trim_start().starts_with("| ") && l.contains("^^^^")),
        "{e}"
    );
    assert!(
        e.contains("expected an integer") && !e.contains("i64"),
        "{e}"
    );
    let p = thesis_with("typo.toml", "shear_softening", "shear_softenin");
    let e = stderr(&lrb(&["run", "--params", s(&p), "--history", s(&h)]));
    assert!(
        e.starts_with("error: ") && e.contains("rubber.shear_softenin: "),
        "{e}"
    );
}

#[test]
fn a_unit_slip_is_a_warning_on_stderr_and_an_error_with_strict() {
    let h = history("slip");
    let p = thesis_with(
        "slip.toml",
        "shear_modulus = 1.08e-3",
        "shear_modulus = 0.4",
    );
    let o = lrb(&["run", "-q", "--params", s(&p), "--history", s(&h)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    let warning = e.lines().find(|l| l.starts_with("warning: ")).expect(&e);
    assert!(
        warning.contains("rubber.shear_modulus = 0.4 kN/mm^2 = 400 MPa"),
        "{warning}"
    );
    assert!(warning.contains("did you write MPa?"), "{warning}");
    for cmd in [
        ["run", "--history", s(&h)].as_slice(),
        &["check-tangent", "--samples", "1"],
    ] {
        let mut a = vec!["--strict", cmd[0], "--params", s(&p)];
        a.extend(&cmd[1..]);
        let o = lrb(&a);
        assert_eq!(o.status.code(), Some(1), "{cmd:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.starts_with("error: ") && e.contains("rubber.shear_modulus"),
            "{e}"
        );
        assert!(stdout(&o).is_empty(), "nothing run: {}", stdout(&o));
    }
    // The shipped file is silent, strict or not.
    let good = example("thesis-lrb.toml");
    let o = lrb(&["run", "--strict", "--params", &good, "--history", s(&h)]);
    assert!(
        o.status.success() && stderr(&o).is_empty(),
        "{}",
        stderr(&o)
    );
}

/// `lrb building` (and `lrb ida`) read their bearings' parameter files through the model
/// file: a slip there, or a file not in the model's kN-mm-s, is named before anything
/// runs, and `--strict` refuses it.
#[test]
fn building_names_its_parameter_files_slips_and_units() {
    let model = std::fs::read_to_string(example("building-2d.toml")).unwrap();
    let params = std::fs::read_to_string(example("full-scale-lrb.toml")).unwrap();
    let slip = scratch(
        "b-slip.toml",
        &params.replace("shear_modulus = 0.4e-3", "shear_modulus = 0.4"),
    );
    let si = scratch("b-si.toml", &format!("units = \"N-mm-s\"\n{params}"));
    for (tag, file, needle) in [
        ("slip", &slip, "rubber.shear_modulus = 0.4 kN/mm^2"),
        ("units", &si, "declares units = \"N-mm-s\""),
    ] {
        let m = scratch(
            &format!("b-model-{tag}.toml"),
            &model.replace(
                "params = \"full-scale-lrb.toml\"",
                &format!("params = {:?}", s(file)),
            ),
        );
        let o = lrb(&[
            "building",
            "--strict",
            "--model",
            s(&m),
            "--record",
            "FF01",
            "--out",
            "/nonexistent/out",
        ]);
        assert_eq!(o.status.code(), Some(1), "{tag}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.starts_with("error: bearings[0].params"), "{tag}: {e}");
        assert!(e.contains(needle), "{tag}: {e}");
        let o = lrb(&[
            "ida",
            "--strict",
            "--model",
            s(&m),
            "--records",
            "FF01",
            "--levels",
            "0.1",
            "--out",
            "/nonexistent/out",
        ]);
        assert_eq!(o.status.code(), Some(1), "{tag}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{tag}: {}", stderr(&o));
    }
}

#[test]
fn a_failed_row_counts_the_rows_written_in_words() {
    let h = scratch("far.csv", "u,w\n0,0\n1e9,0\n");
    let o = lrb(&["run", "--preset", "thesis-lrb", "--history", s(&h)]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("(1 row written to standard output)"), "{e}");
    let h = scratch("far0.csv", "u,w\n1e9,0\n");
    let e = stderr(&lrb(&["run", "--preset", "thesis-lrb", "--history", s(&h)]));
    assert!(e.contains("(0 rows written"), "{e}");
}
