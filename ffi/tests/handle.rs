//! Handle API through the Rust view of the C ABI: 2-D restart, revert-to-start,
//! responses and the record's names (the C programs in `tests/` cover the basic
//! element).

use std::ffi::CStr;

use lrb::*;

struct El(*mut lrb_element);

impl Drop for El {
    fn drop(&mut self) {
        // SAFETY: made by lrb_element_new*, freed once.
        unsafe { lrb_element_free(self.0) }
    }
}

fn params() -> *mut lrb_params {
    let mut p = std::ptr::null_mut();
    // SAFETY: NUL-terminated name, valid out-pointer.
    assert_eq!(
        unsafe { lrb_params_preset(c"thesis-lrb".as_ptr(), &mut p) },
        LRB_OK
    );
    p
}

fn new_2d(p: *const lrb_params) -> El {
    let g = lrb_geometry2d {
        node_i: [0.0, 0.0],
        node_j: [0.0, 117.0],
        orientation: [0.0, 0.0],
        shear_distance: 0.5,
        rotational_stiffness: -1.0,
    };
    let mut e = std::ptr::null_mut();
    // SAFETY: live params, readable geometry, valid out-pointer.
    assert_eq!(unsafe { lrb_element_new_2d(p, &g, &mut e) }, LRB_OK);
    El(e)
}

fn step(e: &El, ug: &[f64; 6]) -> ([f64; 6], [f64; 36]) {
    let (mut f, mut k) = ([0.0; 6], [0.0; 36]);
    // SAFETY: live element used by this thread; buffers of the documented sizes.
    unsafe {
        assert_eq!(
            lrb_element_set_trial(e.0, ug.as_ptr(), 6, 0.0, std::ptr::null_mut()),
            LRB_OK
        );
        assert_eq!(lrb_element_resisting_force(e.0, f.as_mut_ptr(), 6), LRB_OK);
        assert_eq!(lrb_element_tangent(e.0, k.as_mut_ptr(), 36), LRB_OK);
        assert_eq!(lrb_element_commit(e.0), LRB_OK);
    }
    (f, k)
}

fn history(i: usize) -> [f64; 6] {
    let t = i as f64 / 10.0;
    [0.0, 0.0, 0.0, 60.0 * t.sin(), -0.9, 1e-4 * t.cos()]
}

fn committed(e: &El) -> Vec<f64> {
    // SAFETY: live element.
    let mut s = vec![0.0; unsafe { lrb_element_state_len(e.0) }];
    // SAFETY: live element; `s` has its record length.
    assert_eq!(
        unsafe { lrb_element_committed_state(e.0, s.as_mut_ptr(), s.len()) },
        LRB_OK
    );
    s
}

#[test]
fn two_d_restart_continues_bit_for_bit() {
    let p = params();
    let (a, b) = (new_2d(p), new_2d(p));
    // SAFETY: freed once; the elements keep their own reference.
    unsafe { lrb_params_free(p) };
    for i in 0..40 {
        step(&a, &history(i));
    }
    let s = committed(&a);
    // SAFETY: live element; `s` has its record length.
    assert_eq!(
        unsafe { lrb_element_set_committed_state(b.0, s.as_ptr(), s.len()) },
        LRB_OK
    );
    assert_eq!(committed(&b), s);
    for i in 40..120 {
        assert_eq!(step(&a, &history(i)), step(&b, &history(i)), "step {i}");
        assert_eq!(committed(&a), committed(&b));
    }
}

#[test]
fn revert_to_start_reproduces_the_first_run() {
    let p = params();
    let e = new_2d(p);
    // SAFETY: freed once.
    unsafe { lrb_params_free(p) };
    let first: Vec<_> = (0..30).map(|i| step(&e, &history(i))).collect();
    // SAFETY: live element.
    assert_eq!(unsafe { lrb_element_revert_to_start(e.0) }, LRB_OK);
    let again: Vec<_> = (0..30).map(|i| step(&e, &history(i))).collect();
    assert_eq!(first, again);
}

