//! rosbag2 MCAP bags: our writer read back by our reader, message for message; the offline
//! replay of a simulated bag (inner race, identical on two runs); malformed bags give
//! errors, never panics. No DDS. (rosbags interop: tests/python/bag_interop.py.)

mod common;

use bearing_monitor::cli::bag::{write, WriteArgs};
use bearing_monitor::monitor::MonitorSettings;
use bearing_monitor::ros::bag::{cdr, Bag, BagError, BagWriter, OfferedQos};
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{FaultSeverity, ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::replay::{replay, InputTopics, ReplayOutput};
use bearing_monitor::ros::reports::fault_severity_json;
use proptest::prelude::*;

use common::TempDir;

fn batch(k: u32) -> VibrationBatch {
    VibrationBatch {
        header: Header::new(
            Time {
                sec: 100 + k as i32,
                nanosec: 250_000_000,
            },
            "DE",
        ),
        sample_rate: 12_000.0,
        unit: "g".into(),
        samples: (0..300)
            .map(|i| ((i * (k + 1)) as f32 * 0.01).sin())
            .collect(),
    }
}

fn small_bag(dir: &std::path::Path) -> (Vec<VibrationBatch>, Vec<ShaftSpeed>) {
    let mut w = BagWriter::create(dir).unwrap();
    w.add_topic::<VibrationBatch>("/vibration", OfferedQos::sensor_data())
        .unwrap();
    w.add_topic::<ShaftSpeed>("/shaft_speed", OfferedQos::sensor_data())
        .unwrap();
    w.add_topic::<DiagnosticArray>("/diagnostics", OfferedQos::reliable())
        .unwrap();
    let batches: Vec<_> = (0..5).map(batch).collect();
    let speeds: Vec<_> = (0..5)
        .map(|k| ShaftSpeed {
            header: Header::new(
                Time {
                    sec: 100 + k,
                    nanosec: 0,
                },
                "shaft",
            ),
            rpm: 1797.0 + f64::from(k),
        })
        .collect();
    // written out of time order on purpose: the reader sorts by log time
    for b in batches.iter().rev() {
        w.write("/vibration", b.header.stamp.to_nanos() as u64, b)
            .unwrap();
    }
    for s in &speeds {
        w.write("/shaft_speed", s.header.stamp.to_nanos() as u64, s)
            .unwrap();
    }
    let status = DiagnosticStatus {
        level: DiagnosticStatus::WARN,
        name: "m".into(),
        message: "x".into(),
        hardware_id: "DE".into(),
        values: Vec::new(),
    };
    let array = DiagnosticArray::new(
        Header::new(
            Time {
                sec: 104,
                nanosec: 0,
            },
            "",
        ),
        vec![status],
    );
    w.write("/diagnostics", 104_000_000_000, &array).unwrap();
    assert!(matches!(
        w.write("/nope", 0, &array),
        Err(BagError::Topic { .. })
    ));
    let info = w.finish().unwrap();
    assert_eq!(info.message_count, 11);
    assert_eq!(info.start_ns, 100_000_000_000);
    assert_eq!(info.duration_ns, 4_250_000_000);
    (batches, speeds)
}

#[test]
fn our_writer_and_reader_agree_message_for_message() {
    let tmp = TempDir::new("rw");
    let dir = tmp.0.join("run1");
    let (batches, speeds) = small_bag(&dir);
    assert!(dir.join("metadata.yaml").is_file());
    assert!(dir.join("run1_0.mcap").is_file());
    let bag = Bag::open(&dir).unwrap();
    let info = bag.info.as_ref().unwrap();
    assert_eq!(
        (info.ros_distro.as_str(), info.message_count),
        ("jazzy", 11)
    );
    let vib = &bag.topics[bag.topic("/vibration").unwrap()];
    assert_eq!(vib.type_name, "bearing_monitor_msgs/msg/VibrationBatch");
    assert_eq!(
        (
            vib.definition_encoding.as_str(),
            vib.message_encoding.as_str()
        ),
        ("ros2msg", "cdr")
    );
    assert!(
        vib.definition.contains("\nMSG: std_msgs/Header\n"),
        "{}",
        vib.definition
    );
    assert_eq!(vib.offered_qos(), vec![OfferedQos::sensor_data()]);
    let back: Vec<VibrationBatch> = bag
        .messages_on("/vibration")
        .map(|m| bag.decode(m).unwrap())
        .collect();
    assert_eq!(back, batches);
    let back: Vec<ShaftSpeed> = bag
        .messages_on("/shaft_speed")
        .map(|m| bag.decode(m).unwrap())
        .collect();
    assert_eq!(back, speeds);
    let times: Vec<u64> = bag.messages.iter().map(|m| m.log_time_ns).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "{times:?}");
    let d: DiagnosticArray = bag
        .decode(bag.messages_on("/diagnostics").next().unwrap())
        .unwrap();
    assert_eq!(d.status[0].level, DiagnosticStatus::WARN);
    // a non-empty folder is refused
    assert!(matches!(
        BagWriter::create(&dir),
        Err(BagError::OutputExists(_))
    ));
}

