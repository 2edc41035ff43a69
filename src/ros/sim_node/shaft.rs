//! The simulated shaft under a speed profile: the model advanced in short chunks, each
//! at the profile's speed at the chunk's middle, so that the model's shaft angle (its
//! phase accumulators stay continuous across speed changes) is the integral of the
//! profile's speed to O(chunk^2); and the tachometer pulses that angle produces.
//! Optionally the cage slip wanders chunk by chunk ([`CageSlipJitter`]), as a real
//! bearing's does, so that a defect's impacts are not perfectly periodic.
//! No ROS here: the node publishes what this returns.

use crate::bearing::Bearing;
use crate::model::{CageSlipJitter, ModelConfig, ModelError, Signals, Simulation};

/// Longest stretch simulated at one speed [s] (5 ms: at a 2 rev/s^2 run-up the angle is
/// then off the exact integral by ~1e-5 rev).
pub const MAX_CHUNK_S: f64 = 5e-3;

/// Shaft angle bookkeeping and pulse generation alongside a [`Simulation`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedShaft {
    /// Simulated time: that of the last sample recorded [s].
    pub t_s: f64,
    /// Shaft angle turned since t = 0 [rev] (the integral the model follows).
    pub angle_rev: f64,
    /// Tachometer pulses per revolution (0: no tachometer).
    pub pulses_per_rev: u32,
    /// Speed of the last chunk [r/min].
    pub rpm: f64,
    /// The cage slip's random walk, drawn once per chunk (`None`, or an RMS of 0: the
    /// kinematic speed).
    pub slip_jitter: Option<CageSlipJitter>,
    /// The cage slip the model runs at (cage speed / kinematic cage speed).
    pub cage_slip: f64,
}

impl SimulatedShaft {
    pub fn new(pulses_per_rev: u32) -> SimulatedShaft {
        SimulatedShaft {
            t_s: 0.0,
            angle_rev: 0.0,
            pulses_per_rev,
            rpm: f64::NAN,
            slip_jitter: None,
            cage_slip: 1.0,
        }
    }

    /// The same with the cage slip drawn from `jitter` once per chunk.
    pub fn with_slip_jitter(mut self, jitter: CageSlipJitter) -> SimulatedShaft {
        self.slip_jitter = Some(jitter);
        self
    }

    /// Advance `sim` by `n` samples with the speed `rpm_at(t)` [r/min]: returns the
    /// samples and the tachometer pulse times [s] in this stretch (one pulse each time the
    /// angle crosses a multiple of 1 / pulses_per_rev; the first at angle 0, t = 0).
    ///
    /// The model changes speed at the time of the last sample recorded
    /// ([`Simulation::time_s`]) and keeps it until the last sample of the next chunk: the
    /// angle here is integrated over exactly those spans.
    pub fn advance(
        &mut self,
        sim: &mut Simulation,
        n: usize,
        rpm_at: impl Fn(f64) -> f64,
    ) -> Result<(Signals, Vec<f64>), ModelError> {
        let fs = sim.sample_rate_hz();
        let chunk = ((MAX_CHUNK_S * fs).floor() as usize).max(1);
        let mut out = Signals::default();
        let mut pulses = Vec::new();
        let mut done = 0;
        while done < n {
            let m = chunk.min(n - done);
            let start = sim.time_s();
            let rpm = rpm_at(start + 0.5 * m as f64 / fs).max(0.0);
            if rpm != self.rpm {
                sim.set_speed_rpm(rpm)?;
                self.rpm = rpm;
            }
            if let Some(jitter) = self.slip_jitter.as_mut() {
                // an RMS set to 0 while running returns the cage to its kinematic speed
                let slip = if jitter.rms > 0.0 {
                    jitter.advance(m as f64 / fs)
                } else {
                    1.0
                };
                if slip != self.cage_slip {
                    sim.set_cage_slip(slip)?;
                    self.cage_slip = slip;
                }
            }
            out.extend(&sim.advance(m)?);
            let dt = sim.time_s() - start;
            self.pulses_in(dt, rpm / 60.0, &mut pulses);
            self.t_s = sim.time_s();
            self.angle_rev += rpm / 60.0 * dt;
            done += m;
        }
        Ok((out, pulses))
    }

    /// Pulses while the angle grows at `hz` for `dt` from the current state.
    fn pulses_in(&self, dt: f64, hz: f64, pulses: &mut Vec<f64>) {
        if self.pulses_per_rev == 0 || hz <= 0.0 {
            return;
        }
        let ppr = f64::from(self.pulses_per_rev);
        let end = self.angle_rev + hz * dt;
        // pulse k at angle k / ppr; those in [angle, end)
        let mut k = (self.angle_rev * ppr).ceil();
        while k / ppr < end {
            pulses.push(self.t_s + (k / ppr - self.angle_rev) / hz);
            k += 1.0;
        }
    }
}

