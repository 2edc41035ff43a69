//! The monitor's verdict over time (evidence accumulated over hops, alarm hysteresis)
//! with default parameters: on bags of the recordings (needs BEARING_DATA_DIR; ignored
//! by default as in tests/diagnosis_recordings.rs, run with `--ignored`) and with spoiled
//! batches mixed in. (The simulator: tests/monitor_verdict_simulated.rs.)

mod common;

use bearing_monitor::bearing::Catalog;
use bearing_monitor::cli::bag::{write, WriteArgs};
use bearing_monitor::cli::replay::{settings_of, VerdictSummary};
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Unit};
use bearing_monitor::evaluation::truth_of;
use bearing_monitor::io::read_recording;
use bearing_monitor::ros::bag::Bag;
use bearing_monitor::ros::messages::builtin_interfaces::Time;
use bearing_monitor::ros::messages::std_msgs::Header;
use bearing_monitor::ros::messages::{FaultSeverity, ShaftSpeed, VibrationBatch};
use bearing_monitor::ros::monitor_node::core::MonitorCore;
use bearing_monitor::ros::monitor_node::expectations::ExpectationCache;
use bearing_monitor::ros::monitor_node::hop_report::fault_name;
use bearing_monitor::ros::monitor_node::params::MonitorSettings;
use bearing_monitor::ros::replay::{replay, InputTopics, ReplayOutput};

const IGNORE: &str = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)";
const START_S: f64 = 1_700_000_000.0;

/// A recording, its channel and bearing as `bearing diagnose` would be called.
struct Case {
    file: String,
    channel: Option<&'static str>,
    bearing: &'static str,
}

fn cases() -> Vec<Case> {
    let dir = common::data_dir();
    let mut out = Vec::new();
    for (folder, channel, bearing) in [
        ("cwru", Some("DE"), "SKF-6205"),
        ("cwru-fe", Some("FE"), "SKF-6203"),
        ("mfpt", None, "MFPT"),
    ] {
        let mut files: Vec<String> = std::fs::read_dir(dir.join(folder))
            .unwrap_or_else(|e| panic!("{folder}: {e}"))
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.ends_with(".mat"))
            .collect();
        files.sort();
        assert!(!files.is_empty(), "no recordings in {folder}");
        out.extend(files.into_iter().map(|f| Case {
            file: format!("{folder}/{f}"),
            channel,
            bearing,
        }));
    }
    out
}

/// `bearing diagnose` on the whole record (the library call) and the record's length [s].
fn diagnose_whole(case: &Case) -> (&'static str, f64) {
    let rec = read_recording(common::recording_path(&case.file)).unwrap();
    let ch = rec.channel(case.channel).unwrap();
    let fs = rec.sample_rate_hz.unwrap();
    let shaft_hz = rec.rpm.unwrap() / 60.0;
    let bearing = Catalog::builtin().get(case.bearing).unwrap();
    let unit = ch.unit.unwrap_or(Unit::G);
    let d = analyze(
        &ch.samples,
        fs,
        unit,
        shaft_hz,
        bearing,
        &AnalysisConfig::default(),
        None,
    )
    .unwrap();
    (fault_name(d.fault), ch.samples.len() as f64 / fs)
}

fn settings(bearing: &str) -> MonitorSettings {
    settings_of(None, &[format!("bearing:={bearing}")]).unwrap()
}

/// The reports of `bearing replay` on a bag of `case` written `repeat` times over.
fn replay_case(case: &Case, repeat: usize, dir: &std::path::Path) -> Vec<FaultSeverity> {
    let args = WriteArgs {
        recording: Some(common::recording_path(&case.file)),
        sim: false,
        out: dir.to_path_buf(),
        bearing: case.bearing.into(),
        channel: case.channel.map(str::to_string),
        rpm: None,
        fs: None,
        batch: 1024,
        frame_id: None,
        speed_rate_hz: 10.0,
        start_s: Some(START_S),
        duration_s: 10.0,
        defect_um: 0.0,
        load_n: 50.0,
        seed: 1,
        repeat,
    };
    write(&args).unwrap();
    let bag = Bag::open(dir).unwrap();
    let mut reports = Vec::new();
    replay(
        &bag,
        &settings(case.bearing),
        &InputTopics::default(),
        "m",
        |_, out| {
            if let ReplayOutput::Severity(m) = out {
                reports.push(m);
            }
            Ok(())
        },
    )
    .unwrap();
    reports
}

