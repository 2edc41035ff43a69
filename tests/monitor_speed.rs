//! The monitor under a varying speed (issue 14), in process (MessageMonitor, no DDS): the
//! simulator's run-up 600 -> 1800 r/min in 10 s with an inner-race defect, as bearing_sim
//! publishes it (VibrationBatch of 0.1 s, ShaftSpeed at 10 Hz stamped at data time,
//! TachometerPulses once per turn).
//! - ShaftSpeed: the windows of the ramp vary by 3-17 % and are analysed in orders; the
//!   evidence accumulates across them (no restarts on the ramp) and the latched verdict is
//!   inner race by the end of the ramp, never another fault. The same stream analysed at
//!   constant speed (`order_tracking: off`) restarts its evidence on every hop and names
//!   inner race on fewer hops (measured: latched inner race from 5 s, 1140 r/min, to the
//!   end, 10 of 19 hops; at constant speed 2 of 19, at the top of the ramp). (The smearing of the BPFI line in Hz over such a window:
//!   tests/order_tracking_simulated.rs.)
//! - Tachometer pulses (`speed_input: tacho`): every hop's speed within 0.1 % of the
//!   window's true mean, and the same verdicts as with ShaftSpeed (the hop the alarm
//!   latches on may come one hop apart).
//! - No speed input at all (`speed_input: estimate`, `nominal_rpm` 750 r/min, the speed
//!   over the first 2 s that the first estimate reads): the estimate follows the ramp beyond its +-15 % (the track's
//!   prediction), every estimated hop's speed from the fourth on (once three estimates
//!   agree on a slope) within 1 % of the window's true mean, the
//!   windows analysed in orders along the estimates' track, and inner race by the end of
//!   the ramp, never another fault.

mod common;

use std::sync::OnceLock;

use bearing_monitor::monitor::ExpectationCache;
use bearing_monitor::monitor::MonitorSettings;
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::diagnostic_msgs::DiagnosticStatus;
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{ShaftSpeed, TachometerPulses, VibrationBatch};
use bearing_monitor::ros::monitor_node::message_monitor::MessageMonitor;
use common::run_up::{run_up_rpm, simulate_run_up, FS};

const BATCH: usize = 2560;
const START_S: f64 = 1_700_000_000.0;

/// One batch of the simulator's stream: its start [s], samples, pulse times [s].
struct Batch {
    t0: f64,
    samples: Vec<f32>,
    pulses: Vec<f64>,
}

/// The run-up (tests/common/run_up.rs), simulated once for every test.
fn run_up() -> &'static [Batch] {
    static RUN: OnceLock<Vec<Batch>> = OnceLock::new();
    RUN.get_or_init(|| {
        simulate_run_up(BATCH)
            .into_iter()
            .enumerate()
            .map(|(k, (x, pulses))| Batch {
                t0: (k * BATCH) as f64 / FS,
                samples: x.iter().map(|&v| v as f32).collect(),
                pulses,
            })
            .collect()
    })
}

fn stamp(t: f64) -> Time {
    Time::from_nanos(((START_S + t) * 1e9).round() as i64)
}

/// One hop: window end [s] (from the ramp's start), latched fault, evidence verdict,
/// reported speed, and the /diagnostics status after it.
#[derive(Debug)]
struct Hop {
    t: f64,
    fault: String,
    evidence_fault: String,
    rpm: f64,
    status: DiagnosticStatus,
}

fn value(status: &DiagnosticStatus, key: &str) -> String {
    status
        .values
        .iter()
        .find(|kv| kv.key == key)
        .map_or(String::new(), |kv| kv.value.clone())
}

