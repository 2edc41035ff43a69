//! Resampling a block from constant time steps to constant shaft-angle steps
//! (computed order tracking) by band-limited interpolation: a Kaiser-windowed sinc,
//! tabulated once per thread as a polyphase table and read with linear interpolation
//! between its phases.
//!
//! The output rate in time, `samples_per_rev x speed`, should stay at or above the input
//! rate everywhere (see [`samples_per_rev_for`]): the kernel's cut-off is set by the
//! input rate, so the resampling then only interpolates and never aliases.

use super::{OrderTrackingError, SpeedProfile};
use crate::dsp::check_signal;
use std::cell::RefCell;
use std::f64::consts::PI;
use std::rc::Rc;

/// Kernel half-width in input samples.
const HALF_TAPS: usize = 16;
/// Table points per input sample.
const TABLE_STEPS: usize = 512;
/// Cut-off as a fraction of the input Nyquist frequency (the band above it is
/// attenuated: the transition band of the kernel).
const CUTOFF: f64 = 0.92;
/// Kaiser window shape (about 80 dB stop-band).
const KAISER_BETA: f64 = 8.0;

thread_local! {
    static KERNEL: RefCell<Option<Rc<Vec<f64>>>> = const { RefCell::new(None) };
}

/// A block resampled to constant angle steps.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleSamples {
    /// Samples at angles `start_rev + i / samples_per_rev`.
    pub samples: Vec<f64>,
    /// Samples per shaft revolution.
    pub samples_per_rev: f64,
    /// Shaft angle of the first sample [rev] (the profile's angle).
    pub start_rev: f64,
    /// Mean shaft speed over the resampled span [Hz].
    pub mean_shaft_hz: f64,
}

impl AngleSamples {
    /// The rate, in time, the resampled block would have at the mean speed [Hz]: read
    /// as a time signal at this rate, order k sits at k x `mean_shaft_hz`.
    pub fn rate_at_mean_speed_hz(&self) -> f64 {
        self.samples_per_rev * self.mean_shaft_hz
    }
}

/// Samples per revolution that keep the resampled block at or above the input rate
/// `fs` everywhere in [t0, t1] (fs / slowest speed), never below `min_per_rev`.
pub fn samples_per_rev_for(
    profile: &SpeedProfile,
    fs: f64,
    t0: f64,
    t1: f64,
    min_per_rev: f64,
) -> f64 {
    let (slowest, _) = profile.range_hz(t0, t1);
    (fs / slowest).max(min_per_rev)
}

/// Resample `signal` (sampled at `fs`, its first sample at time `t0_s` of `profile`) to
/// `samples_per_rev` samples per shaft turn: every angle step from the block's start to
/// its end, less 16 input samples at either end (where the kernel would reach outside
/// the block), so that no output sample is an edge effect.
pub fn resample_to_angle(
    signal: &[f64],
    fs: f64,
    t0_s: f64,
    profile: &SpeedProfile,
    samples_per_rev: f64,
) -> Result<AngleSamples, OrderTrackingError> {
    check_signal(signal, fs, 2 * HALF_TAPS)?;
    if !(samples_per_rev.is_finite() && samples_per_rev > 0.0) {
        return Err(OrderTrackingError::BadSamplesPerRev(samples_per_rev));
    }
    if !t0_s.is_finite() {
        return Err(OrderTrackingError::BadProfile(format!(
            "block start {t0_s} s"
        )));
    }
    let (a0, a1) = resampled_span_rev(signal.len(), fs, t0_s, profile);
    let count = ((a1 - a0) * samples_per_rev).floor() as usize + 1;
    if count < 2 * HALF_TAPS {
        return Err(OrderTrackingError::TooFewTurns {
            samples: count,
            need: 2 * HALF_TAPS,
        });
    }
    let kernel = kernel_table();
    let mut segment = 0;
    let positions: Vec<f64> = (0..count)
        .map(|i| {
            let t = profile.time_at_increasing_angle(a0 + i as f64 / samples_per_rev, &mut segment);
            (t - t0_s) * fs
        })
        .collect();
    let samples = interpolate_all(signal, &positions, &kernel);
    Ok(AngleSamples {
        samples,
        samples_per_rev,
        start_rev: a0,
        mean_shaft_hz: (a1 - a0) / (profile.time_at_angle(a1) - profile.time_at_angle(a0)),
    })
}