fn t_of(m: &FaultSeverity) -> f64 {
    m.header.stamp.to_seconds() - START_S
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn the_accumulated_verdict_equals_diagnose_by_the_end_and_holds_when_played_again() {
    let _ = IGNORE;
    let tmp = common::TempDir::new("verdict");
    let mut failures = Vec::new();
    let mut wrong_family = Vec::new();
    let all = cases();
    for (i, case) in all.iter().enumerate() {
        let (whole, duration_s) = diagnose_whole(case);
        let reports = replay_case(case, 2, &tmp.0.join(format!("b{i}")));
        let first_pass: Vec<&FaultSeverity> =
            reports.iter().filter(|m| t_of(m) <= duration_s).collect();
        let second_pass: Vec<&FaultSeverity> =
            reports.iter().filter(|m| t_of(m) > duration_s).collect();
        let end = first_pass.last().map_or("no report", |m| m.fault.as_str());
        let held = second_pass.iter().filter(|m| m.fault == whole).count();
        let mut summary = VerdictSummary::default();
        reports.iter().for_each(|m| summary.add(m));
        eprintln!(
            "{:<45} diagnose {whole:<10} end of pass 1 {end:<10} pass 2 {held}/{} | {}",
            case.file,
            second_pass.len(),
            summary.line()
        );
        let truth =
            truth_of(&common::manifest_entry(&case.file).fault_type).map_or("unknown", fault_name);
        let wrong: Vec<&str> = reports
            .iter()
            .map(|m| m.fault.as_str())
            .filter(|f| *f != "none" && *f != truth)
            .collect();
        if !wrong.is_empty() {
            wrong_family.push(format!(
                "{}: {} hops {} (truth {truth})",
                case.file,
                wrong.len(),
                wrong[0]
            ));
        }
        if end != whole || held != second_pass.len() || second_pass.is_empty() {
            failures.push(format!(
                "{}: diagnose {whole}, end {end}, pass 2 {held}/{}",
                case.file,
                second_pass.len()
            ));
        }
    }
    // Floors, not targets (docs/diagnosis-evaluation.md, "The monitor's verdict"):
    // measured 2 of 62 records where the accumulated verdict and the whole-record
    // diagnosis part, both fan-end OR007@3 (6203, 2 s windows): 1 HP (299), where the
    // monitor names outer race (the truth) from the second pass on and diagnose says
    // none, and 2 HP (300), where diagnose names outer race on 2 of 3 paths at
    // confidence 0.41 and the monitor's pre-whitened paths stay ambiguous. None names a
    // wrong family on any hop. (Session 10, 1 s windows on every bearing: 7 disagreed,
    // 5 named a wrong family.) A change that makes more records disagree, or any name a
    // wrong family, fails here.
    eprintln!(
        "{} of {} records disagree:\n{}\n{} name a wrong family on some hop:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n"),
        wrong_family.len(),
        wrong_family.join("\n")
    );
    assert!(
        failures.len() <= 2,
        "{} of {} records:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
    assert!(
        wrong_family.is_empty(),
        "{} records name a wrong family:\n{}",
        wrong_family.len(),
        wrong_family.join("\n")
    );
}

/// Batches of `samples` (unit g) at `fs` starting at `t0`, speeds at 10 Hz, played
/// `passes` times, with a spoiled-batch pattern when `spoil`: 1 batch in 7 all NaN,
/// 1 in 11 empty, 1 in 13 with a negative rate, 1 speed in 17 NaN.
fn feed(
    samples: &[f64],
    fs: f64,
    rpm: f64,
    passes: usize,
    spoil: bool,
    bearing: &str,
) -> Vec<FaultSeverity> {
    let mut core = MonitorCore::new(settings(bearing), ExpectationCache::blocking()).unwrap();
    let batch = 1024;
    let signal = samples.repeat(passes);
    let mut reports = Vec::new();
    let mut next_speed = 0.0;
    let mut speeds = 0u64;
    for (k, chunk) in signal.chunks(batch).enumerate() {
        let t = (k * batch) as f64 / fs;
        while next_speed <= t {
            speeds += 1;
            let value = if spoil && speeds % 17 == 4 {
                f64::NAN
            } else {
                rpm
            };
            let m = ShaftSpeed {
                header: Header::new(
                    Time::from_nanos(((START_S + next_speed) * 1e9) as i64),
                    "shaft",
                ),
                rpm: value,
            };
            core.on_shaft_speed(&m, START_S + next_speed);
            next_speed += 0.1;
        }
        let mut m = VibrationBatch {
            header: Header::new(Time::from_nanos(((START_S + t) * 1e9) as i64), "DE"),
            sample_rate: fs,
            unit: "g".into(),
            samples: chunk.iter().map(|&x| x as f32).collect(),
        };
        if spoil && k % 7 == 3 {
            m.samples.iter_mut().for_each(|x| *x = f32::NAN);
        } else if spoil && k % 11 == 5 {
            m.samples.clear();
        } else if spoil && k % 13 == 8 {
            m.sample_rate = -fs;
        }
        let now = START_S + t + chunk.len() as f64 / fs;
        if let Some(out) = core.on_vibration(&m, now, None) {
            reports.push(out.severity);
        }
    }
    reports
}

#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn spoiled_batches_do_not_change_the_verdict_on_a_looped_record() {
    let case = Case {
        file: "cwru/12k_Drive_End_IR007_0_105.mat".into(),
        channel: Some("DE"),
        bearing: "SKF-6205",
    };
    let (whole, duration_s) = diagnose_whole(&case);
    let rec = read_recording(common::recording_path(&case.file)).unwrap();
    let x = rec.channel(case.channel).unwrap().samples.clone();
    let (fs, rpm) = (rec.sample_rate_hz.unwrap(), rec.rpm.unwrap());
    let clean = feed(&x, fs, rpm, 3, false, case.bearing);
    let spoiled = feed(&x, fs, rpm, 3, true, case.bearing);
    let later = |r: &[FaultSeverity]| -> Vec<String> {
        r.iter()
            .filter(|m| t_of(m) > duration_s)
            .map(|m| m.fault.clone())
            .collect()
    };
    let (c, s) = (later(&clean), later(&spoiled));
    eprintln!(
        "clean: {} hops, spoiled: {} hops; diagnose says {whole}",
        clean.len(),
        spoiled.len()
    );
    // about 30 % of the batches are spoiled: hops come per hop_s of good data
    assert!(
        10 * s.len() >= 6 * c.len(),
        "the spoiled stream gave only {} of {} hops after the first pass",
        s.len(),
        c.len()
    );
    assert!(c.iter().all(|f| f == whole), "clean: {c:?}");
    assert!(s.iter().all(|f| f == whole), "spoiled: {s:?}");
}

