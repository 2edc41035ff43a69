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
//!    failure within `danger_horizon_s`; the verdict goes through the stage latch
//!    (raise after `raise_points`, clear after `clear_points`);
//! 4. the remaining life: the population prior (the growth a typical life of
//!    `prior_life_s` needs to take the baseline peak to the failure threshold,
//!    conditioned on survival so far); from the alert on, the earlier of that and the
//!    exponential model fitted to the smoothed window peak since the alert
//!    ([`super::degradation`]).

use super::baseline::{median, Baseline};
use super::degradation::{ExponentialDegradation, ExponentialPrior, RulEstimate};
use super::health::health_index;
use super::indicators::{Indicators, INDICATOR_COUNT};
use super::stages::{AlarmStage, StageLatch};
use super::TrendError;
use crate::monitor::alarm::Hysteresis;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Index of the RMS in [`Indicators::values`].
const RMS: usize = 0;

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
    /// The typical life the prior expects [s].
    pub prior_life_s: f64,
    /// Relative standard deviation of the prior's growth rate.
    pub prior_life_spread: f64,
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
            prior_life_s: 8340.0,
            prior_life_spread: 0.5,
            onset_growth_per_s: (1e-3, 1e-3),
            min_model_noise: 0.2,
        }
    }

    fn check(&self) -> Result<(), TrendError> {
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
            && self.onset_growth_per_s.0.is_finite()
            && pos(self.onset_growth_per_s.1)
            && pos(self.min_model_noise);
        if ok {
            Ok(())
        } else {
            Err(TrendError::BadSettings(format!("{self:?}")))
        }
    }

    fn hysteresis(&self) -> Hysteresis {
        Hysteresis {
            raise_hops: self.raise_points,
            clear_hops: self.clear_points,
        }
    }
}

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
        let danger = alerting && {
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
        };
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

        // the population's estimate at this age, and the bearing's own trend once it
        // degrades: the earlier of the two, quantile by quantile
        let level = st.baseline_peak_m_s2.unwrap_or(peak);
        let population = healthy_prior(&s, level)?.rul(t_s, s.failure_peak_m_s2, s.spacing_s);
        let rul = match &st.model {
            Some(m) => earlier(population, m.rul(t_s, s.failure_peak_m_s2, s.spacing_s)),
            None => population,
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

/// The population prior of a healthy bearing: its peak grows from `peak` at t = 0 to the
/// failure threshold in `prior_life_s`, the growth rate spread by `prior_life_spread`.
fn healthy_prior(s: &TrendSettings, peak: f64) -> Result<ExponentialDegradation, TrendError> {
    let rise = (s.failure_peak_m_s2 / peak).ln().max(0.1);
    let beta = rise / s.prior_life_s;
    let prior = ExponentialPrior {
        log_theta_mean: peak.ln(),
        log_theta_sd: s.min_model_noise,
        beta_mean_per_s: beta,
        beta_sd_per_s: s.prior_life_spread * beta,
        noise_sd: s.min_model_noise,
    };
    ExponentialDegradation::new(prior, 0.0, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A synthetic life: healthy indicators with a deterministic 3 % wobble, a shock
    /// every 37th point, and from `onset_s` on an exponential growth of every level
    /// (the peak reaching `fail` at `end_s`).
    fn life(spacing: f64, onset_s: f64, end_s: f64, fail: f64) -> Vec<(f64, Indicators)> {
        let growth = (fail / 10.0).ln() / (end_s - onset_s);
        let n = (end_s / spacing) as usize + 1;
        (0..n)
            .map(|k| {
                let t = k as f64 * spacing;
                let wobble = 1.0 + 0.03 * ((k * 7919) % 13) as f64 / 13.0;
                let g = if t > onset_s {
                    (growth * (t - onset_s)).exp()
                } else {
                    1.0
                };
                let shock = if k % 37 == 36 { 5.0 } else { 1.0 };
                let ind = Indicators {
                    rms_m_s2: 3.0 * wobble * g,
                    peak_m_s2: 10.0 * wobble * g * shock,
                    block_peak_m_s2: 8.0 * wobble * g,
                    crest_factor: 3.3 * wobble * shock,
                    kurtosis: 3.0 * wobble * shock * shock,
                    velocity_rms_m_s: 1e-3 * wobble * g,
                    high_frequency_rms_m_s2: 1.0 * wobble * g,
                    demodulation_rms_m_s2: 0.5 * wobble * g,
                    family_lines_m2_s4: None,
                };
                (t, ind)
            })
            .collect()
    }

    fn settings() -> TrendSettings {
        TrendSettings::new(10.0, 196.133)
    }

    #[test]
    fn a_degrading_life_alerts_then_dangers_and_the_rul_closes_on_the_truth() {
        let (onset, end) = (6000.0, 8000.0);
        let mut e = TrendEngine::new(settings()).unwrap();
        let points: Vec<TrendPoint> = life(10.0, onset, end, 196.133)
            .iter()
            .map(|(t, ind)| e.push(*t, ind).unwrap())
            .collect();
        let first = |s| points.iter().find(|p| p.alarm >= s).map(|p| p.t_s);
        let alert = first(AlarmStage::Alert).expect("an alert");
        let danger = first(AlarmStage::Danger).expect("a danger");
        // no alarm from the healthy part, its shocks included
        assert!(
            alert > onset && danger >= alert && danger < end,
            "{alert} {danger}"
        );
        assert!(points[100].health_index.unwrap().abs() < 4.0);
        // late in the life the estimate is within a factor 2 of the truth and early
        let p = points.iter().find(|p| p.t_s >= 7500.0).unwrap();
        let rul = p.rul.rul_s.unwrap();
        assert!(
            rul > 0.4 * (end - p.t_s) && rul < 1.5 * (end - p.t_s),
            "{p:?}"
        );
        assert!(p.rul.low_s.unwrap() <= rul && rul <= p.rul.high_s.unwrap_or(f64::INFINITY));
        // healthy: the prior's estimate, finite and shrinking as the bearing ages
        let (a, b) = (
            points[60].rul.rul_s.unwrap(),
            points[300].rul.rul_s.unwrap(),
        );
        assert!(a.is_finite() && b.is_finite() && b < a, "{a} {b}");
    }

    #[test]
    fn bad_points_are_errors_not_panics() {
        let mut e = TrendEngine::new(settings()).unwrap();
        let (t, ind) = life(10.0, 1000.0, 2000.0, 196.133)[0];
        e.push(t, &ind).unwrap();
        assert!(matches!(
            e.push(t, &ind),
            Err(TrendError::TimeNotIncreasing { .. })
        ));
        let mut bad = ind;
        bad.kurtosis = f64::NAN;
        assert!(e.push(t + 10.0, &bad).is_err());
        let mut s = settings();
        s.baseline_max_points = 1;
        assert!(TrendEngine::new(s).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]
        #[test]
        fn a_resumed_engine_continues_exactly(split in 1usize..700) {
            let points = life(10.0, 5000.0, 7000.0, 196.133);
            let mut whole = TrendEngine::new(settings()).unwrap();
            let expected: Vec<TrendPoint> = points.iter().map(|(t, i)| whole.push(*t, i).unwrap()).collect();
            let mut first = TrendEngine::new(settings()).unwrap();
            for (t, i) in &points[..split] {
                first.push(*t, i).unwrap();
            }
            // through JSON, as a store would keep it
            let stored = serde_json::to_string(first.state()).unwrap();
            let state: EngineState = serde_json::from_str(&stored).unwrap();
            let mut resumed = TrendEngine::resume(settings(), state).unwrap();
            for (k, (t, i)) in points.iter().enumerate().skip(split) {
                let p = resumed.push(*t, i).unwrap();
                prop_assert_eq!(p.alarm, expected[k].alarm, "point {}", k);
                prop_assert_eq!(p.health_index, expected[k].health_index);
                prop_assert_eq!(p.rul, expected[k].rul);
            }
        }
    }
}
