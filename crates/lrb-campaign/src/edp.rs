//! The engineering demand parameters of one run: peaks over the recorded steps (up to
//! where the run ended: a collapsed run stops at its criterion, a failed one at its
//! failure).

use lrb_solver::Results;
use lrb_solver::ground_motion::G_MM_S2;

/// Peak responses of one run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peaks {
    /// Largest resultant bearing shear displacement, any bearing (mm).
    pub isolator_displacement: f64,
    /// Largest resultant base slab displacement at the plan origin (mm).
    pub base_displacement: f64,
    /// Largest storey drift ratio, either direction, any storey.
    pub storey_drift: f64,
    /// Largest resultant base shear (kN).
    pub base_shear: f64,
    /// Largest resultant roof absolute acceleration (g).
    pub roof_acceleration: f64,
    /// Smallest bearing axial force (kN; negative = uplift).
    pub min_axial: f64,
    /// Largest bearing axial force (kN).
    pub max_axial: f64,
    /// Bearing-steps past the critical point.
    pub past_critical_steps: u64,
}

/// The EDPs a campaign reports per level, with their column names and units.
pub const EDPS: [(&str, &str); 5] = [
    (
        "isolator_displacement_mm",
        "peak isolator displacement [mm]",
    ),
    ("storey_drift_ratio", "peak storey drift ratio [-]"),
    ("base_shear_kN", "peak base shear [kN]"),
    ("min_axial_force_kN", "minimum bearing axial force [kN]"),
    ("roof_acceleration_g", "peak roof acceleration [g]"),
];

fn max_hypot(v: &[[f64; 2]]) -> f64 {
    v.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max)
}

impl Peaks {
    /// The peaks of `r`.
    pub fn of(r: &Results) -> Self {
        let axial = r.bearings.iter().flat_map(|b| b.axial.iter().copied());
        let (min_axial, max_axial) = axial.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p), b.max(p))
        });
        Peaks {
            isolator_displacement: r
                .bearings
                .iter()
                .map(|b| max_hypot(&b.shear))
                .fold(0.0, f64::max),
            base_displacement: max_hypot(&r.base),
            storey_drift: r
                .max_drift_ratio
                .iter()
                .map(|d| d[0].abs().max(d[1].abs()))
                .fold(0.0, f64::max),
            base_shear: max_hypot(&r.base_shear),
            roof_acceleration: max_hypot(&r.roof_acceleration) / G_MM_S2,
            min_axial,
            max_axial,
            past_critical_steps: r
                .bearings
                .iter()
                .map(|b| b.past_critical.iter().filter(|&&p| p).count() as u64)
                .sum(),
        }
    }

    /// The values of [`EDPS`], in order.
    pub fn reported(&self) -> [f64; 5] {
        [
            self.isolator_displacement,
            self.storey_drift,
            self.base_shear,
            self.min_axial,
            self.roof_acceleration,
        ]
    }
}
