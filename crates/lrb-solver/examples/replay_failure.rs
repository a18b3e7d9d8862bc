//! Replays the failed state determination of a 2-D bearing from the `failure.json`
//! that `lrb building` writes when a run stops: restarts the basic element from the
//! committed state and retries the trial deformation, and fractions of it.
//!
//! `cargo run --release -p lrb-solver --example replay_failure -- OUT/failure.json`

use std::sync::Arc;

use lead_rubber::{BearingParams, LeadRubberElement, State};

fn main() -> Result<(), String> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: replay_failure FILE.json")?;
    let text = std::fs::read_to_string(&path).map_err(|e| e.to_string())?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let params = BearingParams::from_toml_str(v["params_toml"].as_str().ok_or("no params")?)
        .map_err(|e| e.to_string())?;
    let state: State = serde_json::from_value(v["committed_state"].clone())
        .map_err(|e| format!("not a 2-D committed state: {e}"))?;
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
    let mut el =
        LeadRubberElement::from_committed(Arc::new(params), state).map_err(|e| e.to_string())?;
    println!(
        "committed u = {}, w = {}, P = {}",
        state.u, state.w, state.axial_force
    );
    for f in [0.25, 0.5, 0.75, 1.0] {
        let (uu, ww) = (state.u + f * (u - state.u), state.w + f * (w - state.w));
        println!(
            "trial {f:.2} of the way, u = {uu}, w = {ww}: {:?}",
            el.set_trial(uu, ww).map(|s| s.forces)
        );
    }
    Ok(())
}
