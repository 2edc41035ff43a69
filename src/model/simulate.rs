//! Running the model: a streaming [`Simulation`] (state kept between blocks; speed,
//! load and defect may change between blocks) and the one-shot [`simulate`].

use super::defect::{Defect, DefectSpec};
use super::dynamics::{BearingDynamics, Drive, FullModel, Housing, Kinematics, ReducedModel};
use super::error::{non_negative, positive, ModelError};
use super::integrate::{Dopri5, Integrator, OdeSystem, Rk4, Rk43, StepStats};
use super::params::{IntegratorConfig, ModelConfig, ModelKind, StepControl};
use crate::bearing::{fault_frequencies, Bearing, FaultFrequencies};
use rand::rngs::Xoshiro256PlusPlus;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

/// Time series at the output rate (one block or a whole response).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Signals {
    /// Inner race acceleration along x (across the load) [m/s^2].
    pub accel_x_m_s2: Vec<f64>,
    /// Inner race acceleration along y (the load direction) [m/s^2].
    pub accel_y_m_s2: Vec<f64>,
    /// Housing sensor acceleration with noise [m/s^2]; empty without a housing.
    pub sensor_accel_m_s2: Vec<f64>,
    /// Sum of the inner contact loads [N]; empty unless `output.contact_loads`.
    pub inner_force_n: Vec<f64>,
    /// Largest inner contact load [N]; empty unless `output.contact_loads`.
    pub max_ball_load_n: Vec<f64>,
}

impl Signals {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.accel_y_m_s2.len()
    }

    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.accel_y_m_s2.is_empty()
    }

    /// Append another block.
    pub fn extend(&mut self, other: &Signals) {
        self.accel_x_m_s2.extend_from_slice(&other.accel_x_m_s2);
        self.accel_y_m_s2.extend_from_slice(&other.accel_y_m_s2);
        self.sensor_accel_m_s2
            .extend_from_slice(&other.sensor_accel_m_s2);
        self.inner_force_n.extend_from_slice(&other.inner_force_n);
        self.max_ball_load_n
            .extend_from_slice(&other.max_ball_load_n);
    }

    /// What an accelerometer would read: the housing sensor when there is one, else
    /// the inner race acceleration along the load.
    pub fn measured(&self) -> &[f64] {
        if self.sensor_accel_m_s2.is_empty() {
            &self.accel_y_m_s2
        } else {
            &self.sensor_accel_m_s2
        }
    }
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Response {
    pub sample_rate_hz: f64,
    /// Time of the first recorded sample (the end of the transient) [s].
    pub start_time_s: f64,
    pub signals: Signals,
    /// Kinematic fault frequencies at the simulated speed.
    pub frequencies: FaultFrequencies,
    /// Integrator work, transient included.
    pub stats: StepStats,
}

enum Stepper {
    Rk4(Rk4),
    Dopri5(Box<Dopri5>),
    Rk43(Box<Rk43>),
}

/// A model run that advances block by block.
pub struct Simulation {
    bearing: Bearing,
    dynamics: BearingDynamics,
    stepper: Stepper,
    t: f64,
    y: Vec<f64>,
    next_sample: u64,
    sample_rate_hz: f64,
    contact_loads: bool,
    scratch: Vec<f64>,
    times: Vec<f64>,
    noise: Option<(Xoshiro256PlusPlus, Normal<f64>)>,
}

