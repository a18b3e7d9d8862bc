//! The kernel is pure (`docs/theory.md` §7, `docs/ffi.md`): a state determination depends
//! only on `(params, state0, input)`. Every test here records reference results, then
//! repeats the same calls in a shuffled order with unrelated calls in between (other
//! records, another parameter set, failing calls, corrupted records) and asserts the
//! repeated results bit for bit — on both geometries, at the kernel level (raw buffers
//! and a caller-owned [`Scratch`] shared by every call) and at the element level (trials
//! and imports of committed records).

use std::sync::Arc;

use lead_rubber::tools::rng::SplitMix64;
use lead_rubber::{
    BasicElement2d, BasicElement3d, Bearing2d, Bearing3d, BearingElement, BearingParams, Element3d,
    Element3dConfig, Geometry, Input2d, Input3d, NewtonOptions, Scratch, State, TangentKind,
    initial_step, integrate_into, integrate_reusing,
};

/// The default-law thesis LRB of the shipped parameter file (springs with memory), and
/// the preset (the thesis's memoryless springs).
fn bearings() -> Vec<BearingParams> {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/examples/thesis-lrb.toml"
    );
    let text = std::fs::read_to_string(file).expect("docs/examples/thesis-lrb.toml");
    vec![
        BearingParams::from_toml_str(&text).expect("thesis-lrb.toml"),
        BearingParams::preset("thesis-lrb").expect("preset"),
    ]
}

/// A walk that pulls the bearing apart while it shears to either side, so its records
/// carry springs' memory of different cavitated patterns; every third target is a
/// recompression.
fn targets(h: f64, n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut r = SplitMix64::new(seed);
    (0..n)
        .map(|i| {
            let u = r.uniform(-0.6, 0.6) * h;
            let v = r.uniform(-0.6, 0.6) * h;
            let w = if i % 3 == 2 {
                r.uniform(0.0, 0.01) * h
            } else {
                -r.uniform(0.0, 0.08) * h
            };
            [u, v, w]
        })
        .collect()
}

/// One raw-kernel call: the status (`None` for a failure) and the bits of the trial
/// record, forces and tangent.
type Outcome = Option<Vec<u64>>;

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The geometry-specific part of the kernel tests: input from a target and the bits of
/// an outcome.
trait Case: Geometry {
    fn input(t: &[f64; 3]) -> Self::Input;
    fn outcome_bits(state1: &[f64], forces: &Self::Forces, tangent: &Self::Tangent) -> Vec<u64>;
}

impl Case for Bearing2d {
    fn input(t: &[f64; 3]) -> Input2d {
        Input2d::new(t[0], t[2]).with_dt(0.01)
    }
    fn outcome_bits(s: &[f64], f: &lead_rubber::Forces2d, k: &lead_rubber::Tangent2d) -> Vec<u64> {
        let mut out = bits(s);
        out.extend(bits(&[f.shear, f.axial, f.moment]));
        out.extend(bits(k.k.as_slice()));
        out.extend(bits(k.moment.as_slice()));
        out
    }
}

impl Case for Bearing3d {
    fn input(t: &[f64; 3]) -> Input3d {
        Input3d::new([t[0], t[1]], t[2]).with_dt(0.01)
    }
    fn outcome_bits(s: &[f64], f: &lead_rubber::Forces3d, k: &lead_rubber::Tangent3d) -> Vec<u64> {
        let mut out = bits(s);
        out.extend(bits(&f.shear));
        out.extend(bits(&[f.axial]));
        out.extend(bits(&f.moment));
        out.extend(bits(k.k.as_slice()));
        out.extend(bits(k.moment.as_slice()));
        out
    }
}

