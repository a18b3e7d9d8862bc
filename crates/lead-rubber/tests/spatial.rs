//! The spatial (bidirectional) bearing and the 3-D two-node element: reduction to the
//! planar model along any azimuth, rotation and mirror invariance, the biaxial lead core,
//! finite-difference tangents, and the element's kinematics.

use std::f64::consts::PI;
use std::sync::Arc;

use lead_rubber::element::{Vector6, Vector12};
use lead_rubber::tangent_check::check_random_states_3d;
use lead_rubber::{
    Bearing2d, Bearing3d, BearingElement, BearingParams, Element2d, Element2dConfig, Element3d,
    Element3dConfig, Input2d, Input3d, Response, State2d, State3d, TangentKind, initial_step,
    integrate,
};

fn virgin2(p: &BearingParams) -> State2d {
    initial_step::<Bearing2d>(p).unwrap().state
}

fn virgin3(p: &BearingParams) -> State3d {
    initial_step::<Bearing3d>(p).unwrap().state
}

fn response(el: &dyn BearingElement, r: Response) -> Vec<f64> {
    let mut out = Vec::new();
    el.response(r, &mut out).unwrap();
    out
}
use nalgebra::{Matrix2, Vector2};

fn preset(name: &str) -> Arc<BearingParams> {
    Arc::new(BearingParams::preset(name).unwrap())
}

/// A cyclic lateral history at fixed shortening (two amplitudes, past the critical point
/// at the larger one).
fn history() -> Vec<(f64, f64)> {
    (1..=400)
        .map(|i| {
            let t = i as f64 / 400.0;
            let amp = if t < 0.5 { 60.0 } else { 140.0 };
            (amp * (4.0 * PI * t).sin(), 25.0)
        })
        .collect()
}

/// The worst scaled difference between the planar bearing along `history` and the
/// spatial one along azimuth `psi`: forces, lead state, and the tangent's radial block
/// (the planar tangent) and cross terms (zero).
fn planar_difference_along(p: &BearingParams, history: &[(f64, f64)], psi: f64) -> f64 {
    let e = Vector2::new(f64::cos(psi), f64::sin(psi));
    let t = Vector2::new(-e[1], e[0]);
    let (mut s2, mut s3) = (virgin2(p), virgin3(p));
    let mut worst = 0.0f64;
    for &(u, w) in history {
        let a = integrate(p, &s2, &Input2d::new(u, w), TangentKind::Consistent).unwrap();
        let b = integrate(
            p,
            &s3,
            &Input3d::new([u * e[0], u * e[1]], w),
            TangentKind::Consistent,
        )
        .unwrap();
        let fs = p.force_scale();
        let f3 = Vector2::from(b.forces.shear);
        worst = worst.max((f3 - e * a.forces.shear).norm() / fs);
        worst = worst.max((b.forces.axial - a.forces.axial).abs() / fs);
        let z3 = Vector2::from(b.state.z());
        worst = worst.max((z3 - e * a.state.z()).norm() / p.length_scale());
        // Tangent: the radial block is the planar tangent, the cross terms vanish.
        let (k2, k3) = (a.tangent.unwrap().k, b.tangent.unwrap().k);
        let ks = Matrix2::new(k3[(0, 0)], k3[(0, 1)], k3[(1, 0)], k3[(1, 1)]);
        let kp = Vector2::new(k3[(2, 0)], k3[(2, 1)]);
        let kf = Vector2::new(k3[(0, 2)], k3[(1, 2)]);
        let scale = k2[(1, 1)].abs();
        let errs = [
            e.dot(&(ks * e)) - k2[(0, 0)],
            e.dot(&kf) - k2[(0, 1)],
            e.dot(&kp) - k2[(1, 0)],
            k3[(2, 2)] - k2[(1, 1)],
            t.dot(&(ks * e)),
            e.dot(&(ks * t)),
            t.dot(&kp),
            t.dot(&kf),
        ];
        for err in errs {
            worst = worst.max(err.abs() / scale);
        }
        assert_eq!(
            a.report.past_critical,
            b.report.past_critical || a.state.u() == 0.0
        );
        (s2, s3) = (a.state, b.state);
    }
    worst
}

