//! The kernel's success path allocates nothing (a counting global allocator in this test
//! binary): a host may call `lrb_integrate` from a hot OpenMP loop.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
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

#[test]
fn kernel_success_path_does_not_allocate() {
    use lrb::*;
    let mut p: *mut lrb_params = std::ptr::null_mut();
    // SAFETY: NUL-terminated name, valid out-pointer.
    assert_eq!(
        unsafe { lrb_params_preset(c"thesis-lrb".as_ptr(), &mut p) },
        LRB_OK
    );
    let (mut s0, mut s1) = ([0.0; LRB_STATE_LEN], [0.0; LRB_STATE_LEN]);
    // SAFETY: live params, LRB_STATE_LEN doubles.
    assert_eq!(
        unsafe { lrb_state_init(p, s0.as_mut_ptr(), LRB_STATE_LEN) },
        LRB_OK
    );
    let (mut f, mut t) = ([0.0; 3], [0.0; 6]);
    let mut run = |steps: usize| {
        for i in 0..steps {
            let d = [40.0 * (i as f64 / 15.0).sin(), 0.9];
            let mut rep = lrb_step_report {
                dt_scale: 1.0,
                residual: 0.0,
                local_iterations: 0,
                substeps: 0,
                flags: 0,
                reserved: 0,
            };
            // SAFETY: live params; disjoint buffers of the documented sizes.
            let rc = unsafe {
                lrb_integrate(
                    p,
                    s0.as_ptr(),
                    s1.as_mut_ptr(),
                    LRB_STATE_LEN,
                    d.as_ptr(),
                    0.01,
                    LRB_TANGENT_CONSISTENT,
                    f.as_mut_ptr(),
                    t.as_mut_ptr(),
                    &mut rep,
                )
            };
            assert_eq!(rc, LRB_OK);
            s0 = s1;
        }
    };
    run(10);
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    run(200);
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert_eq!(
        after - before,
        0,
        "lrb_integrate allocated {} times",
        after - before
    );
    // SAFETY: freed once.
    unsafe { lrb_params_free(p) };
}
