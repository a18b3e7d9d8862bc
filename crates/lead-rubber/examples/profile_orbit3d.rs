//! Profiling driver for the 3-D bearing (not a benchmark): a growing figure-of-eight
//! orbit at fixed shortening, repeated; for `perf record` or `valgrind --tool=callgrind`:
//! `profile_orbit3d [PARAMS.toml|thesis-lrb] [RADIUS_MM]`.

use lead_rubber::{Bearing3d, BearingParams, Input3d, TangentKind, initial_step, integrate};

fn main() {
    let p = params();
    // The orbit's final radius (mm): the second argument, else 120.
    let radius: f64 = std::env::args()
        .nth(2)
        .map_or(120.0, |a| a.parse().expect("radius in mm"));
    let t0 = std::time::Instant::now();
    let mut calls = 0u32;
    for _ in 0..20 {
        let mut s = initial_step::<Bearing3d>(&p).expect("virgin").state;
        for i in 1..=2000 {
            let t = f64::from(i) / 2000.0;
            let r = radius * t;
            let tau = std::f64::consts::TAU;
            let u = [r * (4.0 * tau * t).sin(), 0.6 * r * (8.0 * tau * t).sin()];
            let step =
                integrate(&p, &s, &Input3d::new(u, 1.0), TangentKind::Consistent).expect("step");
            s = step.state;
            calls += 1;
        }
    }
    println!(
        "{calls} state determinations, {:.0} ns each",
        t0.elapsed().as_nanos() as f64 / f64::from(calls)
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
