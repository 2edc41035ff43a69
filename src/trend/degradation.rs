//! The exponential degradation model with Bayesian updating (Gebraeel et al. 2005,
//! "Residual-life distributions from component degradation signals: a Bayesian
//! approach", IIE Transactions 37; MATLAB's `exponentialDegradationModel`):
//!
//! ```text
//! S(t) = phi + theta exp(beta (t - t0) + e),  e ~ N(0, sigma^2)
//! y    = ln(S - phi) = ln theta + beta (t - t0) + e
//! ```
//!
//! with a normal prior on (ln theta, beta) and sigma known: the posterior after each
//! point is normal again (conjugate Bayesian linear regression), kept as the prior's
//! precision plus the points' sums, so an update costs a handful of flops and the
//! state is a few numbers. The time to reach the threshold D is where
//! ln theta + beta (T - t0) crosses ln(D - phi); its distribution given the posterior
//! (Gebraeel's eq. 11) is
//!
//! ```text
//! P(T <= t) = Phi((mu_a + mu_b (t - t0) - ln(D - phi)) / sqrt(v_a + 2 (t - t0) c_ab + (t - t0)^2 v_b + sigma^2))
//! ```
//!
//! conditioned on the bearing having survived until now. The remaining useful life is
//! its [`RUL_POINT_QUANTILE`] quantile, the bounds the [`RUL_LOW_QUANTILE`] and
//! [`RUL_HIGH_QUANTILE`] ones. The point estimate is not the median: a late estimate
//! costs more than an early one (a machine run into failure against a bearing changed a
//! little early; the PHM 2012 score weighs late 4 x early), and the estimate that
//! minimises an expected loss weighing late k times early is the 1 / (1 + k) quantile:
//! 0.2 for k = 4.

use super::TrendError;
use serde::{Deserialize, Serialize};

/// The normal prior of the log-amplitude at the origin and of its growth rate, and the
/// scatter of one point about the fitted line (all natural log units, rates per s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExponentialPrior {
    pub log_theta_mean: f64,
    pub log_theta_sd: f64,
    pub beta_mean_per_s: f64,
    pub beta_sd_per_s: f64,
    /// sigma: one point's scatter about the line.
    pub noise_sd: f64,
}

/// Probability of failure before the point estimate of the remaining life.
pub const RUL_POINT_QUANTILE: f64 = 0.2;
/// Probability of failure before the lower bound of the remaining life.
pub const RUL_LOW_QUANTILE: f64 = 0.05;
/// Probability of failure before the upper bound.
pub const RUL_HIGH_QUANTILE: f64 = 0.95;

/// A remaining-life estimate [s]: `None` where the model does not reach the threshold
/// within [`MAX_HORIZON_S`] at that probability.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RulEstimate {
    pub rul_s: Option<f64>,
    pub low_s: Option<f64>,
    pub high_s: Option<f64>,
}

/// Farthest a remaining life is searched [s] (a year).
pub const MAX_HORIZON_S: f64 = 3.15e7;

/// The model: prior, offset phi, origin t0 and the sums of the points seen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExponentialDegradation {
    pub prior: ExponentialPrior,
    /// phi: the part of the signal that does not grow (same unit as the signal).
    pub phi: f64,
    /// t0 [s].
    pub origin_s: f64,
    n: f64,
    sum_t: f64,
    sum_tt: f64,
    sum_y: f64,
    sum_ty: f64,
}

/// Posterior mean and covariance of (ln theta, beta).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Posterior {
    pub mean: [f64; 2],
    pub cov: [[f64; 2]; 2],
}

