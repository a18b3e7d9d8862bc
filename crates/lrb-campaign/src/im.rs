//! Intensity measures: what a campaign's intensity levels mean, and the scale factor on a
//! record's accelerations that reaches a level.
//!
//! * `Sa(T)`: the 5 %-damped pseudo-spectral acceleration (g) at period `T` of the
//!   record as recorded ([`crate::spectrum`]); for a pair, the geometric mean
//!   `√(Sa_a(T)·Sa_b(T))` of its two components as recorded (not a rotated RotD50).
//!   Linear in the scale, so the scale for a level `x` is `x / Sa(T)`.
//! * `scale`: the level is the factor on the recorded accelerations.
//! * `p695`: the level is the factor on the FEMA P695-normalized record, so the scale
//!   is `x · NF` with the record's normalization factor `NF` (1.0 = the normalized set).

use lrb_solver::Model;
use lrb_solver::ground_motion::G_MM_S2;
use serde::{Deserialize, Serialize};

use crate::CampaignError;
use crate::records::Record;
use crate::spectrum::{DAMPING, pseudo_acceleration};

/// An intensity measure (stored with a campaign: levels of different measures do not
/// mix).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum IntensityMeasure {
    /// 5 %-damped pseudo-spectral acceleration (g) at `period` (s).
    Sa {
        /// Period (s).
        period: f64,
        /// How the period was obtained (for the reports).
        source: String,
    },
    /// Plain scale factor on the recorded accelerations.
    Scale,
    /// Scale factor on the FEMA P695-normalized record.
    P695,
}

impl IntensityMeasure {
    /// The measure of `rec` at scale 1 (so the scale for level `x` is `x / unit`).
    pub fn unit_value(&self, rec: &Record) -> Result<f64, CampaignError> {
        match self {
            IntensityMeasure::Sa { period, .. } => {
                let sa: Vec<f64> = rec
                    .components
                    .iter()
                    .map(|c| pseudo_acceleration(&c.accel, c.dt, *period, DAMPING) / G_MM_S2)
                    .collect();
                let gm = sa.iter().map(|s| s.ln()).sum::<f64>() / sa.len() as f64;
                let v = gm.exp();
                if v.is_finite() && v > 0.0 {
                    Ok(v)
                } else {
                    Err(CampaignError::Input(format!(
                        "record {}: Sa(T = {period} s) is {v} g; it cannot be scaled to a level",
                        rec.id
                    )))
                }
            }
            IntensityMeasure::Scale => Ok(1.0),
            IntensityMeasure::P695 => Ok(1.0 / rec.normalization_factor()?),
        }
    }

    /// Short label with units, e.g. `Sa(2.47 s) [g]`.
    pub fn label(&self) -> String {
        match self {
            IntensityMeasure::Sa { period, .. } => format!("Sa({period:.3} s) [g]"),
            IntensityMeasure::Scale => "scale factor [-]".into(),
            IntensityMeasure::P695 => "factor on the P695-normalized record [-]".into(),
        }
    }

    /// One-sentence definition for the reports.
    pub fn definition(&self) -> String {
        match self {
            IntensityMeasure::Sa { period, source } => format!(
                "5%-damped pseudo-spectral acceleration Sa(T = {period:.4} s) in g of the record \
                 as recorded (for a pair the geometric mean of its two components); T: {source}"
            ),
            IntensityMeasure::Scale => "the scale factor on the recorded accelerations".into(),
            IntensityMeasure::P695 => "the scale factor on the FEMA P695-normalized record \
                                       (scale = level x normalization factor)"
                .into(),
        }
    }
}

/// Where the period of an `Sa(T)` measure comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PeriodSource {
    /// Given by the user (s).
    Given(f64),
    /// The isolated period from the bearings' post-yield stiffness,
    /// `2π·√(M/ΣKd)` ([`Model::isolation_estimate`]).
    PostYield,
    /// The effective isolated period at a design displacement `D` (mm):
    /// `2π·√(M/(ΣKd + ΣQd/D))`.
    Effective {
        /// Design displacement (mm).
        displacement: f64,
    },
}

/// The period (s) of `source` for `model`, and how it was obtained.
pub fn period(model: &Model, source: PeriodSource) -> Result<(f64, String), CampaignError> {
    let (td, qd_ratio) = model.isolation_estimate();
    let mass = model.total_mass();
    let two_pi = 2.0 * std::f64::consts::PI;
    let (t, how) = match source {
        PeriodSource::Given(t) => (t, "given (--period)".to_string()),
        PeriodSource::PostYield => (
            td,
            format!(
                "the model's isolated period 2*pi*sqrt(M/sum Kd) from the bearings' post-yield \
                 stiffness (M = {:.4} kN s^2/mm)",
                mass
            ),
        ),
        PeriodSource::Effective { displacement } => {
            if !(displacement.is_finite() && displacement > 0.0) {
                return Err(CampaignError::Input(format!(
                    "--design-displacement {displacement}: must be a finite number of mm > 0"
                )));
            }
            let kd = mass * (two_pi / td).powi(2);
            let qd = qd_ratio * model.weight;
            let keff = kd + qd / displacement;
            (
                two_pi * (mass / keff).sqrt(),
                format!(
                    "the model's effective isolated period 2*pi*sqrt(M/(sum Kd + sum Qd/D)) at \
                     D = {displacement} mm (sum Kd = {kd:.2} kN/mm, sum Qd = {qd:.1} kN)"
                ),
            )
        }
    };
    if let PeriodSource::Given(t) = source
        && !(t.is_finite() && t > 0.0)
    {
        return Err(CampaignError::Input(format!(
            "--period {t}: must be a finite number of seconds > 0"
        )));
    }
    if !(t.is_finite() && t > 0.0) {
        return Err(CampaignError::Input(format!(
            "the intensity measure Sa(T) needs a period, and {how} gives T = {t} s; \
             give one with --period"
        )));
    }
    Ok((t, how))
}
