//! Lead-core heating (`docs/theory.md` §13): the energy balance of the heated core, the
//! adiabatic step without time, conduction and cooling, the strength loss, and the
//! consistent tangent with the temperature in it (finite differences on random states).

use std::sync::Arc;

use lead_rubber::params::HeatingSpec;
use lead_rubber::tangent_check::{check_random_states_2d, check_random_states_3d};
use lead_rubber::{
    BearingParams, Input2d, Input3d, State2d, State3d, TangentKind, initial_step, integrate,
};

/// The thesis LRB with heating on (conduction as given).
fn heated(conduction: bool) -> BearingParams {
    BearingParams::preset("thesis-lrb")
        .unwrap()
        .with_spec(|s| {
            s.lead.as_mut().unwrap().heating = Some(HeatingSpec {
                conduction,
                ..HeatingSpec::default()
            })
        })
        .unwrap()
}

/// `ρ_L c_L V_L` of the thesis LRB's core from the SI constants, in kN·mm/°C (= J/°C):
/// core diameter 30 mm, height H = 117 mm.
fn heat_capacity_kn_mm() -> f64 {
    let h = HeatingSpec::default();
    let (a, height) = (0.015, 0.117);
    h.lead_density * h.lead_specific_heat * std::f64::consts::PI * a * a * height
}

/// Heat put into the core and the area of the lead's force–displacement loops: `cycles`
/// closed orbits at `n` steps each through `path(θ)` (conduction off, `w` = 0.3 mm). The
/// heat is `ρ_L c_L V_L·ΔT` read from the state; the area is the work of the lead force
/// `∫F_L·du` by the trapezoid rule over the steps, minus the energy its springs store at
/// the end, `½αk|u|² + ½(1−α)k|z|²` (`u` and `z` back near the origin, so it is small).
fn heat_and_loop_area<const D: usize>(
    n: usize,
    cycles: usize,
    path: impl Fn(f64) -> [f64; D],
    mut step: impl FnMut([f64; D]) -> ([f64; D], [f64; D], f64),
) -> (f64, f64) {
    let p = heated(false);
    let lead = *p.lead().unwrap();
    let (k, a) = (lead.stiffness, lead.alpha);
    let (mut u0, mut f0, mut work) = ([0.0; D], [0.0; D], 0.0);
    let (mut z, mut rise) = ([0.0; D], 0.0);
    for i in 1..=n * cycles {
        let u = path(std::f64::consts::TAU * i as f64 / n as f64);
        let f1;
        (f1, z, rise) = step(u);
        work += (0..D)
            .map(|c| 0.5 * (f0[c] + f1[c]) * (u[c] - u0[c]))
            .sum::<f64>();
        (u0, f0) = (u, f1);
    }
    let stored: f64 = (0..D)
        .map(|c| 0.5 * a * k * u0[c] * u0[c] + 0.5 * (1.0 - a) * k * z[c] * z[c])
        .sum();
    (heat_capacity_kn_mm() * rise, work - stored)
}

/// 2-D: the lead force, `z` and the temperature rise after each step along `path`.
fn loops_2d(n: usize, cycles: usize, path: impl Fn(f64) -> [f64; 1]) -> (f64, f64) {
    let p = heated(false);
    let mut s: State2d = initial_step(&p).unwrap().state;
    heat_and_loop_area(n, cycles, path, |[u]| {
        s = integrate(&p, &s, &Input2d::new(u, 0.3), TangentKind::None)
            .unwrap()
            .state;
        ([s.lead_force()], [s.z()], s.lead_temperature_rise())
    })
}

/// 3-D: as [`loops_2d`] for the biaxial core.
fn loops_3d(n: usize, cycles: usize, path: impl Fn(f64) -> [f64; 2]) -> (f64, f64) {
    let p = heated(false);
    let mut s: State3d = initial_step(&p).unwrap().state;
    heat_and_loop_area(n, cycles, path, |u| {
        s = integrate(&p, &s, &Input3d::new(u, 0.3), TangentKind::None)
            .unwrap()
            .state;
        let get = |name| s.get(name).unwrap();
        (
            [get("F_L_y"), get("F_L_z")],
            [get("z_y"), get("z_z")],
            s.lead_temperature_rise(),
        )
    })
}