/// A walk's successful records, each with the targets to solve from it.
fn records<G: Case>(p: &BearingParams, seed: u64) -> Vec<Vec<f64>> {
    let h = p.derived().height;
    let mut s0 = initial_step::<G>(p)
        .expect("virgin state")
        .state
        .as_flat()
        .to_vec();
    let mut out = vec![s0.clone()];
    let mut s1 = s0.clone();
    for t in targets(h, 40, seed) {
        let opts = NewtonOptions::default();
        if integrate_into::<G>(p, &s0, &G::input(&t), TangentKind::None, &opts, &mut s1).is_ok() {
            s0.copy_from_slice(&s1);
            out.push(s0.clone());
        }
    }
    out
}

/// Corrupted, still valid copies of `record`: one springs' memory entry that has
/// cavitated (the first, the last and the largest) reset to zero, the stale-cache pattern
/// of the old per-thread scratch. The memory is `record[fixed..end]`.
fn corrupted(record: &[f64], fixed: usize, end: usize) -> Vec<Vec<f64>> {
    let memory: Vec<usize> = (fixed..end).filter(|&i| record[i] > 0.0).collect();
    let largest = memory
        .iter()
        .copied()
        .max_by(|&i, &j| record[i].total_cmp(&record[j]));
    [memory.first().copied(), memory.last().copied(), largest]
        .into_iter()
        .flatten()
        .map(|i| {
            let mut c = record.to_vec();
            c[i] = 0.0;
            c
        })
        .collect()
}

/// The calls the tests repeat: every record with a target near it and a far one.
fn calls<G: Case>(p: &BearingParams, seed: u64) -> Vec<(Vec<f64>, [f64; 3])> {
    let recs = records::<G>(p, seed);
    let h = p.derived().height;
    let far = targets(h, recs.len(), seed ^ 0xfeed);
    recs.into_iter()
        .zip(far)
        .flat_map(|(r, t)| {
            let near = [r[0] * 1.01 + 0.01 * h, 0.0, r[G::ND - 1] - 1e-3 * h];
            let near = if G::ND == 2 {
                near
            } else {
                [r[0], r[1] + 0.02 * h, r[2]]
            };
            [(r.clone(), near), (r, t)]
        })
        .collect()
}

/// The raw kernel (a fresh call each time) or the caller-owned-scratch kernel (one
/// `Scratch` for every call of the test, as a host keeps one per bearing).
fn solve<G: Case>(
    p: &BearingParams,
    s0: &[f64],
    t: &[f64; 3],
    scratch: Option<&mut Scratch>,
) -> Outcome {
    let opts = NewtonOptions::default();
    let kind = TangentKind::Consistent;
    let input = G::input(t);
    let mut s1 = vec![0.0; s0.len()];
    let out = match scratch {
        None => integrate_into::<G>(p, s0, &input, kind, &opts, &mut s1).ok()?,
        Some(scratch) => {
            let state0 = State::<G>::from_flat(s0).ok()?;
            let mut state1 = State::<G>::from_flat(s0).ok()?;
            let out =
                integrate_reusing(p, &state0, &input, kind, &opts, &mut state1, scratch).ok()?;
            s1.copy_from_slice(state1.as_flat());
            out
        }
    };
    Some(G::outcome_bits(
        &s1,
        &out.forces,
        &out.tangent.expect("consistent tangent"),
    ))
}

/// Unrelated calls between two repeated ones: a call from another record, from a
/// corrupted copy of the record, with the other parameter set, and two that fail
/// (out of range, NaN).
fn disturb<G: Case>(
    ps: &[BearingParams],
    calls: &[(Vec<f64>, [f64; 3])],
    here: &[f64],
    r: &mut SplitMix64,
    scratch: &mut Option<&mut Scratch>,
) {
    let (other, t) = &calls[r.below(calls.len() as u64) as usize];
    let _ = solve::<G>(&ps[0], other, t, scratch.as_deref_mut());
    for c in corrupted(here, G::FIXED_LEN, here.len()) {
        let _ = solve::<G>(&ps[0], &c, t, scratch.as_deref_mut());
    }
    let virgin = initial_step::<G>(&ps[1])
        .expect("virgin")
        .state
        .as_flat()
        .to_vec();
    let _ = solve::<G>(&ps[1], &virgin, t, scratch.as_deref_mut());
    let huge = [1e9, 1e9, 0.0];
    assert!(solve::<G>(&ps[0], here, &huge, scratch.as_deref_mut()).is_none());
    let nan = [f64::NAN, 0.0, 0.0];
    assert!(solve::<G>(&ps[0], here, &nan, scratch.as_deref_mut()).is_none());
}