#[test]
fn responses_of_a_2d_element() {
    let p = params();
    let e = new_2d(p);
    // SAFETY: freed once.
    unsafe { lrb_params_free(p) };
    let (f, _) = step(&e, &[0.0, 0.0, 0.0, 30.0, -0.9, 0.0]);
    let get = |name: &std::ffi::CStr| {
        // SAFETY: NUL-terminated name.
        let id = unsafe { lrb_response_id(name.as_ptr()) };
        assert!(id >= 0, "{name:?}");
        let mut n = 0;
        // SAFETY: live element; valid out-pointer.
        assert_eq!(unsafe { lrb_element_response_len(e.0, id, &mut n) }, LRB_OK);
        let mut buf = vec![0.0; n];
        let mut written = 0;
        // SAFETY: `buf` has `n` doubles.
        let rc = unsafe { lrb_element_response(e.0, id, buf.as_mut_ptr(), n, &mut written) };
        assert_eq!(rc, LRB_OK);
        assert_eq!(written, n);
        buf
    };
    assert_eq!(get(c"globalForce"), f.to_vec());
    // Vertical bearing: local x = global y, local y = -global x, so node J's (30, -0.9)
    // is an axial -0.9 and a shear -30.
    assert_eq!(get(c"basicDeformation"), vec![-0.9, -30.0, 0.0]);
    let basic = get(c"basicForce");
    let p_axial = get(c"P")[0];
    assert_eq!(basic[0], -p_axial);
    assert_eq!(basic[1], get(c"F")[0]);
    assert_eq!(get(c"state"), get(c"committedState"));
    assert_eq!(get(c"tangent").len(), 36);
    assert_eq!(get(c"localForce").len(), 6);
    assert!(get(c"lateralStiffness")[0].is_finite());
    let solve = get(c"localSolve");
    assert!(solve[0] >= 1.0 && solve[1] >= 1.0);
    // In compression nothing cavitates: no limit state, an empty memory.
    assert_eq!(get(c"limitStates"), vec![0.0]);
    assert_eq!(get(c"eps_max_peak"), vec![0.0]);
    assert!(get(c"eps0")[0] < 0.0, "compression shortens the springs");
    let memory = get(c"eps_max");
    assert_eq!(memory.len(), 20, "one entry per spring of a set");
    assert!(memory.iter().all(|&e| e == 0.0));
    // Pulled up by 3 mm the bearing is in tension and its springs cavitate.
    step(&e, &[0.0, 0.0, 0.0, 0.0, 3.0, 0.0]);
    let limits = get(c"limitStates")[0] as u32;
    assert_eq!(
        limits & (LRB_LIMIT_TENSION | LRB_LIMIT_CAVITATION),
        LRB_LIMIT_TENSION | LRB_LIMIT_CAVITATION,
        "{limits}"
    );
    assert_eq!(get(c"limits"), get(c"limitStates"));
    assert!(get(c"P")[0] < 0.0 && get(c"eps0")[0] > 0.0);
    let peak = get(c"eps_max_peak")[0];
    assert!(peak > 0.0);
    assert_eq!(get(c"eps_max").iter().cloned().fold(0.0, f64::max), peak);
}

fn c_str(p: *const std::ffi::c_char) -> String {
    // SAFETY: the library hands out NUL-terminated strings that outlive this call.
    unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
}

/// `(name, unit)` of entry `i` of a record through one of the `*_state_variable` shapes.
fn entry(
    f: impl Fn(usize, &mut [*const std::ffi::c_char; 3], &mut usize) -> i32,
    i: usize,
) -> (String, String) {
    let mut s = [std::ptr::null(); 3];
    let mut offset = usize::MAX;
    assert_eq!(f(i, &mut s, &mut offset), LRB_OK, "entry {i}");
    assert_eq!(offset, i);
    (c_str(s[0]), c_str(s[1]))
}

#[test]
fn a_2d_handle_names_its_record_as_the_parameters_name_the_two_node_record() {
    let p = params();
    let e = new_2d(p);
    let mut n = 0;
    // SAFETY: live params, valid out-pointer.
    assert_eq!(unsafe { lrb_element2d_state_len(p, &mut n) }, LRB_OK);
    // SAFETY: live element.
    assert_eq!(unsafe { lrb_element_state_len(e.0) }, n);
    let mut bearing = 0;
    // SAFETY: live params, valid out-pointer.
    assert_eq!(unsafe { lrb_state_len(p, &mut bearing) }, LRB_OK);
    assert_eq!(n, bearing + 6);
    assert_eq!(bearing, LRB_STATE_FIXED_LEN + 20);
    let of_params = |i: usize, s: &mut [*const std::ffi::c_char; 3], o: &mut usize| {
        let [a, b, c] = s;
        // SAFETY: live params; valid out-pointers.
        unsafe { lrb_element2d_state_variable(p, i, a, b, c, o) }
    };
    let of_handle = |i: usize, s: &mut [*const std::ffi::c_char; 3], o: &mut usize| {
        let [a, b, c] = s;
        // SAFETY: live element used by this thread; valid out-pointers.
        unsafe { lrb_element_state_variable(e.0, i, a, b, c, o) }
    };
    for i in 0..n {
        assert_eq!(entry(of_params, i), entry(of_handle, i), "entry {i}");
    }
    assert_eq!(entry(of_handle, 6).0, "eps0");
    assert_eq!(entry(of_handle, LRB_STATE_FIXED_LEN - 1).0, "eps_max_peak");
    assert_eq!(entry(of_handle, LRB_STATE_FIXED_LEN).0, "eps_max[0]");
    assert_eq!(entry(of_handle, bearing - 1).0, "eps_max[19]");
    assert_eq!(entry(of_handle, bearing + 4), ("uy_J".into(), "mm".into()));
    // The strings stay valid after the parameters are freed: the handle owns its table.
    let (name, _) = entry(of_handle, LRB_STATE_FIXED_LEN);
    // SAFETY: freed once; the element keeps its own reference.
    unsafe { lrb_params_free(p) };
    let mut s = [std::ptr::null(); 3];
    let mut o = 0;
    let [a, b, c] = &mut s;
    // SAFETY: live element; valid out-pointers.
    assert_eq!(
        unsafe { lrb_element_state_variable(e.0, LRB_STATE_FIXED_LEN, a, b, c, &mut o) },
        LRB_OK
    );
    assert_eq!(c_str(s[0]), name);
}
