//! The trend engine of one channel: indicators in, one trend point out (health index,
//! alarm stage, remaining useful life with bounds), its whole state a plain value that
//! can be stored and resumed ([`EngineState`]).
//!
//! Per point:
//! 1. each indicator is smoothed by the median of the last [`TrendSettings::smoothing_points`]
//!    points (an isolated shock, which a run to failure shows in bursts that settle,
//!    moves no median of five);
//! 2. the baseline is learned from the smoothed points while the stage is `ok`: usable
//!    after `baseline_min_points`, re-learned at each healthy point until
//!    `baseline_max_points`, then frozen (so a run-in that settles within the first
//!    minutes is outvoted, and a slow degradation is never learned as healthy);
//! 3. z-scores -> health index ([`super::health`]) -> the point's verdict: `alert` when
//!    the health index reaches `alert_health_index`; `danger` when, on top, failure is
//!    near: the RMS stands `danger_rms_ratio` x its baseline, or the model, fitted to at
//!    least `danger_min_model_points` since the alert and with the peak within
//!    `danger_extrapolation_ratio` of the threshold, gives `danger_probability` of
//!    failure within `danger_horizon_s`; or, once the bearing is as old as the first
//!    `danger_min_life_quantile` of the population got, a sustained departure: the
//!    median health index of the last `sustained_points` at `sustained_health_index`
//!    (alert or not). The verdict goes through the stage latch (raise after
//!    `raise_points`, clear after `clear_points`);
//! 4. the remaining life: the population's ([`super::life`]: a lognormal life of median
//!    `prior_life_s` at this condition, conditioned on survival to this age); from the
//!    danger on, the earlier of that and the exponential model fitted to the smoothed
//!    window peak since the alert ([`super::degradation`]).

use super::baseline::{median, Baseline};
use super::degradation::{ExponentialDegradation, ExponentialPrior, RulEstimate};
use super::health::health_index;
use super::indicators::{Indicators, INDICATOR_COUNT};
use super::life::LifePrior;
use super::settings::TrendSettings;
use super::stages::{AlarmStage, StageLatch};
use super::TrendError;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Index of the RMS in [`Indicators::values`].
const RMS: usize = 0;

/// One trend point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrendPoint {
    /// Time from the first point [s].
    pub t_s: f64,
    pub indicators: Indicators,
    /// The smoothed indicator values the baseline judges ([`Indicators::values`] order).
    pub smoothed: [f64; INDICATOR_COUNT],
    /// Robust z-scores (`None` until the baseline is learned).
    pub z: Option<[f64; INDICATOR_COUNT]>,
    pub health_index: Option<f64>,
    pub alarm: AlarmStage,
    pub rul: RulEstimate,
}

/// The engine's state: what must survive a restart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EngineState {
    pub last_t_s: Option<f64>,
    /// The last points' indicator values (smoothing window).
    pub recent: VecDeque<[f64; INDICATOR_COUNT]>,
    /// The last points' window peaks [m/s^2] (smoothing window).
    pub recent_peaks: VecDeque<f64>,
    /// Healthy points the baseline is learned from (until frozen).
    pub learning: Vec<[f64; INDICATOR_COUNT]>,
    /// Their smoothed window peaks [m/s^2].
    pub learning_peaks: Vec<f64>,
    pub baseline: Option<Baseline>,
    /// The baseline's median window peak [m/s^2].
    pub baseline_peak_m_s2: Option<f64>,
    pub baseline_frozen: bool,
    pub stage: AlarmStage,
    /// The stage the latch is counting towards and its points so far.
    pub pending: Option<(AlarmStage, u32)>,
    /// The degradation model since the alert, if any.
    pub model: Option<ExponentialDegradation>,
    /// The last health indices (at most `sustained_points`; none before the baseline).
    /// Absent from states stored before it existed: refilled within `sustained_points`.
    #[serde(default)]
    pub recent_health: VecDeque<f64>,
}

/// The trend engine of one channel.
#[derive(Debug, Clone)]
pub struct TrendEngine {
    settings: TrendSettings,
    state: EngineState,
    latch: StageLatch,
}

impl TrendEngine {
    pub fn new(settings: TrendSettings) -> Result<TrendEngine, TrendError> {
        settings.check()?;
        Ok(TrendEngine {
            latch: StageLatch::new(settings.hysteresis()),
            settings,
            state: EngineState {
                last_t_s: None,
                recent: VecDeque::new(),
                recent_peaks: VecDeque::new(),
                learning: Vec::new(),
                learning_peaks: Vec::new(),
                baseline: None,
                baseline_peak_m_s2: None,
                baseline_frozen: false,
                stage: AlarmStage::Ok,
                pending: None,
                model: None,
                recent_health: VecDeque::new(),
            },
        })
    }

    /// An engine resumed from a stored state: it continues exactly as the engine that
    /// stored it would have.
    pub fn resume(settings: TrendSettings, state: EngineState) -> Result<TrendEngine, TrendError> {
        settings.check()?;
        Ok(TrendEngine {
            latch: StageLatch::resumed(state.stage, state.pending, settings.hysteresis()),
            settings,
            state,
        })
    }

    pub fn settings(&self) -> &TrendSettings {
        &self.settings
    }

    pub fn state(&self) -> &EngineState {
        &self.state
    }

