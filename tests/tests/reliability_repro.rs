//! The reliability reproducers (`c/repro/`: the external fuzzing campaign's C programs,
//! ported to ABI 0.2), one test each: every one behaves as its
//! opening comment says is expected. Each C function logs its checks; the log is printed.

use std::ffi::{CString, c_char};

use lead_rubber_ffi_tests::*;

fn run(f: Repro) -> (i32, String) {
    let mut log = vec![0 as c_char; LOG_LEN];
    // SAFETY: the C function writes at most `LOG_LEN` bytes into `log`.
    let failures = unsafe { f(log.as_mut_ptr(), log.len()) };
    (failures, log_text(&log))
}

fn assert_passes(f: Repro) {
    let (failures, log) = run(f);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
    assert!(log.contains("ok  "), "no check ran: {log}");
}

#[test]
fn params_panic_values_are_refused_naming_the_field() {
    assert_passes(repro_params_panic);
}

#[test]
fn params_with_unusable_derived_quantities_are_refused_naming_the_field() {
    assert_passes(repro_params_negative_derived);
}

#[test]
fn every_decade_of_four_fields_is_usable_or_refused_naming_the_field() {
    assert_passes(repro_params_threshold);
}

#[test]
fn lead_entries_are_ignored_when_the_lead_stiffness_is_zero() {
    assert_passes(repro_ignored_lead_nan);
}

#[test]
fn absurd_nodes_and_deformations_are_refused_never_ok_with_non_finite_output() {
    assert_passes(repro_absurd_inputs);
}

#[test]
fn huge_shortening_is_out_of_range_and_every_success_re_solves() {
    assert_passes(repro_huge_w_scan);
}

#[test]
fn huge_shortening_trap_is_refused_and_the_next_step_is_an_equilibrium() {
    assert_passes(repro_huge_w_trap);
}

#[test]
fn messages_with_an_embedded_nul_are_clean_c_strings() {
    assert_passes(repro_msg_nul);
}

#[test]
fn messages_of_deeply_nested_or_misshapen_input_are_short_and_say_what_is_wrong() {
    assert_passes(repro_long_messages);
}

#[test]
fn every_tangent_kind_writes_the_trials_own_sensitivities() {
    assert_passes(repro_tangent_none_sens);
}

#[test]
fn every_failed_set_trial_is_sticky_and_refuses_the_commit() {
    assert_passes(repro_sticky_args);
}

#[test]
fn pulling_past_cavitation_needs_no_step_cut_and_u_1e300_is_out_of_range() {
    assert_passes(repro_tension_code);
}

#[test]
fn every_grid_point_solved_from_the_virgin_state_re_solves_to_itself() {
    assert_passes(repro_resolve_grid);
}

#[test]
fn lateral_stiffness_on_the_cavitation_plateau_is_finite_with_ok() {
    assert_passes(repro_lateral_stiffness_nan);
}

#[test]
fn an_imported_rotation_of_minus_dbl_max_is_refused_naming_the_entry() {
    assert_passes(repro_import_nonfinite_force);
}

#[test]
fn the_biaxial_lead_core_step_that_did_not_converge_succeeds_in_the_handle_and_the_kernel() {
    assert_passes(repro_dt_scale_biaxial);
}

#[test]
fn a_name_that_is_not_utf8_gets_the_documented_unknown_name_status() {
    assert_passes(repro_to_units_non_utf8);
}

#[test]
fn every_accepted_flat_array_with_negative_zeros_round_trips_bit_for_bit() {
    assert_passes(repro_from_values_negative_zero);
}

#[test]
fn record_lengths_are_the_fixed_parts_plus_the_history_blocks() {
    assert_passes(repro_record_lengths_doc);
}

fn record(name: &str) {
    let path = format!("{}/data/repro/{name}", env!("CARGO_MANIFEST_DIR"));
    let path = CString::new(path).unwrap();
    let mut log = vec![0 as c_char; LOG_LEN];
    // SAFETY: NUL-terminated path; the log buffer has `LOG_LEN` bytes.
    let failures = unsafe { repro_record(path.as_ptr(), log.as_mut_ptr(), log.len()) };
    let log = log_text(&log);
    println!("{log}");
    assert_eq!(failures, 0, "{log}");
}

#[test]
fn record_97742_path_succeeds_re_solves_to_itself_and_steps_on() {
    record("record_97742.txt");
}

#[test]
fn record_28974_path_succeeds_re_solves_to_itself_and_steps_on() {
    record("record_28974.txt");
}

#[test]
fn the_two_node_kernel_repeats_a_call_bit_for_bit_after_unrelated_and_corrupted_calls() {
    assert_passes(repro_kernel_history_dependence);
}

#[test]
fn the_basic_kernel_repeats_a_call_bit_for_bit_after_a_corrupted_record() {
    assert_passes(repro_resolve_force_differs);
}

#[test]
fn an_element_after_three_imports_gives_a_fresh_elements_trial_bit_for_bit() {
    assert_passes(repro_restart_hidden_state);
}

#[test]
fn a_heated_bearing_has_the_same_status_at_every_step_in_every_unit_system() {
    assert_passes(repro_units_equivalence_convergence);
}

#[test]
fn a_step_whose_equilibrium_lies_past_the_tilt_limit_fails_non_recoverably_at_every_cut() {
    assert_passes(repro_no_recovery_with_smaller_steps);
}

#[test]
fn an_extreme_parameter_sets_first_step_is_reached_by_halving_and_no_cut_is_fatal() {
    assert_passes(repro_extreme_params_first_step);
}
