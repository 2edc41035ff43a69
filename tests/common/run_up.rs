//! The simulated run-up of issue 14: 600 -> 1800 r/min in 10 s with a 20 um inner-race
//! defect (200 N, 0.5 m/s^2 noise, 25.6 kHz), simulated as the bearing_sim node does
//! (the model's shaft angle is the integral of the speed; tachometer pulses, once per
//! turn, from that angle). Without cage slip jitter (`cage_slip_jitter` 0): these tests
//! measure how well the speed and the orders follow the shaft, and a wandering cage
//! speed moves BPFI off the shaft's orders (1 % RMS smears the 5.4th order over ~0.05
//! orders), which is the slip's effect, not the tracking's.

use bearing_monitor::bearing::Catalog;
use bearing_monitor::ros::sim_node::params::SimSettings;
use bearing_monitor::ros::sim_node::shaft::simulate_along;
use bearing_monitor::ros::sim_node::{model_config, shaft_for};

/// Sample rate [Hz].
pub const FS: f64 = 25_600.0;
/// Length of the ramp [s] (the whole run).
pub const RAMP_S: f64 = 10.0;

/// The run-up's speed at `t` [r/min].
pub fn run_up_rpm(t: f64) -> f64 {
    600.0 + (1800.0 - 600.0) * (t / RAMP_S).clamp(0.0, 1.0)
}

/// The run-up in batches of `batch` samples: each batch's samples [m/s^2] and the
/// tachometer pulse times [s] that fell in it.
pub fn simulate_run_up(batch: usize) -> Vec<(Vec<f64>, Vec<f64>)> {
    simulate_run_up_with_defect(batch, 20.0)
}

/// The same run-up with a defect of `defect_um` (0: a healthy bearing).
pub fn simulate_run_up_with_defect(batch: usize, defect_um: f64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let settings = SimSettings {
        rpm: 600.0,
        load_n: 200.0,
        defect_um,
        noise_rms_m_s2: 0.5,
        sample_rate: FS,
        cage_slip_jitter: 0.0,
        ..SimSettings::default()
    };
    let bearing = Catalog::builtin().get(&settings.bearing).unwrap();
    let batches = (RAMP_S * FS) as usize / batch;
    simulate_along(
        bearing,
        &model_config(&settings),
        shaft_for(&settings).unwrap(),
        (batch, batches),
        run_up_rpm,
    )
    .unwrap()
}
