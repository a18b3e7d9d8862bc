//! Replays the failed state determination of a 2-D bearing from the `failure.json`
//! that `lrb building` writes when a run stops: restarts the basic element from the
//! committed state and retries the trial deformation, and fractions of it.
//!
//! `cargo run --release -p lrb-solver --example replay_failure -- OUT/failure.json`

use std::sync::Arc;

use lead_rubber::{BasicElement2d, Bearing2d, BearingParams, Geometry, Input2d, State2d};

fn main() -> Result<(), String> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: replay_failure FILE.json")?;
    let text = std::fs::read_to_string(&path).map_err(|e| e.to_string())?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let params = BearingParams::from_toml_str(v["params_toml"].as_str().ok_or("no params")?)
        .map_err(|e| e.to_string())?;
    // The element record holds the bearing record (and the nodal displacements).
    let record = &v["committed_state"];
    let flat: Vec<f64> = (0..Bearing2d::state_len(&params))
        .map(|i| {
            let n = State2d::name(i);
            record[&n]
                .as_f64()
                .ok_or(format!("no `{n}` in the 2-D committed state"))
        })
        .collect::<Result<_, _>>()?;
    let state = State2d::from_flat(&flat).map_err(|e| e.to_string())?;
    let cause = v["cause"].as_str().ok_or("no cause")?;
    let after = |key: &str| -> Result<f64, String> {
        cause
            .split(key)
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse().ok())
            .ok_or(format!("no `{key}` in the cause: {cause}"))
    };
    let (u, w) = (after("u = ")?, after("w = ")?);
    let (u0, w0) = (state.u(), state.w());
    let mut el =
        BasicElement2d::from_committed(Arc::new(params), state).map_err(|e| e.to_string())?;
    println!("committed u = {u0}, w = {w0}, P = {}", el.forces().axial);
    for f in [0.25, 0.5, 0.75, 1.0] {
        let (uu, ww) = (u0 + f * (u - u0), w0 + f * (w - w0));
        println!(
            "trial {f:.2} of the way, u = {uu}, w = {ww}: {:?}",
            el.set_trial_basic(&Input2d::new(uu, ww)).map(|s| s.forces)
        );
    }
    Ok(())
}
