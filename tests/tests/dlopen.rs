//! A host that loads the library at run time (as FE programs load element plugins with
//! `dlopen`/`dlsym`): opens the `cdylib` built by this `cargo test` run with libloading,
//! checks the ABI version first, then runs the thesis protocol through the handle API
//! and the kernel and compares with the Rust API bit for bit.

use std::ffi::{CStr, c_char};

use lead_rubber_ffi_tests::*;
use libloading::{Library, Symbol};
use lrb::{
    LRB_OK, LRB_STATE_FIXED_LEN, LRB_TANGENT_CONSISTENT, lrb_element, lrb_params, lrb_step_report,
};

/// The entry points this host uses, resolved once.
struct Api<'l> {
    abi_version: Symbol<'l, unsafe extern "C" fn() -> u32>,
    version: Symbol<'l, unsafe extern "C" fn() -> *const c_char>,
    params_preset: Symbol<'l, unsafe extern "C" fn(*const c_char, *mut *mut lrb_params) -> i32>,
    params_free: Symbol<'l, unsafe extern "C" fn(*mut lrb_params)>,
    element_new: Symbol<'l, unsafe extern "C" fn(*const lrb_params, *mut *mut lrb_element) -> i32>,
    element_free: Symbol<'l, unsafe extern "C" fn(*mut lrb_element)>,
    set_trial: Symbol<
        'l,
        unsafe extern "C" fn(*mut lrb_element, *const f64, usize, f64, *mut lrb_step_report) -> i32,
    >,
    resisting_force: Symbol<'l, unsafe extern "C" fn(*mut lrb_element, *mut f64, usize) -> i32>,
    tangent: Symbol<'l, unsafe extern "C" fn(*mut lrb_element, *mut f64, usize) -> i32>,
    commit: Symbol<'l, unsafe extern "C" fn(*mut lrb_element) -> i32>,
    committed_state: Symbol<'l, unsafe extern "C" fn(*mut lrb_element, *mut f64, usize) -> i32>,
    state_len: Symbol<'l, unsafe extern "C" fn(*const lrb_params, *mut usize) -> i32>,
    state_init: Symbol<'l, unsafe extern "C" fn(*const lrb_params, *mut f64, usize) -> i32>,
    #[allow(clippy::type_complexity)]
    integrate: Symbol<
        'l,
        unsafe extern "C" fn(
            *const lrb_params,
            *const f64,
            *mut f64,
            usize,
            *const f64,
            f64,
            i32,
            *mut f64,
            *mut f64,
            *mut lrb_step_report,
        ) -> i32,
    >,
    debug_panic: Symbol<'l, unsafe extern "C" fn() -> i32>,
    last_error_message: Symbol<'l, unsafe extern "C" fn(*mut c_char, usize) -> usize>,
}

impl<'l> Api<'l> {
    fn load(lib: &'l Library) -> Api<'l> {
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the symbol has the signature declared in include/lrb.h, which
                // the field's type repeats.
                unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                    .unwrap_or_else(|e| panic!("dlsym {}: {e}", $name))
            };
        }
        Api {
            abi_version: sym!("lrb_abi_version"),
            version: sym!("lrb_version"),
            params_preset: sym!("lrb_params_preset"),
            params_free: sym!("lrb_params_free"),
            element_new: sym!("lrb_element_new"),
            element_free: sym!("lrb_element_free"),
            set_trial: sym!("lrb_element_set_trial"),
            resisting_force: sym!("lrb_element_resisting_force"),
            tangent: sym!("lrb_element_tangent"),
            commit: sym!("lrb_element_commit"),
            committed_state: sym!("lrb_element_committed_state"),
            state_len: sym!("lrb_state_len"),
            state_init: sym!("lrb_state_init"),
            integrate: sym!("lrb_integrate"),
            debug_panic: sym!("lrb_debug_panic"),
            last_error_message: sym!("lrb_last_error_message"),
        }
    }
}

/// The `#define` value of `name` in the committed header.
fn header_define(name: &str) -> String {
    let h = std::fs::read_to_string(repo_root().join("include/lrb.h")).expect("include/lrb.h");
    h.lines()
        .find_map(|l| l.strip_prefix(&format!("#define {name} ")))
        .unwrap_or_else(|| panic!("no #define {name}"))
        .trim()
        .to_string()
}