    /// Takes the indicators of the point at `t_s` (after the previous one).
    pub fn push(&mut self, t_s: f64, indicators: &Indicators) -> Result<TrendPoint, TrendError> {
        let values = indicators.values();
        if let Some(&bad) = values.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
            return Err(TrendError::BadIndicator(bad));
        }
        if let Some(previous_s) = self.state.last_t_s {
            if t_s.partial_cmp(&previous_s) != Some(std::cmp::Ordering::Greater) {
                return Err(TrendError::TimeNotIncreasing { t_s, previous_s });
            }
        }
        let s = self.settings;
        let st = &mut self.state;
        st.last_t_s = Some(t_s);
        st.recent.push_back(values);
        st.recent_peaks.push_back(indicators.peak_m_s2);
        while st.recent.len() > s.smoothing_points {
            st.recent.pop_front();
        }
        while st.recent_peaks.len() > s.smoothing_points {
            st.recent_peaks.pop_front();
        }
        let peak = median(&mut st.recent_peaks.iter().copied().collect::<Vec<_>>());
        let smoothed: [f64; INDICATOR_COUNT] = std::array::from_fn(|i| {
            let mut column: Vec<f64> = st.recent.iter().map(|v| v[i]).collect();
            median(&mut column)
        });

        let z = match &st.baseline {
            Some(b) => Some(b.z_scores(&smoothed)?),
            None => None,
        };
        let hi = z.as_ref().map(health_index);
        let alerting = hi.is_some_and(|h| h >= s.alert_health_index);
        // learn while healthy
        if !st.baseline_frozen && st.stage == AlarmStage::Ok && !alerting {
            st.learning.push(smoothed);
            st.learning_peaks.push(peak);
            if st.learning.len() >= s.baseline_min_points {
                st.baseline = Some(Baseline::learn(&st.learning)?);
                st.baseline_peak_m_s2 = Some(median(&mut st.learning_peaks.clone()));
            }
            if st.learning.len() >= s.baseline_max_points {
                st.baseline_frozen = true;
                st.learning = Vec::new();
                st.learning_peaks = Vec::new();
            }
        }

        // the model follows the smoothed peak from the alert on
        if let Some(model) = &mut st.model {
            model.observe(t_s, peak)?;
        }
        if let Some(h) = hi.filter(|h| h.is_finite()) {
            st.recent_health.push_back(h);
            while st.recent_health.len() > s.sustained_points {
                st.recent_health.pop_front();
            }
        }
        let life = LifePrior::new(s.prior_life_s, s.prior_life_spread)?;
        let sustained = st.recent_health.len() >= s.sustained_points
            && t_s >= life.age_at(s.danger_min_life_quantile)
            && median(&mut st.recent_health.iter().copied().collect::<Vec<_>>())
                >= s.sustained_health_index;
        let danger = sustained
            || (alerting && {
                let rms_ratio = st
                    .baseline
                    .as_ref()
                    .map_or(0.0, |b| smoothed[RMS] / b.level(RMS));
                let near = st.model.as_ref().is_some_and(|m| {
                    m.points() >= s.danger_min_model_points
                        && peak * s.danger_extrapolation_ratio >= s.failure_peak_m_s2
                        && m.failure_probability(t_s + s.danger_horizon_s, s.failure_peak_m_s2)
                            >= s.danger_probability
                });
                rms_ratio >= s.danger_rms_ratio || near
            });
        let seen = if danger {
            AlarmStage::Danger
        } else if alerting {
            AlarmStage::Alert
        } else {
            AlarmStage::Ok
        };
        let before = st.stage;
        st.stage = self.latch.update(seen);
        st.pending = self.latch.pending();
        if before == AlarmStage::Ok && st.stage > AlarmStage::Ok {
            let noise = s.min_model_noise;
            let prior = ExponentialPrior {
                log_theta_mean: peak.ln(),
                log_theta_sd: noise,
                beta_mean_per_s: s.onset_growth_per_s.0,
                beta_sd_per_s: s.onset_growth_per_s.1,
                noise_sd: noise,
            };
            let mut model = ExponentialDegradation::new(prior, 0.0, t_s)?;
            model.observe(t_s, peak)?;
            st.model = Some(model);
        } else if st.stage == AlarmStage::Ok {
            st.model = None;
        }

        // the population's estimate at this age, and the bearing's own trend once
        // failure is near: the earlier of the two, quantile by quantile
        let population = life.rul(t_s);
        let rul = match &st.model {
            Some(m) if st.stage == AlarmStage::Danger => {
                earlier(population, m.rul(t_s, s.failure_peak_m_s2, s.spacing_s))
            }
            _ => population,
        };
        Ok(TrendPoint {
            t_s,
            indicators: *indicators,
            smoothed,
            z,
            health_index: hi,
            alarm: st.stage,
            rul,
        })
    }
}

/// Quantile by quantile, the earlier of two estimates (`None` is never).
fn earlier(a: RulEstimate, b: RulEstimate) -> RulEstimate {
    let min = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    RulEstimate {
        rul_s: min(a.rul_s, b.rul_s),
        low_s: min(a.low_s, b.low_s),
        high_s: min(a.high_s, b.high_s),
    }
}

#[cfg(test)]
#[path = "engine_tests.rs"]
mod tests;
