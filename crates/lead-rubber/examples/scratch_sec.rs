use lead_rubber::BearingParams;
use lead_rubber::physics::section::SpringHistory;
use nalgebra::Vector2;
fn main() {
    let p = BearingParams::preset("thesis-elastomeric")
        .unwrap()
        .with_spec(|s| {
            s.rubber.tension_envelope = lead_rubber::params::TensionEnvelope::Kumar;
            s.rubber.tension_post_yield_ratio = 0.002;
            s.rubber.tension_damage = 0.5;
        })
        .unwrap();
    let sec = p.section();
    let n = sec.fibres(true).len();
    let h0 = vec![0.0; n];
    let hist = SpringHistory::new(&h0, 0.0);
    let (e0, phi) = (0.08, Vector2::new(0.02, -0.01));
    let r = sec.respond_3d(e0, &phi, &hist);
    for h in [1e-4, 1e-5, 1e-6, 1e-7] {
        let rp = sec.respond_3d(e0, &(phi + Vector2::new(0.0, h)), &hist);
        let rm = sec.respond_3d(e0, &(phi - Vector2::new(0.0, h)), &hist);
        let fd = (rp.m - rm.m) / (2.0 * h);
        let fdn = (rp.n - rm.n) / (2.0 * h);
        println!(
            "h {h:e}: dM/dphi_z fd {:?} an {:?}; dN fd {fdn} an {}; regimes {:?} {:?} {:?}",
            fd.as_slice(),
            r.dm_dphi.column(1).as_slice(),
            r.dn_dphi.y,
            r.regime,
            rp.regime,
            rm.regime
        );
    }
}
