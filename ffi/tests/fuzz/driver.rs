//! The in-project fuzz driver (`docs/reliability.md` §5): seeded and
//! deterministic, over the C ABI and the Rust API. Case `k` of seed `s` draws everything
//! from its own generator, so `lrb-fuzz --seed s --case k` replays it alone.
//!
//! Each case draws a parameter set (realistic, extreme or invalid; lengths and forces in
//! a random consistent unit set), builds it through `lrb_params_from_values`, the TOML
//! text of the same values (C and Rust) and hostile mutations of that text, then runs
//! random walks of the basic kernel, the two-node 2-D and 3-D kernels and an element
//! handle, with realistic, boundary and hostile inputs and hostile ABI arguments (NULL,
//! wrong lengths, overlapping and misaligned buffers). After every call the contract is
//! checked: no panic; on success every output finite and the record a fixed point (the
//! same input re-solved from it gives it back within `FIXED_POINT_TOLERANCE`); on
//! failure no output written and a clean message; the committed record never touched;
//! accepted parameters with finite positive derived quantities and a virgin state; the
//! C ABI and the Rust API bit-identical. Violations are counted by kind ([`Finding`]).
//! The module is shared by the bounded test (`ffi/tests/fuzz.rs`) and the example binary
//! `lrb-fuzz` (`ffi/examples/lrb-fuzz.rs`, run by `scripts/fuzz.sh`).

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

use lead_rubber::kernel::FIXED_POINT_TOLERANCE;
use lead_rubber::params::{Dimension, UnitSystem};
use lead_rubber::tools::rng::SplitMix64;
use lead_rubber::{
    Bearing2d, BearingParams, Input2d, NewtonOptions, TangentKind, integrate_into, state_deviation,
};
use lrb::*;

/// What a contract violation is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Finding {
    /// A panic caught at the C boundary (`LRB_ERR_PANIC`) or in a Rust API call.
    Panic,
    /// `LRB_OK` (or `Ok`) with a NaN or infinite output.
    NonFiniteSuccess,
    /// An output buffer written by a failing call.
    WriteOnFailure,
    /// The committed record (`state0`, a handle's committed state) changed by a call.
    CommittedChanged,
    /// Accepted parameters with a non-finite or non-positive derived quantity, or no
    /// virgin state or initial tangent.
    UnusableParams,
    /// A success whose record does not re-solve at its own input to itself (a record
    /// without springs' memory).
    NoFixedPoint,
    /// The same for a record that carries springs' memory (`eps_max[k] > 0`: springs
    /// that cavitated), counted apart because the memory is a cause of its own
    /// (`docs/reliability.md` §5).
    NoFixedPointAfterCavitation,
    /// The C ABI and the Rust API disagree (acceptance or bits).
    Disagreement,
    /// A message that is not a clean C string of at most 1024 bytes.
    DirtyMessage,
    /// A status that the contract excludes (e.g. OK for a NULL argument, a recoverable
    /// code for an out-of-range input).
    WrongStatus,
    /// A kernel call repeated after unrelated calls (other records, a corrupted record,
    /// another parameter set, failing calls) that does not give the first call's status
    /// and bits: the kernel is not pure.
    Impure,
    /// An element that imported a committed record does not give, bit for bit, the
    /// trial of a fresh element given the same import (or the kernel's from that record).
    ImportNotReset,
    /// The same bearing in kN-mm-s, N-m-s and kip-in-s gives another status, or forces
    /// that differ by more than [`UNITS_TOLERANCE`] of the force scale.
    UnitsDiffer,
}

/// Relative agreement of the forces of one bearing in three unit systems
/// ([`Finding::UnitsDiffer`]), relative to the larger of the force and the bearing's
/// force scale `G0·Ab/Tr·H`: ten times the local solve's tolerance (1e-10 on the scaled
/// residual), for steps whose records were all converged to it. A step (or a committed
/// record it starts from) accepted at the residual's round-off floor, with a scaled
/// residual `r` above that tolerance, is only as accurate as `r`: the tolerance is then
/// `UNITS_TOLERANCE·r/1e-10` (`docs/reliability.md` §5).
pub const UNITS_TOLERANCE: f64 = 1e-9;

/// Counters of a run.
#[derive(Debug, Default, Clone)]
pub struct Tally {
    /// Cases run.
    pub cases: u64,
    /// Calls into the library (C ABI and Rust API).
    pub calls: u64,
    /// Parameter sets accepted / refused by `lrb_params_from_values`.
    pub params_accepted: u64,
    /// See `params_accepted`.
    pub params_refused: u64,
    /// State determinations that succeeded, and re-solves checked.
    pub successes: u64,
    /// See `successes`.
    pub resolves: u64,
    /// Largest state deviation of a re-solve.
    pub max_deviation: f64,
    /// Kernel calls repeated after unrelated calls and compared bit for bit.
    pub replays: u64,
    /// Element imports compared with a fresh element's and with the kernel.
    pub imports: u64,
    /// Steps compared across the three unit systems, the largest relative force
    /// difference among them, and the steps not compared because an input lay within
    /// 1e-12 of the deformation range's edge (where rounding of the unit conversion may
    /// move it across).
    pub unit_steps: u64,
    /// See `unit_steps`.
    pub unit_max_deviation: f64,
    /// See `unit_steps`.
    pub unit_edge_skipped: u64,
    /// Steps compared with the tolerance widened by a round-off-floor acceptance
    /// ([`UNITS_TOLERANCE`]), and the largest force difference relative to each step's
    /// widening (the difference to hold below `UNITS_TOLERANCE`).
    pub unit_floor_steps: u64,
    /// See `unit_floor_steps`.
    pub unit_max_relative: f64,
    /// Basic-kernel successes accepted at the residual's round-off floor (a reported
    /// residual above the tolerance, `docs/theory.md` §5: then the returned state's own)
    /// and the largest such residual.
    pub floor_acceptances: u64,
    /// See `floor_acceptances`.
    pub floor_max_residual: f64,
    /// Returned status codes (all calls).
    pub status: BTreeMap<i32, u64>,
    /// Findings by kind.
    pub findings: BTreeMap<Finding, u64>,
    /// The first findings of every kind, with case and detail.
    pub examples: Vec<String>,
}

impl Tally {
    /// Number of findings of every kind.
    pub fn total_findings(&self) -> u64 {
        self.findings.values().sum()
    }

    fn finding(&mut self, kind: Finding, case: u64, detail: String) {
        let n = self.findings.entry(kind).or_default();
        *n += 1;
        // The first 8 of every kind.
        if *n <= 8 {
            self.examples
                .push(format!("case {case}: {kind:?}: {detail}"));
        }
    }

    /// A multi-line summary.
    pub fn report(&self, seed: u64, elapsed: Duration) -> String {
        let mut s = format!(
            "seed {seed}: {} cases, {} calls in {:.1} s; params accepted {} refused {}; \
             successes {} (re-solved {}, largest state deviation {:.3e}, tolerance {:.0e})\n",
            self.cases,
            self.calls,
            elapsed.as_secs_f64(),
            self.params_accepted,
            self.params_refused,
            self.successes,
            self.resolves,
            self.max_deviation,
            FIXED_POINT_TOLERANCE
        );
        s += &format!(
            "replayed calls {}, imports checked {}; unit-system steps {} (largest force \
             difference {:.3e}, tolerance {:.0e}; {} after a round-off-floor acceptance, \
             largest difference per widening {:.3e}; {} at the range edge not compared)\n",
            self.replays,
            self.imports,
            self.unit_steps,
            self.unit_max_deviation,
            UNITS_TOLERANCE,
            self.unit_floor_steps,
            self.unit_max_relative,
            self.unit_edge_skipped
        );
        s += &format!(
            "accepted at the round-off floor: {} (largest returned residual {:.3e})\n",
            self.floor_acceptances, self.floor_max_residual
        );
        s += "status codes:";
        for (code, n) in &self.status {
            s += &format!(" {}={n}", name(*code));
        }
        s += &format!("\nfindings: {}", self.total_findings());
        for (kind, n) in &self.findings {
            s += &format!(" {kind:?}={n}");
        }
        for e in &self.examples {
            s += &format!("\n  {e}");
        }
        s
    }
}

