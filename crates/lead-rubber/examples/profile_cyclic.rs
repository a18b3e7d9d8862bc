//! Profiling driver (not a benchmark): the cyclic protocol of `lrb bench` repeated 20
//! times, for `perf record` or `valgrind --tool=callgrind`, e.g.
//! `cargo build --release --example profile_cyclic -p lead-rubber &&
//!  valgrind --tool=callgrind target/release/examples/profile_cyclic [PARAMS.toml|thesis-lrb] [AMPLITUDES]`.

use std::sync::Arc;

use lead_rubber::drivers::{AxialControl, cyclic_path, trial_at_axial_load};
use lead_rubber::{BasicElement2d, BearingParams};

fn main() {
    let p = Arc::new(params());
    let path = cyclic_path(&amplitudes(), 2, 1.0);
    let ctl = AxialControl::default();
    let t = std::time::Instant::now();
    let mut calls = 0;
    for _ in 0..20 {
        let mut el = BasicElement2d::new(p.clone()).expect("virgin element");
        trial_at_axial_load(&mut el, 0.0, 178.0, &ctl).expect("gravity");
        el.commit().expect("commit");
        for &u in &path {
            let (outer, _) = trial_at_axial_load(&mut el, u, 178.0, &ctl).expect("step");
            calls += outer;
            el.commit().expect("commit");
        }
    }
    println!(
        "{calls} state determinations, {:.0} ns each (wall clock, including the driver)",
        t.elapsed().as_nanos() as f64 / f64::from(calls)
    );
}

/// `thesis-lrb`, or the TOML parameter file given as the first argument (e.g.
/// `docs/examples/thesis-lrb.toml`: the same bearing with the default tension law with
/// memory).
fn params() -> BearingParams {
    match std::env::args().nth(1).filter(|a| a != "thesis-lrb") {
        Some(path) => {
            let text = std::fs::read_to_string(&path).expect("readable parameter file");
            BearingParams::from_toml_str(&text).expect("valid parameter file")
        }
        None => BearingParams::preset("thesis-lrb").expect("preset"),
    }
}

/// The protocol's amplitudes (mm): the second argument as a comma-separated list (e.g.
/// `10,20`, a range in which no spring cavitates), else `lrb bench`'s 25, 50, 100, 150.
fn amplitudes() -> Vec<f64> {
    std::env::args()
        .nth(2)
        .map_or(vec![25.0, 50.0, 100.0, 150.0], |a| {
            a.split(',')
                .map(|x| x.parse().expect("amplitude in mm"))
                .collect()
        })
}
