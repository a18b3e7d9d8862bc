//! Criterion benchmark of one state determination (trial solve + consistent tangent).
//!
//! The workload is recorded once from the cyclic protocol (constant P = 178 kN held by the
//! outer Newton on `w`; amplitudes 25/50/100/150 mm, two cycles each, 1 mm steps): every
//! `(committed state, trial input)` pair the driver asked the element to solve. The
//! benchmark then replays all pairs through the stateless kernel, so the time per element
//! is the median cost of one converged state determination as an FE host sees it.
//!
//! Run: `cargo bench -p lead-rubber --bench state_determination`.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use lead_rubber::drivers::{AxialControl, cyclic_path, trial_at_axial_load};
use lead_rubber::{BearingParams, Input, LeadRubberElement, State, TangentKind, integrate};

/// Records the (state0, input) pairs of the cyclic protocol.
fn workload(params: &Arc<BearingParams>) -> Vec<(State, Input)> {
    let path = cyclic_path(&[25.0, 50.0, 100.0, 150.0], 2, 1.0);
    let ctl = AxialControl::default();
    let mut el = LeadRubberElement::new(params.clone());
    trial_at_axial_load(&mut el, 0.0, 178.0, &ctl).unwrap();
    el.commit();
    let mut pairs = Vec::new();
    for &u in &path {
        let s0 = *el.committed();
        let before = pairs.len();
        // Re-run the outer iteration on a copy to capture each trial input.
        let mut probe = el.clone();
        let (outer, _) = trial_at_axial_load(&mut probe, u, 178.0, &ctl).unwrap();
        // Capture the inputs by replaying the same iteration manually.
        let t0 = *el.trial();
        let k = t0.tangent.unwrap().k;
        let mut w = t0.state.w + (178.0 - t0.forces.axial - k[(1, 0)] * (u - t0.state.u)) / k[(1, 1)];
        for _ in 0..outer {
            pairs.push((s0, Input { u, w }));
            let step = integrate(params, &s0, &Input { u, w }, TangentKind::Consistent).unwrap();
            let r = step.forces.axial - 178.0;
            w -= r / step.tangent.unwrap().k[(1, 1)];
        }
        assert_eq!(pairs.len() - before, outer as usize);
        el = probe;
        el.commit();
    }
    pairs
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("state_determination");
    for name in ["thesis-lrb", "thesis-elastomeric"] {
        let params = Arc::new(BearingParams::preset(name).unwrap());
        let pairs = workload(&params);
        g.throughput(Throughput::Elements(pairs.len() as u64));
        g.bench_function(format!("{name}/cyclic-178kN/consistent"), |b| {
            b.iter(|| {
                for (s0, input) in &pairs {
                    black_box(integrate(&params, s0, input, TangentKind::Consistent).unwrap());
                }
            })
        });
        g.bench_function(format!("{name}/cyclic-178kN/no-tangent"), |b| {
            b.iter(|| {
                for (s0, input) in &pairs {
                    black_box(integrate(&params, s0, input, TangentKind::None).unwrap());
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
