//! Collapse and limit-state criteria: the optional `[collapse]` table of a model file,
//! checked on the recorded results after every accepted step.
//!
//! Each criterion is one [`Criterion`] variant with a stable [`Criterion::id`] (what a
//! results database stores) and a check on one recorded step of [`Results`]. A new
//! limit state (for example a rupture shear strain the element reports per bearing) is
//! a new optional field of [`CollapseSpec`], a new variant, its id, and one arm of
//! [`Criterion::check`].
//!
//! A numerical failure (no convergence) is not a criterion: the solver reports it as an
//! error, and campaigns count it separately.

use lead_rubber::LimitState;
use serde::Deserialize;

use crate::analysis::Results;

/// The `[collapse]` table of a model file: which limits end a run as "collapsed".
#[derive(Debug, Clone, PartialEq, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct CollapseSpec {
    /// Peak storey drift ratio (drift / storey height, either direction, any storey).
    #[serde(default)]
    pub storey_drift_ratio: Option<f64>,
    /// Peak isolator displacement (mm): the largest resultant shear displacement of any
    /// bearing (top relative to bottom plate) — the displacement capacity or moat gap.
    #[serde(default)]
    pub isolator_displacement: Option<f64>,
    /// Collapse when any bearing is past its critical point (negative lateral stiffness
    /// at constant axial load).
    #[serde(default)]
    pub past_critical: bool,
    /// Bearing limit states that count as collapse when any bearing reaches them
    /// (`docs/theory.md` §12): `"shear_rupture"`, `"tensile_rupture"`,
    /// `"displacement_capacity"`, `"tension"`, `"cavitation"` (the critical point is
    /// `past_critical`).
    #[serde(default)]
    pub bearing_limit_states: Vec<String>,
    /// Continue the analysis after the first criterion is met (to time the others);
    /// default false: the run stops at the first one.
    #[serde(default)]
    pub continue_after_collapse: bool,
}

impl CollapseSpec {
    /// The criteria in a fixed order (the order breaks ties between criteria met at the
    /// same step).
    pub fn criteria(&self) -> Vec<Criterion> {
        let mut c = Vec::new();
        if let Some(limit) = self.storey_drift_ratio {
            c.push(Criterion::StoreyDrift { limit });
        }
        if let Some(limit) = self.isolator_displacement {
            c.push(Criterion::IsolatorDisplacement { limit });
        }
        if self.past_critical {
            c.push(Criterion::PastCritical);
        }
        c.extend(
            bearing_limit_states(&self.bearing_limit_states)
                .unwrap_or_default()
                .into_iter()
                .map(|state| Criterion::BearingLimit { state }),
        );
        c
    }

    /// Every violated constraint, with its field (empty when valid).
    pub fn violations(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut pos = |field: &str, v: Option<f64>| {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                out.push(format!(
                    "collapse.{field} = {v}: must be a finite number > 0"
                ));
            }
        };
        pos("storey_drift_ratio", self.storey_drift_ratio);
        pos("isolator_displacement", self.isolator_displacement);
        if let Err(e) = bearing_limit_states(&self.bearing_limit_states) {
            out.push(format!("collapse.bearing_limit_states: {e}"));
        }
        out
    }
}

/// The bearing limit states named in `names` (each once; `past_critical` has its own
/// field), or the first unknown name with the known ones.
pub fn bearing_limit_states(names: &[String]) -> Result<Vec<LimitState>, String> {
    let known: Vec<LimitState> = LimitState::ALL
        .into_iter()
        .filter(|l| *l != LimitState::PastCritical)
        .collect();
    let mut out = Vec::new();
    for n in names {
        let Some(l) = known.iter().find(|l| l.name() == n) else {
            let list: Vec<&str> = known.iter().map(|l| l.name()).collect();
            return Err(format!(
                "`{n}` is not a bearing limit state (known: {}; the critical point is \
                 `past_critical = true`)",
                list.join(", ")
            ));
        };
        if !out.contains(l) {
            out.push(*l);
        }
    }
    Ok(out)
}

/// One collapse criterion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Criterion {
    /// `|storey drift ratio| ≥ limit` in X or Y.
    StoreyDrift {
        /// Drift / storey height.
        limit: f64,
    },
    /// Resultant bearing shear displacement `≥ limit` (mm) at any bearing.
    IsolatorDisplacement {
        /// mm.
        limit: f64,
    },
    /// Any bearing past its critical point.
    PastCritical,
    /// Any bearing at or past one of its limit states (reported by the element).
    BearingLimit {
        /// The limit state.
        state: LimitState,
    },
}