const AZIMUTHS: [f64; 6] = [0.0, 0.4, PI / 4.0, 2.0, PI, -2.6];

#[test]
fn spatial_bearing_reduces_to_planar_along_any_azimuth() {
    for name in ["thesis-lrb", "thesis-elastomeric"] {
        let p = preset(name);
        for psi in AZIMUTHS {
            let worst = planar_difference_along(&p, &history(), psi);
            println!("{name} azimuth {psi:.3}: worst scaled difference {worst:.2e}");
            assert!(worst < 1e-11, "{name} azimuth {psi}: {worst}");
        }
    }
}

/// The large-strain rubber law (`docs/theory.md` §3.1) is a function of the resultant
/// strain: the full-scale bearing cycled to 200 % and 420 % under compression is the
/// planar one along every azimuth.
#[test]
fn spatial_bearing_with_the_large_strain_law_reduces_to_planar_along_any_azimuth() {
    let p =
        BearingParams::from_toml_str(include_str!("../../../docs/examples/full-scale-lrb.toml"))
            .unwrap()
            .with_spec(|s| s.rubber.large_strain = Some(Default::default()))
            .unwrap();
    let tr = p.derived().rubber_thickness;
    let history: Vec<(f64, f64)> = (1..=400)
        .map(|i| {
            let t = i as f64 / 400.0;
            let amp = if t < 0.5 { 2.0 * tr } else { 4.2 * tr };
            (amp * (4.0 * PI * t).sin(), 2.0)
        })
        .collect();
    for psi in AZIMUTHS {
        let worst = planar_difference_along(&p, &history, psi);
        println!("large-strain azimuth {psi:.3}: worst scaled difference {worst:.2e}");
        assert!(worst < 1e-11, "azimuth {psi}: {worst}");
    }
}

fn orbit() -> Vec<[f64; 2]> {
    (1..=300)
        .map(|i| {
            let t = i as f64 / 300.0;
            let r = 120.0 * t;
            [r * (2.0 * PI * t).sin(), 0.6 * r * (4.0 * PI * t).sin()]
        })
        .collect()
}

fn run(p: &BearingParams, path: &[[f64; 2]], w: f64) -> Vec<lead_rubber::Step3d> {
    let mut s = virgin3(p);
    path.iter()
        .map(|u| {
            let step = integrate(p, &s, &Input3d::new(*u, w), TangentKind::Consistent).unwrap();
            s = step.state.clone();
            step
        })
        .collect()
}

#[test]
fn rotated_and_mirrored_orbits_give_rotated_and_mirrored_responses() {
    let p = preset("thesis-lrb");
    let base = run(&p, &orbit(), 25.0);
    let alpha: f64 = 0.9;
    let (c, s) = (alpha.cos(), alpha.sin());
    let rotated: Vec<[f64; 2]> = orbit()
        .iter()
        .map(|u| [c * u[0] - s * u[1], s * u[0] + c * u[1]])
        .collect();
    let mirrored: Vec<[f64; 2]> = orbit().iter().map(|u| [u[0], -u[1]]).collect();
    let rot = run(&p, &rotated, 25.0);
    let mir = run(&p, &mirrored, 25.0);
    let fs = p.force_scale();
    for k in 0..base.len() {
        let f = base[k].forces.shear;
        let fr = [c * f[0] - s * f[1], s * f[0] + c * f[1]];
        let g = rot[k].forces.shear;
        assert!(
            ((g[0] - fr[0]).hypot(g[1] - fr[1])) < 1e-10 * fs,
            "rotation, step {k}"
        );
        assert!((rot[k].forces.axial - base[k].forces.axial).abs() < 1e-10 * fs);
        let m = mir[k].forces.shear;
        assert!(
            (m[0] - f[0]).abs() < 1e-10 * fs && (m[1] + f[1]).abs() < 1e-10 * fs,
            "mirror, step {k}"
        );
        assert!((mir[k].forces.axial - base[k].forces.axial).abs() < 1e-10 * fs);
    }
}

