//! Equations of motion of the bearing: the [`full`] 2 + Nb DOF model, the [`reduced`]
//! 2 DOF model and the optional [`housing`]. Shaft and cage angles are phase
//! accumulators ([`Kinematics`]) so speed may change between integration blocks; their
//! sines and cosines come from a table ([`sin_cos`]).

pub mod full;
pub mod housing;
mod kinematics;
pub mod reduced;
mod sin_cos;
mod static_eq;
pub use static_eq::static_deflection_m as static_eq_deflection;

pub use full::FullModel;
pub use housing::{Housing, HousingParams};
pub(crate) use kinematics::{ball_offsets, TimeTermsMemo};
pub use kinematics::{Kinematics, Trig};
pub use reduced::ReducedModel;

use super::defect::Defect;
use super::error::ModelError;
use super::integrate::OdeSystem;

/// Loads, rotor and defect shared by both bearing models.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    pub kinematics: Kinematics,
    /// Static radial load W along +y [N].
    pub radial_load_n: f64,
    /// Imbalance m_u e [kg m].
    pub imbalance_kg_m: f64,
    pub rotor_mass_kg: f64,
    pub rotor_damping_n_s_m: f64,
    pub defect: Option<Defect>,
    pub housing: Option<Housing>,
}

impl Drive {
    /// 1 / m_r [1/kg].
    #[inline(always)]
    pub fn inverse_rotor_mass(&self) -> f64 {
        1.0 / self.rotor_mass_kg
    }
}

/// What the output records at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Observation {
    /// Inner race acceleration x, y [m/s^2].
    pub accel_x_m_s2: f64,
    pub accel_y_m_s2: f64,
    /// Housing sensor (resonator) acceleration [m/s^2]; 0 without a housing.
    pub sensor_accel_m_s2: f64,
    /// The contact loads, when asked for.
    pub contact: Option<ContactTotals>,
}

/// Contact totals an evaluation of the right-hand side yields besides dy.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactTotals {
    /// Sum of the inner contact loads [N].
    pub inner_force_n: f64,
    /// Largest inner contact load [N].
    pub max_ball_load_n: f64,
}

/// All of `y` finite and its first `positions` entries (the displacements) within
/// +-`limit_m`. Without early exits, so it vectorises: the integrators ask after every
/// step.
#[inline]
pub(crate) fn admissible_state(y: &[f64], positions: usize, limit_m: f64) -> bool {
    let finite = y.iter().fold(true, |ok, v| ok & v.is_finite());
    let inside = y[..positions]
        .iter()
        .fold(true, |ok, v| ok & (v.abs() < limit_m));
    finite & inside
}

/// Either bearing model behind one interface.
#[derive(Debug, Clone)]
pub enum BearingDynamics {
    Full(FullModel),
    Reduced(ReducedModel),
}

impl BearingDynamics {
    /// The shared drive (speed, loads, defect, housing).
    pub fn drive(&self) -> &Drive {
        match self {
            BearingDynamics::Full(m) => &m.drive,
            BearingDynamics::Reduced(m) => &m.drive,
        }
    }

    /// Mutable drive: change speed, load or defect between blocks (clears what the
    /// model memoised for the old drive).
    pub fn drive_mut(&mut self) -> &mut Drive {
        match self {
            BearingDynamics::Full(m) => {
                m.time_terms.clear();
                &mut m.drive
            }
            BearingDynamics::Reduced(m) => {
                m.time_terms.clear();
                &mut m.drive
            }
        }
    }

    /// Mechanical degrees of freedom (rotor x, y and, in the full model, one per ball).
    fn dof(&self) -> usize {
        match self {
            BearingDynamics::Full(m) => m.dof(),
            BearingDynamics::Reduced(_) => 2,
        }
    }

    /// dy = f(t, y), and the contact totals when `TOTALS`.
    #[inline]
    fn evaluate<const TOTALS: bool>(&self, t: f64, y: &[f64], dy: &mut [f64]) -> ContactTotals {
        match self {
            BearingDynamics::Full(m) => m.evaluate::<TOTALS>(t, y, dy),
            BearingDynamics::Reduced(m) => m.evaluate::<TOTALS>(t, y, dy),
        }
    }

    /// Accelerations at (t, y), and the contact loads if `contact_loads`. The
    /// accelerations are read from `dy` = y'(t) when the integrator reports it, else
    /// from an evaluation of the right-hand side (as are the contact loads); `scratch`
    /// has [`OdeSystem::dim`] entries.
    pub fn observe(
        &self,
        t: f64,
        y: &[f64],
        dy: Option<&[f64]>,
        contact_loads: bool,
        scratch: &mut [f64],
    ) -> Observation {
        let n_dof = self.dof();
        let contact = match (contact_loads, dy) {
            (true, _) => Some(self.evaluate::<true>(t, y, scratch)),
            (false, None) => {
                self.evaluate::<false>(t, y, scratch);
                None
            }
            (false, Some(_)) => None,
        };
        let dy = dy.unwrap_or(scratch);
        let sensor = match &self.drive().housing {
            Some(_) => dy[2 * n_dof + housing::SENSOR_VELOCITY],
            None => 0.0,
        };
        Observation {
            accel_x_m_s2: dy[n_dof],
            accel_y_m_s2: dy[n_dof + 1],
            sensor_accel_m_s2: sensor,
            contact: contact.filter(|_| contact_loads),
        }
    }

    /// Per-component factor on the position tolerance: 1 for positions, 2 pi f for
    /// velocities, f the highest mode frequency of that DOF.
    pub fn tolerance_scales(&self) -> Vec<f64> {
        let mut v = match self {
            BearingDynamics::Full(m) => m.tolerance_scales(),
            BearingDynamics::Reduced(m) => m.tolerance_scales(),
        };
        debug_assert_eq!(v.len(), 2 * self.dof());
        if let Some(h) = &self.drive().housing {
            v.extend_from_slice(&h.tolerance_scales());
        }
        v
    }

    /// The state at static equilibrium of the healthy bearing under W at t (velocities 0).
    pub fn static_state(&self, t: f64) -> Result<Vec<f64>, ModelError> {
        match self {
            BearingDynamics::Full(m) => static_eq::full(m, t),
            BearingDynamics::Reduced(m) => static_eq::reduced(m, t),
        }
    }
}

impl OdeSystem for BearingDynamics {
    fn dim(&self) -> usize {
        match self {
            BearingDynamics::Full(m) => m.dim(),
            BearingDynamics::Reduced(m) => m.dim(),
        }
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.evaluate::<false>(t, y, dy);
    }

    fn admissible(&self, y: &[f64]) -> bool {
        match self {
            BearingDynamics::Full(m) => m.admissible(y),
            BearingDynamics::Reduced(m) => m.admissible(y),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::admissible_state;

    #[test]
    fn admissible_means_finite_with_displacements_inside_the_limit() {
        let y = [1e-6, -2e-6, 5.0, -7.0];
        assert!(admissible_state(&y, 2, 1e-5));
        // A displacement beyond the limit; a velocity (not limited) that is large.
        assert!(!admissible_state(&[1e-6, -2e-5, 0.0, 0.0], 2, 1e-5));
        assert!(admissible_state(&[1e-6, 0.0, 1e9, 0.0], 2, 1e-5));
        // Anything non-finite, displacement or velocity.
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..4 {
                let mut z = y;
                z[k] = bad;
                assert!(!admissible_state(&z, 2, 1e-5), "{k}: {bad}");
            }
        }
    }
}