impl ExponentialDegradation {
    pub fn new(prior: ExponentialPrior, phi: f64, origin_s: f64) -> Result<Self, TrendError> {
        let ok = |v: f64| v.is_finite();
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(prior.log_theta_mean)
            && ok(prior.beta_mean_per_s)
            && pos(prior.log_theta_sd)
            && pos(prior.beta_sd_per_s)
            && pos(prior.noise_sd)
            && ok(phi)
            && ok(origin_s))
        {
            return Err(TrendError::BadModel(format!(
                "prior {prior:?}, phi {phi}, origin {origin_s} s: means finite, deviations > 0"
            )));
        }
        Ok(ExponentialDegradation {
            prior,
            phi,
            origin_s,
            n: 0.0,
            sum_t: 0.0,
            sum_tt: 0.0,
            sum_y: 0.0,
            sum_ty: 0.0,
        })
    }

    /// Points taken so far.
    pub fn points(&self) -> usize {
        self.n as usize
    }

    /// Takes the signal `value` at `t_s`. A value at or below phi (no growing part) is
    /// an error: the caller decides what phi is.
    pub fn observe(&mut self, t_s: f64, value: f64) -> Result<(), TrendError> {
        let part = value - self.phi;
        if !(t_s.is_finite() && part.is_finite() && part > 0.0) {
            return Err(TrendError::BadIndicator(value));
        }
        let (t, y) = (t_s - self.origin_s, part.ln());
        self.n += 1.0;
        self.sum_t += t;
        self.sum_tt += t * t;
        self.sum_y += y;
        self.sum_ty += t * y;
        Ok(())
    }

    /// The posterior of (ln theta, beta).
    pub fn posterior(&self) -> Posterior {
        let p = &self.prior;
        let s2 = p.noise_sd * p.noise_sd;
        // precision = prior precision + X'X / s2; information = prior info + X'y / s2
        let (pa, pb) = (
            1.0 / (p.log_theta_sd * p.log_theta_sd),
            1.0 / (p.beta_sd_per_s * p.beta_sd_per_s),
        );
        let l00 = pa + self.n / s2;
        let l01 = self.sum_t / s2;
        let l11 = pb + self.sum_tt / s2;
        let i0 = pa * p.log_theta_mean + self.sum_y / s2;
        let i1 = pb * p.beta_mean_per_s + self.sum_ty / s2;
        let det = l00 * l11 - l01 * l01;
        let cov = [[l11 / det, -l01 / det], [-l01 / det, l00 / det]];
        Posterior {
            mean: [
                cov[0][0] * i0 + cov[0][1] * i1,
                cov[1][0] * i0 + cov[1][1] * i1,
            ],
            cov,
        }
    }

    /// P(the signal has reached `threshold` by `t_s`) under the current posterior.
    pub fn failure_probability(&self, t_s: f64, threshold: f64) -> f64 {
        let level = threshold - self.phi;
        if level <= 0.0 {
            return 1.0;
        }
        let post = self.posterior();
        let t = t_s - self.origin_s;
        let mean = post.mean[0] + post.mean[1] * t;
        let var = post.cov[0][0]
            + 2.0 * t * post.cov[0][1]
            + t * t * post.cov[1][1]
            + self.prior.noise_sd * self.prior.noise_sd;
        normal_cdf((mean - level.ln()) / var.max(1e-300).sqrt())
    }

    /// The remaining life from `now_s` to `threshold` (the quantiles of the time to
    /// threshold given survival to now: point, low, high). `step_s` is the resolution (the
    /// spacing of the points).
    pub fn rul(&self, now_s: f64, threshold: f64, step_s: f64) -> RulEstimate {
        let f_now = self.failure_probability(now_s, threshold);
        let conditional = |dt: f64| {
            let f = self.failure_probability(now_s + dt, threshold);
            if f_now >= 1.0 {
                1.0
            } else {
                ((f - f_now) / (1.0 - f_now)).max(0.0)
            }
        };
        let q = |p: f64| first_crossing(&conditional, p, step_s.max(1e-3));
        RulEstimate {
            rul_s: q(RUL_POINT_QUANTILE),
            low_s: q(RUL_LOW_QUANTILE),
            high_s: q(RUL_HIGH_QUANTILE),
        }
    }
}

