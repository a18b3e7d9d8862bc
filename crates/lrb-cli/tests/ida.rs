//! `lrb ida` end to end on the 3-D sample building: a small campaign writes every
//! output and `report` / `export` reproduce them from the database; SIGINT keeps the
//! finished runs and a re-run completes the campaign identically; bad input gives one
//! `error:` line and writes nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use lrb_campaign::store::Store;

fn lrb(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(args)
        .output()
        .expect("the lrb binary runs")
}

fn sample() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/examples/building-3d.toml")
        .to_string_lossy()
        .into_owned()
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lrb-ida-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A campaign of 2 records x 3 levels, the first `duration` seconds of each.
fn campaign_args<'a>(out: &'a Path, duration: &'a str, jobs: &'a str) -> Vec<&'a str> {
    vec![
        "ida",
        "--records",
        "FF01,FF02",
        "--levels",
        "0.2,0.5,0.9",
        "--duration",
        duration,
        "--jobs",
        jobs,
        "--out",
        s(out),
    ]
}

fn with_model<'a>(mut args: Vec<&'a str>, model: &'a str) -> Vec<&'a str> {
    args.extend(["--model", model]);
    args
}

fn dump(db: &Path) -> String {
    Store::open(db).unwrap().dump(false).unwrap()
}

#[test]
fn ida_runs_a_small_campaign_and_writes_every_output() {
    let out = temp("small");
    let model = sample();
    let o = lrb(&with_model(campaign_args(&out, "6", "2"), &model));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("intensity measure: 5%-damped"), "{err}");
    let summary = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(summary.contains("6 runs: "), "{summary}");
    for f in [
        "ida.sqlite",
        "summary.txt",
        "runs.csv",
        "collapse.csv",
        "stats.csv",
        "fragility.csv",
        "ida-curves.svg",
        "fragility.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    // The units line, the header and six runs.
    assert_eq!(runs.lines().count(), 8, "{runs}");
    assert!(runs.contains(",collapsed,isolator_displacement,"), "{runs}");
    let db = out.join("ida.sqlite");
    let e = lrb(&["ida", "export", "--db", s(&db)]);
    assert!(e.status.success());
    assert_eq!(String::from_utf8_lossy(&e.stdout), runs);
    let again = out.join("again");
    let r = lrb(&["ida", "report", "-q", "--db", s(&db), "--out", s(&again)]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert_eq!(
        std::fs::read_to_string(again.join("summary.txt")).unwrap(),
        summary
    );
}

/// Waits until the database at `db` holds at least one run.
fn wait_for_a_run(db: &Path, limit: Duration) {
    let start = Instant::now();
    while start.elapsed() < limit {
        if Store::open(db).and_then(|s| s.count()).is_ok_and(|n| n > 0) {
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("no run stored within {limit:?}");
}

#[test]
fn sigint_keeps_finished_runs_and_a_rerun_completes_the_campaign() {
    let (out, full) = (temp("sigint"), temp("sigint-full"));
    let model = sample();
    let args = with_model(campaign_args(&out, "8", "1"), &model);
    let child = Command::new(env!("CARGO_BIN_EXE_lrb"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let db = out.join("ida.sqlite");
    wait_for_a_run(&db, Duration::from_secs(60));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("error: interrupted"), "{err}");
    let kept = Store::open(&db).unwrap().count().unwrap();
    assert!((1..6).contains(&kept), "kept {kept}");
    let o = lrb(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = lrb(&with_model(campaign_args(&full, "8", "2"), &model));
    assert!(o.status.success());
    assert_eq!(dump(&db), dump(&full.join("ida.sqlite")));
}

fn one_error_line(o: &Output) -> String {
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(lines.len(), 1, "{err}");
    lines[0].to_string()
}

#[test]
fn bad_inputs_fail_in_one_line_and_write_nothing() {
    let out = temp("bad");
    std::fs::create_dir_all(&out).unwrap();
    let model = sample();
    let base = |recs: &'static str| {
        let mut a = vec!["ida", "-q", "--model", &model, "--records", recs];
        a.extend(["--levels", "0.1", "--duration", "1", "--out", s(&out)]);
        a
    };
    let e = one_error_line(&lrb(&base("FF01a,FF02")));
    assert!(e.contains("unpaired: FF01"), "{e}");
    let e = one_error_line(&lrb(&base("FF42")));
    assert!(e.contains("FF42"), "{e}");
    let mut a = base("FF01");
    a.extend(["--period", "0"]);
    let e = one_error_line(&lrb(&a));
    assert!(e.contains("--period 0"), "{e}");
    assert!(!out.join("ida.sqlite").exists(), "nothing written");
    // A database of another model: copy the sample, run, edit, run again.
    let dir = temp("bad-model");
    std::fs::create_dir_all(&dir).unwrap();
    let params = Path::new(&model).with_file_name("full-scale-lrb.toml");
    let text = std::fs::read_to_string(&model).unwrap().replace(
        "params = \"full-scale-lrb.toml\"",
        &format!("params = {:?}", s(&params)),
    );
    let copy = dir.join("model.toml");
    std::fs::write(&copy, &text).unwrap();
    let mut a = vec!["ida", "-q", "--model", s(&copy), "--records", "FF01"];
    a.extend(["--levels", "0.1", "--duration", "1", "--out", s(&dir)]);
    assert!(lrb(&a).status.success());
    let before = std::fs::read(dir.join("ida.sqlite")).unwrap();
    std::fs::write(&copy, text.replace("ratio = 0.05", "ratio = 0.03")).unwrap();
    let e = one_error_line(&lrb(&a));
    assert!(e.contains("the model changed"), "{e}");
    assert_eq!(std::fs::read(dir.join("ida.sqlite")).unwrap(), before);
    let e = one_error_line(&lrb(&[
        "ida",
        "merge",
        "--out",
        s(&dir.join("m.sqlite")),
        s(&dir.join("ida.sqlite")),
    ]));
    assert!(e.contains("is not a shard"), "{e}");
}

/// A bearing limit state named in `[collapse] bearing_limit_states` is a collapse
/// criterion: FF01 × 4 (the first 10.5 s) collapses by the first shear rupture, at the
/// time `lrb building` reports for it (8.90 s, `docs/validation.md` §5), and the run
/// records the criterion.
#[test]
fn a_bearing_limit_state_in_the_collapse_table_ends_the_run_as_collapse() {
    let model = sample();
    let dir = temp("bearing-limit");
    std::fs::create_dir_all(&dir).unwrap();
    let params = Path::new(&model).with_file_name("full-scale-lrb.toml");
    let text = std::fs::read_to_string(&model).unwrap().replace(
        "params = \"full-scale-lrb.toml\"",
        &format!("params = {:?}", s(&params)),
    );
    let (start, end) = (
        text.find("[collapse]").unwrap(),
        text.find("[analysis]").unwrap(),
    );
    let text = format!(
        "{}[collapse]\nbearing_limit_states = [\"shear_rupture\"]\n\n{}",
        &text[..start],
        &text[end..]
    );
    let copy = dir.join("model.toml");
    std::fs::write(&copy, &text).unwrap();
    let mut a = vec!["ida", "-q", "--model", s(&copy), "--records", "FF01"];
    a.extend(["--im", "scale", "--levels", "4", "--duration", "10.5"]);
    a.extend(["--out", s(&dir)]);
    let o = lrb(&a);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let runs = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let mut lines = runs.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(col("status"), "collapsed", "{runs}");
    assert_eq!(col("ended_by"), "shear_rupture", "{runs}");
    let t: f64 = col("end_time_s").parse().unwrap();
    assert!((t - 8.90).abs() < 0.005, "ended at {t} s");
    let _ = std::fs::remove_dir_all(&dir);
}
