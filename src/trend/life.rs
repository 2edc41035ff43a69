//! The population's life: what a bearing's age says about its remaining life before its
//! own vibration says anything.
//!
//! - [`LifePrior`]: a lognormal life (median, log-scatter) for the bearing's operating
//!   condition, the remaining life conditioned on survival to the present age, and the
//!   probability of failing within a horizon;
//! - [`rating_life_factor`]: how the life scales with load and speed, from the basic
//!   rating life L10 = (C / P)^3 10^6 revolutions of a ball bearing (ISO 281): the
//!   seconds a life of 10^6 (C / P)^3 revolutions lasts at `rpm`; a life learned at one
//!   condition is carried to another in that ratio;
//! - [`challenge_accuracy`], [`challenge_optimal`]: the PHM 2012 challenge's accuracy of
//!   an estimate and the estimate that maximises its expectation over a distribution.
//!
//! Why an estimate that maximises the expected accuracy and not a fixed quantile: the
//! challenge's accuracy halves at 5 % late and at 20 % early, in relative error, a loss
//! that is not linear in the error; for a new bearing's lognormal life the best estimate
//! is close to the 20 % quantile, but the remaining life of an aged bearing (conditioned
//! on its survival) is skewed, and its 20 % quantile far too early (spread 0.2, age 0.8 x
//! the median: 1030 s against 2160 s, expected accuracy 0.16 against 0.21).

use super::degradation::{normal_cdf, RulEstimate, RUL_HIGH_QUANTILE, RUL_LOW_QUANTILE};
use super::TrendError;
use serde::{Deserialize, Serialize};

/// Exponent of the basic rating life of ball bearings (ISO 281: 3; roller bearings 10/3).
pub const BALL_LIFE_EXPONENT: f64 = 3.0;

/// Probabilities at which a distribution is read for [`challenge_optimal`].
const QUANTILES: usize = 64;

/// The seconds 10^6 (C / P)^3 revolutions last at `rpm`: the basic rating life's
/// dependence on load and speed (the constant that makes it a life is learned from runs).
pub fn rating_life_factor(dynamic_rating_n: f64, load_n: f64, rpm: f64) -> f64 {
    (dynamic_rating_n / load_n).powf(BALL_LIFE_EXPONENT) * 1e6 / (rpm / 60.0)
}

/// The PHM 2012 challenge's accuracy: Er = 100 (true - estimated) / true,
/// A = exp(-ln(0.5) Er / 5) for Er <= 0 (late), exp(+ln(0.5) Er / 20) for Er > 0 (early).
/// 0 where the truth is not > 0 or the estimate not finite.
pub fn challenge_accuracy(true_s: f64, estimate_s: f64) -> f64 {
    if !(true_s > 0.0 && estimate_s.is_finite()) {
        return 0.0;
    }
    let er = 100.0 * (true_s - estimate_s) / true_s;
    let ln_half = 0.5f64.ln();
    if er <= 0.0 {
        (-ln_half * er / 5.0).exp()
    } else {
        (ln_half * er / 20.0).exp()
    }
}

/// Of `outcomes` (equally likely values of the truth, each > 0), the one whose expected
/// challenge accuracy over all of them is largest. `None` if there is none > 0.
pub fn challenge_optimal(outcomes: &[f64]) -> Option<f64> {
    let mut best: Option<(f64, f64)> = None;
    for &candidate in outcomes.iter().filter(|v| **v > 0.0 && v.is_finite()) {
        let expected: f64 = outcomes
            .iter()
            .map(|&t| challenge_accuracy(t, candidate))
            .sum();
        if best.is_none_or(|(e, _)| expected > e) {
            best = Some((expected, candidate));
        }
    }
    best.map(|(_, c)| c)
}

/// A lognormal life: ln(life) ~ N(ln median, ln_sd^2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LifePrior {
    pub median_s: f64,
    pub ln_sd: f64,
}

