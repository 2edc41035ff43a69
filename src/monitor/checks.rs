//! The input-quality checks: each vibration batch and each shaft-speed sample is
//! classified before it can reach a window, so that a bad message is dropped or flagged
//! and never poisons the monitor's state.

use super::inputs::{vibration_scale, SpeedUnit};
use super::problems::InputProblem;
use super::window::{BatchRejected, Continuity};

/// Limits on what a vibration batch may be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchLimits {
    /// Most samples in one batch (`max_batch_samples`).
    pub max_batch_samples: usize,
    /// Lowest usable sample rate [Hz].
    pub min_rate_hz: f64,
    /// Highest usable sample rate [Hz].
    pub max_rate_hz: f64,
}

impl Default for BatchLimits {
    fn default() -> Self {
        BatchLimits {
            max_batch_samples: 65_536,
            min_rate_hz: 100.0,
            max_rate_hz: 1.0e6,
        }
    }
}

/// A batch that passed the checks: samples in m/s^2, plus the warnings it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedBatch {
    /// The samples [m/s^2].
    pub samples: Vec<f64>,
    /// Problems that did not drop the batch (clipping, flat signal).
    pub flags: Vec<InputProblem>,
}

/// Checks a VibrationBatch's stamp, rate, unit and samples; `Err` means drop it.
pub fn check_vibration_batch(
    stamp_s: f64,
    rate_hz: f64,
    unit: &str,
    samples: &[f32],
    limits: &BatchLimits,
) -> Result<CheckedBatch, InputProblem> {
    let scale = vibration_scale(unit).map_err(|_| InputProblem::UnknownUnit(unit.to_string()))?;
    check_batch_shape(stamp_s, rate_hz, samples.len(), limits)?;
    check_samples(samples.iter().map(|&x| f64::from(x) * scale).collect())
}

/// Checks a batch of samples already in m/s^2 (e.g. assembled from IMU messages).
pub fn check_assembled_batch(
    stamp_s: f64,
    rate_hz: f64,
    samples: Vec<f64>,
    limits: &BatchLimits,
) -> Result<CheckedBatch, InputProblem> {
    check_batch_shape(stamp_s, rate_hz, samples.len(), limits)?;
    check_samples(samples)
}

fn check_batch_shape(
    stamp_s: f64,
    rate_hz: f64,
    len: usize,
    limits: &BatchLimits,
) -> Result<(), InputProblem> {
    if !stamp_s.is_finite() {
        return Err(InputProblem::BadStamp(stamp_s));
    }
    if !(rate_hz.is_finite() && (limits.min_rate_hz..=limits.max_rate_hz).contains(&rate_hz)) {
        return Err(InputProblem::BadRate {
            rate_hz,
            min_hz: limits.min_rate_hz,
            max_hz: limits.max_rate_hz,
        });
    }
    if len == 0 {
        return Err(InputProblem::EmptyBatch);
    }
    if len > limits.max_batch_samples {
        return Err(InputProblem::BatchTooLarge {
            len,
            limit: limits.max_batch_samples,
        });
    }
    Ok(())
}

/// Shortest flat run at the peak that counts as clipping.
const CLIP_MIN_RUN: usize = 3;
/// Fewest samples in such runs before a batch is flagged.
const CLIP_MIN_SAMPLES: usize = 5;

fn check_samples(samples: Vec<f64>) -> Result<CheckedBatch, InputProblem> {
    let bad = samples.iter().filter(|x| !x.is_finite()).count();
    if bad > 0 {
        return Err(InputProblem::NonFinite { count: bad });
    }
    let mut flags = Vec::new();
    let first = samples.first().copied().unwrap_or(0.0);
    if samples.len() >= 16 && samples.iter().all(|&x| x == first) {
        flags.push(InputProblem::Flatline {
            samples: samples.len(),
            value_m_s2: first,
        });
    } else if let Some(level) = clipping_level(&samples) {
        flags.push(level);
    }
    Ok(CheckedBatch { samples, flags })
}

/// Flat-topped runs at the largest |x|: a saturated sensor or ADC.
fn clipping_level(samples: &[f64]) -> Option<InputProblem> {
    let peak = samples.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if peak <= 0.0 {
        return None;
    }
    let at_peak = |x: f64| x.abs() >= peak * (1.0 - 1e-9);
    let (mut clipped, mut run) = (0, 0);
    for &x in samples.iter().chain(std::iter::once(&0.0)) {
        if at_peak(x) {
            run += 1;
        } else {
            if run >= CLIP_MIN_RUN {
                clipped += run;
            }
            run = 0;
        }
    }
    (clipped >= CLIP_MIN_SAMPLES).then_some(InputProblem::Clipped {
        samples: clipped,
        level_m_s2: peak,
    })
}

