//! A heated lead core through the C ABI (`docs/theory.md` §13): the basic kernel and the
//! basic handle, each step given its time increment, reproduce the Rust kernel's records
//! bit for bit, and a negative time increment is refused by name.

use std::ffi::CStr;

use lead_rubber::{BearingParams, Input2d, State2d, TangentKind, integrate};
use lrb::*;

const TOML: &str = include_str!("../../docs/examples/kalpakidis-2010-lrb.toml");

fn params() -> *mut lrb_params {
    let mut p = std::ptr::null_mut();
    // SAFETY: readable text of `len` bytes, valid out-pointer.
    let rc = unsafe { lrb_params_from_toml(TOML.as_ptr().cast(), TOML.len(), &mut p) };
    assert_eq!(rc, LRB_OK);
    p
}

/// Cycles at ±115 mm (the Kalpakidis test's amplitude) in 0.01 s steps.
fn path(n: usize) -> Vec<f64> {
    (1..=n)
        .map(|i| 115.0 * (std::f64::consts::TAU * i as f64 / 400.0).sin())
        .collect()
}

const DT: f64 = 0.01;

/// A report for an in/out call: no bound on the step growth.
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
const W: f64 = 2.9;

#[test]
fn the_c_kernels_and_handle_heat_a_lead_core_exactly_as_the_rust_kernel() {
    let rust = BearingParams::from_toml_str(TOML).unwrap();
    let p = params();
    let mut len = 0usize;
    // SAFETY: live params, valid out-pointer.
    assert_eq!(unsafe { lrb_state_len(p, &mut len) }, LRB_OK);
    let (mut s0, mut s1) = (vec![0.0; len], vec![0.0; len]);
    // SAFETY: `len` doubles.
    assert_eq!(unsafe { lrb_state_init(p, s0.as_mut_ptr(), len) }, LRB_OK);
    let mut reference: State2d = lead_rubber::initial_step(&rust).unwrap().state;
    let mut el = std::ptr::null_mut();
    // SAFETY: live params, valid out-pointer.
    assert_eq!(unsafe { lrb_element_new(p, &mut el) }, LRB_OK);
    let mut handle_record = vec![0.0; len];
    for u in path(1600) {
        let step = integrate(
            &rust,
            &reference,
            &Input2d::new(u, W).with_dt(DT),
            TangentKind::None,
        )
        .unwrap();
        reference = step.state;
        let (d, mut f, mut k) = ([u, W], [0.0; 3], [0.0; 6]);
        let mut rep = report();
        // SAFETY: records of `len`, deformation of 2, outputs of 3 and 6 doubles.
        let rc = unsafe {
            lrb_integrate(
                p,
                s0.as_ptr(),
                s1.as_mut_ptr(),
                len,
                d.as_ptr(),
                DT,
                LRB_TANGENT_CONSISTENT,
                f.as_mut_ptr(),
                k.as_mut_ptr(),
                &mut rep,
            )
        };
        assert_eq!(rc, LRB_OK);
        s0.copy_from_slice(&s1);
        // SAFETY: live element of this thread, input of 2 doubles, record of `len`.
        unsafe {
            assert_eq!(
                lrb_element_set_trial(el, d.as_ptr(), 2, DT, std::ptr::null_mut()),
                LRB_OK
            );
            assert_eq!(lrb_element_commit(el), LRB_OK);
            assert_eq!(
                lrb_element_committed_state(el, handle_record.as_mut_ptr(), len),
                LRB_OK
            );
        }
        assert_eq!(s0.as_slice(), reference.as_flat());
        assert_eq!(handle_record.as_slice(), reference.as_flat());
    }
    let rise = reference.lead_temperature_rise();
    println!(
        "2-D: rise {rise:.3} C after {:.1} s",
        reference.heating_time()
    );
    assert!(rise > 50.0 && (reference.heating_time() - 16.0).abs() < 1e-9);
    // SAFETY: made above, freed once.
    unsafe {
        lrb_element_free(el);
        lrb_params_free(p);
    }
}

#[test]
fn a_negative_time_increment_is_refused_by_name() {
    let p = params();
    let mut len = 0usize;
    // SAFETY: live params, valid out-pointer.
    assert_eq!(unsafe { lrb_state_len(p, &mut len) }, LRB_OK);
    let (mut s0, mut s1) = (vec![0.0; len], vec![7.0; len]);
    // SAFETY: `len` doubles.
    assert_eq!(unsafe { lrb_state_init(p, s0.as_mut_ptr(), len) }, LRB_OK);
    let (d, mut f, mut k) = ([1.0, W], [0.0; 3], [0.0; 6]);
    let mut rep = report();
    // SAFETY: as above.
    let rc = unsafe {
        lrb_integrate(
            p,
            s0.as_ptr(),
            s1.as_mut_ptr(),
            len,
            d.as_ptr(),
            -0.01,
            LRB_TANGENT_CONSISTENT,
            f.as_mut_ptr(),
            k.as_mut_ptr(),
            &mut rep,
        )
    };
    assert_eq!(rc, LRB_ERR_INVALID_ARGUMENT);
    let mut buf = [0 as std::ffi::c_char; 256];
    // SAFETY: a writable buffer of its length.
    unsafe { lrb_last_error_message(buf.as_mut_ptr(), buf.len()) };
    // SAFETY: the message is NUL-terminated within the buffer.
    let msg = unsafe { CStr::from_ptr(buf.as_ptr()) }.to_string_lossy();
    assert!(msg.contains("dt"), "{msg}");
    assert!(s1.iter().all(|&x| x == 7.0), "nothing written on failure");
    // SAFETY: made above, freed once.
    unsafe { lrb_params_free(p) };
}
