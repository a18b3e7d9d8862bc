//! A parameter set converted into another unit system (`BearingSpec::to_units`) is the
//! same bearing: driven with the converted deformations it gives the converted forces and
//! tangent at every step of a path through compression, cyclic shear with lead yielding,
//! and tension past cavitation with damage (Kumar's default `kc`, 10 per metre, is
//! converted with the declared units), in 2-D and in 3-D.

use lead_rubber::params::{Dimension, TensionEnvelope, UNIT_SYSTEMS, UnitSystem, thesis_lrb_spec};
use lead_rubber::{
    Bearing2d, Bearing3d, BearingParams, Input2d, Input3d, Step2d, Step3d, TangentKind,
    initial_step, integrate,
};

/// The measured worst relative difference is 4e-13 (the local Newton's round-off paths
/// differ between unit systems); the requirement is 1e-10.
const TOL: f64 = 1e-10;

fn params(units: &UnitSystem) -> BearingParams {
    let mut s = thesis_lrb_spec();
    s.rubber.tension_envelope = TensionEnvelope::Kumar;
    s.rubber.tension_damage = 0.5;
    BearingParams::new(s.to_units(units).unwrap()).unwrap()
}

/// `(u, w)` in mm: compression to w = 1 mm, a shear cycle to +-60 mm, then tension to
/// w = -1.5 mm (5 cavitation strains) at u = 30 mm, back to compression.
fn path() -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = (1..=10).map(|i| (0.0, 0.1 * i as f64)).collect();
    for i in 1..=60 {
        out.push((i as f64, 1.0));
    }
    for i in 1..=120 {
        out.push((60.0 - i as f64, 1.0));
    }
    for i in 1..=90 {
        out.push((-60.0 + i as f64, 1.0));
    }
    for i in 1..=50 {
        out.push((30.0, 1.0 - 0.05 * i as f64));
    }
    for i in 1..=50 {
        out.push((30.0, -1.5 + 0.05 * i as f64));
    }
    out
}

/// Largest `|a·f − b| / scale` over pairs.
fn worst(pairs: &[(f64, f64, f64)], f: f64) -> f64 {
    pairs
        .iter()
        .map(|&(a, b, scale)| (a * f - b).abs() / (scale * f.abs()))
        .fold(0.0, f64::max)
}

fn run2d(units: &UnitSystem) -> Vec<Step2d> {
    let p = params(units);
    let l = UNIT_SYSTEMS[0].factor_to(units, Dimension::LENGTH);
    let mut state = initial_step::<Bearing2d>(&p).unwrap().state;
    let mut out = Vec::new();
    for (u, w) in path() {
        let input = Input2d::new(u * l, w * l);
        let step = integrate(&p, &state, &input, TangentKind::Consistent).unwrap();
        state = step.state.clone();
        out.push(step);
    }
    out
}

fn run3d(units: &UnitSystem) -> Vec<Step3d> {
    let p = params(units);
    let l = UNIT_SYSTEMS[0].factor_to(units, Dimension::LENGTH);
    let mut state = initial_step::<Bearing3d>(&p).unwrap().state;
    let mut out = Vec::new();
    for (u, w) in path() {
        // the shear along a diagonal, so both components and the grid's fibres work
        let input = Input3d::new([0.8 * u * l, 0.6 * u * l], w * l);
        let step = integrate(&p, &state, &input, TangentKind::Consistent).unwrap();
        state = step.state.clone();
        out.push(step);
    }
    out
}

fn factors(to: &UnitSystem) -> (f64, f64, f64) {
    let f = |d: Dimension| UNIT_SYSTEMS[0].factor_to(to, d);
    (
        f(Dimension::new(1, 0)),
        f(Dimension::new(1, 1)),
        f(Dimension::STIFFNESS),
    )
}

/// `(reference, converted, scale)` triples of one run, by kind: forces, moments, the
/// tangent's stiffness block and its moment rows.
#[derive(Default)]
struct Pairs {
    f: Vec<(f64, f64, f64)>,
    m: Vec<(f64, f64, f64)>,
    k: Vec<(f64, f64, f64)>,
    km: Vec<(f64, f64, f64)>,
}

impl Pairs {
    /// Every kind within `TOL` of the reference converted into `to`.
    fn assert_converted(&self, to: &UnitSystem) {
        let (force, moment, stiffness) = factors(to);
        let errs = [
            worst(&self.f, force),
            worst(&self.m, moment),
            worst(&self.k, stiffness),
            worst(&self.km, force),
        ];
        println!(
            "{}: forces {:.1e}, moment {:.1e}, tangent {:.1e}, moment row {:.1e}",
            to.label(),
            errs[0],
            errs[1],
            errs[2],
            errs[3]
        );
        assert!(errs.iter().all(|&e| e < TOL), "{}: {errs:?}", to.label());
    }
}

#[test]
fn a_converted_2d_bearing_gives_the_converted_forces_and_tangent() {
    let reference = run2d(&UNIT_SYSTEMS[0]);
    let cavitated = reference.iter().filter(|s| s.forces.axial < -50.0).count();
    assert!(
        cavitated > 10,
        "the path pulls past cavitation ({cavitated} steps)"
    );
    for to in &UNIT_SYSTEMS[1..] {
        let mut pairs = Pairs::default();
        for (a, b) in reference.iter().zip(&run2d(to)) {
            let (fa, fb) = (&a.forces, &b.forces);
            let fs = fa.shear.abs().max(fa.axial.abs());
            pairs.f.push((fa.shear, fb.shear, fs));
            pairs.f.push((fa.axial, fb.axial, fs));
            pairs
                .m
                .push((fa.moment, fb.moment, fa.moment.abs().max(1.0)));
            let (ta, tb) = (a.tangent.unwrap(), b.tangent.unwrap());
            for i in 0..4 {
                pairs.k.push((ta.k[i], tb.k[i], ta.k.abs().max()));
            }
            for i in 0..2 {
                pairs
                    .km
                    .push((ta.moment[i], tb.moment[i], ta.moment.abs().max()));
            }
        }
        pairs.assert_converted(to);
    }
}

#[test]
fn a_converted_3d_bearing_gives_the_converted_forces_and_tangent() {
    let reference = run3d(&UNIT_SYSTEMS[0]);
    for to in &UNIT_SYSTEMS[1..] {
        let mut pairs = Pairs::default();
        for (a, b) in reference.iter().zip(&run3d(to)) {
            let (fa, fb) = (&a.forces, &b.forces);
            let fs = fa.shear[0].abs().max(fa.shear[1].abs()).max(fa.axial.abs());
            let ms = fa.moment[0].abs().max(fa.moment[1].abs()).max(1.0);
            for i in 0..2 {
                pairs.f.push((fa.shear[i], fb.shear[i], fs));
                pairs.m.push((fa.moment[i], fb.moment[i], ms));
            }
            pairs.f.push((fa.axial, fb.axial, fs));
            let (ta, tb) = (a.tangent.unwrap(), b.tangent.unwrap());
            for i in 0..9 {
                pairs.k.push((ta.k[i], tb.k[i], ta.k.abs().max()));
            }
            for i in 0..6 {
                pairs
                    .km
                    .push((ta.moment[i], tb.moment[i], ta.moment.abs().max()));
            }
        }
        pairs.assert_converted(to);
    }
}
