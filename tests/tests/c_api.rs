//! The C99 program (`c/capi_test.c`) against the Rust API, bit for bit.

use std::ffi::{CString, c_char};

use lead_rubber::{BearingElement, Response};
use lead_rubber_ffi_tests::*;

fn run_logged(f: unsafe extern "C" fn(*mut c_char, usize) -> i32) -> (i32, String) {
    let mut log = vec![0 as c_char; LOG_LEN];
    // SAFETY: the C function writes at most `LOG_LEN` bytes into `log`.
    let failures = unsafe { f(log.as_mut_ptr(), log.len()) };
    (failures, log_text(&log))
}

#[test]
fn versions_and_status_names() {
    let (failures, log) = run_logged(ctest_version);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
}

#[test]
fn record_lengths_names_and_offsets_follow_the_parameters() {
    let (failures, log) = run_logged(ctest_layout);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
    assert!(log.contains("checks failed"), "{log}");
}

#[test]
fn a_kernel_step_into_tension_reports_cavitation_and_keeps_the_springs_memory() {
    let (failures, log) = run_logged(ctest_tension);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
    assert!(log.contains("checks failed"), "{log}");
}

#[test]
fn basic_protocol_handle_and_kernel_match_rust_bit_for_bit() {
    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let n = u.len();
    let r = reference_basic(&params, &u, &w);
    let len = len_2d(&params);
    for mode in ["handle", "kernel", "kernel in place"] {
        let (mut f, mut t, mut s) = (vec![0.0; 3 * n], vec![0.0; 6 * n], vec![0.0; len * n]);
        let mut flags = vec![0u32; n];
        // SAFETY: the buffers have the sizes the C functions document.
        let rc = unsafe {
            match mode {
                "handle" => ctest_basic_handle(
                    u.as_ptr(),
                    w.as_ptr(),
                    n,
                    f.as_mut_ptr(),
                    t.as_mut_ptr(),
                    s.as_mut_ptr(),
                    flags.as_mut_ptr(),
                ),
                _ => ctest_basic_kernel(
                    u.as_ptr(),
                    w.as_ptr(),
                    n,
                    i32::from(mode == "kernel in place"),
                    f.as_mut_ptr(),
                    t.as_mut_ptr(),
                    s.as_mut_ptr(),
                    flags.as_mut_ptr(),
                ),
            }
        };
        assert_eq!(rc, 0, "{mode}: C returned {rc}");
        assert_bits_eq(&format!("{mode}: forces"), &f, &r.force);
        assert_bits_eq(&format!("{mode}: tangents"), &t, &r.tangent);
        assert_bits_eq(&format!("{mode}: committed states"), &s, &r.state);
        let pc: Vec<bool> = flags
            .iter()
            .map(|f| f & lrb::LRB_FLAG_PAST_CRITICAL != 0)
            .collect();
        assert_eq!(pc, r.past_critical, "{mode}: past-critical flags");
    }
    // The protocol is the thesis run: P = 178 kN at u = 0, u up to ±150 mm.
    assert!((r.force[1] - 178.0).abs() < 1e-6);
    let umax = u.iter().cloned().fold(0.0, f64::max);
    assert_eq!(umax, 150.0);
}

#[test]
fn two_d_protocol_handle_and_kernel_match_rust_bit_for_bit() {
    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let ug = protocol_2d(&u, &w);
    let n = u.len();
    let r = reference_2d(&params, &ug);
    let h = params.derived().height;
    // The handle and the kernel keep the same record: the bearing record, then the nodal
    // displacements.
    let len = element_len_2d(&params);
    for mode in ["handle", "kernel", "kernel in place"] {
        let (mut f, mut k, mut s) = (vec![0.0; 6 * n], vec![0.0; 36 * n], vec![0.0; len * n]);
        // SAFETY: the buffers have the sizes the C functions document.
        let rc = unsafe {
            match mode {
                "handle" => ctest_2d_handle(
                    h,
                    ug.as_ptr(),
                    n,
                    f.as_mut_ptr(),
                    k.as_mut_ptr(),
                    s.as_mut_ptr(),
                ),
                _ => ctest_2d_kernel(
                    h,
                    ug.as_ptr(),
                    n,
                    i32::from(mode == "kernel in place"),
                    f.as_mut_ptr(),
                    k.as_mut_ptr(),
                    s.as_mut_ptr(),
                ),
            }
        };
        assert_eq!(rc, 0, "{mode}: C returned {rc}");
        assert_bits_eq(&format!("2-D {mode}: global forces"), &f, &r.force);
        assert_bits_eq(&format!("2-D {mode}: global stiffness"), &k, &r.stiffness);
        assert_bits_eq(&format!("2-D {mode}: committed records"), &s, &r.record);
    }
}

