use lead_rubber::equations::bearing3d::{Drive, History, Linearization, Unknowns, linearize_into};
use lead_rubber::physics::section::SpringHistory;
use lead_rubber::tangent_check::check_random_states_3d;
use lead_rubber::{BearingParams, Input3d, NewtonOptions, TangentKind, integrate_with};
use nalgebra::Vector2;
use std::sync::Arc;
fn main() {
    let p = BearingParams::preset("thesis-lrb")
        .unwrap()
        .with_spec(|s| {
            s.rubber.tension_envelope = lead_rubber::params::TensionEnvelope::Kumar;
            s.rubber.tension_damage = 0.5;
        })
        .unwrap();
    let p = Arc::new(p);
    let r = check_random_states_3d(&p, 2400, 5).unwrap();
    let (s, i, _c) = r.worst_case.unwrap();
    println!(
        "state u {:?} w {} eps0 {} peak {}",
        s.u(),
        s.w(),
        s.eps0(),
        s.peak()
    );
    let h = 1e-3 * p.length_scale();
    let mut target = i;
    for (k, sign) in [
        (0usize, 1.0),
        (0, -1.0),
        (1, 1.0),
        (1, -1.0),
        (2, 1.0),
        (2, -1.0),
    ] {
        let mut t = i;
        if k < 2 {
            t.u[k] += sign * h
        } else {
            t.w += sign * h
        }
        let r = lead_rubber::integrate(&p, &s, &t, TangentKind::Consistent);
        println!(
            "stencil {k} {sign}: {:?}",
            r.as_ref()
                .map(|s| s.report.iterations)
                .map_err(|e| e.to_string())
        );
        if r.is_err() {
            target = t;
        }
    }
    println!("trial {:?} (check input {:?})", target, i);
    // Walk from the committed state to the target in small committed steps.
    let mut st = s.clone();
    let n = 400;
    let (u0, w0) = (s.u(), s.w());
    for k in 1..=n {
        let t = k as f64 / n as f64;
        let inp = Input3d {
            u: [
                u0[0] + t * (target.u[0] - u0[0]),
                u0[1] + t * (target.u[1] - u0[1]),
            ],
            w: w0 + t * (target.w - w0),
        };
        match lead_rubber::integrate(&p, &st, &inp, TangentKind::Consistent) {
            Ok(step) => {
                if k % 40 == 0 || k > 380 {
                    println!(
                        "k {k} ok it {} P {:.3} phi {:?} eps0 {:.5} regime {:?}",
                        step.report.iterations,
                        step.forces.axial,
                        step.state.rotation(),
                        step.state.eps0(),
                        step.report.regime
                    );
                }
                st = step.state;
            }
            Err(e) => {
                println!(
                    "k {k} failed: {e}; last P? phi {:?} eps0 {}",
                    st.rotation(),
                    st.eps0()
                );
                break;
            }
        }
    }
    let opts = NewtonOptions {
        max_substeps: 1,
        max_iterations: 60,
        ..NewtonOptions::default()
    };
    let res = integrate_with(&p, &s, &target, TangentKind::Consistent, &opts);
    println!("{:?}", res.as_ref().map(|s| s.report));
    // FD check of the Jacobian at the committed unknowns and at the trial drive
    let hist = History {
        u0: Vector2::from(s.u()),
        z0: Vector2::from(s.z()),
        springs: SpringHistory::new(s.history(), s.peak()),
    };
    let x = Unknowns::from_column_slice(s.unknowns());
    let d = Drive::new(target.u[0], target.u[1], target.w);
    let lin = |x: &Unknowns| {
        let mut o = Linearization::default();
        linearize_into(&p, x, &d, &hist, &mut o).unwrap();
        o
    };
    let c = lin(&x);
    println!("residual at committed x: {:?}", c.residual.as_slice());
    for col in 0..12 {
        let h = 1e-7 * x[col].abs().max(if col == 7 { 1e-3 } else { 1.0 });
        let (mut xp, mut xm) = (x, x);
        xp[col] += h;
        xm[col] -= h;
        let (a, b) = (lin(&xp), lin(&xm));
        let fd = (a.residual - b.residual) / (2.0 * h);
        let an = c.jacobian.column(col);
        let err = (fd - an).abs().max();
        println!(
            "col {col}: max |fd-an| {err:.3e}  (max |an| {:.3e}) kinks {:?} {:?} {:?}",
            an.abs().max(),
            c.extra.section.regime,
            a.extra.section.regime,
            b.extra.section.regime
        );
    }
}
