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

/// A periodic impulse train (one impulse every 1 / `rate_hz` s) exciting a decaying
/// resonance at `resonance_hz` with damping ratio `damping`: each impulse adds
/// `amplitude * exp(-zeta w t) sin(w_d t)`. Bearing-fault-like test signal.
pub fn impulse_train_resonance(
    n: usize,
    fs: f64,
    rate_hz: f64,
    resonance_hz: f64,
    damping: f64,
    amplitude: f64,
) -> Vec<f64> {
    let mut out = vec![0.0; n];
    if !(fs > 0.0 && rate_hz > 0.0 && resonance_hz > 0.0) {
        return out;
    }
    let w = TAU * resonance_hz;
    let wd = w * (1.0 - damping * damping).max(0.0).sqrt();
    let decay = damping * w;
    // ring until the envelope is below 1e-6 of its start
    let ring = ((13.8 / decay.max(1e-9)) * fs).min(n as f64) as usize;
    let period = fs / rate_hz;
    let mut start = 0.0_f64;
    while (start as usize) < n {
        let i0 = start.round() as usize;
        for (j, v) in out.iter_mut().skip(i0).take(ring).enumerate() {
            let t = j as f64 / fs;
            *v += amplitude * (-decay * t).exp() * (wd * t).sin();
        }
        start += period;
    }
    out
}

/// Element-wise sum of signals (the length of the shortest).
pub fn sum(parts: &[&[f64]]) -> Vec<f64> {
    let n = parts.iter().map(|p| p.len()).min().unwrap_or(0);
    (0..n).map(|i| parts.iter().map(|p| p[i]).sum()).collect()
}