/// One published batch: the measured samples [m/s^2] and the tachometer pulse times [s].
pub type Batch = (Vec<f64>, Vec<f64>);

/// The model of `bearing` under `config` along the speed `rpm_at(t)` [r/min], in
/// `batches` batches of `n` samples: each batch's measured samples and the tachometer
/// pulse times [s] that fell in it (`shaft`'s pulses per turn, its slip jitter), as the
/// node publishes them.
pub fn simulate_along(
    bearing: &Bearing,
    config: &ModelConfig,
    mut shaft: SimulatedShaft,
    (n, batches): (usize, usize),
    rpm_at: impl Fn(f64) -> f64,
) -> Result<Vec<Batch>, ModelError> {
    let mut sim = Simulation::new(bearing, config)?;
    (0..batches)
        .map(|_| {
            let (signals, pulses) = shaft.advance(&mut sim, n, &rpm_at)?;
            Ok((signals.measured().to_vec(), pulses))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cage_slip_wanders_and_returns_to_one_when_its_rms_is_set_to_zero() {
        let bearing = crate::bearing::Catalog::builtin().get("SKF-6205").unwrap();
        let mut config = ModelConfig::at(1797.0, 50.0);
        config.model = crate::model::ModelKind::Reduced;
        config.output.sample_rate_hz = 5000.0;
        let mut sim = Simulation::new(bearing, &config).unwrap();
        let jitter = CageSlipJitter::new(0.01, 0.05, 1).unwrap();
        let mut shaft = SimulatedShaft::new(0).with_slip_jitter(jitter);
        let cage_speed = |sim: &Simulation| sim.dynamics().drive().kinematics.cage_rad_s;
        let mut slips = Vec::new();
        for _ in 0..20 {
            shaft.advance(&mut sim, 100, |_| 1797.0).unwrap();
            slips.push(shaft.cage_slip);
        }
        assert!(slips.windows(2).all(|w| w[0] != w[1]), "{slips:?}");
        assert!(slips.iter().all(|s| (s - 1.0).abs() <= 0.04), "{slips:?}");
        let kinematic = cage_speed(&sim) / shaft.cage_slip;
        if let Some(j) = shaft.slip_jitter.as_mut() {
            j.set(0.0, 0.05).unwrap();
        }
        shaft.advance(&mut sim, 100, |_| 1797.0).unwrap();
        assert_eq!(shaft.cage_slip, 1.0);
        assert!((cage_speed(&sim) / kinematic - 1.0).abs() < 1e-12);
    }
    use crate::bearing::Catalog;
    use crate::dsp::order_tracking::profile_from_pulses;
    use crate::model::{ModelConfig, ModelKind};

    #[test]
    fn pulses_of_a_ramp_give_its_speed_to_a_tenth_of_a_percent() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let mut config = ModelConfig::at(600.0, 50.0);
        config.model = ModelKind::Reduced;
        config.output.sample_rate_hz = 5000.0;
        let mut sim = Simulation::new(bearing, &config).unwrap();
        let mut shaft = SimulatedShaft::new(1);
        let ramp = |t: f64| 600.0 + 120.0 * t; // 600 -> 1800 r/min in 10 s
        let mut pulses = Vec::new();
        for _ in 0..10 {
            let (signals, p) = shaft.advance(&mut sim, 2500, ramp).unwrap();
            assert_eq!(signals.len(), 2500);
            pulses.extend(p);
        }
        let t_end = 24_999.0 / 5000.0; // the last sample's time
        assert!((shaft.t_s - t_end).abs() < 1e-9);
        // the model's own shaft angle follows the integral of the speed
        let exact_rev = 10.0 * t_end + t_end * t_end; // int (10 + 2 t) dt
        assert!(
            (shaft.angle_rev - exact_rev).abs() < 1e-4,
            "{}",
            shaft.angle_rev
        );
        let (model_rad, _) = sim.dynamics().drive().kinematics.angles(sim.time_s());
        let turns = model_rad / std::f64::consts::TAU;
        let off = (turns - shaft.angle_rev).rem_euclid(1.0);
        assert!(
            off.min(1.0 - off) < 1e-6,
            "model shaft phase off by {off} rev"
        );
        let profile = profile_from_pulses(&pulses, 1).unwrap();
        for t in [0.5, 1.5, 2.5, 4.5] {
            let truth = ramp(t) / 60.0;
            let err = (profile.shaft_hz_at(t) - truth).abs() / truth;
            assert!(
                err < 1e-3,
                "t {t}: {} vs {truth} Hz",
                profile.shaft_hz_at(t)
            );
        }
    }
}