impl LifePrior {
    pub fn new(median_s: f64, ln_sd: f64) -> Result<LifePrior, TrendError> {
        if !(median_s.is_finite() && median_s > 0.0 && ln_sd.is_finite() && ln_sd > 0.0) {
            return Err(TrendError::BadModel(format!(
                "life prior: median {median_s} s and log-scatter {ln_sd} must be finite and > 0"
            )));
        }
        Ok(LifePrior { median_s, ln_sd })
    }

    /// P(life <= t).
    pub fn cdf(&self, t_s: f64) -> f64 {
        if t_s <= 0.0 {
            return 0.0;
        }
        normal_cdf((t_s / self.median_s).ln() / self.ln_sd)
    }

    /// The age by which a fraction `p` of the population has failed.
    pub fn age_at(&self, p: f64) -> f64 {
        self.median_s * (self.ln_sd * normal_quantile(p)).exp()
    }

    /// P(failure within `horizon_s` | survived to `age_s`).
    pub fn failure_within(&self, age_s: f64, horizon_s: f64) -> f64 {
        let now = self.survival(age_s);
        if now <= 0.0 {
            return 1.0;
        }
        (1.0 - self.survival(age_s + horizon_s) / now).clamp(0.0, 1.0)
    }

    /// P(life > t), accurate far into the upper tail (a bearing past every life the
    /// prior expects still has a conditional remaining life).
    pub fn survival(&self, t_s: f64) -> f64 {
        if t_s <= 0.0 {
            return 1.0;
        }
        normal_cdf(-(t_s / self.median_s).ln() / self.ln_sd)
    }

    /// The `q` quantile of the remaining life at `age_s` given survival to it: the age
    /// whose survival is (1 - q) x the survival to `age_s`, minus `age_s` (read from the
    /// upper tail, so it stays > 0 however old the bearing).
    pub fn residual_quantile(&self, age_s: f64, q: f64) -> f64 {
        let s = ((1.0 - q) * self.survival(age_s)).max(f64::MIN_POSITIVE);
        let age = self.median_s * (-self.ln_sd * normal_quantile(s)).exp();
        (age - age_s.max(0.0)).max(0.0)
    }

    /// The remaining life at `age_s`: the estimate with the largest expected challenge
    /// accuracy ([`challenge_optimal`], held within the bounds), bounds the 5 and 95 %
    /// quantiles.
    pub fn rul(&self, age_s: f64) -> RulEstimate {
        let outcomes: Vec<f64> = (0..QUANTILES)
            .map(|i| self.residual_quantile(age_s, (i as f64 + 0.5) / QUANTILES as f64))
            .collect();
        let low = self.residual_quantile(age_s, RUL_LOW_QUANTILE);
        let high = self.residual_quantile(age_s, RUL_HIGH_QUANTILE);
        RulEstimate {
            rul_s: Some(challenge_optimal(&outcomes).map_or(low, |v| v.clamp(low, high))),
            low_s: Some(low),
            high_s: Some(high),
        }
    }
}

