//! Every bad-input class through the monitor (MessageMonitor: the core on messages, no
//! DDS, explicit time): good data gives reports; the bad message is dropped or flagged and
//! /diagnostics names the problem (level WARN or ERROR, an `input_<kind>` counter); the
//! next good data is analysed normally. Vibration batches and the limits here, speeds in
//! [`speeds`], the rig in [`rig`].

#[path = "monitor_bad_inputs/rig.rs"]
mod rig;
#[path = "monitor_bad_inputs/speeds.rs"]
mod speeds;

use bearing_monitor::monitor::{ExpectationCache, MonitorSettings};
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::diagnostic_msgs::DiagnosticStatus;
use bearing_monitor::ros::monitor_node::message_monitor::MessageMonitor;

use rig::{check, Rig, FRAME, FS};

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