/// The heat put into the core by a run at coarse steps equals the area of the lead's
/// loops integrated independently, by the trapezoid rule over the outputs of a run at 32
/// times finer steps (`docs/theory.md` §13.2), to the accuracy of the steps: the lead
/// core's step is backward Euler, first order, so the heat's error halves with the step,
/// and its `z` lags the exact one by at most about a step, which moves each branch of a
/// loop of half-width `A` (height `2F`) by at most `Δu`: a relative error of at most
/// `Δu/A`.
fn assert_heat_is_the_loop_area(label: &str, loops: impl Fn(usize) -> (f64, f64), a: f64) {
    let du = a * std::f64::consts::TAU / 128.0;
    let (_, area) = loops(32 * 128);
    let err = |n: usize| (loops(n).0 - area).abs() / area;
    let (e1, e2) = (err(128), err(256));
    let bound = du / a;
    println!(
        "{label}: loop area {area:.4} kN mm ({:.2} C), heat error at 128 steps per cycle {e1:.3e}, at 256 {e2:.3e} (bound {bound:.3e})",
        area / heat_capacity_kn_mm()
    );
    assert!(area / heat_capacity_kn_mm() > 20.0, "{label}: {area}");
    assert!(
        e1 <= bound,
        "{label}: relative error {e1:e} above {bound:e}"
    );
    assert!(
        (1.6..=2.5).contains(&(e1 / e2)),
        "{label}: not first order: {e1:e} then {e2:e}"
    );
}

/// 2-D: four cycles at ±60 mm.
#[test]
fn heat_of_the_2d_core_is_the_area_of_its_loops_integrated_at_finer_steps() {
    let amplitude = 60.0;
    let loops = |n| loops_2d(n, 4, |t: f64| [amplitude * t.sin()]);
    assert_heat_is_the_loop_area("2-D", loops, amplitude);
}

/// 3-D: four circular orbits of radius 40 mm through the origin (the biaxial dissipation).
#[test]
fn heat_of_the_3d_core_is_the_area_of_its_loops_integrated_at_finer_steps() {
    let r = 40.0;
    let loops = |n| loops_3d(n, 4, |t: f64| [r * t.sin(), r * (1.0 - t.cos())]);
    assert_heat_is_the_loop_area("3-D", loops, r);
}

/// Cycles at ±40 mm with `dt` per step: returns the committed states after each step.
fn cycles(p: &BearingParams, n: usize, dt: f64) -> Vec<State2d> {
    let mut s: State2d = initial_step(p).unwrap().state;
    let mut out = Vec::new();
    for i in 1..=n * 80 {
        let u = 40.0 * (std::f64::consts::TAU * i as f64 / 80.0).sin();
        s = integrate(p, &s, &Input2d::new(u, 0.3).with_dt(dt), TangentKind::None)
            .unwrap()
            .state;
        out.push(s.clone());
    }
    out
}

/// A step without time (`dt = 0`) is adiabatic: with conduction on it heats exactly as
/// a core without conduction; with time the core heats less, and it cools at rest.
#[test]
fn a_step_without_time_is_adiabatic_and_conduction_cools_the_core() {
    let (on, off) = (heated(true), heated(false));
    let a = cycles(&on, 3, 0.0);
    let b = cycles(&off, 3, 0.0);
    assert_eq!(a.last().unwrap().as_flat(), b.last().unwrap().as_flat());
    let c = cycles(&on, 3, 0.05);
    let (adiabatic, conducted) = (
        a.last().unwrap().lead_temperature_rise(),
        c.last().unwrap().lead_temperature_rise(),
    );
    println!("3 cycles: adiabatic {adiabatic:.3} C, with conduction {conducted:.3} C");
    assert!(conducted < adiabatic && conducted > 0.0);
    assert!((c.last().unwrap().heating_time() - 3.0 * 80.0 * 0.05).abs() < 1e-9);
    // At rest for 60 s: the core cools, monotonically.
    let mut s = c.last().unwrap().clone();
    let u = s.u();
    let mut last = s.lead_temperature_rise();
    for _ in 0..60 {
        s = integrate(
            &on,
            &s,
            &Input2d::new(u, 0.3).with_dt(1.0),
            TangentKind::None,
        )
        .unwrap()
        .state;
        assert!(s.lead_temperature_rise() < last);
        last = s.lead_temperature_rise();
    }
    assert!(last < 0.8 * conducted, "{last} vs {conducted}");
}

