//! The healthy baseline of each indicator, learned over the first points of a life:
//! the median and the scaled median absolute deviation (MAD) of the indicator's
//! logarithm, so that the baseline is a level and a relative scatter, and a few
//! impulsive bursts among the first points move neither (breakdown point 50 %).
//!
//! Why logarithms: the indicators are positive and grow by factors (an RMS that
//! doubles has changed as much at 1 g as at 10 mg), and their scatter on a healthy
//! machine is proportional to their level.

use super::indicators::INDICATOR_COUNT;
use super::TrendError;
use serde::{Deserialize, Serialize};

/// 1 / Phi^-1(3/4): the MAD of a normal sample times this estimates its sigma.
pub const MAD_TO_SIGMA: f64 = 1.4826;

/// Smallest relative scatter a baseline is given (in natural log units: 5 %): an
/// indicator steadier than that on a healthy machine (the velocity of a constant-speed
/// rig) would otherwise call a few per cent of drift significant.
pub const MIN_LOG_SCATTER: f64 = 0.05;

/// Level and scatter of each indicator while healthy, in natural log units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Baseline {
    /// Median of ln(indicator).
    pub log_median: [f64; INDICATOR_COUNT],
    /// max(1.4826 x MAD of ln(indicator), [`MIN_LOG_SCATTER`]).
    pub log_scatter: [f64; INDICATOR_COUNT],
    /// Points it was learned from.
    pub points: usize,
}

impl Baseline {
    /// The baseline of `points` (each the indicator values of one point). Needs at least
    /// 3 points with every value finite and > 0.
    pub fn learn(points: &[[f64; INDICATOR_COUNT]]) -> Result<Baseline, TrendError> {
        if points.len() < 3 {
            return Err(TrendError::TooFewBaselinePoints {
                got: points.len(),
                need: 3,
            });
        }
        let mut log_median = [0.0; INDICATOR_COUNT];
        let mut log_scatter = [0.0; INDICATOR_COUNT];
        for i in 0..INDICATOR_COUNT {
            let mut logs = Vec::with_capacity(points.len());
            for p in points {
                logs.push(positive_log(p[i])?);
            }
            let m = median(&mut logs);
            let mut deviations: Vec<f64> = logs.iter().map(|v| (v - m).abs()).collect();
            log_median[i] = m;
            log_scatter[i] = (MAD_TO_SIGMA * median(&mut deviations)).max(MIN_LOG_SCATTER);
        }
        Ok(Baseline {
            log_median,
            log_scatter,
            points: points.len(),
        })
    }

    /// Robust z-scores of one point: (ln x - median) / scatter, per indicator.
    pub fn z_scores(
        &self,
        values: &[f64; INDICATOR_COUNT],
    ) -> Result<[f64; INDICATOR_COUNT], TrendError> {
        let mut z = [0.0; INDICATOR_COUNT];
        for i in 0..INDICATOR_COUNT {
            z[i] = (positive_log(values[i])? - self.log_median[i]) / self.log_scatter[i];
        }
        Ok(z)
    }

    /// The baseline level of indicator `i` (its median, in the indicator's unit).
    pub fn level(&self, i: usize) -> f64 {
        self.log_median.get(i).map_or(f64::NAN, |m| m.exp())
    }

    /// The band `level x exp(+-k scatter)` of indicator `i`.
    pub fn band(&self, i: usize, k: f64) -> (f64, f64) {
        match (self.log_median.get(i), self.log_scatter.get(i)) {
            (Some(m), Some(s)) => ((m - k * s).exp(), (m + k * s).exp()),
            _ => (f64::NAN, f64::NAN),
        }
    }
}

/// ln x of a finite, positive indicator value.
fn positive_log(x: f64) -> Result<f64, TrendError> {
    if x.is_finite() && x > 0.0 {
        Ok(x.ln())
    } else {
        Err(TrendError::BadIndicator(x))
    }
}

/// Median of finite values (sorted in place; the mean of the two middle ones for an
/// even count). NaN for an empty slice.
pub fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn point(v: f64) -> [f64; INDICATOR_COUNT] {
        [v; INDICATOR_COUNT]
    }

    #[test]
    fn a_few_bursts_move_neither_level_nor_scatter() {
        let mut pts: Vec<_> = (0..60)
            .map(|k| point(1.0 + 0.01 * (k % 7) as f64))
            .collect();
        let clean = Baseline::learn(&pts).unwrap();
        for p in pts.iter_mut().step_by(10) {
            *p = point(50.0);
        }
        let burst = Baseline::learn(&pts).unwrap();
        assert!((clean.level(0) - burst.level(0)).abs() < 0.02);
        assert_eq!(
            burst.log_scatter[0],
            MIN_LOG_SCATTER.max(burst.log_scatter[0])
        );
        assert!(burst.log_scatter[0] < 0.1);
        let z = burst.z_scores(&point(2.0)).unwrap();
        assert!(z[0] > 10.0, "{z:?}");
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(Baseline::learn(&[point(1.0); 2]).is_err());
        assert!(Baseline::learn(&[point(1.0), point(0.0), point(1.0)]).is_err());
        let b = Baseline::learn(&[point(1.0); 3]).unwrap();
        assert!(b.z_scores(&point(f64::NAN)).is_err());
        assert!(median(&mut []).is_nan());
        assert_eq!(median(&mut [3.0, 1.0, 2.0, 10.0]), 2.5);
    }

    proptest! {
        #[test]
        fn z_scores_do_not_depend_on_the_unit(scale in 1e-3f64..1e3, seed in 0u64..1000) {
            let pts: Vec<_> = (0..30)
                .map(|k| point(1.0 + ((k as u64 * 2654435761 + seed) % 97) as f64 / 100.0))
                .collect();
            let scaled: Vec<_> = pts.iter().map(|p| p.map(|v| v * scale)).collect();
            let a = Baseline::learn(&pts).unwrap();
            let b = Baseline::learn(&scaled).unwrap();
            let za = a.z_scores(&point(3.0)).unwrap();
            let zb = b.z_scores(&point(3.0 * scale)).unwrap();
            prop_assert!((za[0] - zb[0]).abs() < 1e-6);
            prop_assert!(a.log_scatter.iter().all(|s| *s >= MIN_LOG_SCATTER));
        }
    }
}
