//! Bad speed inputs: a stopped shaft, negative, NaN and jumped speeds, a Float64 speed
//! in Hz, a speed that stops arriving.

use bearing_monitor::monitor::MonitorSettings;
use bearing_monitor::ros::messages::diagnostic_msgs::DiagnosticStatus;
use bearing_monitor::ros::messages::std_msgs::Float64;

use super::rig::{check, Rig, FRAME};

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