#[test]
fn restart_from_an_exported_state_is_bit_identical() {
    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let toml = CString::new(params.to_toml_string()).unwrap();
    for split in [1, 137, 700] {
        // SAFETY: NUL-terminated text; `u` and `w` have `u.len()` entries.
        let bad = unsafe { ctest_restart(toml.as_ptr(), u.as_ptr(), w.as_ptr(), u.len(), split) };
        assert_eq!(bad, 0, "restart at step {split}: {bad} mismatches");
    }
}

#[test]
fn toml_json_and_flat_parameters_agree_with_the_preset() {
    let p = thesis_lrb();
    let toml = CString::new(p.to_toml_string()).unwrap();
    let json = CString::new(p.to_json_string()).unwrap();
    let mut log = vec![0 as c_char; LOG_LEN];
    // SAFETY: NUL-terminated texts; the log buffer has `LOG_LEN` bytes.
    let failures =
        unsafe { ctest_params(toml.as_ptr(), json.as_ptr(), log.as_mut_ptr(), log.len()) };
    let log = log_text(&log);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
}

#[test]
fn every_bad_input_is_rejected_with_its_code_and_a_message_naming_the_argument() {
    let (failures, log) = run_logged(ctest_bad_inputs);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
    assert!(log.contains("checks failed"), "{log}");
}

#[test]
fn a_panic_is_caught_reported_and_poisons_the_element() {
    let (failures, log) = run_logged(ctest_panic);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
}

#[test]
fn kernel_from_several_threads_on_disjoint_buffers() {
    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let n = u.len();
    let r = reference_basic(&params, &u, &w);
    let len = len_2d(&params);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|_| {
                scope.spawn(|| {
                    let (mut f, mut t, mut s) =
                        (vec![0.0; 3 * n], vec![0.0; 6 * n], vec![0.0; len * n]);
                    let mut flags = vec![0u32; n];
                    // SAFETY: per-thread buffers of the documented sizes.
                    let rc = unsafe {
                        ctest_basic_kernel(
                            u.as_ptr(),
                            w.as_ptr(),
                            n,
                            0,
                            f.as_mut_ptr(),
                            t.as_mut_ptr(),
                            s.as_mut_ptr(),
                            flags.as_mut_ptr(),
                        )
                    };
                    (rc, f, s)
                })
            })
            .collect();
        for h in handles {
            let (rc, f, s) = h.join().unwrap();
            assert_eq!(rc, 0);
            assert_bits_eq("threaded kernel: forces", &f, &r.force);
            assert_bits_eq("threaded kernel: states", &s, &r.state);
        }
    });
}

/// The bidirectional 3-D protocol (figure-of-eight orbit to ±150 mm at the 178 kN
/// shortening, end rotations, torsion; discarded trials reverted in between) through the
/// C handle API and through the stateless C kernel (both variants) is the core
/// `Element3d` bit for bit: forces, 12x12 stiffness, records.
#[test]
fn three_d_protocol_through_the_handle_and_the_kernel_matches_rust_bit_for_bit() {
    let params = thesis_lrb();
    let w = w_for_178kn(&params);
    let ug = protocol_3d(w, 150.0, 600);
    let n = ug.len() / 12;
    let r = reference_3d(&params, &ug);
    let h = params.derived().height;
    let len = element_len_3d(&params);
    let (mut f, mut k, mut s) = (vec![0.0; 12 * n], vec![0.0; 144 * n], vec![0.0; len * n]);
    // SAFETY: the buffers have the sizes the C function documents.
    let rc = unsafe {
        ctest_3d_handle(
            h,
            ug.as_ptr(),
            n,
            f.as_mut_ptr(),
            k.as_mut_ptr(),
            s.as_mut_ptr(),
        )
    };
    assert_eq!(rc, 0, "C returned {rc}");
    assert_bits_eq("3-D handle: global forces", &f, &r.force);
    assert_bits_eq("3-D handle: global stiffness", &k, &r.stiffness);
    assert_bits_eq("3-D handle: committed states", &s, &r.record);
    // The stateless 3-D kernel gives the same forces, stiffness and records.
    for in_place in [0, 1] {
        let (mut f, mut k, mut s) = (vec![0.0; 12 * n], vec![0.0; 144 * n], vec![0.0; len * n]);
        // SAFETY: the buffers have the sizes the C function documents.
        let rc = unsafe {
            ctest_3d_kernel(
                h,
                ug.as_ptr(),
                n,
                in_place,
                f.as_mut_ptr(),
                k.as_mut_ptr(),
                s.as_mut_ptr(),
            )
        };
        assert_eq!(rc, 0, "3-D kernel (in place: {in_place}): C returned {rc}");
        assert_bits_eq("3-D kernel: global forces", &f, &r.force);
        assert_bits_eq("3-D kernel: global stiffness", &k, &r.stiffness);
        assert_bits_eq("3-D kernel: records", &s, &r.record);
    }
    // The orbit is bidirectional and reaches the thesis amplitude.
    let max = |i: usize| (0..n).map(|j| ug[12 * j + i].abs()).fold(0.0, f64::max);
    assert!(max(6) > 149.0 && max(7) > 89.0, "{} {}", max(6), max(7));
}

