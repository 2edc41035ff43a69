//! The `bearing_sim` node: runs `model::Simulation` (reduced model + housing resonance +
//! sensor noise by default) block by block and publishes `vibration` (VibrationBatch,
//! sensor-data QoS), `shaft_speed` (ShaftSpeed) and `tacho` (TachometerPulses, one per
//! batch, when `tacho_pulses_per_rev` > 0) paced in real time: a batch leaves when the
//! wall clock reaches the time of its last sample, never in bursts. The speed follows the
//! profile within a batch ([`shaft`]: 5 ms chunks), so the shaft angle is its integral.

pub mod params;
pub mod profile;
pub mod shaft;

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::Context as _;
use ros2_client::ParameterValue;

use crate::bearing::Catalog;
use crate::model::{
    CageSlipJitter, DefectSpec, HousingParams, ModelConfig, ModelError, ModelKind, Simulation,
};
use crate::ros::args::RosArgs;
use crate::ros::endpoints::{announce_ready, publisher};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::std_msgs::Header;
use crate::ros::messages::{ShaftSpeed, TachometerPulses, VibrationBatch};
use crate::ros::node::{apply_to_shared, NodeSetup};
use crate::ros::qos;
use crate::ros::runtime::{runtime, sleep, spawn_spinner};

use params::{declared, validate, SimSettings, START_ONLY};
use profile::defect_um_at;

/// The model configuration the simulator starts with.
pub fn model_config(s: &SimSettings) -> ModelConfig {
    let mut c = ModelConfig::at(s.rpm, s.load_n);
    c.model = ModelKind::Reduced;
    c.housing = s.housing.then(HousingParams::default);
    c.output.sample_rate_hz = s.sample_rate;
    c.sensor_noise.rms_m_s2 = s.noise_rms_m_s2;
    c.sensor_noise.seed = s.seed;
    c.defect = defect_spec(s, s.defect_um);
    c
}

/// The defect of `s` at amplitude `defect_um` (`None` at 0: healthy).
pub fn defect_spec(s: &SimSettings, defect_um: f64) -> Option<DefectSpec> {
    (defect_um > 0.0).then(|| DefectSpec {
        site: s.defect_site,
        ..DefectSpec::with_amplitude(defect_um * 1e-6)
    })
}

/// The simulated shaft of `s`: its tachometer and its cage slip jitter (seeded from
/// `seed`, apart from the sensor noise's stream).
pub fn shaft_for(s: &SimSettings) -> Result<shaft::SimulatedShaft, ModelError> {
    let jitter = CageSlipJitter::new(
        s.cage_slip_jitter,
        s.cage_slip_correlation_s,
        s.seed.wrapping_add(SLIP_SEED_OFFSET),
    )?;
    Ok(shaft::SimulatedShaft::new(s.tacho_pulses_per_rev).with_slip_jitter(jitter))
}

/// Added to `seed` for the slip jitter's generator, so that it does not replay the
/// sensor noise's numbers.
const SLIP_SEED_OFFSET: u64 = 0x5EED_CA6E;

