//! Every bad-input class through the monitor's core (MessageMonitor, no DDS, explicit time):
//! good data gives reports; the bad message is dropped or flagged and /diagnostics names
//! the problem (level WARN or ERROR, an `input_<kind>` counter); the next good data is
//! analysed normally.

use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::diagnostic_msgs::DiagnosticStatus;
use bearing_monitor::ros::messages::std_msgs::{Float64, Header};
use bearing_monitor::ros::messages::{ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::monitor_node::message_monitor::MessageMonitor;
use bearing_monitor::monitor::ExpectationCache;
use bearing_monitor::monitor::MonitorSettings;

const FS: f64 = 12_000.0;
const N: usize = 1_200; // 0.1 s batches
const FRAME: &str = "de_accel";

/// A monitor fed a continuous 157 Hz + noise-like signal, with time = 100 s + data time.
struct Rig {
    core: MessageMonitor,
    /// Index of the next batch.
    k: usize,
    rpm: f64,
}

impl Rig {
    fn new() -> Rig {
        Rig::with(MonitorSettings {
            use_model: false,
            max_batch_samples: 4_096,
            max_channels: 4,
            ..MonitorSettings::default()
        })
    }

    fn with(settings: MonitorSettings) -> Rig {
        let core = MessageMonitor::new(settings, ExpectationCache::blocking()).expect("settings");
        Rig {
            core,
            k: 0,
            rpm: 1797.0,
        }
    }

    fn data_s(&self) -> f64 {
        (self.k * N) as f64 / FS
    }

    fn now_s(&self) -> f64 {
        100.0 + self.data_s()
    }

    fn batch(&self, frame: &str) -> VibrationBatch {
        let t0 = self.data_s();
        let samples = (0..N)
            .map(|i| {
                let t = t0 + i as f64 / FS;
                let tone = (std::f64::consts::TAU * 157.0 * t).sin();
                let wobble = (std::f64::consts::TAU * 2311.0 * t + 0.3).sin();
                (0.02 * tone + 0.005 * wobble) as f32
            })
            .collect();
        VibrationBatch {
            header: Header::new(Time::from_nanos((t0 * 1e9).round() as i64), frame),
            sample_rate: FS,
            unit: "g".into(),
            samples,
        }
    }

    fn speed(&mut self, rpm: f64) {
        let m = ShaftSpeed {
            header: Header::default(),
            rpm,
        };
        self.core.on_shaft_speed(&m, self.now_s());
    }

    /// Sends a (possibly spoiled) batch as the next one; true when a report came out.
    fn send(&mut self, m: &VibrationBatch) -> bool {
        let out = self.core.on_vibration(m, self.now_s(), None);
        self.k += 1;
        out.is_some()
    }

    /// `batches` good batches with a speed before each; the number of reports.
    fn good(&mut self, batches: usize) -> usize {
        (0..batches)
            .filter(|_| {
                self.speed(self.rpm);
                let b = self.batch(FRAME);
                self.send(&b)
            })
            .count()
    }

    fn status(&self) -> DiagnosticStatus {
        let array = self.core.diagnostics("m", Time::default(), self.now_s());
        array
            .status
            .into_iter()
            .find(|s| s.hardware_id == FRAME)
            .expect("a status for the channel")
    }
}

/// Good data, then `spoil`, then good data: the problem is named and counted, and
/// reports resume.
fn check(label: &str, key: &str, spoil: impl FnOnce(&mut Rig)) -> DiagnosticStatus {
    let mut rig = Rig::new();
    assert!(rig.good(20) >= 2, "no reports from good data");
    spoil(&mut rig);
    let status = rig.status();
    assert!(
        status.level == DiagnosticStatus::WARN || status.level == DiagnosticStatus::ERROR,
        "{label}: level {} ({})",
        status.level,
        status.message
    );
    assert!(
        status.message.contains(label),
        "the message does not name `{label}`: {}",
        status.message
    );
    assert!(
        status
            .value(&format!("input_{key}"))
            .is_some_and(|v| v.parse::<u64>().is_ok_and(|n| n >= 1)),
        "no input_{key} counter: {:?}",
        status.values
    );
    assert!(
        rig.good(25) >= 2,
        "{label}: good data after the problem gave no reports"
    );
    status
}

#[test]
fn nan_and_infinite_samples() {
    let s = check("NaN or infinite samples", "nan_or_infinite", |r| {
        let mut b = r.batch(FRAME);
        b.samples[3] = f32::NAN;
        b.samples[9] = f32::NEG_INFINITY;
        assert!(!r.send(&b));
    });
    assert_eq!(s.level, DiagnosticStatus::ERROR);
    assert!(
        s.message.contains("2 NaN or infinite samples"),
        "{}",
        s.message
    );
}

#[test]
fn empty_batch() {
    check("empty batch", "empty_batch", |r| {
        let mut b = r.batch(FRAME);
        b.samples.clear();
        assert!(!r.send(&b));
    });
}

#[test]
fn zero_negative_and_absurd_sample_rates() {
    for rate in [0.0, -12_000.0, 1e12, f64::NAN] {
        check("bad sample rate", "bad_sample_rate", |r| {
            let mut b = r.batch(FRAME);
            b.sample_rate = rate;
            assert!(!r.send(&b));
        });
    }
}

#[test]
fn sample_rate_changing_mid_stream() {
    check("sample rate changed", "sample_rate_changed", |r| {
        let mut b = r.batch(FRAME);
        b.sample_rate = FS / 2.0;
        r.send(&b);
        // the stream goes back to FS: the window restarts again
    });
}

#[test]
fn batch_over_max_batch_samples() {
    let s = check(
        "batch larger than max_batch_samples",
        "batch_too_large",
        |r| {
            let mut b = r.batch(FRAME);
            b.samples = vec![0.01; 10_000];
            assert!(!r.send(&b));
            r.k -= 1; // the stream goes on where it was
        },
    );
    assert!(
        s.message.contains("max_batch_samples = 4096"),
        "{}",
        s.message
    );
}

#[test]
fn duplicate_stamps() {
    check("duplicate stamp", "duplicate_stamp", |r| {
        r.k -= 1;
        let b = r.batch(FRAME);
        assert!(!r.send(&b));
    });
}

#[test]
fn out_of_order_stamps() {
    check("out-of-order stamp", "out_of_order_stamp", |r| {
        r.k -= 5;
        let b = r.batch(FRAME);
        assert!(!r.send(&b));
        r.k += 4;
    });
}

#[test]
fn gaps() {
    check("gap in the stream", "gap", |r| {
        r.k += 7;
        r.speed(r.rpm);
        let b = r.batch(FRAME);
        r.send(&b);
    });
}

#[test]
fn unknown_unit() {
    let s = check("unknown unit", "unknown_unit", |r| {
        let mut b = r.batch(FRAME);
        b.unit = "mm/s".into();
        assert!(!r.send(&b));
        r.k -= 1;
    });
    assert!(
        s.message.contains("\"mm/s\" is neither m/s^2 nor g"),
        "{}",
        s.message
    );
}

#[test]
fn clipped_signal_is_flagged_and_still_analysed() {
    let s = check("clipped (saturated) signal", "clipped", |r| {
        let mut b = r.batch(FRAME);
        for x in &mut b.samples {
            *x = x.clamp(-0.01, 0.01);
        }
        r.send(&b);
    });
    assert_eq!(s.level, DiagnosticStatus::ERROR);
    assert!(s.message.contains("flagged"), "{}", s.message);
}

#[test]
fn speed_of_zero_pauses_the_analysis() {
    let mut rig = Rig::new();
    assert!(rig.good(20) >= 2);
    rig.rpm = 0.0;
    // slow down in steps (no jump), then stopped: no reports
    for rpm in [1500.0, 1000.0, 500.0, 0.0] {
        rig.speed(rpm);
    }
    assert_eq!(rig.good(15), 0, "a stopped shaft was analysed");
    let s = rig.status();
    assert!(s.message.contains("shaft stopped"), "{}", s.message);
    for rpm in [500.0, 1000.0, 1500.0, 1797.0] {
        rig.speed(rpm);
    }
    rig.rpm = 1797.0;
    assert!(rig.good(10) >= 1, "no reports once the shaft turns again");
}

#[test]
fn negative_and_nan_speeds_are_dropped() {
    for (value, label, key) in [
        (-1797.0, "negative shaft speed", "speed_negative"),
        (f64::NAN, "NaN or infinite shaft speed", "speed_not_finite"),
        (
            f64::INFINITY,
            "NaN or infinite shaft speed",
            "speed_not_finite",
        ),
    ] {
        let s = check(label, key, |r| {
            r.speed(value);
            let b = r.batch(FRAME);
            r.send(&b);
        });
        assert_eq!(s.level, DiagnosticStatus::ERROR, "{label}");
    }
}

#[test]
fn a_speed_spike_never_reaches_the_analysis() {
    let mut rig = Rig::new();
    assert!(rig.good(20) >= 2);
    rig.speed(9000.0); // one spike, then normal speeds again
    rig.good(10);
    let s = rig.status();
    assert!(s.message.contains("shaft speed jump"), "{}", s.message);
    assert_eq!(s.value("shaft_rpm"), Some("1797.0"), "{:?}", s.values);
    assert_eq!(s.value("input_speed_jump"), Some("1"));
}

#[test]
fn float64_speed_in_hz_is_checked_too() {
    let mut settings = MonitorSettings {
        use_model: false,
        ..MonitorSettings::default()
    };
    settings.speed_unit = bearing_monitor::monitor::SpeedUnit::Hz;
    let mut rig = Rig::with(settings);
    rig.core.on_speed_f64(&Float64 { data: -3.0 }, 100.0);
    rig.core.on_speed_f64(&Float64 { data: 29.95 }, 100.0);
    let b = rig.batch(FRAME);
    rig.send(&b);
    let s = rig.status();
    assert!(s.message.contains("negative shaft speed"), "{}", s.message);
}

#[test]
fn speed_that_stops_arriving_while_vibration_continues() {
    let mut rig = Rig::new();
    assert!(rig.good(20) >= 2);
    // 4 s of vibration without speed: after stale_timeout_s (2 s) no hop is analysed
    let reports = (0..40)
        .filter(|_| {
            let b = rig.batch(FRAME);
            rig.send(&b)
        })
        .count();
    assert!(reports <= 4, "{reports} hops analysed on a stale speed");
    let s = rig.status();
    assert_eq!(s.level, DiagnosticStatus::STALE, "{}", s.message);
    assert!(s.message.contains("shaft speed missing"), "{}", s.message);
    assert!(s.message.contains("no shaft speed"), "{}", s.message);
    assert!(rig.good(15) >= 2, "no reports once the speed is back");
}

#[test]
fn an_unknown_bearing_id_is_refused() {
    let settings = MonitorSettings {
        bearing: "NOPE-0000".into(),
        ..MonitorSettings::default()
    };
    let e = MessageMonitor::new(settings, ExpectationCache::blocking())
        .err()
        .expect("an unknown bearing is refused");
    assert!(e.contains("NOPE-0000"), "{e}");
    let mut rig = Rig::new();
    let mut bad = rig.core.settings().clone();
    bad.bearing = "NOPE-0000".into();
    rig.core.apply_settings(&bad);
    assert_eq!(
        rig.core.bearing().id,
        "SKF-6205",
        "the bearing was replaced"
    );
}

#[test]
fn channels_beyond_max_channels_are_refused() {
    let mut rig = Rig::new();
    rig.good(5);
    for c in 0..50 {
        let b = rig.batch(&format!("hostile{c}"));
        rig.core.on_vibration(&b, rig.now_s(), None);
    }
    let array = rig.core.diagnostics("m", Time::default(), rig.now_s());
    assert_eq!(
        array.status.len(),
        4,
        "max_channels = 4 bounds the channels"
    );
    let s = rig.status();
    assert!(s.message.contains("too many channels"), "{}", s.message);
    assert_eq!(
        s.value("input_too_many_channels"),
        Some("47"),
        "1 real + 3 hostile channels taken, 47 refused"
    );
    assert!(rig.good(20) >= 2, "the real channel goes on");
}

#[test]
fn problems_leave_the_message_after_the_hold_time_but_stay_counted() {
    let mut rig = Rig::new();
    rig.good(20);
    let mut b = rig.batch(FRAME);
    b.samples[0] = f32::NAN;
    rig.send(&b);
    rig.k -= 1;
    rig.good(120); // 12 s of good data
    let s = rig.status();
    assert!(!s.message.contains("input problems"), "{}", s.message);
    assert_ne!(s.level, DiagnosticStatus::ERROR, "{}", s.message);
    assert_eq!(s.value("input_nan_or_infinite"), Some("1"));
}