/// References first (each call alone), then every call again in a shuffled order with
/// unrelated calls in between: the same bits. Returns the number of calls compared.
fn interleaved_calls_repeat_bit_for_bit<G: Case>(shared_scratch: bool) -> usize {
    let ps = bearings();
    let calls = calls::<G>(&ps[0], 7);
    let mut scratch = Scratch::default();
    let reference: Vec<Outcome> = calls
        .iter()
        .map(|(s0, t)| solve::<G>(&ps[0], s0, t, None))
        .collect();
    let mut r = SplitMix64::new(11);
    let mut order: Vec<usize> = (0..calls.len()).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, r.below(i as u64 + 1) as usize);
    }
    let mut shared = shared_scratch.then_some(&mut scratch);
    let mut compared = 0;
    for &i in &order {
        let (s0, t) = &calls[i];
        disturb::<G>(&ps, &calls, s0, &mut r, &mut shared);
        let again = solve::<G>(&ps[0], s0, t, shared.as_deref_mut());
        assert_eq!(
            again, reference[i],
            "call {i} ({t:?}) differs when repeated"
        );
        compared += usize::from(again.is_some());
    }
    let with_memory = calls
        .iter()
        .filter(|(s, _)| !corrupted(s, G::FIXED_LEN, s.len()).is_empty())
        .count();
    assert!(
        with_memory >= 10,
        "only {with_memory} calls carry springs' memory"
    );
    compared
}

#[test]
fn the_2d_kernel_repeats_every_call_bit_for_bit_whatever_ran_in_between() {
    let n = interleaved_calls_repeat_bit_for_bit::<Bearing2d>(false);
    assert!(n >= 40, "only {n} successful calls compared");
}

#[test]
fn the_3d_kernel_repeats_every_call_bit_for_bit_whatever_ran_in_between() {
    let n = interleaved_calls_repeat_bit_for_bit::<Bearing3d>(false);
    assert!(n >= 40, "only {n} successful calls compared");
}

#[test]
fn a_scratch_shared_by_unrelated_2d_calls_changes_no_result() {
    let n = interleaved_calls_repeat_bit_for_bit::<Bearing2d>(true);
    assert!(n >= 40, "only {n} successful calls compared");
}

#[test]
fn a_scratch_shared_by_unrelated_3d_calls_changes_no_result() {
    let n = interleaved_calls_repeat_bit_for_bit::<Bearing3d>(true);
    assert!(n >= 40, "only {n} successful calls compared");
}

// ------------------------------------------------------------------ elements --

/// A factory of one element kind, and the host input of a target.
struct Kind {
    name: &'static str,
    /// Where the springs' memory starts in the element record, and how many stored
    /// input entries follow it.
    memory: (usize, usize),
    make: fn(&BearingParams) -> Box<dyn BearingElement>,
    input: fn(&[f64; 3]) -> Vec<f64>,
}

fn kinds() -> [Kind; 3] {
    [
        Kind {
            name: "basic 2-D",
            memory: (Bearing2d::FIXED_LEN, 0),
            make: |p| Box::new(BasicElement2d::new(Arc::new(p.clone())).expect("element")),
            input: |t| vec![t[0], t[2]],
        },
        Kind {
            name: "basic 3-D",
            memory: (Bearing3d::FIXED_LEN, 0),
            make: |p| Box::new(BasicElement3d::new(Arc::new(p.clone())).expect("element")),
            input: |t| t.to_vec(),
        },
        Kind {
            name: "two-node 3-D",
            memory: (Bearing3d::FIXED_LEN, 12),
            make: |p| {
                let h = p.derived().height;
                let cfg = Element3dConfig::default();
                let e = Element3d::new(Arc::new(p.clone()), [0.0; 3], [h, 0.0, 0.0], cfg);
                Box::new(e.expect("element"))
            },
            // Node J moves laterally (global Y, Z) and along the axis (global X).
            input: |t| {
                let mut u = vec![0.0; 12];
                (u[6], u[7], u[8]) = (-t[2], t[0], t[1]);
                u
            },
        },
    ]
}

