//! The C++ header `include/lrb.hpp` (`cpp/hpp_test.cpp`, built as C++17 and C++20):
//! every wrapper against the C call it wraps bit for bit, the error paths, move
//! semantics, and a protocol against the Rust API bit for bit.

use std::ffi::c_char;

use lead_rubber_ffi_tests::*;

fn run_logged(f: unsafe extern "C" fn(*mut c_char, usize) -> i32) -> (i32, String) {
    let mut log = vec![0 as c_char; LOG_LEN];
    // SAFETY: the C++ function writes at most `LOG_LEN` bytes into `log`.
    let failures = unsafe { f(log.as_mut_ptr(), log.len()) };
    (failures, log_text(&log))
}

fn passes(f: unsafe extern "C" fn(*mut c_char, usize) -> i32) {
    let (failures, log) = run_logged(f);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
    assert!(
        log.contains(" of ") && log.contains("checks failed"),
        "{log}"
    );
}

#[test]
fn params_wrappers_match_the_c_calls_and_errors_name_the_field_cpp17() {
    passes(hpptest17_params);
}

#[test]
fn params_wrappers_match_the_c_calls_and_errors_name_the_field_cpp20() {
    passes(hpptest20_params);
}

#[test]
fn element_wrappers_match_the_c_handle_bit_for_bit_cpp17() {
    passes(hpptest17_element);
}

#[test]
fn element_wrappers_match_the_c_handle_bit_for_bit_cpp20() {
    passes(hpptest20_element);
}

#[test]
fn kernel_wrappers_match_the_c_kernels_bit_for_bit_cpp17() {
    passes(hpptest17_kernels);
}

#[test]
fn kernel_wrappers_match_the_c_kernels_bit_for_bit_cpp20() {
    passes(hpptest20_kernels);
}

#[test]
fn protocol_through_lrb_element_matches_rust_bit_for_bit() {
    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let r = reference_basic(&params, &u, &w);
    for (name, f) in [
        (
            "C++17",
            hpptest17_protocol as unsafe extern "C" fn(_, _, _, _) -> _,
        ),
        ("C++20", hpptest20_protocol),
    ] {
        let mut force = vec![0.0; 3 * u.len()];
        // SAFETY: `force` has 3 doubles per step.
        let rc = unsafe { f(u.as_ptr(), w.as_ptr(), u.len(), force.as_mut_ptr()) };
        assert_eq!(rc, 0, "{name}");
        assert_bits_eq(&format!("{name} lrb::Element: forces"), &force, &r.force);
    }
}
