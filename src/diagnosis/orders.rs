//! The diagnosis in orders, for a block whose speed varies: the block is resampled to
//! constant shaft-angle steps ([`crate::dsp::order_tracking`]) and then read, unchanged,
//! by [`analyze`] as a block at the mean speed: sample i is taken as time i / (spr x
//! mean speed), so order k sits at k x mean speed on its axis and every fault line, a
//! constant order, stays in its bin. The family search, slip range and decision are the
//! constant-speed ones.
//!
//! The samples per turn are fs / slowest speed in the block: the resampled block is at or
//! above the input rate everywhere (interpolation only, no aliasing), and its rate at the
//! mean speed, `Diagnosis::fs_hz`, is fs x mean / slowest. Levels (velocity RMS, ISO zone)
//! are those of the resampled block: for the speed variations order tracking is meant for
//! (tens of percent in a window) they differ little from the time block's.

use super::config::{AnalysisConfig, Unit};
use super::{analyze, Diagnosis, DiagnosisError, Expectation};
use crate::bearing::Bearing;
use crate::dsp::fft::fast_len_at_least;
use crate::dsp::order_tracking::{
    resample_to_angle, resampled_span_rev, samples_per_rev_for, SpeedProfile,
};

/// Diagnose `samples` (rate `fs`, first sample at time `t0_s` of `profile`) in orders.
/// The returned diagnosis reports the mean shaft speed of the block and the rate of the
/// resampled block at that speed (rounded up to whole Hz).
#[allow(clippy::too_many_arguments)]
pub fn analyze_order_tracked(
    samples: &[f64],
    fs: f64,
    t0_s: f64,
    profile: &SpeedProfile,
    unit: Unit,
    bearing: &Bearing,
    config: &AnalysisConfig,
    expectation: Option<&Expectation>,
) -> Result<Diagnosis, DiagnosisError> {
    let block = resample_for_orders(samples, fs, t0_s, profile)?;
    analyze(
        &block.samples,
        block.rate_hz,
        unit,
        block.mean_shaft_hz,
        bearing,
        config,
        expectation,
    )
}

/// A block resampled to constant shaft angle, to be read as a time block at its mean speed.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderBlock {
    /// Samples at constant angle steps.
    pub samples: Vec<f64>,
    /// Their rate in time at the mean speed (whole Hz) [Hz].
    pub rate_hz: f64,
    /// Mean shaft speed of the block [Hz].
    pub mean_shaft_hz: f64,
}

/// `samples` (rate `fs`, first sample at time `t0_s` of `profile`) resampled to constant
/// shaft angle at fs / slowest speed samples per turn, as [`analyze_order_tracked`] reads
/// them (the monitor hands the same block to the evidence of its hops).
pub fn resample_for_orders(
    samples: &[f64],
    fs: f64,
    t0_s: f64,
    profile: &SpeedProfile,
) -> Result<OrderBlock, DiagnosisError> {
    crate::dsp::check_signal(samples, fs, 2)?;
    let t1_s = t0_s + (samples.len() - 1) as f64 / fs;
    // the rate at the mean speed, a whole number of Hz (as recorded rates are: the band
    // edges derived from it then stay inside Nyquist), at or above fs x mean / slowest
    let mean_hz = profile.mean_hz(t0_s, t1_s);
    let spr = samples_per_rev_for(profile, fs, t0_s, t1_s, 1.0);
    // As many angle steps over the block's span as the next fast FFT length (at most
    // 2.4 % more: a little more oversampling, the same span and order resolution): the
    // step count follows the speed profile, and a length with a large prime factor cost
    // a slower FFT (1.3x for the chain) and a plan of its own, cached for good.
    let (a0, a1) = resampled_span_rev(samples.len(), fs, t0_s, profile);
    let span_rev = a1 - a0;
    let steps = (span_rev * spr).floor() as usize + 1;
    let fast = fast_len_at_least(steps);
    let spr = spr.max((fast as f64 - 0.5) / span_rev);
    let rate_hz = (spr * mean_hz).ceil();
    let mut angle = resample_to_angle(samples, fs, t0_s, profile, rate_hz / mean_hz)?;
    // the rate's rounding up to whole Hz adds a step or two: the newest `fast` are kept
    let keep = fast.min(angle.samples.len());
    angle.samples.drain(..angle.samples.len() - keep);
    Ok(OrderBlock {
        samples: angle.samples,
        rate_hz,
        mean_shaft_hz: mean_hz,
    })
}

/// True when the speed over [t0, t1] varies by more than `max_variation` (relative:
/// (max - min) / mean): the block should then be analysed in orders.
pub fn needs_order_tracking(
    profile: &SpeedProfile,
    t0_s: f64,
    t1_s: f64,
    max_variation: f64,
) -> bool {
    profile.variation(t0_s, t1_s) > max_variation
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp(from_hz: f64, to_hz: f64) -> SpeedProfile {
        let times: Vec<f64> = (0..=20).map(|i| 0.05 * i as f64).collect();
        let speeds: Vec<f64> = times
            .iter()
            .map(|t| from_hz + (to_hz - from_hz) * t)
            .collect();
        SpeedProfile::from_samples(&times, &speeds).unwrap()
    }

    #[test]
    fn order_blocks_have_a_fast_fft_length_over_the_whole_span() {
        let fs = 25_600.0;
        let samples: Vec<f64> = (0..25_600).map(|i| (i as f64 * 0.37).sin()).collect();
        for (from, to) in [(30.0, 30.0), (29.9, 30.1), (10.0, 12.0), (28.0, 30.0)] {
            let profile = ramp(from, to);
            let block = resample_for_orders(&samples, fs, 0.0, &profile).unwrap();
            let n = block.samples.len();
            assert_eq!(fast_len_at_least(n), n, "{from}-{to} Hz: {n} samples");
            // the steps of the span, and never fewer than the input's rate asks for
            let (a0, a1) = resampled_span_rev(samples.len(), fs, 0.0, &profile);
            let least = ((a1 - a0) * fs / from.min(to)).floor() as usize + 1;
            assert!(
                n >= least && n <= least + least / 40,
                "{from}-{to} Hz: {n} vs {least}"
            );
            assert_eq!(block.rate_hz.fract(), 0.0);
            assert!(n >= 25_600, "{from}-{to} Hz: {n} samples");
        }
        // 100 drifts from 0 to 10 % in a window: a handful of lengths (FFT plans), not 100
        let mut seen: Vec<usize> = (0..100)
            .map(|k| {
                let profile = ramp(30.0, 30.0 * (1.0 + 0.001 * k as f64));
                resample_for_orders(&samples, fs, 0.0, &profile)
                    .unwrap()
                    .samples
                    .len()
            })
            .collect();
        seen.sort_unstable();
        seen.dedup();
        assert!(seen.len() <= 6, "{seen:?}");
    }
}