/// The standard normal quantile (Acklam's rational approximation, relative error
/// < 1.2e-9), for p in (0, 1); +-infinity at the ends.
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    if p.is_nan() {
        return f64::NAN;
    }
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.024_25 {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - 0.024_25 {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_rating_life_scales_with_load_cubed_and_inverse_speed() {
        let a = rating_life_factor(4000.0, 4000.0, 1800.0);
        assert!((a - 1e6 / 30.0).abs() < 1e-6);
        let b = rating_life_factor(4000.0, 5000.0, 1500.0);
        assert!((b / a - 0.8f64.powi(3) * 1800.0 / 1500.0).abs() < 1e-12);
    }

    #[test]
    fn the_accuracy_halves_at_5_percent_late_and_20_percent_early() {
        assert!((challenge_accuracy(1000.0, 1000.0) - 1.0).abs() < 1e-12);
        assert!((challenge_accuracy(1000.0, 1050.0) - 0.5).abs() < 1e-12);
        assert!((challenge_accuracy(1000.0, 800.0) - 0.5).abs() < 1e-12);
        assert_eq!(challenge_accuracy(0.0, 1.0), 0.0);
        assert_eq!(challenge_accuracy(1.0, f64::NAN), 0.0);
    }

    #[test]
    fn the_optimal_estimate_leans_early_and_more_so_when_the_spread_is_wide() {
        // a narrow spread: near the median, a little early
        let narrow = LifePrior::new(10_000.0, 0.02)
            .unwrap()
            .rul(0.0)
            .rul_s
            .unwrap();
        assert!(narrow < 10_000.0 && narrow > 9_500.0, "{narrow}");
        // a wide one: an early quantile, well below the median
        let wide = LifePrior::new(10_000.0, 0.5)
            .unwrap()
            .rul(0.0)
            .rul_s
            .unwrap();
        assert!(wide < 0.8 * 10_000.0 && wide < narrow - 1500.0, "{wide}");
        // it beats the fixed rules where they are worst: the median of a wide spread (late
        // too often), the 20 % quantile of an aged bearing's remaining life (skewed by the
        // survival: far too early)
        let expected = |p: &LifePrior, age: f64, estimate: f64| {
            (0..QUANTILES)
                .map(|i| (i as f64 + 0.5) / QUANTILES as f64)
                .map(|q| challenge_accuracy(p.residual_quantile(age, q), estimate))
                .sum::<f64>()
                / QUANTILES as f64
        };
        let w = LifePrior::new(10_000.0, 0.5).unwrap();
        let best = w.rul(0.0).rul_s.unwrap();
        assert!(expected(&w, 0.0, best) > expected(&w, 0.0, 10_000.0) + 0.02);
        let p = LifePrior::new(10_000.0, 0.2).unwrap();
        let (best, q20) = (
            p.rul(8000.0).rul_s.unwrap(),
            p.residual_quantile(8000.0, 0.2),
        );
        assert!(best > 1.5 * q20, "{best} {q20}");
        assert!(expected(&p, 8000.0, best) > expected(&p, 8000.0, q20) + 0.03);
        assert_eq!(challenge_optimal(&[]), None);
        assert_eq!(challenge_optimal(&[5.0]), Some(5.0));
    }

    #[test]
    fn survival_shortens_the_remaining_life_and_raises_the_hazard() {
        let p = LifePrior::new(8000.0, 0.2).unwrap();
        let (young, old) = (p.rul(1000.0), p.rul(7000.0));
        assert!(old.rul_s.unwrap() < young.rul_s.unwrap());
        assert!(young.rul_s.unwrap() > 6000.0 && young.rul_s.unwrap() < 7500.0);
        assert!(p.failure_within(1000.0, 1800.0) < 1e-6);
        assert!(p.failure_within(8000.0, 1800.0) > 0.5);
        assert!((p.age_at(0.5) - 8000.0).abs() < 1e-6);
        assert!(LifePrior::new(0.0, 0.2).is_err() && LifePrior::new(1.0, 0.0).is_err());
        // past every life the prior knows: a short but finite remaining life
        let r = p.rul(50_000.0);
        assert!(r.rul_s.is_some_and(|v| v.is_finite() && v > 0.0), "{r:?}");
    }

    proptest! {
        #[test]
        fn the_quantile_inverts_the_cdf(p in 1e-9f64..(1.0 - 1e-9)) {
            let x = normal_quantile(p);
            prop_assert!((normal_cdf(x) - p).abs() < 3e-7);
        }

        #[test]
        fn bounds_hold_the_estimate(age in 0.0f64..20_000.0, sd in 0.05f64..1.0) {
            let r = LifePrior::new(8000.0, sd).unwrap().rul(age);
            let (l, m, h) = (r.low_s.unwrap(), r.rul_s.unwrap(), r.high_s.unwrap());
            prop_assert!(l <= m + 1e-6 && m <= h + 1e-6, "{:?}", r);
        }
    }
}