/// The shaft angles [rev] of the first and last step [`resample_to_angle`] gives a block
/// of `len` samples at `fs` whose first sample is at `t0_s` of `profile`: only where the
/// whole kernel lies inside the block, 16 samples off each end. The block then has
/// floor((a1 - a0) x samples_per_rev) + 1 steps.
pub fn resampled_span_rev(len: usize, fs: f64, t0_s: f64, profile: &SpeedProfile) -> (f64, f64) {
    let margin_s = HALF_TAPS as f64 / fs;
    let a0 = profile.angle_rev_at(t0_s + margin_s);
    let a1 = profile.angle_rev_at(t0_s + len.saturating_sub(1) as f64 / fs - margin_s);
    (a0, a1)
}

/// Taps of the kernel: input samples base - HALF_TAPS + 1 ..= base + HALF_TAPS.
const TAPS: usize = 2 * HALF_TAPS;

/// [`interpolate`] at each of `positions` (fractional input indices). Runs the AVX2 + FMA
/// build of the loop when the CPU has them (checked at run time).
fn interpolate_all(signal: &[f64], positions: &[f64], table: &[f64]) -> Vec<f64> {
    #[cfg(target_arch = "x86_64")]
    if crate::dsp::has_avx2_fma() {
        // SAFETY: the CPU has AVX2 and FMA, checked just above.
        return unsafe { interpolate_all_avx2_fma(signal, positions, table) };
    }
    positions
        .iter()
        .map(|&x| interpolate::<false>(signal, x, table))
        .collect()
}

/// [`interpolate_all`] compiled for AVX2 + FMA. Safety: the CPU must have both.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn interpolate_all_avx2_fma(signal: &[f64], positions: &[f64], table: &[f64]) -> Vec<f64> {
    positions
        .iter()
        .map(|&x| interpolate::<true>(signal, x, table))
        .collect()
}