/// The strength falls with the temperature: the peak force of each cycle is below the
/// last one, and the unheated core's peaks stay put after the first cycle.
#[test]
fn the_peak_force_falls_cycle_after_cycle_as_the_core_heats() {
    let peaks = |p: &BearingParams| -> Vec<f64> {
        cycles(p, 5, 0.0)
            .chunks(80)
            .map(|c| c.iter().map(|s| s.shear_force()).fold(f64::MIN, f64::max))
            .collect()
    };
    let hot = peaks(&heated(false));
    let cold = peaks(&BearingParams::preset("thesis-lrb").unwrap());
    println!("peaks heated {hot:?}\npeaks cold {cold:?}");
    for w in hot.windows(2) {
        assert!(w[1] < w[0], "{hot:?}");
    }
    for w in cold[1..].windows(2) {
        assert!((w[1] - w[0]).abs() < 1e-3 * w[0], "{cold:?}");
    }
}

/// Checks the consistent tangent of `p` against central differences on 2000+ random
/// states per geometry (the requirement 1e-6; measured worst values in the callers), no
/// sample failing to solve.
fn assert_tangent_matches_fd(p: &Arc<BearingParams>, label: &str, seed: u64) {
    let r2 = check_random_states_2d(p, 2400, seed).unwrap();
    let r3 = check_random_states_3d(p, 2900, seed).unwrap();
    for (dim, dropped) in [("2-D", r2.dropped), ("3-D", r3.dropped)] {
        assert_eq!(dropped.failures(), 0, "{dim} {label}: {dropped:?}");
    }
    let summary = [
        ("2-D", r2.checked, r2.skipped_near_kink, r2.worst),
        ("3-D", r3.checked, r3.skipped_near_kink, r3.worst),
    ];
    for (dim, checked, skipped, worst) in summary {
        println!("{dim} {label}: checked {checked}, skipped {skipped}, worst {worst:.3e}");
        assert!(
            checked >= 2000 && worst < 1e-6,
            "{dim} {label}: {checked}, {worst}"
        );
    }
}

/// The consistent tangent with the temperature in it, against central differences on
/// 2000+ random states per geometry (steps of 0.02 s: conduction on). Measured worst:
/// 3.3e-8 (2-D), 4.8e-8 (3-D).
#[test]
fn the_tangent_of_a_heated_core_matches_finite_differences() {
    assert_tangent_matches_fd(&Arc::new(heated(true)), "heated", 5);
}

/// The thesis LRB heated and with the axial-load-dependent strength, `P0` = 60 kN.
fn heated_axial() -> BearingParams {
    heated(true)
        .with_spec(|s| {
            s.lead.as_mut().unwrap().axial_load = Some(lead_rubber::params::AxialLoadSpec {
                reference_load: 60.0,
                floor: 0.01,
            })
        })
        .unwrap()
}

/// With the axial-load-dependent strength on, the lead rows depend on `ε0` and the tilt
/// (through `P`): the tangent, from the coupled Jacobian, against central differences on
/// 2000+ random states per geometry, heated. Measured worst: 1.0e-7 (2-D), 6.2e-8 (3-D).
#[test]
fn the_tangent_with_an_axial_load_dependent_heated_core_matches_finite_differences() {
    assert_tangent_matches_fd(&Arc::new(heated_axial()), "heated, P-dependent", 9);
}

/// The lead's strength follows `1 − exp(−P/P0)`: yielded at a held axial load `P`, the
/// Bouc–Wen variable saturates at `uy·π(P)` (`β + γ = 1`), and in tension at the floor.
#[test]
fn the_axial_load_dependent_core_saturates_at_its_strength_for_the_axial_load() {
    use lead_rubber::BasicElement2d;
    use lead_rubber::drivers::{AxialControl, trial_at_axial_load};
    let p = Arc::new(
        BearingParams::preset("thesis-lrb")
            .unwrap()
            .with_spec(|s| {
                s.lead.as_mut().unwrap().axial_load = Some(lead_rubber::params::AxialLoadSpec {
                    reference_load: 60.0,
                    floor: 0.01,
                })
            })
            .unwrap(),
    );
    let uy = p.lead().unwrap().yield_displacement;
    let saturated = |load: f64| {
        let mut el = BasicElement2d::new(p.clone()).unwrap();
        for i in 0..=150 {
            trial_at_axial_load(&mut el, i as f64, load, &AxialControl::default()).unwrap();
            el.commit().unwrap();
        }
        el.committed().z() / uy
    };
    for load in [20.0, 60.0, 200.0, -10.0] {
        let expect = (1.0 - (-load / 60.0f64).exp()).max(0.01);
        let got = saturated(load);
        println!(
            "P = {load}: z/uy {got:.6}, 1 - exp(-P/P0) floored {expect:.6}, rel {:.1e}",
            got / expect - 1.0
        );
        // Measured: within 2e-6 (the saturation is approached exponentially).
        assert!(
            (got / expect - 1.0).abs() < 1e-5,
            "P = {load}: {got} vs {expect}"
        );
    }
}

