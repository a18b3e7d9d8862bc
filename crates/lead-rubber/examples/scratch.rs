use lead_rubber::{BearingParams, drivers};
use std::sync::Arc;
fn main() {
    for name in ["thesis-elastomeric", "thesis-lrb"] {
        let p = Arc::new(BearingParams::preset(name).unwrap());
        println!("{name}: {:?}", p.derived());
        for &load in &drivers::THESIS_AXIAL_LOADS {
            let t = std::time::Instant::now();
            match drivers::monotonic_sweep(&p, load, 150.0, 1.0) {
                Ok((recs, cp)) => {
                    let it: u32 = recs.iter().map(|r| r.local_iterations).sum();
                    let last = recs.last().unwrap();
                    println!(
                        "  P={load}: cp={cp:?}  F(150)={:.3} w={:.3} its={} t={:?}",
                        last.step.forces.shear,
                        last.step.state.w,
                        it,
                        t.elapsed()
                    );
                }
                Err(e) => println!("  P={load}: error {e}"),
            }
        }
    }
}