/// The run-up into a monitor with `settings`: ShaftSpeed at 10 Hz (the speed at the
/// batch start, sent before it, as bearing_sim does) or the batch's tachometer pulses.
fn monitor(settings: MonitorSettings) -> Vec<Hop> {
    let tacho = settings.speed_input == "tacho";
    let estimate = settings.speed_input == "estimate";
    let mut core = MessageMonitor::new(settings, ExpectationCache::blocking()).unwrap();
    let mut hops = Vec::new();
    for b in run_up() {
        let now = START_S + b.t0 + BATCH as f64 / FS;
        if tacho {
            let m = TachometerPulses {
                header: Header::new(stamp(b.t0), "shaft"),
                pulses_per_revolution: 1,
                pulse_times_s: b.pulses.iter().map(|p| p - b.t0).collect(),
            };
            core.on_tacho(&m, now);
        } else if !estimate {
            let m = ShaftSpeed {
                header: Header::new(stamp(b.t0), "shaft"),
                rpm: run_up_rpm(b.t0),
            };
            core.on_shaft_speed(&m, now);
        }
        let m = VibrationBatch {
            header: Header::new(stamp(b.t0), "de_accel"),
            sample_rate: FS,
            unit: "m/s^2".into(),
            samples: b.samples.clone(),
        };
        if let Some(out) = core.on_vibration(&m, now, None) {
            let d = core.diagnostics("m", Time::default(), now);
            hops.push(Hop {
                t: out.severity.header.stamp.to_seconds() - START_S,
                fault: out.severity.fault.clone(),
                evidence_fault: value(&d.status[0], "evidence_fault"),
                rpm: out.severity.shaft_rpm,
                status: d.status[0].clone(),
            });
        }
    }
    hops
}

fn settings(extra: impl FnOnce(&mut MonitorSettings)) -> MonitorSettings {
    let mut s = MonitorSettings {
        use_model: false,
        publish_spectrum: false,
        ..MonitorSettings::default()
    };
    extra(&mut s);
    s
}

fn print(name: &str, hops: &[Hop]) {
    for h in hops {
        eprintln!(
            "{name}: t {:5.2} s rpm {:6.1} fault {:<10} evidence {:<10} averages {:>4} restarts {:>2} in orders {}",
            h.t,
            h.rpm,
            h.fault,
            h.evidence_fault,
            value(&h.status, "evidence_averages"),
            value(&h.status, "evidence_restarts"),
            value(&h.status, "order_tracked"),
        );
    }
}

/// The window's true mean speed [r/min]: the ramp is linear, so its speed at the centre.
fn true_mean_rpm(end_s: f64) -> f64 {
    run_up_rpm(end_s - 0.5 + 0.5 / FS)
}

