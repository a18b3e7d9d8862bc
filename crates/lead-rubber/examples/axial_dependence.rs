//! The thesis LRB's critical points with the axial-load-dependent lead strength
//! (`docs/theory.md` §14) for several `P0`, against the lead of constant strength:
//! `cargo run --release -p lead-rubber --example axial_dependence` (the table of
//! `docs/validation.md` §8).

use std::sync::Arc;

use lead_rubber::BearingParams;
use lead_rubber::drivers::{THESIS_AXIAL_LOADS, monotonic_sweep};
use lead_rubber::params::AxialLoadSpec;

fn main() {
    let base = BearingParams::preset("thesis-lrb").unwrap();
    let mut cases: Vec<(String, Arc<BearingParams>)> =
        vec![("constant".into(), Arc::new(base.clone()))];
    for p0 in [25.0, 50.0, 89.0, 178.0] {
        let p = base
            .with_spec(|s| {
                s.lead.as_mut().unwrap().axial_load = Some(AxialLoadSpec {
                    reference_load: p0,
                    floor: 0.01,
                })
            })
            .unwrap();
        cases.push((format!("P0 = {p0} kN"), Arc::new(p)));
    }
    println!(
        "| lead strength | {} |",
        THESIS_AXIAL_LOADS
            .map(|p| format!("P = {p} kN"))
            .join(" | ")
    );
    println!("|---|{}", "---|".repeat(THESIS_AXIAL_LOADS.len()));
    for (label, p) in &cases {
        let cells: Vec<String> = THESIS_AXIAL_LOADS
            .iter()
            .map(|&load| match monotonic_sweep(p, load, 150.0, 1.0) {
                Ok((_, Some(c))) => format!("{:.2} kN / {:.1} mm", c.force, c.u),
                Ok((_, None)) => "none".into(),
                Err(e) => format!("error: {e}"),
            })
            .collect();
        println!("| {label} | {} |", cells.join(" | "));
    }
}