/// What the rolling window said about a batch's place in the stream, as a problem
/// (`None`: it simply continued or started the stream).
pub fn continuity_problem(
    result: &Result<Continuity, BatchRejected>,
    rate_hz: f64,
) -> Option<InputProblem> {
    match result {
        // a bridged hole: the dropped batch was counted where it was dropped
        Ok(Continuity::Continuous | Continuity::Started | Continuity::Bridged(_)) => None,
        Ok(Continuity::Gap(gap_s)) => Some(InputProblem::Gap { gap_s: *gap_s }),
        Ok(Continuity::RateChanged(from_hz)) => Some(InputProblem::RateChanged {
            from_hz: *from_hz,
            to_hz: rate_hz,
        }),
        Err(BatchRejected::Duplicate { stamp_s }) => {
            Some(InputProblem::DuplicateStamp { stamp_s: *stamp_s })
        }
        Err(BatchRejected::OutOfOrder {
            stamp_s,
            expected_s,
        }) => Some(InputProblem::OutOfOrderStamp {
            stamp_s: *stamp_s,
            expected_s: *expected_s,
        }),
        Err(BatchRejected::BadRate(r)) => Some(InputProblem::BadRate {
            rate_hz: *r,
            min_hz: 0.0,
            max_hz: f64::INFINITY,
        }),
        Err(BatchRejected::Empty) => Some(InputProblem::EmptyBatch),
    }
}

/// Limits on the shaft speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedLimits {
    /// Highest plausible speed [r/min].
    pub max_rpm: f64,
    /// A change larger than this between two samples is held until confirmed [r/min].
    pub max_jump_rpm: f64,
}

impl Default for SpeedLimits {
    fn default() -> Self {
        SpeedLimits {
            max_rpm: 100_000.0,
            max_jump_rpm: 600.0,
        }
    }
}

/// A speed sample the filter accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct AcceptedSpeed {
    /// The speed [r/min].
    pub rpm: f64,
    /// `Some(SpeedZero)` when the shaft is stopped (accepted, no analysis).
    pub flag: Option<InputProblem>,
}

/// Checks the shaft-speed samples of one input: refuses NaN, negative and absurd values;
/// a jump larger than `max_jump_rpm` is held until the next sample confirms it (a
/// single spike never reaches the analysis, a real step costs one sample).
#[derive(Debug, Clone, Copy, Default)]
pub struct SpeedFilter {
    accepted_rpm: Option<f64>,
    held_rpm: Option<f64>,
}

impl SpeedFilter {
    /// Checks `value` given in `unit`.
    pub fn check(
        &mut self,
        value: f64,
        unit: SpeedUnit,
        limits: &SpeedLimits,
    ) -> Result<AcceptedSpeed, InputProblem> {
        if !value.is_finite() {
            return Err(InputProblem::SpeedNotFinite(value));
        }
        if value < 0.0 {
            return Err(InputProblem::SpeedNegative(value));
        }
        let rpm = unit
            .to_rpm(value)
            .map_err(|_| InputProblem::SpeedNotFinite(value))?;
        if rpm > limits.max_rpm {
            return Err(InputProblem::SpeedTooHigh {
                rpm,
                max_rpm: limits.max_rpm,
            });
        }
        let close = |a: f64, b: f64| (a - b).abs() <= limits.max_jump_rpm;
        let held = self.held_rpm.take();
        match self.accepted_rpm {
            Some(last) if !close(last, rpm) && !held.is_some_and(|h| close(h, rpm)) => {
                self.held_rpm = Some(rpm);
                return Err(InputProblem::SpeedJump {
                    from_rpm: last,
                    to_rpm: rpm,
                });
            }
            _ => {}
        }
        self.accepted_rpm = Some(rpm);
        Ok(AcceptedSpeed {
            rpm,
            flag: (rpm == 0.0).then_some(InputProblem::SpeedZero),
        })
    }

    /// The last accepted speed [r/min].
    pub fn rpm(&self) -> Option<f64> {
        self.accepted_rpm
    }
}

#[cfg(test)]
mod tests;
