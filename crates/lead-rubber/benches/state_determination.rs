//! Criterion benchmark of one state determination (trial solve + consistent tangent).
//!
//! Workload: the cyclic protocol of `lrb bench` — constant P = 178 kN held by the outer
//! Newton on `w` (drivers::trial_at_axial_load), amplitudes 25/50/100/150 mm, two cycles
//! each, 1 mm steps, committing after every point. Every outer iteration is one
//! `BasicElement2d::set_trial_basic`, i.e. one converged state determination; the
//! throughput is reported per state determination (the driver adds a few flops per
//! call). A second group times the stateless kernel alone on the recorded
//! `(state0, input)` pairs of the same protocol.
//!
//! Run: `cargo bench -p lead-rubber --bench state_determination`.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use lead_rubber::drivers::{AxialControl, cyclic_path, trial_at_axial_load};
use lead_rubber::{
    BasicElement2d, BearingParams, Input2d, State2d, TangentKind, integrate, resolve_deviation,
};

const LOAD: f64 = 178.0;

/// Runs the protocol once; returns the number of state determinations and, if asked,
/// records the `(committed state, trial input)` of each.
fn protocol(
    params: &Arc<BearingParams>,
    path: &[f64],
    mut record: Option<&mut Vec<(State2d, Input2d)>>,
) -> u64 {
    let ctl = AxialControl::default();
    let mut el = BasicElement2d::new(params.clone()).unwrap();
    trial_at_axial_load(&mut el, 0.0, LOAD, &ctl).unwrap();
    el.commit().unwrap();
    let mut calls = 0u64;
    for &u in path {
        let (outer, _) = trial_at_axial_load(&mut el, u, LOAD, &ctl).unwrap();
        calls += u64::from(outer);
        if let Some(rec) = record.as_deref_mut() {
            // The converged trial's input is the last one the driver solved.
            let s = &el.trial().state;
            let input = Input2d::new(s.u(), s.w());
            rec.push((el.committed().clone(), input));
        }
        el.commit().unwrap();
    }
    calls
}

fn bench(c: &mut Criterion) {
    let path = cyclic_path(&[25.0, 50.0, 100.0, 150.0], 2, 1.0);
    let mut g = c.benchmark_group("state_determination");
    // The presets have the thesis's springs (no memory); `thesis-lrb+kumar` the default
    // tension law (Kumar's envelope, damage memory), active wherever springs cavitate.
    let kumar = BearingParams::preset("thesis-lrb")
        .unwrap()
        .with_spec(|s| {
            s.rubber.tension_envelope = lead_rubber::params::TensionEnvelope::Kumar;
            s.rubber.tension_damage = 0.5;
        })
        .unwrap();
    let sets = [
        ("thesis-lrb", BearingParams::preset("thesis-lrb").unwrap()),
        (
            "thesis-elastomeric",
            BearingParams::preset("thesis-elastomeric").unwrap(),
        ),
        ("thesis-lrb+kumar", kumar),
    ];
    for (name, params) in sets {
        let params = Arc::new(params);
        let calls = protocol(&params, &path, None);
        g.throughput(Throughput::Elements(calls));
        g.bench_function(format!("{name}/cyclic-178kN/element"), |b| {
            b.iter(|| black_box(protocol(&params, &path, None)))
        });
        // Kernel alone: each converged step from its committed state.
        let mut pairs = Vec::new();
        protocol(&params, &path, Some(&mut pairs));
        g.throughput(Throughput::Elements(pairs.len() as u64));
        g.bench_function(format!("{name}/cyclic-178kN/kernel-converged-steps"), |b| {
            b.iter(|| {
                for (s0, input) in &pairs {
                    black_box(integrate(&params, s0, input, TangentKind::Consistent).unwrap());
                }
            })
        });
        // The same with the fixed-point check after every step (docs/reliability.md §3):
        // what a per-call check would cost.
        g.bench_function(
            format!("{name}/cyclic-178kN/kernel-converged-steps+resolve"),
            |b| {
                b.iter(|| {
                    for (s0, input) in &pairs {
                        let s = integrate(&params, s0, input, TangentKind::Consistent).unwrap();
                        black_box(resolve_deviation(&params, &s.state, input).unwrap());
                    }
                })
            },
        );
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
