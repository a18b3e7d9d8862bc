use lead_rubber::{BearingParams, tangent_check};
use std::sync::Arc;
fn main() {
    for name in ["thesis-elastomeric", "thesis-lrb"] {
        let p = Arc::new(BearingParams::preset(name).unwrap());
        let t = std::time::Instant::now();
        let r = tangent_check::check_random_states(&p, 1000, 42).unwrap();
        println!(
            "{name}: checked {} skipped {} worst {:.3e} cov {:?} t={:?}",
            r.checked,
            r.skipped_near_kink,
            r.worst,
            r.coverage,
            t.elapsed()
        );
        if let Some((s, i, c)) = r.worst_case {
            println!("  worst at {s:?} {i:?}\n  {c:?}");
        }
    }
}