#[test]
fn circular_orbit_at_large_amplitude_yields_on_a_circle() {
    let p = preset("thesis-lrb");
    let lead = *p.lead().unwrap();
    let radius = 100.0;
    let mut path: Vec<[f64; 2]> = (1..=50).map(|i| [radius * i as f64 / 50.0, 0.0]).collect();
    for i in 1..=720 {
        let a = 2.0 * PI * i as f64 / 360.0;
        path.push([radius * a.cos(), radius * a.sin()]);
    }
    let steps = run(&p, &path, 20.0);
    // Second revolution: |z| on the saturation circle, |F| constant, F_L tangent-free.
    let last = &steps[steps.len() - 360..];
    let zs: Vec<f64> = last
        .iter()
        .map(|s| Vector2::from(s.state.z()).norm())
        .collect();
    let fs: Vec<f64> = last
        .iter()
        .map(|s| Vector2::from(s.forces.shear).norm())
        .collect();
    let (zmin, zmax) = zs
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let (fmin, fmax) = fs
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    println!(
        "circle: |z| in [{zmin:.4}, {zmax:.4}] (z_max {:.4}), |F| in [{fmin:.4}, {fmax:.4}]",
        lead.z_max()
    );
    assert!(zmax <= lead.z_max() * (1.0 + 1e-9) && zmin > 0.995 * lead.z_max());
    assert!(
        (fmax - fmin) < 1e-3 * fmax,
        "force magnitude varies on the circle"
    );
}

#[test]
fn square_orbit_shows_the_biaxial_coupling() {
    let p = preset("thesis-lrb");
    let lead = *p.lead().unwrap();
    let a = 50.0;
    // Along x to (a, 0), then along y to (a, a): the coupled core turns its z toward y.
    let mut path: Vec<[f64; 2]> = (1..=50).map(|i| [a * i as f64 / 50.0, 0.0]).collect();
    path.extend((1..=50).map(|i| [a, a * i as f64 / 50.0]));
    let steps = run(&p, &path, 20.0);
    let z_corner = steps[49].state.z();
    let z_end = steps.last().unwrap().state.z();
    println!("square: z at (a,0) {z_corner:?}, at (a,a) {z_end:?}");
    // Uncoupled (two uniaxial cores) would keep z_x = z_max while z_y saturates too,
    // |z| = √2·z_max; the coupled core stays on the circle and gives up z_x.
    assert!(z_corner[0] > 0.99 * lead.z_max());
    assert!(Vector2::from(z_end).norm() <= lead.z_max() * (1.0 + 1e-9));
    assert!(z_end[0] < 0.5 * lead.z_max() && z_end[1] > 0.85 * lead.z_max());
}

#[test]
fn spatial_tangent_matches_finite_differences_on_random_bidirectional_states() {
    for (name, samples) in [("thesis-lrb", 1000), ("thesis-elastomeric", 400)] {
        let p = preset(name);
        let r = check_random_states_3d(&p, samples, 99).unwrap();
        assert_eq!(r.dropped.failures(), 0, "{:?}", r.dropped);
        println!(
            "{name}: checked {}, skipped near a kink {}, worst {:.3e}, {:?}",
            r.checked, r.skipped_near_kink, r.worst, r.coverage
        );
        if let Some((s, i, c)) = &r.worst_case {
            println!("  worst at u {:?} w {} -> {i:?}\n  {c:?}", s.u(), s.w());
        }
        assert!(r.checked >= samples * 9 / 10);
        assert!(r.worst < 1e-6, "{name}: worst relative error {}", r.worst);
        let c = r.coverage;
        assert!(
            c.tension > 20 && c.compression > 100 && c.past_critical > 10,
            "{c:?}"
        );
        if name == "thesis-lrb" {
            assert!(
                c.loading > 50 && c.unloading > 50 && c.reloading > 50,
                "{c:?}"
            );
        }
    }
}

#[test]
fn spatial_checkpoint_round_trips_bit_exactly() {
    let p = preset("thesis-lrb");
    let steps = run(&p, &orbit()[..150], 25.0);
    let s = steps.last().unwrap().state.clone();
    let flat = State3d::from_flat(s.as_flat()).unwrap();
    let json: State3d = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    for r in [flat, json] {
        assert_eq!(r.as_flat(), s.as_flat());
        let next = Input3d::new([10.0, -40.0], 25.0);
        assert_eq!(
            integrate(&p, &r, &next, TangentKind::Consistent).unwrap(),
            integrate(&p, &s, &next, TangentKind::Consistent).unwrap()
        );
    }
    let mut bad = s.as_flat().to_vec();
    bad[20] = f64::NAN;
    assert!(State3d::from_flat(&bad).is_err());
    assert!(
        integrate(
            &p,
            &s,
            &Input3d::new([f64::NAN, 0.0], 0.0),
            TangentKind::None
        )
        .is_err()
    );
}