fn name(code: i32) -> String {
    // SAFETY: `lrb_status_name` returns a static NUL-terminated string.
    unsafe { std::ffi::CStr::from_ptr(lrb_status_name(code)) }
        .to_string_lossy()
        .into_owned()
}

/// Bits written into output buffers before a call, to see whether it wrote them.
const SENTINEL: f64 = -7.777_777_777_777_777e77;

/// The state of one case: its generator, its number and the tally it adds to.
struct Case<'a> {
    r: SplitMix64,
    id: u64,
    t: &'a mut Tally,
}

impl Case<'_> {
    fn unit(&mut self) -> f64 {
        self.r.unit()
    }
    fn uniform(&mut self, a: f64, b: f64) -> f64 {
        self.r.uniform(a, b)
    }
    fn chance(&mut self, p: f64) -> bool {
        self.r.unit() < p
    }
    fn below(&mut self, n: u64) -> u64 {
        self.r.below(n)
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.uniform(lo, hi))
    }
    fn find(&mut self, kind: Finding, detail: String) {
        let id = self.id;
        self.t.finding(kind, id, detail);
    }
    /// Counts a C call's status; checks the message of a failure and flags a panic.
    fn status(&mut self, what: &str, rc: i32) -> i32 {
        self.t.calls += 1;
        *self.t.status.entry(rc).or_default() += 1;
        if rc == LRB_ERR_PANIC {
            let m = message();
            self.find(Finding::Panic, format!("{what}: {m}"));
        } else if rc != LRB_OK && !message_is_clean() {
            self.find(Finding::DirtyMessage, format!("{what}: {:?}", message()));
        }
        rc
    }
    /// A Rust API call, with its panic caught and counted.
    fn rust<R>(&mut self, what: &str, f: impl FnOnce() -> R) -> Option<R> {
        self.t.calls += 1;
        match catch_unwind(AssertUnwindSafe(f)) {
            Ok(r) => Some(r),
            Err(_) => {
                self.find(Finding::Panic, format!("Rust API {what}"));
                None
            }
        }
    }
}

/// The calling thread's last message.
fn message() -> String {
    let mut buf = vec![0 as c_char; 4096];
    // SAFETY: `buf` has 4096 writable bytes.
    let n = unsafe { lrb_last_error_message(buf.as_mut_ptr(), buf.len()) };
    let bytes: Vec<u8> = buf[..n.min(4095)].iter().map(|&c| c as u8).collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The last message is a clean C string: no NUL or other control character before its
/// returned length, at most 1024 bytes.
fn message_is_clean() -> bool {
    let mut buf = vec![0 as c_char; 4096];
    // SAFETY: `buf` has 4096 writable bytes.
    let n = unsafe { lrb_last_error_message(buf.as_mut_ptr(), buf.len()) };
    n <= 1024
        && buf[..n]
            .iter()
            .all(|&c| (c as u8) >= 0x20 && (c as u8) != 0x7f)
}

// ------------------------------------------------------------------ parameters --

/// How a parameter set was drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Realistic,
    Extreme,
    Invalid,
}

/// A realistic bearing in kN-mm, scaled to a random consistent unit set.
fn realistic(c: &mut Case) -> Vec<f64> {
    let d_o = c.uniform(100.0, 1500.0);
    let d_i = if c.chance(0.3) {
        0.0
    } else {
        d_o * c.uniform(0.05, 0.35)
    };
    let tr = c.uniform(2.0, 15.0);
    let n = (4 + c.below(37)) as f64;
    let ts = c.uniform(1.0, 5.0);
    let g0 = c.uniform(0.3e-3, 1.5e-3);
    let shape = match c.below(3) {
        0 => -1.0,
        1 => -2.0,
        _ => c.uniform(5.0, 40.0),
    };
    let bulk = if c.chance(0.5) {
        0.0
    } else {
        c.uniform(1.0, 3.0)
    };
    let soft = c.uniform(0.0, 0.5);
    let sigma = if c.chance(0.5) {
        0.0
    } else {
        g0 * c.uniform(1.0, 5.0)
    };
    let a_t = if c.chance(0.5) { 0.0 } else { c.unit() };
    let springs = (2 * (2 + c.below(29))) as f64;
    let mut v = vec![
        d_o, d_i, tr, n, ts, g0, shape, bulk, soft, sigma, a_t, springs,
    ];
    if c.chance(0.6) {
        let ks = g0 * std::f64::consts::PI * (d_o * d_o - d_i * d_i) / 4.0 / (n * tr);
        let beta = c.uniform(0.05, 0.5);
        v.extend([
            ks * c.uniform(5.0, 50.0),
            c.uniform(0.005, 0.2),
            c.uniform(0.5, 20.0),
            c.uniform(1.0, 3.0),
            beta,
            c.uniform(beta, 1.0),
        ]);
    } else if c.chance(0.5) {
        v.extend([0.0; 6]);
    }
    scale_units(c, &mut v);
    v
}

/// Lengths ×L and forces ×F (m or µm, N or MN): stresses ×F/L², stiffness ×F/L.
fn scale_units(c: &mut Case, v: &mut [f64]) {
    if !c.chance(0.3) {
        return;
    }
    let l = [1e-3, 1.0, 1e3][c.below(3) as usize];
    let f = [1e3, 1.0, 1e-3][c.below(3) as usize];
    for i in [0, 1, 2, 4] {
        v[i] *= l;
    }
    for i in [5, 7, 9] {
        v[i] *= f / (l * l);
    }
    if v.len() == 18 {
        v[12] *= f / l;
        v[14] *= l;
    }
}

/// A field set to an extreme value: any decade, a subnormal, a domain bound ±1 ulp.
fn extreme(c: &mut Case) -> Vec<f64> {
    let mut v = realistic(c);
    for _ in 0..1 + c.below(3) {
        let i = c.below(v.len() as u64) as usize;
        v[i] = match c.below(4) {
            0 => c.log_uniform(-320.0, 308.0),
            1 => f64::from_bits(1 + c.below(1 << 52)),
            2 => v[i] * (1.0 + c.uniform(-1e-12, 1e-12)),
            _ => v[i] * c.log_uniform(-12.0, 12.0),
        };
    }
    v
}

/// An invalid set: a NaN, infinity, negative, non-integer or ratio-breaking value, or a
/// wrong length.
fn invalid(c: &mut Case) -> Vec<f64> {
    let mut v = realistic(c);
    let i = c.below(v.len() as u64) as usize;
    v[i] = match c.below(6) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => -v[i].abs() - 1.0,
        3 => v[i] + 0.5,
        4 => v[0] * 2.0,
        _ => -f64::MAX,
    };
    if c.chance(0.1) {
        let len = [0, 1, 11, 13, 17, 19][c.below(6) as usize];
        v.resize(len, 1.0);
    }
    v
}

fn draw_params(c: &mut Case) -> (Kind, Vec<f64>) {
    match c.below(20) {
        0..=10 => (Kind::Realistic, realistic(c)),
        11..=16 => (Kind::Extreme, extreme(c)),
        _ => (Kind::Invalid, invalid(c)),
    }
}

/// A TOML number (TOML spells the specials `nan`, `inf`).
fn toml_num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:?}")
    }
}

/// A TOML integer when `x` is one, else the number (which the schema refuses).
fn toml_int(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 9e15 {
        format!("{}", x as i64)
    } else {
        toml_num(x)
    }
}

