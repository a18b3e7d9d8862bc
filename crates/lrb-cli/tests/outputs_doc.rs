//! `docs/outputs.md` cannot drift: small runs of `lrb run`, `lrb thesis`, `lrb building`
//! (2-D and 3-D) and `lrb ida` write their CSV files, and every column of every header
//! must be listed under that file's heading of the page (a backticked name, or a pattern
//! with `<placeholders>`). Every file must open with its `# units:` line.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

fn lrb(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(args)
        .output()
        .expect("the lrb binary runs");
    assert!(
        o.status.success(),
        "lrb {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lrb-outputs-doc-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Whether `name` matches `pattern`, where each `<…>` of the pattern stands for one or
/// more characters.
fn matches(pattern: &str, name: &str) -> bool {
    match pattern.find('<') {
        None => pattern == name,
        Some(i) => {
            let (lit, rest) = pattern.split_at(i);
            let Some(after) = rest.find('>').map(|j| &rest[j + 1..]) else {
                return pattern == name;
            };
            let Some(tail) = name.strip_prefix(lit) else {
                return false;
            };
            (1..=tail.len())
                .filter(|&k| tail.is_char_boundary(k))
                .any(|k| matches(after, &tail[k..]))
        }
    }
}

/// The backticked spans of `text`.
fn code_spans(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// The page's sections: `(backticked names of the heading, body up to the next heading)`.
fn sections(page: &str) -> Vec<(Vec<&str>, String)> {
    let mut out: Vec<(Vec<&str>, String)> = Vec::new();
    for line in page.lines() {
        if line.starts_with('#') {
            out.push((code_spans(line), String::new()));
        } else if let Some((_, body)) = out.last_mut() {
            body.push_str(line);
            body.push('\n');
        }
    }
    out
}

/// Checks one CSV file, named `key` on the page: its units line, and each header column
/// listed under the heading that names `key`.
fn check(page: &str, key: &str, text: &str, missing: &mut Vec<String>) {
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("# units: force=kN length=mm time=s"),
        "{key}: the first line states the units"
    );
    let header = lines.find(|l| !l.starts_with('#')).expect("a header");
    let sections = sections(page);
    let Some((_, body)) = sections
        .iter()
        .find(|(names, _)| names.iter().any(|n| matches(n, key)))
    else {
        missing.push(format!("{key}: no heading names this file"));
        return;
    };
    let listed = code_spans(body);
    for col in header.split(',') {
        if !listed.iter().any(|n| matches(n, col)) {
            missing.push(format!("{key}: column `{col}`"));
        }
    }
}

/// Every CSV file under `dir`, by its path relative to it.
fn csv_files(dir: &Path, base: &Path, out: &mut Vec<(String, String)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            csv_files(&p, base, out);
        } else if p.extension().is_some_and(|e| e == "csv") {
            let rel = p
                .strip_prefix(base)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            out.push((rel, std::fs::read_to_string(&p).unwrap()));
        }
    }
}

#[test]
fn every_column_the_tools_write_is_listed_in_docs_outputs_md() {
    let page = std::fs::read_to_string(repo("docs/outputs.md")).unwrap();
    let tmp = temp("all");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let mut files: Vec<(String, String)> = Vec::new();

    let history = tmp.join("history.csv");
    std::fs::write(&history, "t,u,P\n0,0,178\n0.1,10,178\n0.2,20,178\n").unwrap();
    let run_out = tmp.join("run.csv");
    lrb(&[
        "run",
        "-q",
        "--preset",
        "thesis-lrb",
        "--history",
        &s(&history),
        "--out",
        &s(&run_out),
    ]);
    files.push((
        "lrb run --out FILE.csv".into(),
        std::fs::read_to_string(&run_out).unwrap(),
    ));

    let thesis = tmp.join("thesis");
    lrb(&["thesis", "-q", "--out", &s(&thesis)]);
    for model in ["building-2d.toml", "building-3d.toml"] {
        let out = tmp.join(model);
        let m = repo(&format!("docs/examples/{model}"));
        lrb(&[
            "building",
            "-q",
            "--model",
            &s(&m),
            "--record",
            "FF01",
            "--duration",
            "0.3",
        ]
        .into_iter()
        .chain(["--no-plots", "--out", &s(&out)])
        .collect::<Vec<_>>());
    }
    let ida = tmp.join("ida");
    let m = repo("docs/examples/building-3d.toml");
    lrb(&[
        "ida",
        "-q",
        "--model",
        &s(&m),
        "--records",
        "FF01",
        "--levels",
        "0.2,0.4",
    ]
    .into_iter()
    .chain(["--duration", "0.3", "--no-plots", "--out", &s(&ida)])
    .collect::<Vec<_>>());
    for dir in [
        &thesis,
        &tmp.join("building-2d.toml"),
        &tmp.join("building-3d.toml"),
        &ida,
    ] {
        csv_files(dir, dir, &mut files);
    }
    for expected in [
        "history.csv",
        "bearings/B1.csv",
        "runs.csv",
        "fragility.csv",
        "critical_points.csv",
    ] {
        assert!(
            files.iter().any(|(k, _)| k == expected),
            "{expected} written"
        );
    }

    let mut missing = Vec::new();
    for (key, text) in &files {
        check(&page, key, text, &mut missing);
    }
    assert!(
        missing.is_empty(),
        "not listed in docs/outputs.md:\n{}",
        missing.join("\n")
    );
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn placeholders_match_one_or_more_characters() {
    assert!(matches("floor<n>.ux", "floor12.ux"));
    assert!(!matches("floor<n>.ux", "floor.ux"));
    assert!(matches("<edp>_p16", "base_shear_kN_p16"));
    assert!(!matches("<edp>_p16", "base_shear_kN_p84"));
    assert!(matches("u", "u") && !matches("u", "w"));
}
