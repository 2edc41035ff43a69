//! Kinematic bearing fault frequencies (outer race fixed, inner race at shaft speed).

use super::Bearing;
use serde::Serialize;

/// Fault frequencies as multiples of the shaft frequency ("orders").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FaultOrders {
    /// Cage (fundamental train) order, FTF / f_r.
    pub ftf: f64,
    /// Ball pass order, outer race, BPFO / f_r.
    pub bpfo: f64,
    /// Ball pass order, inner race, BPFI / f_r.
    pub bpfi: f64,
    /// Ball spin order, BSF / f_r (ball faults show 2 x BSF).
    pub bsf: f64,
}

/// Fault frequencies in Hz at one shaft speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FaultFrequencies {
    /// Shaft frequency f_r [Hz].
    pub shaft_hz: f64,
    pub ftf_hz: f64,
    pub bpfo_hz: f64,
    pub bpfi_hz: f64,
    pub bsf_hz: f64,
}

impl FaultOrders {
    /// The orders of a bearing (independent of speed).
    pub fn of(bearing: &Bearing) -> FaultOrders {
        let gamma = bearing.gamma();
        let nb = f64::from(bearing.balls);
        let ratio = bearing.pitch_diameter_m / bearing.ball_diameter_m;
        FaultOrders {
            ftf: 0.5 * (1.0 - gamma),
            bpfo: 0.5 * nb * (1.0 - gamma),
            bpfi: 0.5 * nb * (1.0 + gamma),
            bsf: 0.5 * ratio * (1.0 - gamma * gamma),
        }
    }

    /// Scale the orders to a shaft frequency.
    pub fn at(&self, shaft_hz: f64) -> FaultFrequencies {
        FaultFrequencies {
            shaft_hz,
            ftf_hz: self.ftf * shaft_hz,
            bpfo_hz: self.bpfo * shaft_hz,
            bpfi_hz: self.bpfi * shaft_hz,
            bsf_hz: self.bsf * shaft_hz,
        }
    }
}

/// BPFI, BPFO, BSF and FTF of `bearing` at `shaft_hz` (= r/min / 60).
pub fn fault_frequencies(bearing: &Bearing, shaft_hz: f64) -> FaultFrequencies {
    FaultOrders::of(bearing).at(shaft_hz)
}