/// Smallest dt in (0, MAX_HORIZON_S] with `cdf(dt) >= p`, to 1 % of `step`: doubling
/// steps find the first bracket, bisection closes it. `None` if none is found.
fn first_crossing(cdf: &dyn Fn(f64) -> f64, p: f64, step: f64) -> Option<f64> {
    if cdf(0.0) >= p {
        return Some(0.0);
    }
    let (mut lo, mut hi) = (0.0, step);
    while cdf(hi) < p {
        lo = hi;
        hi *= 2.0;
        if hi > MAX_HORIZON_S {
            return None;
        }
    }
    while hi - lo > 0.01 * step {
        let mid = 0.5 * (lo + hi);
        if cdf(mid) >= p {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(hi)
}

/// Standard normal CDF (erfc by the Numerical Recipes Chebyshev fit, |error| < 1.2e-7).
pub fn normal_cdf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn prior() -> ExponentialPrior {
        ExponentialPrior {
            log_theta_mean: 0.0,
            log_theta_sd: 1.0,
            beta_mean_per_s: 1e-3,
            beta_sd_per_s: 1e-3,
            noise_sd: 0.1,
        }
    }

    #[test]
    fn normal_cdf_known_values() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_cdf(1.959_964) - 0.975).abs() < 1e-6);
        assert!((normal_cdf(-1.0) - 0.158_655_25).abs() < 1e-6);
    }

    #[test]
    fn noise_free_exponential_growth_gives_the_true_crossing_time() {
        // S = exp(0.5 + 0.002 t): reaches e^5 at t = 2250 s
        let mut m = ExponentialDegradation::new(prior(), 0.0, 0.0).unwrap();
        for k in 0..100 {
            let t = 10.0 * k as f64;
            m.observe(t, (0.5 + 0.002 * t).exp()).unwrap();
        }
        let post = m.posterior();
        assert!((post.mean[1] - 0.002).abs() < 2e-5, "{post:?}");
        let r = m.rul(990.0, 5f64.exp(), 10.0);
        let rul = r.rul_s.unwrap();
        // the point estimate is an early quantile: a little before the true crossing
        assert!(rul < 1260.0 && rul > 1100.0, "{r:?}");
        assert!(r.low_s.unwrap() < rul && rul < r.high_s.unwrap());
    }

    #[test]
    fn a_flat_signal_has_no_finite_median_and_bad_inputs_are_errors() {
        let mut m = ExponentialDegradation::new(prior(), 0.0, 0.0).unwrap();
        for k in 0..500 {
            m.observe(10.0 * k as f64, 1.0).unwrap();
        }
        let r = m.rul(5000.0, 100.0, 10.0);
        assert!(r.rul_s.is_none() || r.rul_s.unwrap() > 1e6, "{r:?}");
        assert!(m.observe(1.0, 0.0).is_err());
        assert!(m.observe(f64::NAN, 1.0).is_err());
        let mut bad = prior();
        bad.noise_sd = 0.0;
        assert!(ExponentialDegradation::new(bad, 0.0, 0.0).is_err());
    }

    proptest! {
        #[test]
        fn quantiles_are_ordered(beta in 1e-4f64..1e-2, noise in 0.01f64..0.5, n in 3usize..60) {
            let mut p = prior();
            p.noise_sd = noise;
            let mut m = ExponentialDegradation::new(p, 0.0, 0.0).unwrap();
            for k in 0..n {
                let t = 10.0 * k as f64;
                let wiggle = if k % 2 == 0 { noise } else { -noise };
                m.observe(t, (beta * t + wiggle).exp()).unwrap();
            }
            let r = m.rul(10.0 * n as f64, 1e3, 10.0);
            if let (Some(l), Some(m), Some(h)) = (r.low_s, r.rul_s, r.high_s) {
                prop_assert!(l <= m + 1e-9 && m <= h + 1e-9, "{:?}", r);
            }
        }
    }
}