#[test]
fn dlopen_the_cdylib_check_the_abi_and_run_the_protocol() {
    let path = cdylib_path();
    println!("loading {}", path.display());
    // SAFETY: our own library; its initialisers are Rust's std only.
    let lib = unsafe { Library::new(&path) }.expect("dlopen liblrb");
    let api = Api::load(&lib);

    // ABI check first, against the header's macros.
    let major: u32 = header_define("LRB_VERSION_MAJOR").parse().unwrap();
    let minor: u32 = header_define("LRB_VERSION_MINOR").parse().unwrap();
    // SAFETY: no arguments; returns a static string.
    let (abi, version) = unsafe { ((api.abi_version)(), CStr::from_ptr((api.version)())) };
    assert_eq!(
        abi,
        (major << 16) | minor,
        "ABI version of the loaded library"
    );
    assert_eq!(version.to_str().unwrap(), env!("CARGO_PKG_VERSION"));

    let params = thesis_lrb();
    let (u, w) = thesis_protocol(&params);
    let r = reference_basic(&params, &u, &w);
    let n = u.len();

    let mut p: *mut lrb_params = std::ptr::null_mut();
    // SAFETY: NUL-terminated name, valid out-pointer.
    assert_eq!(
        unsafe { (api.params_preset)(c"thesis-lrb".as_ptr(), &mut p) },
        LRB_OK
    );
    // The record length comes from the loaded library, for these parameters.
    let mut len = 0;
    // SAFETY: `p` is live; valid out-pointer.
    assert_eq!(unsafe { (api.state_len)(p, &mut len) }, LRB_OK);
    assert_eq!(len, len_2d(&params));
    assert_eq!(len, LRB_STATE_FIXED_LEN + 20);

    // Handle API.
    let mut e: *mut lrb_element = std::ptr::null_mut();
    // SAFETY: `p` is live; valid out-pointer.
    assert_eq!(unsafe { (api.element_new)(p, &mut e) }, LRB_OK);
    let (mut f, mut t, mut s) = (vec![0.0; 3 * n], vec![0.0; 6 * n], vec![0.0; len * n]);
    for i in 0..n {
        let d = [u[i], w[i]];
        let mut rep = lrb_step_report {
            dt_scale: 1.0,
            residual: 0.0,
            local_iterations: 0,
            substeps: 0,
            flags: 0,
            limits: 0,
        };
        // SAFETY: `e` is live and used by this thread only; buffers of the documented sizes.
        unsafe {
            assert_eq!((api.set_trial)(e, d.as_ptr(), 2, 0.01, &mut rep), LRB_OK);
            assert_eq!((api.resisting_force)(e, f[3 * i..].as_mut_ptr(), 3), LRB_OK);
            assert_eq!((api.tangent)(e, t[6 * i..].as_mut_ptr(), 6), LRB_OK);
            assert_eq!((api.commit)(e), LRB_OK);
            assert_eq!(
                (api.committed_state)(e, s[len * i..].as_mut_ptr(), len),
                LRB_OK
            );
        }
    }
    assert_bits_eq("dlopen handle: forces", &f, &r.force);
    assert_bits_eq("dlopen handle: tangents", &t, &r.tangent);
    assert_bits_eq("dlopen handle: states", &s, &r.state);

    // Kernel.
    let (mut s0, mut s1) = (vec![0.0; len], vec![0.0; len]);
    // SAFETY: `p` is live; `s0` has `len` doubles.
    assert_eq!(unsafe { (api.state_init)(p, s0.as_mut_ptr(), len) }, LRB_OK);
    for i in 0..n {
        let d = [u[i], w[i]];
        let mut rep = lrb_step_report {
            dt_scale: 1.0,
            residual: 0.0,
            local_iterations: 0,
            substeps: 0,
            flags: 0,
            limits: 0,
        };
        // SAFETY: live params, disjoint state buffers of `len` doubles, documented sizes.
        let rc = unsafe {
            (api.integrate)(
                p,
                s0.as_ptr(),
                s1.as_mut_ptr(),
                len,
                d.as_ptr(),
                0.01,
                LRB_TANGENT_CONSISTENT,
                f[3 * i..].as_mut_ptr(),
                t[6 * i..].as_mut_ptr(),
                &mut rep,
            )
        };
        assert_eq!(rc, LRB_OK);
        std::mem::swap(&mut s0, &mut s1);
        s[len * i..len * (i + 1)].copy_from_slice(&s0);
    }
    assert_bits_eq("dlopen kernel: forces", &f, &r.force);
    assert_bits_eq("dlopen kernel: tangents", &t, &r.tangent);
    assert_bits_eq("dlopen kernel: states", &s, &r.state);

    // A panic inside the loaded library is caught there too.
    // SAFETY: no arguments; the message buffer has 256 bytes.
    unsafe {
        assert_eq!((api.debug_panic)(), lrb::LRB_ERR_PANIC);
        let mut msg = [0 as c_char; 256];
        (api.last_error_message)(msg.as_mut_ptr(), msg.len());
        let msg = CStr::from_ptr(msg.as_ptr()).to_string_lossy();
        assert!(msg.contains("deliberate panic"), "{msg}");
    }

    // SAFETY: each handle freed once.
    unsafe {
        (api.element_free)(e);
        (api.params_free)(p);
    }
}