/// The parameter text of the flat values, as `lrb_params_from_values` reads them.
fn toml_of(v: &[f64]) -> String {
    let shape = match v[6] {
        -1.0 => "\"hole-free\"".to_string(),
        -2.0 => "\"lead-filled\"".to_string(),
        x => toml_num(x),
    };
    let mut s = format!(
        "units = \"kN-mm-s\"\n[geometry]\nouter_diameter = {}\ninner_diameter = {}\n\
         rubber_layer_thickness = {}\nrubber_layers = {}\nshim_thickness = {}\n\
         [rubber]\nshear_modulus = {}\nshape_factor = {shape}\nshear_softening = {}\n\
         tension_post_yield_ratio = {}\n",
        toml_num(v[0]),
        toml_num(v[1]),
        toml_num(v[2]),
        toml_int(v[3]),
        toml_num(v[4]),
        toml_num(v[5]),
        toml_num(v[8]),
        toml_num(v[10]),
    );
    if v[7] != 0.0 {
        s += &format!("bulk_modulus = {}\n", toml_num(v[7]));
    }
    if v[9] != 0.0 {
        s += &format!("cavitation_stress = {}\n", toml_num(v[9]));
    }
    s += &format!("[section]\nsprings = {}\n", toml_int(v[11]));
    if v.len() == 18 && v[12] != 0.0 {
        let keys = [
            "stiffness",
            "alpha",
            "yield_displacement",
            "exponent",
            "beta",
            "gamma",
        ];
        s += "[lead]\n";
        for (k, x) in keys.iter().zip(&v[12..]) {
            s += &format!("{k} = {}\n", toml_num(*x));
        }
    }
    s
}

/// Owns a parameter handle.
struct Params(*mut lrb_params);

impl Drop for Params {
    fn drop(&mut self) {
        // SAFETY: a handle from `lrb_params_from_*` (or NULL), freed once.
        unsafe { lrb_params_free(self.0) };
    }
}

/// `lrb_params_from_values`, with its contract on failure (the out pointer untouched).
fn params_from_values(c: &mut Case, v: &[f64]) -> Option<Params> {
    let sentinel = 0x5a5a_usize as *mut lrb_params;
    let mut out = sentinel;
    // SAFETY: `v` has `v.len()` readable doubles; `out` is writable.
    let rc = unsafe { lrb_params_from_values(v.as_ptr(), v.len(), &mut out) };
    c.status("lrb_params_from_values", rc);
    if rc != LRB_OK {
        if out != sentinel {
            c.find(
                Finding::WriteOnFailure,
                "lrb_params_from_values wrote `out`".into(),
            );
        }
        return None;
    }
    Some(Params(out))
}

/// `lrb_params_from_toml` on raw bytes.
fn params_from_toml(c: &mut Case, text: &[u8]) -> Option<Params> {
    let mut out = null_mut();
    // SAFETY: `text` has `text.len()` readable bytes; `out` is writable.
    let rc = unsafe { lrb_params_from_toml(text.as_ptr().cast(), text.len(), &mut out) };
    (c.status("lrb_params_from_toml", rc) == LRB_OK).then_some(Params(out))
}

/// A report whose `dt_scale` is 1 (the host accepts no growth).
fn new_report() -> lrb_step_report {
    lrb_step_report {
        dt_scale: 1.0,
        residual: 0.0,
        local_iterations: 0,
        substeps: 0,
        flags: 0,
        limits: 0,
    }
}

/// `lrb_params_info` of a live handle.
fn bearing_info(c: &mut Case, p: &Params) -> lrb_bearing_info {
    let mut info = lrb_bearing_info {
        height: 0.0,
        rubber_thickness: 0.0,
        bonded_area: 0.0,
        shear_stiffness: 0.0,
        rotational_stiffness: 0.0,
        critical_load: 0.0,
        characteristic_strength: 0.0,
    };
    // SAFETY: a live handle and a writable struct.
    c.status("lrb_params_info", unsafe {
        lrb_params_info(p.0, &mut info)
    });
    info
}

/// The derived quantities of accepted parameters are finite and > 0 and the virgin
/// state and initial tangent exist and are finite.
fn check_usable(c: &mut Case, p: &Params) -> bool {
    let info = bearing_info(c, p);
    let derived = [
        info.height,
        info.rubber_thickness,
        info.bonded_area,
        info.shear_stiffness,
        info.rotational_stiffness,
        info.critical_load,
    ];
    let positive = derived.iter().all(|x| x.is_finite() && *x > 0.0)
        && info.characteristic_strength.is_finite();
    let n = state_len(c, p);
    let mut s = vec![0.0; n];
    let mut t = [0.0; 6];
    // SAFETY: `s` has `n` doubles, `t` 6.
    let init = unsafe { lrb_state_init(p.0, s.as_mut_ptr(), n) };
    // SAFETY: as above.
    let tan = unsafe { lrb_initial_tangent(p.0, t.as_mut_ptr()) };
    c.status("lrb_state_init", init);
    c.status("lrb_initial_tangent", tan);
    let ok = positive && init == LRB_OK && tan == LRB_OK && finite(&s) && finite(&t);
    if !ok {
        c.find(
            Finding::UnusableParams,
            format!("derived {derived:?}, state_init {init}, initial_tangent {tan} {t:?}"),
        );
    }
    ok
}

