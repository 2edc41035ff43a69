//! The monitor's verdict over time on the simulator's stream, with default parameters:
//! the demo (inner race after the first 10 s on every hop), a healthy bearing (none on
//! every hop), the demo with the speed estimated from the vibration, and a speed step
//! (analysed in orders, or restarting the evidence).
//! (The recordings: tests/monitor_verdict.rs.)

use bearing_monitor::bearing::Catalog;
use bearing_monitor::model::Simulation;
use bearing_monitor::monitor::ExpectationCache;
use bearing_monitor::monitor::MonitorSettings;
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::diagnostic_msgs::DiagnosticStatus;
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{FaultSeverity, ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::monitor_node::message_monitor::MessageMonitor;
use bearing_monitor::ros::sim_node::params::SimSettings;
use bearing_monitor::ros::sim_node::profile::SpeedProfile;
use bearing_monitor::ros::sim_node::{model_config, shaft_for};

const START_S: f64 = 1_700_000_000.0;

fn t_of(m: &FaultSeverity) -> f64 {
    m.header.stamp.to_seconds() - START_S
}

/// One hop of a simulated run: time [s], latched fault, the evidence's own verdict and
/// its number of averages (from /diagnostics).
#[derive(Debug)]
struct Hop {
    t: f64,
    fault: String,
    evidence_fault: String,
    averages: f64,
    /// The speed the report carries [r/min].
    rpm: f64,
}

fn value<'a>(status: &'a DiagnosticStatus, key: &str) -> &'a str {
    status
        .values
        .iter()
        .find(|kv| kv.key == key)
        .map_or("", |kv| kv.value.as_str())
}

/// The simulator's signal as bearing_sim publishes it (default parameters but for the
/// given ones), into a monitor with default parameters: the hops, the evidence restarts
/// and the last status message.
fn run_sim(s: &SimSettings, duration_s: f64) -> (Vec<Hop>, u64, String) {
    let (hops, status) = run_sim_with(s, duration_s, MonitorSettings::default());
    let restarts = value(&status, "evidence_restarts").parse().unwrap_or(0);
    (hops, restarts, status.message.clone())
}

/// [`run_sim`] into a monitor with `monitor`: the hops and the last status.
fn run_sim_with(
    s: &SimSettings,
    duration_s: f64,
    monitor: MonitorSettings,
) -> (Vec<Hop>, DiagnosticStatus) {
    let bearing = Catalog::builtin().get(&s.bearing).unwrap().clone();
    let mut sim = Simulation::new(&bearing, &model_config(s)).unwrap();
    let mut core = MessageMonitor::new(monitor, ExpectationCache::blocking()).unwrap();
    let fs = s.sample_rate;
    let mut shaft = shaft_for(s).unwrap();
    let rpm_at = |t: f64| s.profile.rpm_at(t, s.rpm, s.rpm_end, s.profile_period_s);
    let mut t = 0.0;
    let mut hops = Vec::new();
    while t < duration_s {
        let (signals, _) = shaft.advance(&mut sim, s.batch_size, rpm_at).unwrap();
        let rpm_now = rpm_at(t + s.batch_size as f64 / fs);
        let speed = ShaftSpeed {
            header: Header::new(Time::from_nanos(((START_S + t) * 1e9) as i64), "shaft"),
            rpm: rpm_now,
        };
        core.on_shaft_speed(&speed, START_S + t);
        let m = VibrationBatch {
            header: Header::new(Time::from_nanos(((START_S + t) * 1e9) as i64), &s.frame_id),
            sample_rate: fs,
            unit: "m/s^2".into(),
            samples: signals.measured().iter().map(|&x| x as f32).collect(),
        };
        t += s.batch_size as f64 / fs;
        if let Some(out) = core.on_vibration(&m, START_S + t, None) {
            let d = core.diagnostics("m", Time::default(), START_S + t);
            hops.push(Hop {
                t: t_of(&out.severity),
                fault: out.severity.fault.clone(),
                evidence_fault: value(&d.status[0], "evidence_fault").to_string(),
                averages: value(&d.status[0], "evidence_averages")
                    .parse()
                    .unwrap_or(0.0),
                rpm: out.severity.shaft_rpm,
            });
        }
    }
    let d = core.diagnostics("m", Time::default(), START_S + t);
    let status = d.status[0].clone();
    if std::env::var_os("VERDICT_DEBUG").is_some() {
        eprintln!("{status:?}");
        for h in &hops {
            eprintln!("{h:?}");
        }
    }
    (hops, status)
}

#[test]
fn demo_inner_race_after_ten_seconds_and_healthy_none_on_every_hop() {
    // launch-scripts/demo.sh: params/sim.yaml, the node defaults with a 5 um defect
    let demo = SimSettings {
        defect_um: 5.0,
        ..SimSettings::default()
    };
    let (hops, _, _) = run_sim(&demo, 25.0);
    let late: Vec<&Hop> = hops.iter().filter(|h| h.t > 10.0).collect();
    assert!(late.len() >= 29, "{hops:?}");
    assert!(late.iter().all(|h| h.fault == "inner_race"), "{hops:?}");
    let healthy = SimSettings {
        defect_um: 0.0,
        ..SimSettings::default()
    };
    let (hops, _, message) = run_sim(&healthy, 25.0);
    // 49 hops in 25 s (1 s window, 0.5 s hop), none failed
    assert!(
        hops.len() >= 48 && hops.iter().all(|h| h.fault == "none"),
        "{hops:?}"
    );
    assert!(
        message.contains("no bearing fault found") && message.contains("ISO zone"),
        "{message}"
    );
}