// ---------------------------------------------------------------- two-node 3-D element

fn vertical(p: &Arc<BearingParams>, length: f64, sd: f64) -> Element3d {
    let cfg = Element3dConfig {
        shear_distance: sd,
        orientation: Some([0.0, 0.0, 1.0]),
        local_y: Some([1.0, 0.0, 0.0]),
        ..Element3dConfig::default()
    };
    Element3d::new(p.clone(), [100.0, 50.0, 0.0], [100.0, 50.0, length], cfg).unwrap()
}

#[test]
fn element3d_forces_are_self_equilibrated_and_stiffness_matches_fd() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    for &(length, sd) in &[(h, 0.5), (h, 0.3), (0.0, 0.5)] {
        let mut el = vertical(&p, length, sd);
        // Gravity-like compression, then a bidirectional offset with small rotations.
        let mut ug = [0.0; 12];
        ug[8] = -18.0;
        ug[6] = 30.0;
        ug[7] = -20.0;
        el.set_trial_input(&Vector12::from(ug)).unwrap();
        el.commit().unwrap();
        let ug = [
            0.2, -0.1, 0.3, 0.001, -0.002, 0.0015, 34.0, -16.0, -18.5, -0.001, 0.002, 0.003,
        ];
        el.set_trial_input(&Vector12::from(ug)).unwrap();
        let f = *el.force();
        // Equilibrium in the deformed configuration (global axes; node I at origin).
        let dxj = nalgebra::Vector3::new(ug[6] - ug[0], ug[7] - ug[1], length + ug[8] - ug[2]);
        let fi = nalgebra::Vector3::new(f[0], f[1], f[2]);
        let fj = nalgebra::Vector3::new(f[6], f[7], f[8]);
        let m = nalgebra::Vector3::new(f[3], f[4], f[5])
            + nalgebra::Vector3::new(f[9], f[10], f[11])
            + dxj.cross(&fj);
        assert!((fi + fj).norm() < 1e-9, "L={length}");
        assert!(
            m.norm() < 1e-8 * f.abs().max(),
            "L={length}: moment residual {m:?}"
        );
        // Stiffness by central differences from the same committed state.
        let k = *el.stiffness();
        let scale = k.abs().max();
        for j in 0..12 {
            let step = if matches!(j % 6, 3..=5) { 1e-6 } else { 1e-4 };
            let (mut up, mut dn) = (ug, ug);
            up[j] += step;
            dn[j] -= step;
            let mut probe = el.clone();
            probe.set_trial_input(&Vector12::from(up)).unwrap();
            let fp: Vector12 = *probe.force();
            probe.set_trial_input(&Vector12::from(dn)).unwrap();
            let fm: Vector12 = *probe.force();
            let col = (fp - fm) / (2.0 * step);
            for i in 0..12 {
                let err = (col[i] - k[(i, j)]).abs();
                assert!(
                    err <= 1e-6 * k[(i, j)].abs().max(1e-4 * scale),
                    "L={length}: K[{i}][{j}] = {} vs FD {}",
                    k[(i, j)],
                    col[i]
                );
            }
        }
    }
}