/// Runs the simulator for `duration_s` (0: until stopped).
pub fn run(ros: &RosArgs, domain_id: u16, duration_s: f64) -> anyhow::Result<()> {
    let declared = declared();
    let setup = NodeSetup::resolve("bearing_sim", ros, domain_id, &declared, &validate)?;
    setup.warn_ignored_overrides();
    let start: SimSettings = setup.start_settings();
    let bearing = Catalog::builtin().get(&start.bearing)?.clone();
    let mut sim =
        Simulation::new(&bearing, &model_config(&start)).context("model configuration")?;
    let settings = Arc::new(Mutex::new(start.clone()));
    let start_values = setup.parameters.clone();
    let validator = Box::new(move |name: &str, value: &ParameterValue| {
        validate(name, value)?;
        match start_values.get(name) {
            Some(v) if START_ONLY.contains(&name) && v != value => Err(format!(
                "{name} is fixed at start-up (restart the node to change it)"
            )),
            _ => Ok(()),
        }
    });
    let (_context, mut node) = setup.create_node(validator, apply_to_shared(&settings))?;
    let vibration =
        publisher::<VibrationBatch>(&mut node, &setup, ros, "vibration", &qos::sensor_data())?;
    let speed =
        publisher::<ShaftSpeed>(&mut node, &setup, ros, "shaft_speed", &qos::sensor_data())?;
    let tacho =
        publisher::<TachometerPulses>(&mut node, &setup, ros, "tacho", &qos::sensor_data())?;
    let mut shaft = shaft_for(&start).context("cage slip jitter")?;
    let rt = runtime(1)?;
    spawn_spinner(&rt, &mut node)?;
    announce_ready(&node, "");

    let fs = start.sample_rate;
    let publish = async {
        // Stamps: ROS time at start + simulated time, so batches are contiguous.
        let t0_ns = Time::from(node.time_now()).to_nanos();
        let wall0 = Instant::now();
        let (mut t_sim, mut gen_s, mut batches) = (0.0_f64, 0.0_f64, 0_u64);
        let mut defect_now = start.defect_um;
        let mut next_speed_s = 0.0;
        let mut next_report_s = 5.0;
        loop {
            let s = settings
                .lock()
                .map(|s| s.clone())
                .map_err(|_| anyhow::anyhow!("settings lock poisoned"))?;
            let rpm_at = |t: f64| s.profile.rpm_at(t, s.rpm, s.rpm_end, s.profile_period_s);
            sim.set_radial_load_n(s.load_n).ok();
            let defect = defect_um_at(t_sim, s.defect_um, s.defect_growth_um_per_s);
            if (defect - defect_now).abs() > 0.01 * defect_now.max(1e-3) {
                sim.set_defect(defect_spec(&s, defect).as_ref())?;
                defect_now = defect;
            }
            let n = s.batch_size;
            let t_gen = Instant::now();
            shaft.pulses_per_rev = s.tacho_pulses_per_rev;
            if let Some(j) = shaft.slip_jitter.as_mut() {
                j.set(s.cage_slip_jitter, s.cage_slip_correlation_s)?;
            }
            let (signals, pulses) = shaft.advance(&mut sim, n, rpm_at)?;
            gen_s += t_gen.elapsed().as_secs_f64();
            let stamp = Time::from_nanos(t0_ns + (t_sim * 1e9) as i64);
            let pulses = TachometerPulses {
                header: Header::new(stamp.clone(), "shaft"),
                pulses_per_revolution: s.tacho_pulses_per_rev,
                pulse_times_s: pulses.iter().map(|p| p - t_sim).collect(),
            };
            let batch = VibrationBatch {
                header: Header::new(stamp, &s.frame_id),
                sample_rate: fs,
                unit: "m/s^2".into(),
                samples: signals.measured().iter().map(|&x| x as f32).collect(),
            };
            t_sim += n as f64 / fs;
            // pace: leave when the wall clock reaches the batch's last sample
            let due = wall0 + Duration::from_secs_f64(t_sim);
            if let Some(wait) = due.checked_duration_since(Instant::now()) {
                sleep(wait).await;
            }
            if let Err(e) = vibration.publish(batch) {
                eprintln!("warning: VibrationBatch not sent: {e:?}");
            }
            if s.tacho_pulses_per_rev > 0 {
                if let Err(e) = tacho.publish(pulses) {
                    eprintln!("warning: TachometerPulses not sent: {e:?}");
                }
            }
            let rpm_now = rpm_at(t_sim);
            batches += 1;
            if t_sim >= next_speed_s {
                next_speed_s = t_sim + 1.0 / s.speed_rate_hz;
                let msg = ShaftSpeed {
                    header: Header::new(Time::from_nanos(t0_ns + (t_sim * 1e9) as i64), "shaft"),
                    rpm: rpm_now,
                };
                if let Err(e) = speed.publish(msg) {
                    eprintln!("warning: ShaftSpeed not sent: {e:?}");
                }
            }
            if t_sim >= next_report_s || (duration_s > 0.0 && t_sim >= duration_s) {
                next_report_s += 5.0;
                println!(
                    "sim t={t_sim:.1}s rpm={rpm_now:.1} defect_um={defect_now:.2} batches={batches} \
                     generation={:.1}x_real_time lag_ms={:.1}",
                    t_sim / gen_s.max(1e-9),
                    (wall0.elapsed().as_secs_f64() - t_sim).max(0.0) * 1e3
                );
            }
            if duration_s > 0.0 && t_sim >= duration_s {
                return anyhow::Ok(());
            }
        }
    };
    rt.block_on(publish)
}
