//! Overhead of the C ABI over the Rust API on one state determination.
//!
//! Workload: every `(committed state, trial input)` pair of the thesis cyclic protocol
//! (thesis-lrb, `w` fixed at the 178 kN value, `u` cycling to ±25, ±50, ±100, ±150 mm in
//! 1 mm steps: 1302 state determinations with the consistent tangent). Each pass replays
//! all pairs, so the time per element is the cost of one converged state determination:
//!
//! * `kernel`: `lead_rubber::integrate_into` on flat records (Rust, no allocation)
//!   against `lrb_integrate` on the same host buffers (validation, panic boundary,
//!   report), called through the C ABI exactly as a C host calls it;
//! * `handle`: the whole protocol through `BasicElement2d` (set trial, read force and
//!   tangent, commit) against `lrb_element_*`.
//!
//! The Rust and C-ABI passes are *interleaved* (A, B, A, B, ...) and the overhead is the
//! median of the per-round ratios, so that load from other processes on the machine
//! affects both sides alike; the times are medians over the rounds.
//!
//! Run: `cargo bench -p lead-rubber-ffi --bench abi_overhead` (optionally followed by
//! `-- ROUNDS`, default 300).

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use lead_rubber::drivers::{AxialControl, cyclic_path, trial_at_axial_load};
use lead_rubber::{
    BasicElement2d, Bearing2d, BearingParams, Geometry, Input2d, NewtonOptions, State2d,
    TangentKind, initial_step, integrate, integrate_into,
};
use lrb::*;

fn protocol(params: &Arc<BearingParams>) -> Vec<(f64, f64)> {
    let mut el = BasicElement2d::new(params.clone()).unwrap();
    trial_at_axial_load(&mut el, 0.0, 178.0, &AxialControl::default()).unwrap();
    let w0 = el.trial().state.w();
    let mut u = vec![0.0];
    u.extend(cyclic_path(&[25.0, 50.0, 100.0, 150.0], 1, 1.0));
    u.into_iter().map(|u| (u, w0)).collect()
}

/// The `(state0, input)` pairs of the protocol.
fn workload(params: &Arc<BearingParams>, path: &[(f64, f64)]) -> Vec<(State2d, Input2d)> {
    let mut s = initial_step::<Bearing2d>(params).unwrap().state;
    path.iter()
        .map(|&(u, w)| {
            let input = Input2d::new(u, w);
            let next = integrate(params, &s, &input, TangentKind::Consistent)
                .unwrap()
                .state;
            (std::mem::replace(&mut s, next), input)
        })
        .collect()
}

fn report() -> lrb_step_report {
    lrb_step_report {
        dt_scale: 1.0,
        residual: 0.0,
        local_iterations: 0,
        substeps: 0,
        flags: 0,
        limits: 0,
    }
}

fn time(f: &mut dyn FnMut()) -> f64 {
    let t = Instant::now();
    f();
    t.elapsed().as_secs_f64()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Interleaved A/B: returns (median ns per element of A, of B, median ratio B/A).
fn ab(rounds: usize, n: usize, a: &mut dyn FnMut(), b: &mut dyn FnMut()) -> (f64, f64, f64) {
    for _ in 0..10 {
        a();
        b();
    }
    let (mut ta, mut tb, mut r) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..rounds {
        // Alternate the order too, so neither side always runs first.
        let (x, y) = if i % 2 == 0 {
            let x = time(a);
            (x, time(b))
        } else {
            let y = time(b);
            (time(a), y)
        };
        ta.push(x);
        tb.push(y);
        r.push(y / x);
    }
    let per = 1e9 / n as f64;
    (median(&mut ta) * per, median(&mut tb) * per, median(&mut r))
}

fn main() {
    let rounds: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(300);
    let params = Arc::new(BearingParams::preset("thesis-lrb").unwrap());
    let path = protocol(&params);
    let pairs = workload(&params, &path);
    let len = Bearing2d::state_len(&params);
    let flat: Vec<(Vec<f64>, [f64; 2])> = pairs
        .iter()
        .map(|(s, i)| (s.as_flat().to_vec(), [i.u, i.w]))
        .collect();
    let mut p: *mut lrb_params = std::ptr::null_mut();
    // SAFETY: NUL-terminated name, valid out-pointer.
    assert_eq!(
        unsafe { lrb_params_preset(c"thesis-lrb".as_ptr(), &mut p) },
        LRB_OK
    );
    let n = pairs.len();

    let opts = NewtonOptions::default();
    let mut r1 = vec![0.0; len];
    let mut rust_kernel = || {
        for (s0, input) in &pairs {
            let out = integrate_into::<Bearing2d>(
                &params,
                s0.as_flat(),
                input,
                TangentKind::Consistent,
                &opts,
                &mut r1,
            );
            black_box((out.unwrap(), &r1));
        }
    };
    let (mut s1, mut f, mut t) = (vec![0.0; len], [0.0; 3], [0.0; 6]);
    let mut c_kernel = || {
        for (s0, d) in &flat {
            let mut rep = report();
            // SAFETY: live params; buffers of the documented sizes, disjoint.
            let rc = unsafe {
                lrb_integrate(
                    p,
                    s0.as_ptr(),
                    s1.as_mut_ptr(),
                    len,
                    d.as_ptr(),
                    0.0,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    t.as_mut_ptr(),
                    &mut rep,
                )
            };
            assert_eq!(rc, LRB_OK);
            black_box((&s1, &f, &t, &rep));
        }
    };
    let kernel = ab(rounds, n, &mut rust_kernel, &mut c_kernel);

    let mut rust_handle = || {
        let mut el = BasicElement2d::new(params.clone()).unwrap();
        for &(u, w) in &path {
            el.set_trial_basic(&Input2d::new(u, w)).unwrap();
            black_box(el.forces());
            black_box(el.basic_tangent());
            el.commit().unwrap();
        }
    };
    let (mut f2, mut t2) = ([0.0; 3], [0.0; 6]);
    let mut c_handle = || {
        let mut e: *mut lrb_element = std::ptr::null_mut();
        // SAFETY: live params, valid out-pointer; `e` used by this thread only and freed
        // once; buffers of the documented sizes.
        unsafe {
            assert_eq!(lrb_element_new(p, &mut e), LRB_OK);
            for &(u, w) in &path {
                let d = [u, w];
                assert_eq!(
                    lrb_element_set_trial(e, d.as_ptr(), 2, 0.0, std::ptr::null_mut()),
                    LRB_OK
                );
                assert_eq!(lrb_element_resisting_force(e, f2.as_mut_ptr(), 3), LRB_OK);
                assert_eq!(lrb_element_tangent(e, t2.as_mut_ptr(), 6), LRB_OK);
                black_box((&f2, &t2));
                assert_eq!(lrb_element_commit(e), LRB_OK);
            }
            lrb_element_free(e);
        }
    };
    let handle = ab(rounds, n, &mut rust_handle, &mut c_handle);
    // SAFETY: freed once.
    unsafe { lrb_params_free(p) };

    println!(
        "state determination, thesis-lrb cyclic protocol, {n} elements per pass, {rounds} \
         interleaved rounds"
    );
    println!(
        "{:<8} {:>12} {:>12} {:>10}",
        "layer", "Rust ns/el", "C ABI ns/el", "overhead"
    );
    for (name, (a, b, r)) in [("kernel", kernel), ("handle", handle)] {
        println!("{name:<8} {a:>12.1} {b:>12.1} {:>9.1}%", 100.0 * (r - 1.0));
    }
}