#[test]
fn element3d_in_a_vertical_plane_is_the_2d_element() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    // 3-D: x up = global Z, local y = global X. 2-D: x up = global Y.
    let mut e3 = vertical(&p, h, 0.5);
    let mut e2 =
        Element2d::new(p.clone(), [0.0, 0.0], [0.0, h], Element2dConfig::default()).unwrap();
    for k in 1..=80 {
        let u = 90.0 * (k as f64 / 80.0 * 2.0 * PI).sin();
        let (w, rot) = (15.0, 0.001 * (k as f64).cos());
        // 2-D global: (ux, uy, rz); node J moves −u in global X? local y of the 2-D element
        // is x turned +90°: x = +Y, so local y = −X.
        let ug2 = [0.0, 0.0, 0.0, -u, -w, rot];
        // 3-D global: local y = +X, rotation about local z = x × y = Z × X = +Y.
        let mut ug3 = [0.0; 12];
        ug3[6] = u;
        ug3[8] = -w;
        ug3[10] = rot;
        e2.set_trial_input(&Vector6::from(ug2)).unwrap();
        e3.set_trial_input(&Vector12::from(ug3)).unwrap();
        let (q2, q3) = (
            response(&e2, Response::BasicForce),
            response(&e3, Response::BasicForce),
        );
        let fs = p.force_scale();
        assert!((q2[0] - q3[0]).abs() < 1e-9 * fs && (q2[1] - q3[1]).abs() < 1e-9 * fs);
        assert!(q3[2].abs() < 1e-9 * fs);
        let (l2, l3) = (
            response(&e2, Response::LocalForce),
            response(&e3, Response::LocalForce),
        );
        // Local moments about local z (2-D) and local z (3-D).
        assert!(
            (l2[2] - l3[5]).abs() < 1e-8 * l2[2].abs().max(1.0),
            "{} vs {}",
            l2[2],
            l3[5]
        );
        assert!((l2[5] - l3[11]).abs() < 1e-8 * l2[5].abs().max(1.0));
        e2.commit().unwrap();
        e3.commit().unwrap();
    }
}

#[test]
fn element3d_configuration_errors_name_the_field() {
    let p = preset("thesis-lrb");
    let e = Element3d::new(p.clone(), [0.0; 3], [0.0; 3], Element3dConfig::default()).unwrap_err();
    assert!(e.to_string().contains("orientation"), "{e}");
    let cfg = Element3dConfig {
        local_y: Some([0.0, 0.0, 2.0]),
        ..Element3dConfig::default()
    };
    let e = Element3d::new(p.clone(), [0.0; 3], [0.0, 0.0, 117.0], cfg).unwrap_err();
    assert!(e.to_string().contains("local_y"), "{e}");
    let cfg = Element3dConfig {
        shear_distance: -0.1,
        ..Element3dConfig::default()
    };
    assert!(Element3d::new(p, [0.0; 3], [0.0, 0.0, 117.0], cfg).is_err());
}

#[test]
fn element3d_restarts_from_a_checkpoint() {
    let p = preset("thesis-lrb");
    let h = p.derived().height;
    let cfg = Element3dConfig::default();
    let (xi, xj) = ([0.0; 3], [0.0, 0.0, h]);
    let mut a = Element3d::new(p.clone(), xi, xj, cfg).unwrap();
    let ug = |k: usize| {
        let t = k as f64 / 8.0;
        let mut g = [0.0; 12];
        g[6] = 40.0 * t.sin();
        g[7] = 25.0 * (2.0 * t).sin();
        g[8] = -1.0;
        g[10] = 0.0005 * t;
        g
    };
    for k in 0..30 {
        a.set_trial_input(&Vector12::from(ug(k))).unwrap();
        a.commit().unwrap();
    }
    let s = a.committed().clone();
    let mut b =
        Element3d::from_committed(p.clone(), xi, xj, cfg, s.clone(), &Vector12::from(ug(29)))
            .unwrap();
    for k in 30..45 {
        a.set_trial_input(&Vector12::from(ug(k))).unwrap();
        b.set_trial_input(&Vector12::from(ug(k))).unwrap();
        assert_eq!(*a.force(), *b.force());
        assert_eq!(a.stiffness(), b.stiffness());
        a.commit().unwrap();
        b.commit().unwrap();
    }
    assert!(Element3d::from_committed(p, xi, xj, cfg, s, &Vector12::from(ug(5))).is_err());
}