impl Simulation {
    /// Validate `config` against `bearing`, build the model and put it at the static
    /// equilibrium of the healthy bearing (velocities zero) at t = 0.
    pub fn new(bearing: &Bearing, config: &ModelConfig) -> Result<Simulation, ModelError> {
        config.validate(bearing)?;
        let defect = config
            .defect
            .as_ref()
            .map(|s| Defect::new(s, bearing))
            .transpose()?;
        let drive = Drive {
            kinematics: Kinematics::new(config.operating_point.rpm, bearing.gamma()),
            radial_load_n: config.operating_point.radial_load_n,
            imbalance_kg_m: config.rotor.imbalance_kg_m,
            rotor_mass_kg: config.rotor.mass_kg,
            rotor_damping_n_s_m: config.rotor.damping_n_s_m,
            defect,
            housing: config.housing.as_ref().map(Housing::new),
        };
        let clearance = config.clearance_m(bearing);
        let dynamics = match config.model {
            ModelKind::Full => BearingDynamics::Full(FullModel::new(
                bearing,
                clearance,
                config.ball_damping_n_s_m,
                drive,
            )),
            ModelKind::Reduced => {
                BearingDynamics::Reduced(ReducedModel::new(bearing, clearance, drive))
            }
        };
        let y = dynamics.static_state(0.0)?;
        let atol = |c: StepControl| -> Vec<f64> {
            dynamics
                .tolerance_scales()
                .into_iter()
                .map(|s| s * c.atol_position_m)
                .collect()
        };
        let stepper = match config.integrator_in_use() {
            IntegratorConfig::Rk4 { step_s } => Stepper::Rk4(Rk4::new(step_s)),
            IntegratorConfig::Dopri5(c) => {
                Stepper::Dopri5(Box::new(Dopri5::new(c.rtol, atol(c), c.max_step_s)))
            }
            IntegratorConfig::Rk43(c) => {
                Stepper::Rk43(Box::new(Rk43::new(c.rtol, atol(c), c.max_step_s)))
            }
        };
        let noise = match (&config.housing, config.sensor_noise.rms_m_s2) {
            (Some(_), rms) if rms > 0.0 => Some((
                Xoshiro256PlusPlus::seed_from_u64(config.sensor_noise.seed),
                Normal::new(0.0, rms).map_err(|_| ModelError::InvalidParameter {
                    name: "sensor_noise.rms_m_s2",
                    requirement: "finite and >= 0",
                    value: rms,
                })?,
            )),
            _ => None,
        };
        Ok(Simulation {
            bearing: bearing.clone(),
            scratch: vec![0.0; dynamics.dim()],
            dynamics,
            stepper,
            t: 0.0,
            y,
            next_sample: 0,
            sample_rate_hz: config.output.sample_rate_hz,
            contact_loads: config.output.contact_loads,
            times: Vec::new(),
            noise,
        })
    }

    /// Simulated time of the last recorded sample [s].
    pub fn time_s(&self) -> f64 {
        self.t
    }

    /// Output sample rate [Hz].
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// The equations being integrated.
    pub fn dynamics(&self) -> &BearingDynamics {
        &self.dynamics
    }

    /// The current state vector (layout documented in the dynamics modules).
    pub fn state(&self) -> &[f64] {
        &self.y
    }

    /// Integrator work so far.
    pub fn stats(&self) -> StepStats {
        match &self.stepper {
            Stepper::Rk4(s) => s.stats(),
            Stepper::Dopri5(s) => s.stats(),
            Stepper::Rk43(s) => s.stats(),
        }
    }

    /// Kinematic fault frequencies at the current speed.
    pub fn frequencies(&self) -> FaultFrequencies {
        let shaft_hz = self.dynamics.drive().kinematics.shaft_rad_s / std::f64::consts::TAU;
        fault_frequencies(&self.bearing, shaft_hz)
    }

    /// From now on turn at `rpm` (shaft and cage angles stay continuous).
    pub fn set_speed_rpm(&mut self, rpm: f64) -> Result<(), ModelError> {
        non_negative("rpm", rpm)?;
        let t = self.t;
        self.dynamics.drive_mut().kinematics.set_speed(t, rpm);
        self.invalidate();
        Ok(())
    }

    /// From now on the cage turns at `slip` x its kinematic speed (the balls slip on the
    /// races: real bearings run 1-2 % slow, and the slip wanders; see
    /// [`crate::model::slip_jitter`]). Angles stay continuous.
    pub fn set_cage_slip(&mut self, slip: f64) -> Result<(), ModelError> {
        if !(0.5..=1.5).contains(&slip) {
            return Err(ModelError::InvalidParameter {
                name: "cage_slip",
                requirement: "0.5 ..= 1.5 (cage speed / kinematic cage speed)",
                value: slip,
            });
        }
        let t = self.t;
        self.dynamics.drive_mut().kinematics.set_cage_slip(t, slip);
        self.invalidate();
        Ok(())
    }

    /// From now on carry `load_n` along +y.
    pub fn set_radial_load_n(&mut self, load_n: f64) -> Result<(), ModelError> {
        positive("radial_load_n", load_n)?;
        self.dynamics.drive_mut().radial_load_n = load_n;
        self.invalidate();
        Ok(())
    }

