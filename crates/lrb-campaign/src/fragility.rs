//! The collapse fragility: a lognormal distribution of the collapse intensity fitted by
//! maximum likelihood, `P(collapse | IM = x) = Φ(ln(x/θ)/β)`.
//!
//! Each record contributes what is known of its collapse intensity `X`:
//! * [`Observation::Exact`] `X = x` (density `φ(z)/(β·x)`);
//! * [`Observation::Interval`] `a < X ≤ b` — survived at `a`, collapsed at `b` (the
//!   bracket of a campaign: `Φ(z_b) − Φ(z_a)`, with `a = 0` when it collapsed at its
//!   lowest level);
//! * [`Observation::RightCensored`] `X > a` — survived up to `a`, its highest level
//!   (`1 − Φ(z_a)`).
//!
//! The log-likelihood is maximised over `(ln θ, ln β)` by Nelder–Mead (restarted from
//! its optimum until it no longer moves); standard errors come from the observed
//! information (central-difference Hessian of the log-likelihood at the optimum).

/// What is known of one record's collapse intensity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Observation {
    /// Collapsed exactly at this intensity.
    Exact(f64),
    /// Survived at the first value (0 if never run below), collapsed at the second.
    Interval(f64, f64),
    /// Survived up to this intensity; not seen to collapse.
    RightCensored(f64),
}

/// A fitted lognormal fragility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// Median collapse intensity θ.
    pub median: f64,
    /// Dispersion β (standard deviation of `ln X`).
    pub beta: f64,
    /// Log-likelihood at the optimum.
    pub log_likelihood: f64,
    /// Standard error of `ln θ` (observed information), if the Hessian is definite.
    pub se_ln_median: Option<f64>,
    /// Standard error of β.
    pub se_beta: Option<f64>,
    /// Observations that saw a collapse (exact or interval-censored).
    pub collapses: usize,
}

/// A fit whose standard error of `ln θ` exceeds this is poorly determined: one standard
/// error then moves the median by more than 25 %, and the ±2 SE band spans more than a
/// factor of 2.7 (`docs/ida.md`).
pub const MAX_SE_LN_MEDIAN: f64 = 0.25;

/// A fit whose standard error of β exceeds this fraction of β is poorly determined: the
/// dispersion is not known to within a factor of about 2.
pub const MAX_RELATIVE_SE_BETA: f64 = 0.5;

/// A fit on fewer collapses than this is poorly determined whatever its standard errors
/// say: the observed-information errors are asymptotic (many observations), and a
/// two-parameter fit to a handful of brackets can look tight by accident.
pub const MIN_COLLAPSES: usize = 5;

impl Fit {
    /// Why the fit is poorly determined ([`MAX_SE_LN_MEDIAN`], [`MAX_RELATIVE_SE_BETA`],
    /// [`MIN_COLLAPSES`]), or `None` when it is not.
    pub fn poorly_determined(&self) -> Option<String> {
        let mut why = Vec::new();
        if self.collapses < MIN_COLLAPSES {
            why.push(format!(
                "collapsed records: {} (fewer than {MIN_COLLAPSES})",
                self.collapses
            ));
        }
        match self.se_ln_median {
            Some(se) if se <= MAX_SE_LN_MEDIAN => {}
            Some(se) => why.push(format!(
                "standard error of ln median {se:.3} > {MAX_SE_LN_MEDIAN}"
            )),
            None => why.push("no standard error of ln median".into()),
        }
        match self.se_beta {
            Some(se) if se <= MAX_RELATIVE_SE_BETA * self.beta => {}
            Some(se) => why.push(format!(
                "standard error of beta {se:.3} > {MAX_RELATIVE_SE_BETA} beta = {:.3}",
                MAX_RELATIVE_SE_BETA * self.beta
            )),
            None => why.push("no standard error of beta".into()),
        }
        (!why.is_empty()).then(|| why.join(", "))
    }
}