/// The thermal constants are SI and the library converts them (`docs/theory.md` §13): the
/// heated core of a kN-mm-s set converted into N-m-s, kip-in-s and the explicit N-mm-s
/// heats to the same temperature, step for step, and gives the converted shear force.
/// Measured worst relative differences 1.3e-15 (temperature) and 5.8e-16 (shear); the
/// requirement is 1e-12.
#[test]
fn a_heated_core_heats_the_same_in_every_unit_system() {
    use lead_rubber::params::{Dimension, UNIT_SYSTEMS, UnitSystem};
    let reference = heated(true);
    let run = |p: &BearingParams, l: f64| -> Vec<(f64, f64)> {
        let mut s: State2d = initial_step(p).unwrap().state;
        (1..=240)
            .map(|i| {
                let u = 40.0 * l * (std::f64::consts::TAU * i as f64 / 80.0).sin();
                let input = Input2d::new(u, 0.3 * l).with_dt(0.05);
                let step = integrate(p, &s, &input, TangentKind::None).unwrap();
                s = step.state;
                (s.lead_temperature_rise(), step.forces.shear)
            })
            .collect()
    };
    let base = run(&reference, 1.0);
    assert!(
        base.last().unwrap().0 > 1.0,
        "the core heats: {:?}",
        base.last()
    );
    let explicit = UnitSystem::parse("N-mm-s").unwrap();
    for to in UNIT_SYSTEMS[1..].iter().chain([&explicit]) {
        let spec = reference.spec().to_units(to).unwrap();
        let p = BearingParams::new(spec).unwrap();
        let l = UNIT_SYSTEMS[0].factor_to(to, Dimension::LENGTH);
        let f = UNIT_SYSTEMS[0].factor_to(to, Dimension::new(1, 0));
        let fmax = base.iter().map(|b| b.1.abs()).fold(0.0, f64::max);
        let (mut dt_worst, mut f_worst) = (0.0_f64, 0.0_f64);
        for (a, b) in base.iter().zip(run(&p, l)) {
            dt_worst = dt_worst.max((a.0 - b.0).abs() / a.0.abs().max(1e-3));
            f_worst = f_worst.max((a.1 * f - b.1).abs() / (fmax * f));
        }
        println!(
            "{}: temperature {dt_worst:.1e}, shear {f_worst:.1e}",
            to.label()
        );
        assert!(dt_worst < 1e-12 && f_worst < 1e-12, "{}", to.label());
    }
}

/// The Kalpakidis et al. (2010) bearing of `docs/validation.md` §7 (508 mm, 139.7 mm
/// core, SI thermal constants, elastic–plastic lead `α = 0`): the same finite-difference
/// check, heated, and heated with the axial-load-dependent strength (`P0` = 360 kN, a
/// quarter of its test load). Its springs take the presets' memoryless tension law, so the
/// 3-D section stays in closed form (the law with memory is checked in
/// `tests/tangent.rs`; here it would make the check 40 times slower, not different).
/// Measured worst: 1.2e-8 / 1.5e-8 heated, 2.3e-8 / 3.3e-8 P-dependent (2-D / 3-D).
#[test]
fn the_tangent_of_the_kalpakidis_bearing_matches_finite_differences() {
    let text = include_str!("../../../docs/examples/kalpakidis-2010-lrb.toml");
    let p = BearingParams::from_toml_str(text)
        .unwrap()
        .with_spec(|s| {
            s.rubber.tension_envelope = lead_rubber::params::TensionEnvelope::Plateau;
            s.rubber.tension_damage = 0.0;
        })
        .unwrap();
    assert!(p.spec().lead.as_ref().unwrap().heating.is_some());
    assert_tangent_matches_fd(&Arc::new(p.clone()), "Kalpakidis, heated", 11);
    let axial = p
        .with_spec(|s| {
            s.lead.as_mut().unwrap().axial_load = Some(lead_rubber::params::AxialLoadSpec {
                reference_load: 360.0,
                floor: 0.01,
            })
        })
        .unwrap();
    assert_tangent_matches_fd(&Arc::new(axial), "Kalpakidis, heated, P-dependent", 13);
}
