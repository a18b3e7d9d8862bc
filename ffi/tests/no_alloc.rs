//! The kernel's success path allocates nothing (a counting global allocator in this test
//! binary): a host may call `lrb_integrate` & co. from a hot OpenMP loop. Every kernel
//! entry point is covered, basic, 2-D and 3-D, with and without a second buffer, on a
//! path that pulls the bearing into tension (the springs cavitate and their memory is
//! written) and pushes it back.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use lrb::*;

struct Counting;

thread_local! {
    /// Allocations made by this thread (the tests run on several threads at once).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made by the calling thread so far.
fn allocated() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the slot is gone while the thread is torn down.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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

/// Step `i` of the path `(u, w)`: lateral cycles at a shortening that turns into uplift
/// (3.1 mm of it at the lowest) and back.
fn path(i: usize) -> (f64, f64) {
    let t = i as f64 / 15.0;
    (40.0 * t.sin(), 0.9 - 4.0 * (0.5 * t).sin().powi(2))
}

/// One kernel call at step `i`: `(i, state0, state1, len, report) -> status`, `state1`
/// NULL for the in-place variants.
type Kernel<'a> =
    dyn FnMut(usize, *mut f64, *mut f64, usize, &mut lrb_step_report) -> lrb_status + 'a;

/// Runs committed steps of a kernel from `virgin` (10 to warm up, then 200 counted) and
/// returns the number of allocations the counted ones made, and the union of the
/// limit-state bits they reported.
fn allocations(virgin: &[f64], in_place: bool, k: &mut Kernel) -> (usize, u32) {
    let len = virgin.len();
    let (mut s0, mut s1) = (virgin.to_vec(), vec![0.0; len]);
    let mut limits = 0;
    let mut run = |steps: std::ops::Range<usize>, limits: &mut u32| {
        for i in steps {
            let mut rep = report();
            let s1p = if in_place {
                std::ptr::null_mut()
            } else {
                s1.as_mut_ptr()
            };
            assert_eq!(
                k(i, s0.as_mut_ptr(), s1p, len, &mut rep),
                LRB_OK,
                "step {i}"
            );
            if !in_place {
                s0.copy_from_slice(&s1);
            }
            *limits |= rep.limits;
        }
    };
    run(0..10, &mut limits);
    let before = allocated();
    run(10..210, &mut limits);
    (allocated() - before, limits)
}

fn params() -> *mut lrb_params {
    let mut p: *mut lrb_params = std::ptr::null_mut();
    // SAFETY: NUL-terminated name, valid out-pointer.
    assert_eq!(
        unsafe { lrb_params_preset(c"thesis-lrb".as_ptr(), &mut p) },
        LRB_OK
    );
    p
}

type LenQuery = unsafe extern "C" fn(*const lrb_params, *mut usize) -> lrb_status;
type Init = unsafe extern "C" fn(*const lrb_params, *mut f64, usize) -> lrb_status;

/// The virgin record of the layout with length query `len` and initialiser `init`.
fn virgin(p: *const lrb_params, len: LenQuery, init: Init) -> Vec<f64> {
    let mut n = 0;
    // SAFETY: live params, valid out-pointer.
    assert_eq!(unsafe { len(p, &mut n) }, LRB_OK);
    let mut s = vec![0.0; n];
    // SAFETY: live params, `n` writable doubles.
    assert_eq!(unsafe { init(p, s.as_mut_ptr(), n) }, LRB_OK);
    s
}

fn assert_no_allocation(what: &str, virgin: &[f64], k: &mut Kernel) {
    for in_place in [false, true] {
        let (n, limits) = allocations(virgin, in_place, k);
        assert_eq!(n, 0, "{what} (in place: {in_place}) allocated {n} times");
        assert_ne!(
            limits & LRB_LIMIT_TENSION,
            0,
            "{what}: the path reaches tension"
        );
        assert_ne!(
            limits & LRB_LIMIT_CAVITATION,
            0,
            "{what}: the springs cavitate"
        );
    }
}

#[test]
fn basic_kernel_success_path_does_not_allocate_even_in_tension() {
    let p = params();
    let s = virgin(p, lrb_state_len, lrb_state_init);
    let (mut f, mut t) = ([0.0; 3], [0.0; 6]);
    let mut k = |i: usize, s0: *mut f64, s1: *mut f64, len: usize, rep: &mut lrb_step_report| {
        let (u, w) = path(i);
        let d = [u, w];
        // SAFETY: live params; disjoint buffers of the documented sizes.
        unsafe {
            if s1.is_null() {
                lrb_integrate_in_place(
                    p,
                    s0,
                    len,
                    d.as_ptr(),
                    0.01,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    t.as_mut_ptr(),
                    rep,
                )
            } else {
                lrb_integrate(
                    p,
                    s0,
                    s1,
                    len,
                    d.as_ptr(),
                    0.01,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    t.as_mut_ptr(),
                    rep,
                )
            }
        }
    };
    assert_no_allocation("lrb_integrate", &s, &mut k);
    // SAFETY: freed once.
    unsafe { lrb_params_free(p) };
}

#[test]
fn two_d_kernel_success_path_does_not_allocate_even_in_tension() {
    let p = params();
    let s = virgin(p, lrb_element2d_state_len, lrb_element2d_state_init);
    let g = lrb_geometry2d {
        node_i: [0.0, 0.0],
        node_j: [0.0, 117.0],
        orientation: [0.0, 0.0],
        shear_distance: 0.5,
        rotational_stiffness: -1.0,
    };
    let (mut f, mut k6) = ([0.0; 6], [0.0; 36]);
    let mut k = |i: usize, s0: *mut f64, s1: *mut f64, len: usize, rep: &mut lrb_step_report| {
        let (u, w) = path(i);
        let ug = [0.0, 0.0, 0.0, u, -w, 1e-4 * u];
        // SAFETY: live params and geometry; disjoint buffers of the documented sizes.
        unsafe {
            if s1.is_null() {
                lrb_integrate_2d_in_place(
                    p,
                    &g,
                    s0,
                    len,
                    ug.as_ptr(),
                    0.01,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    k6.as_mut_ptr(),
                    rep,
                )
            } else {
                lrb_integrate_2d(
                    p,
                    &g,
                    s0,
                    s1,
                    len,
                    ug.as_ptr(),
                    0.01,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    k6.as_mut_ptr(),
                    rep,
                )
            }
        }
    };
    assert_no_allocation("lrb_integrate_2d", &s, &mut k);
    // SAFETY: freed once.
    unsafe { lrb_params_free(p) };
}

#[test]
fn three_d_kernel_success_path_does_not_allocate_even_in_tension() {
    let p = params();
    let s = virgin(p, lrb_element3d_state_len, lrb_element3d_state_init);
    let g = lrb_geometry3d {
        node_i: [0.0; 3],
        node_j: [0.0, 0.0, 117.0],
        orientation: [0.0; 3],
        local_y: [0.0; 3],
        shear_distance: 0.5,
        rotational_stiffness: -1.0,
        torsional_stiffness: -1.0,
    };
    let (mut f, mut k12) = ([0.0; 12], vec![0.0; 144]);
    let mut k = |i: usize, s0: *mut f64, s1: *mut f64, len: usize, rep: &mut lrb_step_report| {
        let (u, w) = path(i);
        let mut ug = [0.0; 12];
        (ug[6], ug[7], ug[8]) = (0.6 * u, 0.8 * u, -w);
        // SAFETY: live params and geometry; disjoint buffers of the documented sizes.
        unsafe {
            if s1.is_null() {
                lrb_integrate_3d_in_place(
                    p,
                    &g,
                    s0,
                    len,
                    ug.as_ptr(),
                    0.01,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    k12.as_mut_ptr(),
                    rep,
                )
            } else {
                lrb_integrate_3d(
                    p,
                    &g,
                    s0,
                    s1,
                    len,
                    ug.as_ptr(),
                    0.01,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    k12.as_mut_ptr(),
                    rep,
                )
            }
        }
    };
    assert_no_allocation("lrb_integrate_3d", &s, &mut k);
    // SAFETY: freed once.
    unsafe { lrb_params_free(p) };
}

#[test]
fn the_counter_sees_an_allocation_of_this_thread() {
    let before = allocated();
    let v: Vec<f64> = std::hint::black_box(Vec::with_capacity(7));
    assert_eq!(allocated() - before, 1);
    drop(v);
}