#[test]
fn three_d_restart_from_an_exported_state_is_bit_identical() {
    let params = thesis_lrb();
    let ug = protocol_3d(w_for_178kn(&params), 150.0, 300);
    let h = params.derived().height;
    for split in [1, 77, 200] {
        // SAFETY: `ug` has 12 values per step.
        let bad = unsafe { ctest_3d_restart(h, ug.as_ptr(), ug.len() / 12, split) };
        assert_eq!(bad, 0, "3-D restart at step {split}: {bad} mismatches");
    }
}

/// The named responses of a 3-D element are those of the Rust API.
#[test]
fn three_d_responses_match_the_rust_api() {
    let params = thesis_lrb();
    let h = params.derived().height;
    let ug: [f64; 12] = [
        0.0, 0.0, 0.0, 1e-4, 0.0, 0.0, 40.0, -25.0, -0.9, 0.0, 2e-4, 1e-4,
    ];
    let names = [
        "globalForce",
        "basicForce",
        "basicDeformation",
        "localForce",
        "tangent",
        "committedState",
        "z",
        "theta",
        "P",
        "F",
        "leadForce",
        "shearDeformation",
        "geometricShortening",
        "lateralStiffness",
        "localSolve",
        "eps0",
        "eps_max_peak",
        "eps_max",
        "limitStates",
    ];
    let cnames: Vec<CString> = names.iter().map(|n| CString::new(*n).unwrap()).collect();
    let ptrs: Vec<*const c_char> = cnames.iter().map(|c| c.as_ptr()).collect();
    let mut out = vec![0.0; 4096];
    let mut lens = vec![0usize; names.len()];
    // SAFETY: NUL-terminated names; `out` and `lens` have the lengths passed.
    let rc = unsafe {
        ctest_3d_responses(
            h,
            ug.as_ptr(),
            ptrs.as_ptr(),
            names.len(),
            out.as_mut_ptr(),
            out.len(),
            lens.as_mut_ptr(),
        )
    };
    assert_eq!(rc, 0, "C returned {rc}");
    let mut el = lead_rubber::Element3d::new(
        params.clone(),
        [0.0; 3],
        [0.0, 0.0, h],
        lead_rubber::Element3dConfig::default(),
    )
    .unwrap();
    let el: &mut dyn BearingElement = &mut el;
    el.set_trial(&ug).unwrap();
    el.commit().unwrap();
    let want: Vec<Vec<f64>> = names
        .iter()
        .map(|n| {
            let mut v = Vec::new();
            el.response(Response::from_name(n).unwrap(), &mut v)
                .unwrap();
            v
        })
        .collect();
    // Spot checks that the core responses are what their names say.
    assert_eq!(want[0], el.resisting_force());
    assert_eq!(want[4], el.tangent());
    assert_eq!(want[5], el.committed_record());
    assert_eq!(want[5].len(), element_len_3d(&params));
    assert_eq!(want[17].len(), len_3d(&params) - lrb::LRB_STATE3D_FIXED_LEN);
    assert_eq!(want[8], vec![el.axial_force()]);
    let mut at = 0;
    for ((name, want), &len) in names.iter().zip(&want).zip(&lens) {
        assert_eq!(len, want.len(), "{name}: length");
        assert_bits_eq(name, &out[at..at + len], want);
        at += len;
    }
}

#[test]
fn every_bad_3d_input_is_rejected_with_its_code_and_a_message_naming_the_argument() {
    let (failures, log) = run_logged(ctest_3d_bad_inputs);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
    assert!(log.contains("checks failed"), "{log}");
}

/// The axial-load-controlled trial from C: its checks pass, and the solved `w` is the
/// Rust API's bit for bit.
#[test]
fn axial_load_trial_from_c_holds_p_and_matches_rust_bit_for_bit() {
    let mut log = vec![0 as c_char; LOG_LEN];
    let mut w = f64::NAN;
    // SAFETY: the C function writes at most `LOG_LEN` bytes into `log` and one double.
    let failures = unsafe { ctest_axial_load(log.as_mut_ptr(), log.len(), &mut w) };
    let log = log_text(&log);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
    let mut el = lead_rubber::BasicElement2d::new(thesis_lrb()).unwrap();
    let t = BearingElement::set_trial_axial_load(&mut el, &[40.0, 0.0], 1, 178.0).unwrap();
    assert_eq!(w.to_bits(), t.value.to_bits(), "C {w} vs Rust {}", t.value);
}
