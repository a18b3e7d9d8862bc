//! The C++17 program (`cpp/capi_test.cpp`) against the Rust API.

use std::ffi::c_char;

use lead_rubber_ffi_tests::*;

#[test]
fn raii_handle_protocol_matches_rust_bit_for_bit() {
    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let r = reference_basic(&params, &u, &w);
    let mut f = vec![0.0; 3 * u.len()];
    // SAFETY: `f` has 3 doubles per step.
    let rc = unsafe { cpptest_handle(u.as_ptr(), w.as_ptr(), u.len(), f.as_mut_ptr()) };
    assert_eq!(rc, 0);
    assert_bits_eq("C++ handle: forces", &f, &r.force);
}

#[test]
fn kernel_on_eight_std_threads_with_thread_local_messages() {
    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let r = reference_basic(&params, &u, &w);
    // SAFETY: `r.state` has `lrb_state_len` doubles per step.
    let failures = unsafe { cpptest_threads(u.as_ptr(), w.as_ptr(), u.len(), r.state.as_ptr(), 8) };
    assert_eq!(failures, 0);
}

#[test]
fn exceptions_built_on_status_codes() {
    let mut log = vec![0 as c_char; LOG_LEN];
    // SAFETY: the log buffer has `LOG_LEN` bytes.
    let failures = unsafe { cpptest_errors(log.as_mut_ptr(), log.len()) };
    let log = log_text(&log);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
}

/// The 3-D kernel from C++ (std::vector state buffers) gives the core `Element3d`'s
/// forces bit for bit.
#[test]
fn cpp_3d_kernel_matches_rust_bit_for_bit() {
    let params = thesis_lrb();
    let ug = protocol_3d(w_for_178kn(&params), 150.0, 300);
    let n = ug.len() / 12;
    let r = reference_3d(&params, &ug);
    let mut f = vec![0.0; 12 * n];
    // SAFETY: `ug` has 12 values per step, `f` 12 per step.
    let rc = unsafe { cpptest_kernel_3d(params.derived().height, ug.as_ptr(), n, f.as_mut_ptr()) };
    assert_eq!(rc, 0, "C++ returned {rc}");
    assert_bits_eq("C++ 3-D kernel: global forces", &f, &r.force);
}