/// Standard normal CDF.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// Standard normal upper tail `1 − Φ(z)` without cancellation.
fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// `ln` of the probability (or density) of one observation for `ln X ~ N(mu, beta²)`.
fn log_term(o: &Observation, mu: f64, beta: f64) -> f64 {
    let z = |x: f64| (x.ln() - mu) / beta;
    let p = match *o {
        Observation::Exact(x) => {
            let z = z(x);
            return -0.5 * z * z - (beta * x * (2.0 * std::f64::consts::PI).sqrt()).ln();
        }
        Observation::Interval(a, b) => {
            let zb = z(b);
            if a <= 0.0 {
                normal_cdf(zb)
            } else {
                let za = z(a);
                // Difference of the tail on the side where it does not cancel.
                if za > 0.0 {
                    normal_sf(za) - normal_sf(zb)
                } else {
                    normal_cdf(zb) - normal_cdf(za)
                }
            }
        }
        Observation::RightCensored(a) => normal_sf(z(a)),
    };
    p.max(1e-300).ln()
}

/// Log-likelihood of `obs` for median `exp(mu)` and dispersion `beta`.
pub fn log_likelihood(obs: &[Observation], mu: f64, beta: f64) -> f64 {
    obs.iter().map(|o| log_term(o, mu, beta)).sum()
}

/// Whether the observations can determine a fit, else why not.
fn check(obs: &[Observation]) -> Result<(), String> {
    let bad = obs.iter().find(|o| match **o {
        Observation::Exact(x) | Observation::RightCensored(x) => !(x.is_finite() && x > 0.0),
        Observation::Interval(a, b) => !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a),
    });
    if let Some(o) = bad {
        return Err(format!("invalid observation {o:?}"));
    }
    if obs
        .iter()
        .all(|o| matches!(o, Observation::RightCensored(_)))
    {
        return Err(format!(
            "no record collapsed ({} right-censored): the fragility has no information on \
             its median",
            obs.len()
        ));
    }
    let exact: Vec<f64> = obs
        .iter()
        .filter_map(|o| match o {
            Observation::Exact(x) => Some(*x),
            _ => None,
        })
        .collect();
    if exact.len() == obs.len() && exact.iter().all(|&x| x == exact[0]) {
        return Err("every collapse intensity is the same: the dispersion is zero".into());
    }
    Ok(())
}

/// A starting point: mean and spread of the logs of representative values.
fn start(obs: &[Observation]) -> [f64; 2] {
    let logs: Vec<f64> = obs
        .iter()
        .map(|o| match *o {
            Observation::Exact(x) | Observation::RightCensored(x) => x.ln(),
            Observation::Interval(a, b) if a > 0.0 => 0.5 * (a.ln() + b.ln()),
            Observation::Interval(_, b) => b.ln(),
        })
        .collect();
    let n = logs.len() as f64;
    let m = logs.iter().sum::<f64>() / n;
    let v = logs.iter().map(|l| (l - m) * (l - m)).sum::<f64>() / n;
    [m, v.sqrt().clamp(0.05, 2.0).ln()]
}

/// Minimises `f` over 2 parameters from `x0` by Nelder–Mead; returns the best vertex.
fn nelder_mead(f: &dyn Fn([f64; 2]) -> f64, x0: [f64; 2], scale: f64) -> [f64; 2] {
    let mut s = [x0, [x0[0] + scale, x0[1]], [x0[0], x0[1] + scale]];
    let mut fs = s.map(f);
    for _ in 0..5000 {
        let mut idx = [0, 1, 2];
        idx.sort_by(|&a, &b| fs[a].total_cmp(&fs[b]));
        s = idx.map(|i| s[i]);
        fs = idx.map(|i| fs[i]);
        let size = (0..2)
            .map(|k| (s[1][k] - s[0][k]).abs().max((s[2][k] - s[0][k]).abs()))
            .fold(0.0, f64::max);
        if size < 1e-11 && fs[2] - fs[0] < 1e-13 * (1.0 + fs[0].abs()) {
            break;
        }
        let c = [0.5 * (s[0][0] + s[1][0]), 0.5 * (s[0][1] + s[1][1])];
        let at = |t: f64| [c[0] + t * (s[2][0] - c[0]), c[1] + t * (s[2][1] - c[1])];
        let r = at(-1.0);
        let fr = f(r);
        if fr < fs[0] {
            let e = at(-2.0);
            let fe = f(e);
            (s[2], fs[2]) = if fe < fr { (e, fe) } else { (r, fr) };
        } else if fr < fs[1] {
            (s[2], fs[2]) = (r, fr);
        } else {
            let k = at(if fr < fs[2] { -0.5 } else { 0.5 });
            let fk = f(k);
            if fk < fs[2].min(fr) {
                (s[2], fs[2]) = (k, fk);
            } else {
                for i in 1..3 {
                    s[i] = [0.5 * (s[0][0] + s[i][0]), 0.5 * (s[0][1] + s[i][1])];
                    fs[i] = f(s[i]);
                }
            }
        }
    }
    let best = (0..3).min_by(|&a, &b| fs[a].total_cmp(&fs[b])).unwrap_or(0);
    s[best]
}