/// The drive-end channel (SKF-6205, no seeded fault) of the fan-end outer-race and ball
/// records and the normal baseline: the healthy checks of `bearing evaluate`, played
/// twice through the monitor, must say `none` on every hop (a false alarm accumulated
/// over 20 s would show here). The DE channel of the fan-end inner-race series is left
/// out: a real inner-race line of the drive-end bearing (docs/diagnosis-evaluation.md).
#[test]
#[ignore = "needs the recordings in ../shared/data (set BEARING_DATA_DIR)"]
fn healthy_drive_end_channels_say_none_on_every_hop() {
    let dir = common::data_dir();
    let mut files: Vec<String> = std::fs::read_dir(dir.join("cwru-fe"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".mat") && !n.contains("_IR"))
        .map(|n| format!("cwru-fe/{n}"))
        .collect();
    files.sort();
    files.push("cwru/normal_0_97.mat".into());
    assert!(files.len() >= 30, "{} files", files.len());
    let tmp = common::TempDir::new("healthy-de");
    let mut alarms = Vec::new();
    for (i, file) in files.iter().enumerate() {
        let case = Case {
            file: file.clone(),
            channel: Some("DE"),
            bearing: "SKF-6205",
        };
        let reports = replay_case(&case, 2, &tmp.0.join(format!("h{i}")));
        let faults: Vec<&FaultSeverity> = reports.iter().filter(|m| m.fault != "none").collect();
        eprintln!(
            "{file:<45} DE SKF-6205: {} of {} hops not none{}",
            faults.len(),
            reports.len(),
            faults.first().map_or(String::new(), |m| format!(
                " (first {} at {:.1} s)",
                m.fault,
                t_of(m)
            ))
        );
        if !faults.is_empty() || reports.is_empty() {
            alarms.push(format!(
                "{file}: {} of {} hops",
                faults.len(),
                reports.len()
            ));
        }
    }
    assert!(alarms.is_empty(), "false alarms:\n{}", alarms.join("\n"));
}
