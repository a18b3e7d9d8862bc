//! Integration tests of the C ABI (`lead-rubber-ffi`, `liblrb`), run by
//! `cargo test --workspace --release`:
//!
//! * `c/capi_test.c` (C99, `-std=c99 -pedantic -Wall -Wextra -Werror`) and
//!   `cpp/capi_test.cpp` (C++17, same warnings) are compiled against the committed
//!   `include/lrb.h` by `build.rs` (cc crate) and linked into this crate; their `lrb_*`
//!   references resolve against the ffi rlib linked into the same test binary, so no
//!   artifact path is needed. The tests drive them from Rust and compare every result bit
//!   for bit with the Rust API (`tests/c_api.rs`, `tests/cpp_api.rs`).
//! * `tests/dlopen.rs` loads the release `cdylib` at run time with libloading (what a
//!   host that `dlopen`s plugins does), `tests/example.rs` builds and runs the C example
//!   host `ffi/examples/sdof.c` with the system C compiler, and `tests/install.rs` runs
//!   `ffi/install.sh` into a scratch prefix and builds the example against it with
//!   pkg-config. They find `liblrb.so` / `liblrb.a` next to the test executable
//!   (`target/<profile>/deps/`, where cargo puts the ffi crate's outputs when it builds
//!   it as a dependency of this crate).

use std::ffi::c_char;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use lead_rubber::drivers::{AxialControl, cyclic_path, trial_at_axial_load};
use lead_rubber::element::record_len;
use lead_rubber::{
    BasicElement2d, Bearing2d, Bearing3d, BearingElement, BearingParams, Element2d,
    Element2dConfig, Element3d, Element3dConfig, Geometry, Input2d, Kinematics2d, Kinematics3d,
};
// Link the ffi rlib: the C objects' `lrb_*` references resolve against it.
pub use lrb;

/// Length of a 2-D bearing record of `p` (the basic kernel's and the basic handle's).
pub fn len_2d(p: &BearingParams) -> usize {
    Bearing2d::state_len(p)
}

/// Length of a 3-D bearing record of `p`.
pub fn len_3d(p: &BearingParams) -> usize {
    Bearing3d::state_len(p)
}

/// Length of a two-node 2-D record of `p` (the 2-D kernel's and the 2-D handle's: the
/// bearing record, then the 6 nodal displacements).
pub fn element_len_2d(p: &BearingParams) -> usize {
    record_len::<Kinematics2d>(p)
}

/// Length of a two-node 3-D record of `p` (bearing record, then the 12 nodal
/// displacements).
pub fn element_len_3d(p: &BearingParams) -> usize {
    record_len::<Kinematics3d>(p)
}

/// Length of the C side's message buffer.
pub const LOG_LEN: usize = 16384;

/// A reproducer of `c/repro/` (`docs/reliability.md`): writes its checks into the log, returns the
/// number that failed.
pub type Repro = unsafe extern "C" fn(log: *mut c_char, log_len: usize) -> i32;

