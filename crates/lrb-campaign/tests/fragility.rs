//! The fragility fit on synthetic collapse intensities with a known median and
//! dispersion: the closed form without censoring, an independent EM computation with
//! censoring, and recovery of the truth within its sampling error.

use lrb_campaign::fragility::{Observation, fit_lognormal, normal_cdf};

/// SplitMix64 and Box–Muller: reproducible standard normal samples.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u1, u2) = (1.0 - self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

fn lognormal(n: usize, median: f64, beta: f64, seed: u64) -> Vec<f64> {
    let mut g = Normal(seed);
    (0..n).map(|_| median * (beta * g.sample()).exp()).collect()
}

/// Exact observations: the MLE is the mean and the (1/n) standard deviation of the logs.
#[test]
fn uncensored_fit_is_the_log_mean_and_standard_deviation() {
    let x = lognormal(500, 1.3, 0.4, 7);
    let logs: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let m = logs.iter().sum::<f64>() / 500.0;
    let s = (logs.iter().map(|l| (l - m).powi(2)).sum::<f64>() / 500.0).sqrt();
    let obs: Vec<Observation> = x.iter().map(|&v| Observation::Exact(v)).collect();
    let f = fit_lognormal(&obs).unwrap();
    assert!((f.median.ln() - m).abs() < 1e-8, "{} vs {m}", f.median.ln());
    assert!((f.beta - s).abs() < 1e-8, "{} vs {s}", f.beta);
}

/// The campaign's data: each collapse intensity known only to a grid cell
/// `(0.1 k, 0.1 (k+1)]` (fixed levels 0.1, 0.2, …), and right-censored above 1.5.
fn bracketed(x: &[f64]) -> Vec<Observation> {
    x.iter()
        .map(|&v| {
            if v > 1.5 {
                Observation::RightCensored(1.5)
            } else {
                let k = (v / 0.1).ceil();
                Observation::Interval(0.1 * (k - 1.0), 0.1 * k)
            }
        })
        .collect()
}

fn phi(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// Independent MLE: the EM algorithm for an interval-censored normal sample of `ln X`
/// (E-step: moments of the normal truncated to each interval; M-step: their mean and
/// variance), iterated to a fixed point.
fn em(obs: &[Observation]) -> (f64, f64) {
    let bounds: Vec<(f64, f64)> = obs
        .iter()
        .map(|o| match *o {
            Observation::Interval(a, b) => {
                (if a > 0.0 { a.ln() } else { f64::NEG_INFINITY }, b.ln())
            }
            Observation::RightCensored(a) => (a.ln(), f64::INFINITY),
            Observation::Exact(x) => (x.ln(), x.ln()),
        })
        .collect();
    let (mut mu, mut s) = (0.0, 1.0);
    for _ in 0..100_000 {
        let (mut e1, mut e2) = (0.0, 0.0);
        for &(a, b) in &bounds {
            let (al, be) = ((a - mu) / s, (b - mu) / s);
            let z = normal_cdf(be) - normal_cdf(al);
            let t = |x: f64| if x.is_finite() { x * phi(x) } else { 0.0 };
            let ez = (phi(al) - phi(be)) / z;
            let ez2 = 1.0 + (t(al) - t(be)) / z;
            e1 += mu + s * ez;
            e2 += mu * mu + 2.0 * mu * s * ez + s * s * ez2;
        }
        let n = bounds.len() as f64;
        let m = e1 / n;
        let s_new = (e2 / n - m * m).sqrt();
        let moved = (m - mu).abs().max((s_new - s).abs());
        (mu, s) = (m, s_new);
        if moved < 1e-13 {
            break;
        }
    }
    (mu, s)
}

/// 4000 synthetic collapse intensities (median 0.8, beta 0.45), bracketed to 0.1 and
/// censored above 1.5 (about 8 % censored). The fit equals the EM fixed point to 1e-6,
/// and recovers the truth within four standard errors: those are near the uncensored
/// values beta/sqrt(n) = 0.0071 (ln median) and beta/sqrt(2n) = 0.0050 (beta), a little
/// larger for the bracketing and censoring (checked within 1.5x).
#[test]
fn censored_fit_matches_em_and_recovers_the_truth() {
    let (median, beta, n) = (0.8, 0.45, 4000);
    let obs = bracketed(&lognormal(n, median, beta, 2024));
    let censored = obs
        .iter()
        .filter(|o| matches!(o, Observation::RightCensored(_)))
        .count();
    assert!(censored > 100 && censored < 600, "{censored}");
    let f = fit_lognormal(&obs).unwrap();
    let (mu, s) = em(&obs);
    assert!(
        (f.median.ln() - mu).abs() < 1e-6,
        "{} vs EM {mu}",
        f.median.ln()
    );
    assert!((f.beta - s).abs() < 1e-6, "{} vs EM {s}", f.beta);
    let (se_m, se_b) = (f.se_ln_median.unwrap(), f.se_beta.unwrap());
    let (a_m, a_b) = (beta / (n as f64).sqrt(), beta / (2.0 * n as f64).sqrt());
    assert!(
        se_m > a_m && se_m < 1.5 * a_m,
        "se ln median {se_m} vs {a_m}"
    );
    assert!(
        se_b > 0.9 * a_b && se_b < 1.5 * a_b,
        "se beta {se_b} vs {a_b}"
    );
    assert!(
        (f.median.ln() - median.ln()).abs() < 4.0 * se_m,
        "median {}",
        f.median
    );
    assert!((f.beta - beta).abs() < 4.0 * se_b, "beta {}", f.beta);
    eprintln!(
        "fit: median {:.4} (truth {median}), beta {:.4} (truth {beta}), se {se_m:.4} {se_b:.4}",
        f.median, f.beta
    );
}

/// 22 records, as a campaign has: the fit still equals EM, and the truth is within
/// four of its (now large) standard errors.
#[test]
fn a_22_record_campaign_is_fitted_within_its_sampling_error() {
    let obs = bracketed(&lognormal(22, 0.8, 0.45, 99));
    let f = fit_lognormal(&obs).unwrap();
    let (mu, s) = em(&obs);
    assert!((f.median.ln() - mu).abs() < 1e-6 && (f.beta - s).abs() < 1e-6);
    let se = f.se_ln_median.unwrap();
    assert!(se > 0.06 && se < 0.2, "{se}");
    assert!((f.median / 0.8).ln().abs() < 4.0 * se, "{}", f.median);
    assert!(
        (f.beta - 0.45).abs() < 4.0 * f.se_beta.unwrap(),
        "{}",
        f.beta
    );
}

#[test]
fn fits_without_information_are_refused_with_the_reason() {
    let all_censored = vec![Observation::RightCensored(1.0); 5];
    let e = fit_lognormal(&all_censored).unwrap_err();
    assert!(e.contains("no record collapsed"), "{e}");
    let same_bracket = vec![Observation::Interval(0.5, 1.0); 4];
    let e = fit_lognormal(&same_bracket).unwrap_err();
    assert!(e.contains("flat"), "{e}");
    let e = fit_lognormal(&[Observation::Interval(1.0, 0.5)]).unwrap_err();
    assert!(e.contains("invalid observation"), "{e}");
}