#[test]
fn the_demo_with_the_speed_estimated_from_the_vibration_names_inner_race() {
    // the simulated housing has no shaft line in its raw spectrum: the estimate reads the
    // squared envelope's f_r harmonics (dsp::speed_estimate::Ridge::EnvelopeHarmonics)
    let demo = SimSettings {
        defect_um: 5.0,
        ..SimSettings::default()
    };
    let monitor = MonitorSettings {
        speed_input: "estimate".into(),
        nominal_rpm: 1800.0,
        ..MonitorSettings::default()
    };
    let (hops, status) = run_sim_with(&demo, 25.0, monitor);
    let late: Vec<&Hop> = hops.iter().filter(|h| h.t > 10.0).collect();
    assert!(late.len() >= 29, "{hops:?}");
    assert!(late.iter().all(|h| h.fault == "inner_race"), "{hops:?}");
    let worst = hops
        .iter()
        .map(|h| (h.rpm / demo.rpm - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "speed estimated on {} hops, worst {:.3} % off",
        hops.len(),
        100.0 * worst
    );
    assert!(
        worst < 0.005,
        "worst hop {:.2} % off: {hops:?}",
        100.0 * worst
    );
    assert!(
        status.message.contains("inner_race") || status.message.contains("inner race"),
        "{}",
        status.message
    );
}

/// The simulator with a 5 um inner-race defect at 1797 r/min, 1700 after 25 s, 1797 after 50 s.
fn speed_steps() -> SimSettings {
    SimSettings {
        defect_um: 5.0,
        profile: SpeedProfile::Steps,
        rpm: 1797.0,
        rpm_end: 1700.0,
        profile_period_s: 25.0,
        ..SimSettings::default()
    }
}

#[test]
fn a_speed_step_is_analysed_in_orders_and_the_verdict_holds_through_it() {
    // 1797 r/min, then 1700 (5 %), then 1797 again: the windows holding a step vary by
    // more than order_tracking_speed_change, are resampled to constant shaft angle, and
    // the evidence (in orders) goes on through them: inner race on every hop after 10 s
    let steps = speed_steps();
    let (hops, status) = run_sim_with(&steps, 75.0, MonitorSettings::default());
    let tracked: u64 = value(&status, "order_tracked_hops").parse().unwrap();
    eprintln!(
        "{tracked} hops in orders, {} evidence restarts",
        value(&status, "evidence_restarts")
    );
    // each step lies inside one window (the next starts at the step's speed sample)
    assert!(
        tracked >= 2,
        "the step windows were not order-tracked: {tracked}"
    );
    assert!(
        tracked <= 6,
        "constant-speed windows were order-tracked: {tracked}"
    );
    assert_eq!(value(&status, "evidence_restarts"), "0", "{status:?}");
    let late: Vec<&Hop> = hops.iter().filter(|h| h.t > 10.0).collect();
    assert!(late.len() > 120, "{} hops", late.len());
    assert!(late.iter().all(|h| h.fault == "inner_race"), "{late:?}");
}

#[test]
fn without_order_tracking_a_speed_step_restarts_the_evidence_and_the_verdict_returns() {
    // 1797 r/min, then 1700 (5 %), then 1797 again; the measured speed is interpolated
    // across the step, so the window means change by ~2.7 % a hop: evidence_speed_jump
    // 0.02 restarts on them
    let steps = speed_steps();
    let monitor = MonitorSettings {
        order_tracking: "off".into(),
        evidence_speed_jump: 0.02,
        ..MonitorSettings::default()
    };
    let evidence_time_s = monitor.evidence_time_s;
    let (hops, status) = run_sim_with(&steps, 75.0, monitor);
    let restarts: u64 = value(&status, "evidence_restarts").parse().unwrap();
    assert_eq!(value(&status, "order_tracked_hops"), "0");
    assert!(
        restarts >= 2,
        "the steps did not restart the evidence: {restarts}"
    );
    for step_s in [25.0, 50.0] {
        let after: Vec<&Hop> = hops
            .iter()
            .filter(|h| h.t > step_s && h.t <= step_s + 25.0)
            .collect();
        // restarted: a hop just after the step averages one window
        assert!(after.iter().take(3).any(|h| h.averages < 2.0), "{after:?}");
        let back = after
            .iter()
            .position(|h| h.evidence_fault == "inner_race")
            .and_then(|i| after.get(i))
            .map(|h| h.t - step_s);
        eprintln!("step at {step_s} s: evidence says inner_race again after {back:?} s");
        assert!(back.is_some_and(|dt| dt < evidence_time_s), "{after:?}");
        let last = after.last().unwrap();
        assert_eq!(last.fault, "inner_race", "{after:?}");
    }
}