/// A criterion met at one step: when, by how much, where.
#[derive(Debug, Clone, PartialEq)]
pub struct Exceedance {
    /// The criterion.
    pub criterion: Criterion,
    /// Time of the step (s).
    pub time: f64,
    /// The value that met the limit (drift ratio, mm, or number of bearings).
    pub value: f64,
    /// Where: `X`/`Y` for drift, the bearing label otherwise.
    pub location: String,
}

impl Criterion {
    /// Stable identifier (stored in results databases; also the `[collapse]` field).
    pub fn id(&self) -> &'static str {
        match self {
            Criterion::StoreyDrift { .. } => "storey_drift_ratio",
            Criterion::IsolatorDisplacement { .. } => "isolator_displacement",
            Criterion::PastCritical => "past_critical",
            Criterion::BearingLimit { state } => state.name(),
        }
    }

    /// Human-readable statement, e.g. `storey drift ratio >= 0.02`.
    pub fn describe(&self) -> String {
        match self {
            Criterion::StoreyDrift { limit } => format!("storey drift ratio >= {limit}"),
            Criterion::IsolatorDisplacement { limit } => {
                format!("bearing shear displacement >= {limit} mm")
            }
            Criterion::PastCritical => "a bearing past its critical point".into(),
            Criterion::BearingLimit { state } => format!("a bearing at its {}", state.name()),
        }
    }

    /// Whether recorded step `i` of `r` meets the criterion (`None` if not, or if the
    /// step does not exist).
    pub fn check(&self, r: &Results, i: usize) -> Option<Exceedance> {
        let time = *r.time.get(i)?;
        let hit = |value: f64, location: String| Exceedance {
            criterion: *self,
            time,
            value,
            location,
        };
        match *self {
            Criterion::StoreyDrift { limit } => {
                let [dx, dy] = *r.max_drift_ratio.get(i)?;
                let (v, dir) = if dy.abs() > dx.abs() {
                    (dy.abs(), "Y")
                } else {
                    (dx.abs(), "X")
                };
                (v >= limit).then(|| hit(v, dir.into()))
            }
            Criterion::IsolatorDisplacement { limit } => {
                let (label, u) = r
                    .bearings
                    .iter()
                    .filter_map(|b| b.shear.get(i).map(|s| (&b.label, s[0].hypot(s[1]))))
                    .fold(
                        (None, 0.0),
                        |(bl, bu), (l, u)| {
                            if u > bu { (Some(l), u) } else { (bl, bu) }
                        },
                    );
                (u >= limit).then(|| hit(u, label.cloned().unwrap_or_default()))
            }
            Criterion::PastCritical => {
                let past: Vec<&str> = r
                    .bearings
                    .iter()
                    .filter(|b| b.past_critical.get(i).copied().unwrap_or(false))
                    .map(|b| b.label.as_str())
                    .collect();
                (!past.is_empty()).then(|| hit(past.len() as f64, past[0].to_string()))
            }
            Criterion::BearingLimit { state } => {
                let at: Vec<&str> = r
                    .bearings
                    .iter()
                    .filter(|b| b.limits.get(i).is_some_and(|&l| l & state.bit() != 0))
                    .map(|b| b.label.as_str())
                    .collect();
                (!at.is_empty()).then(|| hit(at.len() as f64, at[0].to_string()))
            }
        }
    }
}

/// The first exceedance of each criterion over the recorded steps seen so far; fed the
/// growing results after every step (each step is checked once).
#[derive(Debug, Clone)]
pub struct LimitMonitor {
    criteria: Vec<Criterion>,
    first: Vec<Option<Exceedance>>,
    checked: usize,
}

impl LimitMonitor {
    /// A monitor of `criteria` that has seen nothing yet.
    pub fn new(criteria: Vec<Criterion>) -> Self {
        let first = vec![None; criteria.len()];
        LimitMonitor {
            criteria,
            first,
            checked: 0,
        }
    }

    /// Checks the steps of `r` not seen yet; returns whether any criterion is met.
    pub fn update(&mut self, r: &Results) -> bool {
        for i in self.checked..r.time.len() {
            for (c, first) in self.criteria.iter().zip(&mut self.first) {
                if first.is_none() {
                    *first = c.check(r, i);
                }
            }
        }
        self.checked = r.time.len();
        self.first.iter().any(Option::is_some)
    }

    /// The first criterion met (earliest time; at the same step, the first in order).
    pub fn first(&self) -> Option<&Exceedance> {
        self.first
            .iter()
            .flatten()
            .fold(None, |best: Option<&Exceedance>, e| match best {
                Some(b) if b.time <= e.time => Some(b),
                _ => Some(e),
            })
    }

    /// Every criterion met so far, in criterion order.
    pub fn exceedances(&self) -> impl Iterator<Item = &Exceedance> {
        self.first.iter().flatten()
    }
}