unsafe extern "C" {
    /// `c/repro/solver.c`: `no_recovery_with_smaller_steps.c` (a step no cut rescues).
    pub fn repro_no_recovery_with_smaller_steps(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/solver.c`: `extreme_params_first_step.c` (an extreme set's first step).
    pub fn repro_extreme_params_first_step(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/purity.c`: `kernel_history_dependence.c` (the kernel after unrelated calls).
    pub fn repro_kernel_history_dependence(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/purity.c`: `resolve_force_differs.c` (the basic kernel after unrelated calls).
    pub fn repro_resolve_force_differs(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/purity.c`: `restart_hidden_state.c` (an import resets the element).
    pub fn repro_restart_hidden_state(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/params.c`: `params_panic.c` (values that panicked).
    pub fn repro_params_panic(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/params.c`: `params_negative_derived.c` (unusable derived quantities).
    pub fn repro_params_negative_derived(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/params.c`: `params_threshold.c` (every decade of four fields).
    pub fn repro_params_threshold(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/params.c`: `ignored_lead_nan.c` (entries 13-17 ignored when k = 0).
    pub fn repro_ignored_lead_nan(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/inputs.c`: `absurd_inputs.c` (far nodes, u = 1e300, w = 1e154, dt).
    pub fn repro_absurd_inputs(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/inputs.c`: `huge_w_scan.c`.
    pub fn repro_huge_w_scan(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/inputs.c`: `huge_w_trap.c`.
    pub fn repro_huge_w_trap(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/messages.c`: `msg_nul.c`.
    pub fn repro_msg_nul(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/messages.c`: the long and misleading parse messages of D7.
    pub fn repro_long_messages(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/element.c`: `tangent_none_sens.c`.
    pub fn repro_tangent_none_sens(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/element.c`: `sticky_args.c`.
    pub fn repro_sticky_args(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/tension.c`: `tension_code.c`.
    pub fn repro_tension_code(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/tension.c`: `resolve_grid.c`.
    pub fn repro_resolve_grid(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/solver.c`: `units_equivalence_convergence.c` (one bearing, three unit
    /// systems).
    pub fn repro_units_equivalence_convergence(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/abi.c`: `lateral_stiffness_nan.c`.
    pub fn repro_lateral_stiffness_nan(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/abi.c`: `import_nonfinite_force.c`.
    pub fn repro_import_nonfinite_force(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/abi.c`: `dt_scale_biaxial_no_convergence.c`.
    pub fn repro_dt_scale_biaxial(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/abi.c`: `to_units_non_utf8.c`.
    pub fn repro_to_units_non_utf8(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/abi.c`: `from_values_negative_zero.c`.
    pub fn repro_from_values_negative_zero(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/abi.c`: `record_lengths_doc.c`.
    pub fn repro_record_lengths_doc(log: *mut c_char, log_len: usize) -> i32;
    /// `c/repro/tension.c`: a `record_*.txt` file (NUL-terminated path).
    pub fn repro_record(path: *const c_char, log: *mut c_char, log_len: usize) -> i32;

    /// Library/ABI version checks (C). Returns the number of failed checks.
    pub fn ctest_version(log: *mut c_char, log_len: usize) -> i32;
    /// Record layouts (C): the length queries, every entry's name, unit and offset, the
    /// history block `eps_max[k]`. Returns the number of failed checks.
    pub fn ctest_layout(log: *mut c_char, log_len: usize) -> i32;
    /// A kernel step into tension and back, and failed calls that leave `state0` alone
    /// (C). Returns the number of failed checks.
    pub fn ctest_tension(log: *mut c_char, log_len: usize) -> i32;
    /// Basic protocol through the handle API (C): per step `force[3]`, `tangent[6]`,
    /// committed state (`lrb_state_len` doubles), report flags. Returns 0 or the
    /// failing status.
    pub fn ctest_basic_handle(
        u: *const f64,
        w: *const f64,
        n: usize,
        force: *mut f64,
        tangent: *mut f64,
        state: *mut f64,
        flags: *mut u32,
    ) -> i32;
    /// Basic protocol through the kernel (C); `in_place` selects `lrb_integrate_in_place`.
    pub fn ctest_basic_kernel(
        u: *const f64,
        w: *const f64,
        n: usize,
        in_place: i32,
        force: *mut f64,
        tangent: *mut f64,
        state: *mut f64,
        flags: *mut u32,
    ) -> i32;
    /// 2-D protocol (vertical bearing of height `height`) through the handle API (C).
    pub fn ctest_2d_handle(
        height: f64,
        ug: *const f64,
        n: usize,
        force: *mut f64,
        stiffness: *mut f64,
        state: *mut f64,
    ) -> i32;
    /// 2-D protocol through the kernel (C).
    pub fn ctest_2d_kernel(
        height: f64,
        ug: *const f64,
        n: usize,
        in_place: i32,
        force: *mut f64,
        stiffness: *mut f64,
        state: *mut f64,
    ) -> i32;
    /// Every bad-input case (C). Returns the number of failed checks; `log` gets a line
    /// per check.
    pub fn ctest_bad_inputs(log: *mut c_char, log_len: usize) -> i32;
    /// 3-D protocol (vertical bearing along global Z of height `height`) through the
    /// handle API (C): per step `force[12]`, `stiffness[144]`, the committed record
    /// (`lrb_element3d_state_len` doubles). Returns 0 or the failing status.
    pub fn ctest_3d_handle(
        height: f64,
        ug: *const f64,
        n: usize,
        force: *mut f64,
        stiffness: *mut f64,
        state: *mut f64,
    ) -> i32;
    /// 3-D protocol through the stateless kernel (C); `in_place` selects
    /// `lrb_integrate_3d_in_place`: per step `force[12]`, `stiffness[144]`, the committed
    /// record (`lrb_element3d_state_len` doubles). Returns 0 or the failing status.
    pub fn ctest_3d_kernel(
        height: f64,
        ug: *const f64,
        n: usize,
        in_place: i32,
        force: *mut f64,
        stiffness: *mut f64,
        state: *mut f64,
    ) -> i32;
    /// 3-D restart at step `split`; returns the number of mismatches (C).
    pub fn ctest_3d_restart(height: f64, ug: *const f64, n: usize, split: usize) -> i32;
    /// Named responses of a 3-D element after one committed trial (C): values written
    /// one after another into `out`, lengths into `lens`. Returns 0 or the failing status.
    pub fn ctest_3d_responses(
        height: f64,
        ug: *const f64,
        names: *const *const c_char,
        count: usize,
        out: *mut f64,
        out_len: usize,
        lens: *mut usize,
    ) -> i32;
    /// Every bad-input case of the 3-D handle (C). Returns the number of failed checks.
    pub fn ctest_3d_bad_inputs(log: *mut c_char, log_len: usize) -> i32;
    /// A deliberate panic, caught and reported (C). Returns the number of failed checks.
    pub fn ctest_panic(log: *mut c_char, log_len: usize) -> i32;
    /// The axial-load-controlled trial from C; `w_out` receives the solved `w` at
    /// `(u = 40, P = 178)`.
    pub fn ctest_axial_load(log: *mut c_char, log_len: usize, w_out: *mut f64) -> i32;
    /// TOML, JSON and flat parameters give the same element as the preset (C). Returns
    /// the number of failed checks.
    pub fn ctest_params(
        toml: *const c_char,
        json: *const c_char,
        log: *mut c_char,
        log_len: usize,
    ) -> i32;
    /// Restart: export the committed state mid-protocol, import it into a new element
    /// made from the TOML text `toml` and continue; returns the number of mismatches
    /// against the uninterrupted run (C).
    pub fn ctest_restart(
        toml: *const c_char,
        u: *const f64,
        w: *const f64,
        n: usize,
        split: usize,
    ) -> i32;

    /// C++17: the kernel protocol on `threads` threads at once on disjoint buffers, each
    /// compared bit for bit with `ref_state` (committed states, `lrb_state_len` per step), plus a
    /// thread-local error message check per thread. Returns the number of failures.
    pub fn cpptest_threads(
        u: *const f64,
        w: *const f64,
        n: usize,
        ref_state: *const f64,
        threads: i32,
    ) -> i32;
    /// C++17: the 3-D protocol through `lrb_integrate_3d` with `std::vector` buffers;
    /// writes the global forces (12 per step). Returns 0 or the failing status.
    pub fn cpptest_kernel_3d(height: f64, ug: *const f64, n: usize, force: *mut f64) -> i32;
    /// C++17: the basic protocol through RAII wrappers of the handle API; writes forces.
    pub fn cpptest_handle(u: *const f64, w: *const f64, n: usize, force: *mut f64) -> i32;
    /// C++17: error handling through exceptions built on the status codes; returns the
    /// number of failed checks.
    pub fn cpptest_errors(log: *mut c_char, log_len: usize) -> i32;
    /// `include/lrb.hpp` (C++17 build): parameters, element and kernel wrappers against
    /// the C calls. Each returns the number of failed checks, logged into `log`.
    pub fn hpptest17_params(log: *mut c_char, log_len: usize) -> i32;
    /// See [`hpptest17_params`].
    pub fn hpptest17_element(log: *mut c_char, log_len: usize) -> i32;
    /// See [`hpptest17_params`].
    pub fn hpptest17_kernels(log: *mut c_char, log_len: usize) -> i32;
    /// The thesis protocol through `lrb::Element` (C++17): 3 forces per step; 0 or the
    /// status thrown.
    pub fn hpptest17_protocol(u: *const f64, w: *const f64, n: usize, force: *mut f64) -> i32;
    /// The C++20 build of [`hpptest17_params`] (std::span overloads).
    pub fn hpptest20_params(log: *mut c_char, log_len: usize) -> i32;
    /// The C++20 build of [`hpptest17_element`].
    pub fn hpptest20_element(log: *mut c_char, log_len: usize) -> i32;
    /// The C++20 build of [`hpptest17_kernels`].
    pub fn hpptest20_kernels(log: *mut c_char, log_len: usize) -> i32;
    /// The C++20 build of [`hpptest17_protocol`].
    pub fn hpptest20_protocol(u: *const f64, w: *const f64, n: usize, force: *mut f64) -> i32;
}

/// The thesis-lrb parameters.
pub fn thesis_lrb() -> Arc<BearingParams> {
    Arc::new(BearingParams::preset("thesis-lrb").expect("preset"))
}

/// The vertical shortening that gives `P = 178 kN` at `u = 0` (thesis cyclic run 1),
/// found by the core's axial-load driver.
pub fn w_for_178kn(params: &Arc<BearingParams>) -> f64 {
    let mut el = BasicElement2d::new(params.clone()).expect("element");
    trial_at_axial_load(&mut el, 0.0, 178.0, &AxialControl::default()).expect("P = 178 kN");
    el.trial().state.w()
}

/// The thesis cyclic protocol with the vertical shortening prescribed: `w` fixed at the
/// value that gives 178 kN at `u = 0`, `u` cycling 0 → ±25, ±50, ±100, ±150 mm in 1 mm
/// steps (1302 steps: the first applies the axial load at `u = 0`).
pub fn thesis_protocol(params: &Arc<BearingParams>) -> (Vec<f64>, Vec<f64>) {
    let w0 = w_for_178kn(params);
    let mut u = vec![0.0];
    u.extend(cyclic_path(&[25.0, 50.0, 100.0, 150.0], 1, 1.0));
    let w = vec![w0; u.len()];
    (u, w)
}

/// Per-step results of the Rust API: forces `(F, P, M)`, tangent (3×2 column-major),
/// committed state.
pub struct BasicReference {
    /// `3 n` forces.
    pub force: Vec<f64>,
    /// `6 n` tangents.
    pub tangent: Vec<f64>,
    /// Committed states, `lrb_state_len` per step.
    pub state: Vec<f64>,
    /// Past-critical flag per step.
    pub past_critical: Vec<bool>,
}

/// Runs the protocol through the Rust `BasicElement2d` (set trial, commit).
pub fn reference_basic(params: &Arc<BearingParams>, u: &[f64], w: &[f64]) -> BasicReference {
    let mut el = BasicElement2d::new(params.clone()).expect("element");
    let mut r = BasicReference {
        force: Vec::new(),
        tangent: Vec::new(),
        state: Vec::new(),
        past_critical: Vec::new(),
    };
    for (&u, &w) in u.iter().zip(w) {
        let step = el
            .set_trial_basic(&Input2d::new(u, w))
            .expect("reference trial")
            .clone();
        el.commit().expect("commit");
        let t = step.tangent.expect("consistent tangent");
        r.force
            .extend([step.forces.shear, step.forces.axial, step.forces.moment]);
        r.tangent.extend([
            t.k[(0, 0)],
            t.k[(1, 0)],
            t.moment[0],
            t.k[(0, 1)],
            t.k[(1, 1)],
            t.moment[1],
        ]);
        r.state.extend_from_slice(el.committed().as_flat());
        r.past_critical.push(step.report.past_critical);
    }
    r
}

/// A 2-D protocol for a vertical bearing (node I at the origin, node J at `(0, H)`):
/// node J moves laterally by `u`, down by `w` and rotates slightly.
pub fn protocol_2d(u: &[f64], w: &[f64]) -> Vec<f64> {
    u.iter()
        .zip(w)
        .enumerate()
        .flat_map(|(i, (&u, &w))| {
            let rz = 2.0e-4 * (i as f64 / 40.0).sin();
            [0.0, 0.0, 0.1 * rz, u, -w, rz]
        })
        .collect()
}

/// Per-step results of a two-node element: global force, global stiffness
/// (column-major) and committed element record (the handle's and the kernel's: the
/// bearing record, then the nodal displacements).
pub struct NodalReference {
    /// Global forces, `ndof` per step.
    pub force: Vec<f64>,
    /// Global stiffness, `ndof²` per step.
    pub stiffness: Vec<f64>,
    /// Committed element records.
    pub record: Vec<f64>,
}

fn run_nodal(el: &mut dyn BearingElement, ug: &[f64]) -> NodalReference {
    let n = el.input_len();
    let mut r = NodalReference {
        force: Vec::new(),
        stiffness: Vec::new(),
        record: Vec::new(),
    };
    for d in ug.chunks_exact(n) {
        el.set_trial(d).expect("reference trial");
        el.commit().expect("commit");
        r.force.extend_from_slice(el.resisting_force());
        r.stiffness.extend_from_slice(el.tangent());
        r.record.extend(el.committed_record());
    }
    r
}

/// Per-step results of the core `Element2d` (vertical, height `H`).
pub fn reference_2d(params: &Arc<BearingParams>, ug: &[f64]) -> NodalReference {
    let h = params.derived().height;
    let mut el = Element2d::new(
        params.clone(),
        [0.0, 0.0],
        [0.0, h],
        Element2dConfig::default(),
    )
    .expect("element");
    run_nodal(&mut el, ug)
}

/// A bidirectional 3-D protocol for a vertical bearing along global Z (node I at the
/// origin, node J at `(0, 0, H)`, default local y = global Y, local z = −global X): at
/// the shortening `w`, node J runs a figure-of-eight orbit with lateral amplitude
/// `amplitude` (out to 150 mm for the thesis runs, past the critical point), with small
/// end rotations about both horizontal axes and a little torsion (12 values per step).
pub fn protocol_3d(w: f64, amplitude: f64, steps: usize) -> Vec<f64> {
    (0..steps)
        .flat_map(|i| {
            let t = std::f64::consts::TAU * i as f64 / steps as f64 * 2.0;
            let ramp = (i as f64 / (steps as f64 / 4.0)).min(1.0);
            let (ux, uy) = (
                ramp * amplitude * (0.5 * t).sin(),
                ramp * 0.6 * amplitude * t.sin(),
            );
            let r = 1.5e-4 * (0.3 * t).sin();
            [
                0.0,
                0.0,
                0.0,
                0.2 * r,
                -0.1 * r,
                0.0,
                ux,
                uy,
                -w,
                0.5 * r,
                r,
                -0.7 * r,
            ]
        })
        .collect()
}

/// Per-step results of the core `Element3d` (vertical, height `H`, default
/// configuration).
pub fn reference_3d(params: &Arc<BearingParams>, ug: &[f64]) -> NodalReference {
    let h = params.derived().height;
    let mut el = Element3d::new(
        params.clone(),
        [0.0; 3],
        [0.0, 0.0, h],
        Element3dConfig::default(),
    )
    .expect("element");
    run_nodal(&mut el, ug)
}

/// Asserts bit-for-bit equality of two arrays, naming the first difference.
pub fn assert_bits_eq(what: &str, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths differ");
    if let Some(i) = got
        .iter()
        .zip(want)
        .position(|(a, b)| a.to_bits() != b.to_bits())
    {
        panic!(
            "{what}: first difference at index {i}: C/ABI {:e} vs Rust {:e}",
            got[i], want[i]
        );
    }
}

/// The text written by a C test into its log buffer.
pub fn log_text(buf: &[c_char]) -> String {
    let bytes: Vec<u8> = buf
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Directory holding the ffi crate's outputs (`liblrb.so`, `liblrb.a`): the `deps`
/// directory of the running test executable.
pub fn artifact_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current_exe");
    exe.parent().expect("exe dir").to_path_buf()
}

fn artifact(name: &str) -> PathBuf {
    let dir = artifact_dir();
    for d in [dir.clone(), dir.join("..")] {
        let p = d.join(name);
        if p.exists() {
            return p;
        }
    }
    panic!(
        "{name} not found in {} (cargo builds it with the lead-rubber-ffi crate; run the \
         tests through cargo test)",
        dir.display()
    );
}

/// The release (or current profile) `cdylib`.
pub fn cdylib_path() -> PathBuf {
    artifact(if cfg!(target_os = "macos") {
        "liblrb.dylib"
    } else {
        "liblrb.so"
    })
}

/// The `staticlib`.
pub fn staticlib_path() -> PathBuf {
    artifact("liblrb.a")
}

/// System libraries a C program linking `liblrb.a` needs (`rustc --print
/// native-static-libs` on Linux).
pub const NATIVE_STATIC_LIBS: &[&str] = &[
    "-lgcc_s",
    "-lutil",
    "-lrt",
    "-lpthread",
    "-lm",
    "-ldl",
    "-lc",
];

/// Repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The C compiler: `$CC` or `cc`.
pub fn c_compiler() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".to_string())
}

/// A scratch directory `name` for one test under `base` (pass
/// `env!("CARGO_TARGET_TMPDIR")`, cargo's per-target temp dir for integration tests).
pub fn scratch_dir(base: &str, name: &str) -> PathBuf {
    let d = Path::new(base).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}
