//! What the trend engine is told ([`TrendSettings`]): counts in points, times in s,
//! accelerations in m/s^2. docs/trends.md says why each default.

use super::TrendError;
use crate::monitor::alarm::Hysteresis;
use serde::{Deserialize, Serialize};

/// Everything the engine is told. Times in s, accelerations in m/s^2, rates per s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrendSettings {
    /// Nominal time between points (the RUL's resolution) [s].
    pub spacing_s: f64,
    pub smoothing_points: usize,
    pub baseline_min_points: usize,
    pub baseline_max_points: usize,
    pub alert_health_index: f64,
    pub danger_rms_ratio: f64,
    pub danger_horizon_s: f64,
    /// Probability of failure within `danger_horizon_s` that makes an alert a danger.
    pub danger_probability: f64,
    /// Points the model must have seen since the alert before it can call a danger (its
    /// prior alone is the population's, not this bearing's).
    pub danger_min_model_points: usize,
    /// The model calls a danger only once the window peak is within this factor of the
    /// failure threshold: an exponential extrapolated over more is a guess.
    pub danger_extrapolation_ratio: f64,
    pub raise_points: u32,
    pub clear_points: u32,
    /// The failure threshold on the peak acceleration [m/s^2].
    pub failure_peak_m_s2: f64,
    /// The population's median life at this bearing's condition [s] ([`super::life`]).
    pub prior_life_s: f64,
    /// The scatter of the population's lives: standard deviation of ln(life).
    pub prior_life_spread: f64,
    /// Points of health index a sustained departure is judged over (their median).
    pub sustained_points: usize,
    /// The median health index over `sustained_points` that, once the bearing is as old
    /// as `danger_min_life_quantile` of the population got, makes a danger.
    pub sustained_health_index: f64,
    /// The fraction of the population failed by the age from which a sustained departure
    /// alone is a danger (before it, only a near failure of the bearing's own trend).
    pub danger_min_life_quantile: f64,
    /// Prior of the peak's log-growth rate once degradation is seen [1/s]: mean, sd.
    pub onset_growth_per_s: (f64, f64),
    /// Smallest scatter of one point about the model's line (natural log units).
    pub min_model_noise: f64,
}

impl TrendSettings {
    /// Defaults for a run to failure watched at one point every `spacing_s`, failing at
    /// `failure_peak_m_s2`. The counts are in points; docs/trends.md says why each.
    pub fn new(spacing_s: f64, failure_peak_m_s2: f64) -> TrendSettings {
        TrendSettings {
            spacing_s,
            smoothing_points: 5,
            baseline_min_points: 30,
            baseline_max_points: 180,
            alert_health_index: 4.0,
            danger_rms_ratio: 4.0,
            danger_horizon_s: 1800.0,
            danger_probability: 0.5,
            danger_min_model_points: 30,
            danger_extrapolation_ratio: 4.0,
            raise_points: 3,
            clear_points: 30,
            failure_peak_m_s2,
            prior_life_s: 8500.0,
            prior_life_spread: 0.2,
            sustained_points: 30,
            sustained_health_index: 2.0,
            danger_min_life_quantile: 0.1,
            onset_growth_per_s: (1e-3, 1e-3),
            min_model_noise: 0.2,
        }
    }

    pub(super) fn check(&self) -> Result<(), TrendError> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        let ok = pos(self.spacing_s)
            && self.smoothing_points >= 1
            && self.baseline_min_points >= 3
            && self.baseline_max_points >= self.baseline_min_points
            && pos(self.alert_health_index)
            && pos(self.danger_rms_ratio)
            && pos(self.danger_horizon_s)
            && self.danger_probability > 0.0
            && self.danger_probability < 1.0
            && self.danger_extrapolation_ratio >= 1.0
            && pos(self.failure_peak_m_s2)
            && pos(self.prior_life_s)
            && pos(self.prior_life_spread)
            && self.sustained_points >= 1
            && pos(self.sustained_health_index)
            && self.danger_min_life_quantile > 0.0
            && self.danger_min_life_quantile < 1.0
            && self.onset_growth_per_s.0.is_finite()
            && pos(self.onset_growth_per_s.1)
            && pos(self.min_model_noise);
        if ok {
            Ok(())
        } else {
            Err(TrendError::BadSettings(format!("{self:?}")))
        }
    }

    pub(super) fn hysteresis(&self) -> Hysteresis {
        Hysteresis {
            raise_hops: self.raise_points,
            clear_hops: self.clear_points,
        }
    }
}