    /// Replace the defect (`None`: healthy). A growing defect keeps its position on
    /// the inner race when `start_angle_rad` is unchanged.
    pub fn set_defect(&mut self, spec: Option<&DefectSpec>) -> Result<(), ModelError> {
        let defect = spec.map(|s| Defect::new(s, &self.bearing)).transpose()?;
        self.dynamics.drive_mut().defect = defect;
        self.invalidate();
        Ok(())
    }

    fn invalidate(&mut self) {
        match &mut self.stepper {
            Stepper::Rk4(s) => s.reset(),
            Stepper::Dopri5(s) => s.reset(),
            Stepper::Rk43(s) => s.reset(),
        }
    }

    /// Integrate and record the next `n_samples` output samples.
    pub fn advance(&mut self, n_samples: usize) -> Result<Signals, ModelError> {
        let mut out = Signals {
            accel_x_m_s2: Vec::with_capacity(n_samples),
            accel_y_m_s2: Vec::with_capacity(n_samples),
            sensor_accel_m_s2: Vec::new(),
            inner_force_n: Vec::new(),
            max_ball_load_n: Vec::new(),
        };
        let with_housing = self.dynamics.drive().housing.is_some();
        if with_housing {
            out.sensor_accel_m_s2.reserve(n_samples);
        }
        let contact_loads = self.contact_loads;
        if contact_loads {
            out.inner_force_n.reserve(n_samples);
            out.max_ball_load_n.reserve(n_samples);
        }
        self.times.clear();
        let first = self.next_sample;
        self.times
            .extend((0..n_samples as u64).map(|k| (first + k) as f64 / self.sample_rate_hz));
        let Simulation {
            dynamics,
            stepper,
            t,
            y,
            scratch,
            times,
            ..
        } = self;
        let dynamics = &*dynamics;
        let record = |_: usize, ts: f64, ys: &[f64], dy: Option<&[f64]>| {
            let o = dynamics.observe(ts, ys, dy, contact_loads, scratch);
            out.accel_x_m_s2.push(o.accel_x_m_s2);
            out.accel_y_m_s2.push(o.accel_y_m_s2);
            if with_housing {
                out.sensor_accel_m_s2.push(o.sensor_accel_m_s2);
            }
            if let Some(c) = o.contact {
                out.inner_force_n.push(c.inner_force_n);
                out.max_ball_load_n.push(c.max_ball_load_n);
            }
        };
        match stepper {
            Stepper::Rk4(s) => s.advance(dynamics, t, y, times, record)?,
            Stepper::Dopri5(s) => s.advance(dynamics, t, y, times, record)?,
            Stepper::Rk43(s) => s.advance(dynamics, t, y, times, record)?,
        }
        self.next_sample += n_samples as u64;
        if let Some((rng, normal)) = &mut self.noise {
            for v in &mut out.sensor_accel_m_s2 {
                *v += normal.sample(rng);
            }
        }
        Ok(out)
    }
}

/// Run `config` on `bearing`: discard `output.transient_s`, record `output.duration_s`.
pub fn simulate(bearing: &Bearing, config: &ModelConfig) -> Result<Response, ModelError> {
    simulate_with_progress(bearing, config, |_| {})
}

/// [`simulate`] calling `progress(fraction done)` after each block of ~0.05 s.
pub fn simulate_with_progress<P: FnMut(f64)>(
    bearing: &Bearing,
    config: &ModelConfig,
    mut progress: P,
) -> Result<Response, ModelError> {
    let mut sim = Simulation::new(bearing, config)?;
    let fs = config.output.sample_rate_hz;
    let skip = (config.output.transient_s * fs).round() as usize;
    let keep = (config.output.duration_s * fs).round() as usize;
    let block = ((0.05 * fs).round() as usize).max(1);
    let total = (skip + keep).max(1) as f64;
    let mut done = 0;
    while done < skip {
        let n = block.min(skip - done);
        sim.advance(n)?;
        done += n;
        progress(done as f64 / total);
    }
    let start_time_s = skip as f64 / fs;
    let mut signals = Signals::default();
    while done < skip + keep {
        let n = block.min(skip + keep - done);
        signals.extend(&sim.advance(n)?);
        done += n;
        progress(done as f64 / total);
    }
    Ok(Response {
        sample_rate_hz: fs,
        start_time_s,
        signals,
        frequencies: sim.frequencies(),
        stats: sim.stats(),
    })
}

#[cfg(test)]
mod tests;
