use lead_rubber::BearingParams;
use lead_rubber::drivers::{THESIS_AXIAL_LOADS, monotonic_sweep};
use std::sync::Arc;
fn main() {
    for preset in ["thesis-elastomeric", "thesis-lrb"] {
        let p = Arc::new(BearingParams::preset(preset).unwrap());
        for &load in &THESIS_AXIAL_LOADS[1..] {
            let (recs, cp) = monotonic_sweep(&p, load, 150.0, 1.0).unwrap();
            let cp = cp.unwrap();
            // springs cavitated at the critical point
            let r = recs
                .iter()
                .min_by(|a, b| {
                    (a.step.state.u() - cp.u)
                        .abs()
                        .total_cmp(&(b.step.state.u() - cp.u).abs())
                })
                .unwrap();
            let f_at = |u: f64| {
                recs.iter()
                    .min_by(|a, b| {
                        (a.step.state.u() - u)
                            .abs()
                            .total_cmp(&(b.step.state.u() - u).abs())
                    })
                    .unwrap()
                    .step
                    .forces
                    .shear
            };
            println!(
                "   F(140) {:.4} F(145) {:.4} F(ucr-5) {:.4} F(ucr+5) {:.4}",
                f_at(140.0),
                f_at(145.0),
                f_at(cp.u - 5.0),
                f_at(cp.u + 5.0)
            );
            println!(
                "{preset} P={load}: Fcr {:.4} ucr {:.4} cavitated {} theta {:.3} eps0 {:.5} P*cp {:.4} -Tr*eps0 {:.4}",
                cp.force,
                cp.u,
                r.step.report.regime.yielded_springs,
                r.step.state.rotation(),
                r.step.state.eps0(),
                load * p.derived().axial_flexibility,
                -p.derived().rubber_thickness * r.step.state.eps0()
            );
        }
    }
}
#[allow(dead_code)]
fn unused() {}