#[test]
fn a_run_up_with_an_inner_race_defect_is_inner_race_on_the_accumulated_verdict() {
    let tracked = monitor(settings(|_| {}));
    let fixed = monitor(settings(|s| s.order_tracking = "off".into()));
    print("orders", &tracked);
    print("constant speed", &fixed);

    assert_eq!(tracked.len(), 19, "1 s windows, 0.5 s hops over 10 s");
    // ShaftSpeed interpolated: each hop's speed is its window's mean
    let worst = tracked
        .iter()
        .map(|h| (h.rpm / true_mean_rpm(h.t) - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!("ShaftSpeed: worst hop speed error {:.4} %", 100.0 * worst);
    for h in &tracked {
        let err = (h.rpm / true_mean_rpm(h.t) - 1.0).abs();
        assert!(err < 1e-3, "t {}: {} r/min, {err}", h.t, h.rpm);
        assert_eq!(value(&h.status, "order_tracked"), "true", "{h:?}");
    }
    let last = tracked.last().unwrap();
    assert_eq!(value(&last.status, "evidence_restarts"), "0");
    let averages: f64 = value(&last.status, "evidence_averages").parse().unwrap();
    assert!(
        averages > 5.0,
        "the evidence did not accumulate: {averages}"
    );
    let wrong = |hops: &[Hop]| {
        hops.iter()
            .filter(|h| !matches!(h.fault.as_str(), "inner_race" | "none"))
            .count()
    };
    assert_eq!(wrong(&tracked), 0, "another fault named");
    assert_eq!(
        last.fault, "inner_race",
        "the latched verdict by the ramp's end"
    );
    let inner = |hops: &[Hop]| hops.iter().filter(|h| h.fault == "inner_race").count();
    eprintln!(
        "latched inner_race: {} hops in orders, {} at constant speed (of {})",
        inner(&tracked),
        inner(&fixed),
        tracked.len()
    );
    assert!(
        inner(&tracked) > inner(&fixed),
        "order tracking named inner race no more often than the constant-speed analysis"
    );
}

#[test]
fn tachometer_pulses_give_the_speed_to_a_tenth_of_a_percent_and_the_same_verdicts() {
    let from_speed = monitor(settings(|_| {}));
    let from_tacho = monitor(settings(|s| s.speed_input = "tacho".into()));
    assert_eq!(from_tacho.len(), from_speed.len());
    let worst = from_tacho
        .iter()
        .map(|h| (h.rpm / true_mean_rpm(h.t) - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!("tacho: worst hop speed error {:.4} %", 100.0 * worst);
    assert!(worst < 1e-3, "{worst}");
    let faults = |hops: &[Hop]| hops.iter().map(|h| h.fault.clone()).collect::<Vec<_>>();
    let (tacho, speed) = (faults(&from_tacho), faults(&from_speed));
    // The same verdicts, but for the hop where the alarm latches, which may come one hop
    // apart: the two profiles differ by < 0.1 %, but an order-tracked block's length (a
    // fast FFT length) and rate follow the slowest speed of the window, so near a length
    // step the two blocks get other kurtogram bands, and a marginal hop can fall either way.
    let changes = |f: &[String]| {
        (1..f.len())
            .filter(|&i| f[i] != f[i - 1])
            .collect::<Vec<_>>()
    };
    let (ct, cs) = (changes(&tacho), changes(&speed));
    assert_eq!(ct.len(), cs.len(), "tacho {tacho:?}\nShaftSpeed {speed:?}");
    for (i, (a, b)) in tacho.iter().zip(&speed).enumerate() {
        let near_a_change = ct.iter().chain(&cs).any(|&c| c == i || c == i + 1);
        assert!(
            a == b || near_a_change,
            "hop {i}: tacho {a}, ShaftSpeed {b}"
        );
    }
    assert!(
        ct.iter().zip(&cs).all(|(a, b)| a.abs_diff(*b) <= 1),
        "{ct:?} vs {cs:?}"
    );
    assert_eq!(tacho.last(), speed.last());
    assert_eq!(
        value(&from_tacho.last().unwrap().status, "speed_source"),
        "tacho"
    );
}

#[test]
fn without_a_speed_input_the_estimate_follows_the_run_up_to_one_percent() {
    let hops = monitor(settings(|s| {
        s.speed_input = "estimate".into();
        // +-15 % of 750 r/min covers the ramp's first 2 s, which the first estimate reads
        s.nominal_rpm = 750.0;
    }));
    print("estimate", &hops);
    // the first estimate waits for 2 s of vibration: 2 hops fewer
    assert!(hops.len() >= 16, "{} hops", hops.len());
    // the first three hops have no track yet (estimates of a 2 s span, held): the track
    // needs three estimates that agree on a slope, and from the fourth hop on every hop
    // follows the ramp
    let worst = hops
        .iter()
        .skip(3)
        .map(|h| (h.rpm / true_mean_rpm(h.t) - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "estimate: worst hop speed error {:.3} % over hops 4..={}",
        100.0 * worst,
        hops.len()
    );
    assert!(worst < 0.01, "worst hop {:.2} % off", 100.0 * worst);
    let in_orders = hops
        .iter()
        .filter(|h| value(&h.status, "order_tracked") == "true")
        .count();
    assert!(
        in_orders * 2 >= hops.len(),
        "{in_orders} of {} hops in orders",
        hops.len()
    );
    assert!(
        hops.iter()
            .all(|h| matches!(h.fault.as_str(), "inner_race" | "none")),
        "another fault named"
    );
    assert_eq!(
        hops.last().unwrap().fault,
        "inner_race",
        "by the ramp's end"
    );
}