/// `TangentKind::Elastic` is the initial tangent of the virgin bearing, end-moment rows
/// included, in both geometries: every entry against central differences of the
/// converged forces at the virgin state (before the kernel computed the 3-D elastic
/// tangent from the virgin linearization, its moment rows were zero).
#[test]
fn elastic_tangent_has_the_virgin_bearings_end_moment_rows_in_2d_and_3d() {
    for name in ["thesis-lrb", "thesis-elastomeric"] {
        let p = preset(name);
        // The shear spring's G(|u|) has a kink at u = 0, so central differences converge
        // at O(h) there (relative c·h/Tr): a small step keeps that below 1e-6.
        let h = 1e-6 * p.length_scale();
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-6 * a.abs().max(scale);
        // 2-D: rows (F, P, M), columns (u, w).
        let s2 = virgin2(&p);
        let t2 = integrate(&p, &s2, &Input2d::new(0.0, 0.0), TangentKind::Elastic)
            .unwrap()
            .tangent
            .unwrap();
        let m2 = |u: f64, w: f64| {
            integrate(&p, &s2, &Input2d::new(u, w), TangentKind::None)
                .unwrap()
                .forces
                .moment
        };
        let fd2 = [
            (m2(h, 0.0) - m2(-h, 0.0)) / (2.0 * h),
            (m2(0.0, h) - m2(0.0, -h)) / (2.0 * h),
        ];
        let scale2 = t2.moment[0].abs();
        assert!(scale2 > 0.0, "{name}: 2-D elastic moment row is zero");
        for (j, fd) in fd2.iter().enumerate() {
            assert!(
                close(t2.moment[j], *fd, 1e-3 * scale2),
                "{name} 2-D dM/dd{j}: {} vs {fd}",
                t2.moment[j]
            );
        }
        // 3-D: rows (M_y, M_z), columns (u_y, u_z, w).
        let s3 = virgin3(&p);
        let zero = Input3d::new([0.0; 2], 0.0);
        let t3 = integrate(&p, &s3, &zero, TangentKind::Elastic)
            .unwrap()
            .tangent
            .unwrap();
        let m3 = |d: [f64; 3]| {
            integrate(
                &p,
                &s3,
                &Input3d::new([d[0], d[1]], d[2]),
                TangentKind::None,
            )
            .unwrap()
            .forces
            .moment
        };
        let scale3 = t3.moment.abs().max();
        assert!(scale3 > 0.0, "{name}: 3-D elastic moment rows are zero");
        for j in 0..3 {
            let (mut dp, mut dm) = ([0.0; 3], [0.0; 3]);
            dp[j] = h;
            dm[j] = -h;
            let (a, b) = (m3(dp), m3(dm));
            for i in 0..2 {
                let fd = (a[i] - b[i]) / (2.0 * h);
                assert!(
                    close(t3.moment[(i, j)], fd, 1e-3 * scale3),
                    "{name} 3-D dM{i}/dd{j}: {} vs {fd}",
                    t3.moment[(i, j)]
                );
            }
        }
        // Along y the 3-D rows are the 2-D ones (rotational invariance at the virgin state).
        assert!(close(t3.moment[(0, 0)], t2.moment[0], 1e-12 * scale2));
    }
}

/// The 3-D bearing with spring memory (Kumar's envelope, damage 0.5): the tangent on
/// random bidirectional states that include pulls (cavitated, damaged and reloading grid
/// fibres, deep tension).
#[test]
fn spatial_tangent_matches_finite_differences_with_cavitated_and_damaged_springs() {
    let p = BearingParams::preset("thesis-lrb")
        .unwrap()
        .with_spec(|s| {
            s.rubber.tension_envelope = lead_rubber::params::TensionEnvelope::Kumar;
            s.rubber.tension_damage = 0.5;
        })
        .unwrap();
    let p = Arc::new(p);
    let r = check_random_states_3d(&p, 3600, 5).unwrap();
    assert_eq!(r.dropped.failures(), 0, "{:?}", r.dropped);
    println!(
        "thesis-lrb 3-D with memory: checked {}, skipped {}, worst {:.3e}, {:?}",
        r.checked, r.skipped_near_kink, r.worst, r.coverage
    );
    let c = r.coverage;
    assert!(r.checked >= 2000, "only {} checked", r.checked);
    assert!(r.worst < 1e-6, "worst relative error {}", r.worst);
    // Most 3-D samples end far from the axis, tilted, where some fibres are not
    // cavitated: deep tension (P < −Ab·σc) is rarer than in 2-D.
    assert!(
        c.cavitated > 300 && c.damaged > 500 && c.deep_tension > 5,
        "{c:?}"
    );
}
