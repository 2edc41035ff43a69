//! Random cage slip: the cage speed wanders about its kinematic value.
//!
//! The kinematic frequencies assume rolling without slip. Real balls slip: the cage
//! runs up to 1-2 % slow and its speed wanders with load and lubrication, so the time
//! between two impacts on a defect varies randomly by about 1 % (Randall & Antoni 2011,
//! "Rolling element bearing diagnostics - a tutorial"). That randomness is what makes a
//! bearing fault's vibration cyclo-stationary rather than periodic: its high harmonics
//! smear, and cepstral pre-whitening, which removes discrete spectral lines, leaves the
//! impacts in. A model without it makes perfectly periodic impacts, which pre-whitening
//! removes along with every other discrete tone.
//!
//! [`CageSlipJitter`] is an Ornstein-Uhlenbeck process for the cage slip (cage speed /
//! kinematic cage speed): mean 1, a given RMS deviation and correlation time, sampled
//! exactly at any step. Seeded: the same seed gives the same slip history.

use rand::rngs::Xoshiro256PlusPlus;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

use super::error::ModelError;

/// Largest slip deviation drawn, as a multiple of the RMS (keeps the slip physical).
const CLAMP_SIGMAS: f64 = 4.0;

/// The cage slip as an Ornstein-Uhlenbeck process about 1.
#[derive(Debug, Clone, PartialEq)]
pub struct CageSlipJitter {
    /// RMS deviation of the slip from 1 (0.01: 1 % of the cage speed).
    pub rms: f64,
    /// Correlation time of the deviation [s].
    pub correlation_s: f64,
    deviation: f64,
    rng: Xoshiro256PlusPlus,
}

impl CageSlipJitter {
    /// A process with RMS deviation `rms` (0 ..= 0.1) and correlation time
    /// `correlation_s` (> 0 s), started at a draw from its stationary distribution.
    pub fn new(rms: f64, correlation_s: f64, seed: u64) -> Result<CageSlipJitter, ModelError> {
        let mut jitter = CageSlipJitter {
            rms: 0.0,
            correlation_s: 1.0,
            deviation: 0.0,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
        };
        jitter.set(rms, correlation_s)?;
        let z: f64 = StandardNormal.sample(&mut jitter.rng);
        jitter.deviation = rms * z.clamp(-CLAMP_SIGMAS, CLAMP_SIGMAS);
        Ok(jitter)
    }

    /// Change the RMS and the correlation time (the current deviation is kept).
    pub fn set(&mut self, rms: f64, correlation_s: f64) -> Result<(), ModelError> {
        if !(0.0..=0.1).contains(&rms) {
            return Err(ModelError::InvalidParameter {
                name: "cage_slip_jitter",
                requirement: "0 ..= 0.1 (RMS deviation of the cage slip)",
                value: rms,
            });
        }
        if !(correlation_s.is_finite() && correlation_s > 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "cage_slip_correlation_s",
                requirement: "finite and > 0 s",
                value: correlation_s,
            });
        }
        self.rms = rms;
        self.correlation_s = correlation_s;
        Ok(())
    }

    /// The slip `dt_s` later: x' = x exp(-dt / tau) + rms sqrt(1 - exp(-2 dt / tau)) N(0, 1),
    /// exact for any step; returned as 1 + x, x within +-4 RMS.
    pub fn advance(&mut self, dt_s: f64) -> f64 {
        let decay = (-dt_s.max(0.0) / self.correlation_s).exp();
        let z: f64 = StandardNormal.sample(&mut self.rng);
        let x = self.deviation * decay + self.rms * (1.0 - decay * decay).sqrt() * z;
        let limit = CLAMP_SIGMAS * self.rms;
        self.deviation = x.clamp(-limit, limit);
        1.0 + self.deviation
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_correlation_are_those_asked_for() {
        let (rms, tau, dt) = (0.01, 0.05, 0.005);
        let mut j = CageSlipJitter::new(rms, tau, 7).unwrap();
        let x: Vec<f64> = (0..200_000).map(|_| j.advance(dt) - 1.0).collect();
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        assert!(mean.abs() < 1e-3, "mean {mean}");
        assert!((var.sqrt() / rms - 1.0).abs() < 0.05, "rms {}", var.sqrt());
        // lag-one autocorrelation exp(-dt / tau)
        let lag = 10;
        let c = x
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / (n - lag as f64)
            / var;
        let expected = (-(lag as f64) * dt / tau).exp();
        assert!(
            (c - expected).abs() < 0.03,
            "autocorrelation {c} vs {expected}"
        );
        assert!(x.iter().all(|v| v.abs() <= 4.0 * rms + 1e-15));
    }

    #[test]
    fn same_seed_same_history_and_bad_values_refused() {
        let mut a = CageSlipJitter::new(0.01, 0.05, 3).unwrap();
        let mut b = CageSlipJitter::new(0.01, 0.05, 3).unwrap();
        for _ in 0..100 {
            assert_eq!(a.advance(0.005), b.advance(0.005));
        }
        let mut zero = CageSlipJitter::new(0.0, 0.05, 3).unwrap();
        assert_eq!(zero.advance(0.005), 1.0);
        assert!(CageSlipJitter::new(0.2, 0.05, 1).is_err());
        assert!(CageSlipJitter::new(-0.01, 0.05, 1).is_err());
        assert!(CageSlipJitter::new(0.01, 0.0, 1).is_err());
        assert!(CageSlipJitter::new(0.01, f64::NAN, 1).is_err());
    }
}