/// Standard errors of `(mu, beta)` from the inverse of the central-difference Hessian
/// of `−log L`.
fn standard_errors(obs: &[Observation], mu: f64, beta: f64) -> (Option<f64>, Option<f64>) {
    let f = |m: f64, b: f64| -log_likelihood(obs, m, b);
    let (hm, hb) = (1e-4 * (1.0 + mu.abs()), 1e-4 * beta);
    let f0 = f(mu, beta);
    let hmm = (f(mu + hm, beta) - 2.0 * f0 + f(mu - hm, beta)) / (hm * hm);
    let hbb = (f(mu, beta + hb) - 2.0 * f0 + f(mu, beta - hb)) / (hb * hb);
    let hmb = (f(mu + hm, beta + hb) - f(mu + hm, beta - hb) - f(mu - hm, beta + hb)
        + f(mu - hm, beta - hb))
        / (4.0 * hm * hb);
    let det = hmm * hbb - hmb * hmb;
    if !(det > 0.0 && hmm > 0.0) {
        return (None, None);
    }
    (Some((hbb / det).sqrt()), Some((hmm / det).sqrt()))
}

/// The maximum-likelihood lognormal fit (see the module docs).
pub fn fit_lognormal(obs: &[Observation]) -> Result<Fit, String> {
    check(obs)?;
    let f = |p: [f64; 2]| -log_likelihood(obs, p[0], p[1].exp());
    let mut x = start(obs);
    for _ in 0..10 {
        let next = nelder_mead(&f, x, 0.1);
        let moved = (next[0] - x[0]).abs().max((next[1] - x[1]).abs());
        x = next;
        if moved < 1e-10 {
            break;
        }
    }
    let beta = x[1].exp();
    if !(beta > 1e-4 && beta < 20.0) {
        return Err(format!(
            "the likelihood has no interior maximum (beta -> {beta:.3e}): the collapse \
             intensities do not determine a dispersion"
        ));
    }
    let (se_ln_median, se_beta) = standard_errors(obs, x[0], beta);
    if se_ln_median.is_none() {
        return Err(format!(
            "the likelihood is flat around its maximum (median {:.4}, beta {beta:.3}): the \
             collapse brackets do not determine a fit; more levels or records are needed",
            x[0].exp()
        ));
    }
    Ok(Fit {
        median: x[0].exp(),
        beta,
        log_likelihood: -f(x),
        se_ln_median,
        se_beta,
        collapses: obs
            .iter()
            .filter(|o| !matches!(o, Observation::RightCensored(_)))
            .count(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fit(se_ln_median: Option<f64>, se_beta: Option<f64>, collapses: usize) -> Fit {
        Fit {
            median: 0.5,
            beta: 0.4,
            log_likelihood: 0.0,
            se_ln_median,
            se_beta,
            collapses,
        }
    }

    /// Each threshold alone flags a fit; a fit inside all of them is not flagged.
    #[test]
    fn poorly_determined_flags_each_threshold() {
        assert_eq!(fit(Some(0.1), Some(0.1), 20).poorly_determined(), None);
        let flagged = |f: Fit, what: &str| {
            let why = f.poorly_determined().expect("flagged");
            assert!(why.contains(what), "{why}");
        };
        flagged(fit(Some(0.1), Some(0.1), 4), "collapsed records: 4");
        flagged(fit(Some(0.3), Some(0.1), 20), "ln median 0.300");
        flagged(fit(Some(0.1), Some(0.21), 20), "beta 0.210");
        flagged(fit(Some(0.1), None, 20), "no standard error of beta");
    }

    #[test]
    fn normal_cdf_matches_tabulated_values() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-16);
        assert!((normal_cdf(1.0) - 0.841_344_746_068_542_9).abs() < 1e-15);
        assert!((normal_cdf(-1.959_963_984_540_054) - 0.025).abs() < 1e-15);
        assert!((normal_sf(8.0) - 6.220_960_574_271_785e-16).abs() < 1e-28);
    }
}
