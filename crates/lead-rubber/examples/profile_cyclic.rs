//! Profiling driver (not a benchmark): the cyclic protocol of `lrb bench` repeated 20
//! times, for `perf record` or `valgrind --tool=callgrind`, e.g.
//! `cargo build --release --example profile_cyclic -p lead-rubber &&
//!  valgrind --tool=callgrind target/release/examples/profile_cyclic`.

use std::sync::Arc;

use lead_rubber::drivers::{AxialControl, cyclic_path, trial_at_axial_load};
use lead_rubber::{BasicElement2d, BearingParams};

fn main() {
    let p = Arc::new(BearingParams::preset("thesis-lrb").expect("preset"));
    let path = cyclic_path(&[25.0, 50.0, 100.0, 150.0], 2, 1.0);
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