/// The band-limited value of `signal` at fractional index `x` (samples outside the
/// block count as 0); `FMA` uses fused multiply-adds. The kernel is polyphase: row p
/// holds the 32 tap weights at the fraction p / TABLE_STEPS, and the weights at `x`'s
/// fraction are interpolated linearly between two rows (the same as interpolating the kernel between table points at each
/// tap's distance), so the taps are two contiguous rows and one contiguous run of input.
#[inline(always)]
fn interpolate<const FMA: bool>(signal: &[f64], x: f64, table: &[f64]) -> f64 {
    let madd = |a: f64, b: f64, c: f64| if FMA { a.mul_add(b, c) } else { a * b + c };
    let base = x.floor();
    let phase = (x - base) * TABLE_STEPS as f64;
    let p = (phase as usize).min(TABLE_STEPS - 1);
    let u = phase - p as f64;
    let (r0, r1) = (
        &table[p * TAPS..(p + 1) * TAPS],
        &table[(p + 1) * TAPS..(p + 2) * TAPS],
    );
    let first = base as i64 - HALF_TAPS as i64 + 1;
    if first >= 0 && first as usize + TAPS <= signal.len() {
        let s = &signal[first as usize..first as usize + TAPS];
        // four independent sums (a single running sum is one add's latency per tap)
        let mut acc = [0.0; 4];
        for ((x, a), b) in s
            .chunks_exact(4)
            .zip(r0.chunks_exact(4))
            .zip(r1.chunks_exact(4))
        {
            for l in 0..4 {
                acc[l] = madd(x[l], madd(u, b[l] - a[l], a[l]), acc[l]);
            }
        }
        return (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
    (0..TAPS)
        .filter_map(|m| {
            let j = usize::try_from(first + m as i64).ok()?;
            let x = signal.get(j)?;
            Some(x * (r0[m] + u * (r1[m] - r0[m])))
        })
        .sum()
}

/// The polyphase kernel: rows p = 0..=TABLE_STEPS (fraction p / TABLE_STEPS of a sample
/// past `base`), each the TAPS weights of samples base - HALF_TAPS + 1 ..= base + HALF_TAPS,
/// weight = Kaiser-windowed sinc at that sample's distance from the fractional position.
fn kernel_table() -> Rc<Vec<f64>> {
    KERNEL.with(|cell| {
        cell.borrow_mut()
            .get_or_insert_with(|| {
                let i0_beta = bessel_i0(KAISER_BETA);
                let weight = |d: f64| {
                    let r = d / HALF_TAPS as f64;
                    if r >= 1.0 {
                        return 0.0;
                    }
                    let window = bessel_i0(KAISER_BETA * (1.0 - r * r).sqrt()) / i0_beta;
                    let x = PI * CUTOFF * d;
                    let sinc = if d == 0.0 { 1.0 } else { x.sin() / x };
                    CUTOFF * sinc * window
                };
                Rc::new(
                    (0..=TABLE_STEPS)
                        .flat_map(|p| {
                            let frac = p as f64 / TABLE_STEPS as f64;
                            (0..TAPS).map(move |m| (m as f64 - (HALF_TAPS - 1) as f64 - frac).abs())
                        })
                        .map(weight)
                        .collect(),
                )
            })
            .clone()
    })
}

/// Modified Bessel function of the first kind, order 0 (power series; converges fast
/// for the arguments of a Kaiser window).
fn bessel_i0(x: f64) -> f64 {
    let (mut sum, mut term) = (1.0, 1.0);
    let q = 0.25 * x * x;
    for k in 1..50 {
        term *= q / (k * k) as f64;
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::TAU;

    #[test]
    fn the_portable_and_the_cpu_specific_builds_agree() {
        let x = crate::dsp::synthetic::white_noise(4000, 1.0, 11);
        let positions: Vec<f64> = (0..3000).map(|i| -20.0 + 1.3371 * i as f64).collect();
        let table = kernel_table();
        let fast = interpolate_all(&x, &positions, &table);
        for (&at, &v) in positions.iter().zip(&fast) {
            let portable = interpolate::<false>(&x, at, &table);
            assert!(
                (v - portable).abs() <= 1e-9 * portable.abs().max(1.0),
                "{at}"
            );
        }
    }

    #[test]
    fn constant_speed_resampling_reproduces_a_tone() {
        // 25 Hz shaft, 3.7 x order tone; 100 samples per turn at 2.5 kHz input: equal rates
        let (fs, shaft) = (2500.0, 25.0);
        let p = SpeedProfile::constant(shaft).unwrap();
        let x: Vec<f64> = (0..5000)
            .map(|i| (TAU * 3.7 * shaft * i as f64 / fs).sin())
            .collect();
        let r = resample_to_angle(&x, fs, 0.0, &p, 137.0).unwrap();
        assert!((r.mean_shaft_hz - shaft).abs() < 1e-12);
        for i in 0..r.samples.len() {
            let truth = (TAU * 3.7 * (r.start_rev + i as f64 / 137.0)).sin();
            assert!(
                (r.samples[i] - truth).abs() < 1e-3,
                "{i}: {} vs {truth}",
                r.samples[i]
            );
        }
    }

    #[test]
    fn a_chirp_of_one_order_becomes_a_pure_tone_in_angle() {
        // speed 10 -> 30 Hz in 2 s; the signal is sin(2 pi 4 angle): order 4
        let fs = 4000.0;
        let p = SpeedProfile::from_samples(&[0.0, 2.0], &[10.0, 30.0]).unwrap();
        let x: Vec<f64> = (0..8000)
            .map(|i| (TAU * 4.0 * p.angle_rev_at(i as f64 / fs)).sin())
            .collect();
        let spr = samples_per_rev_for(&p, fs, 0.0, 2.0, 16.0);
        assert!((spr - 400.0).abs() < 1e-9);
        let r = resample_to_angle(&x, fs, 0.0, &p, spr).unwrap();
        let err = (0..r.samples.len())
            .map(|i| (r.samples[i] - (TAU * 4.0 * (r.start_rev + i as f64 / spr)).sin()).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-3, "max error {err}");
    }

    #[test]
    fn bad_settings_are_errors() {
        let p = SpeedProfile::constant(10.0).unwrap();
        let x = vec![0.0; 1000];
        assert!(resample_to_angle(&x, 1000.0, 0.0, &p, 0.0).is_err());
        assert!(resample_to_angle(&x, 1000.0, f64::NAN, &p, 10.0).is_err());
        assert!(
            resample_to_angle(&x, 1000.0, 0.0, &p, 1.0).is_err(),
            "too few turns"
        );
        assert!(resample_to_angle(&x[..10], 1000.0, 0.0, &p, 100.0).is_err());
    }

    proptest! {
        #[test]
        fn band_limited_tones_survive_any_ramp(
            f0 in 5.0f64..40.0, f1 in 5.0f64..40.0, order in 1.0f64..12.0,
        ) {
            let fs = 2000.0;
            let p = SpeedProfile::from_samples(&[0.0, 1.0], &[f0, f1]).unwrap();
            let x: Vec<f64> = (0..2000)
                .map(|i| (TAU * order * p.angle_rev_at(i as f64 / fs)).cos())
                .collect();
            let spr = samples_per_rev_for(&p, fs, 0.0, 1.0, 8.0);
            let r = resample_to_angle(&x, fs, 0.0, &p, spr).unwrap();
            for i in 0..r.samples.len() {
                let truth = (TAU * order * (r.start_rev + i as f64 / spr)).cos();
                prop_assert!((r.samples[i] - truth).abs() < 2e-3);
            }
        }
    }
}