fn state_len(c: &mut Case, p: &Params) -> usize {
    let mut n = 0;
    // SAFETY: a live handle and a writable `usize`.
    c.status("lrb_state_len", unsafe { lrb_state_len(p.0, &mut n) });
    n
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Hostile mutations of a parameter text: an embedded NUL, a flipped byte (maybe not
/// UTF-8), a truncation, deep nesting, an absurd number, JSON of the wrong shape.
fn hostile_texts(c: &mut Case, toml: &str) {
    let mut b = toml.as_bytes().to_vec();
    match c.below(6) {
        0 => {
            let i = c.below(b.len() as u64 + 1) as usize;
            b.insert(i, 0);
        }
        1 => {
            let i = c.below(b.len() as u64) as usize;
            b[i] = c.below(256) as u8;
        }
        2 => b.truncate(c.below(b.len() as u64) as usize),
        3 => {
            let depth = 1 + c.below(200_000) as usize;
            b = format!("a = {}{}", "[".repeat(depth), "]".repeat(depth)).into_bytes();
        }
        4 => {
            b = format!(
                "{toml}\n[x]\ny = 1e{}\n",
                "9".repeat(1 + c.below(400) as usize)
            )
            .into_bytes()
        }
        _ => {
            let json = [
                "[1, 2]",
                "{\"geometry\": []}",
                "\"a\"",
                "{\"a\u{0}\": 1}",
                "{",
            ];
            let j = json[c.below(json.len() as u64) as usize];
            let mut out = null_mut();
            // SAFETY: `j` has `j.len()` readable bytes.
            let rc = unsafe { lrb_params_from_json(j.as_ptr().cast(), j.len(), &mut out) };
            c.status("lrb_params_from_json (hostile)", rc);
            if rc == LRB_OK {
                let p = Params(out);
                check_usable(c, &p);
            }
            return;
        }
    }
    if let Some(p) = params_from_toml(c, &b) {
        check_usable(c, &p);
    }
    if let Ok(text) = std::str::from_utf8(&b) {
        c.rust("BearingParams::from_toml_str (hostile)", || {
            BearingParams::from_toml_str(text).is_ok()
        });
    }
}

// ------------------------------------------------------------------ kernels --

/// The bearing's size: `(Do, H, Tr)` from the values and the info.
fn sizes(c: &mut Case, p: &Params, v: &[f64]) -> (f64, f64, f64) {
    let info = bearing_info(c, p);
    (v[0], info.height, info.rubber_thickness)
}

/// The largest shortening at lateral deformation `u`, `Tr + |u|`
/// (`docs/reliability.md` §2).
fn w_max(u: f64, tr: f64) -> f64 {
    tr + u.abs()
}

/// A hostile value: NaN, ±inf, huge, subnormal, -0.
fn hostile_value(c: &mut Case) -> f64 {
    [
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
        1e300,
        -1e300,
        5e-324,
        -0.0,
        f64::MAX,
    ][c.below(8) as usize]
}

/// A trial deformation `(u, w)` near the committed `(u0, w0)`, anywhere in the range,
/// on its boundary, just outside it, or hostile.
fn draw_deformation(c: &mut Case, u0: f64, w0: f64, (d_o, h, tr): (f64, f64, f64)) -> [f64; 2] {
    let range = 2.0 * (d_o + h);
    match c.below(20) {
        0..=12 => [
            u0 + c.uniform(-0.1, 0.1) * h,
            w0 + c.uniform(-0.003, 0.003) * h,
        ],
        13..=15 => {
            let u = c.uniform(-range, range);
            [u, c.uniform(-2.0 * h, w_max(u, tr))]
        }
        16 => {
            let e = 1.0 + c.uniform(-1e-9, 1e-9);
            [
                range * e * if c.chance(0.5) { 1.0 } else { -1.0 },
                w_max(range, tr) * e,
            ]
        }
        17 => [u0, -2.0 * h * (1.0 + c.uniform(-1e-9, 1e-9))],
        _ => {
            let mut d = [u0, w0];
            let i = c.below(2) as usize;
            d[i] = hostile_value(c);
            d
        }
    }
}

/// Whether a deformation is inside the documented range (`docs/reliability.md` §2).
fn in_range(d: &[f64; 2], (d_o, h, tr): (f64, f64, f64)) -> bool {
    let range = 2.0 * (d_o + h);
    d[0].abs() <= range && d[1] >= -2.0 * h && d[1] <= w_max(d[0], tr)
}

/// One basic kernel call with every check: `state0` untouched, nothing written on
/// failure, finite outputs and a fixed point on success, the Rust kernel bit-identical,
/// out-of-range inputs refused with the non-recoverable code. Returns the trial record
/// on success.
fn basic_step(
    c: &mut Case,
    p: &Params,
    rp: Option<&BearingParams>,
    (s0, d): (&[f64], [f64; 2]),
    size: (f64, f64, f64),
    log: &mut Vec<Call>,
) -> Option<Vec<f64>> {
    let before = bits(s0);
    let kind = [
        LRB_TANGENT_NONE,
        LRB_TANGENT_ELASTIC,
        LRB_TANGENT_CONSISTENT,
    ][c.below(3) as usize];
    let Raw { rc, s1, f, k, r } = raw_integrate(p, s0, (d, 0.0), kind, SENTINEL);
    c.status("lrb_integrate", rc);
    log.push(Call {
        s0: s0.to_vec(),
        d,
        kind,
        rc,
        out: outcome_bits(rc, kind, &s1, &f, &k),
    });
    if bits(s0) != before {
        c.find(Finding::CommittedChanged, format!("lrb_integrate at {d:?}"));
    }
    let finite_in = d.iter().all(|x| x.is_finite());
    if finite_in && !in_range(&d, size) && rc != LRB_ERR_OUT_OF_RANGE {
        c.find(
            Finding::WrongStatus,
            format!("{d:?} outside the range gave {}", name(rc)),
        );
    }
    if rc == LRB_ERR_OUT_OF_RANGE && lrb_status_is_recoverable(rc) {
        c.find(Finding::WrongStatus, "OUT_OF_RANGE is recoverable".into());
    }
    if let Some(rp) = rp {
        compare_rust(c, rp, s0, d, rc, &s1);
    }
    if rc != LRB_OK {
        let untouched = s1
            .iter()
            .chain(&f)
            .chain(&k)
            .all(|x| x.to_bits() == SENTINEL.to_bits());
        if !untouched {
            c.find(
                Finding::WriteOnFailure,
                format!("lrb_integrate at {d:?}: {}", name(rc)),
            );
        }
        return None;
    }
    c.t.successes += 1;
    if r.residual > NewtonOptions::default().tolerance {
        c.t.floor_acceptances += 1;
        c.t.floor_max_residual = c.t.floor_max_residual.max(r.residual);
    }
    let k_used: &[f64] = if kind == LRB_TANGENT_NONE { &[] } else { &k };
    if !(finite(&s1) && finite(&f) && finite(k_used) && r.residual.is_finite()) {
        c.find(
            Finding::NonFiniteSuccess,
            format!("lrb_integrate at {d:?}: {f:?} {k:?}"),
        );
        return None;
    }
    let memory = s1[LRB_STATE_FIXED_LEN..].iter().any(|&x| x != 0.0);
    resolve(c, p, rp, &s1, d, memory);
    Some(s1)
}

/// The Rust kernel on the same record and input: the same outcome, the same bits.
fn compare_rust(c: &mut Case, rp: &BearingParams, s0: &[f64], d: [f64; 2], rc: i32, s1: &[f64]) {
    let mut r1 = vec![0.0; s0.len()];
    let input = Input2d::new(d[0], d[1]);
    let opts = NewtonOptions::default();
    let Some(out) = c.rust("integrate_into", || {
        integrate_into::<Bearing2d>(rp, s0, &input, TangentKind::Consistent, &opts, &mut r1)
    }) else {
        return;
    };
    let same = match &out {
        Ok(_) => rc == LRB_OK && bits(&r1) == bits(s1),
        Err(_) => rc != LRB_OK,
    };
    if !same {
        c.find(
            Finding::Disagreement,
            format!(
                "kernel at {d:?}: C {} vs Rust {:?}; first differing entry {:?}",
                name(rc),
                out.err(),
                (0..s1.len())
                    .find(|&i| s1[i].to_bits() != r1[i].to_bits())
                    .map(|i| (i, s1[i], r1[i]))
            ),
        );
    }
}

/// The fixed-point check: the same input from the record just returned succeeds and
/// gives it back within `FIXED_POINT_TOLERANCE` (state entries; `docs/reliability.md`
/// §3).
fn resolve(
    c: &mut Case,
    p: &Params,
    rp: Option<&BearingParams>,
    s1: &[f64],
    d: [f64; 2],
    memory: bool,
) {
    let n = s1.len();
    let Raw { rc, s1: s2, f, .. } = raw_integrate(p, s1, (d, 0.0), LRB_TANGENT_CONSISTENT, 0.0);
    c.status("lrb_integrate (re-solve)", rc);
    c.t.resolves += 1;
    // The Rust parameters (the same values through TOML) give the deviation's scale;
    // without them (a disagreement, already reported) only the status is checked.
    let dev = match (rc, rp) {
        (LRB_OK, Some(rp)) => state_deviation::<Bearing2d>(rp, s1, &s2),
        (LRB_OK, None) => 0.0,
        _ => f64::INFINITY,
    };
    if dev.is_finite() {
        c.t.max_deviation = c.t.max_deviation.max(dev);
    }
    if dev.is_nan() || dev > FIXED_POINT_TOLERANCE {
        let worst = (0..n)
            .filter(|i| !(9..23).contains(i))
            .max_by(|&i, &j| {
                let e = |k: usize| (s1[k] - s2[k]).abs() / s1[k].abs().max(s2[k].abs()).max(1e-300);
                e(i).total_cmp(&e(j))
            })
            .unwrap_or(0);
        if std::env::var_os("LRB_FUZZ_DUMP").is_some() {
            eprintln!("DUMP d={d:?}\nDUMP s1={s1:?}");
        }
        let kind = if memory {
            Finding::NoFixedPointAfterCavitation
        } else {
            Finding::NoFixedPoint
        };
        c.find(
            kind,
            format!(
                "at {d:?}: re-solve {} deviation {dev:.3e} (entry {worst}: {:e} vs {:e}; forces {f:?})",
                name(rc),
                s1[worst],
                s2[worst]
            ),
        );
    }
}

/// A random walk of the basic kernel from the virgin state.
fn basic_walk(c: &mut Case, p: &Params, rp: Option<&BearingParams>, v: &[f64], steps: usize) {
    let n = state_len(c, p);
    let size = sizes(c, p, v);
    let mut s0 = vec![0.0; n];
    // SAFETY: `s0` has `n` doubles.
    c.status("lrb_state_init", unsafe {
        lrb_state_init(p.0, s0.as_mut_ptr(), n)
    });
    let mut log = Vec::with_capacity(steps);
    for _ in 0..steps {
        let d = draw_deformation(c, s0[0], s0[1], size);
        if let Some(s1) = basic_step(c, p, rp, (&s0, d), size, &mut log)
            && c.chance(0.6)
        {
            s0 = s1;
        }
    }
    replay(c, p, &log);
    import_matches_kernel(c, p, &log);
    hostile_abi(c, p, &s0);
}

// ------------------------------------------------- purity, imports, unit systems --

/// One logged basic kernel call: its arguments, status and the bits of its outputs.
struct Call {
    s0: Vec<f64>,
    d: [f64; 2],
    kind: i32,
    rc: i32,
    out: Vec<u64>,
}

/// The bits of a call's outputs (record, forces and, unless `kind` asks for none, the
/// tangent; nothing on failure).
fn outcome_bits(rc: i32, kind: i32, s1: &[f64], f: &[f64], k: &[f64]) -> Vec<u64> {
    if rc != LRB_OK {
        return Vec::new();
    }
    let k = if kind == LRB_TANGENT_NONE { &[] } else { k };
    s1.iter().chain(f).chain(k).map(|x| x.to_bits()).collect()
}

/// The basic kernel on `(s0, d)` with tangent `kind`: status and output bits.
fn kernel_call(c: &mut Case, p: &Params, s0: &[f64], d: [f64; 2], kind: i32) -> (i32, Vec<u64>) {
    let out = raw_integrate(p, s0, (d, 0.0), kind, 0.0);
    c.status("lrb_integrate (replay)", out.rc);
    (out.rc, outcome_bits(out.rc, kind, &out.s1, &out.f, &out.k))
}

/// The outputs of one basic kernel call: status, trial record, forces, tangent, report.
struct Raw {
    rc: i32,
    s1: Vec<f64>,
    f: [f64; 3],
    k: [f64; 6],
    r: lrb_step_report,
}

/// `lrb_integrate(p, s0, d)` over the time increment `dt` with tangent `kind`, every
/// output buffer filled with `fill` before the call (a sentinel shows what it wrote).
fn raw_integrate(p: &Params, s0: &[f64], (d, dt): ([f64; 2], f64), kind: i32, fill: f64) -> Raw {
    let n = s0.len();
    let (mut s1, mut f, mut k) = (vec![fill; n], [fill; 3], [fill; 6]);
    let mut r = new_report();
    // SAFETY: buffers of the documented lengths; `p` a live handle.
    let rc = unsafe {
        lrb_integrate(
            p.0,
            s0.as_ptr(),
            s1.as_mut_ptr(),
            n,
            d.as_ptr(),
            dt,
            kind,
            f.as_mut_ptr(),
            k.as_mut_ptr(),
            &mut r,
        )
    };
    Raw { rc, s1, f, k, r }
}

/// `s0` with one entry altered as a fuzzer would (a memory entry zeroed or scaled, or
/// any entry scaled): a corrupted record, accepted or not.
fn corrupt(c: &mut Case, s0: &[f64]) -> Vec<f64> {
    let mut bad = s0.to_vec();
    let memory: Vec<usize> = (LRB_STATE_FIXED_LEN..s0.len())
        .filter(|&i| s0[i] > 0.0)
        .collect();
    if !memory.is_empty() && c.chance(0.7) {
        let i = memory[c.below(memory.len() as u64) as usize];
        bad[i] = if c.chance(0.5) {
            0.0
        } else {
            bad[i] * c.uniform(0.0, 2.0)
        };
    } else {
        let i = c.below(s0.len() as u64) as usize;
        bad[i] = bad[i] * c.log_uniform(-3.0, 3.0) + c.uniform(-1.0, 1.0);
    }
    bad
}

/// Interleaved-call purity: logged calls repeated in a random order, each after
/// unrelated calls (another logged record, a corrupted copy of its own record, the same
/// record under the thesis preset, a failing NaN input), give the first call's status
/// and bits ([`Finding::Impure`]).
fn replay(c: &mut Case, p: &Params, log: &[Call]) {
    if log.is_empty() {
        return;
    }
    let other = {
        let mut q = null_mut();
        // SAFETY: a NUL-terminated name and a writable out pointer.
        let rc = unsafe { lrb_params_preset(c"thesis-lrb".as_ptr(), &mut q) };
        (c.status("lrb_params_preset", rc) == LRB_OK).then_some(Params(q))
    };
    for _ in 0..6.min(log.len()) {
        let call = &log[c.below(log.len() as u64) as usize];
        let unrelated = &log[c.below(log.len() as u64) as usize];
        kernel_call(c, p, &unrelated.s0, unrelated.d, LRB_TANGENT_CONSISTENT);
        let bad = corrupt(c, &call.s0);
        kernel_call(c, p, &bad, call.d, LRB_TANGENT_CONSISTENT);
        if let Some(q) = &other
            && state_len(c, q) == call.s0.len()
        {
            kernel_call(c, q, &call.s0, call.d, LRB_TANGENT_CONSISTENT);
        }
        kernel_call(c, p, &call.s0, [f64::NAN, call.d[1]], call.kind);
        let (rc, out) = kernel_call(c, p, &call.s0, call.d, call.kind);
        c.t.replays += 1;
        if rc != call.rc || out != call.out {
            c.find(
                Finding::Impure,
                format!(
                    "at {:?}: first {}, repeated {} ({} of {} output entries differ)",
                    call.d,
                    name(call.rc),
                    name(rc),
                    out.iter().zip(&call.out).filter(|(a, b)| a != b).count(),
                    call.out.len()
                ),
            );
        }
    }
}

/// A basic element's trial after importing a record: element A first imports an
/// unrelated logged record (or a corrupted one) and takes its trial, then imports the
/// record; a fresh element B imports it too. Both trials must give, bit for bit, the
/// kernel's forces from that record ([`Finding::ImportNotReset`]).
fn import_matches_kernel(c: &mut Case, p: &Params, log: &[Call]) {
    let ok: Vec<&Call> = log.iter().filter(|x| x.rc == LRB_OK).collect();
    if ok.is_empty() {
        return;
    }
    let call = ok[c.below(ok.len() as u64) as usize];
    let before = &log[c.below(log.len() as u64) as usize];
    let n = call.s0.len();
    let forces = |c: &mut Case, e: *mut lrb_element, s: &[f64], d: [f64; 2]| -> Option<Vec<u64>> {
        // SAFETY: a live element; `s` has `n` doubles, `d` two.
        let imported = unsafe { lrb_element_set_committed_state(e, s.as_ptr(), n) };
        if c.status("lrb_element_set_committed_state", imported) != LRB_OK {
            return None;
        }
        // SAFETY: as above; no report.
        let rc = unsafe { lrb_element_set_trial(e, d.as_ptr(), 2, 0.0, null_mut()) };
        if c.status("lrb_element_set_trial", rc) != LRB_OK {
            return Some(Vec::new());
        }
        let mut f = [0.0; 3];
        // SAFETY: a live element; `f` has 3 doubles.
        c.status("lrb_element_resisting_force", unsafe {
            lrb_element_resisting_force(e, f.as_mut_ptr(), 3)
        });
        Some(bits(&f))
    };
    let (mut a, mut b) = (null_mut(), null_mut());
    // SAFETY: a live handle and writable out pointers.
    let made = unsafe { (lrb_element_new(p.0, &mut a), lrb_element_new(p.0, &mut b)) };
    if c.status("lrb_element_new", made.0) == LRB_OK
        && c.status("lrb_element_new", made.1) == LRB_OK
    {
        let first = if c.chance(0.5) {
            corrupt(c, &before.s0)
        } else {
            before.s0.clone()
        };
        forces(c, a, &first, before.d);
        let fa = forces(c, a, &call.s0, call.d);
        let fb = forces(c, b, &call.s0, call.d);
        let (_, out) = kernel_call(c, p, &call.s0, call.d, LRB_TANGENT_CONSISTENT);
        let kernel = out.get(n..n + 3).map(<[u64]>::to_vec);
        c.t.imports += 1;
        if fa != fb
            || fb
                .as_ref()
                .is_some_and(|f| !f.is_empty() && Some(f) != kernel.as_ref())
        {
            c.find(
                Finding::ImportNotReset,
                format!("basic element at {:?}: after another import {fa:?}, fresh {fb:?}, kernel {kernel:?}", call.d),
            );
        }
    }
    // SAFETY: elements from `lrb_element_new` (or NULL), freed once.
    unsafe {
        lrb_element_free(a);
        lrb_element_free(b);
    }
}

/// Hostile arguments of the basic kernel: NULL, wrong length, overlap, misaligned; each
/// must fail with its code and write nothing.
fn hostile_abi(c: &mut Case, p: &Params, s0: &[f64]) {
    let n = s0.len();
    let d = [1.0, 0.1];
    let mut s1 = vec![SENTINEL; n + 1];
    let mut f = [SENTINEL; 3];
    let mut k = [SENTINEL; 6];
    let mut raw = vec![0u8; 8 * (n + 2)];
    let mut r = new_report();
    let which = c.below(5);
    let (want, rc) = match which {
        0 => (LRB_ERR_NULL_ARGUMENT, {
            // SAFETY: a NULL `state0`, which the function must refuse.
            unsafe {
                lrb_integrate(
                    p.0,
                    null(),
                    s1.as_mut_ptr(),
                    n,
                    d.as_ptr(),
                    0.0,
                    4,
                    f.as_mut_ptr(),
                    k.as_mut_ptr(),
                    &mut r,
                )
            }
        }),
        1 => (LRB_ERR_BAD_LENGTH, {
            // SAFETY: buffers of `n + 1` doubles, the length passed is wrong on purpose.
            let s0b: Vec<f64> = s0.iter().copied().chain([0.0]).collect();
            unsafe {
                lrb_integrate(
                    p.0,
                    s0b.as_ptr(),
                    s1.as_mut_ptr(),
                    n + 1,
                    d.as_ptr(),
                    0.0,
                    4,
                    f.as_mut_ptr(),
                    k.as_mut_ptr(),
                    &mut r,
                )
            }
        }),
        2 => (LRB_ERR_OVERLAP, {
            s1[..n].copy_from_slice(s0);
            let base = s1.as_mut_ptr();
            // SAFETY: `state0` and `state1` overlap inside one buffer of `n + 1` doubles.
            unsafe {
                lrb_integrate(
                    p.0,
                    base,
                    base.add(1),
                    n,
                    d.as_ptr(),
                    0.0,
                    4,
                    f.as_mut_ptr(),
                    k.as_mut_ptr(),
                    &mut r,
                )
            }
        }),
        3 => (LRB_ERR_INVALID_ARGUMENT, {
            // SAFETY: a misaligned `state1` inside a byte buffer of `8 (n + 2)` bytes.
            let p1 = unsafe { raw.as_mut_ptr().add(1) }.cast::<f64>();
            unsafe {
                lrb_integrate(
                    p.0,
                    s0.as_ptr(),
                    p1,
                    n,
                    d.as_ptr(),
                    0.0,
                    4,
                    f.as_mut_ptr(),
                    k.as_mut_ptr(),
                    &mut r,
                )
            }
        }),
        _ => (LRB_ERR_UNKNOWN_ENUM, {
            // SAFETY: buffers of the documented lengths, an unknown tangent kind.
            unsafe {
                lrb_integrate(
                    p.0,
                    s0.as_ptr(),
                    s1.as_mut_ptr(),
                    n,
                    d.as_ptr(),
                    0.0,
                    2,
                    f.as_mut_ptr(),
                    k.as_mut_ptr(),
                    &mut r,
                )
            }
        }),
    };
    c.status("lrb_integrate (hostile)", rc);
    if rc != want {
        c.find(
            Finding::WrongStatus,
            format!("hostile case {which}: {} not {}", name(rc), name(want)),
        );
    }
    let written = f
        .iter()
        .chain(&k)
        .any(|x| x.to_bits() != SENTINEL.to_bits())
        || raw.iter().any(|&b| b != 0)
        || (which != 2 && s1.iter().any(|x| x.to_bits() != SENTINEL.to_bits()));
    if written {
        c.find(Finding::WriteOnFailure, format!("hostile case {which}"));
    }
}

/// A 2-D geometry for a bearing of size `(Do, H)`: realistic, extreme or invalid.
fn draw_geometry2d(c: &mut Case, (d_o, h, _): (f64, f64, f64)) -> lrb_geometry2d {
    let x0 = [c.uniform(-1e4, 1e4) * d_o, c.uniform(-1e4, 1e4) * d_o];
    let mut g = lrb_geometry2d {
        node_i: x0,
        node_j: [x0[0], x0[1] + h],
        orientation: [0.0, 0.0],
        shear_distance: c.unit(),
        rotational_stiffness: -1.0,
    };
    match c.below(8) {
        0 => {
            g.node_j = g.node_i;
            g.orientation = [c.uniform(-1.0, 1.0), c.uniform(-1.0, 1.0)];
        }
        1 => g.node_i[c.below(2) as usize] = c.log_uniform(-10.0, 308.0),
        2 => g.orientation = [c.log_uniform(-320.0, 308.0), 0.0],
        3 => g.rotational_stiffness = c.log_uniform(-10.0, 308.0),
        4 => g.shear_distance = hostile_value(c),
        _ => {}
    }
    g
}

/// A random walk of the two-node 2-D kernel: the basic contract, on global outputs.
fn frame2d_walk(c: &mut Case, p: &Params, v: &[f64], steps: usize) {
    let size = sizes(c, p, v);
    let g = draw_geometry2d(c, size);
    let mut n = 0;
    // SAFETY: a live handle, a writable `usize`.
    c.status("lrb_element2d_state_len", unsafe {
        lrb_element2d_state_len(p.0, &mut n)
    });
    let mut s0 = vec![0.0; n];
    // SAFETY: `s0` has `n` doubles.
    c.status("lrb_element2d_state_init", unsafe {
        lrb_element2d_state_init(p.0, s0.as_mut_ptr(), n)
    });
    let mut ug = [0.0; 6];
    for _ in 0..steps {
        let h = size.1;
        for x in ug.iter_mut() {
            *x += c.uniform(-0.05, 0.05) * h;
        }
        ug[2] = c.uniform(-0.01, 0.01);
        ug[5] = c.uniform(-0.01, 0.01);
        if c.chance(0.1) {
            ug[c.below(6) as usize] = hostile_value(c);
        }
        let before = bits(&s0);
        let (mut s1, mut f, mut k) = (vec![SENTINEL; n], [SENTINEL; 6], [SENTINEL; 36]);
        let mut r = new_report();
        // SAFETY: buffers of the documented lengths; `g` readable.
        let rc = unsafe {
            lrb_integrate_2d(
                p.0,
                &g,
                s0.as_ptr(),
                s1.as_mut_ptr(),
                n,
                ug.as_ptr(),
                0.0,
                4,
                f.as_mut_ptr(),
                k.as_mut_ptr(),
                &mut r,
            )
        };
        c.status("lrb_integrate_2d", rc);
        if bits(&s0) != before {
            c.find(Finding::CommittedChanged, "lrb_integrate_2d".into());
        }
        if rc == LRB_OK {
            c.t.successes += 1;
            if !(finite(&s1) && finite(&f) && finite(&k)) {
                c.find(
                    Finding::NonFiniteSuccess,
                    format!("lrb_integrate_2d {g:?} {ug:?}"),
                );
            } else if c.chance(0.6) {
                s0 = s1;
            }
        } else if s1
            .iter()
            .chain(&f)
            .chain(&k)
            .any(|x| x.to_bits() != SENTINEL.to_bits())
        {
            c.find(
                Finding::WriteOnFailure,
                format!("lrb_integrate_2d: {}", name(rc)),
            );
        }
    }
}

/// A 3-D element handle: random trials, commits, reverts and a hostile import; a
/// failed trial leaves the committed state alone and is the sticky status.
fn handle3d_walk(c: &mut Case, p: &Params, v: &[f64], steps: usize) {
    let (d_o, h, _) = sizes(c, p, v);
    let x0 = [c.uniform(-100.0, 100.0) * d_o, 0.0, 0.0];
    let g = lrb_geometry3d {
        node_i: x0,
        node_j: if c.chance(0.2) {
            [x0[0], x0[1], x0[2] + c.log_uniform(-10.0, 300.0)]
        } else {
            [x0[0], x0[1], x0[2] + h]
        },
        orientation: [0.0; 3],
        local_y: if c.chance(0.2) {
            [c.log_uniform(-320.0, 308.0), 0.0, 0.0]
        } else {
            [0.0; 3]
        },
        shear_distance: 0.5,
        rotational_stiffness: -1.0,
        torsional_stiffness: -1.0,
    };
    let mut e = null_mut();
    // SAFETY: a live handle, a readable geometry, a writable out pointer.
    if c.status("lrb_element_new_3d", unsafe {
        lrb_element_new_3d(p.0, &g, &mut e)
    }) != LRB_OK
    {
        return;
    }
    // SAFETY: a live element.
    let n = unsafe { lrb_element_state_len(e) };
    let committed = |e: *mut lrb_element| {
        let mut s = vec![0.0; n];
        // SAFETY: a live element, `s` has `n` doubles.
        let rc = unsafe { lrb_element_committed_state(e, s.as_mut_ptr(), n) };
        (rc, s)
    };
    let mut ug = [0.0; 12];
    for _ in 0..steps {
        for x in ug.iter_mut().take(9).skip(6) {
            *x += c.uniform(-0.05, 0.05) * h;
        }
        if c.chance(0.1) {
            ug[c.below(12) as usize] = hostile_value(c);
        }
        let (_, before) = committed(e);
        // SAFETY: a live element, `ug` has 12 doubles, no report.
        let rc = unsafe { lrb_element_set_trial(e, ug.as_ptr(), 12, 0.0, null_mut()) };
        c.status("lrb_element_set_trial", rc);
        let (_, after) = committed(e);
        if bits(&before) != bits(&after) {
            c.find(Finding::CommittedChanged, "lrb_element_set_trial".into());
        }
        // SAFETY: a live element.
        let st = unsafe { lrb_element_status(e) };
        if rc != LRB_OK && st != rc {
            c.find(
                Finding::WrongStatus,
                format!("set_trial {} but status {}", name(rc), name(st)),
            );
        }
        if rc == LRB_OK {
            c.t.successes += 1;
            let mut f = [0.0; 12];
            // SAFETY: a live element, `f` has 12 doubles.
            c.status("lrb_element_resisting_force", unsafe {
                lrb_element_resisting_force(e, f.as_mut_ptr(), 12)
            });
            if !finite(&f) {
                c.find(Finding::NonFiniteSuccess, format!("3-D handle {ug:?}"));
            }
            if c.chance(0.6) {
                // SAFETY: a live element.
                c.status("lrb_element_commit", unsafe { lrb_element_commit(e) });
            }
        } else {
            // SAFETY: a live element.
            c.status("lrb_element_revert_to_last_commit", unsafe {
                lrb_element_revert_to_last_commit(e)
            });
            ug = [0.0; 12];
        }
    }
    import_resets_handle(c, p, &g, e, &ug);
    let (_, mut s) = committed(e);
    let i = c.below(n as u64) as usize;
    s[i] = if c.chance(0.5) {
        hostile_value(c)
    } else {
        s[i] * c.log_uniform(-3.0, 3.0) + 1.0
    };
    let (_, before) = committed(e);
    // SAFETY: a live element, `s` has `n` doubles.
    let rc = unsafe { lrb_element_set_committed_state(e, s.as_ptr(), n) };
    c.status("lrb_element_set_committed_state (hostile)", rc);
    if rc != LRB_OK && bits(&committed(e).1) != bits(&before) {
        c.find(
            Finding::CommittedChanged,
            "refused import changed the committed state".into(),
        );
    }
    // SAFETY: a live element, freed once.
    unsafe { lrb_element_free(e) };
}

/// The walked 3-D handle `e` re-imports its own committed record, a fresh handle imports
/// it too, and both take the same trial near `ug`: the same status and force bits
/// ([`Finding::ImportNotReset`]).
fn import_resets_handle(
    c: &mut Case,
    p: &Params,
    g: &lrb_geometry3d,
    e: *mut lrb_element,
    ug: &[f64; 12],
) {
    // SAFETY: a live element.
    let n = unsafe { lrb_element_state_len(e) };
    let mut s = vec![0.0; n];
    // SAFETY: a live element, `s` has `n` doubles.
    if c.status("lrb_element_committed_state", unsafe {
        lrb_element_committed_state(e, s.as_mut_ptr(), n)
    }) != LRB_OK
    {
        return;
    }
    let mut trial = *ug;
    for x in trial.iter_mut().take(9).skip(6) {
        *x = if x.is_finite() {
            *x * c.uniform(0.9, 1.1)
        } else {
            0.0
        };
    }
    let mut fresh = null_mut();
    // SAFETY: a live handle, a readable geometry, a writable out pointer.
    if c.status("lrb_element_new_3d", unsafe {
        lrb_element_new_3d(p.0, g, &mut fresh)
    }) != LRB_OK
    {
        return;
    }
    let run = |c: &mut Case, el: *mut lrb_element| -> (i32, i32, Vec<u64>) {
        // SAFETY: a live element; `s` has `n` doubles, `trial` 12; no report.
        let imported = unsafe { lrb_element_set_committed_state(el, s.as_ptr(), n) };
        c.status("lrb_element_set_committed_state", imported);
        // SAFETY: as above.
        let rc = unsafe { lrb_element_set_trial(el, trial.as_ptr(), 12, 0.0, null_mut()) };
        c.status("lrb_element_set_trial", rc);
        let mut f = [0.0; 12];
        if rc == LRB_OK {
            // SAFETY: a live element, `f` has 12 doubles.
            c.status("lrb_element_resisting_force", unsafe {
                lrb_element_resisting_force(el, f.as_mut_ptr(), 12)
            });
        }
        (imported, rc, bits(&f))
    };
    let walked = run(c, e);
    let new = run(c, fresh);
    c.t.imports += 1;
    if walked != new {
        c.find(
            Finding::ImportNotReset,
            format!(
                "3-D handle at {trial:?}: walked element import {} trial {}, fresh import {} trial {}",
                name(walked.0),
                name(walked.1),
                name(new.0),
                name(new.1)
            ),
        );
    }
    // SAFETY: an element from `lrb_element_new_3d`, freed once.
    unsafe { lrb_element_free(fresh) };
}

/// The unit systems of the unit-equivalence walk, the first the one of the case's text.
const UNIT_SYSTEMS: [&std::ffi::CStr; 3] = [c"kN-mm-s", c"N-m-s", c"kip-in-s"];

/// `(length, force)` factors from kN-mm-s to the unit system `label`.
fn unit_factors(label: &std::ffi::CStr) -> (f64, f64) {
    let from = UnitSystem::parse("kN-mm-s").expect("a known unit system");
    let to = UnitSystem::parse(label.to_str().expect("ASCII")).expect("a known unit system");
    (
        from.factor_to(&to, Dimension::LENGTH),
        from.factor_to(&to, Dimension::FORCE),
    )
}

/// The case's bearing (its TOML text, with a heated lead core half the time) in
/// kN-mm-s, converted by `lrb_params_to_units` to N-m-s and kip-in-s: a walk of the
/// basic kernel with physical time in all three gives the same statuses and the same
/// forces to [`UNITS_TOLERANCE`] ([`Finding::UnitsDiffer`]).
fn units_walk(c: &mut Case, text: &str, v: &[f64], steps: usize) {
    let mut text = text.to_string();
    if v.len() == 18 && v[12] != 0.0 && c.chance(0.5) {
        text += &format!(
            "[lead.heating]\nstrength_decay = {}\nsteel_conductivity = {}\nsteel_diffusivity = {}\n",
            c.uniform(0.005, 0.015),
            c.uniform(20.0, 60.0),
            c.uniform(1e-5, 3e-5)
        );
    }
    let Some(base) = params_from_toml(c, text.as_bytes()) else {
        return;
    };
    let mut sets = vec![];
    for label in UNIT_SYSTEMS {
        let mut q = null_mut();
        // SAFETY: a live handle, a NUL-terminated label, a writable out pointer.
        let rc = unsafe { lrb_params_to_units(base.0, label.as_ptr(), &mut q) };
        if c.status("lrb_params_to_units", rc) != LRB_OK {
            c.find(
                Finding::UnitsDiffer,
                format!("to_units({label:?}) gave {}", name(rc)),
            );
            return;
        }
        sets.push((Params(q), unit_factors(label)));
    }
    let info = bearing_info(c, &base);
    let (d_o, h, tr) = (v[0], info.height, info.rubber_thickness);
    let scale = (info.shear_stiffness * h).max(f64::MIN_POSITIVE);
    let n = state_len(c, &base);
    let mut states: Vec<Vec<f64>> = sets
        .iter()
        .map(|(q, _)| {
            let mut s0 = vec![0.0; n];
            // SAFETY: `s0` has `n` doubles; `q` a live handle.
            c.status("lrb_state_init", unsafe {
                lrb_state_init(q.0, s0.as_mut_ptr(), n)
            });
            s0
        })
        .collect();
    // How far above the solve's tolerance the residuals of the committed records' steps
    // were (1: all converged to it).
    let solve_tolerance = NewtonOptions::default().tolerance;
    let mut committed_floor = 1.0f64;
    for _ in 0..steps {
        let (u0, w0) = (states[0][0], states[0][1]);
        let d = [
            u0 + c.uniform(-0.3, 0.3) * h,
            w0 + c.uniform(-0.01, 0.003) * h,
        ];
        let dt = if c.chance(0.8) {
            c.uniform(0.0, 0.05)
        } else {
            0.0
        };
        let edge = 2.0 * (d_o + h);
        let near =
            |x: f64, bound: f64| (x.abs() - bound.abs()).abs() <= 1e-12 * bound.abs().max(1.0);
        if near(d[0], edge) || near(d[1], w_max(d[0], tr)) || near(d[1], 2.0 * h) {
            c.t.unit_edge_skipped += 1;
            continue;
        }
        let mut results = vec![];
        for ((q, (lf, ff)), s0) in sets.iter().zip(&states) {
            let di = [d[0] * lf, d[1] * lf];
            let Raw { rc, s1, f, r, .. } =
                raw_integrate(q, s0, (di, dt), LRB_TANGENT_CONSISTENT, 0.0);
            c.status("lrb_integrate (units)", rc);
            // Forces back in kN and kN·mm.
            let back = [f[0] / ff, f[1] / ff, f[2] / (ff * lf)];
            results.push((rc, back, s1, r.residual));
        }
        c.t.unit_steps += 1;
        let floor = results
            .iter()
            .filter(|r| r.0 == LRB_OK)
            .fold(committed_floor, |m, r| m.max(r.3 / solve_tolerance));
        if floor > 1.0 {
            c.t.unit_floor_steps += 1;
        }
        let (rc0, f0, _, _) = results[0].clone();
        let mut worst = 0.0f64;
        for (rc, f, _, _) in &results[1..] {
            if *rc != rc0 {
                worst = f64::INFINITY;
            } else if rc0 == LRB_OK {
                for (j, (a, b)) in f.iter().zip(&f0).enumerate() {
                    let fs = if j == 2 { scale * h } else { scale };
                    worst = worst.max((a - b).abs() / b.abs().max(fs));
                }
            }
        }
        if worst.is_finite() {
            c.t.unit_max_deviation = c.t.unit_max_deviation.max(worst);
            c.t.unit_max_relative = c.t.unit_max_relative.max(worst / floor);
        }
        if worst.is_nan() || worst > UNITS_TOLERANCE * floor {
            if std::env::var_os("LRB_FUZZ_DUMP").is_some() {
                eprintln!("DUMPU text={text:?}\nDUMPU d={d:?}\nDUMPU dt={dt:?}");
                for (s0, r) in states.iter().zip(&results) {
                    eprintln!("DUMPU s0={s0:?}\nDUMPU f={:?}", r.1);
                }
            }
            let statuses: Vec<String> = results.iter().map(|r| name(r.0)).collect();
            c.find(
                Finding::UnitsDiffer,
                format!("at {d:?} (kN-mm), dt {dt}: statuses {statuses:?}, largest force difference {worst:.3e}"),
            );
            return;
        }
        if rc0 == LRB_OK && c.chance(0.7) {
            for (s0, (_, _, s1, _)) in states.iter_mut().zip(results) {
                *s0 = s1;
            }
            committed_floor = floor;
        }
    }
}

/// One case: draw parameters, build them every way, and exercise what was accepted.
fn run_case(c: &mut Case) {
    let (kind, v) = draw_params(c);
    let p = params_from_values(c, &v);
    let rust = if v.len() == 12 || v.len() == 18 {
        let text = toml_of(&v);
        let c_toml = params_from_toml(c, text.as_bytes());
        let r = c.rust("BearingParams::from_toml_str", || {
            BearingParams::from_toml_str(&text)
        });
        let r = r.and_then(|r| r.ok());
        if p.is_some() != c_toml.is_some() || c_toml.is_some() != r.is_some() {
            c.find(
                Finding::Disagreement,
                format!(
                    "{kind:?} {v:?}: values {} toml(C) {} toml(Rust) {}",
                    p.is_some(),
                    c_toml.is_some(),
                    r.is_some()
                ),
            );
        }
        if c.chance(0.15) {
            hostile_texts(c, &text);
        }
        if p.is_some() && c.chance(0.3) {
            units_walk(c, &text, &v, 10);
        }
        r
    } else {
        None
    };
    let Some(p) = p else {
        c.t.params_refused += 1;
        return;
    };
    c.t.params_accepted += 1;
    if !check_usable(c, &p) {
        return;
    }
    basic_walk(c, &p, rust.as_ref(), &v, 24);
    match c.below(3) {
        0 => frame2d_walk(c, &p, &v, 8),
        1 => handle3d_walk(c, &p, &v, 6),
        _ => {}
    }
}

/// Runs cases `first..` of `seed` until `budget` has passed or `max_cases` ran.
pub fn run(seed: u64, budget: Duration, first: u64, max_cases: Option<u64>) -> (Tally, Duration) {
    let start = Instant::now();
    let mut tally = Tally::default();
    let mut id = first;
    while start.elapsed() < budget && max_cases.is_none_or(|m| id - first < m) {
        let r = SplitMix64::new(seed ^ id.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let mut case = Case {
            r,
            id,
            t: &mut tally,
        };
        run_case(&mut case);
        tally.cases += 1;
        id += 1;
    }
    (tally, start.elapsed())
}

/// A parameter text of the flat values (for a replayed case's report).
pub fn describe_case(seed: u64, id: u64) -> String {
    let mut t = Tally::default();
    let r = SplitMix64::new(seed ^ id.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut c = Case { r, id, t: &mut t };
    let (kind, v) = draw_params(&mut c);
    let text = if v.len() == 12 || v.len() == 18 {
        toml_of(&v)
    } else {
        String::new()
    };
    let _ = CString::new("");
    format!("case {id} ({kind:?}): values {v:?}\n{text}")
}
