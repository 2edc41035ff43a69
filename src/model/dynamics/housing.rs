//! The optional housing (Sawalhi & Randall style): a pedestal mass on a spring to
//! ground (x, y) and a lightly damped high-frequency resonator on the pedestal (y, the
//! sensor axis). The balls' force on the outer race drives it one way: the housing
//! does not move the outer race of the bearing model. The sensor reads the
//! resonator's acceleration.
//!
//! States (6): pedestal x_p, y_p, resonator y_s, then their velocities.

use crate::model::error::{positive, ModelError};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Number of housing states.
pub const STATES: usize = 6;
/// Index (within the housing states) of the resonator velocity: its derivative is the
/// sensor acceleration.
pub const SENSOR_VELOCITY: usize = 5;

/// Housing parameters (documented defaults in `params/model.yaml`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HousingParams {
    pub pedestal_mass_kg: f64,
    /// Natural frequency of the pedestal on its support [Hz].
    pub pedestal_frequency_hz: f64,
    pub pedestal_damping_ratio: f64,
    pub resonator_mass_kg: f64,
    /// Natural frequency of the resonator on a rigid pedestal [Hz].
    pub resonator_frequency_hz: f64,
    pub resonator_damping_ratio: f64,
}

impl HousingParams {
    /// Finite positive masses and frequencies, damping ratios in (0, 1].
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("housing.pedestal_mass_kg", self.pedestal_mass_kg)?;
        positive("housing.pedestal_frequency_hz", self.pedestal_frequency_hz)?;
        positive("housing.resonator_mass_kg", self.resonator_mass_kg)?;
        positive(
            "housing.resonator_frequency_hz",
            self.resonator_frequency_hz,
        )?;
        for (name, z) in [
            (
                "housing.pedestal_damping_ratio",
                self.pedestal_damping_ratio,
            ),
            (
                "housing.resonator_damping_ratio",
                self.resonator_damping_ratio,
            ),
        ] {
            if !(z.is_finite() && z > 0.0 && z <= 1.0) {
                return Err(ModelError::InvalidParameter {
                    name,
                    requirement: "in (0, 1]",
                    value: z,
                });
            }
        }
        if self.resonator_frequency_hz > 200e3 {
            return Err(ModelError::InvalidParameter {
                name: "housing.resonator_frequency_hz",
                requirement: "at most 200 kHz",
                value: self.resonator_frequency_hz,
            });
        }
        Ok(())
    }
}

/// The housing's mass, stiffness and damping, ready for the right-hand side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Housing {
    m_p: f64,
    k_p: f64,
    c_p: f64,
    m_s: f64,
    k_s: f64,
    c_s: f64,
    w_p: f64,
    w_s: f64,
}

impl Housing {
    /// From validated parameters.
    pub fn new(p: &HousingParams) -> Housing {
        let w_p = TAU * p.pedestal_frequency_hz;
        let w_s = TAU * p.resonator_frequency_hz;
        Housing {
            m_p: p.pedestal_mass_kg,
            k_p: p.pedestal_mass_kg * w_p * w_p,
            c_p: 2.0 * p.pedestal_damping_ratio * p.pedestal_mass_kg * w_p,
            m_s: p.resonator_mass_kg,
            k_s: p.resonator_mass_kg * w_s * w_s,
            c_s: 2.0 * p.resonator_damping_ratio * p.resonator_mass_kg * w_s,
            w_p,
            w_s,
        }
    }

    /// Derivatives of the housing states `y` (6) under the bearing force (fx, fy) [N].
    #[inline(always)]
    pub fn rhs(&self, fx: f64, fy: f64, y: &[f64], dy: &mut [f64]) {
        let (xp, yp, ys, vxp, vyp, vys) = (y[0], y[1], y[2], y[3], y[4], y[5]);
        let coupling = self.k_s * (ys - yp) + self.c_s * (vys - vyp);
        dy[0] = vxp;
        dy[1] = vyp;
        dy[2] = vys;
        dy[3] = (fx - self.k_p * xp - self.c_p * vxp) / self.m_p;
        dy[4] = (fy - self.k_p * yp - self.c_p * vyp + coupling) / self.m_p;
        dy[5] = -coupling / self.m_s;
    }

    /// Static state under a constant bearing force (fx, fy).
    pub fn static_state(&self, fx: f64, fy: f64) -> [f64; STATES] {
        let (xp, yp) = (fx / self.k_p, fy / self.k_p);
        [xp, yp, yp, 0.0, 0.0, 0.0]
    }

    /// Tolerance factors (see `BearingDynamics::tolerance_scales`).
    pub fn tolerance_scales(&self) -> [f64; STATES] {
        let w = self.w_p.max(self.w_s);
        [1.0, 1.0, 1.0, self.w_p, w, w]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resonator_rings_at_its_frequency_and_decays_at_its_damping() {
        let p = HousingParams {
            pedestal_mass_kg: 1e6, // a rigid pedestal
            pedestal_frequency_hz: 1.0,
            pedestal_damping_ratio: 0.1,
            resonator_mass_kg: 0.05,
            resonator_frequency_hz: 4000.0,
            resonator_damping_ratio: 0.05,
        };
        let h = Housing::new(&p);
        // Integrate the free resonator with a tiny explicit step (semi-implicit Euler).
        let dt = 1e-8;
        let mut y = [0.0, 0.0, 1e-6, 0.0, 0.0, 0.0];
        let mut dy = [0.0; 6];
        let mut crossings = Vec::new();
        let mut prev = y[2];
        for i in 0..200_000 {
            h.rhs(0.0, 0.0, &y, &mut dy);
            y[5] += dt * dy[5];
            y[2] += dt * y[5];
            if prev > 0.0 && y[2] <= 0.0 {
                crossings.push(i as f64 * dt);
            }
            prev = y[2];
        }
        let period = (crossings[4] - crossings[0]) / 4.0;
        let fd = 4000.0 * (1.0f64 - 0.05 * 0.05).sqrt();
        assert!((1.0 / period - fd).abs() < 0.005 * fd, "{}", 1.0 / period);
        // After 2 ms the amplitude is about exp(-zeta w t) = exp(-2.51) of the start.
        let expect = 1e-6 * (-0.05 * TAU * 4000.0 * 2e-3f64).exp();
        assert!(y[2].abs() < 1.5 * expect, "{} vs {expect}", y[2]);
        assert!(p.validate().is_ok());
        assert!(HousingParams {
            resonator_damping_ratio: 0.0,
            ..p
        }
        .validate()
        .is_err());
    }
}
