//! Output that cannot be written is a failure, and every usage error names its flag
//! (`docs/reliability.md` §4).

use std::process::{Command, Stdio};

fn lrb() -> Command {
    Command::new(env!("CARGO_BIN_EXE_lrb"))
}

/// A deformation history of `n` rows in a scratch file of its own (`tag`: the tests run
/// in parallel).
fn history(tag: &str, n: usize) -> std::path::PathBuf {
    let name = format!("lrb-output-errors-{}-{tag}.csv", std::process::id());
    let path = std::env::temp_dir().join(name);
    let mut text = String::from("u,w\n");
    for i in 0..n {
        text += &format!("{},0.1\n", (i % 100) as f64 * 0.5);
    }
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_closed_standard_output_fails_the_run() {
    let h = history("closed", 20_000);
    let mut child = lrb()
        .args(["run", "--preset", "thesis-lrb", "--history"])
        .arg(&h)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before anything is read
    let out = child.wait_with_output().unwrap();
    let _ = std::fs::remove_file(&h);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("cannot write standard output"), "{err}");
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_fails_the_run() {
    let h = history("full", 100);
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = lrb()
        .args(["run", "--preset", "thesis-lrb", "--history"])
        .arg(&h)
        .stdout(full)
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&h);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("No space left"));
}

#[test]
fn a_negative_count_is_refused_naming_its_flag() {
    for (cmd, flag) in [("check-tangent", "--samples"), ("bench", "--repeats")] {
        let out = lrb()
            .args([cmd, "--preset", "thesis-lrb", flag, "-1"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(flag), "{cmd} {flag} -1: {err}");
    }
}