/// `bearing bag write --sim` of SKF-6205 at 1797 r/min into `dir` (25.6 kHz unless
/// `fs` says otherwise; 10 batches a second).
fn sim_args(dir: &std::path::Path, duration_s: f64, defect_um: f64, fs: Option<f64>) -> WriteArgs {
    let fs_hz = fs.unwrap_or(25_600.0);
    WriteArgs {
        recording: None,
        sim: true,
        out: dir.to_path_buf(),
        bearing: "SKF-6205".into(),
        channel: None,
        rpm: Some(1797.0),
        fs,
        batch: (fs_hz / 10.0) as usize,
        frame_id: None,
        speed_rate_hz: 10.0,
        start_s: Some(1_700_000_000.0),
        duration_s,
        defect_um,
        load_n: 50.0,
        seed: 1,
        repeat: 1,
    }
}

fn sim_bag(dir: &std::path::Path) {
    let args = WriteArgs {
        seed: 3,
        ..sim_args(dir, 4.0, 5.0, None)
    };
    let info = write(&args).unwrap();
    assert_eq!(info.topics.len(), 2);
}

fn replay_lines(dir: &std::path::Path) -> (Vec<String>, Vec<FaultSeverity>) {
    let bag = Bag::open(dir).unwrap();
    let mut lines = Vec::new();
    let mut reports = Vec::new();
    let stats = replay(
        &bag,
        &MonitorSettings::default(),
        &InputTopics::default(),
        "bearing_monitor",
        |t, out| {
            if let ReplayOutput::Severity(m) = out {
                assert_eq!(
                    t as i64,
                    m.header.stamp.to_nanos(),
                    "a report's time is its stamp"
                );
                lines.push(fault_severity_json(&m));
                reports.push(m);
            }
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(stats.undecodable, 0);
    assert!(stats.diagnostics >= 3, "{stats:?}");
    (lines, reports)
}

/// Every report names inner race or (the conservative diagnosis) `none`, never another
/// family, and at least `min_inner` of them name inner race.
fn assert_inner_race(reports: &[FaultSeverity], min_inner: usize) {
    let wrong: Vec<&str> = reports
        .iter()
        .map(|r| r.fault.as_str())
        .filter(|f| !matches!(*f, "inner_race" | "none"))
        .collect();
    assert!(wrong.is_empty(), "wrong families: {wrong:?}");
    let inner = reports.iter().filter(|r| r.fault == "inner_race").count();
    assert!(
        inner >= min_inner,
        "{inner} of {} hops inner race (want >= {min_inner})",
        reports.len()
    );
}

#[test]
fn replay_of_a_simulated_bag_names_inner_race_the_same_way_twice() {
    let tmp = TempDir::new("sim");
    let dir = tmp.0.join("sim");
    sim_bag(&dir);
    let (first, reports) = replay_lines(&dir);
    let (second, _) = replay_lines(&dir);
    assert!(first.len() >= 5, "{} reports", first.len());
    assert_eq!(first, second, "two replays of one bag differ");
    // a 4 s simulation: the alarm is raised after `alarm_raise_hops` (3) consecutive hops
    // of accumulated evidence, so the first hops say `none`; most of the rest name inner
    // race
    let after_raise = reports.len().saturating_sub(3);
    assert_inner_race(&reports, after_raise / 2 + 1);
    // stamps are bag time: the end of each window, after the bag's start
    let t0 = 1_700_000_000.0;
    assert!(reports
        .iter()
        .all(|r| r.header.stamp.to_seconds() >= t0 + 0.99));
    assert!(reports.iter().all(|r| (r.shaft_rpm - 1797.0).abs() < 1e-9));
}

/// Replays the bag in `dir`: the counts and the last /diagnostics status of `de_accel`.
fn replay_status(
    dir: &std::path::Path,
    settings: &MonitorSettings,
) -> (
    bearing_monitor::ros::replay::ReplayStats,
    Option<DiagnosticStatus>,
) {
    let bag = Bag::open(dir).unwrap();
    let mut last_status = None;
    let stats = replay(
        &bag,
        settings,
        &InputTopics::default(),
        "bearing_monitor",
        |_, out| {
            if let ReplayOutput::Diagnostics(d) = out {
                last_status = d.status.into_iter().find(|s| s.hardware_id == "de_accel");
            }
            Ok(())
        },
    )
    .unwrap();
    (stats, last_status)
}

/// Issue 15: a healthy 30 s bag replayed with the default settings gave 40 reports where
/// 59 hops were due (the kurtogram's top band rounded past Nyquist and the analysis
/// failed, silently, with /diagnostics still OK). Every hop is analysed now, and the
/// status counts no failed hop.
#[test]
fn a_healthy_bag_gives_a_report_every_hop() {
    let tmp = TempDir::new("healthy");
    let dir = tmp.0.join("healthy");
    let args = sim_args(&dir, 30.0, 0.0, None);
    write(&args).unwrap();
    let settings = MonitorSettings::default();
    let (stats, last_status) = replay_status(&dir, &settings);
    // hops due: the first at window_s, then every hop_s to the end (59 for 30 s)
    let due = ((args.duration_s - settings.window_s) / settings.hop_s).floor() as u64 + 1;
    assert_eq!(stats.reports, due, "{stats:?}");
    let status = last_status.expect("a /diagnostics status of the channel");
    assert_eq!(status.value("failed_hops"), Some("0"), "{status:?}");
    assert_eq!(status.level, DiagnosticStatus::OK, "{status:?}");
}

/// A monitor that cannot analyse is not OK: a bag sampled too slowly for its speed
/// (2.5 kHz at 1797 r/min) fails every hop, and /diagnostics says so at ERROR.
#[test]
fn failing_analyses_are_counted_named_and_levelled() {
    let tmp = TempDir::new("slow");
    let dir = tmp.0.join("slow");
    let args = sim_args(&dir, 5.0, 0.0, Some(2500.0));
    write(&args).unwrap();
    let (stats, last_status) = replay_status(&dir, &MonitorSettings::default());
    assert_eq!(stats.reports, 0, "{stats:?}");
    let status = last_status.expect("a /diagnostics status of the channel");
    assert_eq!(status.level, DiagnosticStatus::ERROR, "{status:?}");
    let failed: u64 = status.value("failed_hops").unwrap().parse().unwrap();
    assert!(failed >= 5, "{status:?}");
    assert!(
        status.message.contains("hop analyses failed"),
        "{}",
        status.message
    );
    assert!(
        status.message.contains("sample rate 2500 Hz is too low"),
        "{}",
        status.message
    );
}

fn mcap_bytes() -> Vec<u8> {
    let tmp = TempDir::new("fuzz");
    let dir = tmp.0.join("b");
    small_bag(&dir);
    std::fs::read(dir.join("b_0.mcap")).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// A truncated or garbled MCAP file is an error or decodes to something; never a
    /// panic, also when each message is decoded.
    #[test]
    fn malformed_bags_never_panic(cut in 0.0f64..1.0, flips in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 0..8)) {
        let original = mcap_bytes();
        let mut bytes = original[..(original.len() as f64 * cut) as usize].to_vec();
        if bytes.len() > 8 {
            for (at, value) in flips {
                let k = 8 + ((bytes.len() - 8) as f64 * at) as usize;
                if let Some(b) = bytes.get_mut(k) {
                    *b = value;
                }
            }
        }
        if let Ok(bag) = Bag::from_mcap_bytes(&bytes) {
            for m in &bag.messages {
                let _ = bag.decode::<VibrationBatch>(m);
                let _ = bag.decode::<DiagnosticArray>(m);
            }
        }
        let _ = cdr::decode::<VibrationBatch>(&bytes);
    }
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn cwru_105_bag_keeps_the_samples_and_replays_as_inner_race() {
    let path = common::recording_path("cwru/12k_Drive_End_IR007_0_105.mat");
    let tmp = TempDir::new("105");
    let dir = tmp.0.join("b105");
    let args = common::recording_bag_args(
        "cwru/12k_Drive_End_IR007_0_105.mat",
        "SKF-6205",
        "DE",
        &dir,
        1000,
    );
    write(&args).unwrap();
    let rec = bearing_monitor::io::read_recording(&path).unwrap();
    let de = rec.channel(Some("DE")).unwrap();
    let bag = Bag::open(&dir).unwrap();
    let samples: Vec<f32> = bag
        .messages_on("/vibration")
        .flat_map(|m| bag.decode::<VibrationBatch>(m).unwrap().samples)
        .collect();
    let want: Vec<f32> = de.samples.iter().map(|&x| x as f32).collect();
    assert_eq!(samples, want);
    let (_, reports) = replay_lines(&dir);
    assert_inner_race(&reports, (reports.len() * 8).div_ceil(10));
}
