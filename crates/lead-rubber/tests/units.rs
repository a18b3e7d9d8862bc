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

/// The thesis LRB with springs with memory; with `large`, also the large-strain rubber law
/// (`docs/theory.md` §3.1: its coefficients are ratios, so no field converts).
fn params(units: &UnitSystem, large: bool) -> BearingParams {
    let mut s = thesis_lrb_spec();
    s.rubber.tension_envelope = TensionEnvelope::Kumar;
    s.rubber.tension_damage = 0.5;
    if large {
        s.rubber.large_strain = Some(Default::default());
    }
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

fn run2d(units: &UnitSystem, large: bool) -> Vec<Step2d> {
    let p = params(units, large);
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

fn run3d(units: &UnitSystem, large: bool) -> Vec<Step3d> {
    let p = params(units, large);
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
    for large in [false, true] {
        converted_2d(large);
    }
}

fn converted_2d(large: bool) {
    let reference = run2d(&UNIT_SYSTEMS[0], large);
    let cavitated = reference.iter().filter(|s| s.forces.axial < -50.0).count();
    assert!(
        cavitated > 10,
        "the path pulls past cavitation ({cavitated} steps)"
    );
    for to in &UNIT_SYSTEMS[1..] {
        let mut pairs = Pairs::default();
        for (a, b) in reference.iter().zip(&run2d(to, large)) {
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
    for large in [false, true] {
        converted_3d(large);
    }
}

fn converted_3d(large: bool) {
    let reference = run3d(&UNIT_SYSTEMS[0], large);
    for to in &UNIT_SYSTEMS[1..] {
        let mut pairs = Pairs::default();
        for (a, b) in reference.iter().zip(&run3d(to, large)) {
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

/// A slender heated bearing rolled over (tilt 1.35 rad, springs stretched to 37 %)
/// whose fourth step unloads from `u` = 0.36 m to 0.158 m: the fibres that set their
/// memory in the step before sit exactly at it at the committed point, where the
/// unloading line's slope is taken in every unit system (`docs/theory.md` §5). It once
/// converged in kN-mm-s only, the branch picked by the rounding of the fibre strains.
const HEATED_SLENDER: &str = r#"
name = "heated slender"
units = "N-m-s"

[geometry]
outer_diameter = 0.09889340768273433
inner_diameter = 0.038133799164434538
rubber_layer_thickness = 0.0055784451137836696
rubber_layers = 46
shim_thickness = 0.0045906848149266924

[rubber]
shear_modulus = 1207202.5440074059
shape_factor = 3.6241964453433257
shear_softening = 0.32075232485977945
tension_post_yield_ratio = 0.0
tension_envelope = "plateau"
tension_damage = 0.5

[section]
springs = 26

[lead]
stiffness = 15272942.96708988
alpha = 0.0091798963757255599
yield_displacement = 0.015187859834680633
exponent = 2.5145599540992638
beta = 0.15170862896828602
gamma = 0.76655636518655701

[lead.heating]
strength_decay = 0.012034237888996758
steel_conductivity = 29.463792576799374
steel_diffusivity = 2.7523220317569697e-05
cutoff_temperature = 209.83533019367135
molten_strength = 0.006819759926821491

[limits]
displacement_capacity = 1.0102529611473936
"#;

/// The walk of [`HEATED_SLENDER`] in `units`: `(u, w)` in m, `dt` = 0.033 s.
fn heated_walk(units: &UnitSystem) -> Vec<Result<Step2d, lead_rubber::StepError>> {
    const WALK: [(f64, f64); 4] = [
        (0.0, 0.000762194538566711),
        (0.2902629092808588, 0.00011464529547914779),
        (0.36086063565645077, 0.0003140547087262924),
        (0.1583662272802175, 0.00010964719115774911),
    ];
    let spec = BearingParams::from_toml_str(HEATED_SLENDER).unwrap();
    let p = BearingParams::new(spec.spec().to_units(units).unwrap()).unwrap();
    let l = UNIT_SYSTEMS[1].factor_to(units, Dimension::LENGTH);
    let mut state = initial_step::<Bearing2d>(&p).unwrap().state;
    let mut out = Vec::new();
    for (u, w) in WALK {
        let input = Input2d::new(u * l, w * l).with_dt(0.03342422570016669);
        let step = integrate(&p, &state, &input, TangentKind::Consistent);
        if let Ok(s) = &step {
            state = s.state.clone();
        }
        out.push(step);
    }
    out
}

/// The same status at every step in every unit system, and where a step succeeds the
/// same forces to 1e-9 relative (the reproducer's N-m-s walk once failed where kN-mm-s
/// converged: a fibre exactly at its memory took a branch by round-off).
#[test]
fn a_rolled_over_heated_bearing_gives_the_same_status_and_forces_in_every_unit_system() {
    let reference = heated_walk(&UNIT_SYSTEMS[1]);
    let converged = reference.iter().filter(|s| s.is_ok()).count();
    assert!(
        converged >= 3,
        "only {converged} of 4 steps converge in N-m-s"
    );
    for to in [&UNIT_SYSTEMS[0], &UNIT_SYSTEMS[2]] {
        let walk = heated_walk(to);
        let factor = |d| UNIT_SYSTEMS[1].factor_to(to, d);
        let (force, moment) = (factor(Dimension::new(1, 0)), factor(Dimension::new(1, 1)));
        for (k, (a, b)) in reference.iter().zip(&walk).enumerate() {
            let (a, b) = match (a, b) {
                (Ok(a), Ok(b)) => (a, b),
                (Err(x), Err(y)) => {
                    let same = std::mem::discriminant(x) == std::mem::discriminant(y);
                    assert!(same, "{} step {k}: {x} vs {y}", to.label());
                    continue;
                }
                _ => panic!(
                    "{} step {k}: {:?} vs {:?}",
                    to.label(),
                    a.as_ref().err(),
                    b.as_ref().err()
                ),
            };
            let (fa, fb) = (&a.forces, &b.forces);
            let fs = fa.shear.abs().max(fa.axial.abs());
            let forces = [(fa.shear, fb.shear, fs), (fa.axial, fb.axial, fs)];
            let moments = [(fa.moment, fb.moment, fa.moment.abs())];
            let err = worst(&forces, force).max(worst(&moments, moment));
            println!("{} step {k}: {err:.1e}", to.label());
            assert!(
                err < 1e-9,
                "{} step {k}: relative difference {err:e}",
                to.label()
            );
        }
    }
}