/// What a trial gives: its report's status and the bits of force, tangent and record.
fn trial(e: &mut dyn BearingElement, input: &[f64]) -> Option<Vec<u64>> {
    e.set_trial(input).ok()?;
    let mut out = bits(e.resisting_force());
    out.extend(bits(e.tangent()));
    out.extend(bits(&e.trial_record()));
    Some(out)
}

/// An element walk's committed records, each with the trial inputs to take from it.
fn element_calls(k: &Kind, p: &BearingParams) -> Vec<(Vec<f64>, Vec<f64>)> {
    let h = p.derived().height;
    let mut e = (k.make)(p);
    let mut out = Vec::new();
    let ts = targets(h, 30, 5);
    for (t, next) in ts.iter().zip(ts.iter().skip(1)) {
        if e.set_trial(&(k.input)(t)).is_ok() && e.commit().is_ok() {
            out.push((e.committed_record(), (k.input)(next)));
        } else {
            e.revert_to_last_commit();
        }
    }
    out
}

/// Each `(record, input)`: a fresh element imports the record and takes the trial (the
/// reference); then one long-lived element does the same for every pair in a shuffled
/// order, with trials, commits, failed trials, reverts and imports of other records in
/// between. The same bits, and an element that only imports gives them too.
fn imports_and_trials_repeat_bit_for_bit(k: &Kind) {
    let p = &bearings()[0];
    let calls = element_calls(k, p);
    assert!(
        calls.len() >= 15,
        "{}: only {} committed steps",
        k.name,
        calls.len()
    );
    let reference: Vec<_> = calls
        .iter()
        .map(|(rec, input)| {
            let mut e = (k.make)(p);
            e.restart(rec).expect("import of a committed record");
            trial(e.as_mut(), input)
        })
        .collect();
    let mut e = (k.make)(p);
    let mut r = SplitMix64::new(3);
    for _ in 0..3 {
        for _ in 0..calls.len() {
            let i = r.below(calls.len() as u64) as usize;
            let (other, next) = &calls[r.below(calls.len() as u64) as usize];
            e.restart(other).expect("import");
            let _ = trial(e.as_mut(), next);
            if r.below(2) == 0 {
                let _ = e.commit();
            }
            let bad: Vec<f64> = next.iter().map(|_| f64::NAN).collect();
            assert!(e.set_trial(&bad).is_err());
            e.revert_to_last_commit();
            let (rec, input) = &calls[i];
            for c in corrupted(rec, k.memory.0, rec.len() - k.memory.1) {
                if e.restart(&c).is_ok() {
                    let _ = trial(e.as_mut(), input);
                }
            }
            e.restart(rec).expect("import");
            assert_eq!(
                trial(e.as_mut(), input),
                reference[i],
                "{}: pair {i}",
                k.name
            );
        }
    }
    let successes = reference.iter().filter(|x| x.is_some()).count();
    assert!(
        successes * 2 >= calls.len(),
        "{}: {successes} successes",
        k.name
    );
}

#[test]
fn an_imported_basic_2d_element_gives_a_fresh_elements_trials_bit_for_bit() {
    imports_and_trials_repeat_bit_for_bit(&kinds()[0]);
}

#[test]
fn an_imported_basic_3d_element_gives_a_fresh_elements_trials_bit_for_bit() {
    imports_and_trials_repeat_bit_for_bit(&kinds()[1]);
}

#[test]
fn an_imported_two_node_3d_element_gives_a_fresh_elements_trials_bit_for_bit() {
    imports_and_trials_repeat_bit_for_bit(&kinds()[2]);
}
