//! Builds the C example host `ffi/examples/sdof.c` with the system C compiler (C99,
//! pedantic, warnings as errors) against the committed header and the `staticlib` built by
//! this `cargo test` run, runs it on the shipped ground motion, and checks its output
//! against the same Newmark/Newton analysis written in Rust on the Rust API: every step's
//! Newton iteration count and the peak displacement agree exactly.

use std::process::Command;
use std::sync::Arc;

use lead_rubber::{
    Bearing2d, BearingParams, Input2d, State2d, TangentKind, initial_step, integrate,
};
use lead_rubber_ffi_tests::*;

const RECORD: &str = "ffi/examples/data/FF02a_NORTHR_LOS000.csv";
const BEARING: &str = "ffi/examples/data/lrb-700.toml";
const G: f64 = 9806.65;

/// Compiles the example; returns the executable.
fn build_example(name: &str) -> std::path::PathBuf {
    let dir = scratch_dir(env!("CARGO_TARGET_TMPDIR"), name);
    let exe = dir.join("sdof");
    let root = repo_root();
    let out = Command::new(c_compiler())
        .args([
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-I",
        ])
        .arg(root.join("include"))
        .arg(root.join("ffi/examples/sdof.c"))
        .arg(staticlib_path())
        .args(NATIVE_STATIC_LIBS)
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("run the C compiler");
    assert!(
        out.status.success(),
        "sdof.c does not build:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "compiler output: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

/// Per-step `(u, iterations)` and the peak displacement printed by the example.
fn parse(stdout: &str) -> (Vec<(f64, u32)>, f64) {
    let mut steps = Vec::new();
    let mut peak = f64::NAN;
    for line in stdout.lines() {
        if let Some(rest) = line.strip_prefix("peak displacement: ") {
            peak = rest.split_whitespace().next().unwrap().parse().unwrap();
        } else if line.starts_with(|c: char| c.is_ascii_digit()) {
            let f: Vec<&str> = line.split_whitespace().collect();
            steps.push((f[3].parse().unwrap(), f[6].parse().unwrap()));
        }
    }
    (steps, peak)
}

/// The example's analysis on the Rust API (same operations in the same order).
fn rust_analysis(params: &Arc<BearingParams>, weight: f64) -> (Vec<(f64, u32)>, f64) {
    const BETA: f64 = 0.25;
    const GAMMA: f64 = 0.5;
    let text = std::fs::read_to_string(repo_root().join(RECORD)).unwrap();
    let samples: Vec<(f64, f64)> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let (t, g) = l.split_once(',')?;
            Some((t.trim().parse().ok()?, g.trim().parse().ok()?))
        })
        .collect();
    let dt = samples[1].0 - samples[0].0;
    let ag: Vec<f64> = samples.iter().map(|s| s.1 * G).collect();
    let m = weight / G;
    let omega = (params.derived().shear_stiffness / m).sqrt();
    let c = 2.0 * 0.02 * m * omega;
    let tol = 1e-8 * weight;
    let step = |s0: &State2d, u: f64, w: f64| {
        let st = integrate(params, s0, &Input2d::new(u, w), TangentKind::Consistent).unwrap();
        let k = st.tangent.unwrap().k;
        (st, [k[(0, 0)], k[(1, 0)], k[(0, 1)], k[(1, 1)]])
    };
    // Preload.
    let mut s = initial_step::<Bearing2d>(params).unwrap().state;
    let mut w = 0.0;
    loop {
        let (st, k) = step(&s, 0.0, w);
        if (st.forces.axial - weight).abs() <= tol {
            s = st.state;
            break;
        }
        w += (weight - st.forces.axial) / k[3];
    }
    let (mut u, mut v, mut a) = (0.0, 0.0, 0.0);
    let (a0, a1) = (1.0 / (BETA * dt * dt), GAMMA / (BETA * dt));
    let mut out = Vec::new();
    let mut peak: f64 = 0.0;
    for &agi in &ag[1..] {
        let (mut ut, mut wt) = (u, w);
        let mut it = 0;
        loop {
            it += 1;
            assert!(it <= 25, "Rust replica: Newton did not converge");
            let (st, k) = step(&s, ut, wt);
            let acc = a0 * (ut - u) - v / (BETA * dt) - (0.5 / BETA - 1.0) * a;
            let vel = v + dt * ((1.0 - GAMMA) * a + GAMMA * acc);
            let ru = m * acc + c * vel + st.forces.shear + m * agi;
            let rw = st.forces.axial - weight;
            if ru.abs() <= tol && rw.abs() <= tol {
                (u, v, a, w, s) = (ut, vel, acc, wt, st.state);
                break;
            }
            let (j11, j12, j21, j22) = (m * a0 + c * a1 + k[0], k[2], k[1], k[3]);
            let det = j11 * j22 - j12 * j21;
            ut += (-ru * j22 + j12 * rw) / det;
            wt += (-rw * j11 + j21 * ru) / det;
        }
        peak = peak.max(u.abs());
        out.push((u, it));
    }
    (out, peak)
}

#[test]
fn c_example_builds_runs_and_agrees_with_the_rust_api() {
    let exe = build_example("example-run");
    let root = repo_root();
    let out = Command::new(&exe)
        .arg(root.join(RECORD))
        .arg(root.join(BEARING))
        .arg("2000")
        .output()
        .expect("run sdof");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "sdof failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for l in stdout
        .lines()
        .filter(|l| !l.starts_with(|c: char| c.is_ascii_digit()))
    {
        println!("{l}");
    }
    let (steps, peak) = parse(&stdout);
    assert_eq!(steps.len(), 1998, "one line per time step");
    // Quadratic convergence with the consistent tangent: a few iterations per step.
    assert!(
        steps.iter().all(|s| (2..=5).contains(&s.1)),
        "iterations per step"
    );
    assert!(peak > 50.0 && peak < 300.0, "peak displacement {peak} mm");

    let params = Arc::new(
        BearingParams::from_toml_str(&std::fs::read_to_string(root.join(BEARING)).unwrap())
            .unwrap(),
    );
    let (rust, rust_peak) = rust_analysis(&params, 2000.0);
    let it_c: Vec<u32> = steps.iter().map(|s| s.1).collect();
    let it_r: Vec<u32> = rust.iter().map(|s| s.1).collect();
    assert_eq!(it_c, it_r, "Newton iterations per step, C example vs Rust");
    for (i, (c, r)) in steps.iter().zip(&rust).enumerate() {
        assert!(
            (c.0 - r.0).abs() <= 5e-7,
            "step {}: u {} vs {}",
            i + 1,
            c.0,
            r.0
        );
    }
    assert_eq!(
        peak.to_bits(),
        rust_peak.to_bits(),
        "peak displacement {peak} vs {rust_peak}"
    );
}

#[test]
fn c_example_reports_usage_and_bad_files() {
    let exe = build_example("example-usage");
    let out = Command::new(&exe).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = Command::new(&exe)
        .arg(repo_root().join(RECORD))
        .arg(repo_root().join("ffi/examples/data/README.md"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("LRB_ERR_PARSE"), "{err}");
}
