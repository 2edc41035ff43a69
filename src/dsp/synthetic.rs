//! Synthetic test signals with known answers, for tests and benchmarks of the chain:
//! seeded white noise, tones, and a periodic impulse train ringing a structural
//! resonance (the textbook localised bearing fault).

use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use std::f64::consts::TAU;

/// `n` samples of zero-mean Gaussian white noise of standard deviation `sigma`,
/// reproducible from `seed`.
pub fn white_noise(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(seed);
    match Normal::new(0.0, sigma.abs()) {
        Ok(normal) => (0..n).map(|_| normal.sample(&mut rng)).collect(),
        Err(_) => vec![0.0; n],
    }
}

/// `n` samples of `amplitude * cos(2 pi hz t + phase)` at rate `fs`.
pub fn tone(n: usize, fs: f64, hz: f64, amplitude: f64, phase: f64) -> Vec<f64> {
    (0..n)
        .map(|i| amplitude * (TAU * hz * i as f64 / fs + phase).cos())
        .collect()
}

/// A bearing-fault-like test signal: impulses every 1 / `rate_hz` s, each ringing a
/// decaying structural resonance (`amplitude * exp(-zeta w t) sin(w_d t)`). Impulse
/// times are exact (not rounded to samples: rounding leaves periodic timing patterns,
/// i.e. spurious envelope lines) and may be displaced by a Gaussian jitter, as the
/// slip of real rolling elements does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpulseTrain {
    /// Impulse rate [Hz].
    pub rate_hz: f64,
    /// Resonance excited by each impulse [Hz].
    pub resonance_hz: f64,
    /// Damping ratio of the resonance (0 < zeta < 1).
    pub damping: f64,
    /// Peak amplitude of one impulse response.
    pub amplitude: f64,
    /// Standard deviation of each impulse's displacement, as a fraction of the period
    /// (0 = strictly periodic; 0.005 is a typical ball slip).
    pub jitter: f64,
    /// Seed of the jitter.
    pub seed: u64,
}

impl ImpulseTrain {
    /// `n` samples at rate `fs` (all zero for a non-positive rate or resonance).
    pub fn samples(&self, n: usize, fs: f64) -> Vec<f64> {
        let mut out = vec![0.0; n];
        if !(fs > 0.0 && self.rate_hz > 0.0 && self.resonance_hz > 0.0) {
            return out;
        }
        let w = TAU * self.resonance_hz;
        let wd = w * (1.0 - self.damping * self.damping).max(0.0).sqrt();
        let decay = self.damping * w;
        // ring until the envelope is below 1e-6 of its start
        let ring = ((13.8 / decay.max(1e-9)) * fs).min(n as f64) as usize;
        let count = (n as f64 / fs * self.rate_hz) as usize + 2;
        let jitter = if self.jitter > 0.0 {
            white_noise(count, self.jitter / self.rate_hz, self.seed)
        } else {
            vec![0.0; count]
        };
        for (k, dt) in jitter.iter().enumerate() {
            let tk = (k as f64 / self.rate_hz + dt).max(0.0);
            // first sample at or after the impulse (an impulse on a sample, up to
            // rounding, starts there)
            let i0 = (tk * fs - 1e-9).ceil().max(0.0) as usize;
            for (i, v) in out.iter_mut().enumerate().skip(i0).take(ring) {
                let t = i as f64 / fs - tk;
                *v += self.amplitude * (-decay * t).exp() * (wd * t).sin();
            }
        }
        out
    }
}

/// A strictly periodic [`ImpulseTrain`] (no jitter) of `n` samples at `fs`.
pub fn impulse_train_resonance(
    n: usize,
    fs: f64,
    rate_hz: f64,
    resonance_hz: f64,
    damping: f64,
    amplitude: f64,
) -> Vec<f64> {
    ImpulseTrain {
        rate_hz,
        resonance_hz,
        damping,
        amplitude,
        jitter: 0.0,
        seed: 0,
    }
    .samples(n, fs)
}

/// Element-wise sum of signals (the length of the shortest).
pub fn sum(parts: &[&[f64]]) -> Vec<f64> {
    let n = parts.iter().map(|p| p.len()).min().unwrap_or(0);
    (0..n).map(|i| parts.iter().map(|p| p[i]).sum()).collect()
}

#[cfg(test)]
mod tests {
    use super::ImpulseTrain;

    fn train(jitter: f64, seed: u64) -> Vec<f64> {
        ImpulseTrain {
            rate_hz: 100.0,
            resonance_hz: 2_000.0,
            damping: 0.05,
            amplitude: 1.0,
            jitter,
            seed,
        }
        .samples(12_000, 12_000.0)
    }

    #[test]
    fn a_train_without_jitter_is_periodic_and_jitter_is_seeded() {
        let x = train(0.0, 0);
        // 120 samples per period at 12 kHz: the steady part repeats exactly
        for i in 1_200..2_400 {
            assert!((x[i + 120] - x[i]).abs() < 1e-12, "sample {i}");
        }
        assert!(x.iter().any(|v| v.abs() > 0.5));
        let (a, b, c) = (train(0.005, 7), train(0.005, 7), train(0.005, 8));
        assert_eq!(a, b);
        assert_ne!(a, c);
        let max_diff = (1_200..2_400)
            .map(|i| (a[i + 120] - a[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            max_diff > 1e-3,
            "jitter left the train periodic ({max_diff})"
        );
    }
}
